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
joint_states and contact frames out, both nodes, against the URDF's own forward kinematics.

The node's joint positions, put into the URDF's kinematics (urdf_cases: urdf_parser_py and numpy,
not the package's urdf.py), give its wheel poses; its contact frame, hung on the FK's knuckle pose,
lands on contact_point with z up and x at psi. On the project's test URDFs and on the exports
config/front_left.urdf and config/axle.urdf. The node never takes its own joint_states for input;
frames that would fight the URDF's, and joint names that would feed the node its own messages, are
refused naming both.
"""

from pathlib import Path

import numpy as np
import pytest
from ros_harness import AXLE
from ros_harness import NodeProcess
from ros_harness import REPLY_TIMEOUT_S
from ros_harness import RosClient
from sensor_msgs.msg import JointState
from steer_tyre_kinematics import diagnostics
from steer_tyre_kinematics.interface import JOINT_STATES_TOPIC
from steer_tyre_kinematics.interface import TF_TOPIC
from steer_tyre_kinematics.parameters import AXLE_DEFAULTS
from steer_tyre_kinematics.parameters import DEFAULTS
from steer_tyre_kinematics.tf_frames import quaternion_from_rotation
from steer_tyre_kinematics.urdf import axle_from_urdf
from steer_tyre_kinematics.urdf import wheel_from_urdf
from test_node_diagnostics import values_of
from test_node_markers import Listener
from test_node_tf import transform_of
from test_node_urdf import ANGLE_TOLERANCE
from test_node_urdf import assert_wheel_outputs
from test_node_urdf import Axle
from test_node_urdf import DELTAS
from test_node_urdf import expected_numbers
from test_node_urdf import NodeReports
from test_node_urdf import params_file
from test_node_urdf import POSITION_TOLERANCE
from test_node_urdf import THETAS
from test_node_urdf import Wheel
from test_tf_frames import compose
from tf2_msgs.msg import TFMessage
from urdf_cases import link_pose
from urdf_cases import parse

ROOT = Path(__file__).resolve().parents[1]
# The wheel cases: tilted kingpins, axes pointing down, upside-down and rotated frames, hinge
# links with decoys, prefixes, a base_footprint root, a steering joint whose child is the wheel.
WHEEL_CASES = ('paper', 'steep_cambered', 'axis_down_upside_down',
               'hinge_decoys_offset_cylinders', 'footprint_prismatic_visual')


# The export of the wheel's own params file (steer_tyre_urdf export config/front_left.yaml).
EXPORTED_WHEEL = 'export config/front_left.urdf'


class ExportedWheel(Wheel):
    """config/front_left.urdf as a test_node_urdf.Wheel: its URDF, joint, wheel link and B."""

    def __init__(self):
        self.text = (ROOT / 'config' / 'front_left.urdf').read_text(encoding='utf-8')
        self.robot = parse(self.text)
        self.joint, self.link, self.base = 'steering_joint', 'wheel', 'wheel_body'
        self.urdf = wheel_from_urdf(self.text, self.joint)


def knuckle_in_base(robot, base, joint, q):
    """Return the 4x4 pose in base of the steering joint's child link at q, by the URDF's FK."""
    knuckle = robot.joint_map[joint].child
    return np.linalg.solve(link_pose(robot, base), link_pose(robot, knuckle, {joint: q}))


def assert_contact_frame(entry, robot, base, joint, q, contact_point, psi):
    """Check a knuckle -> contact TransformStamped against the FK's knuckle pose at q."""
    pose = knuckle_in_base(robot, base, joint, q)
    translation, rotation = compose((pose[:3, 3], quaternion_from_rotation(pose[:3, :3])),
                                    transform_of(entry))
    np.testing.assert_allclose(translation, contact_point, rtol=0, atol=POSITION_TOLERANCE)
    heading = np.array([[np.cos(psi), -np.sin(psi), 0.0], [np.sin(psi), np.cos(psi), 0.0],
                        [0.0, 0.0, 1.0]])
    np.testing.assert_allclose(rotation, heading, rtol=0, atol=ANGLE_TOLERANCE)


def wait_until_matched(client, listener):
    """Spin until a Listener matches every publisher its topic has, the node's among them."""
    topic = listener.subscription.topic_name

    def matched():
        publishers = client.node.get_publishers_info_by_topic(topic)
        return (any(info.node_name == client.subject.node_name for info in publishers)
                and listener.subscription.get_publisher_count() >= len(publishers))
    assert client.spin_until(matched, REPLY_TIMEOUT_S), f'no publisher of {topic} matched'


class Streams:
    """The client's listeners of the node's joint_states and /tf, kept per message."""

    def __init__(self, client, names=None):
        self.joints = Listener(client, JointState, JOINT_STATES_TOPIC,
                               keep=lambda message: names is None or message.name == names)
        self.tf = Listener(client, TFMessage, TF_TOPIC)
        self.client = client
        # Volatile topics: an input answered before a listener matches the node's new publisher
        # would be missed.
        for listener in (self.joints, self.tf):
            wait_until_matched(client, listener)

    def following(self, start):
        """Wait for the joint_states and /tf message after index start of each; return both."""
        joints_start, tf_start = start
        assert self.client.spin_until(lambda: len(self.joints.received) > joints_start
                                      and len(self.tf.received) > tf_start, REPLY_TIMEOUT_S)
        return self.joints.received[joints_start][1], self.tf.received[tf_start][1]

    def mark(self):
        """Return the current counts, for following()."""
        return len(self.joints.received), len(self.tf.received)

    def close(self):
        self.joints.close()
        self.tf.close()


def assert_stamped_as(message, output):
    """Check a message's header stamp against an output's."""
    assert (message.header.stamp.sec, message.header.stamp.nanosec) == (
        output.header.stamp.sec, output.header.stamp.nanosec)


@pytest.fixture(scope='module')
def wheel_node(tmp_path_factory):
    """Yield (process, client): the wheel node publishing joint_states and its contact frame."""
    wheel = Wheel(WHEEL_CASES[0])
    arguments = params_file(tmp_path_factory.mktemp('joints'), {
        'robot_description': wheel.text, 'urdf_steering_joint': wheel.joint,
        'publish_joint_states': True, 'publish_contact_frames': True,
        'diagnostics_period': 0.2})
    with NodeProcess(namespace='/joints', ros_args=arguments) as process, \
            RosClient('/joints') as client:
        client.wait_for_node(process)
        yield process, client


@pytest.mark.parametrize('case', WHEEL_CASES + (EXPORTED_WHEEL,))
def test_wheel_node_joint_states_and_contact_frame_are_the_urdfs(wheel_node, case):
    process, client = wheel_node
    wheel = ExportedWheel() if case == EXPORTED_WHEEL else Wheel(case)
    result = client.set_parameters_atomically({'robot_description': wheel.text,
                                               'urdf_steering_joint': wheel.joint})
    assert result.successful, result.reason
    client.wait_for_node(process)
    streams = Streams(client)
    try:
        knuckle = wheel.robot.joint_map[wheel.joint].child
        for delta in DELTAS:
            start = streams.mark()
            client.publish_angle(delta)
            (outputs,) = client.collect(1)
            joints, tf = streams.following(start)
            assert joints.name == [wheel.joint]
            assert len(joints.position) == 1 and not joints.velocity and not joints.effort
            (q,) = joints.position
            assert q == pytest.approx(wheel.urdf.joint_sign * delta, abs=1e-15)
            assert_stamped_as(joints, outputs.wheel_pose)
            # The URDF's own kinematics at the published q is what the node published.
            assert_wheel_outputs(outputs._asdict(), expected_numbers(
                wheel.robot, wheel.joint, wheel.link, wheel.base, q, DEFAULTS['vertical_load']),
                DEFAULTS['vertical_load'])
            (entry,) = tf.transforms
            assert (entry.header.frame_id, entry.child_frame_id) == (
                knuckle, wheel.link + '_contact')
            assert_stamped_as(entry, outputs.wheel_pose)
            point = outputs.contact_point.point
            assert_contact_frame(entry, wheel.robot, wheel.base, wheel.joint, q,
                                 (point.x, point.y, point.z), outputs.road_wheel_angle.data)
    finally:
        streams.close()


def test_wheel_node_never_takes_its_own_joint_states(wheel_node):
    process, client = wheel_node
    wheel = Wheel(WHEEL_CASES[0])
    assert client.set_parameters_atomically({
        'robot_description': wheel.text, 'urdf_steering_joint': wheel.joint,
        'steering_joint': 'steering_column'}).successful
    reports = NodeReports(client, '/joints/steer_tyre_kinematics')
    streams = Streams(client, names=[wheel.joint])
    absent = f'inputs ignored: {diagnostics.JOINT_ABSENT}'
    try:
        client.wait_for_node(process)
        before = values_of(reports.next_status())
        for q in (0.1, -0.2, 0.3):
            start = streams.mark()
            client.publish_joint_state(['steering_column'], [q])
            (outputs,) = client.collect(1)
            joints, _ = streams.following(start)
            assert joints.position[0] == pytest.approx(q * wheel.urdf.joint_sign, abs=1e-15)
        # Another's message without the input joint is still warned about and counted.
        client.publish_joint_state(['other'], [0.0])
        status = reports.wait_for(lambda message: int(values_of(message.status[0])[absent])
                                  > int(before[absent]))
        assert status is not None
        after = values_of(status.status[0])
        # The node's own three came back on joint_states and were neither inputs nor counted.
        assert int(after[absent]) == int(before[absent]) + 1
        assert int(after['inputs accepted']) - int(before['inputs accepted']) == 3
        assert client.pending() == dict.fromkeys(client.pending(), 0)
        assert process.stderr().count(f'{JOINT_STATES_TOPIC} message without joint') == 1
    finally:
        streams.close()
        reports.close()
        assert client.set_parameters({'steering_joint': ''})[0].successful
        client.wait_for_node(process)


def test_frames_and_joints_that_would_fight_are_refused_naming_both(wheel_node):
    process, client = wheel_node
    wheel = Wheel(WHEEL_CASES[0])
    assert client.set_parameters_atomically({'robot_description': wheel.text,
                                             'urdf_steering_joint': wheel.joint}).successful
    refusals = (
        ({'contact_frame': wheel.base}, f"contact_frame '{wheel.base}' collides with link "
                                        f"'{wheel.base}' of the URDF"),
        ({'tf_child_frame': wheel.link}, f"tf_child_frame '{wheel.link}' collides with link "
                                         f"'{wheel.link}' of the URDF"),
        ({'tf_child_frame': 'x', 'contact_frame': 'x_contact'},
         "contact_frame 'x_contact' collides with the contact frame of tf_child_frame 'x'"),
        ({'steering_joint': wheel.joint}, f"steering_joint '{wheel.joint}' is "
                                          'steering_joint_name'),
        ({'steering_joint_name': 'by_hand'}, 'steering_joint_name is set from the URDF'),
        ({'urdf_steering_joint': ''}, 'publish_contact_frames needs a URDF geometry'))
    for change, reason in refusals:
        result = client.set_parameters_atomically(change)
        assert not result.successful, change
        assert reason in result.reason, (change, result.reason)
    # A URDF whose links include the default contact frame: the description is refused.
    text = wheel.text.replace('</robot>', f'<link name="{wheel.link}_contact"/><joint '
                              f'name="extra" type="fixed"><parent link="{wheel.link}"/><child '
                              f'link="{wheel.link}_contact"/></joint></robot>')
    result = client.set_parameters({'robot_description': text})[0]
    assert not result.successful
    assert (f"the contact frame of wheel link '{wheel.link}' (contact_frame empty) "
            f"'{wheel.link}_contact' collides with link '{wheel.link}_contact' of the URDF"
            in result.reason)
    client.wait_for_node(process)


def test_without_a_urdf_the_joint_is_named_by_its_parameter(tmp_path):
    with NodeProcess(namespace='/joints_plain', parameters={
            'publish_joint_states': True, 'steering_joint_name': 'front_left_steer'}) as process, \
            RosClient('/joints_plain') as client:
        streams = Streams(client)
        try:
            client.wait_for_node(process)
            start = streams.mark()
            client.publish_angle(0.25)
            client.collect(1)
            assert client.spin_until(lambda: len(streams.joints.received) > start[0], 5.0)
            message = streams.joints.received[start[0]][1]
            assert (message.name, list(message.position)) == (['front_left_steer'], [0.25])
            (result,) = client.set_parameters({'steering_joint_name': ''})
            assert not result.successful
            assert result.reason.startswith('publish_joint_states needs steering_joint_name')
        finally:
            streams.close()


def axle_cases():
    """Return pytest params (URDF text, left joint, right joint) of the axles tried."""
    cases = []
    for case in ('cambered_toed', 'axis_down_upside_down', 'hinge_decoys_offset_cylinders'):
        axle = Axle(case)
        cases.append(pytest.param(axle.text, *axle.joints, id=case))
    cases.append(pytest.param((ROOT / 'config' / 'axle.urdf').read_text(encoding='utf-8'),
                              'left_steering_joint', 'right_steering_joint',
                              id='export config/axle.urdf'))
    return cases


@pytest.mark.parametrize('text, left_joint, right_joint', axle_cases())
def test_axle_node_joint_states_and_contact_frames_are_the_urdfs(
        tmp_path, text, left_joint, right_joint):
    robot, urdf = parse(text), axle_from_urdf(text, left_joint, right_joint)
    arguments = params_file(tmp_path, {
        'robot_description': text, 'left.urdf_steering_joint': left_joint,
        'right.urdf_steering_joint': right_joint, 'publish_joint_states': True,
        'publish_contact_frames': True, 'diagnostics_period': 0.0})
    wheels = (urdf.left, urdf.right)
    with NodeProcess(namespace='/axle_joints', ros_args=arguments, subject=AXLE) as process, \
            RosClient('/axle_joints', subject=AXLE) as client:
        streams = Streams(client)
        try:
            client.wait_for_node(process)
            for theta in THETAS:
                start = streams.mark()
                client.publish_angle(theta)
                (messages,) = client.collect(1)
                joints, tf = streams.following(start)
                assert joints.name == [wheel.steering_joint for wheel in wheels]
                assert not joints.velocity and not joints.effort
                assert_stamped_as(joints, messages['left/wheel_pose'])
                assert [(entry.header.frame_id, entry.child_frame_id)
                        for entry in tf.transforms] == [
                    (robot.joint_map[wheel.steering_joint].child, wheel.wheel_link + '_contact')
                    for wheel in wheels]
                for side, wheel, q, entry in zip(('left', 'right'), wheels, joints.position,
                                                 tf.transforms):
                    delta = messages[f'{side}/steering_angle'].data
                    assert q == pytest.approx(wheel.joint_sign * delta, abs=1e-15)
                    load = AXLE_DEFAULTS[f'{side}.vertical_load']
                    assert_wheel_outputs(messages, expected_numbers(
                        robot, wheel.steering_joint, wheel.wheel_link, urdf.base_frame, q,
                        load), load, f'{side}/')
                    point = messages[f'{side}/contact_point'].point
                    assert_contact_frame(entry, robot, urdf.base_frame, wheel.steering_joint, q,
                                         (point.x, point.y, point.z),
                                         messages[f'{side}/road_wheel_angle'].data)
        finally:
            streams.close()
        assert process.stop() == 0
