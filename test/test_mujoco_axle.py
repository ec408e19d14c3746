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

"""The steered axle's closed forms against the MuJoCo model of its mechanism (MujocoAxle)."""

import math

import mujoco  # noqa: F401  a missing MuJoCo fails this module rather than skipping it
import numpy as np
import pytest
from steer_tyre_kinematics.axle import bicycle_angle
from steer_tyre_kinematics.axle import solve_axle
from steer_tyre_kinematics.figures import vertical_load_torques
from steer_tyre_kinematics.figures import virtual_work_torque
from steer_tyre_kinematics.mujoco_reference import generated_axle
from steer_tyre_kinematics.mujoco_reference import mounted_axle
from steer_tyre_kinematics.mujoco_reference import MujocoAxle
from steer_tyre_kinematics.parameters import axle_from_parameters

# The tolerances (15): every closed form against the independent reference, and the
# torque against the virtual work (relative to F_z R_w abs(d(delta)/d(theta)), summed over the
# wheels) and against MuJoCo's generalised forces (relative to the same).
ANGLE_TOLERANCE = 1e-9
"""rad: delta_i, psi_i, body roll."""
LENGTH_TOLERANCE = 1e-12
"""m: tie-rod length residuals, wheel centres, contact points, body lift."""
VIRTUAL_WORK_TOLERANCE = 1e-6
MUJOCO_TORQUE_TOLERANCE = 1e-9
# The steering-wheel angles: this share of the reach, evenly, and a few drawn anywhere in it.
REACH_SHARE = 0.999
SWEEP_ANGLES = 13
RANDOM_ANGLES = 4
RNG = np.random.default_rng(20260015)
RACK_AXLES = [generated_axle(RNG, 'rack') for _ in range(14)]
ACKERMANN_AXLES = [generated_axle(RNG, 'ackermann') for _ in range(6)]
DEFAULT_AXLE = axle_from_parameters({})
LOADS = [tuple(RNG.uniform(2000.0, 6000.0, 2)) for _ in RACK_AXLES + ACKERMANN_AXLES]


def axle_angles(axle, rng):
    """Return steering-wheel angles (rad) over the axle's reach."""
    low, high = axle.reach
    return np.concatenate([np.linspace(REACH_SHARE * low, REACH_SHARE * high, SWEEP_ANGLES),
                           rng.uniform(low, high, RANDOM_ANGLES)])


CASES = [(axle, loads, axle_angles(axle, RNG))
         for axle, loads in zip(RACK_AXLES + ACKERMANN_AXLES, LOADS)]
# Wheels mounted cambered (to +-5 deg) and toed (to +-3 deg) on their knuckles, and knuckles
# moved off (0, +-track/2, 0) by up to 2 cm: axles drawn after the others, from their own draws.
MOUNT_RNG = np.random.default_rng(30)
MOUNTED_AXLES = [mounted_axle(axle, MOUNT_RNG, move_origins) for axle, move_origins in zip(
    RACK_AXLES[:4] + ACKERMANN_AXLES[:2], (False, True, False, True, False, True))]
CASES += [(axle, loads, axle_angles(axle, MOUNT_RNG))
          for axle, loads in zip(MOUNTED_AXLES, LOADS[:4] + LOADS[14:16])]


def case_id(case):
    axle = case[0]
    where = 'ahead' if axle.left.tie_rod_outer[0] > 0.0 else 'behind'
    mounted = '_mounted' if axle.left.kingpin.mounting is not None else ''
    return f'{axle.linkage}_{where}_track{axle.track:.3f}{mounted}'


@pytest.fixture(scope='module', params=CASES, ids=[case_id(case) for case in CASES])
def solved(request):
    """(axle, vertical loads, thetas, core AxleState, MujocoAxleState) of one generated axle."""
    axle, loads, thetas = request.param
    return axle, loads, thetas, solve_axle(axle, thetas), MujocoAxle(axle).solve_many(
        thetas, loads)


def wrapped(angle):
    return np.abs(np.angle(np.exp(1j * angle)))


def test_generated_axles_cover_the_rack_ahead_of_and_behind_the_axle():
    positions = {axle.left.tie_rod_outer[0] > 0.0 for axle in RACK_AXLES}
    assert positions == {True, False}
    assert all(np.sign(axle.left.tie_rod_outer[0]) == np.sign(axle.right.tie_rod_outer[0])
               for axle in RACK_AXLES)


def test_linkage_matches_mujoco(solved):
    axle, _, thetas, state, reference = solved
    assert not np.isnan(reference.steering_angles).any()
    for side in range(2):
        core_wheel, wheel = state.wheels[side], reference.wheels[side]
        assert wrapped(state.steering_angles[side] - reference.steering_angles[side]).max() <= (
            ANGLE_TOLERANCE)
        for field in ('road_wheel_angle', 'camber', 'contact_drift'):
            assert wrapped(getattr(core_wheel, field) - getattr(wheel, field)).max() <= (
                ANGLE_TOLERANCE), field
        for field in ('wheel_center', 'contact_point', 'original_contact_point'):
            assert np.linalg.norm(getattr(core_wheel, field) - getattr(wheel, field),
                                  axis=-1).max() <= LENGTH_TOLERANCE, field
        assert np.abs(core_wheel.jacking_height - wheel.jacking_height).max() <= (
            LENGTH_TOLERANCE)
    # The linkage's bicycle angle is of the knuckles' headings.
    assert wrapped(state.bicycle_angle - bicycle_angle(*reference.road_wheel_angles)).max() <= (
        ANGLE_TOLERANCE)
    assert np.abs(state.body_lift - reference.body_lift).max() <= LENGTH_TOLERANCE
    assert np.abs(state.body_roll - reference.body_roll).max() <= ANGLE_TOLERANCE


def test_tie_rods_keep_their_length(solved):
    """
    The core's (r, delta_L, delta_R) set on MuJoCo's rack and hinges: the sites' tie rods.

    The ackermann linkage has none: no rack travel, no residuals.
    """
    axle, _, thetas, state, reference = solved
    if axle.linkage != 'rack':
        assert np.isnan(state.rack_travel).all() and np.isnan(reference.rack_travel).all()
        assert np.isnan(np.array(reference.tie_rod_residuals)).all()
        return
    wheel = MujocoAxle(axle)
    residuals = np.array([wheel.tie_rod_residuals(float(rack), (float(left), float(right)))
                          for rack, left, right in zip(state.rack_travel, *state.steering_angles)])
    assert np.abs(residuals).max() <= LENGTH_TOLERANCE
    assert np.abs(np.array(reference.tie_rod_residuals)).max() <= LENGTH_TOLERANCE
    np.testing.assert_array_equal(state.rack_travel, reference.rack_travel)


def torque_scale(axle, state, loads):
    """Return F_zL R_w abs(d(delta_L)/d(theta)) + F_zR R_w abs(d(delta_R)/d(theta)), N m."""
    return axle.wheel_radius * sum(load * np.abs(rate)
                                   for load, rate in zip(loads, state.steering_rates))


def test_steering_wheel_torque_is_mujocos_generalised_force(solved):
    axle, loads, thetas, state, reference = solved
    exact, fixed = vertical_load_torques(axle, state, loads)
    scale = torque_scale(axle, state, loads)
    assert np.abs(exact - reference.steering_wheel_torque).max() <= (
        MUJOCO_TORQUE_TOLERANCE * scale).min()
    assert (np.abs(exact - reference.steering_wheel_torque) / scale).max() <= (
        MUJOCO_TORQUE_TOLERANCE)
    assert (np.abs(fixed - reference.fixed_contact_torque) / scale).max() <= (
        MUJOCO_TORQUE_TOLERANCE)


def test_steering_wheel_torque_is_the_virtual_work_of_the_jacking(solved):
    axle, loads, thetas, state, _ = solved
    exact, _ = vertical_load_torques(axle, state, loads)
    assert (np.abs(exact - virtual_work_torque(axle, thetas, loads))
            / torque_scale(axle, state, loads)).max() <= VIRTUAL_WORK_TOLERANCE


@pytest.mark.parametrize('axle', RACK_AXLES[:8] + [DEFAULT_AXLE])
def test_rack_reach_is_where_mujocos_tie_rods_toggle_or_psi_b_reaches_90_deg(axle):
    """
    Just inside each end of the reach MuJoCo's tie rods reach their arms, just beyond not.

    Unless the bicycle angle reaches +-90 deg first (psi_L + psi_R = +-pi in MuJoCo), beyond
    which it is undefined.
    """
    wheel = MujocoAxle(axle)
    for end in axle.reach:
        inside, beyond = (wheel.solve(end * (1.0 + sign * 1e-9), (1.0, 1.0))
                          for sign in (-1.0, 1.0))
        assert not math.isnan(sum(inside.steering_angles))
        assert math.isnan(sum(beyond.steering_angles)) or (
            abs(abs(sum(inside.road_wheel_angles)) - math.pi) < 1e-6)
        assert math.isnan(sum(solve_axle(axle, end * (1.0 + 1e-9)).steering_angles))


def test_rack_direction_is_mujocos():
    for axle in RACK_AXLES:
        assert MujocoAxle(axle).rack_rate == axle.rack_rate
    assert DEFAULT_AXLE.rack_rate < 0.0     # the default rack lies behind the axle


def test_mujoco_torque_is_the_virtual_work_of_mujocos_jacking():
    """The reference on its own: Q = -d(sum F_z h)/d(theta), h by central differences."""
    axle, loads, step = DEFAULT_AXLE, (4000.0, 3000.0), 1e-5
    wheel = MujocoAxle(axle)
    thetas = np.radians([-540.0, -200.0, -30.0, 0.0, 90.0, 360.0, 600.0])
    state = wheel.solve_many(thetas, loads)

    def energy(angles):
        return sum(load * side.jacking_height
                   for load, side in zip(loads, wheel.solve_many(angles, loads).wheels))

    slope = (energy(thetas + step) - energy(thetas - step)) / (2.0 * step)
    assert np.abs(state.steering_wheel_torque + slope).max() <= (
        VIRTUAL_WORK_TOLERANCE * torque_scale(axle, state, loads)).min()


def test_solve_and_solve_many_agree():
    axle = RACK_AXLES[0]
    wheel = MujocoAxle(axle)
    thetas = np.array([[0.3, -0.2], [0.0, 0.9 * axle.reach[1]]])
    many = wheel.solve_many(thetas, (3000.0, 3500.0))
    assert many.steering_angles[0].shape == (2, 2)
    assert many.wheels[1].rotation.shape == (2, 2, 3, 3)
    for index in np.ndindex(thetas.shape):
        single = wheel.solve(float(thetas[index]), (3000.0, 3500.0))
        assert single.steering_wheel_torque == many.steering_wheel_torque[index]
        np.testing.assert_array_equal(single.wheels[0].contact_point,
                                      many.wheels[0].contact_point[index])
    empty = wheel.solve_many(np.zeros((0,)), (1.0, 1.0))
    assert empty.steering_angles[0].shape == (0,) and empty.wheels[0].rotation.shape == (0, 3, 3)


def test_beyond_the_reach_is_nan_throughout():
    wheel = MujocoAxle(DEFAULT_AXLE)
    state = wheel.solve(1.01 * DEFAULT_AXLE.reach[1], (1.0, 1.0))
    assert math.isnan(state.steering_wheel_torque) and math.isnan(state.rack_travel)
    assert np.isnan(state.wheels[0].contact_point).all()


@pytest.mark.parametrize('bad_theta', [math.nan, math.inf])
def test_non_finite_theta_is_rejected(bad_theta):
    with pytest.raises(ValueError, match='theta must be finite'):
        MujocoAxle(DEFAULT_AXLE).solve(bad_theta, (1.0, 1.0))


def test_bad_disc_thickness_is_rejected():
    with pytest.raises(ValueError, match='disc_half_thickness'):
        MujocoAxle(DEFAULT_AXLE, disc_half_thickness=0.0)
