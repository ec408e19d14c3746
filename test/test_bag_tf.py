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
steer_tyre_bag --tf: the wheel pose and contact frame as tf2_msgs/msg/TFMessage on /tf.

Read back with rosbags. Expected bytes come from rosbags' serialize_cdr, expected poses from
kinematics.solve per float (the node's path).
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
from steer_tyre_kinematics.interface import OUTPUT_QOS_DEPTH
from steer_tyre_kinematics.interface import OUTPUTS
from steer_tyre_kinematics.kinematics import KingpinGeometry
from steer_tyre_kinematics.kinematics import solve
from steer_tyre_kinematics.kinematics import solve_float
from steer_tyre_kinematics.parameters import DEFAULTS
from steer_tyre_kinematics.tf_frames import wheel_frames
from steer_tyre_kinematics.tf_frames import wheel_transforms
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
from test_tf_frames import compose

TF = '/tf'
TF_MESSAGE = 'tf2_msgs/msg/TFMessage'
JOINT_STATE = 'sensor_msgs/msg/JointState'
# The node's /tf: tf2_ros's TransformBroadcaster's KEEP_LAST, RELIABLE, VOLATILE, with the
# outputs' depth.
BROADCASTER_QOS = (QosHistory.KEEP_LAST, OUTPUT_QOS_DEPTH, QosReliability.RELIABLE,
                   QosDurability.VOLATILE)


def tf_message_cdr(sec, nanosec, frames, transforms):
    """Return tf2_msgs/msg/TFMessage of (parent, child) frames and transforms, as rosbags does."""
    types = TYPESTORE.types
    entries = []
    for (frame_id, child_frame_id), (position, orientation) in zip(frames, transforms):
        header = types['std_msgs/msg/Header'](
            stamp=types['builtin_interfaces/msg/Time'](sec=int(sec), nanosec=int(nanosec)),
            frame_id=frame_id)
        transform = types['geometry_msgs/msg/Transform'](
            translation=types['geometry_msgs/msg/Vector3'](*map(float, position)),
            rotation=types['geometry_msgs/msg/Quaternion'](*map(float, orientation)))
        entries.append(types['geometry_msgs/msg/TransformStamped'](
            header=header, child_frame_id=child_frame_id, transform=transform))
    return bytes(TYPESTORE.serialize_cdr(types[TF_MESSAGE](transforms=entries), TF_MESSAGE))


# --- The encoder against rosbags ----------------------------------------------------------------

# frame_id of 0 to 3 bytes gives each of the 4 paddings before child_frame_id, child_frame_id of
# 0 to 7 bytes then each of the 8 before the transform; then multi-byte UTF-8 and longer names.
FRAME_PAIRS = [(frame_id, child) for frame_id in ('', 'c', 'ab', 'abc')
               for child in ('', 'w', 'wh', 'whe', 'whee', 'wheel', 'wheel_', 'wheel_l')] + [
    ('wheel_body', 'wheel'), ('räder', 'vorderrad_links'), ('車体', '前輪'),
    ('front_left/wheel_body', 'front_left/wheel'), ('ö', 'ü'), ('wheel_body', '')]


def random_transforms(rng, count, transforms):
    """Return transforms (positions (count, 3), orientations (count, 4)) with special floats."""
    return [(special_floats(rng, 3 * count).reshape(count, 3), rng.standard_normal((count, 4)))
            for _ in range(transforms)]


@pytest.mark.parametrize('frame_id, child_frame_id', FRAME_PAIRS)
def test_tf_message_cdr_is_rosbags_bytes(frame_id, child_frame_id):
    rng = np.random.default_rng(len(frame_id.encode()) * 16 + len(child_frame_id.encode()))
    count = 60
    sec = rng.integers(-2**31, 2**31, count)
    nanosec = rng.integers(0, 1_000_000_000, count)
    # One transform, the wheel's two (the second's names shift every padding), an axle's four.
    for frames in ([(frame_id, child_frame_id)], wheel_frames(frame_id, child_frame_id),
                   wheel_frames(frame_id, child_frame_id) + wheel_frames(child_frame_id, 'r')):
        transforms = random_transforms(rng, count, len(frames))
        messages = cdr.cdr_tf_message(sec, nanosec, frames, transforms)
        assert messages.shape == (count,)
        for index in range(count):
            assert messages[index].tobytes() == tf_message_cdr(
                sec[index], nanosec[index], frames,
                [(positions[index], orientations[index]) for positions, orientations
                 in transforms])
            decoded = TYPESTORE.deserialize_cdr(messages[index].tobytes(), TF_MESSAGE).transforms
            assert [(entry.header.frame_id, entry.child_frame_id) for entry in decoded] == list(
                frames)


def test_tf_message_cdr_of_no_messages():
    frames = wheel_frames('a', 'b')
    messages = cdr.cdr_tf_message(np.zeros(0, int), np.zeros(0, int), frames,
                                  [(np.zeros((0, 3)), np.zeros((0, 4)))] * 2)
    assert messages.shape == (0,)
    assert messages.dtype.itemsize == len(tf_message_cdr(0, 0, frames,
                                                         [((0,) * 3, (0,) * 4)] * 2))


# --- /tf in output bags -------------------------------------------------------------------------

def transforms_by_time(messages):
    """Return {bag time: (topics at that time, the two TransformStamped on /tf)}."""
    topics, transforms = {}, {}
    for topic, timestamp, message in messages:
        topics.setdefault(timestamp, []).append(topic)
        if topic == TF:
            transforms[timestamp] = message.transforms
    return {timestamp: (topics[timestamp], transforms.get(timestamp)) for timestamp in topics}


def transform_of(entry):
    """Return (translation, rotation) of a TransformStamped as rosbags reads it."""
    translation, rotation = entry.transform.translation, entry.transform.rotation
    return ((translation.x, translation.y, translation.z),
            (rotation.x, rotation.y, rotation.z, rotation.w))


def assert_tf(path, angles, times, stamps, geometry=DEFAULT_GEOMETRY, namespace='',
              frame_id='wheel_body', child_frame_id='wheel'):
    """Check /tf: two transforms per kept angle, at its outputs' bag time, stamp and pose."""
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
    points = {timestamp: message.point for topic, timestamp, message in messages
              if topic == f'{namespace}/contact_point'}
    for delta, timestamp, stamp in zip(angles, times, stamps):
        topics, (wheel, contact) = by_time[timestamp]
        assert topics == output_topics + [TF]
        assert [(entry.header.frame_id, entry.child_frame_id) for entry in (wheel, contact)] == [
            (frame_id, child_frame_id), (child_frame_id, child_frame_id + '_contact')]
        for entry in (wheel, contact):
            assert (entry.header.stamp.sec, entry.header.stamp.nanosec) == stamp
        state = solve_float(geometry, float(delta))
        for transform, expected in zip((wheel, contact), wheel_transforms(state)):
            for got, want in zip(transform_of(transform), expected):
                np.testing.assert_allclose(got, want, rtol=0, atol=1e-12)
        # The same numbers as the wheel_pose output: one pose, two messages; C -> W -> contact
        # frame lands on the contact_point output.
        pose = poses[timestamp]
        assert transform_of(wheel) == (
            (pose.position.x, pose.position.y, pose.position.z),
            (pose.orientation.x, pose.orientation.y, pose.orientation.z, pose.orientation.w))
        point, _ = compose(transform_of(wheel), transform_of(contact))
        np.testing.assert_allclose(point, (points[timestamp].x, points[timestamp].y,
                                           points[timestamp].z), rtol=0, atol=1e-12)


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
    assert (f'Also wrote {len(kept)} on /tf ({TF_MESSAGE}), each the transforms from '
            "'wheel_body' to 'front_left_wheel' (the wheel pose) and from 'front_left_wheel' to "
            "'front_left_wheel_contact' (the tyre contact frame).") in out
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
    assert all(len(transforms) == 2 for _, transforms in tf)
    state = solve(DEFAULT_GEOMETRY, angles)
    for index, expected in enumerate(wheel_transforms(state)):
        transforms = [transforms[index] for _, transforms in tf]
        assert [(t.header.stamp.sec, t.header.stamp.nanosec) for t in transforms] == [
            stamp_of(t) for t in times]
        np.testing.assert_allclose([sum(transform_of(t), ()) for t in transforms],
                                   np.concatenate(expected, axis=1), rtol=0, atol=1e-12)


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
    ('contact frame is the frame_id', ['--frame-id', 'hub_contact', '--tf', 'hub'],
     "--tf 'hub': its contact frame 'hub_contact' is frame_id, a loop in the TF tree"),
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
