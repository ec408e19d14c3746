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

"""steer_tyre_node in its own process, through real rclpy publishers, subscriptions, services."""

import math
import signal
import subprocess

from builtin_interfaces.msg import Time
import numpy as np
import pytest
from rcl_interfaces.msg import ParameterType
from rclpy.qos import ReliabilityPolicy
from ros_harness import find_executable
from ros_harness import NodeProcess
from ros_harness import RosClient
from ros_harness import run_node
from ros_harness import WheelOutputs
from steer_tyre_kinematics import demo
from steer_tyre_kinematics.interface import JOINT_STATES_TOPIC
from steer_tyre_kinematics.interface import JOINT_STATES_TYPE
from steer_tyre_kinematics.interface import NODE_NAME
from steer_tyre_kinematics.interface import output_numbers
from steer_tyre_kinematics.interface import OUTPUT_TOPICS
from steer_tyre_kinematics.interface import OUTPUTS
from steer_tyre_kinematics.interface import quantity_values
from steer_tyre_kinematics.interface import STEERING_ANGLE_TOPIC
from steer_tyre_kinematics.interface import STEERING_ANGLE_TYPE
from steer_tyre_kinematics.kinematics import solve
from steer_tyre_kinematics.messages import MESSAGE_TYPES
from steer_tyre_kinematics.parameters import DEFAULTS
from steer_tyre_kinematics.parameters import EXECUTOR_CHOICES
from steer_tyre_kinematics.parameters import geometry_from_parameters
from steer_tyre_kinematics.parameters import GEOMETRY_PARAMETERS
from steer_tyre_kinematics.parameters import PARAMETERS
from steer_tyre_kinematics.parameters import SPECS
from steer_tyre_kinematics.sweep import COLUMNS as SWEEP_COLUMNS
from steer_tyre_kinematics.sweep import sweep_numbers

JOINT = 'front_left_steer'
NAMESPACE = '/front_left'
# The node computes with the same float64 formulas; only the transport could change a value.
TOLERANCE = 1e-12
STATIC_FORCE = (0.0, 0.0, DEFAULTS['vertical_load'])


@pytest.fixture(scope='module')
def default_node():
    """Yield the node with its defaults, input steering_angle, and a client in '/'."""
    with NodeProcess() as process, RosClient() as client:
        client.wait_for_node(process)
        yield process, client


@pytest.fixture(scope='module')
def joint_node():
    """Yield the node in /front_left, input joint_states, and a client in that namespace."""
    with NodeProcess(parameters={'steering_joint': JOINT, 'frame_id': 'front_left_body'},
                     namespace=NAMESPACE) as process, RosClient(NAMESPACE) as client:
        client.wait_for_node(process)
        yield process, client


@pytest.fixture(scope='module', params=EXECUTOR_CHOICES)
def tunable_node(request):
    """Yield a node whose parameters the tests change, in /tunable, on each executor."""
    with NodeProcess(namespace='/tunable', parameters={'executor': request.param}) as process, \
            RosClient('/tunable') as client:
        client.wait_for_node(process)
        assert client.get_parameters(['executor']) == {'executor': request.param}
        yield process, client


def ask_angle(client, delta):
    """Publish delta, rad, and return the node's single answer."""
    client.publish_angle(delta)
    (outputs,) = client.collect(1)
    return outputs


def assert_outputs_match(outputs, geometry, delta, frame_id, force=STATIC_FORCE, torque=None):
    """Check every output message against solve(geometry, delta), computed here."""
    values = quantity_values(geometry, solve(geometry, delta), force, torque)
    headers = []
    for output, message in zip(OUTPUTS, outputs, strict=True):
        np.testing.assert_allclose(MESSAGE_TYPES[output.msgtype].read(message),
                                   output_numbers(output, values), rtol=1e-14, atol=TOLERANCE,
                                   err_msg=output.topic)
        if hasattr(message, 'header'):
            headers.append(message.header)
    assert headers and all(header == headers[0] for header in headers)
    assert headers[0].frame_id == frame_id


def nanoseconds(stamp):
    return stamp.sec * 10**9 + stamp.nanosec


def test_outputs_match_solve_over_a_sweep(default_node):
    process, client = default_node
    geometry = geometry_from_parameters(DEFAULTS)
    before = client.node.get_clock().now().nanoseconds
    for delta in np.radians(np.arange(-40.0, 40.1, 5.0)).tolist() + [0.123456789, -0.7]:
        outputs = ask_angle(client, delta)
        assert_outputs_match(outputs, geometry, delta, DEFAULTS['frame_id'])
        # Float64 has no header: the stamp is the node's clock at the message, system time here.
        stamp = nanoseconds(outputs.wheel_pose.header.stamp)
        assert before <= stamp <= client.node.get_clock().now().nanoseconds
    assert client.pending() == dict.fromkeys(OUTPUT_TOPICS, 0)


def test_interface_topics_types_and_qos(default_node):
    _, client = default_node
    assert WheelOutputs._fields == tuple(OUTPUT_TOPICS)
    published = dict(client.node.get_publisher_names_and_types_by_node(NODE_NAME, '/'))
    subscribed = dict(client.node.get_subscriber_names_and_types_by_node(NODE_NAME, '/'))
    for topic, message_type in OUTPUT_TOPICS.items():
        assert published['/' + topic] == [message_type]
        (endpoint,) = client.node.get_publishers_info_by_topic('/' + topic)
        assert endpoint.qos_profile.reliability == ReliabilityPolicy.RELIABLE
    assert subscribed['/' + STEERING_ANGLE_TOPIC] == [STEERING_ANGLE_TYPE]
    assert '/' + JOINT_STATES_TOPIC not in subscribed


def test_parameter_descriptors_come_from_the_specs(default_node):
    _, client = default_node
    descriptors = client.describe_parameters([spec.name for spec in PARAMETERS])
    for spec in PARAMETERS:
        descriptor = descriptors[spec.name]
        assert descriptor.description == spec.description
        assert descriptor.read_only == spec.read_only
        assert descriptor.additional_constraints == spec.allowed()
        if spec.minimum is None:
            assert descriptor.type == ParameterType.PARAMETER_STRING
            assert not descriptor.floating_point_range
        else:
            assert descriptor.type == ParameterType.PARAMETER_DOUBLE
            (allowed,) = descriptor.floating_point_range
            assert (allowed.from_value, allowed.to_value) == (spec.minimum, spec.maximum)
    assert client.get_parameters(list(DEFAULTS)) == DEFAULTS


@pytest.mark.parametrize('angle', [math.nan, math.inf, -math.inf])
def test_non_finite_angle_is_ignored_with_a_warning(default_node, angle):
    process, client = default_node
    client.publish_angle(angle)
    outputs = ask_angle(client, 0.25)
    assert_outputs_match(outputs, geometry_from_parameters(DEFAULTS), 0.25,
                         DEFAULTS['frame_id'])
    assert client.pending() == dict.fromkeys(OUTPUT_TOPICS, 0)
    assert process.wait_for_output('ignoring non-finite steering angle')
    assert process.returncode is None


def test_warnings_are_throttled(default_node):
    process, client = default_node
    warning = 'ignoring non-finite steering angle'
    client.publish_angle(math.nan)
    ask_angle(client, 0.0)
    assert process.wait_for_output(warning)
    warnings_before = process.stderr().count(warning)
    for _ in range(5):
        client.publish_angle(math.nan)
    ask_angle(client, 0.0)
    assert process.stderr().count(warning) - warnings_before <= 1


def test_joint_state_input_carries_the_stamp(joint_node):
    _, client = joint_node
    geometry = geometry_from_parameters(DEFAULTS)
    for index, delta in enumerate((-0.5, 0.0, 0.31)):
        stamp = Time(sec=1000 + index, nanosec=123456789)
        client.publish_joint_state(['rear_axle', JOINT, 'front_right_steer'],
                                   [7.0, delta, -3.0], stamp=stamp)
        (outputs,) = client.collect(1)
        assert_outputs_match(outputs, geometry, delta, 'front_left_body')
        assert outputs.wheel_pose.header.stamp == stamp


def test_joint_state_zero_stamp_takes_the_node_clock(joint_node):
    _, client = joint_node
    before = client.node.get_clock().now().nanoseconds
    client.publish_joint_state([JOINT], [0.2])
    (outputs,) = client.collect(1)
    after = client.node.get_clock().now().nanoseconds
    assert before <= nanoseconds(outputs.contact_point.header.stamp) <= after


def test_namespaced_node_uses_topics_and_services_in_its_namespace(joint_node):
    _, client = joint_node
    published = dict(client.node.get_publisher_names_and_types_by_node(NODE_NAME, NAMESPACE))
    subscribed = dict(client.node.get_subscriber_names_and_types_by_node(NODE_NAME, NAMESPACE))
    assert {f'{NAMESPACE}/{topic}': [message_type]
            for topic, message_type in OUTPUT_TOPICS.items()}.items() <= published.items()
    assert subscribed[f'{NAMESPACE}/{JOINT_STATES_TOPIC}'] == [JOINT_STATES_TYPE]
    assert client.get_parameters(['steering_joint']) == {'steering_joint': JOINT}


@pytest.mark.parametrize('names, positions, warning', [
    (['rear_axle'], [0.1], f'without joint {JOINT!r}'),
    # One warning per cause per throttle period: either mismatch may show the other's numbers.
    ([JOINT, 'rear_axle'], [0.1], 'names but'),
    ([JOINT], [0.1, 0.2], 'names but'),
    ([JOINT], [math.nan], f'non-finite position nan of joint {JOINT!r}'),
])
def test_bad_joint_state_is_ignored_with_a_warning(joint_node, names, positions, warning):
    process, client = joint_node
    client.publish_joint_state(names, positions)
    client.publish_joint_state([JOINT], [-0.125])
    (outputs,) = client.collect(1)
    assert_outputs_match(outputs, geometry_from_parameters(DEFAULTS), -0.125, 'front_left_body')
    assert client.pending() == dict.fromkeys(OUTPUT_TOPICS, 0)
    assert process.wait_for_output(warning)
    assert process.returncode is None


def current_geometry_values(client):
    return client.get_parameters(GEOMETRY_PARAMETERS)


def test_accepted_changes_apply_from_the_next_message(tunable_node):
    _, client = tunable_node
    old_values = current_geometry_values(client)
    new_values = {'wheel_radius': old_values['wheel_radius'] + 0.05,
                  'caster_angle': old_values['caster_angle'] - 0.02}
    delta = 0.4
    old_outputs = ask_angle(client, delta)
    assert all(result.successful for result in client.set_parameters(
        dict(new_values, frame_id='tuned_body')))
    outputs = ask_angle(client, delta)
    assert_outputs_match(outputs, geometry_from_parameters(dict(old_values, **new_values)),
                         delta, 'tuned_body')
    assert outputs.contact_point.point.z != pytest.approx(old_outputs.contact_point.point.z)


def test_atomic_change_of_several_parameters(tunable_node):
    _, client = tunable_node
    old_values = current_geometry_values(client)
    new_values = {'lean_angle': -old_values['lean_angle'],
                  'kingpin_offset_y': -old_values['kingpin_offset_y'] + 0.01}
    assert client.set_parameters_atomically(new_values).successful
    frame_id = client.get_parameters(['frame_id'])['frame_id']
    outputs = ask_angle(client, -0.3)
    assert_outputs_match(outputs, geometry_from_parameters(dict(old_values, **new_values)),
                         -0.3, frame_id)


def test_static_camber_and_toe_mount_the_wheel_at_run_time(tunable_node):
    """At delta = 0 the mounted wheel's camber and road-wheel angle are its static ones."""
    _, client = tunable_node
    old_values = current_geometry_values(client)
    mounting = {'static_camber': -0.02, 'static_toe': 0.005}
    assert client.set_parameters_atomically(mounting).successful
    frame_id = client.get_parameters(['frame_id'])['frame_id']
    geometry = geometry_from_parameters(dict(old_values, **mounting))
    for delta in (0.0, 0.35):
        outputs = ask_angle(client, delta)
        assert_outputs_match(outputs, geometry, delta, frame_id)
    outputs = ask_angle(client, 0.0)
    values = dict(zip((output.topic for output in OUTPUTS), outputs))
    assert values['camber'].data == pytest.approx(-0.02, abs=1e-16)
    assert values['road_wheel_angle'].data == pytest.approx(0.005, abs=1e-16)
    assert values['jacking_height'].data == 0.0
    assert client.set_parameters_atomically({'static_camber': 0.0,
                                             'static_toe': 0.0}).successful


@pytest.mark.parametrize('name, value', [
    ('static_toe', 0.6),
    ('wheel_radius', -1.0),
    ('wheel_radius', 0.0),
    ('wheel_radius', math.nan),
    ('caster_angle', math.inf),
    ('lean_angle', 1.6),
    ('kingpin_offset_x', 'forward'),
    ('wheel_radius', 1),
    ('frame_id', 3.0),
])
def test_rejected_change_names_the_parameter_and_keeps_the_geometry(tunable_node, name, value):
    _, client = tunable_node
    values = client.get_parameters(list(DEFAULTS))
    (result,) = client.set_parameters({name: value})
    assert not result.successful
    assert name in result.reason
    spec = SPECS[name]
    if spec.minimum is not None:
        assert str(spec.minimum) in result.reason and str(spec.maximum) in result.reason
    # All or none: a valid change in the same atomic request is refused too.
    other = 'kingpin_offset_x' if name != 'kingpin_offset_x' else 'kingpin_offset_y'
    result = client.set_parameters_atomically({other: values[other] + 0.01, name: value})
    assert not result.successful and name in result.reason
    assert client.get_parameters(list(DEFAULTS)) == values
    outputs = ask_angle(client, 0.2)
    assert_outputs_match(outputs, geometry_from_parameters(values), 0.2, values['frame_id'])


@pytest.mark.parametrize('name', [spec.name for spec in PARAMETERS if spec.read_only])
def test_read_only_parameter_is_rejected(tunable_node, name):
    _, client = tunable_node
    before = client.get_parameters([name])
    (other,) = set(SPECS[name].choices) - set(before.values())
    (result,) = client.set_parameters({name: other})
    assert not result.successful
    assert name in result.reason
    assert client.get_parameters([name]) == before


def test_steering_joint_change_resubscribes(tunable_node):
    _, client = tunable_node
    values = client.get_parameters(list(DEFAULTS))
    geometry = geometry_from_parameters(values)
    assert all(result.successful for result in client.set_parameters({'steering_joint': JOINT}))
    assert client.spin_until(
        lambda: (client.angle_publisher.get_subscription_count() == 0
                 and client.joint_state_publisher.get_subscription_count() == 1), 10.0)
    client.wait_for_node()
    client.publish_joint_state([JOINT], [0.33], stamp=Time(sec=5))
    (outputs,) = client.collect(1)
    assert_outputs_match(outputs, geometry, 0.33, values['frame_id'])

    assert all(result.successful for result in client.set_parameters({'steering_joint': ''}))
    assert client.spin_until(
        lambda: (client.angle_publisher.get_subscription_count() == 1
                 and client.joint_state_publisher.get_subscription_count() == 0), 10.0)
    client.wait_for_node()
    assert_outputs_match(ask_angle(client, -0.33), geometry, -0.33, values['frame_id'])


@pytest.mark.parametrize('parameters, name', [
    ({'wheel_radius': -1.0}, 'wheel_radius'),
    ({'caster_angle': 2.0}, 'caster_angle'),
    ({'lean_angle': math.nan}, 'lean_angle'),
    ({'wheel_radius': 1}, 'wheel_radius'),
    ({'input_qos': 'fast'}, 'input_qos'),
    ({'executor': 'multi_threaded'}, 'executor'),
    ({'tf_child_frame': '/front_left_wheel'}, 'tf_child_frame'),
    ({'frame_id': 'hub', 'tf_child_frame': 'hub'}, 'tf_child_frame'),
    ({'use_sim_time': 5}, 'use_sim_time'),   # rclpy's own
])
def test_invalid_start_up_parameter_exits_with_one_line(parameters, name):
    completed = run_node(parameters)
    assert completed.returncode != 0
    assert len(completed.stderr.strip().splitlines()) == 1, completed.stderr
    assert name in completed.stderr
    assert 'Traceback' not in completed.stderr + completed.stdout


def test_invalid_params_file_exits_with_one_line(tmp_path):
    params_file = tmp_path / 'bad.yaml'
    params_file.write_text(
        '/**:\n  ros__parameters:\n    kingpin_offset_x: 0.01\n    kingpin_offset_y: ahead\n')
    completed = run_node(ros_args=('--params-file', str(params_file)))
    assert completed.returncode != 0
    assert completed.stderr.strip().splitlines() == [completed.stderr.strip()]
    assert 'kingpin_offset_y' in completed.stderr
    assert 'Traceback' not in completed.stderr + completed.stdout


def test_unreadable_params_file_exits_without_traceback(tmp_path):
    missing = tmp_path / 'missing.yaml'
    completed = run_node(ros_args=('--params-file', str(missing)))
    assert completed.returncode != 0
    # rcl logs its own [ERROR] line first; ours is the last one and names the file.
    assert str(missing) in completed.stderr.strip().splitlines()[-1]
    assert 'Traceback' not in completed.stderr + completed.stdout


@pytest.mark.parametrize('executor', EXECUTOR_CHOICES)
def test_best_effort_input_and_sigint_and_sigterm_exit_cleanly(executor):
    with NodeProcess(namespace='/sigint', parameters={'executor': executor}) as sigint_node, \
            NodeProcess(namespace='/sigterm',
                        parameters={'input_qos': 'best_effort', 'executor': executor}) \
            as sigterm_node, \
            RosClient('/sigint') as sigint_client, RosClient('/sigterm') as sigterm_client:
        sigint_client.wait_for_node(sigint_node)
        sigterm_client.wait_for_node(sigterm_node)
        (endpoint,) = sigterm_client.node.get_subscriptions_info_by_topic(
            f'/sigterm/{STEERING_ANGLE_TOPIC}')
        assert endpoint.qos_profile.reliability == ReliabilityPolicy.BEST_EFFORT
        assert_outputs_match(ask_angle(sigterm_client, 0.5), geometry_from_parameters(DEFAULTS),
                             0.5, DEFAULTS['frame_id'])
        assert sigint_node.stop(signal.SIGINT) == 0
        assert sigterm_node.stop(signal.SIGTERM) == 0
        for process in (sigint_node, sigterm_node):
            assert 'Traceback' not in process.stderr() + process.stdout()


def parse_demo_rows(stdout):
    """Return the table rows of the demo's output as lists of floats."""
    rows = []
    for line in stdout.splitlines():
        try:
            rows.append([float(field) for field in line.split()])
        except ValueError:
            continue
    return rows


def test_demo_prints_what_solve_gives():
    completed = subprocess.run(
        [find_executable('steer_tyre_demo'), '--from', '-30', '--to', '20', '--step', '12.5'],
        capture_output=True, text=True, timeout=60)
    assert completed.returncode == 0, completed.stderr
    assert completed.stderr == ''
    rows = parse_demo_rows(completed.stdout)
    degrees = [-30.0, -17.5, -5.0, 7.5, 20.0]
    assert [row[0] for row in rows] == degrees
    numbers = sweep_numbers(geometry_from_parameters(DEFAULTS), np.radians(degrees),
                            DEFAULTS['vertical_load'])
    shown = [index for index, column in enumerate(SWEEP_COLUMNS) if column.title]
    expected = numbers[:, shown] * [SWEEP_COLUMNS[index].scale for index in shown]
    # Printed with 3 decimals.
    np.testing.assert_allclose(rows, expected, rtol=0.0, atol=0.0005 + 1e-9)


def test_demo_gives_up_in_one_line_when_the_node_does_not_answer_in_time():
    completed = subprocess.run([find_executable('steer_tyre_demo'), '--timeout', '0.01'],
                               capture_output=True, text=True, timeout=60)
    assert completed.returncode == 1
    assert completed.stderr.strip().splitlines() == [
        'steer_tyre_demo: no answer from steer_tyre_node within 0.01 s']


@pytest.mark.parametrize('timeout', ['0', '-1', 'nan', 'inf'])
def test_demo_refuses_a_timeout_that_is_no_wait_before_starting_the_node(capsys, timeout):
    with pytest.raises(SystemExit) as exited:
        demo.parse_arguments(['--timeout', timeout])
    assert exited.value.code == 2
    error = capsys.readouterr().err.strip().splitlines()[-1]
    assert error == (f'steer_tyre_demo: error: --timeout must be a finite number of seconds > 0, '
                     f'got {float(timeout)!r} (see steer_tyre_demo --help)')
