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

"""The RViz markers' geometry against the wheel state, the MarkerArray and their picture."""

import importlib.util
import math
from pathlib import Path

from builtin_interfaces.msg import Time
import numpy as np
import pytest
from steer_tyre_kinematics import markers
from steer_tyre_kinematics.kinematics import KingpinGeometry
from steer_tyre_kinematics.kinematics import solve_float
from steer_tyre_kinematics.marker_messages import fill_marker_array
from steer_tyre_kinematics.marker_messages import new_marker_array
from steer_tyre_kinematics.parameters import DEFAULTS
from steer_tyre_kinematics.parameters import geometry_from_parameters
from visualization_msgs.msg import Marker

ROOT = Path(__file__).resolve().parents[1]
TOLERANCE = 1e-12
"""m and unit vectors: the markers are the state's numbers, rotated and offset in float64."""
MARKER_TYPES = {markers.WHEEL_ID: Marker.CYLINDER, markers.KINGPIN_ID: Marker.ARROW,
                markers.CONTACT_POINT_ID: Marker.SPHERE,
                markers.ORIGINAL_CONTACT_POINT_ID: Marker.SPHERE,
                markers.CONTACT_DRIFT_ID: Marker.LINE_STRIP}


def random_geometries(count, seed=7):
    """Return count left and right wheel geometries over wide ranges, and the default."""
    rng = np.random.default_rng(seed)
    geometries = [geometry_from_parameters(DEFAULTS)]
    for _ in range(count):
        geometries.append(KingpinGeometry(
            caster_angle=rng.uniform(-0.6, 0.6), lean_angle=rng.uniform(-0.6, 0.6),
            kingpin_offset_x=rng.uniform(-0.1, 0.1), kingpin_offset_y=rng.uniform(-0.1, 0.1),
            wheel_radius=rng.uniform(0.1, 0.6)))
    return geometries


def vector(point):
    return np.array([point.x, point.y, point.z])


def rotate(quaternion, v):
    """Rotate v by a unit quaternion (x, y, z, w)."""
    q = np.array(quaternion[:3])
    w = quaternion[3]
    return v + 2.0 * np.cross(q, np.cross(q, v) + w * v)


def assert_markers_match(array, geometry, state, wheel_width, frame_id, stamp=None,
                         namespace=markers.NAMESPACE):
    """
    Check a MarkerArray against a float WheelState of geometry, independently of markers.py.

    The wheel cylinder at W, its axis along y_w, 2 R_w across and wheel_width wide; the kingpin
    arrow from P along u; spheres at T and T0; the line strip on the rim (distance R_w from W, in
    the wheel plane) from T0 to T, its angle from T0 growing evenly to beta.
    """
    radius = geometry.wheel_radius
    rotation = np.array(state.rotation)
    centre = np.array(state.wheel_center)
    assert [marker.id for marker in array.markers] == sorted(MARKER_TYPES)
    for marker in array.markers:
        assert marker.type == MARKER_TYPES[marker.id]
        assert marker.ns == namespace
        assert marker.action == Marker.ADD
        assert marker.header.frame_id == frame_id
        if stamp is not None:
            assert marker.header.stamp == stamp
        assert 0.0 < marker.color.a <= 1.0
        assert marker.scale.x > 0.0
    wheel, kingpin, contact, original, drift = array.markers

    orientation = wheel.pose.orientation
    quaternion = (orientation.x, orientation.y, orientation.z, orientation.w)
    assert math.fsum(c * c for c in quaternion) == pytest.approx(1.0, abs=TOLERANCE)
    np.testing.assert_allclose(vector(wheel.pose.position), centre, rtol=0, atol=TOLERANCE)
    # RViz's cylinder runs along its local z: that must be the spin axis y_w.
    np.testing.assert_allclose(rotate(quaternion, np.array([0.0, 0.0, 1.0])), rotation[:, 1],
                               rtol=0, atol=TOLERANCE)
    # Its local x y plane is then the wheel plane; a round cylinder does not care which way.
    assert (wheel.scale.x, wheel.scale.y, wheel.scale.z) == (2 * radius, 2 * radius, wheel_width)

    start, end = (vector(point) for point in kingpin.points)
    axis = np.array(geometry.kingpin_axis)
    np.testing.assert_allclose(start, geometry.ground_point, rtol=0, atol=TOLERANCE)
    np.testing.assert_allclose((end - start) / np.linalg.norm(end - start), axis, rtol=0,
                               atol=TOLERANCE)
    # It reaches above the wheel (or is as long as the longest allowed).
    length = np.linalg.norm(end - start)
    assert end[2] >= radius or length == pytest.approx(markers.KINGPIN_MAX_LENGTH * radius)
    assert kingpin.scale.y > kingpin.scale.x > 0.0 and kingpin.scale.z > 0.0

    for sphere, point in ((contact, state.contact_point),
                          (original, state.original_contact_point)):
        np.testing.assert_allclose(vector(sphere.pose.position), point, rtol=0, atol=TOLERANCE)
        assert sphere.scale.x == sphere.scale.y == sphere.scale.z > 0.0
    assert contact.color != original.color

    points = np.array([vector(point) for point in drift.points])
    assert len(points) == markers.RIM_ARC_POINTS
    np.testing.assert_allclose(points[0], state.original_contact_point, rtol=0, atol=TOLERANCE)
    np.testing.assert_allclose(points[-1], state.contact_point, rtol=0, atol=TOLERANCE)
    local = (points - centre) @ rotation     # in W: (x_w, y_w, z_w)
    np.testing.assert_allclose(np.linalg.norm(points - centre, axis=1), radius, rtol=0,
                               atol=TOLERANCE)
    np.testing.assert_allclose(local[:, 1], 0.0, rtol=0, atol=TOLERANCE)
    angles = np.arctan2(local[:, 0], -local[:, 2])
    np.testing.assert_allclose(angles * radius,
                               np.linspace(0.0, state.contact_drift, len(points)) * radius,
                               rtol=0, atol=TOLERANCE)
    assert drift.scale.x > 0.0


def filled(geometry, delta, wheel_width=0.2, frame_id='wheel_body', stamp=None):
    state = solve_float(geometry, delta)
    array = fill_marker_array(new_marker_array(), stamp or Time(sec=3, nanosec=4), frame_id,
                              markers.marker_geometry(geometry, state, wheel_width))
    return array, state


@pytest.mark.parametrize('geometry', random_geometries(40), ids=lambda geometry: '')
def test_markers_follow_the_state(geometry):
    for delta in np.radians([-180.0, -60.0, -45.0, -7.0, 0.0, 3.0, 30.0, 90.0, 300.0]):
        array, state = filled(geometry, float(delta), wheel_width=0.15, frame_id='hub',
                              stamp=Time(sec=12, nanosec=5))
        assert_markers_match(array, geometry, state, 0.15, 'hub', Time(sec=12, nanosec=5))


def test_the_check_fails_for_wrong_markers():
    geometry = geometry_from_parameters(DEFAULTS)
    array, state = filled(geometry, 0.6)
    # The cylinder turned about its own axis is the same cylinder; tilted by 1e-9 rad it is not.
    orientation = array.markers[0].pose.orientation
    tilt = markers.quaternion_product((orientation.x, orientation.y, orientation.z,
                                       orientation.w), (math.sin(5e-10), 0.0, 0.0,
                                                        math.cos(5e-10)))
    orientation.x, orientation.y, orientation.z, orientation.w = tilt
    with pytest.raises(AssertionError):
        assert_markers_match(array, geometry, state, 0.2, 'wheel_body')
    array, state = filled(geometry, 0.6)
    array.markers[4].points[10].z += 1e-9
    with pytest.raises(AssertionError):
        assert_markers_match(array, geometry, state, 0.2, 'wheel_body')
    array, state = filled(geometry, 0.6)
    array.markers[2].pose.position, array.markers[3].pose.position = (
        array.markers[3].pose.position, array.markers[2].pose.position)
    with pytest.raises(AssertionError):
        assert_markers_match(array, geometry, state, 0.2, 'wheel_body')


def test_straight_ahead_the_arc_is_the_point_t0():
    geometry = geometry_from_parameters(DEFAULTS)
    array, state = filled(geometry, 0.0)
    assert state.contact_drift == 0.0
    assert all(vector(point).tolist() == [0.0, 0.0, -0.3] for point in array.markers[4].points)


def test_kingpin_arrow_is_capped_for_a_far_tilted_kingpin():
    geometry = KingpinGeometry(1.4, 1.4, 0.0, 0.0, 0.3)
    length = markers.kingpin_length(geometry)
    assert length == markers.KINGPIN_MAX_LENGTH * 0.3
    array, state = filled(geometry, 0.2)
    assert_markers_match(array, geometry, state, 0.2, 'wheel_body')


def test_fill_reuses_the_preallocated_messages():
    array = new_marker_array()
    points = [list(marker.points) for marker in array.markers]
    geometry = geometry_from_parameters(DEFAULTS)
    for delta in (0.1, -0.4):
        fill_marker_array(array, Time(), 'a', markers.marker_geometry(
            geometry, solve_float(geometry, delta), 0.2))
        assert all(old is new for marker, before in zip(array.markers, points)
                   for old, new in zip(before, marker.points))


def _load_picture_script():
    spec = importlib.util.spec_from_file_location(
        'marker_picture', ROOT / 'scripts' / 'marker_picture.py')
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope='module')
def picture():
    pytest.importorskip('matplotlib')
    return _load_picture_script()


def test_picture_draws_the_message_content(picture):
    array = picture.marker_array(math.radians(picture.DELTA_DEG))
    # Move the arc in the message: the drawing must follow the message, not the state.
    for point in array.markers[4].points:
        point.x += 0.01
    figure = picture.draw(array)
    top = figure.axes[2]
    arc_x = [point.x for point in array.markers[4].points]
    assert any(list(line.get_xdata()) == arc_x for line in top.get_lines())
    assert picture.render(array).startswith(b'\x89PNG\r\n\x1a\n')


def test_readme_picture_is_up_to_date(picture, tmp_path):
    assert picture.main(['--check']) == 0, 'run python scripts/marker_picture.py'
    stale = tmp_path / 'markers.png'
    stale.write_bytes(b'\x89PNG\r\n\x1a\n')
    assert picture.main(['--check', '--output', str(stale)]) == 1
    assert picture.main(['--output', str(stale)]) == 0
    assert stale.read_bytes() == (ROOT / 'doc' / 'figures' / 'markers.png').read_bytes()
    topics = (ROOT / 'doc' / 'topics.md').read_text('utf-8')
    assert '![RViz markers](figures/markers.png)' in topics
