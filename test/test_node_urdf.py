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
Both nodes with their geometry from a URDF: the robot_description parameter and topic.

The outputs, in the URDF's base frame B, against the URDF's own forward kinematics
(urdf_cases.urdf_wheel_pose, urdf_parser_py and numpy, not the package's urdf.py); a new
description at run time; bad descriptions, each one reason, the geometry in force kept; a
geometric parameter set by hand; inputs beyond the joint limits.
"""

import ast
from contextlib import contextmanager
from dataclasses import replace
import random
import struct

from diagnostic_msgs.msg import DiagnosticArray
import numpy as np
import pytest
from rclpy.qos import DurabilityPolicy
from rclpy.qos import QoSProfile
from rclpy.qos import ReliabilityPolicy
from ros_harness import AXLE
from ros_harness import NodeProcess
from ros_harness import RosClient
from ros_harness import run_node
from std_msgs.msg import String
from steer_tyre_kinematics import diagnostics
from steer_tyre_kinematics import urdf_command
from steer_tyre_kinematics.interface import DIAGNOSTICS_TOPIC
from steer_tyre_kinematics.interface import MARKERS_TOPIC
from steer_tyre_kinematics.interface import OUTPUTS
from steer_tyre_kinematics.interface import ROBOT_DESCRIPTION_TOPIC
from steer_tyre_kinematics.interface import TF_TOPIC
from steer_tyre_kinematics.markers import KINGPIN_ID
from steer_tyre_kinematics.markers import WHEEL_ID
from steer_tyre_kinematics.messages import MESSAGE_TYPES
from steer_tyre_kinematics.parameters import AXLE_DEFAULTS
from steer_tyre_kinematics.parameters import DEFAULTS
from steer_tyre_kinematics.urdf import axle_from_urdf
from steer_tyre_kinematics.urdf import MAX_DESCRIPTION_BYTES
from steer_tyre_kinematics.urdf import wheel_from_urdf
from test_node_diagnostics import Reports
from test_node_diagnostics import values_of
from test_node_markers import Listener
from test_node_tf import transform_of
from test_tf_frames import compose
from tf2_msgs.msg import TFMessage
from urdf_cases import base_link
from urdf_cases import car_urdf
from urdf_cases import CASES
from urdf_cases import parse
from urdf_cases import quaternion
from urdf_cases import steering_joint
from urdf_cases import urdf_wheel_pose
from urdf_cases import wheel_link
from visualization_msgs.msg import MarkerArray
import yaml

# The Done-when tolerances of issue 30.
ANGLE_TOLERANCE = 1e-9
POSITION_TOLERANCE = 5e-9
# Steering angles delta tried, rad: within every joint's limits (0.6 rad).
DELTAS = (-0.55, -0.2, 0.0, 0.15, 0.5)
# The axle's steering-wheel angles tried, rad.
THETAS = (-4.0, -1.0, 0.0, 2.0, 5.0)
DESCRIPTION_QOS = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL)
IGNORED_KEY = 'robot_description messages ignored'
LAST_IGNORED_KEY = 'last robot_description ignored'
# Per output unit; the pose's quaternion (and with it the centre) to the angle tolerance.
UNITS = {'rad': ANGLE_TOLERANCE, 'm': POSITION_TOLERANCE, 'm, quaternion': ANGLE_TOLERANCE}


def params_file(tmp_path, values, name='params.yaml'):
    """Write a params file of values for every node; return the --params-file arguments."""
    path = tmp_path / name
    path.write_text(yaml.safe_dump({'/**': {'ros__parameters': values}}), encoding='utf-8')
    return ('--params-file', str(path))


def expected_numbers(robot, joint, link, base, q, load):
    """Return {output topic: numbers} of a wheel at joint position q by the URDF's kinematics."""
    pose = urdf_wheel_pose(robot, joint, link, base, q)
    moment = pose.kingpin_axis @ np.cross(pose.contact_point - pose.ground_point,
                                          (0.0, 0.0, load))
    return {'camber': [pose.camber], 'contact_drift': [pose.contact_drift],
            'wheel_pose': [*pose.centre, *quaternion(pose.rotation)],
            'contact_point': list(pose.contact_point), 'jacking_height': [pose.jacking_height],
            'kingpin_moment': [moment], 'road_wheel_angle': [pose.road_wheel_angle]}


def assert_wheel_outputs(messages, expected, load, prefix=''):
    """Check the messages of one wheel's outputs ({topic: message}) against expected numbers."""
    for output in OUTPUTS:
        # A moment's tolerance is the position tolerance as a lever of the load.
        tolerance = UNITS.get(output.unit, POSITION_TOLERANCE * load)
        np.testing.assert_allclose(
            MESSAGE_TYPES[output.msgtype].read(messages[prefix + output.topic]),
            expected[output.topic], rtol=0, atol=tolerance, err_msg=prefix + output.topic)


class Wheel:
    """One side of a case of urdf_cases: its URDF text, parsed robot and urdf.py's reading."""

    def __init__(self, case, side='left'):
        self.car = CASES[case]
        self.text = car_urdf(self.car)
        self.robot = parse(self.text)
        self.joint = steering_joint(self.car, side)
        self.link = wheel_link(self.car, side)
        self.base = base_link(self.car)
        self.urdf = wheel_from_urdf(self.text, self.joint)

    def expected(self, delta, load=DEFAULTS['vertical_load']):
        """Return the expected numbers at steering angle delta, rad."""
        return expected_numbers(self.robot, self.joint, self.link, self.base,
                                self.urdf.joint_sign * delta, load)


def assert_wheel_node_is_the_urdf(client, wheel):
    """Ask the node each of DELTAS; check its answers, in B, against the URDF's kinematics."""
    for delta in DELTAS:
        client.publish_angle(delta)
        (outputs,) = client.collect(1)
        messages = outputs._asdict()
        assert_wheel_outputs(messages, wheel.expected(delta), DEFAULTS['vertical_load'])
        assert outputs.wheel_pose.header.frame_id == wheel.base


def derived(urdf):
    """Return the parameters a urdf.py reading makes the node set."""
    return dict(urdf.parameters, frame_id=urdf.base_frame)


@contextmanager
def description_publisher(client, text):
    """Yield a latched publisher of robot_description, as robot_state_publisher's, with text."""
    publisher = client.node.create_publisher(String, ROBOT_DESCRIPTION_TOPIC, DESCRIPTION_QOS)
    if text is not None:
        publisher.publish(String(data=text))
    try:
        yield publisher
    finally:
        client.node.destroy_publisher(publisher)


def wait_for_parameters(client, values, timeout=10.0):
    """Ask the node's parameters until they are values; return whether they became so."""
    return client.spin_until(lambda: client.get_parameters(list(values)) == values, timeout)


def cdr_string(data):
    """Return the serialised std_msgs/msg/String of bytes data (little-endian CDR)."""
    return b'\x00\x01\x00\x00' + struct.pack('<I', len(data) + 1) + data + b'\x00'


@pytest.fixture(scope='module')
def parameter_wheel(tmp_path_factory):
    """Yield (wheel, process, client): the wheel node, its URDF the robot_description parameter."""
    wheel = Wheel('axis_down_upside_down')
    arguments = params_file(tmp_path_factory.mktemp('urdf'), {
        'robot_description': wheel.text, 'urdf_steering_joint': wheel.joint,
        'diagnostics_period': 0.2})
    with NodeProcess(namespace='/urdf_parameter', ros_args=arguments) as process, \
            RosClient('/urdf_parameter') as client:
        client.wait_for_node(process)
        yield wheel, process, client


def test_wheel_node_publishes_the_urdfs_kinematics_in_b(parameter_wheel):
    wheel, process, client = parameter_wheel
    assert wheel.urdf.joint_sign == -1.0     # the case's URDF axis points down
    assert_wheel_node_is_the_urdf(client, wheel)
    assert f"started: geometry from the robot_description parameter (joint '{wheel.joint}' " \
        f"with wheel link '{wheel.link}', frame B '{wheel.base}')" in process.stderr()


def test_the_derived_parameters_show_and_refuse_a_hand(parameter_wheel):
    wheel, _, client = parameter_wheel
    values = derived(wheel.urdf)
    assert client.get_parameters(list(values)) == values
    for name, value in (('caster_angle', values['caster_angle'] + 0.01),
                        ('static_toe', values['static_toe'] + 0.01), ('frame_id', 'chassis')):
        (result,) = client.set_parameters({name: value})
        assert not result.successful
        assert result.reason.startswith(f'{name} is set from the URDF (robot_description '
                                        f'parameter: {values[name]!r})')
    # The same value as the URDF's is no change.
    assert client.set_parameters({'caster_angle': values['caster_angle']})[0].successful
    assert client.get_parameters(list(values)) == values
    assert_wheel_node_is_the_urdf(client, wheel)


def test_the_urdf_joint_position_is_read_with_its_sign(parameter_wheel):
    wheel, _, client = parameter_wheel
    assert client.set_parameters({'steering_joint': wheel.joint})[0].successful
    try:
        client.wait_for_node()
        for q in (-0.4, 0.3):
            client.publish_joint_state([wheel.joint], [q])
            (outputs,) = client.collect(1)
            assert_wheel_outputs(outputs._asdict(), wheel.expected(-q), DEFAULTS['vertical_load'])
    finally:
        assert client.set_parameters({'steering_joint': ''})[0].successful
    client.wait_for_node()


def test_inputs_beyond_the_joint_limits_are_ignored_and_counted(parameter_wheel):
    wheel, _, client = parameter_wheel
    low, high = wheel.urdf.steering_limits
    reports = NodeReports(client, '/urdf_parameter/steer_tyre_kinematics')
    before = int(values_of(reports.next_status())[
        f'inputs ignored: {diagnostics.BEYOND_JOINT_LIMITS}'])
    for delta in (high + 0.01, low - 0.2):
        client.publish_angle(delta)
    client.publish_angle(0.1)
    (outputs,) = client.collect(1)     # the answer to 0.1: none came for the two before
    assert_wheel_outputs(outputs._asdict(), wheel.expected(0.1), DEFAULTS['vertical_load'])
    status = reports.next_status()
    assert int(values_of(status)[f'inputs ignored: {diagnostics.BEYOND_JOINT_LIMITS}']) \
        == before + 2
    reports.close()


def test_a_new_description_parameter_applies_and_is_logged_short(parameter_wheel):
    wheel, process, client = parameter_wheel
    other = Wheel('cambered_toed')
    try:
        assert client.set_parameters({'robot_description': other.text})[0].successful
        assert client.get_parameters(list(derived(other.urdf))) == derived(other.urdf)
        assert_wheel_node_is_the_urdf(client, other)
    finally:
        assert client.set_parameters({'robot_description': wheel.text})[0].successful
    assert_wheel_node_is_the_urdf(client, wheel)
    assert f'robot_description {len(wheel.text)} characters (' in process.stderr()
    assert max(map(len, process.stderr().splitlines())) < 2000


def test_a_bad_description_parameter_is_refused_with_its_reason(parameter_wheel):
    wheel, _, client = parameter_wheel
    for description, reason in ((wheel.text[:-20], 'not well-formed XML'),
                                (wheel.text.replace(wheel.joint, 'front_steer'),
                                 f"'{wheel.joint}' is not a joint")):
        (result,) = client.set_parameters({'robot_description': description})
        assert not result.successful
        assert result.reason.startswith('robot_description parameter: ')
        assert reason in result.reason and '\n' not in result.reason
    assert not client.set_parameters({'urdf_steering_joint': 'front_steer'})[0].successful
    assert_wheel_node_is_the_urdf(client, wheel)


def test_start_up_with_a_bad_description_exits_1_with_one_line(tmp_path):
    wheel = Wheel('paper')
    for description, reason in ((wheel.text[:-20], 'not well-formed XML'),
                                (wheel.text.replace('<cylinder', '<sphere'), 'has a cylinder')):
        arguments = params_file(tmp_path, {'robot_description': description,
                                           'urdf_steering_joint': wheel.joint})
        completed = run_node(ros_args=arguments)
        assert completed.returncode == 1
        lines = completed.stderr.strip().splitlines()
        assert len(lines) == 1 and reason in lines[0], completed.stderr
        assert lines[0].startswith('steer_tyre_node: invalid parameters: robot_description '
                                   'parameter: ')


def bad_descriptions(wheel):
    """Yield (name, serialised String, what the reason must say) of bad descriptions."""
    text, joint = wheel.text, wheel.joint
    block = text[text.index(f'<joint name="{joint}"'):]
    block = block[:block.index('</joint>')]
    origin = block[block.index('<origin'):block.index('/>', block.index('<origin')) + 2]

    def string(description):
        return cdr_string(description.encode('utf-8'))
    yield 'malformed XML', string(text[:-20]), 'not well-formed XML'
    yield 'over 10 MB', string(text.replace('<robot name="car">', '<robot name="car"><!--'
                                            + 'x' * MAX_DESCRIPTION_BYTES + '-->')), \
        'more than the 10485760'
    yield 'not UTF-8', cdr_string(text.encode('utf-8').replace(b'name="car"', b'name="\xff"')), \
        'not UTF-8'
    yield 'missing joint', string(text.replace(joint, 'front_steer')), \
        f"'{joint}' is not a joint"
    yield 'fixed steering joint', string(text.replace(block, block.replace(
        'type="revolute"', 'type="fixed"'))), f"steering joint '{joint}' is fixed"
    yield 'wheel without a cylinder', string(text.replace('<cylinder', '<sphere')), \
        'has a cylinder'
    yield 'NaN in an origin', string(text.replace(
        origin, '<origin xyz="nan 0 0" rpy="0 0 0"/>')), 'origin xyz is not finite'
    yield 'no String', b'\x00\x01\x00\x00\xff\xff', 'bytes that are no std_msgs/msg/String'


@pytest.fixture(scope='module')
def topic_wheel():
    """Yield (wheel, process, client, publisher): the URDF from the robot_description topic."""
    wheel = Wheel('cambered_toed')
    with NodeProcess(namespace='/urdf_topic', parameters={
            'urdf_steering_joint': wheel.joint, 'diagnostics_period': 0.2}) as process, \
            RosClient('/urdf_topic') as client, \
            description_publisher(client, wheel.text) as publisher:
        client.wait_for_node(process)
        yield wheel, process, client, publisher


def test_wheel_node_takes_the_latched_topic_and_a_new_description(topic_wheel):
    wheel, process, client, publisher = topic_wheel
    assert client.get_parameters(list(derived(wheel.urdf))) == derived(wheel.urdf)
    assert_wheel_node_is_the_urdf(client, wheel)
    assert 'started: geometry from the robot_description topic /urdf_topic/robot_description, ' \
        'none received yet' in process.stderr()
    steep = Wheel('steep_cambered')
    publisher.publish(String(data=steep.text))
    assert wait_for_parameters(client, derived(steep.urdf))
    assert_wheel_node_is_the_urdf(client, steep)
    publisher.publish(String(data=wheel.text))
    assert wait_for_parameters(client, derived(wheel.urdf))
    assert_wheel_node_is_the_urdf(client, wheel)


def test_bad_descriptions_on_the_topic_are_ignored_with_one_reason(topic_wheel):
    wheel, process, client, publisher = topic_wheel
    reports = NodeReports(client, '/urdf_topic/steer_tyre_kinematics')
    first = values_of(reports.next_status())
    assert first['geometry source'] == (
        f"robot_description topic /urdf_topic/robot_description (joint '{wheel.joint}' with "
        f"wheel link '{wheel.link}', frame B '{wheel.base}')")
    count = int(first[IGNORED_KEY])
    for name, data, reason in bad_descriptions(wheel):
        publisher.publish(data)
        count += 1
        status = reports.next_status()
        while int(values_of(status)[IGNORED_KEY]) < count:
            status = reports.next_status()
        assert int(values_of(status)[IGNORED_KEY]) == count, name
        last = values_of(status)[LAST_IGNORED_KEY]
        assert reason in last and '\n' not in last, (name, last)
        assert_wheel_node_is_the_urdf(client, wheel)
    reports.close()
    assert 'ignoring a message on /urdf_topic/robot_description: robot_description topic: ' \
        in process.stderr()
    assert 'Traceback' not in process.stderr()


def test_random_bytes_on_the_topic_are_ignored_and_counted(topic_wheel):
    """Any bytes on robot_description: each one reason, counted; the geometry in force stays."""
    wheel, process, client, publisher = topic_wheel
    rng = random.Random('robot_description')
    reports = NodeReports(client, '/urdf_topic/steer_tyre_kinematics')
    before = int(values_of(reports.next_status())[IGNORED_KEY])
    # Truncated or headerless frames (rmw may drop some), then String frames of random bytes,
    # each waited for: the topic keeps one message (depth 1), as robot_state_publisher's.
    for _ in range(10):
        publisher.publish(bytes(rng.randrange(256) for _ in range(rng.randrange(0, 12))))
    for count in range(1, 21):
        publisher.publish(cdr_string(bytes(rng.randrange(256)
                                           for _ in range(rng.randrange(0, 300)))))
        assert reports.wait_for(lambda message: int(values_of(message.status[0])[IGNORED_KEY])
                                >= before + count, start=len(reports.received), timeout=10.0)
    reports.close()
    assert_wheel_node_is_the_urdf(client, wheel)
    assert process.returncode is None and 'Traceback' not in process.stderr()


def test_inputs_before_any_description_are_ignored_and_counted():
    wheel = Wheel('paper')
    with NodeProcess(namespace='/urdf_waiting', parameters={
            'urdf_steering_joint': wheel.joint, 'frame_id': 'waiting',
            'diagnostics_period': 0.2}) as process, RosClient('/urdf_waiting') as client:
        client.wait_for_node(process, probe=False)
        reports = Reports(client, 'waiting')
        client.publish_angle(0.1)
        assert reports.wait_for(lambda message: int(values_of(message.status[0])[
            f'inputs ignored: {diagnostics.NO_GEOMETRY}']) == 1)
        assert client.pending() == dict.fromkeys(client.pending(), 0)
        with description_publisher(client, wheel.text):
            client.wait_for_node(process)
            assert_wheel_node_is_the_urdf(client, wheel)
        reports.close()


class NodeReports(Reports):
    """The /diagnostics statuses of the node of one fully qualified name."""

    def __init__(self, client, node):
        Listener.__init__(self, client, DiagnosticArray, DIAGNOSTICS_TOPIC, keep=lambda message:
                          values_of(message.status[0]).get('node') == node)


class Axle:
    """A case of urdf_cases as an axle: both wheels, urdf.py's reading."""

    def __init__(self, case, car=None):
        self.car = car or CASES[case]
        self.text = car_urdf(self.car)
        self.robot = parse(self.text)
        self.joints = tuple(steering_joint(self.car, side) for side in ('left', 'right'))
        self.urdf = axle_from_urdf(self.text, *self.joints)
        self.parameters = {'left.urdf_steering_joint': self.joints[0],
                           'right.urdf_steering_joint': self.joints[1]}


def assert_axle_node_is_the_urdf(client, axle):
    """Ask the axle node each of THETAS; check both wheels, in B, against the URDF's own."""
    for theta in THETAS:
        client.publish_angle(theta)
        (messages,) = client.collect(1)
        for side, wheel in (('left', axle.urdf.left), ('right', axle.urdf.right)):
            delta = messages[f'{side}/steering_angle'].data
            assert_wheel_outputs(messages, expected_numbers(
                axle.robot, wheel.steering_joint, wheel.wheel_link, axle.urdf.base_frame,
                wheel.joint_sign * delta, AXLE_DEFAULTS[f'{side}.vertical_load']),
                AXLE_DEFAULTS[f'{side}.vertical_load'], f'{side}/')
        assert messages['left/wheel_pose'].header.frame_id == axle.urdf.base_frame


def test_axle_node_from_the_parameter_and_the_topic(tmp_path):
    axle = Axle('cambered_toed')
    arguments = params_file(tmp_path, dict(axle.parameters, robot_description=axle.text))
    with NodeProcess(namespace='/axle_urdf', ros_args=arguments, subject=AXLE) as process, \
            RosClient('/axle_urdf', subject=AXLE) as client:
        client.wait_for_node(process)
        assert client.get_parameters(list(derived(axle.urdf))) == derived(axle.urdf)
        assert_axle_node_is_the_urdf(client, axle)
        (result,) = client.set_parameters({'left.lean_angle': 0.1})
        assert not result.successful and result.reason.startswith('left.lean_angle is set from')
    steep = Axle('steep_cambered')
    with NodeProcess(namespace='/axle_topic', parameters=axle.parameters,
                     subject=AXLE) as process, \
            RosClient('/axle_topic', subject=AXLE) as client, \
            description_publisher(client, axle.text) as publisher:
        client.wait_for_node(process)
        assert_axle_node_is_the_urdf(client, axle)
        publisher.publish(String(data=steep.text))
        assert wait_for_parameters(client, derived(steep.urdf))
        assert_axle_node_is_the_urdf(client, steep)
        publisher.publish(String(data=steep.text.replace(steep.joints[0], 'x')))
        assert process.wait_for_output(f"'{steep.joints[0]}' is not a joint")
        assert_axle_node_is_the_urdf(client, steep)


def test_axle_node_takes_both_joints_or_neither(tmp_path):
    axle = Axle('paper')
    completed = run_node(subject=AXLE, ros_args=params_file(tmp_path, {
        'robot_description': axle.text, 'left.urdf_steering_joint': axle.joints[0]}))
    assert completed.returncode == 1
    assert completed.stderr.strip() == (
        'steer_axle_node: invalid parameters: right.urdf_steering_joint must be set with '
        'left.urdf_steering_joint: an axle takes both wheels from the URDF or neither')


def test_axle_inputs_beyond_the_joint_limits_are_beyond_the_reach(tmp_path):
    car = CASES['paper']
    narrow = Axle('paper', replace(car, left=replace(car.left, limits=(-0.1, 0.1))))
    arguments = params_file(tmp_path, dict(narrow.parameters, robot_description=narrow.text,
                                           diagnostics_period=0.2))
    cause = f'inputs ignored: {diagnostics.UNREACHABLE_STEERING_WHEEL_ANGLE}'
    with NodeProcess(namespace='/axle_limits', ros_args=arguments, subject=AXLE) as process, \
            RosClient('/axle_limits', subject=AXLE) as client:
        client.wait_for_node(process)
        reports = NodeReports(client, '/axle_limits/steer_axle_kinematics')
        status = values_of(reports.next_status())
        low, high = ast.literal_eval(status['reach of the steering-wheel angle (rad)'])
        # The narrowed reach ends where the first wheel meets its limit (both: +-0.1 rad).
        for theta, limit in ((low, -0.1), (high, 0.1)):
            client.publish_angle(theta)
            (messages,) = client.collect(1)
            deltas = [messages[f'{side}/steering_angle'].data for side in ('left', 'right')]
            assert all(-0.1 <= delta <= 0.1 for delta in deltas)
            assert min(abs(delta - limit) for delta in deltas) < 1e-9
        before = int(status[cause])
        for theta in (high + 0.05, low - 0.05):
            client.publish_angle(theta)
        client.publish_angle(0.0)
        client.collect(1)       # the answer to 0: none came for the two before
        assert reports.wait_for(lambda message: int(values_of(message.status[0])[cause])
                                == before + 2)
        reports.close()
        assert 'within the URDF joint limits' in process.stderr()


def test_tf_and_markers_are_in_b(tmp_path):
    wheel = Wheel('steep_cambered')
    child = 'urdf_front_left_wheel'
    arguments = params_file(tmp_path, {
        'robot_description': wheel.text, 'urdf_steering_joint': wheel.joint,
        'tf_child_frame': child, 'diagnostics_period': 0.0})
    with NodeProcess(namespace='/urdf_tf', ros_args=arguments) as process, \
            RosClient('/urdf_tf') as client:
        transforms = Listener(client, TFMessage, TF_TOPIC,
                              keep=lambda message: message.transforms[0].child_frame_id == child)
        markers = Listener(client, MarkerArray, MARKERS_TOPIC)
        client.wait_for_node(process)
        for delta in (-0.4, 0.3):
            start = len(transforms.received)
            client.publish_angle(delta)
            client.collect(1)
            assert client.spin_until(lambda: len(transforms.received) > start, 5.0)
            pose_transform, contact_transform = transforms.received[start][1].transforms
            pose = urdf_wheel_pose(wheel.robot, wheel.joint, wheel.link, wheel.base,
                                   wheel.urdf.joint_sign * delta)
            assert pose_transform.header.frame_id == wheel.base
            pair = [transform_of(pose_transform), transform_of(contact_transform)]
            np.testing.assert_allclose(pair[0][0], pose.centre, rtol=0, atol=POSITION_TOLERANCE)
            np.testing.assert_allclose(pair[0][1], quaternion(pose.rotation), rtol=0,
                                       atol=ANGLE_TOLERANCE)
            translation, rotation = compose(*pair)
            np.testing.assert_allclose(translation, pose.contact_point, rtol=0,
                                       atol=POSITION_TOLERANCE)
            np.testing.assert_allclose(rotation[:, 2], (0.0, 0.0, 1.0), rtol=0,
                                       atol=ANGLE_TOLERANCE)

            def drawn(array):
                by_id = {marker.id: marker for marker in array.markers}
                position = by_id[WHEEL_ID].pose.position
                return np.allclose((position.x, position.y, position.z), pose.centre, rtol=0,
                                   atol=POSITION_TOLERANCE)
            array = markers.wait_for(drawn)
            assert array is not None and array.markers[0].header.frame_id == wheel.base
            start_point = {marker.id: marker for marker in array.markers}[KINGPIN_ID].points[0]
            np.testing.assert_allclose((start_point.x, start_point.y, start_point.z),
                                       pose.ground_point, rtol=0, atol=POSITION_TOLERANCE)
        transforms.close()
        markers.close()


def test_an_imported_params_file_gives_way_to_its_urdf(tmp_path):
    """steer_tyre_urdf import's params file beside the URDF itself: the URDF's values in force."""
    wheel = Wheel('steep_cambered')
    urdf_path, params_path = tmp_path / 'car.urdf', tmp_path / 'imported.yaml'
    urdf_path.write_text(wheel.text, encoding='utf-8')
    assert urdf_command.main(['import', str(urdf_path), '--steering-joint', wheel.joint,
                              '-o', str(params_path)]) == 0
    extra = params_file(tmp_path, {'robot_description': wheel.text,
                                   'urdf_steering_joint': wheel.joint})
    with NodeProcess(namespace='/urdf_imported',
                     ros_args=('--params-file', str(params_path), *extra)) as process, \
            RosClient('/urdf_imported') as client:
        client.wait_for_node(process)
        assert client.get_parameters(list(derived(wheel.urdf))) == derived(wheel.urdf)
        assert_wheel_node_is_the_urdf(client, wheel)
        # Values the file gives that the URDF derives (frame_id: the file's frame C) give way.
        assert ('the robot_description parameter sets frame_id: the values given for them are '
                'not used') in process.stderr()
