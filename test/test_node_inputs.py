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
Every subscription of both nodes, on both executors, takes a valid message after malformed ones.

On each topic a node subscribes to (every steering input its parameters can select, each tyre
wrench, /clock under use_sim_time) one publisher sends malformed serialised bytes, the empty
(0-byte) one among them, then valid messages, until an answer shows the valid one applied.

Fast DDS refuses an empty sample before any node sees it, and a reliable reader waits for it
until the sender's history no longer holds it: a reliable steering input resumes once that
sender has published its history's depth more (10, the ROS default, here), so the steering
publisher repeats its valid input until it is answered. The tyre wrenches are read best effort
(publishing.WRENCH_QOS): one valid wrench after the malformed ones applies at once, to the
next answers.
"""

import random

from builtin_interfaces.msg import Time
import pytest
from rclpy.qos import QoSProfile
from rclpy.qos import ReliabilityPolicy
from rclpy.serialization import serialize_message
from ros_harness import AXLE
from ros_harness import NodeProcess
from ros_harness import RosClient
from ros_harness import WHEEL
from rosgraph_msgs.msg import Clock
from steer_tyre_kinematics.axle import SIDES
from steer_tyre_kinematics.parameters import EXECUTOR_CHOICES
from steer_tyre_kinematics.parameters import geometry_from_parameters
from test_axle_node import assert_axle_outputs_match
from test_axle_node import input_theta
from test_axle_node import static_wrenches
from test_node import assert_outputs_match
from test_node_attack import INPUT_PARAMETERS
from test_node_attack import valid_messages

# The angle of every valid steering input of test_node_attack.valid_messages, rad.
VALID_ANGLE = 0.3
# The valid wrench of valid_messages: force (N) and couple (N m), in frame_id.
VALID_FORCE, VALID_TORQUE = (1.0, 2.0, 3000.0), (0.0, 0.0, 5.0)
# The history of the malformed messages' publisher: the ROS default.
SENDER_DEPTH = 10
# Generous bounds, s, for events on 2 shared cores; never a measure of speed.
APPLY_TIMEOUT_S = 30.0
REPEAT_S = 0.1
CLOCK_S = 1234


def malformed(valid, rng):
    """Return malformed serialised messages of valid's type: empty, truncated, garbage."""
    return [b'', valid[:1], valid[:4], valid[:len(valid) // 2], valid[:-1],
            b'\x00\x05' + valid[2:],                                 # unknown representation
            valid[:4] + b'\xff\xff\xff\x7f' + valid[8:],             # huge length or stamp
            bytes(rng.randrange(256) for _ in range(rng.randrange(1, 200))),
            valid[:4] + bytes(rng.randrange(256) for _ in range(7))]


def publish_malformed(client, publisher, valid, topic):
    """Publish the malformed messages on publisher, one at a time, the empty one first."""
    refused = []
    for data in malformed(valid, random.Random(topic)):
        try:
            publisher.publish(data)
        except Exception:  # noqa: B902 rmw refuses some bytes before they are sent
            refused.append(data)
        client.spin_for(0.01)
    assert b'' not in refused and len(refused) < 3, refused


def matches(check, outputs):
    """Return whether check(outputs) passes."""
    try:
        check(outputs)
    except AssertionError:
        return False
    return True


def answered(client, check):
    """Return whether the newest message of every output passes check."""
    return min(client.pending().values()) > 0 and matches(check, client.latest())


def steering_check(subject, values, angle=VALID_ANGLE, wrench=None, stamp=None):
    """Return check(outputs) of the answer to angle under values, with a tyre wrench or none."""
    if subject is WHEEL:
        geometry = geometry_from_parameters(values)
        force, torque = wrench or ((0.0, 0.0, values['vertical_load']), None)

        def check(outputs):
            assert_outputs_match(outputs, geometry, angle, values['frame_id'], force, torque)
            assert stamp is None or outputs.wheel_pose.header.stamp == stamp
        return check
    wrenches = static_wrenches(values) if wrench is None else (wrench,) * len(SIDES)
    theta = input_theta(values, angle)

    def check(outputs):
        assert_axle_outputs_match(outputs, values, theta, wrenches)
        assert stamp is None or outputs['left/wheel_pose'].header.stamp == stamp
    return check


def wait_until_applied(client, check, publish):
    """Call publish() every REPEAT_S until an answer passes check; fail after APPLY_TIMEOUT_S."""
    deadline_repeats = round(APPLY_TIMEOUT_S / REPEAT_S)
    for _ in range(deadline_repeats):
        publish()
        if client.spin_until(lambda: answered(client, check), REPEAT_S):
            client.clear()
            return
    check(client.latest())  # fails with the mismatch
    raise AssertionError('no answer applied the valid message')


@pytest.fixture(scope='module', params=[(subject, executor) for subject in (WHEEL, AXLE)
                                        for executor in EXECUTOR_CHOICES],
                ids=lambda param: f'{param[0].program}-{param[1]}')
def node(request):
    """Yield (process, client) of one node on one executor, in a namespace of its own."""
    subject, executor = request.param
    namespace = f'/inputs_{subject.program}_{executor}'
    with NodeProcess(namespace=namespace, parameters={'executor': executor},
                     subject=subject) as process, \
            RosClient(namespace, subject=subject) as client:
        client.wait_for_node(process)
        assert client.wait_for_wrench_subscriptions()
        yield process, client


def sender(client, msgtype, topic, reliability=ReliabilityPolicy.RELIABLE):
    """Return a new publisher on topic of SENDER_DEPTH, once the node subscribes to it."""
    publisher = client.node.create_publisher(
        msgtype, topic, QoSProfile(depth=SENDER_DEPTH, reliability=reliability))
    assert client.spin_until(lambda: publisher.get_subscription_count() > 0, APPLY_TIMEOUT_S)
    return publisher


def test_every_steering_input_takes_a_valid_message_after_malformed_ones(node):
    process, client = node
    subject = client.subject
    for topic, (publisher_of, valid) in valid_messages(subject).items():
        if topic in subject.wrench_topics:
            continue
        selecting = INPUT_PARAMETERS.get(topic, {})
        values = dict(subject.table.defaults, **selecting)
        try:
            if selecting:
                assert client.set_parameters_atomically(selecting).successful
                client.subscribe_outputs(values)
                client.wait_for_node(process)
            publisher = sender(client, publisher_of(client).msg_type, topic)
            publish_malformed(client, publisher, valid, topic)
            wait_until_applied(client, steering_check(subject, values),
                               lambda: publisher.publish(valid))
            client.node.destroy_publisher(publisher)
        finally:
            if selecting:
                client.set_parameters_atomically({name: subject.table.defaults[name]
                                                  for name in selecting})
                client.subscribe_outputs(subject.table.defaults)
                client.wait_for_node(process)
    assert process.returncode is None
    assert 'bytes on' in process.stderr() and 'Traceback' not in process.stderr()


def test_a_valid_wrench_after_malformed_ones_applies_at_once(node):
    """One valid wrench, sent once after the malformed ones, is in force for the next answers."""
    process, client = node
    subject = client.subject
    values = subject.table.defaults
    # The wrench stays in force however long the answers take to come.
    assert client.set_parameters({'tyre_wrench_timeout': 0.0})[0].successful
    try:
        for topic in subject.wrench_topics:
            _, wrench = valid_messages(subject)[topic]
            publisher = sender(client, client.wrench_publishers[topic].msg_type, topic)
            publish_malformed(client, publisher, wrench, topic)
            publisher.publish(wrench)   # once; on each wheel's topic before asking
        check = steering_check(subject, values, wrench=(VALID_FORCE, VALID_TORQUE))
        wait_until_applied(client, check, lambda: client.publish_input(values, VALID_ANGLE))
    finally:
        assert client.set_parameters({'tyre_wrench_timeout': values['tyre_wrench_timeout']})[
            0].successful
    stderr = process.stderr()
    # One warning line at most in WARNING_THROTTLE_S for both wheels' topics.
    assert any(f'bytes on {topic} that are no tyre wrench' in stderr
               for topic in subject.wrench_topics)
    assert process.returncode is None and 'Traceback' not in stderr


def test_clock_takes_a_valid_message_after_malformed_ones(node):
    process, client = node
    subject = client.subject
    assert client.set_parameters({'use_sim_time': True})[0].successful
    try:
        valid = serialize_message(Clock(clock=Time(sec=CLOCK_S, nanosec=0)))
        publisher = sender(client, Clock, '/clock', ReliabilityPolicy.BEST_EFFORT)
        publish_malformed(client, publisher, valid, '/clock')
        check = steering_check(subject, subject.table.defaults,
                               stamp=Time(sec=CLOCK_S, nanosec=0))

        def publish():
            publisher.publish(valid)
            client.publish_input(subject.table.defaults, VALID_ANGLE)
        wait_until_applied(client, check, publish)
    finally:
        assert client.set_parameters({'use_sim_time': False})[0].successful
    assert process.returncode is None and 'Traceback' not in process.stderr()
