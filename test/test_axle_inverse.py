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

"""axle.steering_wheel_angle_from_bicycle_angle on a float: its floats-only path."""

import math

import numpy as np
import pytest

from steer_tyre_kinematics.axle import LINKAGES
from steer_tyre_kinematics.axle import solve_axle
from steer_tyre_kinematics.axle import steering_wheel_angle_from_bicycle_angle
from steer_tyre_kinematics.parameters import AXLE_DEFAULTS
from steer_tyre_kinematics.parameters import axle_from_parameters

# The axle's defaults, and a rack with unequal sides and a tilted tie rod.
AXLES = [dict(AXLE_DEFAULTS, linkage=linkage) for linkage in LINKAGES] + [dict(
    AXLE_DEFAULTS, **{'left.caster_angle': -0.15, 'right.lean_angle': -0.1,
                      'left.tie_rod_inner': [-0.15, 0.36, -0.02],
                      'right.tie_rod_outer': [-0.12, -0.7, -0.08]})]


@pytest.mark.parametrize('values', AXLES, ids=['rack', 'ackermann', 'rack, asymmetric'])
def test_float_inverse_agrees_with_the_array_inverse_and_solves_the_axle(values):
    axle = axle_from_parameters(values)
    low, high = axle.bicycle_angle_reach
    targets = np.linspace(low, high, 201).tolist() + [0.0, 1e-9, -0.123456789 * high]
    through_array = steering_wheel_angle_from_bicycle_angle(axle, np.array(targets))
    for target, expected in zip(targets, through_array, strict=True):
        theta = steering_wheel_angle_from_bicycle_angle(axle, target)
        assert isinstance(theta, float)
        assert theta == pytest.approx(expected, rel=1e-13, abs=1e-12), target
        assert solve_axle(axle, theta).bicycle_angle == pytest.approx(target, abs=1e-12)


@pytest.mark.parametrize('linkage', LINKAGES)
def test_float_inverse_beyond_the_reach_is_nan(linkage):
    axle = axle_from_parameters(dict(AXLE_DEFAULTS, linkage=linkage))
    low, high = axle.bicycle_angle_reach
    for psi_b in (high + 1e-6, low - 1e-6, math.nan, math.inf):
        assert math.isnan(steering_wheel_angle_from_bicycle_angle(axle, psi_b))
