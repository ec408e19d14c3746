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

"""The node's /diagnostics (levels, messages, counts, period) and its log lines."""

import math
import re
import statistics
import time

from diagnostic_msgs.msg import DiagnosticArray
from diagnostic_msgs.msg import DiagnosticStatus
import pytest
from rclpy.qos import QoSProfile
from rclpy.qos import ReliabilityPolicy
from rclpy.time import Time
from ros_harness import NodeProcess
from ros_harness import RosClient
from rosgraph_msgs.msg import Clock
from steer_tyre_kinematics import diagnostics
from steer_tyre_kinematics.interface import DIAGNOSTICS_TOPIC
from steer_tyre_kinematics.interface import DIAGNOSTICS_TYPE
from steer_tyre_kinematics.interface import NODE_NAME
from steer_tyre_kinematics.interface import OUTPUTS
from steer_tyre_kinematics.parameters import DEFAULTS
from steer_tyre_kinematics.parameters import EXECUTOR_CHOICES
from steer_tyre_kinematics.parameters import GEOMETRY_PARAMETERS
from steer_tyre_kinematics.parameters import SPECS
from test_node_markers import Listener

PERIOD = 0.25
INPUT_TIMEOUT = 0.6
JOINT = 'steer'
STATUS_NAME = f'{NODE_NAME}: steering input'


def values_of(status):
    return {value.key: value.value for value in status.values}


class Reports(Listener):
    """The /diagnostics statuses of one node (by hardware_id), with their arrival times."""

    def __init__(self, client, hardware_id):
        super().__init__(client, DiagnosticArray, DIAGNOSTICS_TOPIC, keep=lambda message: any(
            status.hardware_id == hardware_id for status in message.status))

    def statuses(self, start=0):
        return [(arrival, array.status[0]) for arrival, array in self.received[start:]]

    def next_status(self, timeout=5.0, while_doing=None):
        """Wait for the next report (calling while_doing() between spins); return its status."""
        start = len(self.received)
        deadline = time.monotonic() + timeout
        while len(self.received) == start and time.monotonic() < deadline:
            if while_doing is not None:
                while_doing()
            self.client.spin_for(0.02)
        assert len(self.received) > start, 'no /diagnostics report in time'
        return self.received[start][1].status[0]


def diagnostics_node(namespace, frame_id, **parameters):
    return NodeProcess(namespace=namespace, parameters=dict(
        {'frame_id': frame_id, 'diagnostics_period': PERIOD, 'input_timeout': INPUT_TIMEOUT},
        **parameters))


@pytest.fixture(scope='module', params=EXECUTOR_CHOICES)
def diagnosed_node(request):
    """Yield (process, client, reports, namespace) of a node on each executor."""
    namespace, frame_id = f'/diag_{request.param}', f'diag_body_{request.param}'
    with diagnostics_node(namespace, frame_id, executor=request.param) as process, \
            RosClient(namespace) as client:
        client.wait_for_node(process)
        reports = Reports(client, frame_id)
        reports.wait_for_publisher()
        yield process, client, reports, namespace


def test_status_follows_diagnostic_updater_conventions(diagnosed_node):
    _, client, reports, namespace = diagnosed_node
    published = dict(client.node.get_publisher_names_and_types_by_node(NODE_NAME, namespace))
    assert published[DIAGNOSTICS_TOPIC] == [DIAGNOSTICS_TYPE]
    (endpoint,) = [info for info in client.node.get_publishers_info_by_topic(DIAGNOSTICS_TOPIC)
                   if info.node_namespace == namespace]
    assert endpoint.qos_profile.reliability == ReliabilityPolicy.RELIABLE
    before = client.node.get_clock().now().nanoseconds
    status = reports.next_status()
    array = reports.received[-1][1]
    assert len(array.status) == 1
    stamp = array.header.stamp.sec * 10**9 + array.header.stamp.nanosec
    assert before - 10**9 <= stamp <= client.node.get_clock().now().nanoseconds
    assert status.name == STATUS_NAME
    assert status.hardware_id == f'diag_body_{namespace.removeprefix("/diag_")}'
    values = values_of(status)
    assert values['node'] == f'{namespace}/{NODE_NAME}'
    assert values['input topic'] == f'{namespace}/steering_angle'
    assert values['input type'] == 'std_msgs/msg/Float64'
    assert values['steering joint'] == ''
    for name in GEOMETRY_PARAMETERS:
        assert values[f'{name} ({SPECS[name].unit})'] == repr(DEFAULTS[name])
    assert values['input_timeout (s)'] == repr(INPUT_TIMEOUT)
    assert values['tyre wrench in force'] == f'no: vertical_load {DEFAULTS["vertical_load"]!r} N'
    for cause in diagnostics.IGNORE_CAUSES:
        assert int(values[f'inputs ignored: {cause}']) >= 0
    for cause in diagnostics.WRENCH_IGNORE_CAUSES:
        assert int(values[f'tyre wrenches ignored: {cause}']) >= 0
    for key in ('inputs accepted', 'input rate (Hz)', 'age of the last input (s)',
                'markers published'):
        assert key in values


def test_ok_while_valid_inputs_arrive_with_their_rate_and_count(diagnosed_node):
    """
    The rate of each report is its inputs counted since the report before over its period.

    Both as the reports say, on the node clock (header stamps, 'inputs accepted'): the test
    checks the arithmetic on the node's own counts, not how fast this machine sends.
    """
    _, client, reports, _ = diagnosed_node
    sent = []

    def send():
        client.publish_angle(0.1)
        sent.append(None)
    reports.next_status(while_doing=send)
    start = len(reports.received)
    first = reports.next_status(while_doing=send)
    sent.clear()
    for _ in range(4):
        reports.next_status(while_doing=send)
    arrays = [array for _, array in reports.received[start:]]
    checked = 0
    for before, now in zip(arrays, arrays[1:]):
        status, values = now.status[0], values_of(now.status[0])
        assert status.level == DiagnosticStatus.OK, status.message
        assert status.message == 'valid steering inputs arriving'
        assert float(values['age of the last input (s)']) < INPUT_TIMEOUT
        counted = int(values['inputs accepted']) - int(values_of(before.status[0])[
            'inputs accepted'])
        elapsed_s = (Time.from_msg(now.header.stamp) -
                     Time.from_msg(before.header.stamp)).nanoseconds / 1e9
        # /diagnostics keeps the latest report only: one this reader missed spans two periods.
        if elapsed_s < 1.5 * PERIOD:
            assert float(values['input rate (Hz)']) == pytest.approx(
                counted / elapsed_s, abs=0.051), (values, counted, elapsed_s)
            checked += 1
    assert checked >= 2
    accepted = int(values_of(arrays[-1].status[0])['inputs accepted'])
    # Every input sent after the first of these reports was counted, give or take in flight.
    assert accepted - int(values_of(first)['inputs accepted']) >= len(sent) - 3


def test_warn_after_input_timeout_without_input(diagnosed_node):
    _, client, reports, _ = diagnosed_node
    client.publish_angle(0.2)
    last_input = time.monotonic()
    status = reports.next_status()
    assert status.level == DiagnosticStatus.OK
    deadline = last_input + INPUT_TIMEOUT + 3.0
    while time.monotonic() < deadline:
        status = reports.next_status()
        if status.level == DiagnosticStatus.WARN:
            break
        assert float(values_of(status)['age of the last input (s)']) <= INPUT_TIMEOUT
    else:
        pytest.fail('no WARN after input_timeout without input')
    waited = time.monotonic() - last_input
    assert INPUT_TIMEOUT <= waited <= INPUT_TIMEOUT + PERIOD + 1.0, waited
    assert re.fullmatch(r'no valid steering input for \d+\.\d s \(input_timeout 0\.6 s\)',
                        status.message), status.message
    assert float(values_of(status)['age of the last input (s)']) > INPUT_TIMEOUT
    assert values_of(status)['input rate (Hz)'] == '0.0'
    client.publish_angle(0.2)
    status = reports.next_status()
    assert status.level == DiagnosticStatus.OK, status.message


def _ignored(status, cause):
    return int(values_of(status)[f'inputs ignored: {cause}'])


def test_warn_names_ignored_inputs_then_ok_again(diagnosed_node):
    _, client, reports, _ = diagnosed_node
    client.publish_angle(0.0)
    before = reports.next_status()
    for angle in (math.nan, math.inf, -math.inf):
        client.publish_angle(angle)
    client.publish_angle(0.3)
    # The three may straddle a report: the WARNs until they are all counted name each share.
    total = _ignored(before, diagnostics.NON_FINITE_ANGLE)
    previous = before
    deadline = time.monotonic() + 5.0
    while total < _ignored(before, diagnostics.NON_FINITE_ANGLE) + 3:
        assert time.monotonic() < deadline, 'the ignored inputs were not all counted'
        status = reports.next_status(while_doing=lambda: client.publish_angle(0.3))
        count = _ignored(status, diagnostics.NON_FINITE_ANGLE) - _ignored(
            previous, diagnostics.NON_FINITE_ANGLE)
        if count:
            assert status.level == DiagnosticStatus.WARN
            assert status.message == (f'{count} steering inputs ignored since the last report: '
                                      f'{count} {diagnostics.NON_FINITE_ANGLE}')
        total += count
        previous = status
    status = reports.next_status(while_doing=lambda: client.publish_angle(0.3))
    assert status.level == DiagnosticStatus.OK, status.message
    assert _ignored(status, diagnostics.NON_FINITE_ANGLE) == total


def test_wrenches_ignored_and_in_force(diagnosed_node):
    _, client, reports, _ = diagnosed_node
    assert client.wait_for_wrench_subscriptions()
    before = values_of(reports.next_status())
    client.wrench_publisher.publish(b'\x00\x01\x00\x00')   # a CDR header, no WrenchStamped
    client.publish_wrench((0.0, 0.0, 3000.0), frame_id='elsewhere')
    client.publish_wrench((math.nan, 0.0, 3000.0))
    warnings = []
    while len(warnings) < 2:
        status = reports.next_status(while_doing=lambda: client.publish_angle(0.1))
        assert status.level == DiagnosticStatus.WARN or warnings, status.message
        if status.level == DiagnosticStatus.OK:
            break
        warnings.append(status.message)
    assert any('tyre wrenches ignored since the last report' in message for message in warnings)
    values = values_of(reports.next_status(while_doing=lambda: client.publish_angle(0.1)))
    for cause in diagnostics.WRENCH_IGNORE_CAUSES:
        key = f'tyre wrenches ignored: {cause}'
        assert int(values[key]) == int(before[key]) + 1
    # tyre_wrench_timeout 0.5 s: keep it fresh while the report comes.
    status = reports.next_status(
        while_doing=lambda: client.publish_wrench((10.0, 20.0, 3000.0), (1.0, 2.0, 3.0)))
    assert values_of(status)['tyre wrench in force'] == (
        'yes: force (10.0, 20.0, 3000.0) N, couple (1.0, 2.0, 3.0) N m')


def report_intervals(reports, count):
    """Wait for count more reports; return the intervals of their stamps, s (node clock)."""
    start = len(reports.received)
    for _ in range(count):
        reports.next_status()
    stamps = [Time.from_msg(array.header.stamp).nanoseconds / 1e9
              for _, array in reports.received[start:]]
    return [b - a for a, b in zip(stamps, stamps[1:])]


def test_period_and_its_run_time_changes(diagnosed_node):
    """
    Reports come every diagnostics_period, as their stamps on the node clock show.

    The stamps, not the arrivals: how late this machine delivers them is none of the period's.
    """
    _, client, reports, _ = diagnosed_node
    reports.next_status()
    intervals = report_intervals(reports, 6)
    assert 0.7 * PERIOD <= statistics.median(intervals) <= 1.5 * PERIOD, intervals
    try:
        assert all(result.successful for result in client.set_parameters(
            {'diagnostics_period': 0.0}))
        client.spin_for(PERIOD)
        quiet_from = len(reports.received)
        client.spin_for(4 * PERIOD)
        assert len(reports.received) == quiet_from, 'reports with diagnostics_period 0'
        assert all(result.successful for result in client.set_parameters(
            {'diagnostics_period': 0.1}))
        reports.next_status()
        intervals = report_intervals(reports, 6)
        assert statistics.median(intervals) <= 0.15, intervals
    finally:
        client.set_parameters({'diagnostics_period': PERIOD})


def test_joint_causes_are_counted_apart():
    namespace, frame_id = '/diag_joint', 'diag_joint_body'
    with diagnostics_node(namespace, frame_id, steering_joint=JOINT) as process, \
            RosClient(namespace) as client:
        client.wait_for_node(process)
        reports = Reports(client, frame_id)
        reports.wait_for_publisher()
        before = values_of(reports.next_status())
        assert before['input topic'] == f'{namespace}/joint_states'
        assert before['steering joint'] == JOINT
        bad = {diagnostics.JOINT_ABSENT: (['other'], [0.1]),
               diagnostics.LENGTH_MISMATCH: ([JOINT, 'other'], [0.1]),
               diagnostics.NON_FINITE_POSITION: ([JOINT], [math.nan])}
        for times, (names, positions) in enumerate(bad.values(), start=1):
            for _ in range(times):
                client.publish_joint_state(names, positions)
        client.publish_joint_state([JOINT], [0.2])
        client.collect(1)
        values = values_of(reports.next_status())
        for times, cause in enumerate(bad, start=1):
            assert int(values[f'inputs ignored: {cause}']) - int(
                before[f'inputs ignored: {cause}']) == times, cause
        assert values[f'inputs ignored: {diagnostics.NON_FINITE_ANGLE}'] == '0'
        assert process.stop() == 0


def test_sim_time_without_clock_then_with_clock():
    namespace, frame_id = '/diag_sim', 'diag_sim_body'
    with diagnostics_node(namespace, frame_id, use_sim_time=True) as process, \
            RosClient(namespace) as client:
        client.wait_for_node(process)
        reports = Reports(client, frame_id)
        reports.wait_for_publisher()
        status = reports.next_status()
        assert status.level == DiagnosticStatus.WARN
        assert 'no /clock has arrived' in status.message
        assert reports.received[-1][1].header.stamp.sec == 0
        assert values_of(status)['input rate (Hz)'] == 'unknown'
        clock = client.node.create_publisher(
            Clock, '/clock', QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE))
        sim = [1000.0]

        def tick():
            # Simulated time at 10 times the wall clock, with valid inputs.
            sim[0] += 0.2
            message = Clock()
            message.clock.sec, message.clock.nanosec = int(sim[0]), int(sim[0] % 1 * 1e9)
            clock.publish(message)
            client.publish_angle(0.1)
        # Until a report finds the clock running: the node's /clock subscription has to match
        # the new publisher first, which took more than three reports in a loaded test run.
        for _ in range(10):
            status = reports.next_status(while_doing=tick)
            if reports.received[-1][1].header.stamp.sec >= 1000:
                break
        assert reports.received[-1][1].header.stamp.sec >= 1000
        # Its period began with the clock at 0: no rate over it. The next ones have one, and
        # are OK once they find the inputs fresh on the sim clock: under load a report can
        # find them stale ('no valid steering input for 1.1 s' once in a fresh-clone run, the
        # inputs behind while the ticks' clock went on).
        assert values_of(status)['input rate (Hz)'] == 'unknown'
        for _ in range(10):
            status = reports.next_status(while_doing=tick)
            if status.level == DiagnosticStatus.OK:
                break
        assert status.level == DiagnosticStatus.OK, status.message
        # About 50 inputs per simulated second: the rate is on the node clock, sim time here.
        assert float(values_of(status)['input rate (Hz)']) < 20.0
        assert process.returncode is None
        assert process.stop() == 0
        assert 'Traceback' not in process.stderr()


def info_lines(process):
    return [line for line in process.stderr().splitlines() if line.startswith('[INFO]')]


def test_log_lines_at_start_up_on_changes_and_on_resubscription():
    namespace = '/logs'
    with NodeProcess(namespace=namespace) as process, RosClient(namespace) as client:
        client.wait_for_node(process)
        (start_up,) = info_lines(process)
        for text in ('caster_angle -0.08726646259971647 rad (-5 deg)',
                     'lean_angle 0.22689280275926285 rad (13 deg)', 'kingpin_offset_x 0.03 m',
                     'kingpin_offset_y -0.02 m', 'wheel_radius 0.3 m',
                     f'input {namespace}/steering_angle (std_msgs/msg/Float64: steering angle',
                     "in frame 'wheel_body'", f'{namespace}/markers (at most 10.0 Hz',
                     '/diagnostics (every 1.0 s)'):
            assert text in start_up, text
        for output in OUTPUTS:
            assert f'{namespace}/{output.topic}' in start_up

        # No line per message.
        for delta in range(50):
            client.publish_angle(delta / 100)
        client.collect(50)
        assert len(info_lines(process)) == 1

        # One line per accepted change, naming only what changed: SetParametersAtomically is
        # one change, SetParameters one per parameter.
        assert client.set_parameters_atomically(
            {'wheel_radius': 0.35, 'caster_angle': -0.1,
             'lean_angle': DEFAULTS['lean_angle']}).successful
        assert process.wait_for_output('parameters changed')
        change = info_lines(process)[-1]
        assert change.endswith(
            'parameters changed: caster_angle -0.08726646259971647 rad (-5 deg) -> -0.1 rad '
            '(-5.72958 deg), wheel_radius 0.3 m -> 0.35 m'), change
        assert all(result.successful for result in client.set_parameters(
            {'kingpin_offset_x': 0.05, 'frame_id': 'logs_body'}))
        assert client.spin_until(lambda: len(info_lines(process)) == 4, 5.0)
        assert info_lines(process)[2].endswith('parameters changed: kingpin_offset_x 0.03 m -> '
                                               '0.05 m')
        assert info_lines(process)[3].endswith(
            "parameters changed: frame_id 'wheel_body' -> 'logs_body'")
        # The same values again, or a rejected change: no line.
        client.set_parameters({'wheel_radius': 0.35})
        client.set_parameters({'wheel_radius': -1.0})
        client.get_parameters(['wheel_radius'])
        assert len(info_lines(process)) == 4

        assert all(result.successful for result in client.set_parameters(
            {'steering_joint': JOINT}))
        assert process.wait_for_output('re-subscribed')
        lines = info_lines(process)
        assert len(lines) == 6
        assert lines[4].endswith(
            f're-subscribed: input {namespace}/joint_states (sensor_msgs/msg/JointState, the '
            f"position of joint '{JOINT}': steering angle delta about the kingpin, rad), was "
            f'{namespace}/steering_angle'), lines[4]
        assert lines[5].endswith(f"parameters changed: steering_joint '' -> '{JOINT}'"), lines[5]
        assert process.stop() == 0
