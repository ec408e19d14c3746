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
The nodes under attack, through real processes and DDS: the wheel node and the axle node.

Malformed wire data on every input, generated parameter requests, generated params files, a
flood, and signals under load; each against both nodes (ros_harness.WHEEL, AXLE).

Every generator is seeded, so the counts below are those of every run; doc/reliability.md
quotes them (test_readme checks it).
"""

import math
import os
import random
import signal
import struct
import subprocess
import sys
import time

from ackermann_msgs.msg import AckermannDrive
from ackermann_msgs.msg import AckermannDriveStamped
import numpy as np
import pytest
from rcl_interfaces.msg import Parameter as ParameterMessage
from rcl_interfaces.msg import ParameterType
from rcl_interfaces.msg import ParameterValue
from rcl_interfaces.srv import SetParameters
from rcl_interfaces.srv import SetParametersAtomically
import rclpy
from rclpy.qos import QoSProfile
from rclpy.qos import ReliabilityPolicy
from rclpy.serialization import serialize_message
from rclpy.signals import SignalHandlerOptions
from ros_harness import AXLE
from ros_harness import NodeProcess
from ros_harness import REPLY_TIMEOUT_S
from ros_harness import RosClient
from ros_harness import run_node
from ros_harness import WHEEL
from rosbags.typesys import get_typestore
from rosbags.typesys import Stores
from std_msgs.msg import Float64
from steer_tyre_kinematics.axle import solve_axle
from steer_tyre_kinematics.interface import AXLE_QUANTITIES
from steer_tyre_kinematics.interface import axle_quantity_values
from steer_tyre_kinematics.interface import INPUT_QOS_DEPTH
from steer_tyre_kinematics.interface import output_numbers
from steer_tyre_kinematics.interface import OUTPUT_QOS_DEPTH
from steer_tyre_kinematics.interface import QUANTITIES
from steer_tyre_kinematics.interface import quantity_values
from steer_tyre_kinematics.kinematics import solve
from steer_tyre_kinematics.kinematics import steering_angle_from_road_wheel_angle
from steer_tyre_kinematics.messages import message_class
from steer_tyre_kinematics.messages import MESSAGE_TYPES
from steer_tyre_kinematics.parameters import EXECUTOR_CHOICES
from steer_tyre_kinematics.parameters import geometry_from_parameters
from steer_tyre_kinematics.parameters import ParameterError
from steer_tyre_kinematics.parameters import SPECS
from steer_tyre_kinematics.publishing import spin
from steer_tyre_kinematics.publishing import StopRequest
from steer_tyre_kinematics.tf_frames import frames_problem
from test_axle_node import assert_axle_outputs_match
from test_axle_node import input_theta
from test_axle_node import static_wrenches
from test_node import assert_outputs_match
import yaml

NAMESPACE = '/attack'
SUBJECTS = (WHEEL, AXLE)
JOINT = 'front_left_steer'
TYPESTORE = get_typestore(Stores.ROS2_JAZZY)
HERE = os.path.dirname(os.path.abspath(__file__))

# Generated cases per kind (seeded); doc/reliability.md quotes these numbers.
WIRE_CASES_PER_TOPIC = 120
PARAMETER_REQUESTS = 150
PARAMS_FILE_CASES = 24
FLOOD_S = 10.0
# The axle node shares the wheel node's input, parameter and signal handling (publishing.py):
# it gets every kind of case, fewer of the slow ones, and floods and signals on the default
# executor only.
AXLE_PARAMS_FILE_CASES = 10
AXLE_FLOOD_S = 5.0
# s: a bound on the wait for the answer after a flood (flood_once), generous for 2 shared cores.
FLOOD_ANSWER_TIMEOUT_S = 120.0
# Inputs published back to back by the burst test: four times the input history of 100 that lost
# most of them; and by the recorded burst test, as many as the input history holds.
BURST_INPUTS = 400
RECORDED_BURST_INPUTS = INPUT_QOS_DEPTH
# s: a bound on the wait for a burst's answers, generous for 2 shared cores (1,000 inputs to the
# axle node with all outputs read took 3.6 s here).
BURST_TIMEOUT_S = 120.0
# Probes, one every 0.25 s, until the node's writers have matched the burst's readers.
BURST_PROBES = 80
# The TF child frames: the wheel node's, the axle node's two.
CHILD_FRAME_PARAMETERS = ('tf_child_frame', 'left.tf_child_frame', 'right.tf_child_frame')
# The URDF steering joints: the wheel node's, the axle node's two (geometry_source.py).
URDF_JOINT_PARAMETERS = ('urdf_steering_joint', 'left.urdf_steering_joint',
                         'right.urdf_steering_joint')
# MB: how far the node's resident memory may stay above its level before the floods, after each.
# On the EventsExecutor it rises by the high-water mark of its queue of events, which outgrows
# the DDS input history (interface.INPUT_QOS_DEPTH) while the node lags (about 30 to 50 MB
# after a flood here: some 400,000 events of about 100 bytes; freed and reused, not returned to
# the system), and stays under the same bound however many floods follow; on the
# SingleThreadedExecutor it stays flat.
FLOOD_MEMORY_BOUND_MB = {'events': 96.0, 'single_threaded': 8.0}


def rosbags_cdr(msgtype, **fields):
    """Return a message's CDR bytes as rosbags serialises it (no junk padding)."""
    return bytes(TYPESTORE.serialize_cdr(TYPESTORE.types[msgtype](**fields), msgtype))


def header(frame_id=''):
    types = TYPESTORE.types
    return types['std_msgs/msg/Header'](
        stamp=types['builtin_interfaces/msg/Time'](sec=0, nanosec=0), frame_id=frame_id)


def valid_messages(subject):
    """Return {input topic of subject: (its publisher in a RosClient, a valid CDR message)}."""
    types = TYPESTORE.types
    vector = types['geometry_msgs/msg/Vector3']
    wrench = rosbags_cdr('geometry_msgs/msg/WrenchStamped', header=header(),
                         wrench=types['geometry_msgs/msg/Wrench'](
                             force=vector(1.0, 2.0, 3000.0), torque=vector(0.0, 0.0, 5.0)))
    return {
        **{topic: (lambda client, topic=topic: client.angle_publishers[topic],
                   rosbags_cdr('std_msgs/msg/Float64', data=0.3))
           for topic in subject.angle_topics},
        'joint_states': (lambda client: client.joint_state_publisher, rosbags_cdr(
            'sensor_msgs/msg/JointState', header=header(), name=['rear', JOINT],
            position=np.array([1.0, 0.3]), velocity=np.array([0.0, 0.0]),
            effort=np.array([0.0, 0.0]))),
        **{topic: (lambda client, topic=topic: client.wrench_publishers[topic], wrench)
           for topic in subject.wrench_topics},
        **({subject.ackermann_topic: (lambda client: client.ackermann_publisher, serialize_message(
            AckermannDriveStamped(drive=AckermannDrive(steering_angle=0.3, speed=2.0))))}
           if subject.ackermann_topic else {}),
    }


# The parameters that make each node read an input topic, beside its defaults.
INPUT_PARAMETERS = {'joint_states': {'steering_joint': JOINT}, 'bicycle_angle_cmd': {
    'input': 'bicycle'}, 'ackermann_cmd': {'input': 'ackermann'}}
WIRE_INPUTS = [(subject, topic) for subject in SUBJECTS for topic in valid_messages(subject)]


def wire_cases(valid, rng):
    """
    Yield (kind, bytes): WIRE_CASES_PER_TOPIC corruptions of one valid CDR message.

    Kinds: truncated (at random lengths), random tail after a valid encapsulation header,
    byte flips of the valid message, huge sequence or string lengths (every aligned uint32
    replaced by a value far beyond the message), valid with trailing garbage.
    """
    kinds = ('truncated', 'random tail', 'byte flips', 'huge length', 'trailing garbage')
    for index in range(WIRE_CASES_PER_TOPIC):
        kind = kinds[index % len(kinds)]
        data = bytearray(valid)
        if kind == 'truncated':
            data = data[:rng.randrange(1, len(valid))]
        elif kind == 'random tail':
            data = data[:4] + bytes(rng.randrange(256) for _ in range(rng.randrange(0, 64)))
        elif kind == 'byte flips':
            for _ in range(rng.randrange(1, 4)):
                data[rng.randrange(4, len(data))] ^= 1 << rng.randrange(8)
        elif kind == 'huge length':
            offset = 4 + 4 * rng.randrange(0, (len(data) - 4) // 4)
            data[offset:offset + 4] = struct.pack('<I', rng.choice(
                (0x7FFFFFFF, 0xFFFFFFFF, 0x10000000, len(data) + 1)))
        else:
            data += bytes(rng.randrange(256) for _ in range(rng.randrange(1, 2000)))
        yield kind, bytes(data)


def drain(client, quiet_s=0.3, timeout=10.0):
    """Spin until no output arrives for quiet_s, then drop everything received."""
    deadline = time.monotonic() + timeout
    last = sum(client.pending().values())
    quiet_since = time.monotonic()
    while time.monotonic() < deadline and time.monotonic() - quiet_since < quiet_s:
        client.spin_for(0.05)
        now = sum(client.pending().values())
        if now != last:
            last, quiet_since = now, time.monotonic()
    client.clear()


def assert_answers(process, client, values, timeout=REPLY_TIMEOUT_S):
    """
    Ask the node (on the input its values select) and check the answer against the core.

    The answer is the newest message of every output (RosClient.latest): under a flood DDS
    loses outputs and resends them only when the node publishes again, so they can arrive
    after the drain, ahead of the answer. Until timeout, s, a mismatch is taken for such an
    output and the check repeated as more arrive; then it fails.
    """
    if client.subject is AXLE:
        if client.subscribe_outputs(values):
            client.wait_for_node(process)
        axle = AXLE.table.build(values)
        reach = axle.reach if values['input'] == 'steering_wheel' else axle.bicycle_angle_reach
        angle = min(0.21, 0.5 * reach[1])
        theta = input_theta(values, angle)

        def check(outputs):
            assert_axle_outputs_match(outputs, values, theta)
    else:
        geometry = geometry_from_parameters(values)
        angle = 0.21
        delta = (steering_angle_from_road_wheel_angle(geometry, angle)
                 if values['input_angle'] == 'road_wheel' else angle)

        def check(outputs):
            assert_outputs_match(outputs, geometry, delta, values['frame_id'],
                                 force=(0.0, 0.0, values['vertical_load']))

    def answered():
        if min(client.pending().values()) == 0:
            return False
        try:
            check(client.latest())
        except AssertionError:
            return False
        return True

    client.publish_input(values, angle)
    if not client.spin_until(answered, timeout):
        if min(client.pending().values()) == 0:
            raise TimeoutError(f'no answer on every output within {timeout} s: '
                               f'{client.pending()}')
        check(client.latest())  # fails with the mismatch
    client.clear()
    assert process.returncode is None


def attack(subject):
    """Yield the subject's node and a client in its namespace, /attack or /attack_axle."""
    namespace = NAMESPACE if subject is WHEEL else f'{NAMESPACE}_axle'
    with NodeProcess(namespace=namespace, subject=subject) as process, \
            RosClient(namespace, subject=subject) as client:
        client.wait_for_node(process)
        assert client.wait_for_wrench_subscriptions()
        yield process, client


@pytest.fixture(scope='module')
def attacked_wheel():
    yield from attack(WHEEL)


@pytest.fixture(scope='module')
def attacked_axle():
    yield from attack(AXLE)


@pytest.fixture
def attacked_node(request, subject):
    """Return (process, client) of the subject's node, one per module and subject."""
    return request.getfixturevalue('attacked_wheel' if subject is WHEEL else 'attacked_axle')


def subject_id(value):
    """Return a test id: a subject's program name, other values as pytest gives them."""
    return getattr(value, 'program', None)


@pytest.mark.parametrize(('subject', 'topic'), WIRE_INPUTS, ids=subject_id)
def test_malformed_wire_data_on_every_input(attacked_node, topic, capsys):
    process, client = attacked_node
    subject = client.subject
    publisher_of, valid = valid_messages(subject)[topic]
    publisher = publisher_of(client)
    selecting = INPUT_PARAMETERS.get(topic, {})
    values = dict(subject.table.defaults, **selecting)
    if selecting:
        assert client.set_parameters_atomically(selecting).successful
        client.subscribe_outputs(values)
        client.wait_for_node(process)
    try:
        rng = random.Random(f'wire {topic}')
        sent = refused = 0
        for _, data in wire_cases(valid, rng):
            try:
                publisher.publish(data)
                sent += 1
            except Exception:  # noqa: B902 rmw refuses some bytes before they are sent
                refused += 1
            client.spin_for(0.002)
        assert sent + refused == WIRE_CASES_PER_TOPIC and sent >= WIRE_CASES_PER_TOPIC // 2
        with capsys.disabled():
            print(f'\nwire ({subject.program}, {topic}): {sent} malformed messages sent, '
                  f'{refused} refused by rmw')
        client.spin_for(SPECS['tyre_wrench_timeout'].default + 0.3)  # fuzzed wrenches expire
        drain(client)
        assert process.returncode is None
        assert_answers(process, client, values)
    finally:
        client.set_parameters_atomically({name: subject.table.defaults[name]
                                          for name in selecting})
        client.subscribe_outputs(subject.table.defaults)
        client.wait_for_node(process)
    assert 'Traceback' not in process.stderr()


def random_value(rng, spec):
    """Return a parameter value of a random type, often of the right one and in range."""
    if spec is not None and spec.length:
        return random_array(rng, spec)
    choice = rng.randrange(10)
    if choice < 3 and spec is not None:
        if spec.minimum is not None:
            return rng.uniform(spec.minimum, spec.maximum)
        return rng.choice(spec.choices) if spec.choices else rng.choice(['', 'a_frame', JOINT])
    if choice == 3 and spec is not None and spec.minimum is not None:
        return rng.choice([spec.minimum - 1e-9, spec.maximum + 1.0, -1e300, 1e300])
    return rng.choice([math.nan, math.inf, -math.inf, True, False, 0, -7, 3, 'forward', '',
                       'kingpin', [1.0, 2.0], [1, 2], ['a'], [True], b'\x00', None])


def random_array(rng, spec):
    """Return a value for a double-array parameter: often of its length and in range."""
    choice = rng.randrange(10)
    if choice < 5:
        return [rng.uniform(spec.minimum, spec.maximum) if rng.random() < 0.3
                else spec.default[index] + rng.gauss(0.0, 0.05) for index in range(spec.length)]
    if choice == 5:
        return [spec.maximum + 1.0] + list(spec.default[1:])
    return rng.choice([[1.0, 2.0], [1, 2, 3], [0.1] * (spec.length + 1), ['a'], [True],
                       math.nan, 0.5, 'forward', None])


def parameter_message(name, value):
    """Return an rcl_interfaces Parameter of any value, NOT_SET for None."""
    message = ParameterMessage(name=name, value=ParameterValue())
    kinds = ((bool, 'bool_value', ParameterType.PARAMETER_BOOL),
             (int, 'integer_value', ParameterType.PARAMETER_INTEGER),
             (float, 'double_value', ParameterType.PARAMETER_DOUBLE),
             (str, 'string_value', ParameterType.PARAMETER_STRING),
             (bytes, 'byte_array_value', ParameterType.PARAMETER_BYTE_ARRAY))
    for kind, field, type_ in kinds:
        if isinstance(value, kind):
            setattr(message.value, field, list(value) if kind is bytes else value)
            message.value.type = type_
            return message
    if isinstance(value, list):
        field, type_ = {bool: ('bool_array_value', ParameterType.PARAMETER_BOOL_ARRAY),
                        int: ('integer_array_value', ParameterType.PARAMETER_INTEGER_ARRAY),
                        float: ('double_array_value', ParameterType.PARAMETER_DOUBLE_ARRAY),
                        str: ('string_array_value', ParameterType.PARAMETER_STRING_ARRAY)}[
            type(value[0])]
        setattr(message.value, field, value)
        message.value.type = type_
    return message


def accepted(table, model, request):
    """
    Return whether the node must accept request (name: value) at once, over model's values.

    The parameter table's rule: every name is the table's and not read-only, every value of the
    type of its default and allowed by its spec, and the geometry of them all builds; and tf2's
    for frame_id and each non-empty child frame (tf_child_frame, left. and right.). With the
    URDF's steering joints named (the axle: both or neither), the geometry is the URDF's: a
    generated robot_description is never one, and an empty one waits for the topic (nothing
    published there here), the geometry then unbuilt.
    """
    for name, value in request.items():
        spec = table.specs.get(name)
        if spec is None or spec.read_only or value is None or isinstance(value, (bool, bytes)):
            return False
        if isinstance(value, list) != bool(spec.length) or spec.reason_to_reject(value):
            return False
    values = dict(model, **request)
    joints = [values[name] for name in URDF_JOINT_PARAMETERS if name in values]
    if any(joints):
        return all(joints) and not values['robot_description'] and frames_accepted(values)
    try:
        table.build(values)
    except ParameterError:
        return False
    return frames_accepted(values)


def frames_accepted(values):
    """Return whether tf2 takes the TF frames of these parameter values (none: tf2 has none)."""
    children = [(name, values[name]) for name in CHILD_FRAME_PARAMETERS if values.get(name)]
    if any(frames_problem(values['frame_id'], child, name) for name, child in children):
        return False
    # A TF frame has one parent: no wheel's child or contact frame is another wheel's.
    frames = [frame for _, child in children for frame in (child, child + '_contact')]
    return len(set(frames)) == len(frames)


@pytest.mark.parametrize('subject', SUBJECTS, ids=subject_id)
def test_generated_parameter_requests_never_crash_and_reject_whole(attacked_node):
    process, client = attacked_node
    table = client.subject.table
    rng = random.Random('parameters')
    names = [spec.name for spec in table.parameters] + ['use_sim_time_', 'unknown',
                                                        'wheel.radius']
    if client.subject is AXLE:
        names += ['left', 'left.wheel_radius', 'right.tie_rod_inner.x']
    model = dict(table.defaults)
    try:
        for index in range(PARAMETER_REQUESTS):
            request = {}
            for name in rng.sample(names, rng.randrange(1, 5)):
                request[name] = random_value(rng, table.specs.get(name))
            messages = [parameter_message(name, value) for name, value in request.items()]
            if index % 2:
                result = client._call(client._set_parameters_atomically,
                                      SetParametersAtomically.Request(parameters=messages),
                                      5.0).result
                assert result.successful == accepted(table, model, request), (
                    request, result.reason)
                if result.successful:
                    model.update(request)
                else:
                    assert result.reason
            else:
                results = client._call(client._set_parameters,
                                       SetParameters.Request(parameters=messages), 5.0).results
                for (name, value), result in zip(request.items(), results, strict=True):
                    assert result.successful == accepted(table, model, {name: value}), (
                        name, value, result.reason)
                    if result.successful:
                        model[name] = value
            assert client.get_parameters(list(table.defaults)) == model
            waiting = all(model.get(name, '') for name in URDF_JOINT_PARAMETERS
                          if name in table.specs)
            if index % 10 == 9 and not waiting:     # no geometry until a robot_description
                client.subscribe_outputs(model)
                client.wait_for_node(process)
                assert_answers(process, client, model)
    finally:
        client.set_parameters_atomically({name: value for name, value in table.defaults.items()
                                          if not table.specs[name].read_only})
        client.subscribe_outputs(table.defaults)
        client.wait_for_node(process)
    assert process.returncode is None
    assert 'Traceback' not in process.stderr()


def nested(name, value):
    """Return {name: value} as a params file writes it: left.caster_angle under left:."""
    *groups, last = name.split('.')
    entry = {last: value}
    for group in reversed(groups):
        entry = {group: entry}
    return entry


def params_file_cases(rng, table, cases=PARAMS_FILE_CASES):
    """Yield (kind, file text or None for a missing file, whether the node must start)."""
    doubles = [spec for spec in table.parameters if spec.minimum is not None]
    strings = [spec for spec in table.parameters if spec.minimum is None]
    # (A mapping is no wrong value: ROS reads name: {a: 1.0} as another parameter, name.a.)
    wrong_values = ['abc', 1, True, [1.0, 2.0], [], '']
    for index in range(cases):
        kind = ('wrong type', 'invalid YAML', 'missing', 'unknown node', 'out of range')[
            index % 5]
        if kind == 'wrong type':
            spec = rng.choice(doubles + strings)
            value = rng.choice(wrong_values if spec.minimum is not None else [1.5, 2, True])
            yield kind, yaml.safe_dump({'/**': {'ros__parameters': nested(spec.name, value)}}), \
                False
        elif kind == 'invalid YAML':
            yield kind, rng.choice(['a: [b\n', '/**:\n  ros__parameters: 5\n', '- 1\n- 2\n',
                                    '/**:\n\tros__parameters:\n', ': :\n', '{{{\n',
                                    '/**:\n  ros__parameters:\n    lean_angle: [\n']), False
        elif kind == 'missing':
            yield kind, None, False
        elif kind == 'unknown node':
            yield kind, yaml.safe_dump({f'other_node_{index}': {'ros__parameters': {
                'wheel_radius': 'not even a number'}}}), True
        else:
            spec = rng.choice(doubles)
            yield kind, yaml.safe_dump({'/**': {'ros__parameters': nested(
                spec.name, spec.maximum + rng.uniform(0.1, 10.0))}}), False


@pytest.mark.parametrize('subject', SUBJECTS, ids=subject_id)
def test_generated_params_files_exit_with_one_line_or_start(tmp_path, subject):
    rng = random.Random('params files')
    started = failed = 0
    cases = PARAMS_FILE_CASES if subject is WHEEL else AXLE_PARAMS_FILE_CASES
    for index, (kind, text, starts) in enumerate(params_file_cases(rng, subject.table, cases)):
        path = tmp_path / f'params_{index}.yaml'
        if text is not None:
            path.write_text(text, encoding='utf-8')
        if starts:
            with NodeProcess(namespace=f'/params_{index}', ros_args=('--params-file', str(path)),
                             subject=subject) as process, \
                    RosClient(f'/params_{index}', subject=subject) as client:
                client.wait_for_node(process)
                # The file applies to no parameter.
                assert_answers(process, client, subject.table.defaults)
                assert process.stop() == 0
                started += 1
            continue
        completed = run_node(ros_args=('--params-file', str(path)), subject=subject)
        lines = completed.stderr.strip().splitlines()
        assert completed.returncode == 1, (kind, text, completed.stderr)
        assert len(lines) == 1 and lines[0].startswith(f'{subject.program}: '), (
            kind, text, lines)
        assert 'Traceback' not in completed.stderr + completed.stdout
        failed += 1
    assert started + failed == cases and started > 0 and failed > 0


def resident_mb(pid):
    """Return a process's resident set size, MB, from /proc."""
    with open(f'/proc/{pid}/status', encoding='ascii') as status:
        for line in status:
            if line.startswith('VmRSS:'):
                return int(line.split()[1]) / 1024.0
    raise RuntimeError(f'no VmRSS for {pid}')


def flooder(namespace, seconds, subject):
    return subprocess.Popen([sys.executable, os.path.join(HERE, 'flooder.py'), namespace,
                             str(seconds), subject.angle_topics[0]], stdout=subprocess.PIPE,
                            text=True)


def flood_once(process, client, namespace, seconds):
    """
    Flood the node for seconds; return (inputs published, peak RSS MB, next answer s).

    The client's readers lag behind a flood; the node's writers hold up to OUTPUT_QOS_DEPTH of
    each output that a reader has not acknowledged and resend them, in order, before the
    answer: FLOOD_ANSWER_TIMEOUT_S bounds that wait, it measures nothing.
    """
    flood = flooder(namespace, seconds, client.subject)
    assert flood.stdout.readline().strip() == 'flooding'
    peak = 0.0
    while flood.poll() is None:
        peak = max(peak, resident_mb(process.process.pid))
        client.spin_for(0.2)
    published = int(flood.stdout.read().split()[-1])
    drain(client)
    start = time.monotonic()
    assert_answers(process, client, client.subject.table.defaults, FLOOD_ANSWER_TIMEOUT_S)
    return published, peak, time.monotonic() - start


@pytest.mark.parametrize(('subject', 'executor', 'floods', 'seconds'), [
    (WHEEL, 'events', 2, FLOOD_S), (WHEEL, 'single_threaded', 1, FLOOD_S),
    (AXLE, 'events', 1, AXLE_FLOOD_S)], ids=subject_id)
def test_flood_then_answers_at_once_with_memory_bounded(capsys, subject, executor, floods,
                                                        seconds):
    namespace = f'/flood_{executor}' + ('' if subject is WHEEL else '_axle')
    # Readers with room for every output the node's writers hold for them (OUTPUT_QOS_DEPTH): a
    # reader with less that lags behind the flood catches up slowly through what they resend
    # (doc/performance.md).
    with NodeProcess(namespace=namespace, parameters={'executor': executor},
                     subject=subject) as process, \
            RosClient(namespace, subject=subject, output_depth=OUTPUT_QOS_DEPTH) as client:
        client.wait_for_node(process)
        for _ in range(200):  # warm up: caches, allocator pools
            client.publish_angle(0.1, subject.angle_topics[0])
        drain(client)
        levels = [resident_mb(process.process.pid)]
        for _ in range(floods):
            published, peak, answer_s = flood_once(process, client, namespace, seconds)
            levels.append(resident_mb(process.process.pid))
            with capsys.disabled():
                print(f'\nflood ({subject.program}, {executor}): {published} inputs in '
                      f'{seconds:g} s ({published / seconds:.0f}/s); node RSS '
                      f'{levels[-2]:.1f} MB before, {peak:.1f} MB peak, {levels[-1]:.1f} MB '
                      f'after; next answer in '
                      f'{1e3 * answer_s:.1f} ms')
            assert published > 1000
        assert max(levels) - levels[0] <= FLOOD_MEMORY_BOUND_MB[executor], levels
        assert process.stop() == 0
        assert 'Traceback' not in process.stderr()


def burst_expected(subject, angles):
    """Return {output topic: (its Output, the numbers of the answers to angles, (n, columns))}."""
    values = subject.table.defaults
    if subject is AXLE:
        axle = AXLE.table.build(values)
        solved = axle_quantity_values(axle, solve_axle(axle, np.array(angles)),
                                      static_wrenches(values))
        quantities = AXLE_QUANTITIES
    else:
        geometry = geometry_from_parameters(values)
        solved = quantity_values(geometry, solve(geometry, np.array(angles)),
                                 (0.0, 0.0, values['vertical_load']))
        quantities = QUANTITIES
    return {output.topic: (output, output_numbers(output, solved, (len(angles),), quantities))
            for output in subject.outputs(values)}


def burst(subject, inputs, topics, reader_depth):
    """
    Publish inputs steering angles back to back to a fresh node; check every answer on topics.

    One reliable reader per output topic, of history reader_depth, as a recorder reads them;
    the sender's history holds the whole burst. The node's writers have matched the readers
    once a probe (angle -0.1 rad, repeated) is answered on every topic; the answers to the burst
    are then the last inputs messages of each topic, as the core answers them, in order, and
    they all come (BURST_TIMEOUT_S bounds the wait, it measures nothing).
    """
    namespace = f'/burst_{subject.program}_{inputs}'
    angles = [0.2 * index / inputs for index in range(inputs)]
    expected = burst_expected(subject, angles)
    with NodeProcess(namespace=namespace, subject=subject) as process, \
            RosClient(namespace, subject=subject) as client:
        client.wait_for_node(process)
        received = {topic: [] for topic in topics}
        qos = QoSProfile(depth=reader_depth, reliability=ReliabilityPolicy.RELIABLE)
        for topic in topics:
            client.node.create_subscription(message_class(expected[topic][0]), topic,
                                            received[topic].append, qos)
        publisher = client.node.create_publisher(
            Float64, subject.angle_topics[0],
            QoSProfile(depth=inputs, reliability=ReliabilityPolicy.RELIABLE))
        assert client.spin_until(lambda: publisher.get_subscription_count() > 0, 10.0)
        for _ in range(BURST_PROBES):
            publisher.publish(Float64(data=-0.1))
            if client.spin_until(lambda: all(received.values()), 0.25):
                break
        else:
            raise AssertionError(f'no probe answered on every topic: {received.keys()}')
        for messages in received.values():
            messages.clear()
        for angle in angles:
            publisher.publish(Float64(data=angle))
        # Probe answers still on their way come before the burst's, in order.
        client.spin_until(lambda: min(map(len, received.values())) >= inputs, BURST_TIMEOUT_S)
        assert {topic: len(messages) >= inputs for topic, messages in received.items()} == \
            dict.fromkeys(topics, True), {topic: len(m) for topic, m in received.items()}
        for topic, messages in received.items():
            output, numbers = expected[topic]
            read = MESSAGE_TYPES[output.msgtype].read
            np.testing.assert_allclose([read(message) for message in messages[-inputs:]],
                                       numbers, rtol=1e-13, atol=1e-12, err_msg=topic)
        assert process.stop() == 0


@pytest.mark.parametrize('subject', SUBJECTS, ids=subject_id)
def test_a_burst_of_inputs_is_answered_whole(subject):
    """
    A sender catching up after a stall: its inputs back to back, more than 100, all answered.

    The node takes them slower than they come, so they wait in its input history (of
    INPUT_QOS_DEPTH): a history of 100 lost most of them. It answers them faster than the
    reader acknowledges: an output history of 100 lost 9 to 61 of them on a fast machine.
    """
    topic = 'steering_wheel_torque' if subject is AXLE else 'camber'
    burst(subject, BURST_INPUTS, (topic,), BURST_INPUTS)


@pytest.mark.parametrize('subject', SUBJECTS, ids=subject_id)
def test_a_burst_of_1000_inputs_is_recorded_whole(subject):
    """
    Every output of 1,000 inputs back to back reaches one reader of each, as ros2 bag record.

    The input history holds the burst (INPUT_QOS_DEPTH) and each output's history as much
    (OUTPUT_QOS_DEPTH), so a reliable reader with room for them (history 2,000) gets them all.
    """
    topics = tuple(output.topic for output in subject.outputs(subject.table.defaults))
    burst(subject, RECORDED_BURST_INPUTS, topics, 2 * RECORDED_BURST_INPUTS)


@pytest.mark.parametrize('signal_number', [signal.SIGINT, signal.SIGTERM])
@pytest.mark.parametrize(('subject', 'executor'), [
    (WHEEL, 'events'), (WHEEL, 'single_threaded'), (AXLE, 'events')], ids=subject_id)
def test_signal_under_load_exits_zero_without_traceback(signal_number, executor, subject):
    namespace = f'/loaded_{executor}_{signal_number}' + ('' if subject is WHEEL else '_axle')
    with NodeProcess(namespace=namespace, parameters={'executor': executor},
                     subject=subject) as process, \
            RosClient(namespace, subject=subject) as client:
        client.wait_for_node(process)
        flood = flooder(namespace, 20.0, subject)
        try:
            assert flood.stdout.readline().strip() == 'flooding'
            time.sleep(1.0)
            assert process.stop(signal_number, timeout=15.0) == 0, process.stderr()
        finally:
            flood.send_signal(signal.SIGINT)
            flood.wait(timeout=20.0)
        assert 'Traceback' not in process.stderr() + process.stdout()


@pytest.mark.parametrize('signal_number', [signal.SIGINT, signal.SIGTERM])
@pytest.mark.parametrize('executor', EXECUTOR_CHOICES)
def test_a_signal_inside_a_callback_only_requests_the_stop(signal_number, executor):
    """
    The node's signal handler, run inside a callback, leaves rclpy alone; the spin then ends.

    A handler that shut rclpy down there could wait for ever for the Context's lock, if it
    interrupted Context.ok() (it hung 1 to 3 stops in 20 under load; CI found it).
    """
    previous = {number: signal.getsignal(number) for number in (signal.SIGINT, signal.SIGTERM)}
    rclpy.init(signal_handler_options=SignalHandlerOptions.NO)  # the default context, as main()
    context = rclpy.get_default_context()
    node = rclpy.create_node('stop_request')
    seen = []

    def on_timer():
        signal.raise_signal(signal_number)  # its Python handler runs before this returns
        seen.append((stop.requested, context.ok()))

    try:
        stop = StopRequest()
        stop.install()
        node.create_timer(0.01, on_timer)
        spin(node, executor, stop)
    finally:
        for number, handler in previous.items():
            signal.signal(number, handler)
        node.destroy_node()
        rclpy.try_shutdown()
    assert seen == [(True, True)]
