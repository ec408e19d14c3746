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

"""A wheel mounted with static camber and toe against the brute-force mounted disc."""

from dataclasses import replace
import math

from brute_force import kingpin_direction
from brute_force import mounting_rotation
from brute_force import steered_wheel
import numpy as np
import pytest
from steer_tyre_kinematics.figures import describe
from steer_tyre_kinematics.kinematics import contact_frame
from steer_tyre_kinematics.kinematics import contact_point_float
from steer_tyre_kinematics.kinematics import kingpin_moment
from steer_tyre_kinematics.kinematics import KingpinGeometry
from steer_tyre_kinematics.kinematics import solve
from steer_tyre_kinematics.kinematics import solve_float
from test_kinematics import angle_difference
from test_kinematics import FULL_TURNS
from test_kinematics import MIRROR
from test_kinematics import TOLERANCE
from test_tf_frames import compose

EPS = np.finfo(float).eps
_RNG = np.random.default_rng(3030)


def random_geometry(kingpin_deg, camber_deg=5.0, toe_deg=3.0):
    """Return a KingpinGeometry with caster and lean within +-kingpin_deg, mounted at random."""
    phi, theta = np.radians(_RNG.uniform(-kingpin_deg, kingpin_deg, 2))
    s_a, s_b = _RNG.uniform(-0.1, 0.1, 2)
    camber, toe = np.radians([_RNG.uniform(-camber_deg, camber_deg),
                              _RNG.uniform(-toe_deg, toe_deg)])
    return KingpinGeometry(float(phi), float(theta), float(s_a), float(s_b),
                           float(_RNG.uniform(0.2, 0.5)), float(camber), float(toe))


# Ordinary kingpins, steep ones (a narrower road-wheel reach), the paper's wheel mounted, and
# mountings far beyond a car's (0.5 rad) to show the closed forms hold for any.
GEOMETRIES = ([random_geometry(30.0) for _ in range(24)] + [random_geometry(75.0)
                                                            for _ in range(8)]
              + [KingpinGeometry(math.radians(-5.0), math.radians(13.0), 0.03, -0.02, 0.3,
                                 math.radians(-1.5), math.radians(0.5)),
                 KingpinGeometry(0.2, -0.4, -0.05, 0.08, 0.4, 0.5, -0.5),
                 KingpinGeometry(0.0, 0.0, 0.05, -0.04, 0.35, 0.0, 0.05),
                 KingpinGeometry(0.0, 0.0, 0.05, -0.04, 0.35, -0.08, 0.0)])


def geometry_id(geometry):
    return (f'phi{math.degrees(geometry.caster_angle):+.1f}'
            f'_theta{math.degrees(geometry.lean_angle):+.1f}'
            f'_camber{math.degrees(geometry.static_camber):+.2f}'
            f'_toe{math.degrees(geometry.static_toe):+.2f}')


@pytest.mark.parametrize('geometry', GEOMETRIES, ids=geometry_id)
def test_solve_matches_the_brute_force_mounted_disc(geometry):
    reference = steered_wheel(geometry, FULL_TURNS)
    state = solve(geometry, FULL_TURNS)
    np.testing.assert_allclose(geometry.ground_point, reference.ground_point, rtol=0,
                               atol=TOLERANCE)
    for field in ('wheel_center', 'rotation', 'contact_point', 'original_contact_point',
                  'camber', 'jacking_height'):
        np.testing.assert_allclose(getattr(state, field), getattr(reference, field),
                                   rtol=0, atol=TOLERANCE, err_msg=field)
    for field in ('contact_drift', 'road_wheel_angle'):
        np.testing.assert_allclose(
            angle_difference(getattr(state, field), getattr(reference, field)), 0.0,
            rtol=0, atol=TOLERANCE, err_msg=field)
    for index in range(0, len(FULL_TURNS), 7):
        plain = solve_float(geometry, float(FULL_TURNS[index]))
        np.testing.assert_allclose(plain.contact_point, reference.contact_point[index],
                                   rtol=0, atol=TOLERANCE)
        np.testing.assert_allclose(plain.rotation, reference.rotation[index], rtol=0,
                                   atol=TOLERANCE)
        assert plain.jacking_height == pytest.approx(reference.jacking_height[index],
                                                     abs=TOLERANCE)
        assert contact_point_float(geometry, float(FULL_TURNS[index])) == plain.contact_point


@pytest.mark.parametrize('geometry', GEOMETRIES[::3], ids=geometry_id)
def test_at_zero_steer_the_wheel_is_as_mounted_and_the_totals_are_the_static_angles(geometry):
    mount = mounting_rotation(geometry.static_camber, geometry.static_toe)
    radius = geometry.wheel_radius
    for state in (solve_float(geometry, 0.0), solve(geometry, np.zeros(1))):
        rotation = np.reshape(state.rotation, (3, 3))
        np.testing.assert_allclose(rotation, mount, rtol=0, atol=4 * EPS)
        np.testing.assert_allclose(np.reshape(state.wheel_center, 3), 0.0, rtol=0, atol=0)
        x_w, y_w, _ = rotation.T
        assert x_w[2] == 0.0, 'x_w horizontal'
        assert x_w[0] > 0.0, 'x_w forward'
        assert y_w[1] > 0.0, 'y_w pointing left'
        assert abs(float(np.squeeze(state.camber)) - geometry.static_camber) <= 2 * EPS
        assert abs(float(np.squeeze(state.road_wheel_angle)) - geometry.static_toe) <= 2 * EPS
        assert float(np.squeeze(state.contact_drift)) == 0.0
        assert float(np.squeeze(state.jacking_height)) == 0.0
        np.testing.assert_array_equal(np.reshape(state.contact_point, 3),
                                      np.reshape(state.original_contact_point, 3))
        np.testing.assert_allclose(np.reshape(state.contact_point, 3), -radius * mount[:, 2],
                                   rtol=0, atol=4 * EPS * radius)
        assert np.reshape(state.contact_point, 3)[2] == geometry.ground_point[2]


@pytest.mark.parametrize('geometry', GEOMETRIES[::2], ids=geometry_id)
def test_quaternion_is_the_rotation_with_w_nonnegative_on_both_paths(geometry):
    deltas = np.concatenate([FULL_TURNS, np.linspace(-7.0, 7.0, 1401)])
    state = solve(geometry, deltas)
    x, y, z, w = np.moveaxis(state.quaternion, -1, 0)
    assert np.all(w >= 0.0)
    assert np.any(w < 0.1), 'some w near 0, where the product q(u, delta) q0 changes sign'
    np.testing.assert_allclose(np.linalg.norm(state.quaternion, axis=-1), 1.0, rtol=0,
                               atol=4 * EPS)
    from_quaternion = np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)], axis=-1),
        np.stack([2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)], axis=-1),
        np.stack([2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)], axis=-1),
    ], axis=-2)
    np.testing.assert_allclose(from_quaternion, state.rotation, rtol=0, atol=16 * EPS)
    floats = np.array([solve_float(geometry, delta).quaternion for delta in deltas.tolist()])
    assert np.all(floats[:, 3] >= 0.0)
    # Where w is not 0, the two paths pick the same sign.
    np.testing.assert_allclose(floats, state.quaternion, rtol=0, atol=16 * EPS)


@pytest.mark.parametrize('geometry', GEOMETRIES[::4], ids=geometry_id)
def test_row_three_of_both_paths_is_formed_to_the_same_bits(geometry):
    """
    Given the same half-angle sine and cosine, the array path forms row 3 of R as the float path.

    Camber and contact drift of the array path are numpy's arctan2 of the float path's row 3:
    n = sqrt(r31^2 + r33^2), atan2(r32, n) and atan2(-r31, r33) (numpy's arctan2 and math.atan2
    can differ in the last bit).
    """
    deltas = np.linspace(-7.0, 7.0, 2001)
    same = np.array([math.sin(0.5 * delta) == np.sin(0.5 * delta)
                     and math.cos(0.5 * delta) == np.cos(0.5 * delta)
                     for delta in deltas.tolist()])
    assert np.count_nonzero(same) > 100
    deltas = deltas[same]
    state = solve(geometry, deltas)
    r31, r32, r33 = np.array([solve_float(geometry, delta).rotation[2]
                              for delta in deltas.tolist()]).T
    n = np.sqrt(r31 * r31 + r33 * r33)
    assert np.arctan2(r32, n).tobytes() == state.camber.tobytes()
    assert np.arctan2(-r31, r33).tobytes() == state.contact_drift.tobytes()


@pytest.mark.parametrize('geometry', GEOMETRIES[::3], ids=geometry_id)
def test_moment_is_the_wrench_about_the_brute_force_axis_at_the_brute_force_contact(geometry):
    deltas = FULL_TURNS[::3]
    forces = _RNG.normal(scale=3000.0, size=(len(deltas), 3))
    torques = _RNG.normal(scale=300.0, size=(len(deltas), 3))
    reference = steered_wheel(geometry, deltas)
    axis = kingpin_direction(geometry.caster_angle, geometry.lean_angle)
    lever = reference.contact_point - reference.ground_point
    expected = np.cross(lever, forces) @ axis + torques @ axis
    scale = np.linalg.norm(forces, axis=1) * geometry.wheel_radius
    np.testing.assert_allclose(kingpin_moment(geometry, deltas, forces, torques) / scale,
                               expected / scale, rtol=0, atol=1e-8)
    floats = [kingpin_moment(geometry, delta, tuple(force), tuple(torque))
              for delta, force, torque in zip(deltas.tolist(), forces.tolist(),
                                              torques.tolist())]
    np.testing.assert_allclose(np.array(floats) / scale, expected / scale, rtol=0, atol=1e-8)


@pytest.mark.parametrize('geometry', GEOMETRIES[::3], ids=geometry_id)
def test_vertical_load_moment_is_minus_load_times_the_slope_of_the_jacking_height(geometry):
    step, load = 1e-5, 4000.0
    deltas = FULL_TURNS[np.abs(np.cos(FULL_TURNS)) < 0.999]
    reference_plus = steered_wheel(geometry, deltas + step)
    reference_minus = steered_wheel(geometry, deltas - step)
    slope = (reference_plus.jacking_height - reference_minus.jacking_height) / (2.0 * step)
    moment = kingpin_moment(geometry, deltas, (0.0, 0.0, load))
    np.testing.assert_allclose(moment / (load * geometry.wheel_radius),
                               -slope / geometry.wheel_radius, rtol=0, atol=1e-6)


@pytest.mark.parametrize('geometry', GEOMETRIES[::3], ids=geometry_id)
def test_contact_frame_composes_to_the_brute_force_contact_at_the_heading(geometry):
    deltas = FULL_TURNS[::2]
    reference = steered_wheel(geometry, deltas)
    array_state = solve(geometry, deltas)
    translations, quaternions = contact_frame(array_state)
    for index, delta in enumerate(deltas.tolist()):
        state = solve_float(geometry, delta)
        wheel = (state.wheel_center, state.quaternion)
        psi = reference.road_wheel_angle[index]
        for contact in (contact_frame(state), (translations[index], quaternions[index])):
            translation, rotation = compose(wheel, contact)
            np.testing.assert_allclose(translation, reference.contact_point[index], rtol=0,
                                       atol=TOLERANCE)
            np.testing.assert_allclose(rotation, [[math.cos(psi), -math.sin(psi), 0.0],
                                                  [math.sin(psi), math.cos(psi), 0.0],
                                                  [0.0, 0.0, 1.0]], rtol=0, atol=TOLERANCE)
            assert contact[1][3] >= 0.0


def test_mirror_image_wheel_mounted_and_steered_the_other_way_is_the_mirror_image():
    """The mirror image y -> -y: lean, s_b, static camber and toe negated, delta too."""
    for geometry in GEOMETRIES[::4]:
        mirrored = KingpinGeometry(geometry.caster_angle, -geometry.lean_angle,
                                   geometry.kingpin_offset_x, -geometry.kingpin_offset_y,
                                   geometry.wheel_radius, -geometry.static_camber,
                                   -geometry.static_toe)
        state, image = solve(geometry, FULL_TURNS), solve(mirrored, -FULL_TURNS)
        for field in ('wheel_center', 'contact_point', 'original_contact_point'):
            np.testing.assert_allclose(getattr(image, field), getattr(state, field) @ MIRROR,
                                       rtol=0, atol=1e-15, err_msg=field)
        np.testing.assert_allclose(image.rotation, MIRROR @ state.rotation @ MIRROR, rtol=0,
                                   atol=1e-15)
        for field in ('camber', 'road_wheel_angle'):
            np.testing.assert_allclose(angle_difference(getattr(image, field),
                                                        -getattr(state, field)), 0.0,
                                       rtol=0, atol=1e-15, err_msg=field)
        np.testing.assert_allclose(image.jacking_height, state.jacking_height, rtol=0,
                                   atol=1e-15)


def test_tiny_static_angles_are_continuous_with_the_upright_wheel():
    """The mounted terms at 1e-12 rad give the upright wheel's state to about 1e-12."""
    upright = KingpinGeometry(-0.1, 0.2, 0.03, -0.02, 0.3)
    tiny = KingpinGeometry(-0.1, 0.2, 0.03, -0.02, 0.3, 1e-12, -1e-12)
    first, second = solve(upright, FULL_TURNS), solve(tiny, FULL_TURNS)
    # At delta = pi (mod 2 pi) w is 0 and the quaternion's sign arbitrary: align the signs.
    sign = np.sign(np.sum(first.quaternion * second.quaternion, axis=-1, keepdims=True))
    second = second._replace(quaternion=sign * second.quaternion)
    for field in first._fields:
        np.testing.assert_allclose(getattr(second, field), getattr(first, field), rtol=0,
                                   atol=4e-12, err_msg=field)


def test_figure_descriptions_name_the_mounting_of_a_mounted_wheel_only():
    mounted = GEOMETRIES[32]
    assert describe(mounted).endswith(', static camber -1.5 deg, toe 0.5 deg')
    upright = replace(mounted, static_camber=0.0, static_toe=0.0)
    assert 'static' not in describe(upright) and describe(upright).endswith('R_w = 300 mm')
