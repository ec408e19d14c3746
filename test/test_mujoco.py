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

import itertools
import math
import sys

import mujoco  # noqa: F401  a missing MuJoCo fails this module rather than skipping it
import numpy as np
import pytest
from steer_tyre_kinematics.kinematics import KingpinGeometry
from steer_tyre_kinematics.kinematics import solve
from steer_tyre_kinematics.mujoco_reference import MujocoWheel

# The hinge pose is MuJoCo's quaternion arithmetic, exact to rounding. The contact point is the
# support point of the flat ellipsoid, off the rim by h^2 tan(gamma) / R_w, 1e-16 m for the
# default h = 1e-8 m; what remains is rounding in the distance query, ~1e-15 m.
POSE_TOLERANCE = 1e-13
"""m and (dimensionless) rotation entries."""
CONTACT_TOLERANCE = 1e-12
"""m for T, rad for gamma and beta."""

GRID_ANGLES_DEG = (-30.0, -5.0, 0.0, 13.0, 30.0)
GRID_OFFSETS = ((0.03, -0.02), (0.03, 0.02), (-0.06, 0.05), (0.0, 0.0))
GRID_GEOMETRIES = [
    KingpinGeometry(math.radians(phi), math.radians(theta), s_a, s_b, 0.3)
    for phi, theta, (s_a, s_b) in itertools.product(GRID_ANGLES_DEG, GRID_ANGLES_DEG,
                                                    GRID_OFFSETS)]
FULL_TURNS = np.radians(np.concatenate([np.arange(-360.0, 360.1, 7.5), [-0.01, 0.01]]))


def geometry_id(geometry):
    return (f'phi{math.degrees(geometry.caster_angle):+.0f}'
            f'_theta{math.degrees(geometry.lean_angle):+.0f}'
            f'_sa{geometry.kingpin_offset_x:+.2f}_sb{geometry.kingpin_offset_y:+.2f}')


@pytest.mark.parametrize('geometry', GRID_GEOMETRIES, ids=geometry_id)
def test_solve_matches_mujoco(geometry):
    reference = MujocoWheel(geometry).solve_many(FULL_TURNS)
    state = solve(geometry, FULL_TURNS)
    np.testing.assert_allclose(state.wheel_center, reference.wheel_center, rtol=0,
                               atol=POSE_TOLERANCE)
    np.testing.assert_allclose(state.rotation, reference.rotation, rtol=0, atol=POSE_TOLERANCE)
    np.testing.assert_allclose(state.contact_point, reference.contact_point, rtol=0,
                               atol=CONTACT_TOLERANCE)
    np.testing.assert_allclose(state.camber, reference.camber, rtol=0, atol=CONTACT_TOLERANCE)
    np.testing.assert_allclose(
        np.angle(np.exp(1j * (state.contact_drift - reference.contact_drift))), 0.0, rtol=0,
        atol=CONTACT_TOLERANCE)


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
    with pytest.raises(ValueError, match='delta must be finite'):
        MujocoWheel(GRID_GEOMETRIES[0]).solve(bad_delta)


@pytest.mark.parametrize('bad_thickness', [0.0, -1e-3, math.nan])
def test_bad_disc_thickness_is_rejected(bad_thickness):
    with pytest.raises(ValueError, match='disc_half_thickness'):
        MujocoWheel(GRID_GEOMETRIES[0], disc_half_thickness=bad_thickness)


def test_missing_mujoco_says_how_to_install_it(monkeypatch):
    monkeypatch.setitem(sys.modules, 'mujoco', None)
    with pytest.raises(ImportError, match=r'steer_tyre_kinematics\[validation\]'):
        MujocoWheel(GRID_GEOMETRIES[0])
