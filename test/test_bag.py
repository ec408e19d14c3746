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
steer_tyre_bag: input bags built with rosbags, outputs read back with rosbags.

Expected values come from kinematics.solve per float (the node's path), expected bytes from
rosbags' serialize_cdr; the tool itself runs in-process through main(argv), and as the installed
console script where the command line itself is under test.
"""

import math
import os
import re
import signal
import sqlite3
import struct
import subprocess
import time

import numpy as np
import pytest
from ros_harness import find_executable
from rosbags.interfaces import QosDurability
from rosbags.interfaces import QosHistory
from rosbags.interfaces import QosReliability
from rosbags.rosbag2 import Reader
from rosbags.rosbag2 import StoragePlugin
from rosbags.rosbag2 import Writer
from rosbags.typesys import get_typestore
from rosbags.typesys import Stores
from steer_tyre_kinematics.bag import cdr
from steer_tyre_kinematics.bag import command
from steer_tyre_kinematics.bag import conversion
from steer_tyre_kinematics.bag.storage import BulkWriter
from steer_tyre_kinematics.interface import output_numbers
from steer_tyre_kinematics.interface import OUTPUT_QOS_DEPTH
from steer_tyre_kinematics.interface import OUTPUTS
from steer_tyre_kinematics.interface import quantity_values
from steer_tyre_kinematics.kinematics import KingpinGeometry
from steer_tyre_kinematics.kinematics import solve
from steer_tyre_kinematics.messages import MESSAGE_TYPES
from steer_tyre_kinematics.parameters import DEFAULTS
from steer_tyre_kinematics.parameters import GEOMETRY_PARAMETERS
import yaml

TYPESTORE = get_typestore(Stores.ROS2_JAZZY)
FLOAT64 = 'std_msgs/msg/Float64'
JOINT_STATE = 'sensor_msgs/msg/JointState'
POINT_STAMPED = 'geometry_msgs/msg/PointStamped'
POSE_STAMPED = 'geometry_msgs/msg/PoseStamped'
DEFAULT_GEOMETRY = KingpinGeometry(**{name: DEFAULTS[name] for name in GEOMETRY_PARAMETERS})
STATIC_FORCE = (0.0, 0.0, DEFAULTS['vertical_load'])
# An arbitrary bag start time with non-zero nanoseconds, ns.
START_NS = 1_700_000_000_123_456_789
STORAGE_PLUGINS = {'mcap': StoragePlugin.MCAP, 'sqlite3': StoragePlugin.SQLITE3}


# --- Input bags -------------------------------------------------------------------------------

def write_bag(path, topic, msgtype, messages, storage='mcap', version=9):
    """Write [(bag time ns, CDR bytes)] on one topic into a new rosbag2 at path."""
    with Writer(path, version=version, storage_plugin=STORAGE_PLUGINS[storage]) as writer:
        connection = writer.add_connection(topic, msgtype, typestore=TYPESTORE)
        for timestamp, raw in messages:
            writer.write(connection, timestamp, raw)
    return path


def float64_cdr(value):
    """Return std_msgs/msg/Float64 as rosbags serialises it."""
    return bytes(TYPESTORE.serialize_cdr(TYPESTORE.types[FLOAT64](data=float(value)), FLOAT64))


def joint_state_cdr(names, positions, sec=0, nanosec=0):
    """Return sensor_msgs/msg/JointState as rosbags serialises it (empty velocity, effort)."""
    types = TYPESTORE.types
    header = types['std_msgs/msg/Header'](
        stamp=types['builtin_interfaces/msg/Time'](sec=sec, nanosec=nanosec), frame_id='')
    message = types[JOINT_STATE](header=header, name=list(names),
                                 position=np.array(positions, dtype=float),
                                 velocity=np.array([], dtype=float),
                                 effort=np.array([], dtype=float))
    return bytes(TYPESTORE.serialize_cdr(message, JOINT_STATE))


def bag_times(count, seed=0):
    """Return count increasing bag times, ns, irregularly spaced from START_NS."""
    steps = np.random.default_rng(seed).integers(1, 20_000_000, count)
    return (START_NS + np.cumsum(steps) - steps[0]).tolist()


def float64_bag(path, angles, storage='mcap', version=9, topic='/steering_angle'):
    """Write the angles, rad, as Float64 messages; return the bag times, ns."""
    times = bag_times(len(angles))
    write_bag(path, topic, FLOAT64, [(t, float64_cdr(a)) for t, a in zip(times, angles)],
              storage, version)
    return times


# --- Output bags ------------------------------------------------------------------------------

def read_bag(path):
    """Return (metadata dict, connections, [(topic, bag time ns, message)] in reading order)."""
    with open(path / 'metadata.yaml', encoding='utf-8') as stream:
        metadata = yaml.safe_load(stream)['rosbag2_bagfile_information']
    with Reader(path) as reader:
        messages = [(connection.topic, timestamp,
                     TYPESTORE.deserialize_cdr(raw, connection.msgtype))
                    for connection, timestamp, raw in reader.messages()]
        return metadata, list(reader.connections), messages


def assert_outputs(path, angles, times, stamps, geometry=DEFAULT_GEOMETRY, namespace='',
                   frame_id='wheel_body', wrenches=None):
    """
    Check the output bag: one message per output and angle, in table order, at the bag times.

    angles: rad; times: bag times, ns; stamps: expected header (sec, nanosec) per angle;
    wrenches: (force, torque) in force per angle, or None for the default static load.
    """
    metadata, connections, messages = read_bag(path)
    topics = [f'{namespace}/{output.topic}' for output in OUTPUTS]
    count = len(OUTPUTS)
    assert metadata['version'] == 9
    assert [(c.topic, c.msgtype) for c in connections] == [
        (topic, output.msgtype) for topic, output in zip(topics, OUTPUTS)]
    assert [c.msgcount for c in connections] == [len(angles)] * count
    assert [(topic, t) for topic, t, _ in messages] == [
        (topic, t) for t in times for topic in topics]
    for index, (delta, stamp) in enumerate(zip(angles, stamps)):
        values = quantity_values(geometry, solve(geometry, float(delta)), *(
            wrenches[index] if wrenches else (STATIC_FORCE, None)))
        row = [message for _, _, message in messages[count * index:count * (index + 1)]]
        for output, message in zip(OUTPUTS, row, strict=True):
            # rosbags' messages have the fields of rclpy's, so the node's readers read them.
            np.testing.assert_allclose(MESSAGE_TYPES[output.msgtype].read(message),
                                       output_numbers(output, values), rtol=0, atol=1e-12,
                                       err_msg=output.topic)
            if hasattr(message, 'header'):
                assert (message.header.stamp.sec, message.header.stamp.nanosec) == stamp
                assert message.header.frame_id == frame_id


def stamp_of(nanoseconds):
    return divmod(nanoseconds, 1_000_000_000)


def run_main(argv, capsys):
    """Run command.main in-process; return (exit status, stdout, stderr)."""
    status = command.main([str(argument) for argument in argv])
    captured = capsys.readouterr()
    return status, captured.out, captured.err


def run_cli(argv, **kwargs):
    """Run the installed console script; return the CompletedProcess (text)."""
    return subprocess.run([find_executable('steer_tyre_bag')] + [str(a) for a in argv],
                          capture_output=True, text=True, timeout=60, **kwargs)


# --- CDR fast paths against rosbags -----------------------------------------------------------

def special_floats(rng, count):
    """Return count doubles: random magnitudes over the whole range, with the edge cases."""
    edge = [0.0, -0.0, 1.0, -1.0, math.pi, 5e-324, -2.2250738585072014e-308,
            1.7976931348623157e308, math.inf, -math.inf]
    random = rng.standard_normal(count - len(edge)) * 10.0 ** rng.integers(-300, 300, count
                                                                           - len(edge))
    return np.concatenate((edge, random))


def test_float64_cdr_is_rosbags_bytes():
    values = special_floats(np.random.default_rng(1), 2000)
    messages = cdr.cdr_float64(values)
    for value, message in zip(values, messages):
        assert message.tobytes() == float64_cdr(value)
        decoded = TYPESTORE.deserialize_cdr(message.tobytes(), FLOAT64).data
        assert struct.pack('<d', decoded) == struct.pack('<d', value)


@pytest.mark.parametrize('frame_id', ['', 'c', 'wheel_body', 'front_left/wheel_body', 'räder',
                                      'abcdefg', 'abcdefgh', 'abcdefghi'])
def test_stamped_cdr_is_rosbags_bytes(frame_id):
    """Every padding (frame_id lengths 0 to 21 bytes) and stamps over the whole int32 range."""
    rng = np.random.default_rng(len(frame_id))
    count = 300
    sec = rng.integers(-2**31, 2**31, count)
    nanosec = rng.integers(0, 1_000_000_000, count)
    positions = special_floats(rng, 3 * count).reshape(count, 3)
    orientations = rng.standard_normal((count, 4))
    types = TYPESTORE.types
    points = cdr.cdr_point_stamped(sec, nanosec, frame_id, positions)
    poses = cdr.cdr_pose_stamped(sec, nanosec, frame_id, positions, orientations)
    for index in range(count):
        header = types['std_msgs/msg/Header'](
            stamp=types['builtin_interfaces/msg/Time'](sec=int(sec[index]),
                                                       nanosec=int(nanosec[index])),
            frame_id=frame_id)
        point = types['geometry_msgs/msg/Point'](*positions[index].tolist())
        expected_point = TYPESTORE.serialize_cdr(
            types[POINT_STAMPED](header=header, point=point), POINT_STAMPED)
        assert points[index].tobytes() == bytes(expected_point)
        expected_pose = TYPESTORE.serialize_cdr(types[POSE_STAMPED](
            header=header, pose=types['geometry_msgs/msg/Pose'](
                position=point,
                orientation=types['geometry_msgs/msg/Quaternion'](*orientations[index]))),
            POSE_STAMPED)
        assert poses[index].tobytes() == bytes(expected_pose)
        decoded = TYPESTORE.deserialize_cdr(poses[index].tobytes(), POSE_STAMPED)
        assert decoded.header.frame_id == frame_id
        stamp = decoded.header.stamp
        assert (stamp.sec, stamp.nanosec) == (sec[index], nanosec[index])
        assert [decoded.pose.orientation.x, decoded.pose.orientation.y,
                decoded.pose.orientation.z, decoded.pose.orientation.w] == (
            orientations[index].tolist())


def test_decode_float64_fast_and_fallback_paths():
    values = special_floats(np.random.default_rng(2), 500)
    little = [float64_cdr(value) for value in values]
    big = [bytes(TYPESTORE.serialize_cdr(TYPESTORE.types[FLOAT64](data=float(value)), FLOAT64,
                                         little_endian=False)) for value in values[:50]]
    assert big[0][:4] != cdr.CDR_LE_HEADER
    malformed = [b'\x00\x01\x00\x00\x01', b'']
    decoded, decodable = cdr.decode_float64(little + big + malformed)
    np.testing.assert_array_equal(decoded[:len(little) + len(big)],
                                  np.concatenate((values, values[:50])))
    assert decodable.tolist() == [True] * (len(little) + len(big)) + [False, False]
    assert np.isnan(decoded[-2:]).all()


@pytest.mark.parametrize('storage', sorted(STORAGE_PLUGINS))
def test_bulk_writer_single_writes_mixed_with_rows(tmp_path, storage):
    rows = cdr.cdr_float64(np.array([0.5, 0.25]))
    single = float64_cdr(-0.75)
    path = tmp_path / 'out'
    with BulkWriter(path, version=9, storage_plugin=STORAGE_PLUGINS[storage]) as writer:
        connection = writer.add_connection('/camber', FLOAT64, typestore=TYPESTORE)
        writer.write(connection, START_NS, single)
        writer.write_rows(np.array([START_NS + 1, START_NS + 2]), [(connection, rows)])
    with Reader(path) as reader:
        messages = [(timestamp, bytes(raw)) for _, timestamp, raw in reader.messages()]
        assert reader.message_count == 3
    assert messages == [(START_NS, single), (START_NS + 1, rows[0].tobytes()),
                        (START_NS + 2, rows[1].tobytes())]


# --- Conversions ------------------------------------------------------------------------------

@pytest.mark.parametrize('input_storage, version, output_storage', [
    ('mcap', 8, 'sqlite3'), ('mcap', 9, 'mcap'), ('sqlite3', 8, 'mcap'),
    ('sqlite3', 9, 'sqlite3')])
def test_float64_bag(tmp_path, capsys, input_storage, version, output_storage):
    angles = np.linspace(-0.7, 0.7, 301).tolist()
    angles[10], angles[200], angles[201] = math.nan, math.inf, -math.inf
    times = float64_bag(tmp_path / 'in', angles, input_storage, version)
    with open(tmp_path / 'in' / 'metadata.yaml', encoding='utf-8') as stream:
        assert yaml.safe_load(stream)['rosbag2_bagfile_information']['version'] == version

    status, out, err = run_main([tmp_path / 'in', tmp_path / 'out', '--storage',
                                 output_storage], capsys)

    assert (status, err) == (0, '')
    kept = [index for index, angle in enumerate(angles) if math.isfinite(angle)]
    assert_outputs(tmp_path / 'out', [angles[i] for i in kept], [times[i] for i in kept],
                   [stamp_of(times[i]) for i in kept])
    metadata, connections, _ = read_bag(tmp_path / 'out')
    assert metadata['storage_identifier'] == output_storage
    for connection in connections:
        (qos,) = connection.ext.offered_qos_profiles
        assert (qos.reliability, qos.durability, qos.history, qos.depth) == (
            QosReliability.RELIABLE, QosDurability.VOLATILE, QosHistory.KEEP_LAST,
            OUTPUT_QOS_DEPTH)
    assert f'Read {len(angles)} messages' in out
    assert f'wrote {len(OUTPUTS) * len(kept)}' in out
    assert f'skipped 3 (3 {conversion.SKIP_NON_FINITE})' in out
    assert sorted(os.listdir(tmp_path)) == ['in', 'out']


def test_a_sqlite3_data_cell_that_is_no_blob_is_not_decodable(tmp_path, capsys):
    float64_bag(tmp_path / 'in', [0.1, 0.2, 0.3, 0.4], 'sqlite3')
    (database,) = (tmp_path / 'in').glob('*.db3')
    with sqlite3.connect(database) as connection:
        for row, cell in ((2, 12345), (3, 1.5), (4, 'text')):
            connection.execute('UPDATE messages SET data = ? WHERE id = ?', (cell, row))
    connection.close()
    status, out, err = run_main([tmp_path / 'in', tmp_path / 'out'], capsys)
    assert (status, err) == (0, '')
    assert f'skipped 3 (3 {conversion.SKIP_UNDECODABLE})' in out


@pytest.mark.parametrize('output_storage', ['mcap', 'sqlite3'])
def test_many_chunks(tmp_path, capsys, output_storage):
    """More input than one solve chunk, more output than one mcap chunk."""
    count = 2 * conversion.CHUNK_MESSAGES + 1234
    angles = np.random.default_rng(3).uniform(-1.0, 1.0, count)
    times = float64_bag(tmp_path / 'in', angles)
    status, _, err = run_main([tmp_path / 'in', tmp_path / 'out', '--storage', output_storage],
                              capsys)
    assert (status, err) == (0, '')
    _, connections, messages = read_bag(tmp_path / 'out')
    assert [topic for topic, _, _ in messages] == [c.topic for c in connections] * count
    per_input = len(OUTPUTS)
    assert [t for _, t, _ in messages[::per_input]] == times
    values = quantity_values(DEFAULT_GEOMETRY, solve(DEFAULT_GEOMETRY, angles), STATIC_FORCE)
    for column, output in enumerate(OUTPUTS):
        written = [message for _, _, message in messages[column::per_input]]
        np.testing.assert_allclose(
            [MESSAGE_TYPES[output.msgtype].read(message) for message in written],
            output_numbers(output, values, angles.shape), rtol=0, atol=1e-12,
            err_msg=output.topic)
        if hasattr(written[0], 'header'):
            assert [(m.header.stamp.sec, m.header.stamp.nanosec) for m in written] == [
                stamp_of(t) for t in times]


@pytest.mark.parametrize('storage', ['mcap', 'sqlite3'])
def test_joint_state_bag(tmp_path, capsys, storage):
    inputs = [  # (names, positions, stamp): the output stamp is the bag time for (0, 0)
        (['front_right', 'steer'], [0.5, 0.2], (1234, 5678)),
        (['steer'], [0.3], (0, 0)),
        (['front_right'], [0.1], (7, 7)),
        (['steer', 'front_right'], [0.1], (7, 7)),
        (['steer'], [math.nan], (7, 7)),
        (['steer'], [-0.4], (0, 1)),
    ]
    times = bag_times(len(inputs) + 1)
    messages = [(t, joint_state_cdr(names, positions, *stamp))
                for t, (names, positions, stamp) in zip(times, inputs)]
    messages.append((times[-1], b'\x00\x01\x00\x00\x07'))
    write_bag(tmp_path / 'in', '/robot/joint_states', JOINT_STATE, messages, storage)

    status, out, err = run_main([tmp_path / 'in', tmp_path / 'out', '--joint', 'steer',
                                 '--topic', '/robot/joint_states'], capsys)

    assert (status, err) == (0, '')
    assert_outputs(tmp_path / 'out', [0.2, 0.3, -0.4], [times[0], times[1], times[5]],
                   [(1234, 5678), stamp_of(times[1]), (0, 1)])
    for reason in (conversion.SKIP_JOINT_ABSENT, conversion.SKIP_LENGTH_MISMATCH,
                   conversion.SKIP_NON_FINITE, conversion.SKIP_UNDECODABLE):
        assert f'1 {reason}' in out
    assert 'skipped 4' in out


def write_params_file(path):
    """Write a params file: a wildcard entry first, then one for the node in /front_left."""
    path.write_text(yaml.safe_dump({
        '/**': {'ros__parameters': {'wheel_radius': 0.5, 'use_sim_time': False}},
        '/front_left/steer_tyre_kinematics': {'ros__parameters': {
            'caster_angle': 0.1, 'lean_angle': -0.2, 'kingpin_offset_x': 0.05,
            'kingpin_offset_y': 0.04, 'wheel_radius': 0.35, 'frame_id': 'from_file'}},
    }, sort_keys=False))
    return path


def test_params_file_namespace_and_frame_id(tmp_path, capsys):
    angles = [-0.5, 0.0, 0.25, 0.6]
    times = float64_bag(tmp_path / 'in', angles)
    params = write_params_file(tmp_path / 'params.yaml')
    stamps = [stamp_of(t) for t in times]

    status, _, _ = run_main([tmp_path / 'in', tmp_path / 'left', '--params-file', params,
                             '--namespace', '/front_left'], capsys)
    assert status == 0
    assert_outputs(tmp_path / 'left', angles, times, stamps,
                   KingpinGeometry(0.1, -0.2, 0.05, 0.04, 0.35), '/front_left', 'from_file')

    status, _, _ = run_main([tmp_path / 'in', tmp_path / 'root', '--params-file', params,
                             '--frame-id', 'cli_frame'], capsys)
    assert status == 0
    assert_outputs(tmp_path / 'root', angles, times, stamps,
                   KingpinGeometry(*(0.5 if name == 'wheel_radius' else DEFAULTS[name]
                                     for name in GEOMETRY_PARAMETERS)), '', 'cli_frame')


# --- The command line -------------------------------------------------------------------------

def test_cli_summary_and_no_progress_bar_without_tty(tmp_path):
    times = float64_bag(tmp_path / 'in', [0.1, 0.2, math.nan])
    result = run_cli([tmp_path / 'in', tmp_path / 'out', '--storage', 'sqlite3'])
    assert (result.returncode, result.stderr) == (0, '')
    assert len(result.stdout.strip().splitlines()) == 1
    assert result.stdout.startswith('Read 3 messages on /steering_angle')
    assert f'skipped 1 (1 {conversion.SKIP_NON_FINITE})' in result.stdout
    assert conversion._seconds(times[0]) in result.stdout
    assert conversion._seconds(times[-1]) in result.stdout
    assert_outputs(tmp_path / 'out', [0.1, 0.2], times[:2], [stamp_of(t) for t in times[:2]])


def read_terminal(controller):
    """Return all a process wrote to the pty whose controller end is given, then close it."""
    shown = b''
    while True:
        try:
            data = os.read(controller, 4096)
        except OSError:  # EIO: the process closed the terminal
            break
        if not data:
            break
        shown += data
    os.close(controller)
    return shown


def test_cli_progress_bar_on_tty(tmp_path):
    float64_bag(tmp_path / 'in', np.zeros(50))
    controller, terminal = os.openpty()
    process = subprocess.Popen([find_executable('steer_tyre_bag'), tmp_path / 'in',
                                tmp_path / 'out'], stdout=subprocess.DEVNULL, stderr=terminal)
    os.close(terminal)
    shown = read_terminal(controller)
    assert process.wait(timeout=60) == 0
    # tqdm's bar, 80 columns wide on a terminal that reports no size, as a new pty: first
    # empty, then full.
    bars = re.findall(r'\r *(\d+)%\|([^|]*)\| (\d+)/(\d+) \[', shown.decode())
    assert [(percent, done, total) for percent, _, done, total in (bars[0], bars[-1])] == [
        ('0', '0', '50'), ('100', '50', '50')]
    assert set(bars[0][1]) == {' '} and set(bars[-1][1]) == {'\N{FULL BLOCK}'}
    assert shown.endswith(b'\r\n') and max(map(len, shown.decode().split('\r'))) <= 80


def bad_input_cases():
    """Yield (case id, builder(tmp_path) -> argv, text the error line must contain)."""
    def float64_input(tmp_path):
        float64_bag(tmp_path / 'in', [0.1, 0.2])
        return [tmp_path / 'in', tmp_path / 'out']

    def damaged(file_pattern, damage, storage='mcap'):
        def build(tmp_path):
            float64_bag(tmp_path / 'in', np.zeros(2000), storage)
            (target,) = (tmp_path / 'in').glob(file_pattern)
            damage(target)
            return [tmp_path / 'in', tmp_path / 'out']
        return build

    def params(document):
        def build(tmp_path):
            (tmp_path / 'params.yaml').write_text(document)
            return float64_input(tmp_path) + ['--params-file', tmp_path / 'params.yaml']
        return build

    def garbage(path):
        path.write_bytes(b'not a bag ' * 100)

    def truncated(path):
        data = path.read_bytes()
        path.write_bytes(data[:len(data) // 2])

    yield 'missing input', lambda tmp_path: [tmp_path / 'in', tmp_path / 'out'], 'does not exist'
    yield 'not a bag', lambda tmp_path: (tmp_path / 'in').mkdir() or [
        tmp_path / 'in', tmp_path / 'out'], 'cannot read input bag'
    yield 'garbage metadata', damaged('metadata.yaml', garbage), 'cannot read input bag'
    yield 'garbage mcap', damaged('*.mcap', garbage), 'cannot read input bag'
    yield 'truncated mcap', damaged('*.mcap', truncated), 'cannot read input bag'
    yield 'garbage sqlite3', damaged('*.db3', garbage, 'sqlite3'), 'cannot read input bag'
    yield 'absent topic', lambda tmp_path: float64_input(tmp_path) + [
        '--topic', '/steer'], 'has no topic /steer (its topics: /steering_angle)'
    yield 'Float64 read as JointState', lambda tmp_path: float64_input(tmp_path) + [
        '--joint', 'steer', '--topic', '/steering_angle'], 'expected sensor_msgs/msg/JointState'

    def joint_state_input(tmp_path):
        write_bag(tmp_path / 'in', '/steering_angle', JOINT_STATE,
                  [(START_NS, joint_state_cdr(['steer'], [0.1]))])
        return [tmp_path / 'in', tmp_path / 'out']
    yield 'JointState read as Float64', joint_state_input, 'use --joint NAME'
    yield 'invalid geometry', params('/**: {ros__parameters: {wheel_radius: -1.0}}'), (
        'wheel_radius must be a double in')
    yield 'wrong parameter type', params('/**: {ros__parameters: {caster_angle: fast}}'), (
        'caster_angle must be a double')
    yield 'params not YAML', params('/**: {ros__parameters: [}'), 'is not valid YAML'

    def params_bytes(data):
        def build(tmp_path):
            (tmp_path / 'params.yaml').write_bytes(data)
            return float64_input(tmp_path) + ['--params-file', tmp_path / 'params.yaml']
        return build
    yield 'params not UTF-8', params_bytes(b'\xff\xfe'), 'is not UTF-8 text'
    yield 'params nested too deep', params_bytes(b'[' * 5000 + b']' * 5000), 'nests too deep'
    yield 'frame id not UTF-8', lambda tmp_path: float64_input(tmp_path) + [
        '--frame-id', 'wheel\udcff'], 'frame_id must be UTF-8 text'
    yield 'params frame id not UTF-8', params('/**: {ros__parameters: {frame_id: "w\\udcff"}}'), (
        'frame_id must be UTF-8 text')
    yield 'missing params file', lambda tmp_path: float64_input(tmp_path) + [
        '--params-file', tmp_path / 'nowhere.yaml'], 'cannot read params file'
    yield 'bad namespace', lambda tmp_path: float64_input(tmp_path) + [
        '--namespace', 'front left'], 'invalid namespace'
    yield 'bad storage', lambda tmp_path: float64_input(tmp_path) + [
        '--storage', 'rosbag1'], "invalid choice: 'rosbag1'"
    yield 'bad compression', lambda tmp_path: float64_input(tmp_path) + [
        '--compression', 'gzip'], "argument --compression: invalid choice: 'gzip'"
    yield 'no output directory', lambda tmp_path: float64_input(tmp_path)[:1] + [
        tmp_path / 'missing' / 'out'], 'does not exist'
    yield 'output bag ..', lambda tmp_path: float64_input(tmp_path)[:1] + [
        f'{tmp_path / "in"}/..', '--force'], 'must name the directory to create'
    yield 'output bag holds the input', lambda tmp_path: float64_input(tmp_path)[:1] + [
        tmp_path, '--force'], 'holds the input bag'


BAD_INPUT_CASES = list(bad_input_cases())


@pytest.mark.parametrize('build, expected', [case[1:] for case in BAD_INPUT_CASES],
                         ids=[case[0] for case in BAD_INPUT_CASES])
def test_bad_input_is_one_line_and_leaves_nothing(tmp_path, build, expected):
    argv = build(tmp_path)
    before = sorted(os.listdir(tmp_path))
    result = run_cli(argv)
    assert result.returncode != 0
    assert 'Traceback' not in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1, result.stderr
    assert result.stderr.startswith('steer_tyre_bag: error: ')
    assert expected in result.stderr
    assert result.stdout == ''
    assert sorted(os.listdir(tmp_path)) == before


def test_existing_output_kept_without_force_and_replaced_with_force(tmp_path, capsys):
    times = float64_bag(tmp_path / 'in', [0.1, -0.1])
    (tmp_path / 'out').mkdir()
    (tmp_path / 'out' / 'precious').write_text('old')

    result = run_cli([tmp_path / 'in', tmp_path / 'out'])
    assert result.returncode == 1
    assert result.stderr == (f'steer_tyre_bag: error: output bag {tmp_path / "out"} exists; '
                             'pass --force to replace it\n')
    assert os.listdir(tmp_path / 'out') == ['precious']

    # A failing run with --force keeps the old output too.
    status, _, err = run_main([tmp_path / 'in', tmp_path / 'out', '--force', '--topic', '/x'],
                              capsys)
    assert status == 1 and 'no topic /x' in err
    assert os.listdir(tmp_path / 'out') == ['precious']

    status, _, err = run_main([tmp_path / 'in', tmp_path / 'out', '--force'], capsys)
    assert (status, err) == (0, '')
    assert 'precious' not in os.listdir(tmp_path / 'out')
    assert_outputs(tmp_path / 'out', [0.1, -0.1], times, [stamp_of(t) for t in times])
    assert sorted(os.listdir(tmp_path)) == ['in', 'out']

    status, _, err = run_main([tmp_path / 'in', tmp_path / 'in', '--force'], capsys)
    assert status == 1 and 'is the input bag' in err


@pytest.fixture(scope='module')
def large_bag(tmp_path_factory):
    """Return a Float64 bag big enough to take a second or more to convert."""
    path = tmp_path_factory.mktemp('large') / 'in'
    data = struct.pack('<4sd', cdr.CDR_LE_HEADER, 0.25)
    write_bag(path, '/steering_angle', FLOAT64,
              ((START_NS + 1000 * index, data) for index in range(400_000)))
    return path


@pytest.mark.parametrize('signal_number', [signal.SIGINT, signal.SIGTERM])
def test_interrupted_run_leaves_nothing(tmp_path, large_bag, signal_number):
    process = subprocess.Popen([find_executable('steer_tyre_bag'), large_bag, tmp_path / 'out'],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)

    def staged_output():
        """Return the output bag being written in the tool's temporary directory, or None."""
        staged = [path for path in tmp_path.glob('.out.*/out') if path.is_dir()]
        return staged[0] if staged else None

    deadline = time.monotonic() + 30
    while staged_output() is None and process.poll() is None and time.monotonic() < deadline:
        time.sleep(0.01)
    assert staged_output() is not None, 'the tool did not start writing its temporary output'
    process.send_signal(signal_number)
    out, err = process.communicate(timeout=30)
    assert process.returncode == 130, err
    assert err == 'steer_tyre_bag: interrupted; no output written\n'
    assert os.listdir(tmp_path) == []
