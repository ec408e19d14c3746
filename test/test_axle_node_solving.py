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

"""steer_axle_node in this process: what it solves for an input follows what is subscribed."""

import copy
import math
import time

import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter
from rclpy.qos import QoSProfile
from rclpy.qos import ReliabilityPolicy
from rclpy.serialization import serialize_message
from std_msgs.msg import Float64
from steer_tyre_kinematics import axle_node
from steer_tyre_kinematics.axle import solve_axle
from steer_tyre_kinematics.interface import AXLE_QUANTITIES
from steer_tyre_kinematics.interface import axle_quantity_values
from steer_tyre_kinematics.parameters import AXLE_DEFAULTS
from steer_tyre_kinematics.parameters import axle_from_parameters
from steer_tyre_kinematics.publishing import SUBSCRIBER_COUNT_PERIOD_NS
from test_axle_node import static_wrenches

NAMESPACE = '/what_is_read'
THETAS = (-2.5, -0.3, 0.0, 0.7, 4.1)
QOS = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)


class Solves:
    """Counts the node's calls of solve_axle."""

    def __init__(self):
        self.calls = 0

    def __call__(self, axle, theta):
        self.calls += 1
        return solve_axle(axle, theta)


@pytest.fixture
def node_and_reader(monkeypatch):
    """Yield the axle node with its defaults, a reader node beside it and the solve counter."""
    solves = Solves()
    monkeypatch.setattr(axle_node, 'solve_axle', solves)
    rclpy.init(args=['--ros-args', '-r', f'__ns:={NAMESPACE}'])
    try:
        node = axle_node.SteerAxleNode()
        reader = rclpy.create_node('reader', namespace=NAMESPACE)
        executor = SingleThreadedExecutor()
        executor.add_node(reader)
        yield node, reader, executor, solves
        executor.shutdown()
        reader.destroy_node()
        node.destroy_node()
    finally:
        rclpy.try_shutdown()


def subscribe(node, reader, executor, topics):
    """Subscribe the reader to topics (relative, Float64); return {topic: messages received}."""
    received = {topic: [] for topic in topics}
    for topic in topics:
        reader.create_subscription(Float64, topic, received[topic].append, QOS)
    deadline = time.monotonic() + 10.0
    while not all(node.count_subscribers(f'{NAMESPACE}/{topic}') > 0 for topic in topics):
        assert time.monotonic() < deadline, f'the node never saw subscribers of {topics}'
        executor.spin_once(timeout_sec=0.05)
    time.sleep(2 * SUBSCRIBER_COUNT_PERIOD_NS / 1e9)  # the node counts at its next input
    return received


def answer(node, executor, received):
    """Give the node each of THETAS; return what the reader got, per topic, in order."""
    for theta in THETAS:
        node._on_steering_angle(serialize_message(Float64(data=theta)))
    deadline = time.monotonic() + 10.0
    while min(len(messages) for messages in received.values()) < len(THETAS):
        assert time.monotonic() < deadline, {topic: len(m) for topic, m in received.items()}
        executor.spin_once(timeout_sec=0.05)
    return {topic: [message.data for message in messages[-len(THETAS):]]
            for topic, messages in received.items()}


def expected(topics):
    """Return the core's numbers of the Float64 topics at THETAS, solved whole."""
    axle = axle_from_parameters(AXLE_DEFAULTS)
    solved = [axle_quantity_values(axle, solve_axle(axle, theta), static_wrenches(AXLE_DEFAULTS))
              for theta in THETAS]
    return {topic: [values[AXLE_QUANTITIES.index(topic.replace('/', '.'))] for values in solved]
            for topic in topics}


def test_only_the_steering_system_is_solved_while_only_it_is_read(node_and_reader):
    node, reader, executor, solves = node_and_reader
    topics = ('steering_wheel_torque', 'rack_force')
    received = subscribe(node, reader, executor, topics)
    assert answer(node, executor, received) == expected(topics)
    assert solves.calls == 0
    # The markers solve the latest input when they are drawn: as from its whole solve.
    axle, theta, stamp = node._latest
    assert theta == THETAS[-1]
    node._fill_markers(node._latest)
    assert solves.calls == 1
    solves.calls = 0
    drawn_later = copy.deepcopy(node._marker_array)
    node._fill_markers((axle, solve_axle(axle, theta), stamp))
    assert node._marker_array == drawn_later

    # A wheel on /tf needs the wheels' poses of every input: solved whole.
    node.set_parameters([Parameter('left.tf_child_frame', value='left_wheel')])
    assert answer(node, executor, received) == expected(topics)
    assert solves.calls == len(THETAS)
    node.set_parameters([Parameter('left.tf_child_frame', value='')])
    answer(node, executor, received)
    assert solves.calls == len(THETAS)

    # An output of a wheel is read: solved whole again.
    received.update(subscribe(node, reader, executor, ('left/camber',)))
    assert answer(node, executor, received) == expected(topics + ('left/camber',))
    assert solves.calls == 2 * len(THETAS)


def test_an_input_at_a_wheels_reach_end_is_published_as_infinite_torque(node_and_reader):
    # With a steep left kingpin on the ackermann linkage the high end of the reach is where the
    # left wheel's road-wheel angle turns back: d(delta_L)/d(theta) is infinite there.
    node, reader, executor, _ = node_and_reader
    assert node.set_parameters_atomically([
        Parameter('linkage', value='ackermann'),
        Parameter('left.caster_angle', value=0.9)]).successful
    high = node._geometry.reach[1]
    for topics in (('steering_wheel_torque',), ('steering_wheel_torque', 'left/camber')):
        received = subscribe(node, reader, executor, topics)
        accepted = node._accepted
        node._on_steering_angle(serialize_message(Float64(data=high)))
        deadline = time.monotonic() + 10.0
        while not all(received.values()):
            assert time.monotonic() < deadline, f'no answer on {topics}'
            executor.spin_once(timeout_sec=0.05)
        assert node._accepted == accepted + 1
        assert received['steering_wheel_torque'][-1].data == -math.inf
