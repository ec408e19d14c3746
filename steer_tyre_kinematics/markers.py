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
The geometry of the node's RViz markers, as numbers: no rclpy, no numpy.

marker_geometry(geometry, state, wheel_width) gives what the five markers of the ``markers``
topic show, in frame C (m): the wheel as a cylinder, the kingpin axis as an arrow, T and T0 as
spheres and the contact drift as the arc of the rim from T0 to T. marker_messages fills a
visualization_msgs/msg/MarkerArray from it. For the steered axle, marker_geometry takes an
axle.AxleSide and its wheel's state (in frame A), and linkage_lines(axle, state) gives the rack
and the tie rods. Sizes are fractions of R_w, so the markers keep their
proportions for any wheel; colours are RGBA in [0, 1].
"""

import math
from typing import NamedTuple

from .kinematics import quaternion_product

# One namespace; the ids are stable, so every MarkerArray replaces the one before in RViz.
NAMESPACE = 'steer_tyre_kinematics'
WHEEL_ID, KINGPIN_ID, CONTACT_POINT_ID, ORIGINAL_CONTACT_POINT_ID, CONTACT_DRIFT_ID = range(5)

# Points of the rim arc from T0 to T (both included), evenly spread in the drift angle.
RIM_ARC_POINTS = 33
# The kingpin arrow starts at P on the ground and rises this many R_w, to above the wheel...
KINGPIN_RISE = 2.2
# ...but is never longer than this many R_w (a kingpin tilted far from the vertical).
KINGPIN_MAX_LENGTH = 4.4
# Sizes, in R_w: arrow shaft and head diameters and head length, sphere diameter, line width.
KINGPIN_SHAFT_DIAMETER = 0.03
KINGPIN_HEAD_DIAMETER = 0.08
KINGPIN_HEAD_LENGTH = 0.15
POINT_DIAMETER = 0.05
ARC_LINE_WIDTH = 0.015

WHEEL_COLOR = (0.25, 0.25, 0.25, 0.5)
KINGPIN_COLOR = (1.0, 0.55, 0.0, 1.0)
CONTACT_POINT_COLOR = (0.85, 0.1, 0.1, 1.0)
ORIGINAL_CONTACT_POINT_COLOR = (0.1, 0.35, 0.95, 1.0)
CONTACT_DRIFT_COLOR = (0.1, 0.7, 0.2, 1.0)

# RViz draws a cylinder along its local z axis; this turn about x (-90 deg) takes z onto y, the
# wheel's spin axis y_w: (x, y, z, w) of the rotation.
# The steered axle's linkage (axle_node.py): the rack and the two tie rods, one LINE_LIST.
LINKAGE_COLOR = (0.55, 0.55, 0.6, 1.0)
LINKAGE_LINE_WIDTH = 0.04

_Z_ONTO_Y = (-math.sqrt(0.5), 0.0, 0.0, math.sqrt(0.5))


class MarkerGeometry(NamedTuple):
    """What the markers show, in frame C: points in m, quaternions (x, y, z, w), sizes in m."""

    wheel_position: tuple
    """Centre of the wheel cylinder: W."""
    wheel_orientation: tuple
    """Orientation of the cylinder: R(u, delta) after a turn taking its local z onto y_w."""
    wheel_scale: tuple
    """(2 R_w, 2 R_w, wheel width): diameter in its local x and y, width along its axis."""
    kingpin_points: tuple
    """(start, end) of the arrow: P and P + L u, L = KINGPIN_RISE R_w / u3 at most."""
    kingpin_scale: tuple
    """(shaft diameter, head diameter, head length)."""
    contact_point: tuple
    """T."""
    original_contact_point: tuple
    """T0."""
    point_scale: tuple
    """(d, d, d): the diameter of the spheres at T and T0."""
    arc_points: tuple
    """RIM_ARC_POINTS rim points from T0 to T: W + R_w R (sin b, 0, -cos b), b in [0, beta]."""
    arc_width: float
    """Line width of the arc."""


def kingpin_length(geometry):
    """Return the length L, m, of the kingpin arrow: from P to KINGPIN_RISE R_w above it."""
    radius = geometry.wheel_radius
    return min(KINGPIN_RISE * radius / geometry.kingpin_axis[2], KINGPIN_MAX_LENGTH * radius)


def rim_arc(state, radius, count=RIM_ARC_POINTS):
    """
    Return count points of the rim from T0 to T, in C, m.

    The rim point at angle b from T0 is W + R_w (sin b x_w - cos b z_w), x_w and z_w the first
    and third columns of R; b runs evenly from 0 to the contact drift beta. The end points are
    the state's T0 and T themselves.
    """
    (r11, _, r13), (r21, _, r23), (r31, _, r33) = state.rotation
    w_x, w_y, w_z = state.wheel_center
    beta = state.contact_drift
    points = [state.original_contact_point]
    for index in range(1, count - 1):
        angle = beta * index / (count - 1)
        a, b = radius * math.sin(angle), radius * math.cos(angle)
        points.append((w_x + a * r11 - b * r13, w_y + a * r21 - b * r23, w_z + a * r31 - b * r33))
    points.append(state.contact_point)
    return tuple(points)


def marker_geometry(geometry, state, wheel_width):
    """
    Return the MarkerGeometry of a float kinematics.WheelState (solve_float) of geometry.

    wheel_width: m, the width of the wheel cylinder.
    """
    radius = geometry.wheel_radius
    length = kingpin_length(geometry)
    p_x, p_y, p_z = geometry.ground_point
    u_x, u_y, u_z = geometry.kingpin_axis
    point_diameter = POINT_DIAMETER * radius
    return MarkerGeometry(
        wheel_position=tuple(state.wheel_center),
        wheel_orientation=quaternion_product(state.quaternion, _Z_ONTO_Y),
        wheel_scale=(2.0 * radius, 2.0 * radius, wheel_width),
        kingpin_points=((p_x, p_y, p_z),
                        (p_x + length * u_x, p_y + length * u_y, p_z + length * u_z)),
        kingpin_scale=(KINGPIN_SHAFT_DIAMETER * radius, KINGPIN_HEAD_DIAMETER * radius,
                       KINGPIN_HEAD_LENGTH * radius),
        contact_point=tuple(state.contact_point),
        original_contact_point=tuple(state.original_contact_point),
        point_scale=(point_diameter, point_diameter, point_diameter),
        arc_points=rim_arc(state, radius),
        arc_width=ARC_LINE_WIDTH * radius)


def linkage_lines(axle, state):
    """
    Return the rack and the tie rods of a float axle.AxleState, as LINE_LIST points in A, m.

    Pairs of points: the rack from J_L(r) to J_R(r), then each tie rod from J_i(r) to
    K_i(delta_i). Empty for the ackermann linkage, which has no rack.
    """
    if axle.linkage != 'rack':
        return ()
    inner = [side.rack_point(state.rack_travel) for side in axle.sides]
    outer = [side.steering_arm_point(delta)
             for side, delta in zip(axle.sides, state.steering_angles)]
    return (inner[0], inner[1], inner[0], outer[0], inner[1], outer[1])
