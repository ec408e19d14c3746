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
ROS time jumps: a /clock that loops, as ``ros2 bag play --loop`` gives a node on use_sim_time.

When the clock jumps back, a tyre wrench received "in the future" is dropped, input ages restart
from the jump, one INFO line says so and /diagnostics names the jump once; a jump forward beyond
tyre_wrench_timeout expires the wrench.
"""

import time

from diagnostic_msgs.msg import DiagnosticStatus
import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter
from rclpy.qos import QoSProfile
from rclpy.qos import ReliabilityPolicy
from rclpy.serialization import serialize_message
from ros_harness import NodeProcess
from ros_harness import RosClient
from rosgraph_msgs.msg import Clock
from std_msgs.msg import Float64
from steer_tyre_kinematics.kinematics import kingpin_moment
from steer_tyre_kinematics.node import SteerTyreNode
from steer_tyre_kinematics.parameters import DEFAULTS
from steer_tyre_kinematics.parameters import EXECUTOR_CHOICES
from steer_tyre_kinematics.parameters import geometry_from_parameters
from test_node import nanoseconds
from test_node_diagnostics import Reports

NAMESPACE = '/time_jump'
FRAME_ID = 'time_jump_body'
WRENCH_TIMEOUT = 5.0
INPUT_TIMEOUT = 0.5
GEOMETRY = geometry_from_parameters(DEFAULTS)
FORCE, TORQUE = (150.0, -220.0, 3500.0), (1.0, -2.0, 3.0)
STATIC_FORCE = (0.0, 0.0, DEFAULTS['vertical_load'])
NS = 10**9


class LoopingClock:
    """Publishes /clock over [start, end] s, then again from start: a bag played with --loop."""

    def __init__(self, client, start, end):
        self.client, self.start, self.end = client, start, end
        self.publisher = client.node.create_publisher(
            Clock, '/clock', QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE))
        self.now = start

    def move_to(self, seconds):
        """Move the clock to seconds (within the loop) and publish it."""
        assert self.start <= seconds <= self.end
        self.now = seconds
        self.publish()

    def loop(self):
        """Start over: back to the start of the loop."""
        self.move_to(self.start)

    def publish(self):
        message = Clock()
        message.clock.sec, message.clock.nanosec = divmod(round(self.now * NS), NS)
        self.publisher.publish(message)


def answer_at(client, clock, delta):
    """Publish delta until its answer is stamped clock.now, the node's clock; return it."""
    deadline = time.monotonic() + 10.0
    while time.monotonic() < deadline:
        clock.publish()
        client.spin_for(0.05)
        client.publish_angle(delta)
        (outputs,) = client.collect(1)
        if nanoseconds(outputs.wheel_pose.header.stamp) == round(clock.now * NS):
            return outputs
    raise AssertionError(f'the node clock did not reach {clock.now} s')


def report_at(reports, clock):
    """Return the first /diagnostics status stamped clock.now, publishing /clock meanwhile."""
    deadline = time.monotonic() + 10.0
    while time.monotonic() < deadline:
        status = reports.next_status(while_doing=clock.publish)
        if nanoseconds(reports.received[-1][1].header.stamp) == round(clock.now * NS):
            return status
    raise AssertionError(f'no /diagnostics report at {clock.now} s')


def moment_is(outputs, delta, force, torque=None):
    return abs(outputs.kingpin_moment.data - kingpin_moment(GEOMETRY, delta, force, torque)) \
        < 1e-9


def jump_lines(process):
    return [line for line in process.stderr().splitlines()
            if line.startswith('[INFO]') and 'jumped back' in line]


@pytest.mark.parametrize('executor', EXECUTOR_CHOICES)
def test_a_looping_clock_drops_the_future_wrench_restarts_ages_and_reports_once(executor):
    with NodeProcess(namespace=NAMESPACE, parameters={
            'use_sim_time': True, 'frame_id': FRAME_ID, 'diagnostics_period': 0.2,
            'executor': executor,
            'input_timeout': INPUT_TIMEOUT, 'tyre_wrench_timeout': WRENCH_TIMEOUT}) as process, \
            RosClient(NAMESPACE) as client:
        client.wait_for_node(process)
        reports = Reports(client, FRAME_ID)
        reports.wait_for_publisher()
        clock = LoopingClock(client, 100.0, 101.0)

        # A wrench arrives at 100.6 s and is in force.
        clock.move_to(100.6)
        answer_at(client, clock, 0.1)
        client.publish_wrench(FORCE, TORQUE)
        client.spin_for(0.2)
        assert moment_is(answer_at(client, clock, 0.2), 0.2, FORCE, TORQUE)
        clock.move_to(101.0)
        assert moment_is(answer_at(client, clock, 0.3), 0.3, FORCE, TORQUE)
        assert report_at(reports, clock).level == DiagnosticStatus.OK
        assert jump_lines(process) == []

        # The loop starts over: the clock jumps back 1 s, to before the wrench's arrival.
        clock.loop()
        status = report_at(reports, clock)
        assert ('the node clock jumped back 1.000 s since the last report (a replayed bag '
                'starting over?): input ages restart from the jump') in status.message
        assert status.level == DiagnosticStatus.WARN
        assert process.wait_for_output('jumped back')
        assert [line.split(': ', 1)[1] for line in jump_lines(process)] == [
            'the node clock jumped back 1 s, to 100 s: dropped the tyre wrench on tyre_wrench '
            'received after it; input ages restart from here']

        # No input since the jump: its age counts from the jump (the last input, at 101.0 s on
        # the clock before, is not "in the future"), and the jump is not reported again.
        clock.move_to(100.8)
        status = report_at(reports, clock)
        assert status.level == DiagnosticStatus.WARN
        assert 'no valid steering input for 0.8 s' in status.message
        assert 'jumped back' not in status.message
        # The wrench received at 100.6 s before the loop no longer applies.
        assert moment_is(answer_at(client, clock, 0.25), 0.25, STATIC_FORCE)

        # A wrench at 100.8 s applies; a jump forward beyond tyre_wrench_timeout expires it.
        client.publish_wrench(FORCE, TORQUE)
        client.spin_for(0.2)
        assert moment_is(answer_at(client, clock, 0.2), 0.2, FORCE, TORQUE)
        clock.end = clock.now + WRENCH_TIMEOUT + 1.0
        clock.move_to(clock.end)
        assert moment_is(answer_at(client, clock, 0.2), 0.2, STATIC_FORCE)
        assert len(jump_lines(process)) == 1
        assert sum('jumped back' in status.message for _, status in reports.statuses()) == 1

        assert process.stop() == 0
        assert 'Traceback' not in process.stderr()


def clock_sender(node):
    """Return (a node of its own, its /clock publisher, an executor of both) beside node."""
    sender = rclpy.create_node('clock_sender', use_global_arguments=False)
    publisher = sender.create_publisher(
        Clock, '/clock', QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE))
    executor = SingleThreadedExecutor()
    for each in (node, sender):
        executor.add_node(each)
    return sender, publisher, executor


@pytest.mark.parametrize('at_start_up', [True, False])
def test_a_clock_no_stamp_holds_is_ignored(at_start_up):
    # rclpy's /clock callback raises on a negative time, and stamps hold int32 seconds: such
    # a clock is ignored, whether use_sim_time was set at start-up or later.
    rclpy.init(args=['--ros-args', '-r', '__ns:=/clock_guard', '-p',
                     f'use_sim_time:={str(at_start_up).lower()}'])
    try:
        node = SteerTyreNode()
        if not at_start_up:
            node.set_parameters([Parameter('use_sim_time', value=True)])
        sender, publisher, executor = clock_sender(node)

        def clock_after(sec, nanosec, expected_ns):
            """Publish a /clock until the node's clock reads expected_ns (at most 1 s)."""
            message = Clock()
            message.clock.sec, message.clock.nanosec = sec, nanosec
            deadline = time.monotonic() + 1.0
            while time.monotonic() < deadline:
                publisher.publish(message)
                executor.spin_once(timeout_sec=0.05)
                if node.get_clock().now().nanoseconds == expected_ns and sec == 100:
                    break
            return node.get_clock().now().nanoseconds

        assert clock_after(100, 0, 100 * NS) == 100 * NS
        assert clock_after(-1, 0, None) == 100 * NS
        assert clock_after(2 ** 31 - 1, 4_294_967_295, None) == 100 * NS
        assert clock_after(2 ** 31 - 1, 0, None) == (2 ** 31 - 1) * NS
        executor.shutdown()
        sender.destroy_node()
        node.destroy_node()
    finally:
        rclpy.try_shutdown()


def test_use_sim_time_set_at_run_time_restarts_the_input_ages():
    # The last input's time was on system time; on sim time it would never age.
    rclpy.init(args=['--ros-args', '-r', '__ns:=/clock_change', '-p', 'input_timeout:=1.0',
                     '-p', 'diagnostics_period:=0.0'])
    try:
        node = SteerTyreNode()
        reports = []
        node._diagnostics_publisher.publish = reports.append
        node._on_steering_angle(serialize_message(Float64(data=0.1)))
        node._report_diagnostics()
        assert reports[-1].status[0].message == 'valid steering inputs arriving'
        node.set_parameters([Parameter('use_sim_time', value=True)])
        sender, publisher, executor = clock_sender(node)
        for seconds in (100, 105):
            message = Clock()
            message.clock.sec = seconds
            deadline = time.monotonic() + 10.0
            while node.get_clock().now().nanoseconds != seconds * NS:
                assert time.monotonic() < deadline
                publisher.publish(message)
                executor.spin_once(timeout_sec=0.05)
            node._report_diagnostics()
        (status,) = reports[-1].status
        assert status.level == DiagnosticStatus.WARN
        assert 'no valid steering input' in status.message
        executor.shutdown()
        sender.destroy_node()
        node.destroy_node()
    finally:
        rclpy.try_shutdown()
