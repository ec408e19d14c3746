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
steer_tyre_bag --tf: the wheel pose as tf2_msgs/msg/TFMessage on /tf, read back with rosbags.

Expected bytes come from rosbags' serialize_cdr, expected poses from kinematics.solve per float
(the node's path).
"""

import math
import os

import numpy as np
import pytest
from rosbags.interfaces import QosDurability
from rosbags.interfaces import QosHistory
from rosbags.interfaces import QosReliability
from steer_tyre_kinematics.bag import cdr
from steer_tyre_kinematics.bag import conversion
from steer_tyre_kinematics.interface import OUTPUTS
from steer_tyre_kinematics.kinematics import KingpinGeometry
from steer_tyre_kinematics.kinematics import solve
from steer_tyre_kinematics.parameters import DEFAULTS
from test_bag import bag_times
from test_bag import DEFAULT_GEOMETRY
from test_bag import float64_bag
from test_bag import joint_state_cdr
from test_bag import read_bag
from test_bag import run_cli
from test_bag import run_main
from test_bag import special_floats
from test_bag import stamp_of
from test_bag import TYPESTORE
from test_bag import write_bag
from test_bag import write_params_file

TF = '/tf'
TF_MESSAGE = 'tf2_msgs/msg/TFMessage'
JOINT_STATE = 'sensor_msgs/msg/JointState'
# tf2_ros's TransformBroadcaster: rclcpp::QoS(100), i.e. KEEP_LAST 100, RELIABLE, VOLATILE.
BROADCASTER_QOS = (QosHistory.KEEP_LAST, 100, QosReliability.RELIABLE, QosDurability.VOLATILE)


def tf_message_cdr(sec, nanosec, frame_id, transforms):
    """
    Return tf2_msgs/msg/TFMessage as rosbags serialises it.

    transforms: [(child_frame_id, position, orientation)], one TransformStamped each.
    """
    types = TYPESTORE.types
    header = types['std_msgs/msg/Header'](
        stamp=types['builtin_interfaces/msg/Time'](sec=int(sec), nanosec=int(nanosec)),
        frame_id=frame_id)
    message = types[TF_MESSAGE](transforms=[types['geometry_msgs/msg/TransformStamped'](
        header=header, child_frame_id=child_frame_id,
        transform=types['geometry_msgs/msg/Transform'](
            translation=types['geometry_msgs/msg/Vector3'](*map(float, position)),
            rotation=types['geometry_msgs/msg/Quaternion'](*map(float, orientation))))
        for child_frame_id, position, orientation in transforms])
    return bytes(TYPESTORE.serialize_cdr(message, TF_MESSAGE))


# --- The encoder against rosbags ----------------------------------------------------------------

# frame_id of 0 to 3 bytes gives each of the 4 paddings before child_frame_id, child_frame_id of
# 0 to 7 bytes then each of the 8 before the transform; then multi-byte UTF-8 and longer names.
FRAME_PAIRS = [(frame_id, child) for frame_id in ('', 'c', 'ab', 'abc')
               for child in ('', 'w', 'wh', 'whe', 'whee', 'wheel', 'wheel_', 'wheel_l')] + [
    ('wheel_body', 'wheel'), ('räder', 'vorderrad_links'), ('車体', '前輪'),
    ('front_left/wheel_body', 'front_left/wheel'), ('ö', 'ü'), ('wheel_body', '')]


@pytest.mark.parametrize('frame_id, child_frame_id', FRAME_PAIRS)
@pytest.mark.parametrize('second_child', [None, 'r', 'right_wheel'])
def test_tf_message_cdr_is_rosbags_bytes(frame_id, child_frame_id, second_child):
    """One transform (the wheel's) or two (the axle's), the second after every padding."""
    rng = np.random.default_rng(len(frame_id.encode()) * 16 + len(child_frame_id.encode()))
    count = 60
    children = [child_frame_id] + ([] if second_child is None else [second_child])
    sec = rng.integers(-2**31, 2**31, count)
    nanosec = rng.integers(0, 1_000_000_000, count)
    poses = [(special_floats(rng, 3 * count).reshape(count, 3),
              rng.standard_normal((count, 4))) for _ in children]
    messages = cdr.cdr_tf_message(sec, nanosec, frame_id, [
        (child, positions, orientations) for child, (positions, orientations)
        in zip(children, poses)])
    assert messages.shape == (count,)
    for index in range(count):
        assert messages[index].tobytes() == tf_message_cdr(
            sec[index], nanosec[index], frame_id, [
                (child, positions[index], orientations[index])
                for child, (positions, orientations) in zip(children, poses)])
        decoded = TYPESTORE.deserialize_cdr(messages[index].tobytes(), TF_MESSAGE).transforms
        assert [(transform.header.frame_id, transform.child_frame_id)
                for transform in decoded] == [(frame_id, child) for child in children]


def test_tf_message_cdr_of_no_messages():
    messages = cdr.cdr_tf_message(np.zeros(0, int), np.zeros(0, int), 'a', [
        ('b', np.zeros((0, 3)), np.zeros((0, 4)))])
    assert messages.shape == (0,)
    assert messages.dtype.itemsize == len(tf_message_cdr(0, 0, 'a', [('b', (0,) * 3, (0,) * 4)]))


# --- /tf in output bags -------------------------------------------------------------------------

def transforms_by_time(messages):
    """Return {bag time: (topics at that time, the one TransformStamped on /tf)}."""
    topics, transforms = {}, {}
    for topic, timestamp, message in messages:
        topics.setdefault(timestamp, []).append(topic)
        if topic == TF:
            (transforms[timestamp],) = message.transforms
    return {timestamp: (topics[timestamp], transforms.get(timestamp)) for timestamp in topics}


def assert_tf(path, angles, times, stamps, geometry=DEFAULT_GEOMETRY, namespace='',
              frame_id='wheel_body', child_frame_id='wheel'):
    """Check /tf: one transform per kept angle, at its outputs' bag time, stamp and pose."""
    _, connections, messages = read_bag(path)
    output_topics = [f'{namespace}/{output.topic}' for output in OUTPUTS]
    assert [(c.topic, c.msgtype) for c in connections] == [
        (topic, output.msgtype) for topic, output in zip(output_topics, OUTPUTS)] + [
        (TF, TF_MESSAGE)]
    (tf_connection,) = [c for c in connections if c.topic == TF]
    assert tf_connection.msgcount == len(angles)
    (qos,) = tf_connection.ext.offered_qos_profiles
    assert (qos.history, qos.depth, qos.reliability, qos.durability) == BROADCASTER_QOS
    by_time = transforms_by_time(messages)
    assert list(by_time) == list(times)
    poses = {timestamp: message.pose for topic, timestamp, message in messages
             if topic == f'{namespace}/wheel_pose'}
    for delta, timestamp, stamp in zip(angles, times, stamps):
        topics, transform = by_time[timestamp]
        assert topics == output_topics + [TF]
        assert transform.header.frame_id == frame_id
        assert transform.child_frame_id == child_frame_id
        assert (transform.header.stamp.sec, transform.header.stamp.nanosec) == stamp
        state = solve(geometry, float(delta))
        translation, rotation = transform.transform.translation, transform.transform.rotation
        np.testing.assert_allclose([translation.x, translation.y, translation.z],
                                   state.wheel_center, rtol=0, atol=1e-12)
        np.testing.assert_allclose([rotation.x, rotation.y, rotation.z, rotation.w],
                                   state.quaternion, rtol=0, atol=1e-12)
        # The same numbers as the wheel_pose output: one pose, two messages.
        pose = poses[timestamp]
        assert [translation.x, translation.y, translation.z, rotation.x, rotation.y, rotation.z,
                rotation.w] == [pose.position.x, pose.position.y, pose.position.z,
                                pose.orientation.x, pose.orientation.y, pose.orientation.z,
                                pose.orientation.w]


@pytest.mark.parametrize('storage', ['mcap', 'sqlite3'])
def test_tf_of_a_float64_bag(tmp_path, capsys, storage):
    angles = np.linspace(-0.7, 0.7, 201).tolist()
    angles[5], angles[100] = math.nan, math.inf
    times = float64_bag(tmp_path / 'in', angles)

    status, out, err = run_main([tmp_path / 'in', tmp_path / 'out', '--storage', storage,
                                 '--tf', 'front_left_wheel'], capsys)

    assert (status, err) == (0, '')
    kept = [index for index, angle in enumerate(angles) if math.isfinite(angle)]
    assert_tf(tmp_path / 'out', [angles[i] for i in kept], [times[i] for i in kept],
              [stamp_of(times[i]) for i in kept], child_frame_id='front_left_wheel')
    assert (f'Also wrote {len(kept)} on /tf ({TF_MESSAGE}), the wheel pose as the transform '
            "from 'wheel_body' to 'front_left_wheel'.") in out
    assert f'wrote {len(OUTPUTS) * len(kept)} ({len(kept)} on each of' in out


def test_tf_is_absolute_under_a_namespace_and_from_the_frame_id(tmp_path, capsys):
    angles = [-0.5, 0.0, 0.25, 0.6]
    times = float64_bag(tmp_path / 'in', angles, storage='sqlite3')
    params = write_params_file(tmp_path / 'params.yaml')

    status, _, err = run_main([tmp_path / 'in', tmp_path / 'out', '--params-file', params,
                               '--namespace', '/front_left', '--tf', 'wheel_räder'], capsys)

    assert (status, err) == (0, '')
    assert_tf(tmp_path / 'out', angles, times, [stamp_of(t) for t in times],
              KingpinGeometry(0.1, -0.2, 0.05, 0.04, 0.35), '/front_left', 'from_file',
              'wheel_räder')


@pytest.mark.parametrize('storage', ['mcap', 'sqlite3'])
def test_tf_stamps_of_a_joint_state_bag(tmp_path, capsys, storage):
    inputs = [  # (names, positions, stamp): the output stamp is the bag time for (0, 0)
        (['front_right', 'steer'], [0.5, 0.2], (1234, 5678)),
        (['steer'], [0.3], (0, 0)),
        (['front_right'], [0.1], (7, 7)),
        (['steer'], [-0.4], (0, 1)),
    ]
    times = bag_times(len(inputs))
    write_bag(tmp_path / 'in', '/joint_states', JOINT_STATE,
              [(t, joint_state_cdr(names, positions, *stamp))
               for t, (names, positions, stamp) in zip(times, inputs)], storage)

    status, _, err = run_main([tmp_path / 'in', tmp_path / 'out', '--joint', 'steer', '--tf',
                               'wheel', '--storage', storage], capsys)

    assert (status, err) == (0, '')
    assert_tf(tmp_path / 'out', [0.2, 0.3, -0.4], [times[0], times[1], times[3]],
              [(1234, 5678), stamp_of(times[1]), (0, 1)])


def test_tf_over_many_chunks(tmp_path, capsys):
    """More input than one solve chunk, more output than one mcap chunk."""
    count = conversion.CHUNK_MESSAGES + 2345
    angles = np.random.default_rng(5).uniform(-1.0, 1.0, count)
    times = float64_bag(tmp_path / 'in', angles)
    status, _, err = run_main([tmp_path / 'in', tmp_path / 'out', '--tf', 'wheel'], capsys)
    assert (status, err) == (0, '')
    _, _, messages = read_bag(tmp_path / 'out')
    tf = [(timestamp, message.transforms) for topic, timestamp, message in messages
          if topic == TF]
    assert [timestamp for timestamp, _ in tf] == times
    assert all(len(transforms) == 1 for _, transforms in tf)
    transforms = [transforms[0] for _, transforms in tf]
    assert [(t.header.stamp.sec, t.header.stamp.nanosec) for t in transforms] == [
        stamp_of(t) for t in times]
    state = solve(DEFAULT_GEOMETRY, angles)
    np.testing.assert_allclose(
        [(t.transform.translation.x, t.transform.translation.y, t.transform.translation.z,
          t.transform.rotation.x, t.transform.rotation.y, t.transform.rotation.z,
          t.transform.rotation.w) for t in transforms],
        np.concatenate((state.wheel_center, state.quaternion), axis=1), rtol=0, atol=1e-12)


@pytest.mark.parametrize('storage', ['mcap', 'sqlite3'])
def test_no_tf_without_the_flag(tmp_path, capsys, storage):
    float64_bag(tmp_path / 'in', [0.1, 0.2])
    status, out, err = run_main([tmp_path / 'in', tmp_path / 'out', '--storage', storage],
                                capsys)
    assert (status, err) == (0, '')
    _, connections, messages = read_bag(tmp_path / 'out')
    assert [c.topic for c in connections] == [f'/{output.topic}' for output in OUTPUTS]
    assert TF not in {topic for topic, _, _ in messages}
    assert '/tf' not in out


# --- Bad frames ---------------------------------------------------------------------------------

BAD_FRAMES = [  # (case id, extra arguments, text the error line must contain)
    ('empty child', ['--tf', ''], "--tf '': tf2 frame ids cannot be empty"),
    ('child with a leading slash', ['--tf', '/wheel'],
     "--tf '/wheel': tf2 frame ids cannot start with '/'"),
    ('child is the default frame_id', ['--tf', 'wheel_body'],
     "--tf 'wheel_body' is frame_id: tf2 ignores a transform from a frame to itself"),
    ('child is the given frame_id', ['--frame-id', 'hub', '--tf', 'hub'],
     "--tf 'hub' is frame_id: tf2 ignores a transform from a frame to itself"),
    ('empty frame_id', ['--frame-id', '', '--tf', 'wheel'],
     "frame_id '' (the parent frame of --tf): tf2 frame ids cannot be empty"),
    ('frame_id with a leading slash', ['--frame-id', '/wheel_body', '--tf', 'wheel'],
     "frame_id '/wheel_body' (the parent frame of --tf): tf2 frame ids cannot start with '/'"),
]


@pytest.mark.parametrize('arguments, expected', [case[1:] for case in BAD_FRAMES],
                         ids=[case[0] for case in BAD_FRAMES])
def test_bad_frames_are_one_line_exit_1_and_leave_nothing(tmp_path, arguments, expected):
    float64_bag(tmp_path / 'in', [0.1, 0.2])
    before = sorted(os.listdir(tmp_path))
    result = run_cli([tmp_path / 'in', tmp_path / 'out'] + arguments)
    assert result.returncode == 1
    assert result.stderr == f'steer_tyre_bag: error: {expected}\n'
    assert result.stdout == ''
    assert sorted(os.listdir(tmp_path)) == before


def test_a_bad_frame_with_force_keeps_the_old_output(tmp_path):
    float64_bag(tmp_path / 'in', [0.1])
    (tmp_path / 'out').mkdir()
    (tmp_path / 'out' / 'precious').write_text('old')
    result = run_cli([tmp_path / 'in', tmp_path / 'out', '--force', '--tf', '/wheel'])
    assert result.returncode == 1
    assert result.stderr.startswith('steer_tyre_bag: error: --tf ')
    assert os.listdir(tmp_path / 'out') == ['precious']
    assert sorted(os.listdir(tmp_path)) == ['in', 'out']


def test_bad_frames_are_checked_before_the_input_is_read(tmp_path):
    """A bad --tf is an argument error: reported even when the input bag is missing."""
    with pytest.raises(conversion.BagError, match="--tf '/wheel'"):
        conversion.convert(tmp_path / 'missing', tmp_path / 'out', dict(DEFAULTS),
                           '/steering_angle', None, 'mcap', '/', None, tf_child_frame='/wheel')
    assert os.listdir(tmp_path) == []
