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
Exact kinematics of a road wheel steered about a tilted kingpin axis.

The model is Vo, Le, Marzbani and Jazar, "Homogeneous Transformation and Kinematics of a Steering
Tyre"; equation numbers below are the paper's.

Frames (REP-103 axes, x forward, y left, z up):

* C is fixed to the car at the centre of the unsteered wheel.
* W is fixed to the wheel centre and follows the steering, not the spin. The wheel plane is the
  x_w z_w plane, y_w is the spin axis (pointing left). At delta = 0, W is the wheel as mounted:
  its origin is C's, x_w is horizontal and forward at the static toe tau0 from x_c, the spin
  axis y_w is tilted up by the static camber gamma0, z_w = x_w x y_w; its rotation in C is
  R0 = Rz(tau0) Rx(gamma0). W(delta) is the steering joint's rotation of it, R(u, delta) R0
  (eq. 5 times R0). With gamma0 = tau0 = 0, the paper's upright, straight wheel, W and C
  coincide at delta = 0.
* The ground is the plane through the lowest point of the wheel at delta = 0, z_c =
  -R_w cos(gamma0) (z_c = -R_w for an upright wheel); P, where the kingpin meets it, is
  (s_a, s_b, -R_w cos(gamma0)) (eq. 3).

Sign conventions:

* caster angle phi (rad): rotation of the kingpin about y_c; phi < 0 tilts the top of the kingpin
  rearwards (the paper's example, phi = -5 deg, is ordinary positive caster with trail).
* lean angle theta (rad): rotation of the kingpin about x_c; theta > 0 tilts the top of the kingpin
  towards -y (inwards for a left wheel, the paper's example theta = 13 deg).
* steering angle delta (rad): right-handed rotation about the kingpin unit vector u, which points
  up; delta > 0 steers left.
* camber gamma (rad): gamma = asin(j . K), positive when the spin axis y_w points upwards, i.e. a
  right-handed rotation of the wheel plane about x: the top of the wheel leans towards -y. A
  total: gamma(0) = gamma0, the static camber.
* contact drift beta (rad): signed angle in the wheel plane from the original contact point T0 to
  the contact point T, positive where T lies towards +x_w.
* road-wheel angle psi (rad): the heading of the wheel in the ground plane, the angle about z_c
  from x_c to the projection of x_w, psi = atan2(r21, r11); positive left, a total: psi(0) =
  tau0, the static toe (0 for a straight wheel, where dpsi/ddelta = u3 > 0 at delta = 0). What
  vehicle stacks call the steering (tire) angle.
* static camber gamma0 and static toe tau0 (rad, |.| < pi/2): the camber and the road-wheel angle
  of the wheel as mounted, at delta = 0; the mirror-image (right) wheel has both negated.
* jacking height h (m): h = -R_w cos(gamma0) - z_T, how far frame C (the body at this wheel) must
  rise for the steered wheel's lowest point to stay on the ground; positive: the body rises.
  h(0) = 0: contact drift and jacking are measured from the contact point at delta = 0.
* kingpin moment M (N m): moment about the kingpin axis of the ground's force and couple on the
  tyre at T, right-handed about u: positive turns the wheel towards positive delta (left).

All functions take delta as a Python float or as a numpy array of any shape; fields of the result
have the shape of delta followed by their own. A float gives floats and costs no numpy call per
scalar operation. A non-finite delta gives NaN.
"""

from dataclasses import dataclass
from functools import cached_property
import itertools
import math
from typing import NamedTuple

import numpy as np

# Angles the array path solves at a time, with 18 scratch rows of 128 kB that stay in cache;
# measured on 10^6 angles, 8192 and 32768 are about 4 % slower, 4096 and 65536 10 to 20 %.
_CHUNK = 16384


@dataclass(frozen=True)
class KingpinGeometry:
    """
    Kingpin (steering axis) geometry of one wheel; immutable and validated.

    Attributes
    ----------
    caster_angle : float
        phi, rad, about y_c; |phi| < pi/2.
    lean_angle : float
        theta, rad, about x_c; |theta| < pi/2.
    kingpin_offset_x : float
        s_a, m: x_c of P, where the kingpin axis meets the ground (eq. 3).
    kingpin_offset_y : float
        s_b, m: y_c of P.
    wheel_radius : float
        R_w, m, > 0: radius of the rigid wheel disc; the ground is at z_c = -R_w cos(gamma0).
    static_camber : float
        gamma0, rad, |gamma0| < pi/2: the camber at delta = 0, positive with the spin axis
        y_w pointing up (the top of the wheel towards -y); 0: upright.
    static_toe : float
        tau0, rad, |tau0| < pi/2: the road-wheel angle at delta = 0, positive with x_w turned
        left (towards +y); 0: straight ahead.

    """

    caster_angle: float
    lean_angle: float
    kingpin_offset_x: float
    kingpin_offset_y: float
    wheel_radius: float
    static_camber: float = 0.0
    static_toe: float = 0.0

    def __post_init__(self):
        for name in ('caster_angle', 'lean_angle', 'kingpin_offset_x', 'kingpin_offset_y',
                     'wheel_radius', 'static_camber', 'static_toe'):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise ValueError(f'{name} must be a real number, got {value!r}')
            if not math.isfinite(value):
                raise ValueError(f'{name} must be finite, got {value!r}')
            object.__setattr__(self, name, float(value))
        for name in ('caster_angle', 'lean_angle', 'static_camber', 'static_toe'):
            if not abs(getattr(self, name)) < math.pi / 2:
                raise ValueError(
                    f'{name} must lie in (-pi/2, pi/2) rad, got {getattr(self, name)!r}')
        if not self.wheel_radius > 0.0:
            raise ValueError(f'wheel_radius must be > 0 m, got {self.wheel_radius!r}')

    @cached_property
    def kingpin_axis(self):
        """Kingpin unit vector u in C, pointing up, as floats (u1, u2, u3) (eq. 2)."""
        return tuple(float(c) for c in kingpin_axis(self.caster_angle, self.lean_angle))

    @cached_property
    def ground_point(self):
        """
        P = (s_a, s_b, -R_w cos(gamma0)), m, in C: where the kingpin axis meets the ground (eq. 3).

        The ground is the plane through the lowest point of the wheel as mounted (delta = 0),
        z_c = -R_w cos(gamma0); -R_w for an upright wheel.
        """
        return (self.kingpin_offset_x, self.kingpin_offset_y,
                -self.wheel_radius * math.cos(self.static_camber))

    @cached_property
    def mounting(self):
        """
        Return the Mounting of the wheel on the knuckle, or None for an upright, straight wheel.

        Its rotation R0 = Rz(tau0) Rx(gamma0) is W at delta = 0 in C.
        """
        if self.static_camber == 0.0 and self.static_toe == 0.0:
            return None
        return wheel_mounting(self.static_camber, self.static_toe)

    @cached_property
    def _road_wheel_terms(self):
        """Return the _RoadWheelTerms of this geometry, for the inverse of the road-wheel angle."""
        return _road_wheel_terms(self.kingpin_axis, self.static_toe)

    @cached_property
    def _terms(self):
        """Return the _SteeringTerms of this geometry, which solve uses for every angle."""
        return _steering_terms(self.kingpin_axis, self.ground_point, self.wheel_radius,
                               mounting=self.mounting)


class Mounting(NamedTuple):
    """The rotation R0 = Rz(tau0) Rx(gamma0) of W at delta = 0 in C: the wheel as mounted."""

    rotation: tuple
    """R0 as its three rows of floats: its columns are x_w, y_w and z_w at delta = 0, in C."""
    quaternion: tuple
    """q0, the same rotation as (x, y, z, w), w > 0."""


def wheel_mounting(static_camber, static_toe):
    """
    Return the Mounting of static camber gamma0 and static toe tau0 (rad).

    x_w = (cos tau0, sin tau0, 0), y_w = (-sin tau0 cos gamma0, cos tau0 cos gamma0,
    sin gamma0), z_w = x_w x y_w; q0 = q_z(tau0) q_x(gamma0).
    """
    sin_c, cos_c = math.sin(static_camber), math.cos(static_camber)
    sin_t, cos_t = math.sin(static_toe), math.cos(static_toe)
    half_sin_c, half_cos_c = math.sin(0.5 * static_camber), math.cos(0.5 * static_camber)
    half_sin_t, half_cos_t = math.sin(0.5 * static_toe), math.cos(0.5 * static_toe)
    return Mounting(
        ((cos_t, -sin_t * cos_c, sin_t * sin_c),
         (sin_t, cos_t * cos_c, -cos_t * sin_c),
         (0.0, sin_c, cos_c)),
        quaternion_product((0.0, 0.0, half_sin_t, half_cos_t), (half_sin_c, 0.0, 0.0, half_cos_c)))


def _vector(name, value):
    """Return value as a tuple of 3 finite floats, or raise ValueError naming the field."""
    try:
        components = tuple(value)
    except TypeError:
        raise ValueError(f'{name} must be 3 real numbers (x, y, z) in m, got {value!r}') from None
    if len(components) != 3 or not all(
            isinstance(c, (int, float)) and not isinstance(c, bool) for c in components):
        raise ValueError(f'{name} must be 3 real numbers (x, y, z) in m, got {value!r}')
    if not all(math.isfinite(c) for c in components):
        raise ValueError(f'{name} must be finite, got {value!r}')
    return tuple(float(c) for c in components)


class PlacedTerms:
    """
    What solve and the moments read of a kingpin placed in another frame, positions in it.

    The base of PlacedKingpin and axle.AxleSide, which hold ``kingpin`` (a KingpinGeometry in its
    frame C) and ``origin`` ((x, y, z), m: C's origin in the frame the positions are wanted in,
    with C's axes). Each is cached, as the kingpin's: it is read per input, at an attribute's
    cost.
    """

    @cached_property
    def kingpin_axis(self):
        """Kingpin unit vector u, the same as in C (eq. 2)."""
        return self.kingpin.kingpin_axis

    @cached_property
    def wheel_radius(self):
        """R_w, m."""
        return self.kingpin.wheel_radius

    @cached_property
    def ground_point(self):
        """P, m, in the placed frame: C's ground_point plus origin (eq. 3)."""
        return tuple(p + o for p, o in zip(self.kingpin.ground_point, self.origin))

    @cached_property
    def _road_wheel_terms(self):
        """Return the kingpin's _RoadWheelTerms: the road-wheel angle is the same in any frame."""
        return self.kingpin._road_wheel_terms

    @cached_property
    def _terms(self):
        """Return the kingpin's _SteeringTerms, positions in the placed frame."""
        kingpin = self.kingpin
        return _steering_terms(kingpin.kingpin_axis, kingpin.ground_point, kingpin.wheel_radius,
                               self.origin, kingpin.mounting)


@dataclass(frozen=True)
class PlacedKingpin(PlacedTerms):
    """
    A wheel's KingpinGeometry placed in another frame, such as a URDF's base frame B.

    The frame has C's axes and C's origin at ``origin``; everything that takes a KingpinGeometry
    (solve, solve_float, kingpin_moment_at, the road-wheel inverse, the markers) takes this, and
    gives every position (W, T, T0, P, the ground of the jacking height) in that frame. Angles
    are the same in both frames.

    Attributes
    ----------
    kingpin : KingpinGeometry
        phi, theta, s_a, s_b, R_w and the static camber and toe of the wheel, in its frame C.
    origin : tuple
        (x, y, z), m: C's origin in the frame the positions are wanted in.

    """

    kingpin: KingpinGeometry
    origin: tuple

    def __post_init__(self):
        if not isinstance(self.kingpin, KingpinGeometry):
            raise ValueError(f'kingpin must be a KingpinGeometry, got '
                             f'{type(self.kingpin).__name__}')
        object.__setattr__(self, 'origin', _vector('origin', self.origin))


class WheelState(NamedTuple):
    """Kinematic state of the steered wheel; every vector is expressed in C, in m."""

    wheel_center: np.ndarray
    """(..., 3): origin of W, d_P - R d_P (eq. 9)."""
    rotation: np.ndarray
    """(..., 3, 3): R(u, delta) R0, maps W coordinates to C (eq. 5; R0 = I for an upright,
    straight wheel)."""
    quaternion: np.ndarray
    """(..., 4): the same rotation as (x, y, z, w), w >= 0."""
    camber: object
    """gamma, rad: asin(j . K) (eqs. 13-14), gamma0 at delta = 0; float or array of delta's
    shape."""
    contact_point: np.ndarray
    """(..., 3): T, the lowest point of the wheel rim."""
    contact_drift: object
    """beta, rad: angle in the wheel plane from T0 to T, positive towards +x_w."""
    original_contact_point: np.ndarray
    """(..., 3): T0, the rim point (0, 0, -R_w) of W (eqs. 16-17)."""
    jacking_height: object
    """h, m: -R_w cos(gamma0) - z_T, the rise of frame C that keeps T on the ground; positive:
    body rises."""
    road_wheel_angle: object
    """psi, rad, in (-pi, pi]: atan2(r21, r11), the heading of x_w in the ground plane; tau0 at
    delta = 0."""


# The shape of each WheelState field after delta's own, in field order.
_FIELD_SHAPES = ((3,), (3, 3), (4,), (), (3,), (), (3,), (), ())


def kingpin_axis(caster_angle, lean_angle):
    """
    Return the kingpin unit vector u = (u1, u2, u3) in C (eq. 2).

    u is the direction of n_pi x n_L, the intersection of the caster and lean planes (eq. 1), and
    points up (u3 > 0) for |phi|, |theta| < pi/2. Angles phi and theta in rad, floats or arrays.
    """
    sin_phi, cos_phi = np.sin(caster_angle), np.cos(caster_angle)
    sin_theta, cos_theta = np.sin(lean_angle), np.cos(lean_angle)
    norm = np.sqrt(cos_phi ** 2 + cos_theta ** 2 * sin_phi ** 2)
    return (cos_theta * sin_phi / norm, -sin_theta * cos_phi / norm, cos_theta * cos_phi / norm)


class _SteeringTerms(NamedTuple):
    """
    Constants of one geometry that reduce solve to a few products per steering angle.

    With s = sin(delta/2) and c = cos(delta/2), eq. (5) reads R(u, delta) = I + 2 s c [u]x +
    2 s^2 [u]x^2 (sin(delta) = 2 s c, vers(delta) = 2 s^2, [u]x^2 = u u^T - I), and eq. (9) reads
    W = 2 s^2 (P - (u . P) u) - 2 s c (u x P). R = R(u, delta) R0, W and T0 = W - R_w R k are
    thus sums of the terms ss = s^2, sc = s c and 1 times constants: (ss, sc, 1) @ linear.
    """

    linear: np.ndarray
    """(3, 15): r11, r12, ..., r33 of R (row-major, eq. 5), W (eq. 9), T0 (eqs. 16-17)."""
    linear_rows: tuple
    """The 15 columns of linear as (ss, sc, 1) coefficient triples of floats."""
    contact_rows: tuple
    """Those of r11, r21, r31, r13, r23, r33 and W: what contact_point_float reads."""
    contact_point: np.ndarray
    """(9, 3): T = W + a (r11, r21, r31) - b (r13, r23, r33), a = R_w sin(beta), b = R_w cos(beta),
    as (ss, sc, 1, a ss, a sc, a, b ss, b sc, b) @ contact_point."""
    quaternion: np.ndarray
    """(2, 4): (x, y, z, w) = (sign(c) s, |c|) @ quaternion: q(u, delta) q0, of either sign."""
    quaternion_rows: tuple
    """quaternion's two rows as tuples of floats."""
    ground_height: float
    """z of the ground, m, where the positions are wanted (C's -R_w cos(gamma0) + its origin's z),
    from which the jacking height is measured."""
    mounted: bool
    """Whether R0 is not the identity: a quaternion's w can then be negative, and rows 1 and 3 of
    R have 1-terms (with R0 = I, 0 and (0, 0, 1))."""


# The columns of _SteeringTerms.linear that contact_point_float reads: r11, r21, r31, r13, r23,
# r33 and W.
_CONTACT_COLUMNS = (0, 3, 6, 2, 5, 8, 9, 10, 11)


def _steering_terms(axis, ground_point, radius, origin=(0.0, 0.0, 0.0), mounting=None):
    """
    Return the _SteeringTerms of the kingpin unit vector u, P (m, in C) and R_w (m).

    origin: where C's origin lies, m, in the frame the positions are wanted in (C itself by
    default; the axle's frame A for one of its wheels). mounting: the wheel's Mounting on the
    knuckle, None for R0 = I. Each rotation term of eq. (5) is then right-multiplied by R0 and
    the quaternion's by q0 (q(u, delta) q0 is linear in q(u, delta)); W does not depend on R0.
    """
    u, p = np.array(axis), np.array(ground_point)
    skew = np.array([[0.0, -u[2], u[1]], [u[2], 0.0, -u[0]], [-u[1], u[0], 0.0]])
    rotation = np.stack([2.0 * (np.outer(u, u) - np.eye(3)), 2.0 * skew, np.eye(3)])
    quaternion = np.array([[*u, 0.0], [0.0, 0.0, 0.0, 1.0]])
    if mounting is not None:
        rotation = rotation @ np.array(mounting.rotation)
        quaternion = np.array([quaternion_product(row, mounting.quaternion)
                               for row in quaternion.tolist()])
    rotation = rotation.reshape(3, 9)
    wheel_center = np.stack([2.0 * (p - (u @ p) * u), -2.0 * (skew @ p), np.array(origin)])
    original_contact_point = wheel_center - radius * rotation[:, 2::3]
    linear = np.concatenate([rotation, wheel_center, original_contact_point], axis=1)
    linear_rows = tuple(map(tuple, linear.T.tolist()))
    return _SteeringTerms(
        linear, linear_rows, tuple(linear_rows[index] for index in _CONTACT_COLUMNS),
        np.concatenate([wheel_center, rotation[:, 0::3], -rotation[:, 2::3]]), quaternion,
        tuple(map(tuple, quaternion.tolist())), float(origin[2]) + float(ground_point[2]),
        mounting is not None)


def quaternion_product(a, b):
    """Return the quaternion a b, both (x, y, z, w): the rotation b, then a."""
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return (aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
            aw * bw - ax * bx - ay * by - az * bz)


def solve(geometry, delta, *, out=None):
    """
    Return the WheelState of the wheel steered by delta about the kingpin.

    geometry: KingpinGeometry. delta: rad, float or array of any shape, right-handed about u
    (positive steers left). The state is computed from the homogeneous transformation
    C_T_W = [R(u, delta), d_P - R d_P; 0 1] (eqs. 4-5) and the rigid rim of the wheel disc.

    out: None, or a WheelState of writeable C-contiguous float64 arrays of exactly the shapes
    solve returns for this delta, typically an earlier result for an array of the same shape.
    solve then writes the state into those arrays and returns out itself, so the result aliases
    the buffers and the next call with the same out overwrites it. Use it for lookup tables
    refilled in place and repeated sweeps of one size: it saves allocating and first touching the
    outputs (a fifth of the time on 10^6 angles), and the numbers are the same to the bit. out is
    checked whole before anything is written; a field of the wrong type, dtype, shape or layout,
    read-only or sharing memory with another field raises ValueError naming it. A delta sharing
    memory with out is read before it is overwritten. For a 0-d delta every field of out is an
    array, camber and contact_drift 0-d ones, and stay so in the result (without out they are
    numpy scalars, so an earlier 0-d result cannot serve as out). A Python float delta takes no
    out (TypeError): it gives floats, which cannot be written in place.
    """
    if isinstance(delta, (int, float)):
        if out is not None:
            raise TypeError('solve: out= needs an array delta; a float delta gives floats '
                            '(pass np.array(delta) to solve into 0-d arrays)')
        return WheelState(*(np.array(field) if isinstance(field, tuple) else field
                            for field in solve_float(geometry, delta)))
    delta = np.asarray(delta, dtype=float)
    if out is not None:
        _check_out(out, delta.shape)
        if any(np.may_share_memory(delta, field) for field in out):
            delta = delta.copy()
    return _solve_array(geometry, delta, out)


def solve_float(geometry, delta):
    """
    Return the WheelState for one float delta, rad, as Python floats, without numpy.

    The numbers are solve()'s; the vector fields are tuples of floats and the rotation a tuple of
    its three rows, which is what a per-message caller (the node) fills messages from.
    """
    delta = float(delta) if math.isfinite(delta) else math.nan
    s, c = math.sin(0.5 * delta), math.cos(0.5 * delta)
    ss, sc = s * s, s * c
    terms = geometry._terms
    linear = [a * ss + b * sc + i for a, b, i in terms.linear_rows]
    r11, r12, r13, r21, r22, r23, r31, r32, r33, w_x, w_y, w_z = linear[:12]
    original = tuple(linear[12:])
    n = math.sqrt(r31 * r31 + r33 * r33)   # cos(gamma) (eqs. 13-14)
    mounted = terms.mounted
    if n != 0.0:
        contact = _lowest_rim_point(mounted, geometry.wheel_radius, n, w_x, w_y, w_z, r11, r21,
                                    r31, r13, r23, r33)
    else:
        contact = original          # a disc lying flat (|theta| = 45 deg): beta = 0, T = T0
    q_xyz = math.copysign(s, sc)    # sign(c) s: the quaternion's sign makes w >= 0
    if mounted:
        quaternion = _mounted_quaternion(terms.quaternion_rows, q_xyz, abs(c))
    else:
        u1, u2, u3 = geometry.kingpin_axis
        quaternion = (u1 * q_xyz, u2 * q_xyz, u3 * q_xyz, abs(c))
    return WheelState((w_x, w_y, w_z), ((r11, r12, r13), (r21, r22, r23), (r31, r32, r33)),
                      quaternion, math.atan2(r32, n), contact, math.atan2(-r31, r33), original,
                      terms.ground_height - contact[2], math.atan2(r21, r11))


def _mounted_quaternion(rows, q_xyz, q_w):
    """Return (x, y, z, w) = (q_xyz, q_w) @ rows, w >= 0: q(u, delta) q0 of a float delta."""
    (x1, y1, z1, w1), (x2, y2, z2, w2) = rows
    x, y, z, w = q_xyz * x1 + q_w * x2, q_xyz * y1 + q_w * y2, q_xyz * z1 + q_w * z2, \
        q_xyz * w1 + q_w * w2
    if w < 0.0:
        return (-x, -y, -z, -w)
    return (x, y, z, w)


def contact_point_float(geometry, delta):
    """
    Return T, m, in C: solve_float's contact_point alone, for one float delta (rad).

    A tuple of floats, without numpy: the lowest rim point from W and the columns 1 and 3 of R
    (nine of solve_float's fifteen terms), for a caller that needs T only, as the kingpin moment
    of a wheel load does (kingpin_moment_at). NaN for a non-finite delta.
    """
    delta = float(delta) if math.isfinite(delta) else math.nan
    s, c = math.sin(0.5 * delta), math.cos(0.5 * delta)
    ss, sc = s * s, s * c
    r11, r21, r31, r13, r23, r33, w_x, w_y, w_z = [
        a * ss + b * sc + i for a, b, i in geometry._terms.contact_rows]
    n = math.sqrt(r31 * r31 + r33 * r33)
    if n == 0.0:    # a disc lying flat: T = T0
        return solve_float(geometry, delta).contact_point
    return _lowest_rim_point(geometry._terms.mounted, geometry.wheel_radius, n, w_x, w_y, w_z,
                             r11, r21, r31, r13, r23, r33)


def _lowest_rim_point(mounted, radius, n, w_x, w_y, w_z, r11, r21, r31, r13, r23, r33):
    """
    Return T, m: the lowest point of the rim of radius R_w (m) of a float state, n != 0.

    n = sqrt(r31^2 + r33^2) = cos(gamma), as row 3 of R is a unit vector (eqs. 13-14). The rim
    point W + R_w (sin(b) i - cos(b) k) is lowest at sin(b) = -r31 / n, cos(b) = r33 / n. For a
    mounted wheel (mounted: R0 != I) these are formed before they are scaled by R_w, so that at
    delta = 0 (r31 = 0, r33 = n) T is T0 to the bit and the jacking height 0.
    """
    if mounted:
        a, b = radius * (-r31 / n), radius * (r33 / n)
    else:
        ratio = radius / n
        a, b = ratio * -r31, ratio * r33
    return (w_x + a * r11 - b * r13, w_y + a * r21 - b * r23, w_z + a * r31 - b * r33)


def _check_out(out, shape):
    """Raise unless out is a WheelState solve can write the state of a delta of shape into."""
    if not isinstance(out, WheelState):
        raise TypeError(f'solve: out must be a WheelState or None, got {type(out).__name__}')
    for name, field, own in zip(WheelState._fields, out, _FIELD_SHAPES):
        expected = shape + own
        if not isinstance(field, np.ndarray):
            problem = f'a {type(field).__name__}'
        elif field.dtype != np.float64:
            problem = f'an array of dtype {field.dtype}'
        elif field.shape != expected:
            problem = f'an array of shape {field.shape}'
        elif not field.flags.c_contiguous:
            problem = 'an array that is not C-contiguous'
        elif not field.flags.writeable:
            problem = 'a read-only array'
        else:
            continue
        raise ValueError(f'solve: out.{name} must be a writeable C-contiguous float64 array of '
                         f'shape {expected}, got {problem}')
    for first, second in itertools.combinations(range(len(out)), 2):
        if np.may_share_memory(out[first], out[second]):
            raise ValueError(f'solve: out.{WheelState._fields[first]} and '
                             f'out.{WheelState._fields[second]} share memory')


def _solve_array(geometry, delta, out=None):
    """Return the WheelState for a float array delta, rad, _CHUNK angles at a time, into out."""
    flat = delta.reshape(-1)
    count = flat.size
    if out is None:
        state = [np.empty((count, *own)) for own in _FIELD_SHAPES]
    else:
        state = [field.reshape(count, *own) for field, own in zip(out, _FIELD_SHAPES)]
    rows = _chunk_rows(count)
    with np.errstate(invalid='ignore', divide='ignore'):
        for start in range(0, count, _CHUNK):
            stop = min(start + _CHUNK, count)
            _solve_chunk(geometry._terms, geometry.wheel_radius, flat[start:stop],
                         rows[:, :stop - start], [field[start:stop] for field in state])
    if out is not None:
        return out
    state = WheelState(*(field.reshape(delta.shape + field.shape[1:]) for field in state))
    if delta.ndim == 0:
        return state._replace(camber=state.camber[()], contact_drift=state.contact_drift[()],
                              jacking_height=state.jacking_height[()],
                              road_wheel_angle=state.road_wheel_angle[()])
    return state


def _chunk_rows(count):
    """Return _solve_chunk's scratch rows for count angles (at most _CHUNK), the term 1 set."""
    rows = np.empty((18, min(count, _CHUNK)))
    rows[2] = 1.0
    return rows


def _solve_chunk(terms, radius, delta, rows, out, cosine_sine=None):
    """
    Solve delta, rad, into out (slices of the fields); rows: _chunk_rows' first len(delta) columns.

    With cosine_sine = (cos(delta), sin(delta)) the half-angle terms come from them:
    s^2 = (1 - cos(delta)) / 2, s c = sin(delta) / 2, |c| = sqrt((1 + cos(delta)) / 2) and
    sign(c) s = s c / |c|, for |delta| < pi.
    """
    ss, sc, _, a_ss, a_sc, a, b_ss, b_sc, b, q_xyz, q_w, neg_r31, r32, r33, s, c, n, tmp = rows
    wheel_center, rotation, quaternion, camber, contact, drift, original, jacking, heading = out
    if cosine_sine is None:
        np.multiply(delta, 0.5, out=tmp)
        np.sin(tmp, out=s)
        np.cos(tmp, out=c)
        np.multiply(s, s, out=ss)
        np.multiply(s, c, out=sc)
        np.copysign(s, sc, out=q_xyz)
        np.abs(c, out=q_w)
    else:
        cosine, sine = cosine_sine
        np.multiply(cosine, -0.5, out=ss)
        np.add(ss, 0.5, out=ss)
        np.multiply(sine, 0.5, out=sc)
        np.subtract(1.0, ss, out=q_w)
        np.sqrt(q_w, out=q_w)
        np.divide(sc, q_w, out=q_xyz)
    # One (m, 3) @ (3, k) product per field writes its rows in place: no (m, 3, 3) broadcasting.
    linear = rows[:3].T
    np.matmul(linear, terms.linear[:, :9], out=rotation.reshape(-1, 9))
    np.matmul(linear, terms.linear[:, 9:12], out=wheel_center)
    np.matmul(linear, terms.linear[:, 12:], out=original)
    np.arctan2(rotation[:, 1, 0], rotation[:, 0, 0], out=heading)

    # Row 3 of R again, term by term as the float path forms it: beta and T divide by n, which
    # is small near a flat disc, so both paths must agree on it to the last bit. With R0 = I its
    # 1-terms are (0, 0, 1) and r33 has no sc-term.
    (a31, a32, a33), (b31, b32, b33), (i31, i32, i33) = terms.linear[:, 6:9]
    if terms.mounted:
        np.multiply(ss, a31, out=neg_r31)
        np.multiply(sc, b31, out=tmp)
        np.add(neg_r31, tmp, out=neg_r31)
        np.add(neg_r31, i31, out=neg_r31)
        np.negative(neg_r31, out=neg_r31)
    else:
        np.multiply(ss, -a31, out=neg_r31)
        np.multiply(sc, -b31, out=tmp)
        np.add(neg_r31, tmp, out=neg_r31)
    np.multiply(ss, a32, out=r32)
    np.multiply(sc, b32, out=tmp)
    np.add(r32, tmp, out=r32)
    np.multiply(ss, a33, out=r33)
    if terms.mounted:
        np.add(r32, i32, out=r32)
        np.multiply(sc, b33, out=tmp)
        np.add(r33, tmp, out=r33)
    np.add(r33, i33, out=r33)
    np.multiply(neg_r31, neg_r31, out=n)
    np.multiply(r33, r33, out=tmp)
    np.add(n, tmp, out=n)
    np.sqrt(n, out=n)
    np.arctan2(r32, n, out=camber)
    np.arctan2(neg_r31, r33, out=drift)

    # n is 0 for a disc lying flat and NaN for a non-finite delta; both are rare.
    unusual = not n.min() > 0.0
    if terms.mounted:   # as _lowest_rim_point: T(0) = T0 to the bit
        np.divide(neg_r31, n, out=a)
        np.multiply(a, radius, out=a)
        np.divide(r33, n, out=b)
        np.multiply(b, radius, out=b)
    else:
        np.divide(radius, n, out=n)
        np.multiply(n, neg_r31, out=a)
        np.multiply(n, r33, out=b)
    np.multiply(a, ss, out=a_ss)
    np.multiply(a, sc, out=a_sc)
    np.multiply(b, ss, out=b_ss)
    np.multiply(b, sc, out=b_sc)
    np.matmul(rows[:9].T, terms.contact_point, out=contact)
    np.matmul(rows[9:11].T, terms.quaternion, out=quaternion)
    if terms.mounted:   # w >= 0
        np.negative(quaternion, out=quaternion, where=quaternion[:, 3:] < 0.0)
    if unusual:     # a disc lying flat: T = T0 (1 / n, which a or b holds, is infinite)
        flat = ~np.isfinite(b) if terms.mounted else np.isinf(n)
        contact[flat] = original[flat]
    np.subtract(terms.ground_height, contact[:, 2], out=jacking)
    if unusual:
        for field in out:
            field[~np.isfinite(delta)] = np.nan


def kingpin_moment(geometry, delta, force, torque=None):
    """
    Return the moment M, N m, about the kingpin axis of the ground's wrench on the tyre at T.

    M = u . ((T - P) x F + tau): force F (N) and couple tau (N m) in C, exerted by the ground on
    the tyre at the contact point T of the wheel steered by delta (rad). Positive M is
    right-handed about u, i.e. it turns the wheel towards positive delta (steering left).
    delta: a float or an array; force and torque (None: no couple): 3-sequences or arrays of
    shape (..., 3), broadcast against delta. A float delta with 3-sequences gives a float and
    calls no numpy per operation.

    For a vertical force F = (0, 0, F_z), M = -F_z dh/d_delta, h the jacking height
    (WheelState.jacking_height): by virtual work the load turns the wheel towards lower h, since
    dz_T/d_delta is the z velocity of the rim point at T about the axis, u x (T - P).
    """
    if isinstance(delta, (int, float)) and not any(
            isinstance(vector, np.ndarray) for vector in (force, torque)):
        return kingpin_moment_at(geometry, contact_point_float(geometry, delta), force, torque)
    return kingpin_moment_at(geometry, solve(geometry, np.asarray(delta, dtype=float))
                             .contact_point, force, torque)


def kingpin_moment_at(geometry, point, force, torque=None):
    """
    Return the moment, N m, about the kingpin axis of force F (N) at point and couple tau (N m).

    M = u . ((point - P) x F + tau), every vector in C, m or N or N m; positive right-handed
    about u (towards positive delta). point is T (WheelState.contact_point) for the exact
    moment, or T0 (original_contact_point) for the usual fixed-contact-point assumption.
    Float 3-sequences give a float without numpy; arrays (..., 3) broadcast.
    """
    (u1, u2, u3), (p1, p2, p3) = geometry.kingpin_axis, geometry.ground_point
    if not (isinstance(point, np.ndarray) or isinstance(force, np.ndarray)
            or isinstance(torque, np.ndarray)):
        r1, r2, r3 = point[0] - p1, point[1] - p2, point[2] - p3
        f1, f2, f3 = force
        moment = (u1 * (r2 * f3 - r3 * f2) + u2 * (r3 * f1 - r1 * f3)
                  + u3 * (r1 * f2 - r2 * f1))
        if torque is not None:
            moment += u1 * torque[0] + u2 * torque[1] + u3 * torque[2]
        return moment
    axis = np.array(geometry.kingpin_axis)
    lever = np.asarray(point, dtype=float) - np.array(geometry.ground_point)
    wrench = np.cross(lever, np.asarray(force, dtype=float))
    if torque is not None:
        wrench = wrench + np.asarray(torque, dtype=float)
    return wrench @ axis


def contact_frame(state):
    """
    Return (translation, quaternion) of the tyre contact frame relative to W, of a WheelState.

    The contact frame is the one tyre models use (TYDEX's C-axis system, ISO z up): origin at
    the contact point T, z along the ground normal (0, 0, 1) of C, x along the wheel's heading
    in the ground plane, at the road-wheel angle psi from x_c, (cos psi, sin psi, 0), and
    y = z x x. In C it is (T, q_z(psi)), q_z(psi) = (0, 0, sin(psi / 2), cos(psi / 2)); this
    returns it relative to W, which the wheel pose (W, q_W) places in C: translation
    R^T (T - W), m, and rotation q_W^-1 q_z(psi) as (x, y, z, w), w >= 0, so that C -> W ->
    contact frame composes to (T, q_z(psi)). T, W, R and psi as solve gives them (eqs. 5, 9).
    A state of solve_float gives two tuples of floats without numpy; an array state arrays
    (..., 3) and (..., 4).
    """
    if isinstance(state.wheel_center, tuple):
        (r11, r12, r13), (r21, r22, r23), (r31, r32, r33) = state.rotation
        t1, t2, t3 = (t - w for t, w in zip(state.contact_point, state.wheel_center))
        qx, qy, qz, qw = state.quaternion
        s, c = math.sin(0.5 * state.road_wheel_angle), math.cos(0.5 * state.road_wheel_angle)
        x, y, z, w = -qx * c - qy * s, qx * s - qy * c, qw * s - qz * c, qw * c + qz * s
        if w < 0.0:
            x, y, z, w = -x, -y, -z, -w
        return ((r11 * t1 + r21 * t2 + r31 * t3, r12 * t1 + r22 * t2 + r32 * t3,
                 r13 * t1 + r23 * t2 + r33 * t3), (x, y, z, w))
    lever = np.asarray(state.contact_point) - np.asarray(state.wheel_center)
    translation = np.einsum('...ji,...j->...i', np.asarray(state.rotation), lever)
    half = 0.5 * np.asarray(state.road_wheel_angle, dtype=float)
    s, c = np.sin(half), np.cos(half)
    qx, qy, qz, qw = np.moveaxis(np.asarray(state.quaternion), -1, 0)
    quaternion = np.stack((-qx * c - qy * s, qx * s - qy * c, qw * s - qz * c, qw * c + qz * s),
                          axis=-1)
    quaternion *= np.where(quaternion[..., 3:] < 0.0, -1.0, 1.0)
    return translation, quaternion


def small_angle_camber(caster_angle, lean_angle, delta):
    """
    Return the classical small-angle camber, rad: the caster and lean effects superposed.

    gamma ~= sin(phi) sin(delta) - sin(theta) cos(theta) (1 - cos(delta)); angles in rad. Not
    the paper's; kept to show how far the usual approximation is from eq. (15).
    """
    return (np.sin(caster_angle) * np.sin(delta)
            - np.sin(lean_angle) * np.cos(lean_angle) * (1.0 - np.cos(delta)))


class _RoadWheelTerms(NamedTuple):
    """
    Constants of one geometry for steering_angle_from_road_wheel_angle.

    The projection of x_w on the ground, (r11, r21) = Q + cos(delta) a1 + sin(delta) a2 with
    v = x_w(0) = (cos(tau0), sin(tau0), 0), Q = (u . v) (u1, u2), a1 = v_xy - Q and
    a2 = (u x v)_xy (eq. 5; for tau0 = 0, Q = (u1^2, u1 u2), a1 = (1 - u1^2, -u1 u2),
    a2 = (0, u3)), runs round an ellipse, counter-clockwise ((a1 x a2)_z = u3 |v - (u . v) u|^2
    > 0), as delta turns; psi is its heading seen from the origin. If the origin lies inside the
    ellipse, psi increases through every angle (full_turn); else it swings between the headings
    of the two tangents from the origin, reached at the two delta where the branch through 0
    on which psi increases ends.
    """

    q_x: float
    q_y: float
    a1_x: float
    a2_y: float
    v_y: float
    """sin(tau0): with a2_x, the terms that vanish for tau0 = 0, added only where tau0 != 0."""
    a2_x: float
    toe: float
    """tau0, rad: psi at delta = 0."""
    full_turn: bool
    branch: tuple
    """(delta_lo, delta_hi), rad: the branch through 0; (-inf, inf) for a full turn."""
    reach: tuple
    """(psi_lo, psi_hi), rad: psi over the branch; (-inf, inf) for a full turn."""


def _heading_vector(terms, cos_d, sin_d):
    """
    Return (r11, r21) = Q + cos(delta) a1 + sin(delta) a2 of _RoadWheelTerms; floats or arrays.

    r21 as Q_y (1 - cos(delta)) + a2_y sin(delta) + v_y cos(delta) (a1_y = v_y - Q_y).
    """
    r11 = terms.q_x + terms.a1_x * cos_d
    r21 = terms.q_y * (1.0 - cos_d) + terms.a2_y * sin_d
    if terms.toe != 0.0:
        r11 = r11 + terms.a2_x * sin_d
        r21 = r21 + terms.v_y * cos_d
    return r11, r21


def _heading_turn(terms, r11, r21, cos_d, sin_d):
    """
    Return r11 d(r21)/d(delta) - r21 d(r11)/d(delta) of _RoadWheelTerms; floats or arrays.

    d(psi)/d(delta) is this over r11^2 + r21^2.
    """
    turn = r11 * (terms.q_y * sin_d + terms.a2_y * cos_d) + r21 * terms.a1_x * sin_d
    if terms.toe != 0.0:
        turn = turn - r11 * terms.v_y * sin_d - r21 * terms.a2_x * cos_d
    return turn


def _heading(terms, delta):
    """Return psi = atan2(r21, r11), rad, of a float delta from _RoadWheelTerms."""
    r11, r21 = _heading_vector(terms, math.cos(delta), math.sin(delta))
    return math.atan2(r21, r11)


def _road_wheel_terms(axis, toe=0.0):
    """Return the _RoadWheelTerms of the kingpin unit vector u and static toe tau0 (rad)."""
    u1, u2, u3 = axis
    if toe == 0.0:
        q_x, q_y, a1_x, a2_y, v_y, a2_x = u1 * u1, u1 * u2, 1.0 - u1 * u1, u3, 0.0, 0.0
        # The origin in the ellipse's circle coordinates (cos(delta), sin(delta)).
        c0, s0 = -q_x / a1_x, -q_y / (a1_x * u3)
    else:
        v_x, v_y = math.cos(toe), math.sin(toe)
        along = u1 * v_x + u2 * v_y
        q_x, q_y = along * u1, along * u2
        a1_x, a1_y, a2_x, a2_y = v_x - q_x, v_y - q_y, -u3 * v_y, u3 * v_x
        # c0 a1 + s0 a2 = -Q, by Cramer's rule; the determinant is (a1 x a2)_z > 0.
        determinant = a1_x * a2_y - a1_y * a2_x
        c0 = (q_y * a2_x - q_x * a2_y) / determinant
        s0 = (q_x * a1_y - q_y * a1_x) / determinant
    distance = math.hypot(c0, s0)
    if distance < 1.0:
        infinite = (-math.inf, math.inf)
        return _RoadWheelTerms(q_x, q_y, a1_x, a2_y, v_y, a2_x, toe, True, infinite, infinite)
    # The tangents from the origin touch the circle at atan2(s0, c0) -+ acos(1 / distance); the
    # branch through 0 runs between the nearest of them on each side of 0.
    tangents = [math.atan2(s0, c0) + sign * math.acos(1.0 / distance) for sign in (-1.0, 1.0)]
    high = min(tangent % (2.0 * math.pi) for tangent in tangents)
    low = -min(-tangent % (2.0 * math.pi) for tangent in tangents)
    terms = _RoadWheelTerms(q_x, q_y, a1_x, a2_y, v_y, a2_x, toe, False, (low, high), ())
    return terms._replace(reach=(_heading(terms, low), _heading(terms, high)))


def road_wheel_angle_reach(geometry):
    """
    Return (psi_lo, psi_hi), rad: the road-wheel angles the branch through delta = 0 reaches.

    (-inf, inf) for ordinary geometries, where psi increases through every angle as the wheel
    turns; for steep kingpins (e.g. phi = -60 deg, theta = 20 deg: -25.09 to +48.83 deg)
    psi swings between the headings of the two tangents from C's z axis to the ellipse that
    x_w's ground projection runs round, and the ends are included.
    """
    return geometry._road_wheel_terms.reach


def steering_angle_from_road_wheel_angle(geometry, psi):
    """
    Return the steering angle delta, rad, at which the road-wheel angle is psi, rad.

    The delta with atan2(r21, r11) = psi on the branch through delta = 0 on which psi increases
    (positive left, as delta; psi is a total, tau0 at delta = 0); NaN where psi is beyond
    road_wheel_angle_reach or not finite. In closed form, no iteration: with (r11, r21) = Q +
    cos(delta) a1 + sin(delta) a2 (_RoadWheelTerms), tan(psi) = r21 / r11 is linear in
    cos(delta) and sin(delta), A sin(delta) + B cos(delta) + D = 0 with A = a2_y cos(psi) -
    a2_x sin(psi), B = a1_y cos(psi) - a1_x sin(psi), D = Q_y cos(psi) - Q_x sin(psi) (for
    tau0 = 0: A = u3 cos(psi), B = -(u1 u2 cos(psi) + (1 - u1^2) sin(psi)), D = u1 u2 cos(psi) -
    u1^2 sin(psi)), whose root on the rising branch is atan2(A, B) - acos(-D / hypot(A, B)); of
    the roots of tan, the one ahead of the origin (r11 cos(psi) + r21 sin(psi) > 0) is the
    heading psi. For a full turn psi is unwrapped: psi + 2 pi gives delta + 2 pi, delta near
    psi - tau0; else the reach is narrower than a half turn and psi + 2 pi, of the same cosine
    and sine, beyond it (NaN). psi: a float (gives a float, no numpy) or an array.
    """
    terms = geometry._road_wheel_terms
    if isinstance(psi, (int, float)):
        return _steering_angle_float(terms, float(psi))
    return _steering_angle_array(terms, np.asarray(psi, dtype=float))


# |cos| of acos's argument up to this much beyond 1 is taken as 1 (a branch end, round-off).
_ACOS_SLACK = 1e-12


def _beyond_a_half_turn(terms, psi):
    """Return whether psi (rad; float or array) is more than pi from a narrower reach's middle."""
    low, high = terms.reach
    return abs(psi - 0.5 * (low + high)) > math.pi


def _tangent_equation(terms, cos_p, sin_p, lib):
    """Return (A, B, -D / hypot(A, B)) of A sin(delta) + B cos(delta) + D = 0 at psi (lib's)."""
    a = terms.a2_y * cos_p
    b = -(terms.q_y * cos_p + terms.a1_x * sin_p)
    if terms.toe != 0.0:
        a = a - terms.a2_x * sin_p
        b = b + terms.v_y * cos_p
    return a, b, -(terms.q_y * cos_p - terms.q_x * sin_p) / lib.hypot(a, b)


def _ahead(terms, root, cos_p, sin_p, lib):
    """Return r11 cos(psi) + r21 sin(psi) at delta = root: > 0 where the heading is psi."""
    r11, r21 = _heading_vector(terms, lib.cos(root), lib.sin(root))
    return r11 * cos_p + r21 * sin_p


def _unwrap_centre(terms, psi):
    """Return the delta, rad, the root is taken to the turn around: psi - tau0 or the branch's."""
    return psi - terms.toe if terms.full_turn else 0.5 * sum(terms.branch)


def _steering_angle_float(terms, psi):
    if not math.isfinite(psi) or not terms.full_turn and _beyond_a_half_turn(terms, psi):
        return math.nan
    cos_p, sin_p = math.cos(psi), math.sin(psi)
    a, b, ratio = _tangent_equation(terms, cos_p, sin_p, math)
    if abs(ratio) > 1.0 + _ACOS_SLACK:
        return math.nan
    root = math.atan2(a, b) - math.acos(max(-1.0, min(1.0, ratio)))
    if not _ahead(terms, root, cos_p, sin_p, math) > 0.0:
        return math.nan
    # The rising root, taken into the turn centred on the branch (narrower than a turn).
    centre = _unwrap_centre(terms, psi)
    return centre + math.remainder(root - centre, 2.0 * math.pi)


def _steering_angle_array(terms, psi):
    cos_p, sin_p = np.cos(psi), np.sin(psi)
    a, b, ratio = _tangent_equation(terms, cos_p, sin_p, np)
    root = np.arctan2(a, b) - np.arccos(np.clip(ratio, -1.0, 1.0))
    ahead = _ahead(terms, root, cos_p, sin_p, np)
    centre = _unwrap_centre(terms, psi)
    with np.errstate(invalid='ignore'):
        delta = centre + np.remainder(root - centre + np.pi, 2.0 * np.pi) - np.pi
        valid = (np.abs(ratio) <= 1.0 + _ACOS_SLACK) & (ahead > 0.0)
        if not terms.full_turn:
            valid &= ~_beyond_a_half_turn(terms, psi)
    return np.where(valid, delta, np.nan)


def contact_drift(caster_angle, lean_angle, delta):
    """
    Return the contact drift beta, rad, in closed form (this package's replacement for eq. 21).

    beta = atan2(u2 sin(delta) - u1 u3 vers(delta), cos(delta) + u3^2 vers(delta)), that is
    tan(beta) = -r31 / r33 with R = R(u, delta). Its cosine is r33 / cos(gamma), which is what
    eqs. (18)-(20) give; eq. (21) as printed drops the 1 / cos(gamma) from the u3^2 vers term.
    Positive beta: T lies towards +x_w of T0. Depends on phi and theta only, not on s_a, s_b, R_w.
    Of the paper's upright, straight wheel (no static camber or toe; solve gives beta of any).
    Angles in rad, floats or arrays.
    """
    u1, u2, u3 = kingpin_axis(caster_angle, lean_angle)
    vers_d = 1.0 - np.cos(delta)
    return np.arctan2(u2 * np.sin(delta) - u1 * u3 * vers_d, np.cos(delta) + u3 * u3 * vers_d)


def paper_camber_eq15(caster_angle, lean_angle, delta):
    """
    Return the camber gamma, rad, as printed in the paper's eq. (15).

    gamma = pi/2 - acos[cos(theta) sin(phi) / N sin(delta)
    - cos^2(phi) sin(theta) cos(theta) / N^2 vers(delta)], N^2 = cos^2(phi) + cos^2(theta)
    sin^2(phi). Exact (it equals asin(r32)) for the paper's upright, straight wheel; kept as
    printed for comparison. Angles in rad.
    """
    sin_phi, cos_phi = np.sin(caster_angle), np.cos(caster_angle)
    sin_theta, cos_theta = np.sin(lean_angle), np.cos(lean_angle)
    norm_sq = cos_phi ** 2 + cos_theta ** 2 * sin_phi ** 2
    argument = (cos_theta * sin_phi / np.sqrt(norm_sq) * np.sin(delta)
                - cos_phi ** 2 * sin_theta * cos_theta / norm_sq * (1.0 - np.cos(delta)))
    return np.pi / 2 - np.arccos(argument)


def paper_original_contact_height_eq18(geometry, delta):
    """
    Return z_c of the original contact point T0, m, as printed in the paper's eq. (18).

    z_T0 = -1/2 (s_a cos^2(theta) sin(2 phi) - s_b sin(2 theta) cos^2(phi)) / N^2 vers(delta)
    - (s_a cos(phi) sin(theta) + s_b cos(theta) sin(phi)) / N sin(delta) - R_w. Exact for the
    paper's upright, straight wheel; it ignores the geometry's static camber and toe.
    """
    phi, theta = geometry.caster_angle, geometry.lean_angle
    s_a, s_b = geometry.kingpin_offset_x, geometry.kingpin_offset_y
    norm_sq = np.cos(phi) ** 2 + np.cos(theta) ** 2 * np.sin(phi) ** 2
    return (-0.5 * (s_a * np.cos(theta) ** 2 * np.sin(2 * phi)
                    - s_b * np.sin(2 * theta) * np.cos(phi) ** 2) / norm_sq * (1.0 - np.cos(delta))
            - (s_a * np.cos(phi) * np.sin(theta) + s_b * np.cos(theta) * np.sin(phi))
            / np.sqrt(norm_sq) * np.sin(delta)
            - geometry.wheel_radius)


def paper_cos_contact_drift_eq21(caster_angle, lean_angle, delta):
    """
    Return cos(beta) as printed in the paper's eq. (21); not exact once camber is not small.

    cos(beta) = cos(delta) / cos(gamma) + cos^2(theta) cos^2(phi) / N^2 (1 - cos(delta)), with
    gamma from eq. (15). Eqs. (18)-(20) give (cos(delta) + u3^2 vers(delta)) / cos(gamma)
    instead; the two agree to first order in gamma. For phi = -5 deg, theta = 13 deg and
    delta = +30 deg, gamma = -4.107 deg and eq. (21) gives |beta| = 5.994 deg against the exact
    5.813 deg. For steep kingpins the value can leave [-1, 1], where acos is undefined.
    """
    camber = paper_camber_eq15(caster_angle, lean_angle, delta)
    u3 = kingpin_axis(caster_angle, lean_angle)[2]
    return np.cos(delta) / np.cos(camber) + u3 * u3 * (1.0 - np.cos(delta))


def paper_contact_drift_eq21(caster_angle, lean_angle, delta):
    """Return |beta| = acos(eq. 21), rad; NaN where the printed cosine exceeds 1 in size."""
    cosine = paper_cos_contact_drift_eq21(caster_angle, lean_angle, delta)
    with np.errstate(invalid='ignore'):
        return np.where(np.abs(cosine) <= 1.0, np.arccos(np.clip(cosine, -1.0, 1.0)), np.nan)
