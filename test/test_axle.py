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

"""The steered axle's core against a brute-force linkage, statics and its own identities."""

from dataclasses import replace
import math
import warnings

from brute_force import kingpin_direction
from brute_force import mounted_ground_height
from brute_force import rotation_exponential
import numpy as np
import pytest

from steer_tyre_kinematics import axle as axle_module
from steer_tyre_kinematics.axle import ackermann_error
from steer_tyre_kinematics.axle import AxleGeometry
from steer_tyre_kinematics.axle import AxleSide
from steer_tyre_kinematics.axle import bicycle_angle
from steer_tyre_kinematics.axle import rack_steering_angle
from steer_tyre_kinematics.axle import rack_steering_rate
from steer_tyre_kinematics.axle import solve_axle
from steer_tyre_kinematics.axle import steering_wheel_angle_from_bicycle_angle
from steer_tyre_kinematics.axle import steering_wheel_torque
from steer_tyre_kinematics.axle import steering_wheel_torque_at
from steer_tyre_kinematics.interface import AXLE_QUANTITIES
from steer_tyre_kinematics.interface import axle_quantity_values
from steer_tyre_kinematics.interface import AXLE_STEERING_QUANTITIES
from steer_tyre_kinematics.interface import axle_steering_values
from steer_tyre_kinematics.kinematics import kingpin_moment_at
from steer_tyre_kinematics.kinematics import KingpinGeometry
from steer_tyre_kinematics.kinematics import solve
from steer_tyre_kinematics.mujoco_reference import mounted_axle
from steer_tyre_kinematics.parameters import AXLE_DEFAULTS
from steer_tyre_kinematics.parameters import axle_from_parameters
from steer_tyre_kinematics.parameters import ParameterError

DEFAULT_AXLE = axle_from_parameters(AXLE_DEFAULTS)
LOAD = 4000.0


def generated_axle(rng, linkage='rack', symmetric=False):
    """Return a random AxleGeometry of a plausible car: rack ahead of or behind the axle."""
    track = rng.uniform(1.2, 2.0)
    radius = rng.uniform(0.25, 0.4)
    rack_x = rng.choice([-1.0, 1.0]) * rng.uniform(0.1, 0.2)
    rack_z = rng.uniform(-0.12, 0.08)
    left = {'caster': rng.uniform(-12.0, 3.0), 'lean': rng.uniform(0.0, 18.0),
            's_a': rng.uniform(-0.04, 0.06), 's_b': rng.uniform(-0.06, 0.04),
            'outer_y': 0.5 * track - rng.uniform(0.08, 0.15), 'rod': rng.uniform(0.2, 0.4),
            'outer_dx': rng.uniform(-0.03, 0.03), 'outer_dz': rng.uniform(-0.03, 0.03)}
    right = dict(left) if symmetric else {
        'caster': rng.uniform(-12.0, 3.0), 'lean': rng.uniform(0.0, 18.0),
        's_a': rng.uniform(-0.04, 0.06), 's_b': rng.uniform(-0.06, 0.04),
        'outer_y': 0.5 * track - rng.uniform(0.08, 0.15), 'rod': rng.uniform(0.2, 0.4),
        'outer_dx': rng.uniform(-0.03, 0.03), 'outer_dz': rng.uniform(-0.03, 0.03)}
    for values in (left, right):
        values['inner'] = (rack_x, values['outer_y'] - values['rod'], rack_z)
        values['outer'] = (rack_x + values['outer_dx'], values['outer_y'],
                           rack_z + values['outer_dz'])

    def side(name, values, mirror):
        return AxleSide(name, KingpinGeometry(
            math.radians(values['caster']), mirror * math.radians(values['lean']),
            values['s_a'], mirror * values['s_b'], radius), (0.0, mirror * 0.5 * track, 0.0),
            tuple(c * m for c, m in zip(values['inner'], (1.0, mirror, 1.0))),
            tuple(c * m for c, m in zip(values['outer'], (1.0, mirror, 1.0))))
    return AxleGeometry(side('left', left, 1.0), side('right', right, -1.0), track,
                        rng.uniform(2.2, 3.2), linkage, rng.uniform(0.006, 0.01),
                        rng.uniform(12.0, 18.0), rng.uniform(-50.0, 150.0))


GENERATED = [generated_axle(np.random.default_rng(seed)) for seed in range(12)]
GENERATED_ACKERMANN = [generated_axle(np.random.default_rng(100 + seed), 'ackermann')
                       for seed in range(6)]


_MOUNT_RNG = np.random.default_rng(30)
MOUNTED = ([mounted_axle(axle, _MOUNT_RNG) for axle in GENERATED[:8:2]]
           + [mounted_axle(axle, _MOUNT_RNG, move_origins=True) for axle in GENERATED[1:8:2]])
MOUNTED_ACKERMANN = [mounted_axle(axle, _MOUNT_RNG) for axle in GENERATED_ACKERMANN[:2]] + [
    mounted_axle(GENERATED_ACKERMANN[2], _MOUNT_RNG, move_origins=True)]


def axle_id(axle):
    mounted = '_mounted' if axle.left.kingpin.mounting is not None else ''
    return f'{axle.linkage}{axle.track:.3f}{mounted}'


def brute_force_arm_point(side, deltas):
    """Return K_i(delta) by the brute-force rotation about the kingpin through P, (n, 3), in A."""
    kingpin = side.kingpin
    axis = kingpin_direction(kingpin.caster_angle, kingpin.lean_angle)
    ground = np.array([kingpin.kingpin_offset_x, kingpin.kingpin_offset_y,
                       mounted_ground_height(kingpin)]) + side.origin
    rotations = rotation_exponential(axis, deltas)
    return ground + rotations @ (np.array(side.tie_rod_outer) - ground)


def brute_force_steering_angles(side, racks, samples=4001, bisections=60):
    """
    Return delta_i(r) by bisection on |K(delta) - J(r)| - l, continued from delta = 0 at r = 0.

    racks: sorted away from 0 (ascending from 0 or descending from 0). For each r the root is
    the sign change nearest the previous root among samples over [-pi, pi].
    """
    grid = np.linspace(-math.pi, math.pi, samples)
    arm = brute_force_arm_point(side, grid)
    length = math.dist(side.tie_rod_outer, side.tie_rod_inner)
    previous, roots = 0.0, []
    for rack in racks:
        inner = np.array(side.tie_rod_inner) + [0.0, rack, 0.0]
        residual = np.linalg.norm(arm - inner, axis=1) - length
        changes = np.nonzero(np.sign(residual[:-1]) != np.sign(residual[1:]))[0]
        if rack == 0.0:
            roots.append(0.0)
            continue
        assert changes.size, 'no root'
        index = changes[np.argmin(np.abs(grid[changes] - previous))]
        low, high = grid[index], grid[index + 1]
        f_low = residual[index]
        for _ in range(bisections):
            middle = 0.5 * (low + high)
            f_middle = np.linalg.norm(brute_force_arm_point(side, [middle])[0] - inner) - length
            if np.sign(f_middle) == np.sign(f_low):
                low, f_low = middle, f_middle
            else:
                high = middle
        previous = 0.5 * (low + high)
        roots.append(previous)
    return np.array(roots)


@pytest.mark.parametrize('axle', GENERATED[:8] + MOUNTED[3:], ids=axle_id)
def test_rack_linkage_matches_a_brute_force_linkage(axle):
    low, high = axle.reach
    for ends in ((0.0, 0.995 * high), (0.0, 0.995 * low)):
        thetas = np.linspace(*ends, 9)
        state = solve_axle(axle, thetas)
        for side, deltas in zip(axle.sides, state.steering_angles):
            reference = brute_force_steering_angles(side, axle.rack_rate * thetas)
            np.testing.assert_allclose(deltas, reference, rtol=0, atol=1e-9)
            arm = brute_force_arm_point(side, deltas)
            inner = np.array(side.tie_rod_inner) + np.outer(state.rack_travel, [0.0, 1.0, 0.0])
            np.testing.assert_allclose(np.linalg.norm(arm - inner, axis=1),
                                       side.tie_rod_length, rtol=0, atol=1e-12)
            np.testing.assert_allclose(side.steering_arm_point(deltas), arm, rtol=0, atol=1e-12)


@pytest.mark.parametrize('axle', GENERATED + MOUNTED + MOUNTED_ACKERMANN, ids=axle_id)
def test_each_wheel_is_the_wheel_core_moved_into_the_axle_frame(axle):
    thetas = np.linspace(*axle.reach, 41)[1:-1]
    state = solve_axle(axle, thetas)
    for side, deltas, wheel in zip(axle.sides, state.steering_angles, state.wheels):
        own = solve(side.kingpin, deltas)
        shift = np.array(side.origin)
        np.testing.assert_allclose(wheel.wheel_center, own.wheel_center + shift, atol=1e-15)
        np.testing.assert_allclose(wheel.contact_point, own.contact_point + shift, atol=1e-15)
        np.testing.assert_allclose(wheel.original_contact_point,
                                   own.original_contact_point + shift, atol=1e-15)
        np.testing.assert_allclose(wheel.camber, own.camber, rtol=0, atol=1e-15)
        np.testing.assert_allclose(wheel.contact_drift, own.contact_drift, rtol=0, atol=1e-15)
        # The rack linkage hands the wheel cos and sin of delta, not delta: round-off apart.
        np.testing.assert_allclose(wheel.rotation, own.rotation, rtol=0, atol=1e-15)
        np.testing.assert_allclose(wheel.quaternion, own.quaternion, rtol=0, atol=1e-15)
        np.testing.assert_allclose(wheel.road_wheel_angle, own.road_wheel_angle, atol=1e-15)
        heading = np.arctan2(wheel.rotation[:, 1, 0], wheel.rotation[:, 0, 0])
        np.testing.assert_allclose(wheel.road_wheel_angle, heading, atol=1e-15)
        np.testing.assert_allclose(wheel.jacking_height, own.jacking_height, rtol=0, atol=1e-15)


@pytest.mark.parametrize('axle', MOUNTED[:3] + MOUNTED_ACKERMANN[:2], ids=axle_id)
def test_mounting_changes_the_wheels_and_not_the_linkage(axle):
    """
    The knuckles turn as the upright, straight wheels' would; the wheels on them are mounted.

    The linkage's numbers (kingpin angles, rates, rack travel, bicycle angle, Ackermann error
    and percentage) are those of the axle with upright, straight wheels on the same kingpin axes
    (their P, on the ground R_w below the wheel centre, moved along the axis); the wheels' camber
    and road-wheel angle at centre are the static ones.
    """
    def upright(side):
        kingpin = side.kingpin
        u1, u2, u3 = kingpin.kingpin_axis
        along = (-kingpin.wheel_radius - kingpin.ground_point[2]) / u3
        return replace(side, kingpin=replace(
            side.knuckle, kingpin_offset_x=kingpin.kingpin_offset_x + along * u1,
            kingpin_offset_y=kingpin.kingpin_offset_y + along * u2))
    twin = replace(axle, left=upright(axle.left), right=upright(axle.right))
    np.testing.assert_allclose(twin.left._circle, axle.left._circle, rtol=0, atol=1e-15)
    np.testing.assert_allclose(twin.reach, axle.reach, rtol=1e-13)
    # At a toggle d(delta)/d(theta) is infinite: round-off in the reach grows to its square root.
    np.testing.assert_allclose(twin.bicycle_angle_reach, axle.bicycle_angle_reach, rtol=0,
                               atol=1e-7)
    thetas = np.concatenate([np.linspace(*axle.reach, 41)[1:-1], [0.0]])
    state, reference = solve_axle(axle, thetas), solve_axle(twin, thetas)
    for field in ('rack_travel', 'bicycle_angle', 'ackermann_error', 'steering_angles',
                  'steering_rates'):
        np.testing.assert_allclose(getattr(state, field), getattr(reference, field), rtol=0,
                                   atol=1e-12, err_msg=field)
    np.testing.assert_allclose(state.ackermann_percentage, reference.ackermann_percentage,
                               rtol=1e-9)
    centre = solve_axle(axle, 0.0)
    assert centre.bicycle_angle == 0.0 and centre.body_lift == 0.0 and centre.body_roll == 0.0
    for side, wheel in zip(axle.sides, centre.wheels):
        assert wheel.road_wheel_angle == pytest.approx(side.kingpin.static_toe, abs=1e-15)
        assert wheel.camber == pytest.approx(side.kingpin.static_camber, abs=1e-15)
    for index, theta in enumerate(thetas.tolist()):
        plain = solve_axle(axle, theta)
        np.testing.assert_allclose(
            (plain.bicycle_angle, plain.ackermann_error, plain.ackermann_percentage),
            (reference.bicycle_angle[index], reference.ackermann_error[index],
             reference.ackermann_percentage[index]), rtol=1e-9, atol=1e-12)


def test_toggle_bounds_the_reach():
    for axle in GENERATED:
        for side in axle.sides:
            low, high = side.rack_reach
            assert low < 0.0 < high
            for end in (low, high):
                # At a toggle the tie rod lines up with the motion of its outer joint.
                delta = rack_steering_angle(side, end)
                arm = np.array(side.steering_arm_point(delta))
                motion = (np.array(side.steering_arm_point(delta + 1e-7))
                          - np.array(side.steering_arm_point(delta - 1e-7))) / 2e-7
                rod = arm - np.array(side.rack_point(end))
                assert abs(rod @ motion) <= 1e-6 * np.linalg.norm(rod) * np.linalg.norm(motion)
                beyond = end + math.copysign(1e-6, end)
                assert math.isnan(rack_steering_angle(side, beyond))
        low, high = axle.reach
        state = solve_axle(axle, np.array([low * 1.0001, high * 1.0001, math.nan, math.inf]))
        for name in ('bicycle_angle', 'body_lift', 'ackermann_error'):
            assert np.isnan(getattr(state, name)).all(), name
        for deltas in state.steering_angles:
            assert np.isnan(deltas).all()
        beyond = solve_axle(axle, high * 1.0001)
        assert math.isnan(beyond.bicycle_angle)
        assert all(math.isnan(rate) for rate in beyond.steering_rates)


def test_a_wheels_reach_end_gives_an_infinite_rate_on_the_ackermann_linkage():
    # A steep left kingpin: its road-wheel angle turns back at 36 deg, where the high end of
    # the reach is, d(psi_L)/d(delta_L) = 0 and so d(delta_L)/d(theta) is infinite. The float
    # path divides by that 0 as IEEE 754 does, instead of raising; the array path's cosines
    # (numpy's own) leave it a few ulp off 0 there.
    axle = axle_from_parameters({**AXLE_DEFAULTS, 'linkage': 'ackermann',
                                 'left.caster_angle': 0.9})
    high = axle.reach[1]
    assert high < axle.steering_ratio * 0.5 * math.pi
    wrenches = [((0.0, 0.0, 4000.0), None)] * 2
    torque_index = AXLE_QUANTITIES.index('steering_wheel_torque')
    state = solve_axle(axle, high)
    assert state.steering_rates[0] == math.inf and 0.0 < state.steering_rates[1] < 1.0
    assert axle_quantity_values(axle, state, wrenches)[torque_index] == -math.inf
    assert steering_wheel_torque_at(axle, high, wrenches) == -math.inf
    state = solve_axle(axle, np.array([high]))
    assert abs(state.steering_rates[0][0]) > 1e12
    assert abs(axle_quantity_values(axle, state, wrenches)[torque_index][0]) > 1e12
    assert axle_module._divided(0.0, 0.0) != axle_module._divided(0.0, 0.0)
    assert axle_module._divided(-2.0, -0.0) == math.inf
    assert axle_module._divided(3.0, 2.0) == 1.5


@pytest.mark.parametrize('axle', GENERATED[::3] + GENERATED_ACKERMANN[::2] + MOUNTED[::3]
                         + MOUNTED_ACKERMANN[::2], ids=axle_id)
def test_steering_rates_are_the_derivatives_of_the_kingpin_angles(axle):
    thetas = np.linspace(*axle.reach, 61)[3:-3]
    step = 1e-6
    state = solve_axle(axle, thetas)
    above, below = solve_axle(axle, thetas + step), solve_axle(axle, thetas - step)
    for rate, high, low in zip(state.steering_rates, above.steering_angles,
                               below.steering_angles):
        np.testing.assert_allclose(rate, (high - low) / (2.0 * step), rtol=1e-7)


@pytest.mark.parametrize('axle', GENERATED + GENERATED_ACKERMANN + MOUNTED + MOUNTED_ACKERMANN,
                         ids=axle_id)
def test_torque_of_vertical_loads_is_minus_the_derivative_of_their_potential(axle):
    thetas = np.linspace(*axle.reach, 41)[2:-2]
    loads = (3900.0, 4300.0)
    step = 1e-5
    state = solve_axle(axle, thetas)
    moments = [kingpin_moment_at(side, wheel.contact_point, (0.0, 0.0, load))
               for side, wheel, load in zip(axle.sides, state.wheels, loads)]
    torque = steering_wheel_torque(state, moments)

    def potential(angles):
        wheels = solve_axle(axle, angles).wheels
        return sum(load * wheel.jacking_height for load, wheel in zip(loads, wheels))
    derivative = (potential(thetas + step) - potential(thetas - step)) / (2.0 * step)
    scale = max(loads) * axle.wheel_radius * np.maximum(*np.abs(state.steering_rates))
    assert np.all(np.abs(torque + derivative) <= 1e-6 * scale)


@pytest.mark.parametrize('axle', GENERATED + MOUNTED, ids=axle_id)
def test_rack_force_balances_the_tie_rods_statically(axle):
    """Each knuckle's load moment is held by its tie rod; the rods' pulls sum on the rack."""
    rng = np.random.default_rng(7)
    thetas = np.linspace(*axle.reach, 25)[1:-1]
    state = solve_axle(axle, thetas)
    wrenches = [(rng.normal(0.0, 1000.0, 3) + [0.0, 0.0, 4000.0], rng.normal(0.0, 50.0, 3))
                for _ in axle.sides]
    values = axle_quantity_values(axle, state, wrenches)
    pull_along_y = 0.0
    for side, delta, wheel, (force, couple) in zip(axle.sides, state.steering_angles,
                                                   state.wheels, wrenches):
        moment = kingpin_moment_at(side, wheel.contact_point, force, couple)
        arm = brute_force_arm_point(side, delta)
        inner = np.array(side.tie_rod_inner) + np.outer(state.rack_travel, [0.0, 1.0, 0.0])
        direction = (arm - inner) / np.linalg.norm(arm - inner, axis=1, keepdims=True)
        # Tension t pulls the arm point towards the rack: its moment about the kingpin is
        # u . ((K - P) x (-t n)); at rest it cancels the load's moment.
        lever = np.cross(arm - np.array(side.ground_point), direction) @ np.array(
            side.kingpin_axis)
        tension = moment / lever
        pull_along_y = pull_along_y + tension * direction[:, 1]
    rack_force = values[AXLE_QUANTITIES.index('rack_force')]
    np.testing.assert_allclose(rack_force, pull_along_y, rtol=1e-9, atol=1e-9)
    torque = values[AXLE_QUANTITIES.index('steering_wheel_torque')]
    np.testing.assert_allclose(torque, rack_force * axle.rack_rate, rtol=1e-12)


@pytest.mark.parametrize('axle', GENERATED[:4] + GENERATED_ACKERMANN[:3] + MOUNTED[::2]
                         + MOUNTED_ACKERMANN[1:], ids=axle_id)
def test_steering_values_alone_are_the_full_solves(axle):
    """axle_steering_values (float and array) equal axle_quantity_values' numbers of them."""
    rng = np.random.default_rng(11)
    low, high = axle.reach
    thetas = np.concatenate([np.linspace(low, high, 9), [high + 0.01, 0.0]])
    wrenches = [(rng.normal(0.0, 1000.0, 3) + [0.0, 0.0, 4000.0], rng.normal(0.0, 50.0, 3)),
                ((0.0, 0.0, 3800.0), None)]
    full = axle_quantity_values(axle, solve_axle(axle, thetas), wrenches)
    steering = axle_steering_values(axle, thetas, wrenches)
    for index, name in enumerate(AXLE_QUANTITIES):
        if name in AXLE_STEERING_QUANTITIES:
            np.testing.assert_array_equal(steering[index], full[index], err_msg=name)
        else:
            assert steering[index] is None, name
    float_wrenches = [(tuple(force.tolist()), tuple(couple.tolist())) if couple is not None
                      else (force, None) for force, couple in wrenches]
    for index, theta in enumerate(thetas.tolist()):
        numbers = axle_steering_values(axle, theta, float_wrenches)
        for name in AXLE_STEERING_QUANTITIES:
            position = AXLE_QUANTITIES.index(name)
            assert isinstance(numbers[position], float), name
            np.testing.assert_allclose(numbers[position], full[position][index], rtol=1e-13,
                                       atol=1e-12, err_msg=name)
    # Beyond the reach there is no torque: NaN, as the full solve gives.
    assert math.isnan(steering_wheel_torque_at(axle, high + 0.01, float_wrenches))
    assert not math.isnan(steering_wheel_torque_at(axle, high, float_wrenches))


def test_centring_torque_of_the_default_car():
    thetas = np.radians([-360.0, -90.0, 90.0, 360.0])
    state = solve_axle(DEFAULT_AXLE, thetas)
    values = axle_quantity_values(DEFAULT_AXLE, state, [((0.0, 0.0, LOAD), None)] * 2)
    torque = values[AXLE_QUANTITIES.index('steering_wheel_torque')]
    # Caster and kingpin inclination make the loads turn the steering wheel back to centre.
    assert torque[2] < 0.0 < torque[1]
    assert torque[3] < 0.0 < torque[0]
    np.testing.assert_allclose(torque[:2], -torque[:1:-1], rtol=1e-12)


@pytest.mark.parametrize('axle', GENERATED + GENERATED_ACKERMANN + MOUNTED + MOUNTED_ACKERMANN,
                         ids=axle_id)
def test_bicycle_angle_round_trip(axle):
    thetas = np.linspace(*axle.reach, 401)[1:-1]
    psi_b = solve_axle(axle, thetas).bicycle_angle
    back = steering_wheel_angle_from_bicycle_angle(axle, psi_b)
    np.testing.assert_allclose(back, thetas, rtol=0, atol=1e-10)
    assert steering_wheel_angle_from_bicycle_angle(axle, float(psi_b[100])) == \
        pytest.approx(thetas[100], abs=1e-10)
    low, high = axle.bicycle_angle_reach
    beyond = steering_wheel_angle_from_bicycle_angle(
        axle, np.array([low - 1e-3, high + 1e-3, math.nan]))
    assert np.isnan(beyond).all()


def test_bicycle_angle_is_the_mean_turn_centre():
    """cot(psi_b) is the mean of the two cotangents: the mean of the turn centres."""
    rng = np.random.default_rng(3)
    psi_left, psi_right = rng.uniform(0.01, 1.2, (2, 200)) * rng.choice([-1.0, 1.0], 200)
    expected = np.arctan(2.0 / (1.0 / np.tan(psi_left) + 1.0 / np.tan(psi_right)))
    np.testing.assert_allclose(bicycle_angle(psi_left, psi_right), expected, atol=1e-14)
    assert bicycle_angle(0.0, 0.0) == 0.0
    with warnings.catch_warnings():
        warnings.simplefilter('error')
        np.testing.assert_array_equal(bicycle_angle(np.zeros(2), np.array([0.0, 0.1])), 0.0)
    assert bicycle_angle(0.3, 0.3) == pytest.approx(0.3, abs=1e-15)
    assert bicycle_angle(-0.3, -0.2) == pytest.approx(float(bicycle_angle(
        np.array(-0.3), np.array(-0.2))), abs=1e-15)


@pytest.mark.parametrize('axle', GENERATED_ACKERMANN, ids=lambda axle: f'{axle.track:.3f}')
def test_ackermann_linkage_realises_its_percentage_and_bicycle_angle(axle):
    thetas = np.linspace(*axle.reach, 201)[1:-1]
    state = solve_axle(axle, thetas)
    np.testing.assert_allclose(state.bicycle_angle, thetas / axle.steering_ratio, atol=1e-12)
    shown = np.abs(state.bicycle_angle) >= math.radians(0.5)
    np.testing.assert_allclose(state.ackermann_percentage[shown], axle.ackermann_percentage,
                               atol=1e-7)
    assert np.isnan(state.ackermann_percentage[~shown]).all()
    assert np.isnan(state.rack_travel).all()


def test_ideal_ackermann_puts_both_turn_centres_on_one_point():
    rng = np.random.default_rng(11)
    for seed in range(4):
        axle = generated_axle(np.random.default_rng(200 + seed), 'ackermann')
        axle = AxleGeometry(axle.left, axle.right, axle.track, axle.wheelbase, 'ackermann',
                            steering_ratio=axle.steering_ratio, ackermann_percentage=100.0)
        # Turn radii up to about 30 m: 5 deg of bicycle angle and more.
        psi_b = rng.uniform(math.radians(5.0), 0.95 * axle.bicycle_angle_reach[1], 50)
        psi_b = psi_b * rng.choice([-1.0, 1.0], 50)
        state = solve_axle(axle, psi_b * axle.steering_ratio)
        # Each wheel's lateral line through its kingpin station (x = 0, y = +-track/2) meets
        # the rear-axle line x = -wheelbase at y = +-track/2 + wheelbase cot(psi).
        centres = [side.origin[1] + axle.wheelbase / np.tan(wheel.road_wheel_angle)
                   for side, wheel in zip(axle.sides, state.wheels)]
        # 1e-12 m at a turn radius of a metre, relative beyond (cot amplifies round-off).
        scale = np.maximum(1.0, np.abs(centres[0]))
        assert np.max(np.abs(centres[0] - centres[1]) / scale) <= 1e-12
        assert np.abs(state.ackermann_error).max() < 1e-13


def test_ackermann_error_signs_and_symmetry():
    # Parallel steer: the outer wheel steers as much as the inner, more than ideal.
    error, percentage = ackermann_error(DEFAULT_AXLE, 0.4, 0.4)
    assert error > 0.0 and percentage == pytest.approx(0.0, abs=1e-12)
    error_right, _ = ackermann_error(DEFAULT_AXLE, -0.4, -0.4)
    assert error_right == pytest.approx(error, abs=1e-15)
    assert ackermann_error(DEFAULT_AXLE, 0.0, 0.0) == (0.0, pytest.approx(math.nan,
                                                                          nan_ok=True))
    # Ideal: cot(psi_R) = cot(psi_L) + track / wheelbase.
    ideal_right = math.atan(1.0 / (1.0 / math.tan(0.5) + DEFAULT_AXLE.track
                                   / DEFAULT_AXLE.wheelbase))
    error, percentage = ackermann_error(DEFAULT_AXLE, 0.5, ideal_right)
    assert abs(error) < 1e-15 and percentage == pytest.approx(100.0, rel=1e-12)
    thetas = np.linspace(0.0, DEFAULT_AXLE.reach[1], 50)[1:-1]
    left_turn, right_turn = solve_axle(DEFAULT_AXLE, thetas), solve_axle(DEFAULT_AXLE, -thetas)
    np.testing.assert_allclose(left_turn.ackermann_error, right_turn.ackermann_error,
                               atol=1e-14)
    np.testing.assert_allclose(left_turn.body_lift, right_turn.body_lift, atol=1e-15)
    np.testing.assert_allclose(left_turn.body_roll, -right_turn.body_roll, atol=1e-15)
    np.testing.assert_allclose(left_turn.bicycle_angle, -right_turn.bicycle_angle, atol=1e-15)


@pytest.mark.parametrize('axle', [GENERATED[0], MOUNTED[1], MOUNTED[5]], ids=axle_id)
def test_body_lift_and_roll_follow_the_jacking_heights(axle):
    """Roll over the lateral distance of the wheels' origins: the track, unless they moved."""
    thetas = np.linspace(*axle.reach, 30)[1:-1]
    state = solve_axle(axle, thetas)
    left, right = state.wheels
    np.testing.assert_allclose(state.body_lift,
                               0.5 * (left.jacking_height + right.jacking_height), atol=1e-16)
    lateral = axle.left.origin[1] - axle.right.origin[1]
    assert (lateral == axle.track) == (axle.left.origin == (0.0, 0.5 * axle.track, 0.0))
    np.testing.assert_allclose(
        np.tan(state.body_roll), (left.jacking_height - right.jacking_height) / lateral,
        rtol=1e-13, atol=1e-17)


def test_the_default_car():
    low, high = DEFAULT_AXLE.reach
    assert low == -high and high > 3.0 * math.pi  # beyond 1.5 turns of the steering wheel
    assert DEFAULT_AXLE.rack_rate == -DEFAULT_AXLE.rack_gain  # rack behind: right for left
    state = solve_axle(DEFAULT_AXLE, 3.0 * math.pi)
    inner, outer = state.wheels[0].road_wheel_angle, state.wheels[1].road_wheel_angle
    assert inner > math.radians(35.0) > outer > math.radians(25.0)
    assert DEFAULT_AXLE.bicycle_angle_reach[1] > math.radians(35.0)
    centre = solve_axle(DEFAULT_AXLE, 0.0)
    assert centre.steering_angles == (0.0, 0.0) and centre.bicycle_angle == 0.0
    assert centre.body_lift == 0.0 and centre.ackermann_error == 0.0


@pytest.mark.parametrize('axle', [DEFAULT_AXLE, GENERATED[1], GENERATED_ACKERMANN[0], MOUNTED[1],
                                  MOUNTED[4], MOUNTED_ACKERMANN[2]],
                         ids=['default', 'rack', 'ackermann', 'rack_mounted', 'rack_moved',
                              'ackermann_moved'])
def test_float_and_array_paths_agree(axle):
    thetas = np.concatenate([np.linspace(*axle.reach, 55), [0.0, 1.1 * axle.reach[1]]])
    array = solve_axle(axle, thetas.reshape(3, 19))
    flat = solve_axle(axle, thetas)
    wrenches = [((10.0, -20.0, 4000.0), (1.0, 2.0, 3.0))] * 2
    array_values = axle_quantity_values(axle, flat, wrenches)
    for index, theta in enumerate(thetas):
        scalar = solve_axle(axle, float(theta))
        assert type(scalar.bicycle_angle) is float
        scalar_values = axle_quantity_values(axle, scalar, wrenches)
        for name, value, expected in zip(AXLE_QUANTITIES, scalar_values, array_values):
            np.testing.assert_allclose(np.array(value, dtype=float), expected[index], rtol=1e-12,
                                       atol=1e-12, err_msg=name)
    assert array.wheels[0].rotation.shape == (3, 19, 3, 3)
    assert array.bicycle_angle.shape == (3, 19)
    np.testing.assert_array_equal(array.wheels[1].contact_point.reshape(-1, 3),
                                  flat.wheels[1].contact_point)
    zero_dimensional = solve_axle(axle, np.array(0.3))
    assert np.shape(zero_dimensional.bicycle_angle) == ()
    assert zero_dimensional.wheels[0].rotation.shape == (3, 3)


def test_arrays_around_the_chunk_length():
    chunk = axle_module._CHUNK
    thetas = np.linspace(-9.0, 9.0, 2 * chunk + 3)
    whole = solve_axle(DEFAULT_AXLE, thetas)
    for start in (0, chunk - 1, chunk, 2 * chunk):
        part = solve_axle(DEFAULT_AXLE, thetas[start:start + 2])
        np.testing.assert_array_equal(part.bicycle_angle, whole.bicycle_angle[start:start + 2])
        np.testing.assert_array_equal(part.wheels[0].contact_point,
                                      whole.wheels[0].contact_point[start:start + 2])


def test_atan2_of_the_array_paths_is_atan2_in_every_quadrant():
    values = np.array([-3.0, -1.0, -1e-300, -0.0, 0.0, 1e-300, 0.5, 1.0, 7e5])
    y, x = (grid.reshape(-1) for grid in np.meshgrid(values, values))
    both_zero = (y == 0.0) & (x == 0.0)
    y, x = np.append(y[~both_zero], [np.nan, 1.0]), np.append(x[~both_zero], [1.0, np.nan])
    angle = np.empty_like(y)
    with np.errstate(divide='ignore', invalid='ignore'):
        axle_module._atan2_into(y, x, angle)
    np.testing.assert_array_max_ulp(angle, np.arctan2(y, x), maxulp=2)
    assert np.all(np.signbit(angle) == np.signbit(np.arctan2(y, x)))


def test_atan_by_series_is_arctan_to_round_off_and_arctan_beyond_its_limit():
    limit = axle_module._ATAN_SERIES_LIMIT
    small = np.concatenate([np.linspace(-limit, limit, 100_001), [1e-300, -5e-324, 3e-9]])
    angle = small.copy()
    axle_module._small_atan_into(angle, np.empty((2, small.size)))
    np.testing.assert_array_max_ulp(angle, np.arctan(small), maxulp=1)
    for beyond in (np.append(small, 2.0 * limit), np.append(small, np.nan)):
        angle = beyond.copy()
        axle_module._small_atan_into(angle, np.empty((2, beyond.size)))
        np.testing.assert_array_equal(angle, np.arctan(beyond))


VALID = {spec_name: AXLE_DEFAULTS[spec_name] for spec_name in AXLE_DEFAULTS}


@pytest.mark.parametrize(('changes', 'words'), [
    ({'left.tie_rod_inner': [-0.14, 0.68, -0.05]}, ['left.tie_rod_inner', 'zero length']),
    ({'right.tie_rod_outer': [0.03, -0.78, -0.3]}, ['right.tie_rod_outer', 'kingpin axis']),
    ({'left.tie_rod_inner': [0.16, 0.68, -0.05]}, ['left.tie_rod_inner', 'perpendicular']),
    ({'right.tie_rod_inner': [-0.14, -0.68, 0.25]}, ['right.tie_rod_inner', 'perpendicular']),
    ({'right.tie_rod_inner': [0.2, -0.38, -0.05], 'right.tie_rod_outer': [0.2, -0.68, -0.05]},
     ['opposite ways']),
    ({'left.tie_rod_inner': [-0.14, 0.38]}, ['left.tie_rod_inner', '3 doubles']),
    ({'left.tie_rod_outer': [-0.14, math.nan, -0.05]}, ['left.tie_rod_outer', '[-5.0, 5.0]']),
    ({'left.tie_rod_outer': [-0.14, 1, -0.05]}, ['left.tie_rod_outer', '3 doubles']),
    ({'track': 0.0}, ['track', '[0.1, 10.0] m']),
    ({'linkage': 'chain'}, ['linkage', "'ackermann'"]),
    ({'right.lean_angle': 1.6}, ['right.lean_angle', '[-1.5, 1.5] rad']),
])
def test_bad_axle_parameters_name_the_parameter(changes, words):
    with pytest.raises(ParameterError) as error:
        axle_from_parameters(dict(VALID, **changes))
    for word in words:
        assert word in str(error.value)
    assert '\n' not in str(error.value)


def test_a_tie_rod_along_its_steering_arm_toggles_at_centre():
    centre, radial, _ = DEFAULT_AXLE.left._circle
    outer = np.array(AXLE_DEFAULTS['left.tie_rod_outer'])
    inner = outer + 0.3 * radial / np.linalg.norm(radial)
    with pytest.raises(ParameterError, match=r'left\.tie_rod_outer: the steering arm toggles'):
        axle_from_parameters(dict(VALID, **{'left.tie_rod_inner': inner.tolist()}))


@pytest.mark.parametrize('linkage', ['rack', 'ackermann'])
def test_the_parameters_geometry_has_its_reaches_worked_out(linkage):
    axle = axle_from_parameters(dict(VALID, linkage=linkage))
    assert {'reach', 'bicycle_angle_reach'} <= set(vars(axle))


def test_a_toggle_the_roots_miss_is_a_rejected_geometry(monkeypatch):
    # Mathematically each side of centre has a toggle; if round-off in np.roots lost one, the
    # parameters are rejected with a reason, not the node's next input.
    monkeypatch.setattr(axle_module.np, 'roots', lambda quartic: np.array([1.0 + 1.0j]))
    with pytest.raises(ParameterError, match=r'left\.tie_rod_inner: no rack travel found'):
        axle_from_parameters(VALID)


def test_a_bad_tie_rod_does_not_matter_to_the_ackermann_linkage():
    axle = axle_from_parameters(dict(VALID, linkage='ackermann',
                                     **{'left.tie_rod_inner': [-0.14, 0.68, -0.05]}))
    assert axle.linkage == 'ackermann'


@pytest.mark.parametrize(('field', 'value'), [
    ('track', -1.0), ('track', math.inf), ('wheelbase', 0.0), ('rack_gain', math.nan),
    ('steering_ratio', '15'), ('ackermann_percentage', math.inf), ('linkage', 'belt')])
def test_bad_axle_geometry_raises_naming_the_field(field, value):
    fields = {'track': 1.6, 'wheelbase': 2.7, 'linkage': 'rack', 'rack_gain': 0.008,
              'steering_ratio': 15.0, 'ackermann_percentage': 100.0}
    with pytest.raises(ValueError, match=field):
        AxleGeometry(DEFAULT_AXLE.left, DEFAULT_AXLE.right, **dict(fields, **{field: value}))


def test_bad_sides_raise_naming_the_field():
    kingpin = DEFAULT_AXLE.left.kingpin
    with pytest.raises(ValueError, match=r'left\.tie_rod_inner'):
        AxleSide('left', kingpin, (0.0, 0.8, 0.0), (0.0, 0.3), (0.0, 0.7, 0.0))
    with pytest.raises(ValueError, match=r'right\.tie_rod_outer'):
        AxleSide('right', kingpin, (0.0, -0.8, 0.0), (0.0, -0.3, 0.0), (0.0, math.inf, 0.0))
    with pytest.raises(ValueError, match=r'left\.origin'):
        AxleSide('left', kingpin, (0.0, math.nan, 0.0), (0.0, 0.3, 0.0), (0.0, 0.7, 0.0))
    with pytest.raises(ValueError, match=r'left\.origin must lie to the left'):
        AxleGeometry(replace(DEFAULT_AXLE.right, name='left'),
                     replace(DEFAULT_AXLE.left, name='right'), 1.6, 2.7)
    with pytest.raises(ValueError, match='wheel_radius'):
        other = AxleSide('right', KingpinGeometry(0.0, 0.0, 0.0, 0.0, 0.31), (0.0, -0.8, 0.0),
                         DEFAULT_AXLE.right.tie_rod_inner, DEFAULT_AXLE.right.tie_rod_outer)
        AxleGeometry(DEFAULT_AXLE.left, other, 1.6, 2.7)


def test_rack_steering_rate_is_the_derivative_of_rack_steering_angle():
    side = DEFAULT_AXLE.left
    low, high = side.rack_reach
    racks = np.linspace(0.95 * low, 0.95 * high, 41)
    step = 1e-7
    numeric = (rack_steering_angle(side, racks + step)
               - rack_steering_angle(side, racks - step)) / (2.0 * step)
    np.testing.assert_allclose(rack_steering_rate(side, racks), numeric, rtol=1e-6)
    assert rack_steering_rate(side, 0.01) == pytest.approx(float(numeric[np.argmin(
        np.abs(racks - 0.01))]), rel=0.2)
    assert math.isnan(rack_steering_rate(side, 1.01 * high))


def test_a_placed_axle_moves_every_position_and_keeps_every_angle():
    axle = axle_from_parameters(AXLE_DEFAULTS)
    origin = (1.2, -0.3, 0.45)
    placed = axle_module.placed_axle(axle, origin)
    # The reaches are worked out again, in the moved positions: the same to round-off.
    assert placed.reach == pytest.approx(axle.reach, rel=1e-12)
    assert placed.bicycle_angle_reach == pytest.approx(axle.bicycle_angle_reach, rel=1e-12)
    wrenches = [((0.0, 0.0, 4000.0), None)] * 2
    for theta in (-5.0, 0.0, 3.0):
        here, there = solve_axle(axle, theta), solve_axle(placed, theta)
        assert here.steering_angles == pytest.approx(there.steering_angles, abs=1e-12)
        for wheel, moved in zip(here.wheels, there.wheels):
            for name in ('wheel_center', 'contact_point', 'original_contact_point'):
                np.testing.assert_allclose(np.add(getattr(wheel, name), origin),
                                           getattr(moved, name), rtol=0, atol=1e-12)
            for name in ('camber', 'road_wheel_angle', 'contact_drift', 'jacking_height'):
                assert getattr(moved, name) == pytest.approx(getattr(wheel, name), abs=1e-12)
        values, moved_values = (axle_quantity_values(geometry, state, wrenches) for geometry, state
                                in ((axle, here), (placed, there)))
        torque = AXLE_QUANTITIES.index('steering_wheel_torque')
        assert moved_values[torque] == pytest.approx(values[torque], abs=1e-9)
