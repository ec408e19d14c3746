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

"""Jacking height and kingpin moment against the brute-force wheel, virtual work and the issue."""

import math

from brute_force import kingpin_direction
from brute_force import rotation_exponential
from brute_force import steered_wheel
import numpy as np
import pytest
from steer_tyre_kinematics.kinematics import kingpin_moment
from steer_tyre_kinematics.kinematics import kingpin_moment_at
from steer_tyre_kinematics.kinematics import KingpinGeometry
from steer_tyre_kinematics.kinematics import solve
from steer_tyre_kinematics.kinematics import solve_float
from test_kinematics import FULL_TURNS
from test_kinematics import geometry_id
from test_kinematics import GRID_GEOMETRIES
from test_kinematics import PAPER_GEOMETRY

LOAD = 4000.0
"""N: the node's default vertical_load."""
RNG = np.random.default_rng(20261215)


def test_jacking_height_is_the_rise_that_keeps_the_lowest_rim_point_on_the_ground():
    for geometry in GRID_GEOMETRIES:
        reference = steered_wheel(geometry, FULL_TURNS)
        state = solve(geometry, FULL_TURNS)
        np.testing.assert_allclose(
            state.jacking_height, -geometry.wheel_radius - reference.contact_point[:, 2],
            rtol=0, atol=1e-9, err_msg=geometry_id(geometry))
        assert solve_float(geometry, 0.0).jacking_height == 0.0


def test_jacking_height_is_formed_from_the_contact_point_of_each_path_to_the_bit():
    deltas = np.linspace(-7.0, 7.0, 1001)
    for geometry in GRID_GEOMETRIES[::5]:
        state = solve(geometry, deltas)
        assert state.jacking_height.tobytes() == (
            -geometry.wheel_radius - state.contact_point[:, 2]).tobytes()
        floats = [solve_float(geometry, delta) for delta in deltas.tolist()]
        assert [plain.jacking_height for plain in floats] == [
            -geometry.wheel_radius - plain.contact_point[2] for plain in floats]
        np.testing.assert_allclose([plain.jacking_height for plain in floats],
                                   state.jacking_height, rtol=0, atol=1e-15)


def rigid_point_velocity(geometry, point, delta, step=1e-6):
    """Return d/d(delta) of a point moving rigidly with the wheel, by central differences."""
    axis = kingpin_direction(geometry.caster_angle, geometry.lean_angle)
    ground = np.array(geometry.ground_point)
    forward, backward = rotation_exponential(axis, [step, -step])
    return ((forward - backward) @ (np.asarray(point) - ground)) / (2.0 * step)


@pytest.mark.parametrize('geometry', GRID_GEOMETRIES[::3], ids=geometry_id)
def test_moment_is_the_virtual_work_of_a_random_wrench(geometry):
    """M d(delta) = F . dX + tau . u d(delta), X the material point at T (brute force)."""
    deltas = FULL_TURNS[::5]
    forces = RNG.normal(scale=3000.0, size=(len(deltas), 3))
    torques = RNG.normal(scale=300.0, size=(len(deltas), 3))
    reference = steered_wheel(geometry, deltas)
    axis = kingpin_direction(geometry.caster_angle, geometry.lean_angle)
    expected = [force @ rigid_point_velocity(geometry, point, 0.0) + torque @ axis
                for force, torque, point in zip(forces, torques, reference.contact_point)]
    scale = np.linalg.norm(forces, axis=1) * geometry.wheel_radius
    moment = kingpin_moment(geometry, deltas, forces, torques)
    np.testing.assert_allclose(moment / scale, np.array(expected) / scale, rtol=0, atol=1e-8)


@pytest.mark.parametrize('geometry', GRID_GEOMETRIES, ids=geometry_id)
def test_vertical_load_moment_is_minus_load_times_jacking_slope(geometry):
    """M = -F_z dh/d(delta): the identity of virtual work, against central differences."""
    step = 1e-5
    deltas = FULL_TURNS[np.abs(np.cos(FULL_TURNS)) < 0.999]  # away from a kink at a flat disc
    slope = (solve(geometry, deltas + step).jacking_height
             - solve(geometry, deltas - step).jacking_height) / (2.0 * step)
    moment = kingpin_moment(geometry, deltas, (0.0, 0.0, LOAD))
    np.testing.assert_allclose(moment / (LOAD * geometry.wheel_radius),
                               -slope / geometry.wheel_radius, rtol=0, atol=1e-8)


@pytest.mark.parametrize(('delta_deg', 'exact_nm', 'fixed_nm'), [
    (30.0, -51.7, -32.9),
    (-30.0, 9.6, -25.4),
])
def test_moment_of_the_default_load_with_exact_and_fixed_contact_points(
        delta_deg, exact_nm, fixed_nm):
    """The figures of the kingpin-moment issue: with T0 the sign flips at -30 deg."""
    delta = math.radians(delta_deg)
    state = solve_float(PAPER_GEOMETRY, delta)
    assert round(kingpin_moment(PAPER_GEOMETRY, delta, (0.0, 0.0, LOAD)), 1) == exact_nm
    assert round(kingpin_moment_at(PAPER_GEOMETRY, state.original_contact_point,
                                   (0.0, 0.0, LOAD)), 1) == fixed_nm


def test_float_delta_with_sequences_gives_a_float_equal_to_the_array_path():
    force, torque = (120.0, -80.0, 3900.0), (5.0, -2.0, 40.0)
    deltas = np.linspace(-4.0, 4.0, 101)
    arrays = kingpin_moment(PAPER_GEOMETRY, deltas, np.array(force), np.array(torque))
    for delta, expected in zip(deltas.tolist(), arrays.tolist()):
        moment = kingpin_moment(PAPER_GEOMETRY, delta, force, torque)
        assert type(moment) is float
        assert moment == pytest.approx(expected, abs=1e-12)
    assert kingpin_moment(PAPER_GEOMETRY, 0.3, force) == pytest.approx(
        kingpin_moment(PAPER_GEOMETRY, 0.3, force, (0.0, 0.0, 0.0)), abs=0.0)


def test_couple_adds_its_component_along_the_axis():
    axis = np.array(PAPER_GEOMETRY.kingpin_axis)
    torque = np.array([10.0, -20.0, 30.0])
    without = kingpin_moment(PAPER_GEOMETRY, 0.4, (0.0, 0.0, LOAD))
    assert kingpin_moment(PAPER_GEOMETRY, 0.4, (0.0, 0.0, LOAD), tuple(torque)) == \
        pytest.approx(without + torque @ axis, abs=1e-12)


def test_positive_moment_turns_the_wheel_left():
    """A forward push on the tyre to the right of the axis turns the wheel left (about +u)."""
    right_of_axis = np.array(PAPER_GEOMETRY.ground_point) + (0.0, -0.1, 0.0)
    assert kingpin_moment_at(PAPER_GEOMETRY, tuple(right_of_axis), (100.0, 0.0, 0.0)) > 0.0


@pytest.mark.parametrize(('delta_shape', 'force_shape', 'expected'), [
    ((), (5, 3), (5,)),
    ((4,), (3,), (4,)),
    ((4,), (4, 3), (4,)),
    ((2, 1), (1, 6, 3), (2, 6)),
])
def test_moment_broadcasts_delta_against_force(delta_shape, force_shape, expected):
    deltas = RNG.uniform(-3.0, 3.0, delta_shape)
    forces = RNG.normal(size=force_shape)
    moment = kingpin_moment(PAPER_GEOMETRY, deltas if delta_shape else float(deltas), forces)
    assert np.shape(moment) == expected
    flat_deltas, flat_forces = np.broadcast_arrays(deltas[..., None], forces)
    for delta, force, value in zip(flat_deltas[..., 0].ravel(), flat_forces.reshape(-1, 3),
                                   np.ravel(moment)):
        assert value == pytest.approx(
            kingpin_moment(PAPER_GEOMETRY, float(delta), tuple(force)), abs=1e-12)


def test_moment_of_a_couple_near_the_smallest_floats_keeps_its_digits():
    """A shrunk generated case: tau = 4e-295 N m, whose squares underflow; no force."""
    geometry = KingpinGeometry(1.0, 0.0, 0.0, 0.0, 1.0)
    torque = (3.987450120179355e-295, 0.0, 3.987450120179355e-295)
    axis = kingpin_direction(geometry.caster_angle, geometry.lean_angle)
    expected = torque[0] * axis[0] + torque[2] * axis[2]
    assert expected > 1e-295
    for moment in (kingpin_moment(geometry, 0.0, (0.0, 0.0, 0.0), torque),
                   kingpin_moment(geometry, np.array([0.0]), np.zeros((1, 3)),
                                  np.array([torque]))[0]):
        assert abs(moment - expected) <= 4 * np.finfo(float).eps * expected
