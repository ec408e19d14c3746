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
* W is fixed to the wheel centre and follows the steering, not the spin; it coincides with C at
  delta = 0. The wheel plane is the x_w z_w plane, y_w is the spin axis.

Sign conventions:

* caster angle phi (rad): rotation of the kingpin about y_c; phi < 0 tilts the top of the kingpin
  rearwards (the paper's example, phi = -5 deg, is ordinary positive caster with trail).
* lean angle theta (rad): rotation of the kingpin about x_c; theta > 0 tilts the top of the kingpin
  towards -y (inwards for a left wheel, the paper's example theta = 13 deg).
* steering angle delta (rad): right-handed rotation about the kingpin unit vector u, which points
  up; delta > 0 steers left.
* camber gamma (rad): gamma = asin(j . K), positive when the spin axis y_w points upwards, i.e. a
  right-handed rotation of the wheel plane about x: the top of the wheel leans towards -y.
* contact drift beta (rad): signed angle in the wheel plane from the original contact point T0 to
  the contact point T, positive where T lies towards +x_w.

All functions take delta as a Python float or as a numpy array of any shape; fields of the result
have the shape of delta followed by their own. A float gives floats and costs no numpy call per
scalar operation. A non-finite delta gives NaN.
"""

from dataclasses import dataclass
from functools import cached_property
import math
from types import SimpleNamespace
from typing import NamedTuple

import numpy as np

_SCALAR_MATH = SimpleNamespace(
    sin=math.sin, cos=math.cos, atan2=math.atan2, hypot=math.hypot, copysign=math.copysign,
    vector=lambda *components: np.array(components),
    matrix=lambda rows: np.array(rows))
_ARRAY_MATH = SimpleNamespace(
    sin=np.sin, cos=np.cos, atan2=np.arctan2, hypot=np.hypot, copysign=np.copysign,
    vector=lambda *components: np.stack(components, axis=-1),
    matrix=lambda rows: np.stack([np.stack(row, axis=-1) for row in rows], axis=-2))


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
        R_w, m, > 0: radius of the rigid wheel disc; the ground is at z_c = -R_w.

    """

    caster_angle: float
    lean_angle: float
    kingpin_offset_x: float
    kingpin_offset_y: float
    wheel_radius: float

    def __post_init__(self):
        for name in ('caster_angle', 'lean_angle', 'kingpin_offset_x', 'kingpin_offset_y',
                     'wheel_radius'):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise ValueError(f'{name} must be a real number, got {value!r}')
            if not math.isfinite(value):
                raise ValueError(f'{name} must be finite, got {value!r}')
            object.__setattr__(self, name, float(value))
        for name in ('caster_angle', 'lean_angle'):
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
        """P = (s_a, s_b, -R_w), m, in C: where the kingpin axis meets the ground (eq. 3)."""
        return (self.kingpin_offset_x, self.kingpin_offset_y, -self.wheel_radius)


class WheelState(NamedTuple):
    """Kinematic state of the steered wheel; every vector is expressed in C, in m."""

    wheel_center: np.ndarray
    """(..., 3): origin of W, d_P - R d_P (eq. 9)."""
    rotation: np.ndarray
    """(..., 3, 3): R(u, delta), maps W coordinates to C (eq. 5)."""
    quaternion: np.ndarray
    """(..., 4): the same rotation as (x, y, z, w), w >= 0."""
    camber: object
    """gamma, rad: asin(j . K) (eqs. 13-14); float or array of delta's shape."""
    contact_point: np.ndarray
    """(..., 3): T, the lowest point of the wheel rim."""
    contact_drift: object
    """beta, rad: angle in the wheel plane from T0 to T, positive towards +x_w."""
    original_contact_point: np.ndarray
    """(..., 3): T0, the rim point (0, 0, -R_w) of W (eqs. 16-17)."""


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


def solve(geometry, delta):
    """
    Return the WheelState of the wheel steered by delta about the kingpin.

    geometry: KingpinGeometry. delta: rad, float or array of any shape, right-handed about u
    (positive steers left). The state is computed from the homogeneous transformation
    C_T_W = [R(u, delta), d_P - R d_P; 0 1] (eqs. 4-5) and the rigid rim of the wheel disc.
    """
    if isinstance(delta, (int, float)):
        return _solve(geometry, float(delta) if math.isfinite(delta) else math.nan, _SCALAR_MATH)
    delta = np.asarray(delta, dtype=float)
    with np.errstate(invalid='ignore'):
        return _solve(geometry, np.where(np.isfinite(delta), delta, np.nan), _ARRAY_MATH)


def _solve(geometry, delta, xp):
    u1, u2, u3 = geometry.kingpin_axis
    s_a, s_b, p_z = geometry.ground_point
    radius = geometry.wheel_radius

    half_sin, half_cos = xp.sin(0.5 * delta), xp.cos(0.5 * delta)
    sin_d = 2.0 * half_sin * half_cos
    vers_d = 2.0 * half_sin * half_sin          # 1 - cos(delta), without cancellation near 0
    cos_d = 1.0 - vers_d

    # Rodrigues' rotation R(u, delta), eq. (5); r_ij is row i, column j.
    r11 = u1 * u1 * vers_d + cos_d
    r12 = u1 * u2 * vers_d - u3 * sin_d
    r13 = u1 * u3 * vers_d + u2 * sin_d
    r21 = u1 * u2 * vers_d + u3 * sin_d
    r22 = u2 * u2 * vers_d + cos_d
    r23 = u2 * u3 * vers_d - u1 * sin_d
    r31 = u1 * u3 * vers_d - u2 * sin_d
    r32 = u2 * u3 * vers_d + u1 * sin_d
    r33 = u3 * u3 * vers_d + cos_d

    # Wheel centre d_P - R d_P, eq. (9).
    w_x = s_a - (r11 * s_a + r12 * s_b + r13 * p_z)
    w_y = s_b - (r21 * s_a + r22 * s_b + r23 * p_z)
    w_z = p_z - (r31 * s_a + r32 * s_b + r33 * p_z)

    # gamma = asin(j_z) = asin(r32) (eqs. 13-14), as an atan2 that stays exact near +-pi/2.
    camber = xp.atan2(r32, xp.hypot(r12, r22))
    # The rim point W + R_w (sin(b) i - cos(b) k) is lowest where sin(b) r31 - cos(b) r33 is least.
    drift = xp.atan2(-r31, r33)
    rim_x, rim_z = radius * xp.sin(drift), -radius * xp.cos(drift)

    # Quaternion (u sin(delta/2), cos(delta/2)), its sign chosen so that w >= 0.
    sign = xp.copysign(1.0, half_cos)
    q_xyz = sign * half_sin

    return WheelState(
        wheel_center=xp.vector(w_x, w_y, w_z),
        rotation=xp.matrix(((r11, r12, r13), (r21, r22, r23), (r31, r32, r33))),
        quaternion=xp.vector(u1 * q_xyz, u2 * q_xyz, u3 * q_xyz, sign * half_cos),
        camber=camber,
        contact_point=xp.vector(w_x + r11 * rim_x + r13 * rim_z,
                                w_y + r21 * rim_x + r23 * rim_z,
                                w_z + r31 * rim_x + r33 * rim_z),
        contact_drift=drift,
        original_contact_point=xp.vector(w_x - radius * r13, w_y - radius * r23,
                                         w_z - radius * r33),
    )


def contact_drift(caster_angle, lean_angle, delta):
    """
    Return the contact drift beta, rad, in closed form (this package's replacement for eq. 21).

    beta = atan2(u2 sin(delta) - u1 u3 vers(delta), cos(delta) + u3^2 vers(delta)), that is
    tan(beta) = -r31 / r33 with R = R(u, delta). Its cosine is r33 / cos(gamma), which is what
    eqs. (18)-(20) give; eq. (21) as printed drops the 1 / cos(gamma) from the u3^2 vers term.
    Positive beta: T lies towards +x_w of T0. Depends on phi and theta only, not on s_a, s_b, R_w.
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
    sin^2(phi). Exact (it equals asin(r32)); kept as printed for comparison. Angles in rad.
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
    - (s_a cos(phi) sin(theta) + s_b cos(theta) sin(phi)) / N sin(delta) - R_w. Exact.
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
