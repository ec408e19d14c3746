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
The ``markers`` message: a visualization_msgs/msg/MarkerArray of markers.MarkerGeometry.

new_marker_array() preallocates the five markers with what never changes (namespace, ids,
types, action ADD, colours, identity orientations); fill_marker_array() writes a stamp, a
frame_id and a MarkerGeometry into it in place. new_linkage_marker() and fill_linkage_marker()
do the same for the steered axle's rack and tie rods (markers.linkage_lines).
"""

from geometry_msgs.msg import Point
from visualization_msgs.msg import Marker
from visualization_msgs.msg import MarkerArray

from .markers import CONTACT_DRIFT_COLOR
from .markers import CONTACT_DRIFT_ID
from .markers import CONTACT_POINT_COLOR
from .markers import CONTACT_POINT_ID
from .markers import KINGPIN_COLOR
from .markers import KINGPIN_ID
from .markers import LINKAGE_COLOR
from .markers import LINKAGE_LINE_WIDTH
from .markers import NAMESPACE
from .markers import ORIGINAL_CONTACT_POINT_COLOR
from .markers import ORIGINAL_CONTACT_POINT_ID
from .markers import RIM_ARC_POINTS
from .markers import WHEEL_COLOR
from .markers import WHEEL_ID

# id -> (type, colour), in id order: the order of the markers in the array.
MARKERS = {
    WHEEL_ID: (Marker.CYLINDER, WHEEL_COLOR),
    KINGPIN_ID: (Marker.ARROW, KINGPIN_COLOR),
    CONTACT_POINT_ID: (Marker.SPHERE, CONTACT_POINT_COLOR),
    ORIGINAL_CONTACT_POINT_ID: (Marker.SPHERE, ORIGINAL_CONTACT_POINT_COLOR),
    CONTACT_DRIFT_ID: (Marker.LINE_STRIP, CONTACT_DRIFT_COLOR),
}


def new_marker_array(namespace=NAMESPACE):
    """Return the MarkerArray of the five markers in namespace, ready for fill_marker_array."""
    array = MarkerArray()
    for marker_id, (marker_type, color) in sorted(MARKERS.items()):
        marker = Marker(ns=namespace, id=marker_id, type=marker_type, action=Marker.ADD)
        marker.pose.orientation.w = 1.0
        marker.color.r, marker.color.g, marker.color.b, marker.color.a = color
        if marker_type == Marker.ARROW:
            marker.points = [Point(), Point()]
        elif marker_type == Marker.LINE_STRIP:
            marker.points = [Point() for _ in range(RIM_ARC_POINTS)]
        array.markers.append(marker)
    return array


def _set_point(point, xyz):
    point.x, point.y, point.z = xyz


def _set_scale(marker, xyz):
    scale = marker.scale
    scale.x, scale.y, scale.z = xyz


def fill_marker_array(array, stamp, frame_id, geometry):
    """Write stamp, frame_id and a markers.MarkerGeometry into new_marker_array()'s array."""
    wheel, kingpin, contact, original, drift = array.markers
    for marker in array.markers:
        marker.header.stamp, marker.header.frame_id = stamp, frame_id
    _set_point(wheel.pose.position, geometry.wheel_position)
    orientation = wheel.pose.orientation
    orientation.x, orientation.y, orientation.z, orientation.w = geometry.wheel_orientation
    _set_scale(wheel, geometry.wheel_scale)
    for point, xyz in zip(kingpin.points, geometry.kingpin_points, strict=True):
        _set_point(point, xyz)
    _set_scale(kingpin, geometry.kingpin_scale)
    _set_point(contact.pose.position, geometry.contact_point)
    _set_scale(contact, geometry.point_scale)
    _set_point(original.pose.position, geometry.original_contact_point)
    _set_scale(original, geometry.point_scale)
    for point, xyz in zip(drift.points, geometry.arc_points, strict=True):
        _set_point(point, xyz)
    # A LINE_STRIP uses only scale.x, its line width.
    _set_scale(drift, (geometry.arc_width, 0.0, 0.0))
    return array


def new_linkage_marker(namespace):
    """Return the LINE_LIST marker of the axle's rack and tie rods, for fill_linkage_marker."""
    marker = Marker(ns=namespace, id=0, type=Marker.LINE_LIST, action=Marker.ADD)
    marker.pose.orientation.w = 1.0
    marker.color.r, marker.color.g, marker.color.b, marker.color.a = LINKAGE_COLOR
    return marker


def fill_linkage_marker(marker, stamp, frame_id, points, wheel_radius):
    """Write stamp, frame_id and markers.linkage_lines' points into new_linkage_marker()'s."""
    marker.header.stamp, marker.header.frame_id = stamp, frame_id
    if len(marker.points) != len(points):
        marker.points = [Point() for _ in points]
    for point, xyz in zip(marker.points, points, strict=True):
        _set_point(point, xyz)
    # A LINE_LIST uses only scale.x, its line width.
    _set_scale(marker, (LINKAGE_LINE_WIDTH * wheel_radius, 0.0, 0.0))
    return marker
