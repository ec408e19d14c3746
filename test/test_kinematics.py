# Copyright 2026 The steer_tyre_kinematics authors
#
# Licensed under the Apache License, Version 2.0 (the "License");
# you may not use this file except in compliance with the License.
# You may obtain a copy of the License at
#
#     http://www.apache.org/licenses/LICENSE-2.0
#
# Unless required by applicable law or agreed to in writing, software
# distributed under the License is distributed on an "AS IS" BASIS,
# WITHOUT WARRANTIES OR CONDITIONS OF ANY KIND, either express or implied.
# See the License for the specific language governing permissions and
# limitations under the License.

"""The kinematics core against a brute-force rim search, invariants and the paper's formulas."""

import itertools
import math
import re

from brute_force import kingpin_direction
from brute_force import rotation_exponential
from brute_force import steered_wheel
import numpy as np
import pytest
from steer_tyre_kinematics import kinematics
from steer_tyre_kinematics.kinematics import contact_drift
from steer_tyre_kinematics.kinematics import contact_point_float
from steer_tyre_kinematics.kinematics import KingpinGeometry
from steer_tyre_kinematics.kinematics import paper_camber_eq15
from steer_tyre_kinematics.kinematics import paper_cos_contact_drift_eq21
from steer_tyre_kinematics.kinematics import paper_original_contact_height_eq18
from steer_tyre_kinematics.kinematics import solve
from steer_tyre_kinematics.kinematics import solve_float
from steer_tyre_kinematics.kinematics import WheelState

TOLERANCE = 1e-9
"""m and rad: agreement required between the core and the brute-force reference."""

PAPER_GEOMETRY = KingpinGeometry(math.radians(-5.0), math.radians(13.0), 0.03, -0.02, 0.3)

# Left wheels lean their kingpin top towards -y (theta > 0) with P inboard (s_b < 0); right
# wheels are the mirror image. The grid also has the opposite signs, and P at the wheel centre.
GRID_ANGLES_DEG = (-30.0, -13.0, 0.0, 5.0, 30.0)
GRID_OFFSETS = ((0.03, -0.02), (-0.06, 0.05), (0.0, 0.0))
GRID_GEOMETRIES = [
    KingpinGeometry(math.radians(phi), math.radians(theta), s_a, s_b, radius)
    for (phi, theta), (s_a, s_b), radius in itertools.product(
        itertools.product(GRID_ANGLES_DEG, GRID_ANGLES_DEG), GRID_OFFSETS, (0.3, 0.45))]
# A full turn each way, through 0, +-pi and +-2 pi.
FULL_TURNS = np.radians(np.concatenate([np.arange(-360.0, 360.1, 7.5), [-0.01, 0.01, 179.99]]))
MIRROR = np.diag([1.0, -1.0, 1.0])


def geometry_id(geometry):
    return (f'phi{math.degrees(geometry.caster_angle):+.0f}'
            f'_theta{math.degrees(geometry.lean_angle):+.0f}'
            f'_sa{geometry.kingpin_offset_x:+.2f}_sb{geometry.kingpin_offset_y:+.2f}'
            f'_R{geometry.wheel_radius}')


def angle_difference(first, second):
    """Return first - second wrapped into [-pi, pi], rad."""
    return np.angle(np.exp(1j * (np.asarray(first) - np.asarray(second))))


def rim_points(state, radius, samples=3600):
    """Return (n, samples, 3) points of the rim of each state, from its pose."""
    rim_angles = np.linspace(0.0, 2.0 * np.pi, samples, endpoint=False)
    in_wheel_frame = radius * np.stack(
        [np.cos(rim_angles), np.zeros(samples), np.sin(rim_angles)], axis=-1)
    return state.wheel_center[:, None, :] + np.einsum('nij,sj->nsi', state.rotation,
                                                      in_wheel_frame)


@pytest.mark.parametrize('geometry', GRID_GEOMETRIES, ids=geometry_id)
def test_solve_matches_brute_force(geometry):
    reference = steered_wheel(geometry, FULL_TURNS)
    state = solve(geometry, FULL_TURNS)
    np.testing.assert_allclose(geometry.kingpin_axis,
                               kingpin_direction(geometry.caster_angle, geometry.lean_angle),
                               rtol=0, atol=1e-15)
    for field in ('wheel_center', 'rotation', 'contact_point', 'original_contact_point'):
        np.testing.assert_allclose(getattr(state, field), getattr(reference, field),
                                   rtol=0, atol=TOLERANCE, err_msg=field)
    np.testing.assert_allclose(state.camber, reference.camber, rtol=0, atol=TOLERANCE)
    np.testing.assert_allclose(angle_difference(state.contact_drift, reference.contact_drift),
                               0.0, rtol=0, atol=TOLERANCE)


@pytest.mark.parametrize(('delta_deg', 'drift_deg', 'camber_deg'), [
    (-30.0, 7.07, 0.763),
    (30.0, -5.81, -4.107),
])
def test_paper_example(delta_deg, drift_deg, camber_deg):
    """Paper example phi = -5 deg, theta = 13 deg; values rounded to the digits given."""
    state = solve(PAPER_GEOMETRY, math.radians(delta_deg))
    assert round(math.degrees(state.contact_drift), 2) == drift_deg
    assert round(math.degrees(state.camber), 3) == camber_deg


@pytest.mark.parametrize('geometry', GRID_GEOMETRIES[::7], ids=geometry_id)
def test_invariants(geometry):
    state = solve(geometry, FULL_TURNS)
    radius = geometry.wheel_radius
    axis_x, spin_axis, axis_z = (state.rotation[..., column] for column in range(3))

    np.testing.assert_allclose(state.rotation @ state.rotation.transpose(0, 2, 1),
                               np.broadcast_to(np.eye(3), state.rotation.shape), atol=1e-15)
    np.testing.assert_allclose(np.linalg.det(state.rotation), 1.0, rtol=0, atol=1e-14)
    np.testing.assert_allclose(state.rotation @ geometry.kingpin_axis,
                               np.broadcast_to(geometry.kingpin_axis, state.wheel_center.shape),
                               rtol=0, atol=1e-15)
    # P is on the axis, so it does not move: R P + W = P.
    np.testing.assert_allclose(state.rotation @ geometry.ground_point + state.wheel_center,
                               np.broadcast_to(geometry.ground_point, state.wheel_center.shape),
                               rtol=0, atol=1e-15)

    rim_vector = state.contact_point - state.wheel_center
    np.testing.assert_allclose(np.linalg.norm(rim_vector, axis=-1), radius, rtol=0, atol=1e-15)
    np.testing.assert_allclose(np.sum(rim_vector * spin_axis, axis=-1), 0.0, rtol=0, atol=1e-15)
    np.testing.assert_allclose(state.original_contact_point,
                               state.wheel_center - radius * axis_z, rtol=0, atol=1e-15)
    # T is the lowest rim point, and lies R_w cos(gamma) below W (eq. 19).
    lowest_sample = rim_points(state, radius)[..., 2].min(axis=1)
    assert np.all(lowest_sample >= state.contact_point[:, 2] - 1e-15)
    assert np.all(lowest_sample - state.contact_point[:, 2] < radius * (np.pi / 3600) ** 2)
    np.testing.assert_allclose(state.wheel_center[:, 2] - state.contact_point[:, 2],
                               radius * np.cos(state.camber), rtol=0, atol=1e-15)
    # beta is measured from T0 towards +x_w, in the wheel plane.
    np.testing.assert_allclose(
        np.arctan2(np.sum(rim_vector * axis_x, axis=-1), -np.sum(rim_vector * axis_z, axis=-1)),
        state.contact_drift, rtol=0, atol=1e-14)


@pytest.mark.parametrize('geometry', GRID_GEOMETRIES[::5], ids=geometry_id)
def test_quaternion_is_unit_nonnegative_and_equals_rotation(geometry):
    state = solve(geometry, FULL_TURNS)
    x, y, z, w = np.moveaxis(state.quaternion, -1, 0)
    np.testing.assert_allclose(np.linalg.norm(state.quaternion, axis=-1), 1.0, rtol=0,
                               atol=1e-15)
    assert np.all(w >= 0.0)
    from_quaternion = np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)], axis=-1),
        np.stack([2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)], axis=-1),
        np.stack([2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)], axis=-1),
    ], axis=-2)
    np.testing.assert_allclose(from_quaternion, state.rotation, rtol=0, atol=1e-15)


@pytest.mark.parametrize('geometry', GRID_GEOMETRIES[::9], ids=geometry_id)
def test_a_full_turn_gives_the_same_state(geometry):
    # Away from delta = pi (mod 2 pi), where w = 0 and the quaternion's sign is arbitrary.
    deltas = np.radians(np.arange(-358.0, 360.0, 11.0))
    state, turned = solve(geometry, deltas), solve(geometry, deltas + 2.0 * np.pi)
    for field in state._fields:
        first, second = getattr(state, field), getattr(turned, field)
        if field in ('camber', 'contact_drift', 'road_wheel_angle'):
            second = first + angle_difference(second, first)
        np.testing.assert_allclose(second, first, rtol=0, atol=1e-12, err_msg=field)


def test_mirror_image_wheel_steered_the_other_way_is_the_mirror_image():
    """Left and right wheels: y -> -y maps R(u, delta) to R(M u, -delta)."""
    for geometry in GRID_GEOMETRIES[::4]:
        mirrored = KingpinGeometry(geometry.caster_angle, -geometry.lean_angle,
                                   geometry.kingpin_offset_x, -geometry.kingpin_offset_y,
                                   geometry.wheel_radius)
        state, image = solve(geometry, FULL_TURNS), solve(mirrored, -FULL_TURNS)
        for field in ('wheel_center', 'contact_point', 'original_contact_point'):
            np.testing.assert_allclose(getattr(image, field), getattr(state, field) @ MIRROR,
                                       rtol=0, atol=1e-15, err_msg=field)
        np.testing.assert_allclose(image.camber, -state.camber, rtol=0, atol=1e-15)
        np.testing.assert_allclose(image.contact_drift, state.contact_drift, rtol=0, atol=1e-15)


@pytest.mark.parametrize(('s_a', 's_b'), GRID_OFFSETS)
def test_vertical_kingpin_keeps_the_wheel_upright(s_a, s_b):
    radius = 0.3
    state = solve(KingpinGeometry(0.0, 0.0, s_a, s_b, radius), FULL_TURNS)
    np.testing.assert_allclose(state.camber, 0.0, rtol=0, atol=1e-15)
    np.testing.assert_allclose(state.contact_drift, 0.0, rtol=0, atol=1e-15)
    # W stays at z = 0 on the circle about P's footprint through the origin; it only stays at the
    # origin when P is below it.
    offset = np.array([s_a, s_b])
    np.testing.assert_allclose(state.wheel_center[:, 2], 0.0, rtol=0, atol=1e-15)
    np.testing.assert_allclose(np.linalg.norm(state.wheel_center[:, :2] - offset, axis=-1),
                               np.linalg.norm(offset), rtol=0, atol=1e-15)
    np.testing.assert_allclose(np.linalg.norm(state.wheel_center, axis=-1),
                               2.0 * np.linalg.norm(offset) * np.abs(np.sin(FULL_TURNS / 2)),
                               rtol=0, atol=1e-15)
    np.testing.assert_allclose(state.contact_point, state.wheel_center - [0.0, 0.0, radius],
                               rtol=0, atol=1e-15)
    np.testing.assert_allclose(state.original_contact_point, state.contact_point, rtol=0,
                               atol=1e-15)


@pytest.mark.parametrize('geometry', GRID_GEOMETRIES[::6], ids=geometry_id)
def test_zero_steering_is_the_identity_pose(geometry):
    state = solve(geometry, 0.0)
    np.testing.assert_allclose(state.rotation, np.eye(3), rtol=0, atol=1e-15)
    np.testing.assert_allclose(state.quaternion, [0.0, 0.0, 0.0, 1.0], rtol=0, atol=1e-15)
    np.testing.assert_allclose(state.wheel_center, 0.0, rtol=0, atol=1e-15)
    bottom = [0.0, 0.0, -geometry.wheel_radius]
    np.testing.assert_allclose(state.contact_point, bottom, rtol=0, atol=1e-15)
    np.testing.assert_allclose(state.original_contact_point, bottom, rtol=0, atol=1e-15)
    assert abs(state.camber) < 1e-15
    assert abs(state.contact_drift) < 1e-15


def test_float_and_array_paths_agree():
    deltas = np.radians([[-200.0, -30.0, -1e-7], [0.0, 30.0, 400.0]])
    array_state = solve(PAPER_GEOMETRY, deltas)
    assert array_state.wheel_center.shape == (2, 3, 3)
    assert array_state.rotation.shape == (2, 3, 3, 3)
    assert array_state.quaternion.shape == (2, 3, 4)
    assert array_state.camber.shape == (2, 3)
    assert array_state.contact_point.shape == (2, 3, 3)
    assert array_state.contact_drift.shape == (2, 3)
    assert array_state.original_contact_point.shape == (2, 3, 3)
    for index in np.ndindex(deltas.shape):
        scalar_state = solve(PAPER_GEOMETRY, float(deltas[index]))
        assert type(scalar_state.camber) is float
        assert type(scalar_state.contact_drift) is float
        assert scalar_state.wheel_center.shape == (3,)
        assert scalar_state.rotation.shape == (3, 3)
        assert scalar_state.quaternion.shape == (4,)
        for field in scalar_state._fields:
            np.testing.assert_allclose(getattr(scalar_state, field),
                                       getattr(array_state, field)[index], rtol=0, atol=1e-15,
                                       err_msg=field)
    zero_dimensional = solve(PAPER_GEOMETRY, np.array(0.5))
    assert zero_dimensional.rotation.shape == (3, 3)
    assert np.shape(zero_dimensional.camber) == ()
    assert solve(PAPER_GEOMETRY, 1).camber == solve(PAPER_GEOMETRY, 1.0).camber


@pytest.mark.parametrize('bad_delta', [math.nan, math.inf, -math.inf])
def test_non_finite_delta_gives_nan(bad_delta):
    scalar_state = solve(PAPER_GEOMETRY, bad_delta)
    array_state = solve(PAPER_GEOMETRY, np.array([0.4, bad_delta]))
    reference = solve(PAPER_GEOMETRY, 0.4)
    for field in scalar_state._fields:
        assert np.all(np.isnan(getattr(scalar_state, field))), field
        assert np.all(np.isnan(getattr(array_state, field)[1])), field
        np.testing.assert_allclose(getattr(array_state, field)[0], getattr(reference, field),
                                   rtol=0, atol=1e-15, err_msg=field)


# Lean +-45 deg: the spin axis turns through the vertical, and the disc lies flat at one angle.
FLAT_DISC_GEOMETRIES = [KingpinGeometry(math.radians(phi), math.radians(theta), 0.03, -0.02, 0.3)
                        for phi, theta in ((0.0, 45.0), (-5.0, 45.0), (20.0, -45.0))]
CHUNK = kinematics._CHUNK
FIELD_SHAPES = {'wheel_center': (3,), 'rotation': (3, 3), 'quaternion': (4,), 'camber': (),
                'contact_point': (3,), 'contact_drift': (), 'original_contact_point': (3,),
                'jacking_height': (), 'road_wheel_angle': ()}


def flattest_angles(geometry):
    """Return steering angles, rad, at and around the one where row 3 of R is shortest."""
    grid = np.linspace(-2.0 * np.pi, 2.0 * np.pi, 200001)
    rotation = solve(geometry, grid).rotation
    flattest = grid[np.argmin(np.hypot(rotation[:, 2, 0], rotation[:, 2, 2]))]
    return [flattest + step for step in (-1e-3, -1e-9, 0.0, 1e-9, 1e-3)] + list(
        np.nextafter(flattest, np.array([-np.inf, np.inf])))


def assert_float_path_agrees(geometry, deltas, indices=None):
    """Check solve of each float delta against the array solve of all of them, to 1e-15."""
    deltas = np.asarray(deltas, dtype=float)
    array_state = solve(geometry, deltas)
    for index in (np.ndindex(deltas.shape) if indices is None else indices):
        float_state = solve(geometry, float(deltas[index]))
        for field in float_state._fields:
            np.testing.assert_allclose(getattr(array_state, field)[index],
                                       getattr(float_state, field), rtol=0, atol=1e-15,
                                       err_msg=f'{field} at delta = {deltas[index]!r}')


@pytest.mark.parametrize('geometry', GRID_GEOMETRIES[::5] + FLAT_DISC_GEOMETRIES,
                         ids=geometry_id)
def test_float_and_array_paths_agree_everywhere(geometry):
    """The vectorised path and the node's float path: random, huge and near-flat angles."""
    deltas = np.concatenate([
        np.random.default_rng(7).uniform(-4.0 * np.pi, 4.0 * np.pi, 150),
        [0.0, -0.0, 5e-324, -1e-7, np.pi, -np.pi, 2.0 * np.pi, 3.0 * np.pi, 1e6, -1e10, 1e300,
         -1e300],
        flattest_angles(geometry)])
    assert_float_path_agrees(geometry, deltas)


@pytest.mark.parametrize('geometry', GRID_GEOMETRIES[::5] + FLAT_DISC_GEOMETRIES,
                         ids=geometry_id)
def test_contact_point_float_is_solve_floats_contact_point_to_the_bit(geometry):
    """Random, huge, near-flat and non-finite angles (NaN where solve_float gives NaN)."""
    deltas = [*np.random.default_rng(11).uniform(-4.0 * np.pi, 4.0 * np.pi, 100).tolist(),
              0.0, -0.0, 5e-324, np.pi, -np.pi, 1e6, -1e300, 3, math.nan, math.inf, -math.inf,
              *map(float, flattest_angles(geometry))]
    for delta in deltas:
        contact = contact_point_float(geometry, delta)
        assert all(type(value) is float for value in contact), delta
        np.testing.assert_array_equal(contact, solve_float(geometry, delta).contact_point,
                                      err_msg=f'delta = {delta!r}')


@pytest.mark.parametrize('size', [0, 1, 2, CHUNK - 1, CHUNK, CHUNK + 1, 2 * CHUNK + 3])
def test_arrays_around_the_chunk_length(size):
    deltas = np.random.default_rng(size).uniform(-7.0, 7.0, size)
    for index, value in ((1, np.inf), (CHUNK - 1, np.nan), (CHUNK, -np.inf)):
        if index < size:
            deltas[index] = value
    state = solve(PAPER_GEOMETRY, deltas)
    for field, shape in FIELD_SHAPES.items():
        value = getattr(state, field)
        assert value.shape == (size, *shape) and value.dtype == np.float64, field
        assert value.flags.c_contiguous, field
    edges = {0, 1, 2, CHUNK - 2, CHUNK - 1, CHUNK, CHUNK + 1, size - 1}
    sample = np.random.default_rng(0).integers(0, max(size, 1), 40)
    indices = sorted(index for index in edges.union(sample.tolist()) if 0 <= index < size)
    assert_float_path_agrees(PAPER_GEOMETRY, deltas, [(index,) for index in indices])


@pytest.mark.parametrize('delta', [
    np.linspace(-3.0, 3.0, 24).reshape(2, 3, 4),
    np.linspace(-3.0, 3.0, 24).reshape(4, 6).T,
    np.linspace(-3.0, 3.0, 24)[::5],
    [0.1, -2.0, 7.0],
    np.arange(-3, 4),
    np.array(0.5),
    np.empty((2, 0, 3)),
], ids=['3-d', 'transposed', 'strided', 'list', 'ints', '0-d', 'empty'])
def test_any_array_form_gives_contiguous_float_fields_of_its_shape(delta):
    state = solve(PAPER_GEOMETRY, delta)
    for field, shape in FIELD_SHAPES.items():
        value = np.asarray(getattr(state, field))
        assert value.shape == np.shape(delta) + shape and value.dtype == np.float64, field
        assert value.flags.c_contiguous, field
    assert_float_path_agrees(PAPER_GEOMETRY, delta)


@pytest.mark.parametrize('geometry', [PAPER_GEOMETRY, KingpinGeometry(0.0, 0.0, 0.0, 0.0, 0.3)],
                         ids=['paper', 'kingpin_through_the_centre'])
def test_non_finite_delta_gives_nan_in_every_field_at_any_index(geometry):
    """Also where W has no term at all (P on the axis), at the edges of a chunk."""
    deltas = np.full(CHUNK + 2, 0.4)
    deltas[[0, CHUNK - 1, CHUNK, CHUNK + 1]] = np.nan, np.inf, -np.inf, np.nan
    state = solve(geometry, deltas)
    for field in state._fields:
        value = getattr(state, field)
        assert np.all(np.isnan(value[[0, CHUNK - 1, CHUNK, CHUNK + 1]])), field
        assert not np.any(np.isnan(value[1:CHUNK - 1])), field


def test_a_disc_lying_flat_keeps_beta_zero_and_t_at_t0():
    """
    A flat disc: n = |(r31, r33)| = 0 exactly, where beta has no direction to take.

    Rounding keeps n above 0 at lean +-45 deg, so the caster-0 terms are nudged by an ulp to make
    row 3 of R exactly (0, r32, 0) at delta = pi, where s = 1.
    """
    geometry = KingpinGeometry(0.0, math.radians(45.0), 0.03, -0.02, 0.3)
    linear = geometry._terms.linear.copy()
    linear[:, 6] = 0.0
    linear[0, 8] = -1.0
    rows = tuple(map(tuple, linear.T.tolist()))
    geometry.__dict__['_terms'] = geometry._terms._replace(
        linear=linear, linear_rows=rows,
        contact_rows=tuple(rows[column] for column in kinematics._CONTACT_COLUMNS))
    deltas = np.array([0.3, np.pi, -0.2])
    state = solve(geometry, deltas)
    assert state.rotation[1, 2, 0] == state.rotation[1, 2, 2] == 0.0
    assert state.contact_drift[1] == 0.0
    np.testing.assert_array_equal(state.contact_point[1], state.original_contact_point[1])
    assert np.all(np.isfinite(state.contact_point))
    assert_float_path_agrees(geometry, deltas)
    for delta in deltas.tolist():
        np.testing.assert_array_equal(contact_point_float(geometry, delta),
                                      solve_float(geometry, delta).contact_point)


# Shrunk counterexamples of the generated cases of test_properties.py: what its tolerances
# had to allow for.

def test_at_a_flat_disc_the_paths_agree_on_beta_as_an_angle():
    """
    Caster 1.5 rad, lean 45 deg: here cos(gamma) = 2e-16, row 3 of R is (~0, -1, -2e-16).

    beta = atan2(-r31, r33) lies on its branch cut: the float path gives -pi and the array path
    +pi (-r31 is -0.0 on one, 4e-20 on the other), the same angle. T agrees.
    """
    geometry = KingpinGeometry(1.5, 0.7853981633974484, 0.0, 0.0, 1.0)
    delta = 4.707385207804412
    plain, array = solve(geometry, delta), solve(geometry, np.array([delta]))
    assert math.hypot(plain.rotation[2, 0], plain.rotation[2, 2]) < 1e-15
    assert abs(math.remainder(plain.contact_drift - array.contact_drift[0], 2 * math.pi)) < 1e-15
    np.testing.assert_allclose(array.contact_point[0], plain.contact_point, rtol=0, atol=1e-15)


def test_rotation_is_orthonormal_to_16_eps_where_generated_cases_found_it_furthest():
    """R R^T - I reached 10 eps here (over 4 10^5 random states, no more than that)."""
    geometry = KingpinGeometry(1.2783397507886498, 1.4997086498441972, 0.0, 0.0, 1.0)
    for state in (solve(geometry, 3.0), solve(geometry, np.array(3.0))):
        rotation = np.asarray(state.rotation)
        assert np.abs(rotation @ rotation.T - np.eye(3)).max() <= 16 * np.finfo(float).eps
        assert abs(np.linalg.det(rotation) - 1.0) <= 16 * np.finfo(float).eps


VALID_FIELDS = {'caster_angle': -0.1, 'lean_angle': 0.2, 'kingpin_offset_x': 0.03,
                'kingpin_offset_y': -0.02, 'wheel_radius': 0.3, 'static_camber': -0.02,
                'static_toe': 0.01}


def tuple_leaves(value):
    """Return what a field holds below its (nested) tuples."""
    if isinstance(value, tuple):
        return [leaf for item in value for leaf in tuple_leaves(item)]
    return [value]


@pytest.mark.parametrize('delta', [0.0, 0.3, -2.9, 7.0, 1e300, 5, math.nan, math.inf])
def test_solve_float_gives_solves_numbers_as_python_floats(delta):
    plain = solve_float(PAPER_GEOMETRY, delta)
    state = solve(PAPER_GEOMETRY, delta)
    for name, value in plain._asdict().items():
        assert all(type(leaf) is float for leaf in tuple_leaves(value)), name
        np.testing.assert_array_equal(np.array(value), getattr(state, name), err_msg=name)


@pytest.mark.parametrize(('field', 'bad_value'), [
    *((field, value) for field in VALID_FIELDS
      for value in (math.nan, math.inf, -math.inf, '0.1', None, True)),
    ('wheel_radius', 0.0), ('wheel_radius', -0.3),
    ('caster_angle', math.pi / 2), ('caster_angle', -math.pi / 2), ('caster_angle', 2.0),
    ('lean_angle', math.pi / 2), ('lean_angle', -math.pi / 2), ('lean_angle', -2.0),
    ('static_camber', math.pi / 2), ('static_camber', -math.pi / 2), ('static_camber', 3.0),
    ('static_toe', math.pi / 2), ('static_toe', -math.pi / 2), ('static_toe', -3.0),
])
def test_invalid_geometry_raises_naming_the_field(field, bad_value):
    with pytest.raises(ValueError, match=field):
        KingpinGeometry(**{**VALID_FIELDS, field: bad_value})


def test_valid_geometry_stores_floats():
    geometry = KingpinGeometry(0, 1, 0, -1, 1)
    assert all(type(getattr(geometry, field)) is float for field in VALID_FIELDS)
    assert geometry.ground_point == (0.0, -1.0, -1.0)
    assert (geometry.static_camber, geometry.static_toe) == (0.0, 0.0)
    assert geometry.mounting is None
    mounted = KingpinGeometry(0, 1, 0, -1, 1, static_toe=1)
    assert type(mounted.static_toe) is float and mounted.mounting is not None


@pytest.mark.parametrize('geometry', GRID_GEOMETRIES[::3], ids=geometry_id)
def test_closed_forms_match_the_brute_force(geometry):
    phi, theta = geometry.caster_angle, geometry.lean_angle
    reference = steered_wheel(geometry, FULL_TURNS)
    np.testing.assert_allclose(
        angle_difference(contact_drift(phi, theta, FULL_TURNS), reference.contact_drift), 0.0,
        rtol=0, atol=TOLERANCE)
    np.testing.assert_allclose(paper_camber_eq15(phi, theta, FULL_TURNS), reference.camber,
                               rtol=0, atol=TOLERANCE)
    np.testing.assert_allclose(paper_original_contact_height_eq18(geometry, FULL_TURNS),
                               reference.original_contact_point[:, 2], rtol=0, atol=TOLERANCE)
    # Eqs. (18)-(20): cos(beta) = 1 - (z_T0 - z_T) / (R_w cos(gamma)), z_T = z_W - R_w cos(gamma).
    radius = geometry.wheel_radius
    camber = paper_camber_eq15(phi, theta, FULL_TURNS)
    contact_height = reference.wheel_center[:, 2] - radius * np.cos(camber)
    cos_drift = 1.0 - ((paper_original_contact_height_eq18(geometry, FULL_TURNS) - contact_height)
                       / (radius * np.cos(camber)))
    np.testing.assert_allclose(cos_drift, np.cos(reference.contact_drift), rtol=0,
                               atol=TOLERANCE)


def test_closed_forms_match_solve():
    for geometry in GRID_GEOMETRIES[::2]:
        phi, theta = geometry.caster_angle, geometry.lean_angle
        state = solve(geometry, FULL_TURNS)
        np.testing.assert_allclose(contact_drift(phi, theta, FULL_TURNS), state.contact_drift,
                                   rtol=0, atol=1e-14)
        np.testing.assert_allclose(paper_camber_eq15(phi, theta, FULL_TURNS), state.camber,
                                   rtol=0, atol=1e-14)
        np.testing.assert_allclose(paper_original_contact_height_eq18(geometry, FULL_TURNS),
                                   state.original_contact_point[:, 2], rtol=0, atol=1e-14)


def paper_eq21_drift(deltas):
    """Return |beta|, rad, from eq. (21) for the paper geometry; cos > 1 clipped to beta = 0."""
    cos_drift = paper_cos_contact_drift_eq21(PAPER_GEOMETRY.caster_angle,
                                             PAPER_GEOMETRY.lean_angle, deltas)
    return np.arccos(np.clip(cos_drift, -1.0, 1.0))


def test_paper_eq21_overestimates_the_drift_at_30_deg():
    delta = math.radians(30.0)
    assert round(math.degrees(paper_eq21_drift(delta)), 2) == 5.99
    assert round(math.degrees(abs(steered_wheel(PAPER_GEOMETRY, [delta]).contact_drift[0])),
                 2) == 5.81


def test_paper_eq21_error_grows_with_camber():
    steering = np.radians(np.arange(0.0, 90.1, 2.5))
    reference = steered_wheel(PAPER_GEOMETRY, steering)
    error = paper_eq21_drift(steering) - np.abs(reference.contact_drift)
    # Left turns here: |gamma| grows with delta, and so does the error, from nothing.
    assert np.all(np.diff(np.abs(reference.camber)) > 0)
    assert np.all(np.diff(error) > 0)
    assert abs(error[0]) < 1e-12
    assert error[steering <= math.radians(5.0)].max() < math.radians(1e-3)
    assert error[-1] > math.radians(10.0)

    # Right turns: the camber goes back through zero near -43 deg, and there eq. (21) is exact
    # although the steering angle is large. Find that angle by bisection on the brute force.
    low, high = math.radians(-60.0), math.radians(-30.0)
    assert steered_wheel(PAPER_GEOMETRY, [low]).camber[0] < 0.0
    assert steered_wheel(PAPER_GEOMETRY, [high]).camber[0] > 0.0
    for _ in range(60):
        middle = 0.5 * (low + high)
        if steered_wheel(PAPER_GEOMETRY, [middle]).camber[0] < 0.0:
            low = middle
        else:
            high = middle
    upright = steered_wheel(PAPER_GEOMETRY, [middle])
    assert abs(upright.camber[0]) < 1e-12
    np.testing.assert_allclose(
        paper_cos_contact_drift_eq21(PAPER_GEOMETRY.caster_angle, PAPER_GEOMETRY.lean_angle,
                                     middle),
        math.cos(upright.contact_drift[0]), rtol=0, atol=1e-12)
    assert abs(upright.contact_drift[0]) > math.radians(5.0)


def test_brute_force_rotation_is_an_exponential():
    """The reference itself: exp(a K) exp(b K) = exp((a + b) K), and exp(a K) u = u."""
    axis = kingpin_direction(math.radians(20.0), math.radians(-25.0))
    first, second, total = rotation_exponential(axis, [0.7, 5.9, 6.6])
    np.testing.assert_allclose(first @ second, total, rtol=0, atol=1e-14)
    np.testing.assert_allclose(total @ axis, axis, rtol=0, atol=1e-14)
    np.testing.assert_allclose(rotation_exponential(axis, [2.0 * np.pi])[0], np.eye(3), rtol=0,
                               atol=1e-14)


def assert_same_bits(state, expected):
    """Check every field of state against expected, bit for bit (NaN, -0.0 and all)."""
    for field in expected._fields:
        value, wanted = np.asarray(getattr(state, field)), np.asarray(getattr(expected, field))
        assert value.shape == wanted.shape and value.dtype == wanted.dtype, field
        assert value.tobytes() == wanted.tobytes(), field


def with_non_finite(deltas):
    """Return a copy of deltas with NaN and infinities at the edges of the first chunk."""
    deltas = np.array(deltas, dtype=float)
    flat = deltas.reshape(-1)
    for index, value in ((1, np.nan), (CHUNK - 1, np.inf), (CHUNK, -np.inf)):
        if index < flat.size:
            flat[index] = value
    return deltas


@pytest.mark.parametrize('shape', [(0,), (1,), (2,), (CHUNK - 1,), (CHUNK,), (CHUNK + 1,),
                                   (2 * CHUNK + 3,), (2, 3, 4), (3, CHUNK // 2 + 1), (2, 0, 3)],
                         ids=str)
def test_out_gives_the_same_bits_in_the_same_arrays(shape):
    rng = np.random.default_rng(len(shape) + shape[-1])
    deltas = with_non_finite(rng.uniform(-7.0, 7.0, shape))
    expected = solve(PAPER_GEOMETRY, deltas)
    out = solve(PAPER_GEOMETRY, rng.uniform(-7.0, 7.0, shape))      # other numbers, same shapes
    buffers = tuple(out)
    state = solve(PAPER_GEOMETRY, deltas, out=out)
    assert state is out
    assert all(field is buffer for field, buffer in zip(state, buffers))
    assert_same_bits(state, expected)
    # And again into the same buffers, from a delta of another form of the same shape.
    assert solve(PAPER_GEOMETRY, np.asfortranarray(deltas), out=out) is out
    assert_same_bits(out, expected)


@pytest.mark.parametrize('geometry', FLAT_DISC_GEOMETRIES, ids=geometry_id)
def test_out_gives_the_same_bits_near_a_flat_disc(geometry):
    deltas = np.array(flattest_angles(geometry) + [0.3, np.nan])
    out = solve(geometry, np.zeros_like(deltas))
    assert_same_bits(solve(geometry, deltas, out=out), solve(geometry, deltas))


def test_out_for_a_0d_delta_holds_0d_arrays():
    out = WheelState(*(np.full(shape, 9.0) for shape in FIELD_SHAPES.values()))
    state = solve(PAPER_GEOMETRY, np.array(0.5), out=out)
    assert state is out
    assert isinstance(state.camber, np.ndarray) and state.camber.shape == ()
    assert isinstance(state.contact_drift, np.ndarray) and state.contact_drift.shape == ()
    assert_same_bits(state, solve(PAPER_GEOMETRY, np.array(0.5)))
    # A 0-d result holds numpy scalars for camber and drift, which cannot be written into.
    with pytest.raises(ValueError, match=r'out\.camber .* shape \(\)'):
        solve(PAPER_GEOMETRY, np.array(0.5), out=solve(PAPER_GEOMETRY, np.array(0.2)))


def test_out_may_share_memory_with_delta():
    deltas = with_non_finite(np.linspace(-7.0, 7.0, CHUNK + 5))
    out = solve(PAPER_GEOMETRY, np.zeros_like(deltas))
    expected = solve(PAPER_GEOMETRY, deltas)
    out.camber[...] = deltas
    state = solve(PAPER_GEOMETRY, out.camber, out=out)
    assert state is out
    assert_same_bits(state, expected)
    # delta the start of W: the first chunk's W overwrites the angles of the next chunks.
    inside_wheel_center = out.wheel_center.reshape(-1)[:deltas.size]
    inside_wheel_center[...] = deltas
    assert_same_bits(solve(PAPER_GEOMETRY, inside_wheel_center, out=out), expected)


def read_only(array):
    array.setflags(write=False)
    return array


BAD_FIELDS = {
    'wrong shape': lambda shape: np.zeros(shape[:-1] + (shape[-1] + 1,)),
    'one dimension short': lambda shape: np.zeros(shape[1:]),
    'float32': lambda shape: np.zeros(shape, dtype=np.float32),
    'big-endian': lambda shape: np.zeros(shape, dtype='>f8'),
    'strided': lambda shape: np.zeros(shape + (2,))[..., 0],
    'read-only': lambda shape: read_only(np.zeros(shape)),
    'list': lambda shape: np.zeros(shape).tolist(),
    'numpy scalar': lambda shape: np.float64(0.0),
    'none': lambda shape: None,
}


@pytest.mark.parametrize('defect', BAD_FIELDS)
@pytest.mark.parametrize('field', FIELD_SHAPES)
def test_a_bad_out_field_raises_naming_it_and_writes_nothing(field, defect):
    deltas = np.linspace(-3.0, 3.0, 6).reshape(2, 3)
    out = solve(PAPER_GEOMETRY, deltas + 1.0)
    expected = (2, 3) + FIELD_SHAPES[field]
    out = out._replace(**{field: BAD_FIELDS[defect](expected)})
    before = [np.array(value, dtype=float, copy=True) for value in out if value is not None]
    message = rf'out\.{field} must be .* of shape {re.escape(str(expected))}, got'
    with pytest.raises(ValueError, match=message):
        solve(PAPER_GEOMETRY, deltas, out=out)
    after = [np.array(value, dtype=float) for value in out if value is not None]
    for first, second in zip(before, after):
        assert first.tobytes() == second.tobytes()


def test_out_fields_sharing_memory_raise_naming_both():
    deltas = np.linspace(-3.0, 3.0, 5)
    out = solve(PAPER_GEOMETRY, deltas)
    with pytest.raises(ValueError, match=r'out\.camber and out\.contact_drift share memory'):
        solve(PAPER_GEOMETRY, deltas, out=out._replace(contact_drift=out.camber))
    inside_rotation = out.rotation.reshape(-1)[:15].reshape(5, 3)      # contiguous, overlapping
    with pytest.raises(ValueError, match=r'out\.wheel_center and out\.rotation share memory'):
        solve(PAPER_GEOMETRY, deltas, out=out._replace(wheel_center=inside_rotation))


def test_out_must_be_a_wheel_state_and_delta_an_array():
    deltas = np.linspace(-3.0, 3.0, 5)
    out = solve(PAPER_GEOMETRY, deltas)
    with pytest.raises(TypeError, match='WheelState'):
        solve(PAPER_GEOMETRY, deltas, out=tuple(out))
    for delta in (0.5, 1, np.float64(0.5)):
        with pytest.raises(TypeError, match='array delta'):
            solve(PAPER_GEOMETRY, delta, out=solve(PAPER_GEOMETRY, np.array([delta])))
    with pytest.raises(TypeError):
        solve(PAPER_GEOMETRY, deltas, out)      # out is keyword-only
