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
A brute-force reference for the steered wheel that shares none of the core's closed forms.

The kingpin direction is n_pi x n_L normalised (eq. 1), not eq. (2). The rotation is the matrix
exponential of delta [u]x by scaling and squaring of its Taylor series, not Rodrigues' formula.
The wheel as mounted (static camber gamma0 and toe tau0) is the disc turned by exponentials too,
exp(tau0 [k]x) exp(gamma0 [i]x): by the toe about the vertical, then by the camber about its own
forward axis. The ground is the plane through the lowest point of that disc, found as every
lowest point here is; P lies on it at (s_a, s_b). The pose is the product of homogeneous
transforms Trans(P) Rot Trans(-P) Mount. The contact point is the lowest of finely sampled rim
points, refined by Newton's method on the rim angle; the heading is the angle of x_w's
horizontal components, the jacking height the ground's height less the contact point's.
"""

from typing import NamedTuple

import numpy as np


class BruteForceState(NamedTuple):
    """Brute-force state of the steered wheel, stacked over delta; vectors in C, in m."""

    wheel_center: np.ndarray
    """(n, 3): origin of W."""
    rotation: np.ndarray
    """(n, 3, 3): maps W coordinates to C."""
    camber: np.ndarray
    """(n,): gamma, rad, the elevation of the spin axis y_w above the ground plane."""
    contact_point: np.ndarray
    """(n, 3): T, the lowest rim point."""
    contact_drift: np.ndarray
    """(n,): beta, rad, rim angle from T0 to T, positive towards +x_w."""
    original_contact_point: np.ndarray
    """(n, 3): T0, the rim point (0, 0, -R_w) of W."""
    road_wheel_angle: np.ndarray
    """(n,): psi, rad, the heading of x_w in the ground plane."""
    jacking_height: np.ndarray
    """(n,): h, m, the height of the ground (the lowest point at delta = 0) above T."""
    ground_point: np.ndarray
    """(3,): P, where the kingpin meets the ground."""


def kingpin_direction(caster_angle, lean_angle):
    """Return u = n_pi x n_L / |n_pi x n_L| from the plane normals of eq. (1), angles in rad."""
    caster_plane_normal = np.array([0.0, np.cos(lean_angle), np.sin(lean_angle)])
    lean_plane_normal = np.array([-np.cos(caster_angle), 0.0, np.sin(caster_angle)])
    direction = np.cross(caster_plane_normal, lean_plane_normal)
    return direction / np.linalg.norm(direction)


def rotation_exponential(axis, angles, terms=24):
    """
    Return exp(angle [axis]x) for each angle (rad), shape (n, 3, 3).

    The angle is halved s times until it is below 0.25 rad, the exponential of the small matrix
    is summed as a Taylor series, and the result is squared s times.
    """
    angles = np.asarray(angles, dtype=float).reshape(-1)
    skew = np.array([[0.0, -axis[2], axis[1]],
                     [axis[2], 0.0, -axis[0]],
                     [-axis[1], axis[0], 0.0]])
    halvings = int(np.ceil(np.log2(max(np.abs(angles).max(initial=0.0) / 0.25, 1.0))))
    small = angles[:, None, None] / 2.0 ** halvings * skew
    term = np.broadcast_to(np.eye(3), small.shape).copy()
    result = term.copy()
    for order in range(1, terms):
        term = term @ small / order
        result += term
    for _ in range(halvings):
        result = result @ result
    return result


def _translation(offset):
    transform = np.eye(4)
    transform[:3, 3] = offset
    return transform


def mounting_rotation(static_camber, static_toe):
    """Return the wheel as mounted, exp(tau0 [k]x) exp(gamma0 [i]x), (3, 3); angles in rad."""
    (toe,) = rotation_exponential((0.0, 0.0, 1.0), [static_toe])
    (camber,) = rotation_exponential((1.0, 0.0, 0.0), [static_camber])
    return toe @ camber


def lowest_rim_angles(rotations, samples=3600, newton_steps=8):
    """
    Return the rim angle t, rad, of the lowest rim point of each rotation's disc, (n,).

    Rim point at angle t in W: R_w (cos t, 0, sin t); its height in C is z_W + R_w (r31 cos t +
    r33 sin t): the lowest of samples, refined by Newton's method.
    """
    height_x, height_z = rotations[:, 2, 0, None], rotations[:, 2, 2, None]
    rim_angles = np.linspace(0.0, 2.0 * np.pi, samples, endpoint=False)
    heights = height_x * np.cos(rim_angles) + height_z * np.sin(rim_angles)
    lowest = rim_angles[np.argmin(heights, axis=1)]
    height_x, height_z = height_x[:, 0], height_z[:, 0]
    for _ in range(newton_steps):
        slope = -height_x * np.sin(lowest) + height_z * np.cos(lowest)
        curvature = -height_x * np.cos(lowest) - height_z * np.sin(lowest)
        lowest = lowest - slope / curvature
    return lowest


def mounted_ground_height(geometry):
    """Return z_c of the ground, m: the lowest rim point of the wheel as mounted, at the origin."""
    mount = mounting_rotation(geometry.static_camber, geometry.static_toe)
    (lowest,) = lowest_rim_angles(mount[None])
    return geometry.wheel_radius * (mount[2, 0] * np.cos(lowest) + mount[2, 2] * np.sin(lowest))


def steered_wheel(geometry, deltas, samples=3600, newton_steps=8):
    """Return the BruteForceState of geometry (a KingpinGeometry) for 1-d deltas (rad)."""
    deltas = np.asarray(deltas, dtype=float).reshape(-1)
    radius = geometry.wheel_radius
    axis = kingpin_direction(geometry.caster_angle, geometry.lean_angle)
    ground_height = mounted_ground_height(geometry)
    ground_point = np.array([geometry.kingpin_offset_x, geometry.kingpin_offset_y,
                             ground_height])
    mount = np.eye(4)
    mount[:3, :3] = mounting_rotation(geometry.static_camber, geometry.static_toe)

    rotations = np.zeros((len(deltas), 4, 4))
    rotations[:, :3, :3] = rotation_exponential(axis, deltas)
    rotations[:, 3, 3] = 1.0
    poses = _translation(ground_point) @ rotations @ _translation(-ground_point) @ mount
    lowest = lowest_rim_angles(poses, samples, newton_steps)

    def in_car_frame(points_in_wheel_frame):
        return np.einsum('nij,nj->ni', poses, points_in_wheel_frame)[:, :3]

    ones, zeros = np.ones_like(lowest), np.zeros_like(lowest)
    spin_axis, forward = poses[:, :3, 1], poses[:, :3, 0]
    contact_point = in_car_frame(np.stack(
        [radius * np.cos(lowest), zeros, radius * np.sin(lowest), ones], axis=-1))
    return BruteForceState(
        wheel_center=in_car_frame(np.stack([zeros, zeros, zeros, ones], axis=-1)),
        rotation=poses[:, :3, :3],
        camber=np.arctan2(spin_axis[:, 2], np.hypot(spin_axis[:, 0], spin_axis[:, 1])),
        contact_point=contact_point,
        contact_drift=np.angle(np.exp(1j * (lowest + 0.5 * np.pi))),
        original_contact_point=in_car_frame(np.stack([zeros, zeros, -radius * ones, ones],
                                                     axis=-1)),
        road_wheel_angle=np.angle(forward[:, 0] + 1j * forward[:, 1]),
        jacking_height=ground_height - contact_point[:, 2],
        ground_point=ground_point,
    )
