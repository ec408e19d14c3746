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
Exact kinematics of a steered axle: one steering wheel, two kingpins and a linkage.

Each wheel is kinematics.py's wheel, steered about its own tilted kingpin; this module adds the
linkage that turns one steering-wheel angle into the two kingpin angles, and what a vehicle
engineer asks of the pair.

Frames (REP-103 axes, x forward, y left, z up):

* A, the axle frame, fixed to the car midway between the two unsteered wheel centres; the ground
  under each wheel is the plane through its lowest point at zero steer (z_A = -R_w for upright
  wheels from the parameters), one wheel radius for both wheels.
* C_L and C_R: each wheel's frame C, in which its kingpin geometry (phi, theta, s_a, s_b, static
  camber and toe) is the paper's; its origin in A is AxleSide.origin, (0, +-track/2, 0) from the
  parameters. Their axes are A's, so angles (camber, road-wheel angle psi) are the same in C_i
  and in A. Every position this module returns (wheel centres, contact points, hardpoints) is in
  A.
* The knuckle of each wheel turns with R(u, delta_i) (the paper's C_T_W); the wheel is mounted on
  it with its static camber and toe. The wheels' states (road-wheel angle, camber, contact point,
  jacking height) are the mounted wheels', totals; the linkage's own quantities (bicycle angle,
  Ackermann error and percentage, the ackermann map and its inverse, the reach) are the
  knuckles', the road-wheel angles the wheels have without static camber and toe
  (AxleSide.knuckle). With toe, the totals of a straight axle are two small opposite angles,
  whose mean turn centre is on the car's centre line: a bicycle angle of them would be +-90 deg at
  centre.

Sign conventions:

* steering-wheel angle theta (rad): positive turns left (counter-clockwise seen by the driver).
* kingpin angles delta_L, delta_R (rad): each wheel's delta, positive steers left.
* bicycle angle psi_b (rad), in (-pi/2, pi/2): cot(psi_b) = (cot(psi_L) + cot(psi_R)) / 2, the
  single road-wheel angle whose turn centre on the rear-axle line is the mean of the two wheels'
  (the knuckles' road-wheel angles psi_i).
* Ackermann error (rad): |psi_o| - |psi_o*|, the outer wheel's road-wheel angle against the one
  ideal Ackermann wants for the inner wheel's actual angle (cot(psi_o*) = cot(psi_i) +
  track / wheelbase); positive: the outer wheel steers more than ideal, towards parallel steer.
* steering-wheel torque Q (N m): the generalised force of the ground's loads on theta,
  Q = M_L d(delta_L)/d(theta) + M_R d(delta_R)/d(theta), M_i each wheel's kingpin moment
  (kinematics.kingpin_moment); positive turns the steering wheel left. Rack force (N): the same
  loads as a force on the rack along +y_A, Q = rack force * dr/d(theta).
* body lift (h_L + h_R) / 2 (m) and body roll atan2(h_L - h_R, y_L - y_R) (rad, positive: the left
  side rises more), h_i each wheel's jacking height, y_i the y_A of C_i's origin (y_L - y_R =
  track from the parameters): rigid tyres, no suspension compliance.

Linkages:

* rack: the rack moves along y_A by r = +-rack_gain * theta, the sign being the one that steers
  left for theta > 0. Each tie rod joins the rack-end ball joint J_i(r) = J_i + (0, r, 0) to the
  steering-arm ball joint K_i(delta_i), which turns with the knuckle about the kingpin (the
  paper's C_T_W); its length is |K_i - J_i| at centre. K(delta) = c + a cos(delta) +
  b sin(delta) runs round a circle about the axis, so |K_i(delta) - J_i(r)| = l_i is linear in
  cos(delta) and sin(delta): closed form, no iteration.
* ackermann: psi_b = theta / steering_ratio, cot(psi_L) = cot(psi_b) - k, cot(psi_R) =
  cot(psi_b) + k, k = (ackermann_percentage / 100) track / (2 wheelbase); then each delta_i from
  the knuckle's exact inverse of the road-wheel angle.

Every function takes theta (or psi_b) as a Python float, giving floats without a numpy call per
operation, or as a numpy array of any shape. Beyond the linkage's reach there is no answer: NaN.
"""

from dataclasses import dataclass
from dataclasses import replace
from functools import cached_property
import math
from typing import NamedTuple

import numpy as np

from .kinematics import _CHUNK
from .kinematics import _chunk_rows
from .kinematics import _FIELD_SHAPES
from .kinematics import _heading_turn
from .kinematics import _heading_vector
from .kinematics import _solve_chunk
from .kinematics import _vector
from .kinematics import contact_point_float
from .kinematics import kingpin_moment_at
from .kinematics import KingpinGeometry
from .kinematics import PlacedTerms
from .kinematics import solve_float
from .kinematics import steering_angle_from_road_wheel_angle
from .kinematics import WheelState

LINKAGES = ('rack', 'ackermann')
SIDES = ('left', 'right')

# A steering arm closer than this (the sine of the angle between the tie rod and the motion of
# its outer joint) to lining up with its tie rod at centre is taken as toggling there.
_TOGGLE_SINE = 1e-6
# The Ackermann percentage is reported where |psi_b| is at least this (rad): 0.5 deg.
ACKERMANN_PERCENTAGE_MIN_ANGLE = math.radians(0.5)
# Newton iterations of the rack's inverse; each is safeguarded by bisection. 60 bisections alone
# shrink a bracket of 100 rad below 1e-16 rad.
_INVERSE_ITERATIONS = 60


def _real(name, value, low=-math.inf, high=math.inf, unit='', low_open=False):
    """Return value as a finite float in [low, high] ((low, high] if low_open), or raise."""
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ValueError(f'{name} must be a finite real number, got {value!r}')
    if value < low or value > high or (low_open and value == low):
        bracket = '(' if low_open else '['
        raise ValueError(f'{name} must lie in {bracket}{low}, {high}] {unit}, got {value!r}')
    return float(value)


@dataclass(frozen=True)
class AxleSide(PlacedTerms):
    """
    One side of the axle: the wheel's kingpin geometry in its own C, placed in A.

    Has what of a KingpinGeometry kinematics.kingpin_moment_at, the markers and the solve of one
    wheel read (kinematics.PlacedTerms: kingpin_axis, ground_point in A, wheel_radius and the
    steering terms), so that the wheel's code works on it in frame A.

    Attributes
    ----------
    name : str
        'left' or 'right': what error messages call its fields (left.tie_rod_inner).
    kingpin : KingpinGeometry
        phi, theta, s_a, s_b, R_w, static camber and toe of this wheel, in its frame C_i.
    origin : tuple
        (x, y, z) of the origin of C_i in A, m: (0, +-track/2, 0) from the parameters (left +).
    tie_rod_inner : tuple
        J_i, m, in A: the rack-end ball joint of the tie rod, rack centred.
    tie_rod_outer : tuple
        K_i, m, in A: the steering-arm ball joint of the tie rod at delta_i = 0.

    """

    name: str
    kingpin: KingpinGeometry
    origin: tuple
    tie_rod_inner: tuple
    tie_rod_outer: tuple

    def __post_init__(self):
        if not isinstance(self.kingpin, KingpinGeometry):
            raise ValueError(f'{self.name}: kingpin must be a KingpinGeometry, got '
                             f'{type(self.kingpin).__name__}')
        for field_name in ('origin', 'tie_rod_inner', 'tie_rod_outer'):
            object.__setattr__(self, field_name, _vector(f'{self.name}.{field_name}',
                                                         getattr(self, field_name)))

    @cached_property
    def knuckle(self):
        """
        Return the KingpinGeometry of the knuckle: the wheel's without static camber and toe.

        Its road-wheel angle is the linkage's psi_i (the bicycle angle's, the ackermann map's);
        the kingpin itself when the wheel is upright and straight.
        """
        if self.kingpin.mounting is None:
            return self.kingpin
        return replace(self.kingpin, static_camber=0.0, static_toe=0.0)

    @cached_property
    def _heading_terms(self):
        """Return (2, 3): the (ss, sc, 1) coefficients of the knuckle's r21 and r11 (eq. 5)."""
        return np.ascontiguousarray(self.knuckle._terms.linear[:, [3, 0]].T)

    @cached_property
    def tie_rod_length(self):
        """l_i = |K_i - J_i| at centre, m."""
        return math.dist(self.tie_rod_outer, self.tie_rod_inner)

    @cached_property
    def rack_reach(self):
        """
        (r_lo, r_hi), m: the rack travels between which this side's tie rod reaches its arm.

        At the ends the tie rod lines up with the steering arm (toggle): they are the roots
        nearest r = 0 of the quartic A(r)^2 + B(r)^2 - D(r)^2, where the constraint's two roots
        in delta meet. q(0) = A(0)^2 > 0 and q -> -inf at both ends, so a root lies on each side.
        """
        return _rack_reach(self)

    @cached_property
    def _circle(self):
        """Return (c, a, b): K(delta) = c + a cos(delta) + b sin(delta), m, in A (eq. 5)."""
        u = np.array(self.kingpin_axis)
        v = np.array(self.tie_rod_outer) - np.array(self.ground_point)
        along = (u @ v) * u
        return np.array(self.ground_point) + along, v - along, np.cross(u, v)

    @cached_property
    def _tie_rod_terms(self):
        """
        Return the _TieRodTerms of this side: the constraint's coefficients as functions of r.

        With d(r) = c - J(r) = d0 - r y, |K - J|^2 = l^2 reads
        A(r) sin(delta) + B(r) cos(delta) + D(r) = 0, A = 2 d . b, B = 2 d . a,
        D = |d|^2 + rho^2 - l^2 (a and b are orthogonal, both of length rho). Since
        l^2 = |d0 + a|^2, D(0) = -B(0) exactly, which makes delta(0) = 0 to the bit.
        """
        centre, a, b = self._circle
        d0 = centre - np.array(self.tie_rod_inner)
        a0 = 2.0 * float(d0 @ b)
        # The root on the branch through delta = 0 at r = 0 (see rack_steering_angle).
        return _TieRodTerms(a0, -2.0 * float(b[1]), 2.0 * float(d0 @ a), -2.0 * float(a[1]),
                            -2.0 * float(d0[1]), -math.copysign(1.0, a0))

    def steering_arm_point(self, delta):
        """Return K_i(delta), m, in A: the steering-arm ball joint at kingpin angle delta (rad)."""
        centre, a, b = self._circle
        if isinstance(delta, (int, float)):
            cos_d, sin_d = math.cos(delta), math.sin(delta)
            return tuple(float(c) for c in centre + a * cos_d + b * sin_d)
        delta = np.asarray(delta, dtype=float)[..., np.newaxis]
        return centre + a * np.cos(delta) + b * np.sin(delta)

    def rack_point(self, rack_travel):
        """Return J_i(r), m, in A: the rack-end ball joint with the rack moved by r (m) along y."""
        j_x, j_y, j_z = self.tie_rod_inner
        if isinstance(rack_travel, (int, float)):
            return (j_x, j_y + rack_travel, j_z)
        rack_travel = np.asarray(rack_travel, dtype=float)
        return np.stack(np.broadcast_arrays(j_x, j_y + rack_travel, j_z), axis=-1)


class _TieRodTerms(NamedTuple):
    """A(r) = a0 + a1 r, B(r) = b0 + b1 r, D(r) = -b0 + e1 r + r^2, and the branch's sign."""

    a0: float
    a1: float
    b0: float
    b1: float
    e1: float
    sign: float


def _check_tie_rod(side):
    """Raise ValueError naming the side's tie rod if it cannot steer its wheel from centre."""
    name = side.name
    length = side.tie_rod_length
    if not length > 1e-9 * side.wheel_radius:
        raise ValueError(f'{name}.tie_rod_inner and {name}.tie_rod_outer must be apart: the tie '
                         f'rod has zero length')
    centre, a, b = side._circle
    arm = math.sqrt(float(a @ a))
    if not arm > 1e-9 * side.wheel_radius:
        raise ValueError(f'{name}.tie_rod_outer must lie off the kingpin axis: on it, the '
                         'steering arm has no length')
    rod = np.array(side.tie_rod_outer) - np.array(side.tie_rod_inner)
    if abs(float(rod @ b)) < _TOGGLE_SINE * length * arm:
        raise ValueError(f'{name}.tie_rod_outer: the steering arm toggles at centre (the tie rod '
                         'lines up with the motion of its outer joint: the rack cannot turn it)')
    if abs(float(rod[1])) < _TOGGLE_SINE * length:
        raise ValueError(f'{name}.tie_rod_inner: the tie rod is perpendicular to the rack, which '
                         'then cannot turn the wheel')


@dataclass(frozen=True)
class AxleGeometry:
    """
    Geometry of a steered axle; immutable and validated (ValueError naming the field).

    Attributes
    ----------
    left, right : AxleSide
        The two wheels, each in its own C placed in A, with its tie-rod hardpoints in A.
    track : float
        Distance between the two unsteered wheel centres, m, > 0.
    wheelbase : float
        Distance from the front axle to the rear axle, m, > 0: the rear-axle line, on which
        Ackermann steering places the turn centre, is at x_A = -wheelbase.
    linkage : str
        'rack' (tie rods from a rack) or 'ackermann' (an Ackermann map from the bicycle angle).
    rack_gain : float
        Rack travel per steering-wheel angle, m/rad, > 0 (rack linkage).
    steering_ratio : float
        Steering-wheel angle per bicycle angle, > 0 (ackermann linkage).
    ackermann_percentage : float
        100: ideal Ackermann, 0: parallel steer, negative: anti-Ackermann (ackermann linkage).

    """

    left: AxleSide
    right: AxleSide
    track: float
    wheelbase: float
    linkage: str = 'rack'
    rack_gain: float = 0.008
    steering_ratio: float = 15.0
    ackermann_percentage: float = 100.0

    def __post_init__(self):
        for name in ('track', 'wheelbase', 'rack_gain', 'steering_ratio'):
            object.__setattr__(self, name, _real(name, getattr(self, name), 0.0, math.inf, '',
                                                 low_open=True))
        object.__setattr__(self, 'ackermann_percentage',
                           _real('ackermann_percentage', self.ackermann_percentage))
        if self.linkage not in LINKAGES:
            raise ValueError(f'linkage must be one of {", ".join(map(repr, LINKAGES))}, '
                             f'got {self.linkage!r}')
        if not self.left.origin[1] > self.right.origin[1]:
            raise ValueError('left.origin must lie to the left (+y) of right.origin, got '
                             f'{self.left.origin!r} and {self.right.origin!r}')
        if self.left.wheel_radius != self.right.wheel_radius:
            raise ValueError('left and right wheels must have one wheel_radius, got '
                             f'{self.left.wheel_radius!r} and {self.right.wheel_radius!r}')
        if self.linkage == 'rack':
            for side in self.sides:
                _check_tie_rod(side)
            left_rate, right_rate = (_rack_solution(side, 0.0)[1] for side in self.sides)
            if not left_rate * right_rate > 0.0:
                raise ValueError('right.tie_rod_inner: the tie rods steer the two wheels opposite '
                                 'ways as the rack moves')

    @cached_property
    def sides(self):
        """(left, right) AxleSide."""
        return (self.left, self.right)

    @property
    def wheel_radius(self):
        """R_w, m, of both wheels."""
        return self.left.wheel_radius

    @cached_property
    def mounted(self):
        """Whether a wheel has static camber or toe: its knuckle's heading is then not its own."""
        return any(side.kingpin.mounting is not None for side in self.sides)

    @cached_property
    def lateral_distance(self):
        """y_L - y_R of the origins of C_L and C_R in A, m: the track from the parameters."""
        return self.left.origin[1] - self.right.origin[1]

    @cached_property
    def rack_rate(self):
        """
        dr/d(theta), m/rad: +-rack_gain, the sign that steers left for theta > 0; NaN (ackermann).

        A rack behind the axle with its steering arms pointing back moves right (-y) for a left
        turn: the sign is the one with d(psi_b)/d(theta) > 0 at centre.
        """
        if self.linkage != 'rack':
            return math.nan
        turn = sum(side.kingpin_axis[2] * _rack_solution(side, 0.0)[1] for side in self.sides)
        return math.copysign(self.rack_gain, turn)

    @cached_property
    def ackermann_shift(self):
        """Return the ackermann linkage's k = (ackermann_percentage / 100) track / (2 l)."""
        return self.ackermann_percentage / 100.0 * self.track / (2.0 * self.wheelbase)

    @cached_property
    def reach(self):
        """
        (theta_lo, theta_hi), rad: the steering-wheel angles the linkage reaches.

        rack: where each tie rod lines up with its steering arm (toggle), the roots nearest
        r = 0 of the quartic A(r)^2 + B(r)^2 - D(r)^2 (the constraint has a root while
        |D| <= hypot(A, B)), the narrower of the two wheels, as theta = r / (dr/d(theta));
        narrowed further, for linkages that steer the wheels that far, to where the bicycle
        angle reaches +-pi/2 (psi_L + psi_R = +-pi, found by sampling and bisection), beyond
        which it is undefined. ackermann: steering_ratio * (-pi/2, pi/2), narrowed where a wheel's
        road-wheel angle leaves its kingpin's reach (kinematics.road_wheel_angle_reach). The
        ends are included; at a toggle or a wheel's reach end d(delta_i)/d(theta) is infinite.
        """
        if self.linkage == 'ackermann':
            return tuple(self.steering_ratio * angle for angle in _ackermann_bicycle_reach(self))
        ends = np.array([side.rack_reach for side in self.sides]) / self.rack_rate
        ends.sort(axis=1)
        low, high = float(ends[:, 0].max()), float(ends[:, 1].min())
        return (_within_right_angle(self, low), _within_right_angle(self, high))

    @cached_property
    def bicycle_angle_reach(self):
        """(psi_b_lo, psi_b_hi), rad: the bicycle angles over reach."""
        if self.linkage == 'ackermann':
            return _ackermann_bicycle_reach(self)
        low, high = self.reach
        return (solve_axle(self, low).bicycle_angle,
                solve_axle(self, high).bicycle_angle)


def _bicycle_angle_defined(axle, theta):
    """
    Return whether psi_b is defined at theta (rad) of the rack linkage, within the toggles.

    Both road-wheel angles have theta's sign (a wheel past 180 deg wraps to the other) and
    |psi_L + psi_R| < pi (at pi the mean turn centre, and so psi_b, is at 90 deg).
    """
    rack = axle.rack_rate * theta
    left, right = (solve_float(side.knuckle, _rack_solution(side, rack)[0]).road_wheel_angle
                   for side in axle.sides)
    return left * theta >= 0.0 and right * theta >= 0.0 and abs(left + right) < math.pi


# Steering-wheel angles sampled from centre to a toggle to find where psi_b stops being defined.
_REACH_SAMPLES = 64


def _within_right_angle(axle, end):
    """Return the toggle end (rad), or the theta before it where psi_b stops being defined."""
    inside = 0.0
    for outside in np.linspace(0.0, end, _REACH_SAMPLES + 1)[1:].tolist():
        if not _bicycle_angle_defined(axle, outside):
            break
        inside = outside
    else:
        return end
    # psi_L and psi_R increase with theta from 0 at centre: bisect the first crossing.
    for _ in range(200):
        middle = 0.5 * (inside + outside)
        if middle in (inside, outside):
            break
        if _bicycle_angle_defined(axle, middle):
            inside = middle
        else:
            outside = middle
    return inside


def _rack_reach(side):
    """Return (r_lo, r_hi), m: the rack travels nearest 0 at which the side's tie rod toggles."""
    t = side._tie_rod_terms
    # q(r) = A^2 + (B - D)(B + D), highest power first.
    quartic = np.polyadd(np.polymul([t.a1, t.a0], [t.a1, t.a0]),
                         np.polymul([-1.0, t.b1 - t.e1, 2.0 * t.b0], [1.0, t.b1 + t.e1, 0.0]))
    roots = np.roots(quartic)
    scale = max(1.0, float(np.abs(roots).max()))
    real = np.sort(roots[np.abs(roots.imag) < 1e-7 * scale].real)
    below, above = real[real < 0.0], real[real > 0.0]
    if not (below.size and above.size):
        # q(0) = A(0)^2 > 0 and q -> -inf both ways: only round-off in np.roots gets here.
        raise ValueError(f'{side.name}.tie_rod_inner: no rack travel found on each side of '
                         'centre at which the tie rod toggles')
    # Each root is polished by Newton's method on q: np.roots finds them to about 1e-8 relative.
    ends = [below.max(), above.min()]
    derivative = np.polyder(quartic)
    for _ in range(3):
        ends = [end - np.polyval(quartic, end) / np.polyval(derivative, end) for end in ends]
    return tuple(float(end) for end in ends)


def _shifted_cotangent(angle, shift):
    """Return the angle psi' with cot(psi') = cot(angle) + shift, on angle's side of 0 (rad)."""
    if isinstance(angle, (int, float)):
        sin_a = math.sin(angle)
        return math.atan2(sin_a, math.cos(angle) + shift * sin_a)
    sin_a = np.sin(angle)
    return np.arctan2(sin_a, np.cos(angle) + shift * sin_a)


def _ackermann_bicycle_reach(axle):
    """Return (psi_b_lo, psi_b_hi), rad: (-pi/2, pi/2) narrowed to both wheels' reach."""
    low, high = -0.5 * math.pi, 0.5 * math.pi
    for side, shift in zip(axle.sides, (axle.ackermann_shift, -axle.ackermann_shift)):
        # psi_b of a wheel angle psi: cot(psi_b) = cot(psi) + shift for the left wheel (-k ->
        # +k), the mirror for the right; the map is increasing, so the ends map to the ends.
        psi_low, psi_high = side.knuckle._road_wheel_terms.reach
        if math.isfinite(psi_low):
            low = max(low, _shifted_cotangent(psi_low, shift))
        if math.isfinite(psi_high):
            high = min(high, _shifted_cotangent(psi_high, shift))
    return (low, high)


class AxleState(NamedTuple):
    """
    Kinematic state of the steered axle; every position in A, m; angles in rad.

    Floats for a float steering-wheel angle, else arrays of its shape (wheels: WheelStates of
    that shape). NaN throughout beyond the linkage's reach.
    """

    steering_wheel_angle: object
    """theta, rad: positive turns left."""
    rack_travel: object
    """r, m, along y_A; NaN for the ackermann linkage."""
    bicycle_angle: object
    """psi_b, rad: cot(psi_b) = (cot(psi_L) + cot(psi_R)) / 2."""
    steering_angles: tuple
    """(delta_L, delta_R), rad: the kingpin angles."""
    steering_rates: tuple
    """(d(delta_L)/d(theta), d(delta_R)/d(theta)), rad/rad: the linkage's gains."""
    wheels: tuple
    """(left, right) kinematics.WheelState, positions in A."""
    body_lift: object
    """(h_L + h_R) / 2, m: positive, the body rises."""
    body_roll: object
    """atan2(h_L - h_R, track), rad: positive, the left side rises more."""
    ackermann_error: object
    """|psi_o| - |psi_o*|, rad: positive, the outer wheel steers more than ideal Ackermann."""
    ackermann_percentage: object
    """100 (cot(psi_R) - cot(psi_L)) / (track / wheelbase), %; NaN where |psi_b| < 0.5 deg."""


def bicycle_angle(psi_left, psi_right):
    """
    Return the bicycle angle psi_b, rad, in [-pi/2, pi/2], of two road-wheel angles (rad).

    cot(psi_b) = (cot(psi_L) + cot(psi_R)) / 2, written without the cotangent's pole at 0:
    tan(psi_b) = 2 sin(psi_L) sin(psi_R) / sin(psi_L + psi_R); 0 at centre. Floats or arrays.
    """
    lib = math if isinstance(psi_left + psi_right, float) else np
    return _bicycle_angle(lib.sin(psi_left), lib.cos(psi_left), lib.sin(psi_right),
                          lib.cos(psi_right))


# The helpers below take each road-wheel angle psi as its heading vector (y, x) = n (sin(psi),
# cos(psi)) for any n > 0, e.g. (r21, r11) of the wheel's rotation: what they return does not
# depend on n, so the wheel states' rotations serve without a square root.

def _bicycle_angle(y_left, x_left, y_right, x_right):
    """Return psi_b, rad, of the heading vectors of psi_L and psi_R; floats or arrays."""
    if not isinstance(y_left * y_right, float):
        angle, product = np.empty((2, *np.shape(y_left * y_right)))
        with np.errstate(invalid='ignore', divide='ignore'):
            _bicycle_angle_array(y_left, x_left, y_right, x_right, angle, product,
                                 np.empty_like(angle))
        return angle
    numerator = 2.0 * y_left * y_right
    denominator = y_left * x_right + x_left * y_right
    if numerator == 0.0:
        return 0.0 * denominator    # 0 at centre, NaN for NaN
    return math.atan(numerator / denominator) if denominator != 0.0 \
        else math.copysign(0.5 * math.pi, numerator)


def _bicycle_angle_array(y_left, x_left, y_right, x_right, angle, product, denominator):
    """
    Write psi_b, y_L y_R and y_L x_R + x_L y_R of heading-vector arrays into the last three.

    The float path's numbers: psi_b = atan(2 y_L y_R / (y_L x_R + x_L y_R)), 0 at centre. atan,
    not atan2: in [-pi/2, pi/2] as psi_b is, and half atan2's cost.
    """
    np.multiply(y_left, y_right, out=product)
    np.multiply(y_left, x_right, out=denominator)
    np.multiply(x_left, y_right, out=angle)
    denominator += angle
    np.multiply(product, 2.0, out=angle)
    angle /= denominator
    np.arctan(angle, out=angle)
    centre = product == 0.0
    if centre.any():    # rare: a wheel straight ahead
        angle[centre] = 0.0 * denominator[centre]


def ackermann_road_wheel_angles(axle, psi_b):
    """
    Return (psi_L, psi_R), rad: the ackermann linkage's road-wheel angles for bicycle angle psi_b.

    cot(psi_L) = cot(psi_b) - k, cot(psi_R) = cot(psi_b) + k (k: AxleGeometry.ackermann_shift),
    written without a cotangent: psi = atan2(sin(psi_b), cos(psi_b) -+ k sin(psi_b)).
    """
    k = axle.ackermann_shift
    return _shifted_cotangent(psi_b, -k), _shifted_cotangent(psi_b, k)


def ackermann_error(axle, psi_left, psi_right):
    """
    Return the Ackermann error, rad, and the realised Ackermann percentage of two wheel angles.

    Left turn (psi_b > 0): the inner wheel is the left one, ideal cot(psi_R*) = cot(psi_L) +
    track / wheelbase, error |psi_R| - |psi_R*|; right turn (psi_b < 0) the mirror image,
    cot(psi_L*) = cot(psi_R) - track / wheelbase; 0 at centre. Percentage:
    100 (cot(psi_R) - cot(psi_L)) / (track / wheelbase), NaN where |psi_b| < 0.5 deg.
    Floats or arrays.
    """
    lib = math if isinstance(psi_left + psi_right, float) else np
    return _ackermann_terms(axle, psi_left, psi_right, lib.sin(psi_left), lib.cos(psi_left),
                            lib.sin(psi_right), lib.cos(psi_right))[1:]


def _ackermann_terms(axle, psi_left, psi_right, y_left, x_left, y_right, x_right):
    """
    Return (psi_b, Ackermann error, Ackermann percentage) of two road-wheel angles (rad).

    The ideal outer angle: cot(psi_o*) = cot(psi_i) + t track / wheelbase (t = sign(psi_b)),
    |psi_o*| = |atan2(z, x_i + z track / wheelbase)| with z = t y_i.
    """
    if not isinstance(psi_left + psi_right, float):
        numbers = np.empty((3, *np.shape(psi_left + psi_right)))
        with np.errstate(invalid='ignore', divide='ignore'):
            _ackermann_terms_array(axle, psi_left, psi_right, (y_left, x_left, y_right, x_right),
                                   numbers, np.empty((5, *numbers.shape[1:])))
        return tuple(numbers)
    ideal = axle.track / axle.wheelbase
    psi_b = _bicycle_angle(y_left, x_left, y_right, x_right)
    spread = y_left * x_right - x_left * y_right
    if not psi_b != 0.0:
        error = psi_b       # 0 at centre, NaN for NaN
    else:
        left_turn = psi_b > 0.0
        z, x_inner = (y_left, x_left) if left_turn else (-y_right, x_right)
        error = (abs(psi_right if left_turn else psi_left)
                 - abs(math.atan2(z, x_inner + ideal * z)))
    if not abs(psi_b) >= ACKERMANN_PERCENTAGE_MIN_ANGLE:
        return psi_b, error, math.nan
    return psi_b, error, 100.0 * spread / (y_left * y_right * ideal)


def _ackermann_terms_array(axle, psi_left, psi_right, headings, out, rows):
    """
    Write _ackermann_terms' (psi_b, error, percentage) of arrays into out's three rows.

    headings: (y_L, x_L, y_R, x_R) as _ackermann_terms takes them; rows: (5, ...) scratch.
    The float path's formulas, atan2 by _atan2_into: its ratio z / (x_i + z track / wheelbase)
    is small near centre, where atan is fastest.
    """
    y_left, x_left, y_right, x_right = headings
    psi_b, error, percentage = out
    product, spread, z, ratio, ideal_outer = rows
    ideal = axle.track / axle.wheelbase
    _bicycle_angle_array(y_left, x_left, y_right, x_right, psi_b, product, ideal_outer)
    np.multiply(y_left, x_right, out=spread)
    np.multiply(x_left, y_right, out=ratio)
    spread -= ratio
    left_turn = psi_b > 0.0
    np.negative(y_right, out=z)
    np.copyto(z, y_left, where=left_turn)
    np.copyto(ratio, x_right)
    np.copyto(ratio, x_left, where=left_turn)
    np.multiply(z, ideal, out=ideal_outer)
    ratio += ideal_outer
    _atan2_into(z, ratio, ideal_outer)
    np.abs(ideal_outer, out=ideal_outer)
    np.copyto(error, psi_left)
    np.copyto(error, psi_right, where=left_turn)
    np.abs(error, out=error)
    error -= ideal_outer
    np.multiply(spread, 100.0 / ideal, out=percentage)
    percentage /= product
    centre = psi_b == 0.0
    if centre.any():
        error[centre] = 0.0
    np.abs(psi_b, out=ratio)
    np.copyto(percentage, np.nan, where=ratio < ACKERMANN_PERCENTAGE_MIN_ANGLE)   # NaN stays NaN


def rack_steering_angle(side, rack_travel):
    """
    Return delta_i, rad, of one AxleSide with the rack moved by r (m) along y_A.

    The root of A(r) sin(delta) + B(r) cos(delta) + D(r) = 0 on the branch through delta = 0 at
    r = 0. With s = sqrt(A^2 + B^2 - D^2) and sigma = -sign(A(0)), its cosine and sine are
    (-B D - sigma A s) / (A^2 + B^2) and (-A D + sigma B s) / (A^2 + B^2) (the root
    atan2(A, B) + sigma acos(-D / hypot(A, B))), so delta is one atan2 of them. NaN beyond the
    side's rack_reach (its tie rod toggles at the ends). Floats or arrays.
    """
    return _rack_solution(side, _within(rack_travel, side.rack_reach))[0]


def rack_steering_rate(side, rack_travel):
    """
    Return d(delta_i)/dr, rad/m, of one AxleSide at rack travel r (m); infinite at a toggle.

    Implicit differentiation of the constraint: d(delta)/dr = -(A' sin(delta) + B' cos(delta)
    + D') / (A cos(delta) - B sin(delta)), whose denominator is -sigma s at the root.
    """
    return _rack_solution(side, _within(rack_travel, side.rack_reach))[1]


def within_reach(axle, theta):
    """Return theta (rad, float or array), NaN where it lies beyond the axle's reach."""
    return _within(theta, axle.reach)


def placed_axle(axle, origin):
    """
    Return the AxleGeometry of axle with A's origin at origin: its positions in another frame.

    origin: (x, y, z), m, of A's origin in that frame (A's axes), such as a URDF's B. Every
    position (each C_i's origin, the tie-rod joints) moves by it, so solve_axle's positions, P
    and the grounds are in that frame; angles, the linkage and the reaches are the same. The
    reaches are worked out here, as parameters.axle_from_parameters does.
    """
    def moved(point):
        return tuple(p + o for p, o in zip(point, origin))
    placed = replace(axle, **{side.name: replace(
        side, origin=moved(side.origin), tie_rod_inner=moved(side.tie_rod_inner),
        tie_rod_outer=moved(side.tie_rod_outer)) for side in axle.sides})
    placed.reach, placed.bicycle_angle_reach    # cached properties
    return placed


def reach_within_limits(axle, limits):
    """
    Return (theta_lo, theta_hi), rad: the reach narrowed to where each delta_i is within limits.

    limits: ((low, high) of delta_L, the same of delta_R), rad, such as a URDF's steering joint
    limits; (-inf, inf) for none. Each delta_i rises with theta over the reach (theta > 0 steers
    both wheels left), so each end of the reach is kept, or moved in to where the first wheel
    meets its limit (bisection from theta = 0, _INVERSE_ITERATIONS halvings). The ends are
    included; theta = 0 must be within the limits.
    """
    def within(theta):
        return all(low <= delta <= high
                   for delta, (low, high) in zip(_linkage(axle, theta)[1], limits))
    ends = []
    for end in axle.reach:
        inside, outside = (end, end) if within(end) else (0.0, end)
        for _ in range(_INVERSE_ITERATIONS if inside != outside else 0):
            middle = 0.5 * (inside + outside)
            inside, outside = (middle, outside) if within(middle) else (inside, middle)
        ends.append(inside)
    return tuple(ends)


def _within(value, interval):
    """Return value, NaN outside the closed interval (low, high); floats or arrays."""
    low, high = interval
    if isinstance(value, (int, float)):
        return float(value) if low <= value <= high else math.nan
    value = np.asarray(value, dtype=float)
    return np.where((value >= low) & (value <= high), value, np.nan)


def _rack_solution(side, rack_travel):
    """
    Return (delta_i, d(delta_i)/dr, (cos(delta_i), sin(delta_i))) at rack travel r (m).

    r within the side's reach (or NaN); floats or arrays.
    """
    t = side._tie_rod_terms
    if not isinstance(rack_travel, float):
        flat = np.asarray(rack_travel, dtype=float).reshape(-1)
        delta, rate, cos_d, sin_d, *scratch = np.empty((9, flat.size))
        with np.errstate(invalid='ignore', divide='ignore'):
            _rack_solution_array(t, flat, delta, rate, (cos_d, sin_d, *scratch))
        shape = np.shape(rack_travel)
        return delta.reshape(shape), rate.reshape(shape), (cos_d.reshape(shape),
                                                           sin_d.reshape(shape))
    a = t.a0 + t.a1 * rack_travel
    b = t.b0 + t.b1 * rack_travel
    d = -t.b0 + (t.e1 + rack_travel) * rack_travel
    # A^2 + B^2 - D^2 = A^2 + (B - D)(B + D): B + D vanishes at centre, where it is exact.
    slack = a * a + (b - d) * (t.b1 + t.e1 + rack_travel) * rack_travel
    if math.isnan(slack):   # beyond the reach; max(0.0, nan) would give 0.0, a toggle
        return math.nan, math.nan, (math.nan, math.nan)
    root = math.sqrt(max(0.0, slack)) * t.sign
    cos_d, sin_d = -b * d - a * root, -a * d + b * root
    norm = a * a + b * b
    cos_d, sin_d, delta = cos_d / norm, sin_d / norm, math.atan2(sin_d, cos_d)
    numerator = t.a1 * sin_d + t.b1 * cos_d + (t.e1 + 2.0 * rack_travel)
    # root is 0 at a toggle: +-inf there, as the array path.
    return delta, _divided(numerator, root), (cos_d, sin_d)


def _rack_solution_array(t, rack_travel, delta, rate, rows):
    """
    Write _rack_solution's numbers of a flat float array r (m) into delta, rate and rows.

    t: the side's _TieRodTerms; rows: (7, r.size), cos(delta_i) and sin(delta_i) into the first
    two, the rest scratch. The float path's operations in its order, atan2 by _atan2_into.
    """
    cos_d, sin_d, a, b, d, root, scratch = rows
    np.multiply(rack_travel, t.a1, out=a)
    a += t.a0
    np.multiply(rack_travel, t.b1, out=b)
    b += t.b0
    np.add(rack_travel, t.e1, out=scratch)
    scratch *= rack_travel
    np.subtract(scratch, t.b0, out=d)
    np.subtract(b, d, out=root)
    np.add(rack_travel, t.b1 + t.e1, out=scratch)
    root *= scratch
    root *= rack_travel
    np.multiply(a, a, out=scratch)
    root += scratch
    np.maximum(root, 0.0, out=root)     # NaN stays NaN: beyond the reach
    np.sqrt(root, out=root)
    if t.sign < 0.0:
        np.negative(root, out=root)
    np.multiply(b, d, out=cos_d)
    np.negative(cos_d, out=cos_d)
    np.multiply(a, root, out=scratch)
    cos_d -= scratch
    np.multiply(b, root, out=sin_d)
    np.multiply(a, d, out=scratch)
    sin_d -= scratch
    np.multiply(a, a, out=a)
    np.multiply(b, b, out=b)
    a += b                              # the norm A^2 + B^2
    _atan2_into(sin_d, cos_d, delta)
    cos_d /= a
    sin_d /= a
    np.multiply(sin_d, t.a1, out=rate)
    np.multiply(cos_d, t.b1, out=scratch)
    rate += scratch
    np.multiply(rack_travel, 2.0, out=scratch)
    scratch += t.e1
    rate += scratch
    rate /= root


def road_wheel_rate(kingpin, delta):
    """
    Return d(psi)/d(delta) of one wheel at kingpin angle delta (rad): u3 at delta = 0.

    psi = atan2(r21, r11) with (r11, r21) = Q + cos(delta) a1 + sin(delta) a2 (eq. 5;
    kinematics._RoadWheelTerms): for an untoed wheel r11 = u1^2 + (1 - u1^2) cos(delta),
    r21 = u1 u2 vers(delta) + u3 sin(delta). Floats or arrays.
    """
    terms = kingpin._road_wheel_terms
    lib = math if isinstance(delta, (int, float)) else np
    cos_d, sin_d = lib.cos(delta), lib.sin(delta)
    r11, r21 = _heading_vector(terms, cos_d, sin_d)
    return _heading_turn(terms, r11, r21, cos_d, sin_d) / (r11 * r11 + r21 * r21)


def _ackermann_wheel_gain(psi_b, shift):
    """Return d(psi_i)/d(psi_b) = sin^2(psi_i) / sin^2(psi_b), cot(psi_i) = cot(psi_b) + shift."""
    lib = math if isinstance(psi_b, (int, float)) else np
    sin_b, cos_b = lib.sin(psi_b), lib.cos(psi_b)
    return 1.0 / (1.0 + shift * (2.0 * sin_b * cos_b + shift * sin_b * sin_b))


def _linkage(axle, theta):
    """
    Return (rack travel, (delta_L, delta_R), their rates d(delta_i)/d(theta), cosines and sines).

    theta: rad, within the reach or NaN; floats or arrays. The last is ((cos(delta_L),
    sin(delta_L)), (cos(delta_R), sin(delta_R))) for the rack linkage, None for ackermann.
    """
    if axle.linkage == 'rack':
        rack = axle.rack_rate * theta
        left_delta, left_rate, left_cs = _rack_solution(axle.left, rack)
        right_delta, right_rate, right_cs = _rack_solution(axle.right, rack)
        return rack, (left_delta, right_delta), (axle.rack_rate * left_rate,
                                                 axle.rack_rate * right_rate), (left_cs, right_cs)
    psi_b = theta / axle.steering_ratio
    shifts = (-axle.ackermann_shift, axle.ackermann_shift)
    deltas = tuple(steering_angle_from_road_wheel_angle(side.knuckle, psi) for side, psi in
                   zip(axle.sides, ackermann_road_wheel_angles(axle, psi_b)))
    with np.errstate(invalid='ignore', divide='ignore'):
        rates = tuple(_divided(_ackermann_wheel_gain(psi_b, shift),
                               road_wheel_rate(side.knuckle, delta) * axle.steering_ratio)
                      for side, delta, shift in zip(axle.sides, deltas, shifts))
    return math.nan * theta, deltas, rates, (None, None)


def _divided(numerator, denominator):
    """
    Return numerator / denominator, by a zero as IEEE 754 and numpy divide: +-inf, 0 / 0 NaN.

    At a rack toggle, and at an end of a kingpin's road-wheel reach (d(psi_i)/d(delta_i) = 0),
    d(delta_i)/d(theta) is infinite; Python's float division would raise there.
    """
    if not isinstance(denominator, float) or denominator != 0.0:
        return numerator / denominator
    if numerator == 0.0 or math.isnan(numerator):
        return math.nan
    return math.copysign(math.inf, numerator) * math.copysign(1.0, denominator)


def solve_axle(axle, theta):
    """
    Return the AxleState of the axle at steering-wheel angle theta (rad; float or array).

    rack: r = rack_rate * theta, each delta_i in closed form (rack_steering_angle); ackermann:
    psi_b = theta / steering_ratio, psi_i (ackermann_road_wheel_angles), delta_i from each
    wheel's exact inverse. Then each wheel is solved at delta_i by kinematics' solve, with its
    steering terms in A (AxleSide), so that its positions are in A; the rack hands it cos(delta_i)
    and sin(delta_i). Beyond the reach every field but theta is NaN. A float theta gives floats
    and calls no numpy per operation (its wheel states are kinematics.solve_float's tuples); an
    array is solved _CHUNK angles at a time into scratch rows, so that they stay in cache.
    """
    if not isinstance(theta, (int, float)):
        return _solve_axle_array(axle, np.asarray(theta, dtype=float))
    rack, deltas, rates, _ = _linkage(axle, within_reach(axle, theta))
    left, right = wheels = tuple(solve_float(side, delta)
                                 for side, delta in zip(axle.sides, deltas))
    if axle.mounted:
        (psi_left, y_left, x_left), (psi_right, y_right, x_right) = (
            _knuckle_heading(side, wheel, delta)
            for side, wheel, delta in zip(axle.sides, wheels, deltas))
    else:   # the knuckles' headings are the wheels'
        psi_left, y_left, x_left = (left.road_wheel_angle, left.rotation[1][0],
                                    left.rotation[0][0])
        psi_right, y_right, x_right = (right.road_wheel_angle, right.rotation[1][0],
                                       right.rotation[0][0])
    psi_b, error, percentage = _ackermann_terms(axle, psi_left, psi_right, y_left, x_left,
                                                y_right, x_right)
    return AxleState(float(theta), rack, psi_b, deltas, rates, wheels,
                     *_body_terms(axle, left.jacking_height, right.jacking_height), error,
                     percentage)


def _knuckle_heading(side, wheel, delta):
    """
    Return (psi_i, r21, r11) of the knuckle at a float delta_i (rad): the linkage's heading.

    The wheel state's own (solve_float's) for an upright, straight wheel; else from the
    knuckle's (r11, r21) = Q + cos(delta) a1 + sin(delta) a2 (kinematics._RoadWheelTerms).
    """
    if side.kingpin.mounting is None:
        return wheel.road_wheel_angle, wheel.rotation[1][0], wheel.rotation[0][0]
    r11, r21 = _heading_vector(side.knuckle._road_wheel_terms, math.cos(delta), math.sin(delta))
    return math.atan2(r21, r11), r21, r11


def _knuckle_road_wheel_angles(axle, state):
    """Return (psi_L, psi_R), rad, of the knuckles of an array AxleState."""
    angles = []
    for side, wheel, delta in zip(axle.sides, state.wheels, state.steering_angles):
        if side.kingpin.mounting is None:
            angles.append(wheel.road_wheel_angle)
        else:
            r11, r21 = _heading_vector(side.knuckle._road_wheel_terms, np.cos(delta),
                                       np.sin(delta))
            angles.append(np.arctan2(r21, r11))
    return angles


def _body_terms(axle, height_left, height_right):
    """Return (body lift, m, body roll, rad) of the two jacking heights (floats, m)."""
    return 0.5 * (height_left + height_right), math.atan((height_left - height_right)
                                                         / axle.lateral_distance)


def _solve_axle_array(axle, theta):
    """Return the AxleState of a float array theta (rad), _CHUNK angles at a time."""
    flat = theta.reshape(-1)
    count = flat.size
    low, high = axle.reach
    # The axle's ten numbers and each wheel field of both wheels (left, then right) in one
    # allocation, which the kernel backs with huge pages: fewer page faults than 19 arrays.
    shapes = ((10, count), *((2, count, *own) for own in _FIELD_SHAPES))
    sizes = [math.prod(shape) for shape in shapes]
    numbers, *wheels = (part.reshape(shape) for part, shape in zip(
        np.split(np.empty(sum(sizes)), np.cumsum(sizes)[:-1]), shapes))
    # Scratch rows of a chunk: 14, theta within the reach where some of it is not; 0 to 13, the
    # linkage's (7 a side, each side's cos(delta_i) and sin(delta_i) first); once the wheels are
    # solved, 5 to 8 their headings, 0 to 4 the Ackermann terms' and then 0 and 1 the roll's.
    scratch = np.empty((15, min(count, _CHUNK)))
    wheel_rows = [_chunk_rows(count) for _ in axle.sides]
    with np.errstate(invalid='ignore', divide='ignore'):
        for start in range(0, count, _CHUNK):
            stop = min(start + _CHUNK, count)
            rows = scratch[:, :stop - start]
            rack, psi_b, *deltas_and_rates, lift, roll, error, percentage = numbers[:, start:stop]
            deltas, rates = deltas_and_rates[:2], deltas_and_rates[2:]
            chunk = flat[start:stop]
            if not low <= chunk.min() <= chunk.max() <= high:     # NaN fails too
                within = rows[14]
                np.copyto(within, np.nan)
                np.copyto(within, chunk, where=(chunk >= low) & (chunk <= high))
                chunk = within
            cosines_sines = _linkage_array(axle, chunk, rack, deltas, rates, rows[:14])
            left, right = ([field[index, start:stop] for field in wheels] for index in range(2))
            headings = rows[5:9]    # (r21, r11) of each wheel, contiguous: each is read often
            for side, delta, cosine_sine, own_rows, fields, heading in zip(
                    axle.sides, deltas, cosines_sines, wheel_rows, (left, right),
                    (headings[:2], headings[2:])):
                own_rows = own_rows[:, :stop - start]
                _solve_chunk(side._terms, side.wheel_radius, delta, own_rows, fields, cosine_sine)
                # The knuckle's (r21, r11) = (their columns of linear) @ (ss, sc, 1), the rows
                # solve left
                np.matmul(side._heading_terms, own_rows[:3], out=heading)
            # The knuckles' psi_i: the wheels' own where upright and straight.
            psis = [fields[8] if side.kingpin.mounting is None
                    else np.arctan2(heading[0], heading[1], out=row)
                    for side, fields, heading, row in zip(
                        axle.sides, (left, right), (headings[:2], headings[2:]), rows[9:11])]
            _ackermann_terms_array(axle, *psis, headings, (psi_b, error, percentage), rows[:5])
            np.subtract(left[7], right[7], out=roll)
            roll /= axle.lateral_distance
            _small_atan_into(roll, rows[:2])
            np.add(left[7], right[7], out=lift)
            lift *= 0.5
    shape = theta.shape
    rack, psi_b, delta_left, delta_right, rate_left, rate_right, lift, roll, error, percentage = (
        row.reshape(shape)[()] for row in numbers)
    return AxleState(
        theta[()], rack, psi_b, (delta_left, delta_right), (rate_left, rate_right),
        tuple(WheelState(*(field[index].reshape(shape + field.shape[2:])[()]
                           for field in wheels)) for index in range(2)),
        lift, roll, error, percentage)


def _atan2_into(y, x, out):
    """
    Write atan2(y, x), rad, of float arrays into out, as atan(y / x) plus copysign(pi, y).

    The pi is added where x's sign bit is set (x < 0, or -0); two thirds of np.arctan2's cost.
    y = x = 0 gives NaN, where atan2 gives 0 or +-pi; the callers' x and y never both vanish.
    """
    np.divide(y, x, out=out)
    np.arctan(out, out=out)
    behind = np.signbit(x)
    if behind.any():    # rare: an angle beyond 90 degrees either way
        np.add(out, np.copysign(np.pi, y), out=out, where=behind)


# atan(x) = x - x^3/3 + x^5/5 - ... : where |x| <= this, the terms to x^9 leave an error below
# x^11 / 11, under a hundredth of an ulp of x.
_ATAN_SERIES_LIMIT = 0.02


def _small_atan_into(x, rows):
    """
    Replace a float array x by atan(x), rad; rows: (2, x.size) scratch.

    By its series where every |x| <= _ATAN_SERIES_LIMIT (as a body roll of rigid tyres, h / track
    with h a few mm): exact to round-off at a third of np.arctan's cost. Else np.arctan.
    """
    square, series = rows
    np.abs(x, out=square)
    if not square.max() <= _ATAN_SERIES_LIMIT:
        np.arctan(x, out=x)
        return
    np.multiply(x, x, out=square)
    np.multiply(square, 1.0 / 9.0, out=series)
    series -= 1.0 / 7.0
    series *= square
    series += 1.0 / 5.0
    series *= square
    series -= 1.0 / 3.0
    series *= square
    series *= x
    x += series


def _linkage_array(axle, theta, rack, deltas, rates, rows):
    """
    Write _linkage's rack travel, deltas and rates of a flat array theta into the arrays given.

    rows: (14, theta.size) scratch. Return the wheels' (cos(delta_i), sin(delta_i)) (rows of
    rows) for the rack linkage, (None, None) for ackermann.
    """
    if axle.linkage != 'rack':
        rack[...], ackermann_deltas, ackermann_rates, cosines_sines = _linkage(axle, theta)
        for target, value in zip((*deltas, *rates), (*ackermann_deltas, *ackermann_rates)):
            target[...] = value
        return cosines_sines
    np.multiply(theta, axle.rack_rate, out=rack)
    for side, delta, rate, side_rows in zip(axle.sides, deltas, rates, (rows[:7], rows[7:])):
        _rack_solution_array(side._tie_rod_terms, rack, delta, rate, side_rows)
        rate *= axle.rack_rate
    return (rows[0], rows[1]), (rows[7], rows[8])


def steering_wheel_torque(state, moments):
    """
    Return Q, N m: the ground's loads as a torque on the steering wheel, positive turning left.

    Q = M_L d(delta_L)/d(theta) + M_R d(delta_R)/d(theta), moments = (M_L, M_R) the kingpin
    moments (N m, kinematics.kingpin_moment_at with each AxleSide and its contact point): the
    generalised force of the loads on theta, by virtual work. For vertical loads F_z,i alone,
    Q = -d(F_zL h_L + F_zR h_R)/d(theta). Floats or arrays.
    """
    return _generalised_force(state.steering_rates, moments)


def _generalised_force(rates, moments):
    """Return M_L d(delta_L)/d(theta) + M_R d(delta_R)/d(theta) of (rates, moments) pairs."""
    (rate_left, rate_right), (moment_left, moment_right) = rates, moments
    return moment_left * rate_left + moment_right * rate_right


def steering_wheel_torque_at(axle, theta, wrenches):
    """
    Return Q, N m, at steering-wheel angle theta (rad) of the ground's wrenches on the tyres.

    wrenches: ((F_L, tau_L), (F_R, tau_R)), the ground's force (N) and couple (N m; None: no
    couple) on each tyre at its contact point, in A. Q is steering_wheel_torque of solve_axle's
    state with each wheel's kingpin moment of its wrench at its contact point T_i
    (kinematics.kingpin_moment_at). A float theta solves only what Q needs, the linkage and the
    two contact points (kinematics.contact_point_float), not the rest of the wheels' states nor
    the axle's bicycle angle, Ackermann terms and body heights: a node that publishes only the
    steering loads saves that work. NaN beyond the reach. Floats or arrays (wrenches broadcast
    against theta).
    """
    left, right = axle.sides
    if isinstance(theta, (int, float)):
        _, (delta_left, delta_right), rates, _ = _linkage(axle, within_reach(axle, theta))
        contact_left = contact_point_float(left, delta_left)
        contact_right = contact_point_float(right, delta_right)
    else:
        state = solve_axle(axle, theta)
        rates = state.steering_rates
        contact_left, contact_right = (wheel.contact_point for wheel in state.wheels)
    (force_left, couple_left), (force_right, couple_right) = wrenches
    return _generalised_force(rates, (
        kingpin_moment_at(left, contact_left, force_left, couple_left),
        kingpin_moment_at(right, contact_right, force_right, couple_right)))


def rack_force(axle, torque):
    """
    Return the force on the rack, N, along +y_A, of steering-wheel torque Q (N m).

    Q / (dr/d(theta)): the same loads as a force on the rack (virtual work); NaN for the
    ackermann linkage, which has no rack.
    """
    return torque / axle.rack_rate


def steering_wheel_angle_from_bicycle_angle(axle, psi_b):
    """
    Return theta, rad, at which the axle's bicycle angle is psi_b (rad); NaN beyond its reach.

    ackermann: theta = steering_ratio psi_b, exact. rack: psi_b(theta) increases over the reach,
    so the root is bracketed by the reach and found by Newton's method with the closed-form
    derivative d(psi_b)/d(theta) (from d(delta_i)/d(theta) and d(psi_i)/d(delta_i)), each step
    safeguarded by bisection, to round-off. psi_b: a float (gives a float, computed with floats
    only, about 100 times faster than through an array of one) or an array.
    """
    low, high = axle.bicycle_angle_reach
    if isinstance(psi_b, (int, float)):
        if not low <= psi_b <= high:
            return math.nan
        if axle.linkage == 'ackermann':
            return axle.steering_ratio * float(psi_b)
        return _rack_inverse_float(axle, float(psi_b))
    target = np.asarray(psi_b, dtype=float)
    valid = (target >= low) & (target <= high)
    if axle.linkage == 'ackermann':
        theta = np.where(valid, axle.steering_ratio * target, np.nan)
    else:
        theta = _rack_inverse(axle, target, valid)
    return float(theta) if isinstance(psi_b, (int, float)) else theta


def _rack_inverse(axle, target, valid):
    """Return theta of bicycle angles target (array) on the rack linkage; NaN where not valid."""
    low, high = axle.reach
    lower = np.where(valid, low, np.nan)
    upper = np.where(valid, high, np.nan)
    start = np.where(valid, target, 0.0) / _bicycle_rate(axle, solve_axle(axle, np.zeros(1)))[0]
    theta = np.clip(start, lower, upper)
    for _ in range(_INVERSE_ITERATIONS):
        state = solve_axle(axle, theta)
        residual = state.bicycle_angle - target
        lower = np.where(residual <= 0.0, theta, lower)
        upper = np.where(residual >= 0.0, theta, upper)
        with np.errstate(invalid='ignore', divide='ignore'):
            newton = theta - residual / _bicycle_rate(axle, state)
        step = np.where((newton > lower) & (newton < upper), newton, 0.5 * (lower + upper))
        done = ~valid | (residual == 0.0) | (np.abs(step - theta) <= 4e-16 * np.abs(theta))
        theta = np.where(residual == 0.0, theta, step)
        if done.all():
            break
    return np.where(valid, theta, np.nan)


def _rack_inverse_float(axle, target):
    """Return theta of a float bicycle angle target within the reach, rack linkage."""
    lower, upper = axle.reach
    theta = min(max(target / _rack_bicycle_angle_and_rate(axle, 0.0)[1], lower), upper)
    for _ in range(_INVERSE_ITERATIONS):
        psi_b, rate = _rack_bicycle_angle_and_rate(axle, theta)
        residual = psi_b - target
        if residual == 0.0:
            return theta
        if residual < 0.0:
            lower = theta
        else:
            upper = theta
        newton = theta - residual / rate if rate != 0.0 else math.nan
        step = newton if lower < newton < upper else 0.5 * (lower + upper)
        done = abs(step - theta) <= 4e-16 * abs(theta)
        theta = step
        if done:
            break
    return theta


def _rack_bicycle_angle_and_rate(axle, theta):
    """
    Return (psi_b, d(psi_b)/d(theta)) of the rack linkage at a float theta within the reach.

    The floats-only form of solve_axle's bicycle angle and _bicycle_rate: each delta_i and
    d(delta_i)/dr in closed form (_rack_solution), the heading (r21, r11) of each wheel (eq. 5)
    and d(psi_i)/d(delta_i) (road_wheel_rate), without the rest of the wheel states.
    """
    rack = axle.rack_rate * theta
    headings, sines, rates = [], [], []
    for side in axle.sides:
        delta, delta_rate, (cos_d, sin_d) = _rack_solution(side, rack)
        terms = side.knuckle._road_wheel_terms
        r11, r21 = _heading_vector(terms, cos_d, sin_d)
        norm = r11 * r11 + r21 * r21
        headings += [r21, r11]
        sines.append((r21 / math.sqrt(norm), r11 / math.sqrt(norm)))
        rates.append(axle.rack_rate * delta_rate * _heading_turn(terms, r11, r21, cos_d, sin_d)
                     / norm)
    (sin_left, cos_left), (sin_right, cos_right) = sines
    rate_left, rate_right = rates
    sin_sum = sin_left * cos_right + cos_left * sin_right
    denominator = (2.0 * sin_left * sin_right) ** 2 + sin_sum * sin_sum
    rate = ((2.0 * sin_right * sin_right * rate_left + 2.0 * sin_left * sin_left * rate_right)
            / denominator if denominator > 0.0 else 0.5 * (rate_left + rate_right))
    return _bicycle_angle(*headings), rate


def _bicycle_rate(axle, state):
    """
    Return d(psi_b)/d(theta) of an array AxleState.

    From cot(psi_b) = (cot(psi_L) + cot(psi_R)) / 2: d(psi_b) = (2 sin^2(psi_R) d(psi_L) +
    2 sin^2(psi_L) d(psi_R)) / ((2 sin(psi_L) sin(psi_R))^2 + sin^2(psi_L + psi_R)), which
    tends to the mean of the two at centre.
    """
    psi_left, psi_right = _knuckle_road_wheel_angles(axle, state)
    rate_left, rate_right = (rate * road_wheel_rate(side.knuckle, delta) for rate, side, delta in
                             zip(state.steering_rates, axle.sides, state.steering_angles))
    sin_left, sin_right = np.sin(psi_left), np.sin(psi_right)
    denominator = (2.0 * sin_left * sin_right) ** 2 + np.sin(psi_left + psi_right) ** 2
    with np.errstate(invalid='ignore', divide='ignore'):
        rate = (2.0 * sin_right ** 2 * rate_left + 2.0 * sin_left ** 2 * rate_right) / denominator
    return np.where(denominator > 0.0, rate, 0.5 * (rate_left + rate_right))
