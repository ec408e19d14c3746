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

"""The node's markers topic: geometry, header, rate, lazy publishing, run-time parameters."""

import time

from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray
import pytest
import rclpy
from rclpy.parameter import Parameter
from rclpy.qos import QoSProfile
from rclpy.qos import ReliabilityPolicy
from ros_harness import NodeProcess
from ros_harness import RosClient
from steer_tyre_kinematics.axle_node import SteerAxleNode
from steer_tyre_kinematics.interface import DIAGNOSTICS_TOPIC
from steer_tyre_kinematics.interface import MARKERS_TOPIC
from steer_tyre_kinematics.interface import MARKERS_TYPE
from steer_tyre_kinematics.interface import NODE_NAME
from steer_tyre_kinematics.kinematics import solve_float
from steer_tyre_kinematics.node import SteerTyreNode
from steer_tyre_kinematics.parameters import DEFAULTS
from steer_tyre_kinematics.parameters import EXECUTOR_CHOICES
from steer_tyre_kinematics.parameters import geometry_from_parameters
from steer_tyre_kinematics.publishing import LONGEST_TIMER_PERIOD_S
from test_markers import assert_markers_match
from visualization_msgs.msg import MarkerArray

JOINT = 'steer'
MARKER_RATE = 5.0
GEOMETRY = geometry_from_parameters(DEFAULTS)
QOS = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)
MATCH_TIMEOUT_S = 10.0


class Listener:
    """A subscription of the client that keeps (arrival time, message), those keep() accepts."""

    def __init__(self, client, message_type, topic, keep=None):
        self.client = client
        self.received = []
        self.keep = keep
        self.subscription = client.node.create_subscription(message_type, topic, self._on, QOS)

    def _on(self, message):
        if self.keep is None or self.keep(message):
            self.received.append((time.monotonic(), message))

    def wait_for_publisher(self):
        assert self.client.spin_until(lambda: self.subscription.get_publisher_count() > 0,
                                      MATCH_TIMEOUT_S)

    def close(self):
        self.client.node.destroy_subscription(self.subscription)

    def wait_for(self, condition, timeout=5.0, start=0):
        """Spin until a message from index start on satisfies condition; return it or None."""
        found = []

        def check():
            found.extend(message for _, message in self.received[start:] if condition(message))
            return bool(found)
        self.client.spin_until(check, timeout)
        return found[0] if found else None


def marker_node(namespace, executor, **parameters):
    return NodeProcess(namespace=namespace, parameters=dict(
        {'steering_joint': JOINT, 'frame_id': 'marker_body', 'marker_rate': MARKER_RATE,
         'diagnostics_period': 0.2, 'executor': executor}, **parameters))


@pytest.fixture(scope='module', params=EXECUTOR_CHOICES)
def markers_node(request):
    """Yield (process, client, namespace) of a node on each executor, input joint_states."""
    namespace = f'/markers_{request.param}'
    with marker_node(namespace, request.param) as process, RosClient(namespace) as client:
        client.wait_for_node(process)
        yield process, client, namespace


def send_inputs(client, seconds, rate=100.0, delta=0.25, stamp=None):
    """Publish the joint at about rate Hz for seconds, spinning in between."""
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        client.publish_joint_state([JOINT], [delta], stamp)
        client.spin_for(1.0 / rate)


def markers_report(node_listener):
    """Return (stamp on the node clock, s; markers published) of the node's next report."""
    start = len(node_listener.received)
    report = node_listener.wait_for(lambda message: True, start=start)
    assert report is not None, 'no /diagnostics from the node'
    values = {value.key: value.value for value in report.status[0].values}
    stamp = report.header.stamp
    return stamp.sec + stamp.nanosec / 1e9, int(values['markers published'])


def markers_published(client, node_listener):
    """Return the node's count of published markers from its next /diagnostics report."""
    return markers_report(node_listener)[1]


def own_diagnostics(client, namespace):
    """Return a Listener of the /diagnostics reports of the node in namespace."""
    node = f'{namespace}/{NODE_NAME}'
    return Listener(client, DiagnosticArray, DIAGNOSTICS_TOPIC, keep=lambda message: any(
        value.key == 'node' and value.value == node
        for status in message.status for value in status.values))


def test_markers_show_the_latest_state_with_its_stamp(markers_node):
    process, client, namespace = markers_node
    listener = Listener(client, MarkerArray, MARKERS_TOPIC)
    try:
        listener.wait_for_publisher()
        published = dict(client.node.get_publisher_names_and_types_by_node(NODE_NAME,
                                                                           namespace))
        assert published[f'{namespace}/{MARKERS_TOPIC}'] == [MARKERS_TYPE]
        for delta, sec in ((0.7, 77), (-0.55, 78), (2.5, 79)):
            stamp = Time(sec=sec, nanosec=5)
            client.publish_joint_state([JOINT], [delta], stamp)
            array = listener.wait_for(lambda message: message.markers[0].header.stamp == stamp)
            assert array is not None, f'no markers stamped {stamp}'
            assert_markers_match(array, GEOMETRY, solve_float(GEOMETRY, delta),
                                 DEFAULTS['wheel_width'], 'marker_body', stamp)
    finally:
        listener.close()
    assert process.returncode is None


def test_marker_rate_bounds_the_markers(markers_node):
    _, client, _ = markers_node
    listener = Listener(client, MarkerArray, MARKERS_TOPIC)
    try:
        listener.wait_for_publisher()
        send_inputs(client, 0.5)
        start = time.monotonic()
        window = 2.0
        send_inputs(client, window)
        end = time.monotonic()
        count = sum(start <= arrival < end for arrival, _ in listener.received)
        # 200 inputs in the window; the timer publishes at most one marker array per tick.
        assert 1 <= count <= MARKER_RATE * window + 2, count
    finally:
        listener.close()


def test_markers_wait_for_a_new_state_and_a_new_subscriber_gets_the_latest(markers_node):
    _, client, _ = markers_node
    listener = Listener(client, MarkerArray, MARKERS_TOPIC)
    late = None
    try:
        listener.wait_for_publisher()
        stamp = Time(sec=90)
        client.publish_joint_state([JOINT], [0.3], stamp)
        assert listener.wait_for(lambda message: message.markers[0].header.stamp == stamp)
        client.spin_for(3.0 / MARKER_RATE)
        quiet_from = len(listener.received)
        client.spin_for(1.0)
        assert len(listener.received) == quiet_from, 'markers again without a new state'
        late = Listener(client, MarkerArray, MARKERS_TOPIC)
        late.wait_for_publisher()
        array = late.wait_for(lambda message: True, timeout=5.0)
        assert array is not None, 'a new subscriber got no markers of the latest state'
        assert_markers_match(array, GEOMETRY, solve_float(GEOMETRY, 0.3),
                             DEFAULTS['wheel_width'], 'marker_body', stamp)
    finally:
        listener.close()
        if late is not None:
            late.close()


def test_markers_are_published_only_while_subscribed(markers_node):
    _, client, namespace = markers_node
    diagnostics = own_diagnostics(client, namespace)
    try:
        diagnostics.wait_for_publisher()
        # No markers subscriber yet in this test; earlier tests' subscriptions are gone.
        before = markers_published(client, diagnostics)
        send_inputs(client, 1.0)
        assert markers_published(client, diagnostics) == before

        listener = Listener(client, MarkerArray, MARKERS_TOPIC)
        listener.wait_for_publisher()
        send_inputs(client, 1.0)
        assert listener.received
        during = markers_published(client, diagnostics)
        assert during > before
        listener.close()
        assert client.spin_until(
            lambda: client.node.count_subscribers(f'{namespace}/{MARKERS_TOPIC}') == 0, 5.0)
        # The node learns of the gone subscription through discovery: wait until it stops.
        deadline = time.monotonic() + MATCH_TIMEOUT_S
        count = markers_published(client, diagnostics)
        while time.monotonic() < deadline:
            send_inputs(client, 1.0)
            count, previous = markers_published(client, diagnostics), count
            if count == previous:
                break
        else:
            pytest.fail('the node went on publishing markers without a subscriber')
        send_inputs(client, 1.0)
        assert markers_published(client, diagnostics) == count
    finally:
        diagnostics.close()


def test_marker_rate_and_wheel_width_change_at_run_time(markers_node):
    _, client, namespace = markers_node
    listener = Listener(client, MarkerArray, MARKERS_TOPIC)
    diagnostics = own_diagnostics(client, namespace)
    try:
        listener.wait_for_publisher()
        assert all(result.successful for result in client.set_parameters({'marker_rate': 0.0}))
        client.spin_for(2.0 / MARKER_RATE)
        quiet_from = len(listener.received)
        send_inputs(client, 1.0)
        assert len(listener.received) == quiet_from, 'markers with marker_rate 0'

        stamp = Time(sec=123)
        client.publish_joint_state([JOINT], [-0.2], stamp)
        assert all(result.successful for result in client.set_parameters(
            {'marker_rate': 20.0, 'wheel_width': 0.31}))
        array = listener.wait_for(lambda message: message.markers[0].header.stamp == stamp,
                                  start=quiet_from)
        assert array is not None, 'no markers after marker_rate went from 0 to 20 Hz'
        assert_markers_match(array, GEOMETRY, solve_float(GEOMETRY, -0.2), 0.31, 'marker_body',
                             stamp)

        # No new input: a new width alone draws the markers again.
        mark = len(listener.received)
        assert all(result.successful for result in client.set_parameters({'wheel_width': 0.12}))
        array = listener.wait_for(lambda message: True, start=mark)
        assert array is not None and array.markers[0].scale.z == 0.12
        # At most 20 Hz on the node clock, whatever this machine's pace: the node's own count
        # between two of its reports at least 1 s apart, new states coming all the while.
        diagnostics.wait_for_publisher()
        first_s, first = markers_report(diagnostics)
        last_s, last = first_s, first
        while last_s - first_s < 1.0:
            send_inputs(client, 0.1)
            last_s, last = markers_report(diagnostics)
        assert 0 < last - first <= 20.0 * (last_s - first_s) + 1, (last - first, last_s - first_s)
    finally:
        client.set_parameters({'marker_rate': MARKER_RATE, 'wheel_width': DEFAULTS['wheel_width']})
        listener.close()
        diagnostics.close()


def test_marker_rate_zero_at_start_up_publishes_no_markers():
    namespace = '/markers_off'
    with marker_node(namespace, EXECUTOR_CHOICES[0], marker_rate=0.0) as process, \
            RosClient(namespace) as client:
        client.wait_for_node(process)
        listener = Listener(client, MarkerArray, MARKERS_TOPIC)
        listener.wait_for_publisher()
        send_inputs(client, 1.5)
        assert listener.received == []
        listener.close()
        assert process.stop() == 0


@pytest.mark.parametrize('node_class', [SteerTyreNode, SteerAxleNode],
                         ids=lambda node_class: node_class.__name__)
def test_timer_periods_beyond_a_timers_are_timed_at_its_bounds(node_class):
    # 1 / 1e-300 Hz is beyond the int64 nanoseconds of an rclpy timer, at start-up and at run
    # time: the markers are timed at the longest period instead of the node raising.
    longest_ns = int(LONGEST_TIMER_PERIOD_S * 1e9)
    rclpy.init(args=['--ros-args', '-r', '__ns:=/slowest_markers', '-p',
                     'marker_rate:=1e-300'])
    try:
        node = node_class()
        assert node._marker_timer.timer_period_ns == longest_ns
        for rate, period_ns in ((20.0, 50_000_000), (1e-10, longest_ns), (2e-10, 5e18)):
            result = node.set_parameters_atomically([Parameter('marker_rate', value=rate)])
            assert result.successful, result.reason
            assert node._values['marker_rate'] == rate
            assert node._marker_timer.timer_period_ns == period_ns
        # A diagnostics_period in its range but below 1 ms would time reports 0 ns apart.
        for period, period_ns in ((1e-10, 1_000_000), (0.5, 500_000_000)):
            result = node.set_parameters_atomically(
                [Parameter('diagnostics_period', value=period)])
            assert result.successful, result.reason
            assert node._diagnostics_timer.timer_period_ns == period_ns
        node.destroy_node()
    finally:
        rclpy.try_shutdown()
