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


"""The node's /tf: the wheel pose and the tyre contact frame, one TFMessage per input."""

from contextlib import contextmanager
import math
from pathlib import Path
import sys

import numpy as np
import pytest
from rclpy.qos import DurabilityPolicy
from rclpy.qos import HistoryPolicy
from rclpy.qos import ReliabilityPolicy
from ros_harness import NodeProcess
from ros_harness import RosClient
from ros_harness import WHEEL
from steer_tyre_kinematics.interface import INPUT_QOS_DEPTH
from steer_tyre_kinematics.interface import NODE_NAME
from steer_tyre_kinematics.interface import OUTPUT_QOS_DEPTH
from steer_tyre_kinematics.interface import TF_QOS_DEPTH
from steer_tyre_kinematics.interface import TF_TOPIC
from steer_tyre_kinematics.interface import TF_TYPE
from steer_tyre_kinematics.parameters import DEFAULTS
from steer_tyre_kinematics.parameters import EXECUTOR_CHOICES
from steer_tyre_kinematics.tf_publisher import TF_QOS
from test_node_markers import Listener
from test_tf_frames import compose
from tf2_msgs.msg import TFMessage

NAMESPACE = '/tf_wheel'
FRAME_ID = 'tf_body'
CHILD = 'front_left_wheel'
ANGLES = [-0.6, -0.25, 0.0, 0.1, 0.45, 0.7]


@contextmanager
def node_with_tf(namespace, parameters, subject=WHEEL, keep=None):
    """Yield (process, client, /tf listener) of the subject's node, its /tf publisher found."""
    with NodeProcess(namespace=namespace, parameters=parameters, subject=subject) as process, \
            RosClient(namespace, subject=subject) as client:
        listener = Listener(client, TFMessage, TF_TOPIC, keep=keep)
        client.wait_for_node(process)
        assert client.spin_until(lambda: tf_publishers_in(client, namespace) == 1, 10.0)
        client.spin_for(0.2)
        listener.received.clear()
        yield process, client, listener


@pytest.fixture(scope='module', params=EXECUTOR_CHOICES)
def tf_node(request):
    """Yield (process, client, /tf listener) of a node with tf_child_frame, on each executor."""
    with node_with_tf(NAMESPACE, {'frame_id': FRAME_ID, 'tf_child_frame': CHILD,
                                  'executor': request.param, 'diagnostics_period': 0.0}) as node:
        yield node


def transform_of(entry):
    """Return (translation, rotation) of a geometry_msgs/TransformStamped."""
    translation, rotation = entry.transform.translation, entry.transform.rotation
    return ((translation.x, translation.y, translation.z),
            (rotation.x, rotation.y, rotation.z, rotation.w))


def ask(client, listener, delta, values=None, stamp=None):
    """
    Publish delta; return the outputs and the one TFMessage of that input.

    On the input of parameter values (client.publish_input), the defaults' if None.
    """
    start = len(listener.received)
    client.publish_input(values or client.subject.table.defaults, delta, stamp)
    (outputs,) = client.collect(1)
    assert client.spin_until(lambda: len(listener.received) > start, 5.0)
    client.spin_for(0.05)
    assert len(listener.received) == start + 1
    return outputs, listener.received[start][1]


def test_tf_composes_to_the_wheel_pose_and_the_contact_point(tf_node):
    process, client, listener = tf_node
    for delta in ANGLES:
        outputs, message = ask(client, listener, delta)
        wheel, contact = message.transforms
        assert (wheel.header.frame_id, wheel.child_frame_id) == (FRAME_ID, CHILD)
        assert (contact.header.frame_id, contact.child_frame_id) == (CHILD, CHILD + '_contact')
        # Stamped as the outputs.
        assert wheel.header.stamp == contact.header.stamp == outputs.wheel_pose.header.stamp
        pose = outputs.wheel_pose.pose
        assert transform_of(wheel) == (
            (pose.position.x, pose.position.y, pose.position.z),
            (pose.orientation.x, pose.orientation.y, pose.orientation.z, pose.orientation.w))
        translation, rotation = compose(transform_of(wheel), transform_of(contact))
        point = outputs.contact_point.point
        np.testing.assert_allclose(translation, (point.x, point.y, point.z), rtol=0, atol=1e-12)
        np.testing.assert_allclose(rotation @ rotation.T, np.eye(3), rtol=0, atol=1e-12)
        psi = outputs.road_wheel_angle.data
        np.testing.assert_allclose(rotation[:, 2], (0.0, 0.0, 1.0), rtol=0, atol=1e-12)
        np.testing.assert_allclose(rotation[:, 0], (math.cos(psi), math.sin(psi), 0.0),
                                   rtol=0, atol=1e-12)
        np.testing.assert_allclose(rotation[:, 1], (-math.sin(psi), math.cos(psi), 0.0),
                                   rtol=0, atol=1e-12)
    assert 'Traceback' not in process.stderr()


def test_tf_topic_type_and_broadcaster_qos(tf_node):
    process, client, _ = tf_node
    published = dict(client.node.get_publisher_names_and_types_by_node(NODE_NAME, NAMESPACE))
    assert published[TF_TOPIC] == [TF_TYPE]
    (endpoint,) = [info for info in client.node.get_publishers_info_by_topic(TF_TOPIC)
                   if info.node_namespace == NAMESPACE]
    qos = endpoint.qos_profile
    assert (qos.reliability, qos.durability) == (ReliabilityPolicy.RELIABLE,
                                                 DurabilityPolicy.VOLATILE)
    # The graph does not carry history and depth: the profile the publisher is made with.
    assert (TF_QOS.history, TF_QOS.depth, TF_QOS.reliability, TF_QOS.durability) == (
        HistoryPolicy.KEEP_LAST, OUTPUT_QOS_DEPTH, ReliabilityPolicy.RELIABLE,
        DurabilityPolicy.VOLATILE)
    assert TF_QOS_DEPTH == OUTPUT_QOS_DEPTH >= INPUT_QOS_DEPTH
    assert (f'/tf ({FRAME_ID} -> {CHILD}, {CHILD} -> {CHILD}_contact) per input'
            in process.stderr())


def test_tf_frames_follow_parameter_changes_and_bad_frames_are_refused(tf_node):
    _, client, listener = tf_node
    (result,) = client.set_parameters({'tf_child_frame': 'hub'})
    assert result.successful, result.reason
    _, message = ask(client, listener, 0.2)
    assert [(t.header.frame_id, t.child_frame_id) for t in message.transforms] == [
        (FRAME_ID, 'hub'), ('hub', 'hub_contact')]
    for values, reason in [
            ({'tf_child_frame': '/hub'}, "tf_child_frame '/hub': tf2 frame ids cannot start"),
            ({'tf_child_frame': FRAME_ID}, f"tf_child_frame '{FRAME_ID}' is frame_id"),
            ({'frame_id': 'hub'}, "tf_child_frame 'hub' is frame_id"),
            ({'frame_id': 'hub_contact'}, "its contact frame 'hub_contact' is frame_id"),
            ({'frame_id': ''}, "frame_id '' (the parent frame of tf_child_frame): tf2 frame ids "
                               'cannot be empty')]:
        (result,) = client.set_parameters(values)
        assert not result.successful
        assert reason in result.reason
    assert client.get_parameters(['frame_id', 'tf_child_frame']) == {
        'frame_id': FRAME_ID, 'tf_child_frame': 'hub'}
    (result,) = client.set_parameters({'frame_id': 'car'})
    assert result.successful
    _, message = ask(client, listener, 0.2)
    assert message.transforms[0].header.frame_id == 'car'
    assert client.set_parameters_atomically({'frame_id': FRAME_ID, 'tf_child_frame': CHILD})\
        .successful
    _, message = ask(client, listener, 0.2)
    assert [(t.header.frame_id, t.child_frame_id) for t in message.transforms] == [
        (FRAME_ID, CHILD), (CHILD, CHILD + '_contact')]


def tf_publishers_in(client, namespace):
    """Return how many /tf publishers nodes in namespace have (other tests' nodes may run)."""
    return sum(info.node_namespace == namespace
               for info in client.node.get_publishers_info_by_topic(TF_TOPIC))


def test_no_tf_by_default_and_none_once_tf_child_frame_is_emptied():
    assert DEFAULTS['tf_child_frame'] == ''
    namespace = '/tf_off'
    with NodeProcess(namespace=namespace, parameters={'frame_id': 'off_body'}) as process, \
            RosClient(namespace) as client:
        listener = Listener(client, TFMessage, TF_TOPIC, keep=lambda message: any(
            entry.header.frame_id == 'off_body' for entry in message.transforms))
        client.wait_for_node(process)
        assert tf_publishers_in(client, namespace) == 0
        assert '/tf (' not in process.stderr()
        matched = listener.subscription.get_publisher_count()    # other nodes' /tf publishers
        (result,) = client.set_parameters({'tf_child_frame': 'off_wheel'})
        assert result.successful
        assert client.spin_until(lambda: tf_publishers_in(client, namespace) == 1, 10.0)
        # The listener's subscription matched to the new /tf publisher, or its first message,
        # volatile, could be sent before it is.
        assert client.spin_until(
            lambda: listener.subscription.get_publisher_count() == matched + 1, 10.0)
        _, message = ask(client, listener, 0.3)
        assert message.transforms[0].child_frame_id == 'off_wheel'
        (result,) = client.set_parameters({'tf_child_frame': ''})
        assert result.successful
        assert client.spin_until(lambda: tf_publishers_in(client, namespace) == 0, 10.0)
        start = len(listener.received)
        client.publish_angle(0.1)
        client.collect(1)
        client.spin_for(0.3)
        assert len(listener.received) == start
        assert process.stop() == 0


def test_bench_tf_reports_every_figure():
    """bench/bench_tf.py runs in this process (rclpy's default context) and reports each case."""
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / 'bench'))
    try:
        import bench_tf
    finally:
        sys.path.pop(0)
    figures = bench_tf.measure(repeats=1, inputs=20)
    assert set(figures) == {'node, tf_child_frame empty', 'node, tf_child_frame set',
                            'wheel_transforms', 'tf_message_encoder',
                            'TfPublisher.publish (encoding too), no reader'}
    assert all(value > 0.0 for value in figures.values())
