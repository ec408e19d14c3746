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

"""
Zero static camber and toe give the numbers of the code before they existed, to the bit.

unmounted_reference.npz holds what reference_values() gave at commit 61c1895, the last one
before static camber and toe (written by running this file there: python
test/test_unmounted_reference.py). The test computes them again with today's code and compares
their bytes (NaN, -0.0 and all): wheel states of the float and the array path, the contact
point alone, kingpin moments, contact frames, the road-wheel inverse and reach, and the axle's
states, torques, inverse and reach for both linkages.
"""

import math
from pathlib import Path
import sys

import numpy as np
import pytest
from steer_tyre_kinematics.axle import road_wheel_rate
from steer_tyre_kinematics.axle import solve_axle
from steer_tyre_kinematics.axle import steering_wheel_angle_from_bicycle_angle
from steer_tyre_kinematics.axle import steering_wheel_torque_at
from steer_tyre_kinematics.kinematics import contact_frame
from steer_tyre_kinematics.kinematics import contact_point_float
from steer_tyre_kinematics.kinematics import kingpin_moment
from steer_tyre_kinematics.kinematics import KingpinGeometry
from steer_tyre_kinematics.kinematics import road_wheel_angle_reach
from steer_tyre_kinematics.kinematics import solve
from steer_tyre_kinematics.kinematics import solve_float
from steer_tyre_kinematics.kinematics import steering_angle_from_road_wheel_angle
from steer_tyre_kinematics.parameters import AXLE_DEFAULTS
from steer_tyre_kinematics.parameters import axle_from_parameters

REFERENCE = Path(__file__).with_name('unmounted_reference.npz')

# (phi, theta, s_a, s_b, R_w): the paper's, its mirror image, a vertical kingpin, steep ones
# (a narrower road-wheel reach), a disc that can lie flat (theta = 45 deg) and random ones.
_RANDOM = np.random.default_rng(30)
GEOMETRIES = [
    (math.radians(-5.0), math.radians(13.0), 0.03, -0.02, 0.3),
    (math.radians(-5.0), math.radians(-13.0), 0.03, 0.02, 0.3),
    (0.0, 0.0, 0.05, -0.04, 0.35),
    (math.radians(-60.0), math.radians(20.0), 0.1, -0.05, 0.3),
    (1.2, -1.4, -0.3, 0.2, 0.5),
    (0.3, math.pi / 4, 0.0, 0.0, 1.0),
    *((*_RANDOM.uniform(-1.5, 1.5, 2), *_RANDOM.uniform(-0.5, 0.5, 2),
       _RANDOM.uniform(0.05, 1.0)) for _ in range(6)),
]
DELTAS = [0.0, -0.0, 1e-9, -0.3, 0.5, 1.0, -2.9, math.pi, -math.pi, 3.5, 7.0, 1e3, math.nan,
          math.inf, *_RANDOM.uniform(-4.0 * math.pi, 4.0 * math.pi, 16)]
PSIS = [0.0, -0.0, 0.2, -0.7, 1.4, -3.0, 3.1, 6.0, -9.0, math.nan, math.inf,
        *_RANDOM.uniform(-2.0 * math.pi, 2.0 * math.pi, 12)]
FORCE, TORQUE = (120.0, -340.0, 4000.0), (3.0, -5.0, 7.0)
AXLES = {'rack': {}, 'ackermann': {'linkage': 'ackermann'},
         'rack_tilted': {'left.caster_angle': -0.2, 'right.caster_angle': -0.15,
                         'left.lean_angle': 0.3, 'right.kingpin_offset_x': 0.05}}
WRENCHES = ((FORCE, TORQUE), ((-50.0, 80.0, 3500.0), None))


def _floats(value):
    """Return the leaves of nested tuples (or an array, or a float) as a float64 array."""
    return np.array(value, dtype=float).reshape(-1)


def _wheel_values(prefix, geometry, values):
    for index, delta in enumerate(DELTAS):
        state = solve_float(geometry, delta)
        for field, value in state._asdict().items():
            values[f'{prefix}float{index}.{field}'] = _floats(value)
        values[f'{prefix}contact{index}'] = _floats(contact_point_float(geometry, delta))
        values[f'{prefix}moment{index}'] = _floats(kingpin_moment(geometry, delta, FORCE, TORQUE))
        values[f'{prefix}frame{index}'] = np.concatenate(
            [_floats(part) for part in contact_frame(state)])
    array = solve(geometry, np.array(DELTAS))
    for field, value in array._asdict().items():
        values[f'{prefix}array.{field}'] = _floats(value)
    values[f'{prefix}array.moment'] = _floats(kingpin_moment(
        geometry, np.array(DELTAS), np.array(FORCE), np.array(TORQUE)))
    values[f'{prefix}array.frame'] = np.concatenate(
        [_floats(part) for part in contact_frame(array)])
    values[f'{prefix}inverse'] = _floats(
        [steering_angle_from_road_wheel_angle(geometry, psi) for psi in PSIS])
    values[f'{prefix}reach'] = _floats(road_wheel_angle_reach(geometry))
    finite = [delta for delta in DELTAS if math.isfinite(delta)]
    values[f'{prefix}rate'] = _floats([road_wheel_rate(geometry, delta) for delta in finite])
    with np.errstate(invalid='ignore'):
        values[f'{prefix}array.rate'] = _floats(road_wheel_rate(geometry, np.array(DELTAS)))
        values[f'{prefix}array.inverse'] = _floats(
            steering_angle_from_road_wheel_angle(geometry, np.array(PSIS)))


def _axle_values(prefix, axle, values):
    low, high = axle.reach
    thetas = [0.0, -0.0, low, high, 0.5 * low, 0.3 * high, 1e-7, math.nan, 2.0 * high,
              *np.linspace(low, high, 9).tolist()]
    for index, theta in enumerate(thetas):
        state = solve_axle(axle, theta)
        for field, value in state._asdict().items():
            if field == 'wheels':
                for side, wheel in zip(('left', 'right'), value):
                    for name, part in wheel._asdict().items():
                        values[f'{prefix}float{index}.{side}.{name}'] = _floats(part)
            else:
                values[f'{prefix}float{index}.{field}'] = _floats(value)
        values[f'{prefix}torque{index}'] = _floats(steering_wheel_torque_at(axle, theta,
                                                                            WRENCHES))
    array = solve_axle(axle, np.array(thetas))
    for field, value in array._asdict().items():
        if field == 'wheels':
            for side, wheel in zip(('left', 'right'), value):
                for name, part in wheel._asdict().items():
                    values[f'{prefix}array.{side}.{name}'] = _floats(part)
        else:
            values[f'{prefix}array.{field}'] = _floats(value)
    values[f'{prefix}reach'] = _floats((*axle.reach, *axle.bicycle_angle_reach))
    psi_low, psi_high = axle.bicycle_angle_reach
    targets = [0.0, psi_low, psi_high, 0.4 * psi_high, 0.7 * psi_low, 2.0]
    values[f'{prefix}inverse'] = _floats(
        [steering_wheel_angle_from_bicycle_angle(axle, psi) for psi in targets])
    values[f'{prefix}array.inverse'] = _floats(
        steering_wheel_angle_from_bicycle_angle(axle, np.array(targets)))


def reference_values():
    """Return {name: float64 array} of every number compared."""
    values = {}
    for index, fields in enumerate(GEOMETRIES):
        _wheel_values(f'wheel{index}.', KingpinGeometry(*fields), values)
    for name, changes in AXLES.items():
        _axle_values(f'axle_{name}.', axle_from_parameters({**AXLE_DEFAULTS, **changes}), values)
    return values


@pytest.fixture(scope='module')
def values():
    return reference_values()


def packed(values):
    """Return values as the three arrays the reference file holds: names, sizes, numbers."""
    names = sorted(values)
    return {'names': np.array(names), 'sizes': np.array([values[name].size for name in names]),
            'numbers': np.concatenate([values[name] for name in names])}


def unpacked(names, sizes, numbers):
    """Return the {name: array} of packed's three arrays."""
    return dict(zip(names.tolist(), np.split(numbers, np.cumsum(sizes)[:-1])))


def test_every_number_is_the_same_to_the_bit(values):
    with np.load(REFERENCE) as reference:
        expected = unpacked(reference['names'], reference['sizes'], reference['numbers'])
    assert sorted(expected) == sorted(values)
    different = [name for name in expected if expected[name].tobytes() != values[name].tobytes()]
    assert not different, different


def test_the_reference_is_not_trivial(values):
    """The comparison covers non-zero, non-NaN numbers of every kind."""
    kinds = {name.split('.', 1)[0].rstrip('0123456789') for name in values}
    assert kinds == {'wheel', 'axle_rack', 'axle_ackermann', 'axle_rack_tilted'}
    finite = np.concatenate(list(values.values()))
    assert np.count_nonzero(np.isfinite(finite) & (finite != 0.0)) > 10_000


if __name__ == '__main__':
    if len(sys.argv) > 1:
        sys.exit('usage: python test/test_unmounted_reference.py (at commit 61c1895 only)')
    np.savez_compressed(REFERENCE, **packed(reference_values()))
