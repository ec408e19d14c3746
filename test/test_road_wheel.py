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

"""The road-wheel angle psi and its inverse, against the geometry and dense sampling."""

import math

from brute_force import steered_wheel
import numpy as np
import pytest
from steer_tyre_kinematics.kinematics import KingpinGeometry
from steer_tyre_kinematics.kinematics import road_wheel_angle_reach
from steer_tyre_kinematics.kinematics import solve
from steer_tyre_kinematics.kinematics import solve_float
from steer_tyre_kinematics.kinematics import steering_angle_from_road_wheel_angle
from test_kinematics import angle_difference
from test_kinematics import FULL_TURNS
from test_kinematics import geometry_id
from test_kinematics import GRID_GEOMETRIES

EPS = np.finfo(float).eps
ROUND_TRIP = 1e-12
"""rad: the round trip psi -> delta -> psi, and delta -> psi -> delta on the branch."""
# Steep kingpins whose road-wheel angle does not reach every heading, and ordinary ones.
STEEP_GEOMETRIES = [KingpinGeometry(math.radians(phi), math.radians(theta), 0.03, -0.02, 0.3)
                    for phi, theta in ((-60.0, 20.0), (-80.0, 0.0), (70.0, -40.0),
                                       (-50.0, 50.0), (85.0, 85.0))]
# Wheels mounted with static toe (and camber, which does not change psi's reach): ordinary and
# steep kingpins, toe up to 3 deg and far beyond.
MOUNTED_GEOMETRIES = [
    KingpinGeometry(math.radians(phi), math.radians(theta), 0.03, -0.02, 0.3,
                    math.radians(camber), math.radians(toe))
    for phi, theta, camber, toe in ((-5.0, 13.0, -1.5, 0.5), (-5.0, -13.0, 1.5, -0.5),
                                    (20.0, 30.0, 0.0, 3.0), (-30.0, -5.0, 5.0, -3.0),
                                    (0.0, 0.0, 2.0, 1.0), (-60.0, 20.0, -1.0, 3.0),
                                    (-60.0, 20.0, 2.0, -3.0), (70.0, -40.0, 0.0, 2.0),
                                    (-80.0, 0.0, 4.0, 1.5), (-50.0, 50.0, -3.0, 25.0),
                                    (40.0, -35.0, 10.0, -28.0))]
GEOMETRIES = GRID_GEOMETRIES + STEEP_GEOMETRIES + MOUNTED_GEOMETRIES


def sampled_branch(geometry):
    """
    Return (delta, unwrapped psi) sampled densely over the branch through 0 (or a turn).

    psi from solve, which test_psi_is_the_heading_of_x_w_in_the_ground_plane checks against the
    brute-force wheel.
    """
    low, high = geometry._road_wheel_terms.branch
    samples = 200001  # for the extremes of psi at the ends of a branch to 1e-9 rad
    if math.isinf(low):
        low, high, samples = -math.pi, math.pi, 20001
    deltas = np.linspace(low, high, samples)
    psi = np.unwrap(solve(geometry, deltas).road_wheel_angle)
    return deltas, psi - 2.0 * np.pi * np.round(psi[np.argmin(np.abs(deltas))] / (2.0 * np.pi))


def test_psi_is_the_heading_of_x_w_in_the_ground_plane():
    for geometry in GRID_GEOMETRIES[::4] + STEEP_GEOMETRIES + MOUNTED_GEOMETRIES:
        reference = steered_wheel(geometry, FULL_TURNS)
        x_w = reference.rotation[:, :, 0]
        np.testing.assert_allclose(
            angle_difference(solve(geometry, FULL_TURNS).road_wheel_angle,
                             np.arctan2(x_w[:, 1], x_w[:, 0])), 0.0, rtol=0, atol=1e-12)


@pytest.mark.parametrize('geometry', GEOMETRIES[::3] + MOUNTED_GEOMETRIES, ids=geometry_id)
def test_psi_is_the_static_toe_unsteered_and_rises_at_u3(geometry):
    """psi(0) = tau0 (0 unless toed); d(psi)/d(delta) = (v x (u x v))_z = u3 for any toe."""
    toe = geometry.static_toe
    assert abs(solve_float(geometry, 0.0).road_wheel_angle - toe) <= 2 * EPS * abs(toe)
    assert abs(steering_angle_from_road_wheel_angle(geometry, toe)) <= 4 * EPS
    step = 1e-6
    slope = (solve_float(geometry, step).road_wheel_angle
             - solve_float(geometry, -step).road_wheel_angle) / (2.0 * step)
    assert slope == pytest.approx(geometry.kingpin_axis[2], abs=1e-8)


@pytest.mark.parametrize('geometry', GEOMETRIES, ids=geometry_id)
def test_round_trip_over_the_reach(geometry):
    deltas, psi = sampled_branch(geometry)
    deltas, psi = deltas[1:-1:len(deltas) // 2000], psi[1:-1:len(deltas) // 2000]  # ends: below
    back = steering_angle_from_road_wheel_angle(geometry, psi)
    np.testing.assert_allclose(angle_difference(solve(geometry, back).road_wheel_angle, psi),
                               0.0, rtol=0, atol=ROUND_TRIP)
    # delta -> psi -> delta, where psi(delta) is not flat (at the ends of a branch it is, and
    # round-off in psi becomes sqrt(round-off) in delta).
    step = 1e-6
    slope = (solve(geometry, deltas + step).road_wheel_angle
             - solve(geometry, deltas - step).road_wheel_angle) / (2.0 * step)
    steep = np.abs(angle_difference(slope, 0.0)) > 0.05
    np.testing.assert_allclose(back[steep], deltas[steep], rtol=0, atol=1e-10)


@pytest.mark.parametrize('geometry', GEOMETRIES, ids=geometry_id)
def test_reach_is_the_range_of_the_rising_branch(geometry):
    low, high = road_wheel_angle_reach(geometry)
    _, psi = sampled_branch(geometry)
    if math.isinf(high):
        assert low == -math.inf
        assert psi[-1] - psi[0] == pytest.approx(2.0 * math.pi, abs=1e-9)
        assert np.all(np.diff(psi) > 0.0)
        return
    assert (low, high) == pytest.approx((psi.min(), psi.max()), abs=1e-9)
    assert np.all(np.diff(psi) > -1e-15), 'psi rises along the branch'
    for end in (low, high):
        assert math.isfinite(steering_angle_from_road_wheel_angle(geometry, end))
    for beyond in (low - 1e-6, high + 1e-6, low - 1.0, high + 1.0):
        assert math.isnan(steering_angle_from_road_wheel_angle(geometry, beyond))


def test_reach_of_the_documented_steep_kingpin():
    geometry = KingpinGeometry(math.radians(-60.0), math.radians(20.0), 0.03, -0.02, 0.3)
    low, high = road_wheel_angle_reach(geometry)
    assert (round(math.degrees(low), 2), round(math.degrees(high), 2)) == (-25.09, 48.83)


@pytest.mark.parametrize('geometry', [GRID_GEOMETRIES[0], *MOUNTED_GEOMETRIES[:5]],
                         ids=geometry_id)
def test_full_turn_is_unwrapped(geometry):
    """The road-wheel angle psi + 2 pi k gives delta + 2 pi k, delta within pi of psi - tau0."""
    for psi in (0.3, 2.9, -3.1, geometry.static_toe + math.pi - 1e-3,
                geometry.static_toe - math.pi + 1e-3):
        delta = steering_angle_from_road_wheel_angle(geometry, psi)
        assert abs(delta - (psi - geometry.static_toe)) < math.pi
        assert steering_angle_from_road_wheel_angle(geometry, psi + 2.0 * math.pi) == \
            pytest.approx(delta + 2.0 * math.pi, abs=ROUND_TRIP)
        assert steering_angle_from_road_wheel_angle(geometry, psi - 4.0 * math.pi) == \
            pytest.approx(delta - 4.0 * math.pi, abs=ROUND_TRIP)


def test_a_narrower_reach_is_not_unwrapped():
    # psi + 2 pi k has psi's cosine and sine, but a steep kingpin's wheel never heads there.
    for geometry in STEEP_GEOMETRIES + [geometry for geometry in MOUNTED_GEOMETRIES
                                        if math.isfinite(road_wheel_angle_reach(geometry)[0])]:
        low, high = road_wheel_angle_reach(geometry)
        inside = np.linspace(low, high, 9)[1:-1]
        deltas = steering_angle_from_road_wheel_angle(geometry, inside)
        assert np.isfinite(deltas).all()
        for turns in (1, -1, 3):
            wrapped = inside + 2.0 * np.pi * turns
            assert np.isnan(steering_angle_from_road_wheel_angle(geometry, wrapped)).all()
            assert all(math.isnan(steering_angle_from_road_wheel_angle(geometry, psi))
                       for psi in wrapped.tolist())


def test_float_and_array_paths_agree_and_non_finite_is_nan():
    for geometry in (GRID_GEOMETRIES[7], *STEEP_GEOMETRIES, *MOUNTED_GEOMETRIES):
        psi = np.linspace(-3.5, 3.5, 141)
        array = steering_angle_from_road_wheel_angle(geometry, psi)
        floats = [steering_angle_from_road_wheel_angle(geometry, value) for value in psi.tolist()]
        assert all(type(value) is float for value in floats)
        np.testing.assert_allclose(floats, array, rtol=0, atol=1e-14)
        np.testing.assert_array_equal(np.isnan(floats), np.isnan(array))
    for value in (math.nan, math.inf, -math.inf):
        assert math.isnan(steering_angle_from_road_wheel_angle(GRID_GEOMETRIES[0], value))
    assert steering_angle_from_road_wheel_angle(GRID_GEOMETRIES[0], np.zeros((2, 3))).shape == \
        (2, 3)
