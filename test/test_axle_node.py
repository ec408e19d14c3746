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

"""steer_axle_node in its own process: outputs against the core, inputs, wrenches, parameters."""

import math
from pathlib import Path

from ackermann_msgs.msg import AckermannDriveStamped
from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray
import numpy as np
import pytest
from rclpy.serialization import serialize_message
from ros_harness import AXLE
from ros_harness import NodeProcess
from ros_harness import RosClient
from ros_harness import run_node
from steer_tyre_kinematics.axle import SIDES
from steer_tyre_kinematics.axle import solve_axle
from steer_tyre_kinematics.axle import steering_wheel_angle_from_bicycle_angle
from steer_tyre_kinematics.axle_node import advertised_outputs
from steer_tyre_kinematics.diagnostics import UNREACHABLE_BICYCLE_ANGLE
from steer_tyre_kinematics.diagnostics import UNREACHABLE_STEERING_WHEEL_ANGLE
from steer_tyre_kinematics.interface import AXLE_NODE_NAME
from steer_tyre_kinematics.interface import AXLE_OUTPUTS
from steer_tyre_kinematics.interface import AXLE_QUANTITIES
from steer_tyre_kinematics.interface import axle_quantity_values
from steer_tyre_kinematics.interface import AXLE_TYRE_WRENCH_TOPICS
from steer_tyre_kinematics.interface import DIAGNOSTICS_TASK
from steer_tyre_kinematics.interface import DIAGNOSTICS_TOPIC
from steer_tyre_kinematics.interface import MARKERS_TOPIC
from steer_tyre_kinematics.interface import output_numbers
from steer_tyre_kinematics.markers import linkage_lines
from steer_tyre_kinematics.messages import MESSAGE_TYPES
from steer_tyre_kinematics.parameters import AXLE_DEFAULTS
from steer_tyre_kinematics.parameters import axle_from_parameters
from steer_tyre_kinematics.parameters import AXLE_PARAMETERS
from steer_tyre_kinematics.parameters import AXLE_SPECS
from steer_tyre_kinematics.parameters import AXLE_TABLE
from steer_tyre_kinematics.parameters import load_parameters_file
from steer_tyre_kinematics.parameters import ParameterError
from steer_tyre_kinematics.parameters import render_parameters_yaml
from test_markers import assert_markers_match
from test_node_markers import Listener
from visualization_msgs.msg import MarkerArray

NAMESPACE = '/axle'
JOINT = 'steering_wheel_joint'
# The node computes with the same float64 formulas (float path; here the array path).
TOLERANCE = 1e-12
# Relative: the two paths' sums of products (the kingpin moments, their sum the steering-wheel
# torque) differ by tens of ulp, and rack_force, that torque over a rack rate of some 0.008 m/rad,
# is thousands of N (one generated geometry of test_node_attack: 1.04e-14).
RELATIVE_TOLERANCE = 1e-13
EPS = np.finfo(float).eps
CONFIG = Path(__file__).resolve().parents[1] / 'config'
OUTPUT_ROWS = {output.topic: output for output in AXLE_OUTPUTS}
# warn_until's attempts, one every 0.5 s.
WARN_ATTEMPTS = 60


def static_wrenches(values):
    """Return each wheel's (force, torque) without a tyre wrench: its vertical_load."""
    return tuple(((0.0, 0.0, values[f'{side}.vertical_load']), None) for side in SIDES)


def moment_tolerances(axle, state, wrenches):
    """
    Return {topic: absolute tolerance} of the outputs that are moments of the wrenches.

    M_i = u . ((T_i - P_i) x F_i + tau_i) loses the digits of the terms that cancel: 64 eps
    (abs(F_i) (abs(T_i) + abs(P_i)) + abs(tau_i)), a few times the differences of the two paths
    over random geometries (a wheel of 3.3 m under 66 kN turns them into 3e-11 N m); the torque
    and the rack force carry them through the rates.
    """
    moments = []
    for side, wheel, (force, couple) in zip(axle.sides, state.wheels, wrenches):
        size = np.linalg.norm(force) * (np.linalg.norm(wheel.contact_point[0])
                                        + np.linalg.norm(side.ground_point))
        moments.append(64 * EPS * (size + (0.0 if couple is None else np.linalg.norm(couple))))
    torque = sum(moment * abs(float(rate[0]))
                 for moment, rate in zip(moments, state.steering_rates))
    tolerances = {'left/kingpin_moment': moments[0], 'right/kingpin_moment': moments[1],
                  'steering_wheel_torque': torque}
    if axle.linkage == 'rack':
        tolerances['rack_force'] = torque / abs(axle.rack_rate)
    return tolerances


def assert_axle_outputs_match(outputs, values, theta, wrenches=None):
    """Check every output message against the core at theta, computed here on an array."""
    axle = axle_from_parameters(values)
    wrenches = wrenches or static_wrenches(values)
    state = solve_axle(axle, np.array([theta]))
    expected = axle_quantity_values(axle, state, wrenches)
    tolerances = moment_tolerances(axle, state, wrenches)
    assert set(outputs) == {output.topic for output in advertised_outputs(values,
                                                                          values['linkage'])}
    headers = []
    for topic, message in outputs.items():
        output = OUTPUT_ROWS[topic]
        np.testing.assert_allclose(
            MESSAGE_TYPES[output.msgtype].read(message),
            output_numbers(output, expected, (1,), AXLE_QUANTITIES)[0], rtol=RELATIVE_TOLERANCE,
            atol=max(TOLERANCE, tolerances.get(topic, 0.0)), err_msg=topic)
        if hasattr(message, 'header'):
            headers.append(message.header)
    assert headers and all(header == headers[0] for header in headers)
    assert headers[0].frame_id == values['frame_id']


def ask(client, values, angle, stamp=None):
    """Publish angle on the input that values select; return the node's single answer."""
    client.publish_input(values, angle, stamp)
    (outputs,) = client.collect(1)
    return outputs


def input_theta(values, angle):
    """Return the steering-wheel angle of an input angle, as the core solves it."""
    if values['input'] == 'steering_wheel':
        return angle
    if values['input'] == 'ackermann' and not values['steering_joint']:
        angle = float(np.float32(angle))    # drive.steering_angle is a float32
    return steering_wheel_angle_from_bicycle_angle(axle_from_parameters(values), angle)


def reconfigure(process, client, changes):
    """Set parameters atomically (they must be accepted); return the node's values after."""
    result = client.set_parameters_atomically(changes)
    assert result.successful, result.reason
    values = client.get_parameters([spec.name for spec in AXLE_PARAMETERS])
    client.subscribe_outputs(values)
    client.wait_for_node(process)
    return values


def advertised_topics(client):
    """Return the relative topics the node publishes, as the graph shows them."""
    return {name.removeprefix(NAMESPACE + '/')
            for name, _ in client.node.get_publisher_names_and_types_by_node(
                AXLE_NODE_NAME, NAMESPACE)}


def wait_for_advertised(client, topics, absent):
    """Wait until the graph shows the node publishing every one of topics and none of absent."""
    return client.spin_until(lambda: topics <= advertised_topics(client)
                             and not absent & advertised_topics(client), 10.0)


@pytest.fixture(scope='module')
def axle_node():
    """Yield the axle node with its defaults in /axle, and a client there."""
    with NodeProcess(namespace=NAMESPACE, subject=AXLE) as process, \
            RosClient(NAMESPACE, subject=AXLE) as client:
        client.wait_for_node(process)
        assert client.wait_for_wrench_subscriptions()
        yield process, client
        client.set_parameters_atomically({name: value for name, value in AXLE_DEFAULTS.items()
                                          if not AXLE_SPECS[name].read_only})


def test_steering_wheel_angles_give_the_cores_outputs(axle_node):
    process, client = axle_node
    values = dict(AXLE_DEFAULTS)
    before = client.node.get_clock().now().nanoseconds
    low, high = axle_from_parameters(values).reach
    for theta in np.linspace(0.98 * low, 0.98 * high, 9).tolist() + [0.0, 0.123456789]:
        outputs = ask(client, values, theta)
        assert_axle_outputs_match(outputs, values, theta)
        stamp = outputs['left/wheel_pose'].header.stamp
        assert before <= stamp.sec * 10**9 + stamp.nanosec <= \
            client.node.get_clock().now().nanoseconds
    # The input is steering_wheel_angle: the node does not publish it; rack_force it does.
    topics = advertised_topics(client)
    assert 'steering_wheel_angle' not in topics and 'rack_force' in topics
    subscribed = {name for name, _ in client.node.get_subscriber_names_and_types_by_node(
        AXLE_NODE_NAME, NAMESPACE)}
    assert {f'{NAMESPACE}/steering_wheel_angle', f'{NAMESPACE}/left/tyre_wrench',
            f'{NAMESPACE}/right/tyre_wrench'} <= subscribed
    assert f'{NAMESPACE}/bicycle_angle_cmd' not in subscribed


@pytest.mark.parametrize(('linkage', 'input_'), [
    ('rack', 'bicycle'), ('ackermann', 'steering_wheel'), ('ackermann', 'bicycle')])
def test_each_linkage_and_input_give_the_cores_outputs(axle_node, linkage, input_):
    process, client = axle_node
    try:
        values = reconfigure(process, client, {'linkage': linkage, 'input': input_})
        assert wait_for_advertised(
            client, {'bicycle_angle'} | ({'steering_wheel_angle'} if input_ == 'bicycle'
                                         else set()),
            ({'rack_force'} if linkage == 'ackermann' else set())
            | ({'steering_wheel_angle'} if input_ == 'steering_wheel' else set()))
        axle = axle_from_parameters(values)
        low, high = axle.bicycle_angle_reach if input_ == 'bicycle' else axle.reach
        for angle in np.linspace(0.97 * low, 0.97 * high, 7).tolist() + [0.0123]:
            assert_axle_outputs_match(ask(client, values, angle), values,
                                      input_theta(values, angle))
        # Beyond the reach: ignored with a warning (throttled: sent until it comes, as an
        # earlier test may have had one), and the next input answered.
        word = 'bicycle angle' if input_ == 'bicycle' else 'steering-wheel angle'
        warn_until(process, lambda: client.publish_angle(high + 0.1, AXLE.angle_topic(values)),
                   f'ignoring {word} {high + 0.1} rad: beyond the reach')
        assert_axle_outputs_match(ask(client, values, 0.2), values, input_theta(values, 0.2))
    finally:
        reconfigure(process, client, {'linkage': 'rack', 'input': 'steering_wheel'})


def warn_until(process, send, text, attempts=WARN_ATTEMPTS):
    """
    Call send() until the node warns text (throttled: an earlier test may have had one).

    Every 0.5 s, WARN_ATTEMPTS times: a bound on the wait, generous beside the throttle's 2 s.
    """
    for _ in range(attempts):
        send()
        if process.wait_for_output(text, timeout=0.5):
            return
    pytest.fail(f'no warning {text!r}')


def test_ackermann_input_gives_the_outputs_of_the_equal_bicycle_angle(axle_node):
    process, client = axle_node
    # drive.steering_angle is a float32: the Float64 inputs are the same numbers.
    angles = [float(np.float32(angle)) for angle in (-0.45, -0.05, 0.0, 0.123456789, 0.5)]
    try:
        bicycle = reconfigure(process, client, {'input': 'bicycle'})
        expected = [ask(client, bicycle, angle) for angle in angles]
        values = reconfigure(process, client, {'input': 'ackermann'})
        # Not the input topic: steering_wheel_angle is published.
        assert wait_for_advertised(client, {'steering_wheel_angle', 'bicycle_angle'}, set())
        subscribed = {name for name, _ in client.node.get_subscriber_names_and_types_by_node(
            AXLE_NODE_NAME, NAMESPACE)}
        assert f'{NAMESPACE}/ackermann_cmd' in subscribed
        assert not {f'{NAMESPACE}/bicycle_angle_cmd',
                    f'{NAMESPACE}/steering_wheel_angle'} & subscribed
        for index, (angle, of_bicycle) in enumerate(zip(angles, expected)):
            stamp = Time(sec=1000 + index, nanosec=123456789)
            outputs = ask(client, values, angle, stamp)
            assert set(outputs) == set(of_bicycle)
            for topic, message in outputs.items():
                read = MESSAGE_TYPES[OUTPUT_ROWS[topic].msgtype].read
                np.testing.assert_array_equal(read(message), read(of_bicycle[topic]),
                                              err_msg=topic)
                if hasattr(message, 'header'):
                    # The header stamp is the outputs'.
                    assert message.header.stamp == stamp
                    assert message.header.frame_id == values['frame_id']
            assert_axle_outputs_match(outputs, values, input_theta(values, angle))
        # A zero stamp: the node clock. 0.3 is solved as the float32 it travels as.
        before = client.node.get_clock().now().nanoseconds
        outputs = ask(client, values, 0.3)
        stamp = outputs['left/wheel_pose'].header.stamp
        assert before <= stamp.sec * 10**9 + stamp.nanosec <= \
            client.node.get_clock().now().nanoseconds
        assert_axle_outputs_match(outputs, values, input_theta(values, 0.3))
        assert input_theta(values, 0.3) != input_theta(bicycle, 0.3)
        # Ignored with a warning naming the cause, and the next input answered.
        beyond = float(np.float32(axle_from_parameters(values).bicycle_angle_reach[1] + 0.1))
        for send, text in (
                (lambda: client.publish_ackermann(beyond),
                 f'ignoring bicycle angle {beyond} rad: beyond the reach'),
                (lambda: client.publish_ackermann(math.nan),
                 'ignoring non-finite steering angle nan on ackermann_cmd'),
                # Its header, without the drive.
                (lambda: client.ackermann_publisher.publish(
                    serialize_message(AckermannDriveStamped())[:20]),
                 'ignoring 20 bytes on ackermann_cmd that are no message of its type')):
            warn_until(process, send, text)
            assert_axle_outputs_match(ask(client, values, 0.2), values, input_theta(values, 0.2))
        assert 'ackermann_cmd (ackermann_msgs/msg/AckermannDriveStamped: drive.steering_angle, ' \
            'the bicycle angle psi_b' in process.stderr()
    finally:
        reconfigure(process, client, {'input': 'steering_wheel'})


def test_joint_state_input_with_its_stamp_and_frame(axle_node):
    process, client = axle_node
    try:
        values = reconfigure(process, client, {'steering_joint': JOINT,
                                               'frame_id': 'axle_frame'})
        client.publish_joint_state(['other', JOINT], [9.0, 1.5], Time(sec=42, nanosec=7))
        (outputs,) = client.collect(1)
        assert_axle_outputs_match(outputs, values, 1.5)
        assert outputs['right/contact_point'].header.stamp == Time(sec=42, nanosec=7)
        # With a joint, steering_wheel_angle is an output again.
        assert outputs['steering_wheel_angle'].data == 1.5
    finally:
        reconfigure(process, client, {'steering_joint': '', 'frame_id': 'front_axle'})


def test_each_wheels_tyre_wrench_until_it_expires(axle_node):
    process, client = axle_node
    values = dict(AXLE_DEFAULTS)
    wrenches = (((120.0, -40.0, 3500.0), (1.0, 2.0, 30.0)),
                ((-80.0, 25.0, 4400.0), (0.0, -1.0, -12.0)))
    try:
        # Never expiring while they and the answers travel, however slowly.
        values = reconfigure(process, client, {'tyre_wrench_timeout': 0.0})
        for topic, (force, torque) in zip(AXLE_TYRE_WRENCH_TOPICS, wrenches):
            client.publish_wrench(force, torque, topic=topic)
        # One in another frame is ignored (sent until its warning comes, throttled); the one
        # before stays in force.
        warn_until(process, lambda: client.publish_wrench(
            (0.0, 0.0, 1.0), frame_id='elsewhere', topic='left/tyre_wrench'),
            "ignoring a left/tyre_wrench in frame 'elsewhere'")
        assert_axle_outputs_match(ask(client, values, 0.8), values, 0.8, wrenches)
        values = reconfigure(process, client, {'tyre_wrench_timeout': 0.6})
        client.spin_for(0.7)    # on the node clock: older than the timeout
        assert_axle_outputs_match(ask(client, values, 0.8), values, 0.8)
    finally:
        reconfigure(process, client, {'tyre_wrench_timeout': AXLE_DEFAULTS['tyre_wrench_timeout']})


def test_parameter_changes_apply_all_or_none(axle_node):
    process, client = axle_node
    changes = {'track': 1.5, 'wheel_radius': 0.32, 'left.caster_angle': -0.1,
               'left.tie_rod_inner': [-0.15, 0.36, -0.04], 'right.vertical_load': 4500.0}
    try:
        values = reconfigure(process, client, changes)
        assert {name: values[name] for name in changes} == changes
        assert_axle_outputs_match(ask(client, values, 0.7), values, 0.7)

        # A tie rod of zero length: rejected, naming the parameter; nothing of it applies.
        for request in ({'left.tie_rod_outer': values['left.tie_rod_inner']},
                        {'track': 1.7, 'right.tie_rod_inner': values['right.tie_rod_outer']}):
            result = client.set_parameters_atomically(request)
            assert not result.successful and 'tie_rod' in result.reason, result.reason
            assert 'zero length' in result.reason
        # An element out of range, a wrong length, a wrong type: each names the parameter.
        for name, value in (('right.tie_rod_outer', [0.0, -9.0, 0.0]),
                            ('left.tie_rod_inner', [0.1, 0.2]), ('track', 'wide')):
            (result,) = client.set_parameters({name: value})
            assert not result.successful and name in result.reason, result.reason
        assert client.get_parameters(list(values)) == values
        assert_axle_outputs_match(ask(client, values, -0.9), values, -0.9)
    finally:
        reconfigure(process, client, {name: AXLE_DEFAULTS[name] for name in changes})


@pytest.mark.parametrize('input_', ['steering_wheel', 'bicycle'])
def test_mounted_wheels_give_the_cores_outputs(axle_node, input_):
    """Static camber and toe per wheel: at centre each wheel heads at its toe, psi_b is 0."""
    process, client = axle_node
    changes = {'left.static_camber': -0.02, 'left.static_toe': -0.004,
               'right.static_camber': 0.015, 'right.static_toe': 0.003}
    try:
        values = reconfigure(process, client, dict(changes, input=input_))
        for angle in (0.0, 0.3, -0.2):
            outputs = ask(client, values, angle)
            assert_axle_outputs_match(outputs, values, input_theta(values, angle))
        outputs = ask(client, values, 0.0)
        for side in SIDES:
            assert outputs[f'{side}/road_wheel_angle'].data == pytest.approx(
                changes[f'{side}.static_toe'], abs=1e-16)
            assert outputs[f'{side}/camber'].data == pytest.approx(
                changes[f'{side}.static_camber'], abs=1e-16)
        assert outputs['bicycle_angle'].data == 0.0
    finally:
        reconfigure(process, client, {name: AXLE_DEFAULTS[name]
                                      for name in (*changes, 'input')})


def test_markers_show_both_wheels_and_the_linkage(axle_node):
    process, client = axle_node
    values = dict(AXLE_DEFAULTS)
    listener = Listener(client, MarkerArray, MARKERS_TOPIC)
    try:
        listener.wait_for_publisher()
        ask(client, values, 1.1)
        array = listener.wait_for(lambda message: len(message.markers) == 11)
        assert array is not None
        axle = axle_from_parameters(values)
        state = solve_axle(axle, 1.1)
        for index, (side, wheel) in enumerate(zip(axle.sides, state.wheels)):
            wheel_array = MarkerArray(markers=array.markers[5 * index:5 * index + 5])
            assert_markers_match(wheel_array, side, wheel, values['wheel_width'],
                                 values['frame_id'], namespace=f'{AXLE_NODE_NAME}/{side.name}')
        linkage = array.markers[10]
        assert linkage.type == linkage.LINE_LIST and linkage.ns == f'{AXLE_NODE_NAME}/linkage'
        np.testing.assert_allclose([(p.x, p.y, p.z) for p in linkage.points],
                                   linkage_lines(axle, state), rtol=0, atol=TOLERANCE)
        # The tie rods keep their length: the markers are the solved linkage.
        points = np.array([(p.x, p.y, p.z) for p in linkage.points])
        for side, (inner, outer) in zip(axle.sides, (points[2:4], points[4:6])):
            assert np.linalg.norm(outer - inner) == pytest.approx(side.tie_rod_length, abs=1e-12)
    finally:
        listener.close()


def test_diagnostics_give_the_linkage_reach_and_counts(axle_node):
    process, client = axle_node
    values = dict(AXLE_DEFAULTS)
    listener = Listener(client, DiagnosticArray, DIAGNOSTICS_TOPIC, keep=lambda message: any(
        status.name == f'{AXLE_NODE_NAME}: {DIAGNOSTICS_TASK}' for status in message.status))
    try:
        listener.wait_for_publisher()
        client.publish_angle(99.0)
        ask(client, values, 0.3)
        report = listener.wait_for(lambda message: values_of(message)[
            f'inputs ignored: {UNREACHABLE_STEERING_WHEEL_ANGLE}'] != '0', timeout=5.0)
        assert report is not None
        status = values_of(report)
        axle = axle_from_parameters(values)
        assert status['linkage'] == 'rack' and status['input'] == 'steering_wheel'
        assert status['reach of the steering-wheel angle (rad)'] == repr(list(axle.reach))
        assert int(status[f'inputs ignored: {UNREACHABLE_BICYCLE_ANGLE}']) >= 0
        assert status['left tyre wrench in force'].startswith('no: vertical_load')
        assert int(status['inputs accepted']) >= 1
        assert report.status[0].hardware_id == values['frame_id']
    finally:
        listener.close()


def values_of(message):
    """Return the key/values of the first status of a DiagnosticArray."""
    return {value.key: value.value for value in message.status[0].values}


def test_config_axle_yaml_starts_the_node_with_the_tables_defaults():
    with NodeProcess(namespace='/axle_config', subject=AXLE,
                     ros_args=('--params-file', str(CONFIG / 'axle.yaml'))) as process, \
            RosClient('/axle_config', subject=AXLE) as client:
        client.wait_for_node(process)
        assert client.get_parameters(list(AXLE_DEFAULTS)) == AXLE_DEFAULTS
        descriptors = client.describe_parameters([spec.name for spec in AXLE_PARAMETERS])
        for spec in AXLE_PARAMETERS:
            assert descriptors[spec.name].description == spec.description
            assert descriptors[spec.name].additional_constraints == spec.allowed()
            assert descriptors[spec.name].read_only == spec.read_only
        assert_axle_outputs_match(ask(client, dict(AXLE_DEFAULTS), 0.5), AXLE_DEFAULTS, 0.5)
        assert process.stop() == 0
        assert 'Traceback' not in process.stderr()


# A rack ahead of the axle: with the other side's default tie rods, either side's would steer
# the wheels opposite ways; together they are an axle. The node declares its parameters one at
# a time, and checks the geometry of them all.
RACK_AHEAD = {'left.tie_rod_inner': [0.14, 0.38, -0.05], 'left.tie_rod_outer': [0.14, 0.68, -0.05],
              'right.tie_rod_inner': [0.14, -0.38, -0.05],
              'right.tie_rod_outer': [0.14, -0.68, -0.05]}


def test_a_params_file_is_checked_whole_at_start_up(tmp_path):
    params = tmp_path / 'rack_ahead.yaml'
    params.write_text(render_parameters_yaml(dict(AXLE_DEFAULTS, **RACK_AHEAD), 'rack ahead',
                                             AXLE_TABLE))
    values = load_parameters_file(params, table=AXLE_TABLE)
    for side in SIDES:
        with pytest.raises(ParameterError, match='opposite ways'):
            axle_from_parameters(dict(AXLE_DEFAULTS, **{
                name: value for name, value in RACK_AHEAD.items() if name.startswith(side)}))
    with NodeProcess(namespace='/rack_ahead', subject=AXLE,
                     ros_args=('--params-file', str(params))) as process, \
            RosClient('/rack_ahead', subject=AXLE) as client:
        client.wait_for_node(process)
        assert client.get_parameters(list(RACK_AHEAD)) == RACK_AHEAD
        assert_axle_outputs_match(ask(client, values, 0.5), values, 0.5)
        assert process.stop() == 0
    zero_rod = dict(AXLE_DEFAULTS, **{'left.tie_rod_inner': AXLE_DEFAULTS['left.tie_rod_outer']})
    params.write_text(render_parameters_yaml(zero_rod, 'no tie rod', AXLE_TABLE))
    completed = run_node(subject=AXLE, ros_args=('--params-file', str(params)))
    assert completed.returncode == 1
    assert completed.stderr.strip().splitlines() == [
        'steer_axle_node: invalid parameters: left.tie_rod_inner and left.tie_rod_outer must be '
        'apart: the tie rod has zero length']
