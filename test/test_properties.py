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
Properties of the kinematics core over generated geometries and steering angles (hypothesis).

Geometries span the parameter ranges of parameters.py, with extra weight on the hard corners:
caster or lean near +-1.5 rad, lean at and near +-45 deg, where the disc can lie flat, and
steering angles at and around the flattest one. The properties that hold for any wheel take it
mounted with static camber and toe too (MOUNTED_GEOMETRIES, within +-0.5 rad and often 0); the
paper's closed forms are of the upright, straight wheel. Steering angles lie within +-4 pi. The
profile (test/conftest.py) is 'ci' unless STEER_TYRE_HYPOTHESIS_PROFILE names another: a fixed
number of examples per property, derandomised so that every run tries the same ones.
``pytest --hypothesis-show-statistics test/test_properties.py`` counts the examples tried.

Tolerances are round-off scaled by the size of what is compared; where a quantity is
ill-conditioned near a flat disc (beta, and camber through eq. 15's acos), by its condition
number 1 / cos(gamma) too.
"""

import math
import sys

from brute_force import kingpin_direction
from brute_force import mounted_ground_height
from brute_force import mounting_rotation
from brute_force import rotation_exponential
from hypothesis import event
from hypothesis import given
from hypothesis import strategies as st
import numpy as np
from steer_tyre_kinematics.kinematics import contact_drift
from steer_tyre_kinematics.kinematics import kingpin_moment
from steer_tyre_kinematics.kinematics import KingpinGeometry
from steer_tyre_kinematics.kinematics import paper_camber_eq15
from steer_tyre_kinematics.kinematics import solve
from steer_tyre_kinematics.kinematics import solve_float
from steer_tyre_kinematics.kinematics import steering_angle_from_road_wheel_angle
from steer_tyre_kinematics.parameters import SPECS

EPS = np.finfo(float).eps
ANGLE_LIMIT = SPECS['lean_angle'].maximum
assert SPECS['caster_angle'].maximum == ANGLE_LIMIT == -SPECS['caster_angle'].minimum
OFFSET_LIMIT = SPECS['kingpin_offset_x'].maximum
RADIUS_MIN, RADIUS_MAX = SPECS['wheel_radius'].minimum, SPECS['wheel_radius'].maximum
LOAD_MAX = SPECS['vertical_load'].maximum
DELTA_LIMIT = 4.0 * math.pi


# --- Strategies -------------------------------------------------------------------------------

def signed(magnitudes):
    """Return a strategy of the magnitudes with either sign."""
    return st.tuples(magnitudes, st.booleans()).map(lambda pair: -pair[0] if pair[1] else pair[0])


ANY_ANGLE = st.floats(-ANGLE_LIMIT, ANGLE_LIMIT)
NEAR_LIMIT = signed(st.floats(ANGLE_LIMIT - 1e-3, ANGLE_LIMIT))
# Lean at 45 deg as rounded, an ulp or two off, and slightly off: the disc lies (nearly) flat.
NEAR_45_DEG = signed(st.one_of(
    st.just(math.pi / 4),
    st.integers(-4, 4).map(lambda ulps: math.pi / 4 + ulps * math.ulp(math.pi / 4)),
    st.floats(-1e-6, 1e-6).map(lambda offset: math.pi / 4 + offset)))
CASTER = st.one_of(ANY_ANGLE, ANY_ANGLE, NEAR_LIMIT, st.just(0.0))
LEAN = st.one_of(ANY_ANGLE, ANY_ANGLE, NEAR_LIMIT, NEAR_45_DEG, NEAR_45_DEG, st.just(0.0))
OFFSET = st.one_of(st.floats(-OFFSET_LIMIT, OFFSET_LIMIT), st.just(0.0))
RADIUS = st.one_of(st.floats(RADIUS_MIN, RADIUS_MAX), st.sampled_from([RADIUS_MIN, RADIUS_MAX]))
GEOMETRIES = st.builds(KingpinGeometry, CASTER, LEAN, OFFSET, OFFSET, RADIUS)
STATIC_LIMIT = 0.5
STATIC_ANGLE = st.one_of(st.floats(-STATIC_LIMIT, STATIC_LIMIT),
                         st.floats(-0.1, 0.1), st.just(0.0))
MOUNTED_GEOMETRIES = st.builds(KingpinGeometry, CASTER, LEAN, OFFSET, OFFSET, RADIUS,
                               STATIC_ANGLE, STATIC_ANGLE)


def flattest_angle(geometry):
    """
    Return the steering angle, rad, in (-pi, pi] that brings the spin axis y_w nearest vertical.

    Rotating y_w(0) about u brings it nearest k (or -k) where their components across u line
    up; from the brute-force kingpin direction and mounting, not the core's.
    """
    axis = kingpin_direction(geometry.caster_angle, geometry.lean_angle)
    spin = mounting_rotation(geometry.static_camber, geometry.static_toe)[:, 1]
    up = np.array([0.0, 0.0, 1.0])
    if axis[1] * axis[2] < 0.0:
        up = -up
    across_spin, across_up = spin - (spin @ axis) * axis, up - (up @ axis) * axis
    return math.atan2(np.cross(across_spin, across_up) @ axis, across_spin @ across_up)


@st.composite
def geometries_and_angles(draw, geometries=MOUNTED_GEOMETRIES):
    """Draw (geometry, delta): delta anywhere in +-4 pi, or at or near the flattest angle."""
    geometry = draw(geometries)
    kind = draw(st.sampled_from(['any', 'any', 'flattest', 'near flattest', 'special']))
    if kind == 'any':
        delta = draw(st.floats(-DELTA_LIMIT, DELTA_LIMIT))
    elif kind == 'special':
        delta = draw(st.sampled_from([0.0, -0.0, math.pi, -math.pi, 2 * math.pi, 5e-324, 1e-9]))
    else:
        flattest = flattest_angle(geometry) + 2.0 * math.pi * draw(st.integers(-1, 1))
        offset = 0.0 if kind == 'flattest' else draw(st.one_of(
            st.floats(-1e-3, 1e-3), st.integers(-3, 3).map(lambda ulps: ulps * 4.4e-16)))
        delta = flattest + offset
    event(f'delta: {kind}')
    return geometry, delta


# --- A reference pose independent of the core -------------------------------------------------

def reference_pose(geometry, delta):
    """
    Return (R, W): R = exp(delta [u]x) R0 and W = P - exp(delta [u]x) P, from brute_force.

    u, R0 and the ground's height (the lowest point of the disc as mounted) from brute_force;
    P on that ground at (s_a, s_b).
    """
    axis = kingpin_direction(geometry.caster_angle, geometry.lean_angle)
    (rotation,) = rotation_exponential(axis, [delta])
    ground = np.array([geometry.kingpin_offset_x, geometry.kingpin_offset_y,
                       mounted_ground_height(geometry)])
    mount = mounting_rotation(geometry.static_camber, geometry.static_toe)
    return rotation @ mount, ground - rotation @ ground


def lowest_rim_height(rotation, wheel_center, radius, samples=720):
    """
    Return the lowest z_c of the rim, m: sampled, then refined by golden-section search.

    The rim point at angle t of W is R_w (cos t, 0, sin t); its height is a sinusoid in t, so it
    is unimodal on the bracket of two sample steps around the lowest sample.
    """
    def height(t):
        return wheel_center[2] + radius * (rotation[2, 0] * math.cos(t)
                                           + rotation[2, 2] * math.sin(t))

    step = 2.0 * math.pi / samples
    rim_angles = np.arange(samples) * step
    heights = wheel_center[2] + radius * (rotation[2, 0] * np.cos(rim_angles)
                                          + rotation[2, 2] * np.sin(rim_angles))
    low, high = rim_angles[np.argmin(heights)] - step, rim_angles[np.argmin(heights)] + step
    ratio = (math.sqrt(5.0) - 1.0) / 2.0
    for _ in range(80):
        first, second = high - ratio * (high - low), low + ratio * (high - low)
        if height(first) < height(second):
            high = second
        else:
            low = first
    return min(height(low), height(high), heights.min())


def size_of(geometry):
    """Return |P| + R_w, m: the scale of every position of the wheel."""
    return math.hypot(*geometry.ground_point) + geometry.wheel_radius


def tilt_cosine(geometry, delta):
    """Return cos(gamma) = |(r31, r33)| of the reference pose: small near a flat disc."""
    rotation, _ = reference_pose(geometry, delta)
    return math.hypot(rotation[2, 0], rotation[2, 2])


# --- Properties -------------------------------------------------------------------------------

@given(geometries_and_angles())
def test_rotation_is_proper_orthonormal_and_the_reference_one(case):
    geometry, delta = case
    state = solve_float(geometry, delta)
    rotation = np.array(state.rotation)
    # R is a sum of products of rounded terms: 10 eps is the worst seen over 4 10^5 states.
    np.testing.assert_allclose(rotation @ rotation.T, np.eye(3), rtol=0, atol=16 * EPS)
    assert abs(np.linalg.det(rotation) - 1.0) <= 16 * EPS
    # The steering R R0^T turns about u.
    axis = np.array(geometry.kingpin_axis)
    mount = mounting_rotation(geometry.static_camber, geometry.static_toe)
    np.testing.assert_allclose(rotation @ mount.T @ axis, axis, rtol=0, atol=16 * EPS)
    reference_rotation, reference_center = reference_pose(geometry, delta)
    np.testing.assert_allclose(rotation, reference_rotation, rtol=0, atol=1e-13)
    np.testing.assert_allclose(state.wheel_center, reference_center, rtol=0,
                               atol=1e-13 * size_of(geometry))


@given(geometries_and_angles())
def test_quaternion_is_the_rotation_with_w_nonnegative(case):
    geometry, delta = case
    state = solve_float(geometry, delta)
    x, y, z, w = state.quaternion
    assert w >= 0.0
    assert abs(math.hypot(x, y, z, w) - 1.0) <= 8 * EPS
    from_quaternion = np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
    np.testing.assert_allclose(from_quaternion, state.rotation, rtol=0, atol=16 * EPS)


@given(geometries_and_angles())
def test_contact_point_is_the_lowest_point_of_the_rim(case):
    geometry, delta = case
    radius, scale = geometry.wheel_radius, size_of(geometry)
    state = solve_float(geometry, delta)
    rotation, center = np.array(state.rotation), np.array(state.wheel_center)
    rim_vector = np.array(state.contact_point) - center
    assert abs(np.linalg.norm(rim_vector) - radius) <= 8 * EPS * scale
    assert abs(rim_vector @ rotation[:, 1]) <= 8 * EPS * scale          # in the wheel plane
    reference_rotation, reference_center = reference_pose(geometry, delta)
    lowest = lowest_rim_height(reference_rotation, reference_center, radius)
    assert abs(state.contact_point[2] - lowest) <= 1e-13 * scale
    assert state.jacking_height == geometry.ground_point[2] - state.contact_point[2]
    if geometry.mounting is None:
        assert geometry.ground_point[2] == -radius
    np.testing.assert_allclose(state.original_contact_point, center - radius * rotation[:, 2],
                               rtol=0, atol=8 * EPS * scale)


@given(geometries_and_angles(GEOMETRIES))
def test_drift_and_camber_agree_with_their_closed_forms(case):
    geometry, delta = case
    phi, theta = geometry.caster_angle, geometry.lean_angle
    state = solve_float(geometry, delta)
    r31, r32, r33 = state.rotation[2]
    cosine = math.hypot(r31, r33)
    # Either is an angle of the direction (-r31, r33) of length cos(gamma): an error of eps in
    # the components turns it by eps / cos(gamma).
    drift_error = math.remainder(state.contact_drift - float(contact_drift(phi, theta, delta)),
                                 2.0 * math.pi)
    if cosine > 0.0:
        assert abs(drift_error) <= 16 * EPS / cosine
    assert abs(state.camber - math.asin(max(-1.0, min(1.0, r32)))) <= 16 * EPS / max(
        cosine, math.sqrt(EPS))
    # Eq. (15) is pi/2 - acos(r32 as the paper expands it): acos has the condition number
    # 1 / cos(gamma), and near a flat disc its argument may round past 1 (NaN: undefined).
    with np.errstate(invalid='ignore'):
        printed = float(paper_camber_eq15(phi, theta, delta))
    if math.isnan(printed):
        event('eq. (15) undefined (acos of more than 1 in size)')
        assert cosine < 1e-7
    else:
        assert abs(state.camber - printed) <= 16 * EPS / max(cosine, math.sqrt(EPS))
    assert abs(math.sin(state.camber) - r32) <= 4 * EPS


@given(geometries_and_angles())
def test_float_path_equals_array_path_to_round_off(case):
    """
    solve_float (math.sin) and the array path (numpy's SIMD sin, matmul with FMA).

    They agree to a few eps times the size of each field, not to the bit; beta and T, which
    divide by cos(gamma), to that over cos(gamma).
    """
    geometry, delta = case
    plain = solve(geometry, delta)
    array = solve(geometry, np.array([delta, 0.5 * delta, 0.0]))
    scale = size_of(geometry)
    cosine = tilt_cosine(geometry, delta)
    tolerances = {'wheel_center': scale, 'rotation': 1.0, 'quaternion': 1.0, 'camber': 1.0,
                  'contact_point': scale / cosine, 'contact_drift': 1.0 / cosine,
                  'original_contact_point': scale, 'jacking_height': scale}
    for field, size in tolerances.items():
        value, expected = getattr(array, field)[0], getattr(plain, field)
        if field == 'contact_drift':    # beta = atan2(-r31, r33) jumps at +-pi
            value = expected + math.remainder(value - expected, 2.0 * math.pi)
        np.testing.assert_allclose(value, expected, rtol=0, atol=16 * EPS * size, err_msg=field)


@given(MOUNTED_GEOMETRIES, st.lists(geometries_and_angles().map(lambda case: case[1]),
                                    min_size=1, max_size=40), st.sampled_from([(-1,), (2, -1)]))
def test_solve_into_out_equals_solve_to_the_bit(geometry, deltas, shape):
    if len(deltas) % 2:
        shape = (-1,)
    deltas = np.array(deltas).reshape(shape)
    expected = solve(geometry, deltas)
    out = solve(geometry, np.full(deltas.shape, 0.25))
    state = solve(geometry, deltas, out=out)
    assert state is out
    for field in expected._fields:
        assert getattr(state, field).tobytes() == getattr(expected, field).tobytes(), field


@given(geometries_and_angles(), st.floats(1.0, LOAD_MAX))
def test_vertical_load_moment_is_minus_load_times_jacking_slope(case, load):
    """
    M = -F_z dh/d(delta), against central differences of step 1e-4 rad.

    Their error is step^2 / 6 |h'''| plus round-off eps |h| / step. h = -R_w - z_W + R_w
    cos(gamma), and cos(gamma) = sqrt(1 - r32^2) has a kink where the disc lies flat: its third
    derivative grows as 1 / cos(gamma)^2 near it. Within a few steps of the kink the difference
    quotient straddles it, and only the moment's finiteness is checked (counted as an event).
    """
    geometry, delta = case
    step = 1e-4
    moment = kingpin_moment(geometry, delta, (0.0, 0.0, load))
    assert math.isfinite(moment)
    cosine = min(tilt_cosine(geometry, delta + offset) for offset in (-step, 0.0, step))
    if cosine < 10.0 * step:
        event('vertical load: within 10 steps of a flat disc, identity not checked')
        return
    slope = (solve_float(geometry, delta + step).jacking_height
             - solve_float(geometry, delta - step).jacking_height) / (2.0 * step)
    scale = size_of(geometry)
    tolerance = step ** 2 * (scale + geometry.wheel_radius / cosine ** 2) + 8 * EPS * scale / step
    assert abs(moment / load + slope) <= tolerance


VECTOR = st.tuples(*[st.floats(-LOAD_MAX, LOAD_MAX)] * 3)


@given(geometries_and_angles(), VECTOR, VECTOR)
def test_moment_of_a_wrench_is_its_power_about_the_axis(case, force, torque):
    """M = F . (u x (T - P)) + tau . u: the velocity of the material point at T about the axis."""
    geometry, delta = case
    axis = kingpin_direction(geometry.caster_angle, geometry.lean_angle)
    lever = np.array(solve_float(geometry, delta).contact_point) - geometry.ground_point
    expected = np.array(force) @ np.cross(axis, lever) + np.array(torque) @ axis
    moment = kingpin_moment(geometry, delta, force, torque)
    # T - P loses the digits of T and P it cancels: size it by |T| + |P|, not |T - P|. hypot,
    # not a sum of squares, which underflows; below the smallest normal float, absolute error.
    size = math.hypot(*force) * 2.0 * size_of(geometry) + math.hypot(*torque)
    size += sys.float_info.min
    assert abs(moment - expected) <= 16 * EPS * size
    array_moment = kingpin_moment(geometry, np.array([delta]), np.array([force]),
                                  np.array([torque]))
    assert abs(array_moment[0] - expected) <= 16 * EPS * size


@given(MOUNTED_GEOMETRIES, st.sampled_from([0.0, -0.0]))
def test_jacking_height_at_zero_steering_is_zero(geometry, zero):
    """At delta = 0, T is T0, the lowest point of the disc as mounted, and h = 0 exactly."""
    assert solve_float(geometry, zero).jacking_height == 0.0
    assert solve(geometry, np.array([zero])).jacking_height[0] == 0.0
    state = solve_float(geometry, zero)
    np.testing.assert_array_equal(state.contact_point, state.original_contact_point)
    assert state.contact_drift == 0.0
    if geometry.mounting is None:
        np.testing.assert_array_equal(state.contact_point, (0.0, 0.0, -geometry.wheel_radius))
    else:
        mount = mounting_rotation(geometry.static_camber, geometry.static_toe)
        np.testing.assert_allclose(state.contact_point, -geometry.wheel_radius * mount[:, 2],
                                   rtol=0, atol=4 * EPS * geometry.wheel_radius)


@given(MOUNTED_GEOMETRIES)
def test_static_angles_are_the_totals_at_zero_steering(geometry):
    """camber(0) = gamma0, psi(0) = tau0, and its inverse 0 (to eps over d(psi)/d(delta) = u3)."""
    state = solve_float(geometry, 0.0)
    assert abs(state.camber - geometry.static_camber) <= 2 * EPS
    assert abs(state.road_wheel_angle - geometry.static_toe) <= 2 * EPS
    assert abs(steering_angle_from_road_wheel_angle(geometry, geometry.static_toe)) <= \
        8 * EPS / geometry.kingpin_axis[2]


@given(MOUNTED_GEOMETRIES, st.floats(-1.0, 1.0))
def test_road_wheel_angle_round_trips_through_its_inverse(geometry, fraction):
    """
    The round trip delta -> psi -> delta on the branch through 0, where psi is not flat in delta.

    For a full turn the inverse gives delta within a half turn of psi - tau0: delta mod 2 pi.
    """
    low, high = geometry._road_wheel_terms.branch
    delta = fraction * min(-low, high, math.pi) * (1.0 - 1e-3)
    psi = solve_float(geometry, delta).road_wheel_angle
    back = steering_angle_from_road_wheel_angle(geometry, psi)
    assert abs(math.remainder(solve_float(geometry, back).road_wheel_angle - psi,
                              2.0 * math.pi)) <= 1e-12
    step = 1e-6
    slope = (solve_float(geometry, delta + step).road_wheel_angle
             - solve_float(geometry, delta - step).road_wheel_angle) / (2.0 * step)
    if abs(slope) > 0.05:
        error = back - delta
        if geometry._road_wheel_terms.full_turn:
            error = math.remainder(error, 2.0 * math.pi)
        assert abs(error) <= 1e-12 / abs(slope) + 1e-13
