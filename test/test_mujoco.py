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

"""The kinematics core against the MuJoCo multibody reference."""

from dataclasses import replace
import itertools
import math
import sys

import mujoco  # noqa: F401  a missing MuJoCo fails this module rather than skipping it
import numpy as np
import pytest
from steer_tyre_kinematics.kinematics import kingpin_moment
from steer_tyre_kinematics.kinematics import kingpin_moment_at
from steer_tyre_kinematics.kinematics import KingpinGeometry
from steer_tyre_kinematics.kinematics import solve
from steer_tyre_kinematics.mujoco_reference import MujocoWheel

# The hinge pose is MuJoCo's quaternion arithmetic, exact to rounding. The contact point is the
# support point of the flat ellipsoid, off the rim by h^2 tan(gamma) / R_w, 1e-16 m for the
# default h = 1e-8 m; what remains is rounding in the distance query, ~1e-15 m.
POSE_TOLERANCE = 1e-13
"""m and (dimensionless) rotation entries."""
CONTACT_TOLERANCE = 1e-12
"""m for T and h, rad for gamma and beta."""
MOMENT_TOLERANCE = 1e-9
"""Kingpin moments, relative to abs(F) R_w; the differences are round-off, ~1e-15."""
RNG = np.random.default_rng(20260009)

GRID_ANGLES_DEG = (-30.0, -5.0, 0.0, 13.0, 30.0)
GRID_OFFSETS = ((0.03, -0.02), (0.03, 0.02), (-0.06, 0.05), (0.0, 0.0))
GRID_GEOMETRIES = [
    KingpinGeometry(math.radians(phi), math.radians(theta), s_a, s_b, 0.3)
    for phi, theta, (s_a, s_b) in itertools.product(GRID_ANGLES_DEG, GRID_ANGLES_DEG,
                                                    GRID_OFFSETS)]
FULL_TURNS = np.radians(np.concatenate([np.arange(-360.0, 360.1, 7.5), [-0.01, 0.01]]))
# Wheels mounted on their knuckles with static camber and toe: a car's (to 5 deg and 3 deg) on
# some of the grid's kingpins, and far beyond (0.5 rad).
MOUNTED_GEOMETRIES = [
    replace(geometry, static_camber=math.radians(camber), static_toe=math.radians(toe))
    for geometry, (camber, toe) in zip(GRID_GEOMETRIES[1::9], itertools.cycle(
        ((-5.0, 3.0), (1.5, -0.5), (2.0, 0.0), (0.0, -3.0), (-1.0, 1.0),
         (math.degrees(0.5), math.degrees(-0.5)))))]


def geometry_id(geometry):
    mounting = (f'_camber{math.degrees(geometry.static_camber):+.1f}'
                f'_toe{math.degrees(geometry.static_toe):+.1f}' if geometry.mounting else '')
    return (f'phi{math.degrees(geometry.caster_angle):+.0f}'
            f'_theta{math.degrees(geometry.lean_angle):+.0f}'
            f'_sa{geometry.kingpin_offset_x:+.2f}_sb{geometry.kingpin_offset_y:+.2f}{mounting}')


@pytest.mark.parametrize('geometry', GRID_GEOMETRIES + MOUNTED_GEOMETRIES, ids=geometry_id)
def test_solve_matches_mujoco(geometry):
    reference = MujocoWheel(geometry).solve_many(FULL_TURNS)
    state = solve(geometry, FULL_TURNS)
    np.testing.assert_allclose(state.wheel_center, reference.wheel_center, rtol=0,
                               atol=POSE_TOLERANCE)
    np.testing.assert_allclose(state.rotation, reference.rotation, rtol=0, atol=POSE_TOLERANCE)
    np.testing.assert_allclose(state.contact_point, reference.contact_point, rtol=0,
                               atol=CONTACT_TOLERANCE)
    np.testing.assert_allclose(state.original_contact_point, reference.original_contact_point,
                               rtol=0, atol=POSE_TOLERANCE)
    np.testing.assert_allclose(state.jacking_height, reference.jacking_height, rtol=0,
                               atol=CONTACT_TOLERANCE)
    np.testing.assert_allclose(state.camber, reference.camber, rtol=0, atol=CONTACT_TOLERANCE)
    np.testing.assert_allclose(
        np.angle(np.exp(1j * (state.contact_drift - reference.contact_drift))), 0.0, rtol=0,
        atol=CONTACT_TOLERANCE)
    np.testing.assert_allclose(
        np.angle(np.exp(1j * (state.road_wheel_angle - reference.road_wheel_angle))), 0.0,
        rtol=0, atol=POSE_TOLERANCE)


@pytest.mark.parametrize('geometry', GRID_GEOMETRIES[::7] + MOUNTED_GEOMETRIES[::2],
                         ids=geometry_id)
def test_kingpin_moment_is_mujocos_generalised_force_of_a_random_wrench(geometry):
    wheel = MujocoWheel(geometry)
    forces = RNG.normal(scale=3000.0, size=FULL_TURNS.shape + (3,))
    torques = RNG.normal(scale=300.0, size=FULL_TURNS.shape + (3,))
    scale = np.linalg.norm(forces, axis=-1) * geometry.wheel_radius
    at_contact = wheel.kingpin_moment_many(FULL_TURNS, forces, torques)
    np.testing.assert_allclose(
        (kingpin_moment(geometry, FULL_TURNS, forces, torques) - at_contact) / scale, 0.0,
        rtol=0, atol=MOMENT_TOLERANCE)
    reference = wheel.solve_many(FULL_TURNS)
    at_rim_point = wheel.kingpin_moment_many(FULL_TURNS, forces, torques,
                                             reference.original_contact_point)
    np.testing.assert_allclose(
        (kingpin_moment_at(geometry, solve(geometry, FULL_TURNS).original_contact_point, forces,
                           torques) - at_rim_point) / scale, 0.0, rtol=0, atol=MOMENT_TOLERANCE)
    # The contact point moves along the rim: where it has left T0, so has the moment.
    assert np.max(np.abs(at_contact - at_rim_point) / scale) > 1e-3 or (
        geometry.caster_angle == geometry.lean_angle == 0.0)


def test_mujoco_moment_of_a_couple_about_the_axis_is_the_couple():
    """Right-handed about u: a couple along u turns the wheel towards positive delta."""
    geometry = GRID_GEOMETRIES[31]
    wheel = MujocoWheel(geometry)
    for delta in (-2.0, 0.0, 0.7):
        assert wheel.kingpin_moment(delta, (0.0, 0.0, 0.0), geometry.kingpin_axis) == (
            pytest.approx(1.0, abs=1e-15))
        assert wheel.kingpin_moment(delta, (0.0, 0.0, 0.0), (0.0, 0.0, 1.0)) == (
            pytest.approx(geometry.kingpin_axis[2], abs=1e-15))


@pytest.mark.parametrize('geometry', GRID_GEOMETRIES[3::11] + MOUNTED_GEOMETRIES[1::3],
                         ids=geometry_id)
def test_mujoco_moment_of_a_vertical_load_is_the_virtual_work_of_the_jacking(geometry):
    """M = -F_z dh/d(delta), h by central differences in MuJoCo, error O(step^2)."""
    wheel, step, load = MujocoWheel(geometry), 1e-4, 4000.0
    slope = (wheel.solve_many(FULL_TURNS + step).jacking_height
             - wheel.solve_many(FULL_TURNS - step).jacking_height) / (2.0 * step)
    moment = wheel.kingpin_moment_many(FULL_TURNS, (0.0, 0.0, load))
    np.testing.assert_allclose((moment + load * slope) / (load * geometry.wheel_radius), 0.0,
                               rtol=0, atol=1e-7)


def test_kingpin_moment_and_kingpin_moment_many_agree():
    wheel = MujocoWheel(GRID_GEOMETRIES[12])
    deltas = np.radians([[-100.0, 0.0, 35.0], [200.0, -5.0, 361.0]])
    forces = RNG.normal(scale=3000.0, size=(2, 3, 3))
    points = RNG.normal(scale=0.3, size=(3,))
    many = wheel.kingpin_moment_many(deltas, forces, (1.0, -2.0, 3.0), points)
    assert many.shape == (2, 3)
    for index in np.ndindex(deltas.shape):
        single = wheel.kingpin_moment(float(deltas[index]), forces[index], (1.0, -2.0, 3.0),
                                      points)
        assert type(single) is float and single == many[index]
    assert wheel.kingpin_moment_many(deltas, (0.0, 0.0, 1.0)).tolist() == [
        [wheel.kingpin_moment(delta, (0.0, 0.0, 1.0)) for delta in row]
        for row in deltas.tolist()]


def test_paper_example_in_mujoco():
    """Paper example phi = -5 deg, theta = 13 deg, rounded to the digits given."""
    wheel = MujocoWheel(KingpinGeometry(math.radians(-5.0), math.radians(13.0), 0.03, -0.02, 0.3))
    left, right = wheel.solve(math.radians(-30.0)), wheel.solve(math.radians(30.0))
    assert (round(math.degrees(left.contact_drift), 2), round(math.degrees(left.camber), 3)) == (
        7.07, 0.763)
    assert (round(math.degrees(right.contact_drift), 2),
            round(math.degrees(right.camber), 3)) == (-5.81, -4.107)


def test_thick_disc_contact_lies_off_the_wheel_plane_as_predicted():
    """The reference's error model: an ellipsoid of half-thickness h touches h^2 tan(g) / R off."""
    geometry = KingpinGeometry(math.radians(-30.0), math.radians(30.0), 0.03, -0.02, 0.3)
    half_thickness = 1e-3
    deltas = np.radians([-150.0, -60.0, 20.0, 90.0])
    state = MujocoWheel(geometry, disc_half_thickness=half_thickness).solve_many(deltas)
    spin_axis = state.rotation[..., 1]
    off_plane = np.sum((state.contact_point - state.wheel_center) * spin_axis, axis=-1)
    np.testing.assert_allclose(
        -off_plane, half_thickness ** 2 * np.tan(state.camber) / geometry.wheel_radius,
        rtol=1e-4)
    assert np.all(np.abs(off_plane) > 1e-7)


def test_solve_and_solve_many_agree():
    wheel = MujocoWheel(GRID_GEOMETRIES[7])
    deltas = np.radians([[-100.0, 0.0, 35.0], [200.0, -5.0, 361.0]])
    many = wheel.solve_many(deltas)
    assert many.wheel_center.shape == (2, 3, 3)
    assert many.rotation.shape == (2, 3, 3, 3)
    assert many.camber.shape == (2, 3)
    assert many.contact_point.shape == (2, 3, 3)
    assert many.contact_drift.shape == (2, 3)
    for index in np.ndindex(deltas.shape):
        single = wheel.solve(float(deltas[index]))
        assert type(single.camber) is float and type(single.contact_drift) is float
        for field in single._fields:
            np.testing.assert_array_equal(getattr(many, field)[index], getattr(single, field))


@pytest.mark.parametrize('bad_delta', [math.nan, math.inf])
def test_non_finite_delta_is_rejected(bad_delta):
    wheel = MujocoWheel(GRID_GEOMETRIES[0])
    with pytest.raises(ValueError, match='delta must be finite'):
        wheel.solve(bad_delta)
    with pytest.raises(ValueError, match='delta must be finite'):
        wheel.kingpin_moment(bad_delta, (0.0, 0.0, 1.0))


@pytest.mark.parametrize('bad_thickness', [0.0, -1e-3, math.nan])
def test_bad_disc_thickness_is_rejected(bad_thickness):
    with pytest.raises(ValueError, match='disc_half_thickness'):
        MujocoWheel(GRID_GEOMETRIES[0], disc_half_thickness=bad_thickness)


def test_missing_mujoco_says_how_to_install_it(monkeypatch):
    monkeypatch.setitem(sys.modules, 'mujoco', None)
    with pytest.raises(ImportError, match=r'steer_tyre_kinematics\[validation\]'):
        MujocoWheel(GRID_GEOMETRIES[0])
