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
The pose is the product of homogeneous transforms Trans(P) Rot Trans(-P). The contact point is
the lowest of finely sampled rim points, refined by Newton's method on the rim angle.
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


def steered_wheel(geometry, deltas, samples=3600, newton_steps=8):
    """Return the BruteForceState of geometry (a KingpinGeometry) for 1-d deltas (rad)."""
    deltas = np.asarray(deltas, dtype=float).reshape(-1)
    radius = geometry.wheel_radius
    axis = kingpin_direction(geometry.caster_angle, geometry.lean_angle)
    ground_point = np.array([geometry.kingpin_offset_x, geometry.kingpin_offset_y, -radius])

    rotations = np.zeros((len(deltas), 4, 4))
    rotations[:, :3, :3] = rotation_exponential(axis, deltas)
    rotations[:, 3, 3] = 1.0
    poses = _translation(ground_point) @ rotations @ _translation(-ground_point)

    # Rim point at angle t in W: R_w (cos t, 0, sin t); its height in C is
    # pose_z3 + R_w (pose_z0 cos t + pose_z2 sin t).
    height_x, height_z = poses[:, 2, 0, None], poses[:, 2, 2, None]
    rim_angles = np.linspace(0.0, 2.0 * np.pi, samples, endpoint=False)
    heights = height_x * np.cos(rim_angles) + height_z * np.sin(rim_angles)
    lowest = rim_angles[np.argmin(heights, axis=1)]
    height_x, height_z = height_x[:, 0], height_z[:, 0]
    for _ in range(newton_steps):
        slope = -height_x * np.sin(lowest) + height_z * np.cos(lowest)
        curvature = -height_x * np.cos(lowest) - height_z * np.sin(lowest)
        lowest = lowest - slope / curvature

    def in_car_frame(points_in_wheel_frame):
        return np.einsum('nij,nj->ni', poses, points_in_wheel_frame)[:, :3]

    ones, zeros = np.ones_like(lowest), np.zeros_like(lowest)
    spin_axis = poses[:, :3, 1]
    return BruteForceState(
        wheel_center=in_car_frame(np.stack([zeros, zeros, zeros, ones], axis=-1)),
        rotation=poses[:, :3, :3],
        camber=np.arctan2(spin_axis[:, 2], np.hypot(spin_axis[:, 0], spin_axis[:, 1])),
        contact_point=in_car_frame(np.stack(
            [radius * np.cos(lowest), zeros, radius * np.sin(lowest), ones], axis=-1)),
        contact_drift=np.angle(np.exp(1j * (lowest + 0.5 * np.pi))),
        original_contact_point=in_car_frame(np.stack([zeros, zeros, -radius * ones, ones],
                                                     axis=-1)),
    )
