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
Draw the node's RViz markers as doc/topics.md shows them: doc/figures/markers.png.

    python scripts/marker_picture.py           # writes doc/figures/markers.png
    python scripts/marker_picture.py --check   # fails when doc/figures/markers.png is out of date

The MarkerArray is filled by the node's own code (marker_messages.fill_marker_array of
markers.marker_geometry) for the default geometry at one steering angle, and draw() reads only
the message: poses, scales, points and colours, as RViz does. Needs rclpy's messages and
matplotlib (the validation extra).
"""

import argparse
import io
import math
import os
import sys

from builtin_interfaces.msg import Time
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.patches import Circle
import numpy as np
from steer_tyre_kinematics import markers
from steer_tyre_kinematics.files import atomic_output
from steer_tyre_kinematics.kinematics import solve_float
from steer_tyre_kinematics.marker_messages import fill_marker_array
from steer_tyre_kinematics.marker_messages import new_marker_array
from steer_tyre_kinematics.parameters import DEFAULTS
from steer_tyre_kinematics.parameters import geometry_from_parameters
from visualization_msgs.msg import Marker

PICTURE = os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, 'doc',
                       'figures', 'markers.png')
# Steered well to the right: the contact point has drifted about 10 deg along the rim.
DELTA_DEG = -45.0
LABELS = {markers.WHEEL_ID: 'wheel (CYLINDER)', markers.KINGPIN_ID: 'kingpin axis (ARROW)',
          markers.CONTACT_POINT_ID: 'contact point T (SPHERE)',
          markers.ORIGINAL_CONTACT_POINT_ID: 'original contact point T0 (SPHERE)',
          markers.CONTACT_DRIFT_ID: 'contact drift T0 to T (LINE_STRIP)'}
CIRCLE_SEGMENTS = 360


def marker_array(delta, values=DEFAULTS):
    """Return the MarkerArray the node publishes for steering angle delta (rad) and values."""
    geometry = geometry_from_parameters(values)
    array = new_marker_array()
    state = solve_float(geometry, delta)
    fill_marker_array(array, Time(), values['frame_id'],
                      markers.marker_geometry(geometry, state, values['wheel_width']))
    return array


def rotation_matrix(orientation):
    """Return the 3x3 rotation of a geometry_msgs Quaternion."""
    x, y, z, w = orientation.x, orientation.y, orientation.z, orientation.w
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def _position(pose):
    return np.array([pose.position.x, pose.position.y, pose.position.z])


def _color(marker):
    return (marker.color.r, marker.color.g, marker.color.b, marker.color.a)


def cylinder_lines(marker):
    """Return polylines (n, 3) of a CYLINDER marker: its two rims and a few generators."""
    angles = np.linspace(0.0, 2.0 * math.pi, CIRCLE_SEGMENTS + 1)
    rotation, centre = rotation_matrix(marker.pose.orientation), _position(marker.pose)
    half_x, half_y, half_z = marker.scale.x / 2, marker.scale.y / 2, marker.scale.z / 2
    rims = [np.stack([half_x * np.cos(angles), half_y * np.sin(angles),
                      np.full_like(angles, side * half_z)], axis=1) for side in (-1.0, 1.0)]
    generators = [np.array([[half_x * math.cos(a), half_y * math.sin(a), -half_z],
                            [half_x * math.cos(a), half_y * math.sin(a), half_z]])
                  for a in angles[:-1:CIRCLE_SEGMENTS // 16]]
    return [centre + line @ rotation.T for line in rims + generators]


def marker_lines(marker):
    """Return the polylines (n, 3), in the header frame, of an ARROW or LINE_STRIP marker."""
    return [np.array([[point.x, point.y, point.z] for point in marker.points])]


def _plot_2d(axes, shown, project):
    """Draw the markers shown on 2D axes, each point p of the header frame at project(p)."""
    by_type = {marker.type: marker for marker in shown}
    wheel = by_type[Marker.CYLINDER]
    for line in cylinder_lines(wheel):
        axes.plot(*project(line), color=_color(wheel), linewidth=1.0)
    for marker in (by_type[Marker.ARROW], by_type[Marker.LINE_STRIP]):
        for line in marker_lines(marker):
            axes.plot(*project(line), color=_color(marker), linewidth=2.5)
    for sphere in (marker for marker in shown if marker.type == Marker.SPHERE):
        (x,), (y,) = project(_position(sphere.pose)[None])
        axes.add_patch(Circle((x, y), sphere.scale.x / 2, color=_color(sphere), zorder=3))
    axes.set_aspect('equal')
    axes.grid(True, alpha=0.3)


def draw(array, title=''):
    """
    Return a Figure of a MarkerArray of the node, from the message's content alone.

    Three views of the same markers: in 3D; the wheel plane seen along the spin axis y_w (the
    cylinder's axis), where the drift is the arc of the rim from T0 to T; from above, near the
    ground.
    """
    shown = list(array.markers)
    by_type = {marker.type: marker for marker in shown}
    wheel, arrow = by_type[Marker.CYLINDER], by_type[Marker.ARROW]
    drift = by_type[Marker.LINE_STRIP]
    spheres = [marker for marker in shown if marker.type == Marker.SPHERE]
    radius = wheel.scale.x / 2
    frame_id = wheel.header.frame_id

    figure = Figure(figsize=(16, 6))
    figure.subplots_adjust(left=0.01, right=0.98, bottom=0.16, top=0.86, wspace=0.3)
    if title:
        figure.suptitle(title, fontsize=11)
    overview = figure.add_subplot(1, 3, 1, projection='3d')
    for line in cylinder_lines(wheel):
        overview.plot(*line.T, color=_color(wheel), linewidth=1.0)
    for marker in (arrow, drift):
        for line in marker_lines(marker):
            overview.plot(*line.T, color=_color(marker), linewidth=2.5)
    (shaft,) = marker_lines(arrow)
    overview.scatter(*shaft[1], color=_color(arrow), marker='^', s=60)
    for sphere in spheres:
        overview.scatter(*_position(sphere.pose), color=_color(sphere), s=30, depthshade=False)
    for set_limits in (overview.set_xlim, overview.set_ylim, overview.set_zlim):
        set_limits(-1.2 * radius, 1.2 * radius)
    overview.set_box_aspect((1.0, 1.0, 1.0))
    overview.view_init(elev=15.0, azim=-20.0)
    overview.tick_params(labelsize=7)
    overview.set_xlabel('x_c [m], forward', fontsize=9)
    overview.set_ylabel('y_c [m], left', fontsize=9)
    overview.set_zlabel('z_c [m], up', fontsize=9)
    overview.set_title(f'in frame C ({frame_id!r})', fontsize=10)

    # The cylinder's local x and y axes span the wheel plane: x_w and -z_w.
    rotation, centre = rotation_matrix(wheel.pose.orientation), _position(wheel.pose)
    plane = figure.add_subplot(1, 3, 2)
    _plot_2d(plane, shown, lambda points: ((points - centre) @ rotation[:, 0],
                                           -((points - centre) @ rotation[:, 1])))
    plane.set_xlim(-0.45 * radius, 0.45 * radius)
    plane.set_ylim(-1.1 * radius, -0.5 * radius)
    plane.set_xlabel('x_w [m], along the wheel')
    plane.set_ylabel('z_w [m]')
    (a_x, a_y), (b_x, b_y) = [(_position(sphere.pose) - centre) @ rotation[:, :2]
                              for sphere in spheres]
    drift_deg = math.degrees(abs(math.atan2(a_x * b_y - a_y * b_x, a_x * b_x + a_y * b_y)))
    plane.set_title(f'the wheel plane, seen along the spin axis y_w:\nT is {drift_deg:.1f} deg '
                    'along the rim from T0', fontsize=10)

    top = figure.add_subplot(1, 3, 3)
    _plot_2d(top, shown, lambda points: (points[:, 0], points[:, 1]))
    middle = np.mean([_position(sphere.pose) for sphere in spheres], axis=0)
    top.set_xlim(middle[0] - 0.3 * radius, middle[0] + 0.3 * radius)
    top.set_ylim(middle[1] - 0.3 * radius, middle[1] + 0.3 * radius)
    top.set_xlabel('x_c [m], forward')
    top.set_ylabel('y_c [m], left')
    top.set_title('from above, near the ground', fontsize=10)
    by_id = {marker.id: marker for marker in shown}
    handles = [top.plot([], [], color=_color(by_id[marker_id]), linewidth=3)[0]
               for marker_id in sorted(LABELS)]
    figure.legend(handles, [LABELS[marker_id] for marker_id in sorted(LABELS)],
                  loc='lower center', ncol=len(LABELS), fontsize=9, frameon=False)
    return figure


def picture_title(delta_deg=DELTA_DEG, values=DEFAULTS):
    """Return the picture's title: the steering angle and the geometry."""
    geometry = geometry_from_parameters(values)
    return (f'markers of steer_tyre_node at delta = {delta_deg:g} deg (steered right), '
            f'default geometry: phi = {math.degrees(geometry.caster_angle):g} deg, '
            f'theta = {math.degrees(geometry.lean_angle):g} deg, '
            f's_a = {1e3 * geometry.kingpin_offset_x:g} mm, '
            f's_b = {1e3 * geometry.kingpin_offset_y:g} mm, '
            f'R_w = {1e3 * geometry.wheel_radius:g} mm, wheel_width = '
            f'{1e3 * values["wheel_width"]:g} mm')


def render(array, title=''):
    """Return the PNG bytes of draw(array, title)."""
    figure = draw(array, title)
    FigureCanvasAgg(figure)
    stream = io.BytesIO()
    figure.savefig(stream, format='png', dpi=90, metadata={'Software': None})
    return stream.getvalue()


def main(argv=None):
    """Write doc/figures/markers.png, or with --check compare it with a fresh drawing."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[1])
    parser.add_argument('--check', action='store_true')
    parser.add_argument('--output', default=PICTURE)
    arguments = parser.parse_args(argv)
    picture = render(marker_array(math.radians(DELTA_DEG)), picture_title())
    if arguments.check:
        with open(arguments.output, 'rb') as stream:
            if stream.read() != picture:
                print(f'{arguments.output} is out of date; run python scripts/marker_picture.py')
                return 1
        return 0
    with atomic_output(arguments.output) as stream:
        stream.write(picture)
    return 0


if __name__ == '__main__':
    sys.exit(main())
