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
AckermannDriveStamped steering: wire.py's decoder, and steer_tyre_bag on bags of it.

Input bytes come from rclpy's serialize_message of the built ackermann_msgs (little-endian) and
from rosbags with the package's own definitions registered (either byte order).
"""

import math
from pathlib import Path

from ackermann_msgs.msg import AckermannDriveStamped
import numpy as np
import pytest
from rclpy.serialization import serialize_message
from rosbags.rosbag2 import Writer
from rosbags.typesys import get_types_from_msg
from rosbags.typesys import get_typestore
from rosbags.typesys import Stores
from steer_tyre_kinematics.interface import ACKERMANN_TYPE
from steer_tyre_kinematics.kinematics import KingpinGeometry
from steer_tyre_kinematics.kinematics import steering_angle_from_road_wheel_angle
from steer_tyre_kinematics.wire import decode_ackermann_drive_stamped
from test_bag import assert_outputs
from test_bag import bag_times
from test_bag import DEFAULT_GEOMETRY
from test_bag import read_bag
from test_bag import run_main
from test_bag import stamp_of
from test_bag import STORAGE_PLUGINS
from test_bag_tf import assert_tf

MSG_DIR = Path(__file__).resolve().parents[1] / 'interfaces' / 'ackermann_msgs' / 'msg'
TYPESTORE = get_typestore(Stores.ROS2_JAZZY)
TYPESTORE.register({name: definition for file in sorted(MSG_DIR.glob('*.msg'))
                    for name, definition in get_types_from_msg(
                        file.read_text(encoding='utf-8'),
                        f'ackermann_msgs/msg/{file.stem}').items()})
TOPIC = '/ackermann_cmd'


def ackermann_cdr(steering_angle, sec=0, nanosec=0, frame_id='base_link', little_endian=True,
                  speed=3.5):
    """Return AckermannDriveStamped as rosbags serialises it, in either byte order."""
    types = TYPESTORE.types
    message = types[ACKERMANN_TYPE](
        header=types['std_msgs/msg/Header'](
            stamp=types['builtin_interfaces/msg/Time'](sec=sec, nanosec=nanosec),
            frame_id=frame_id),
        drive=types['ackermann_msgs/msg/AckermannDrive'](
            steering_angle=steering_angle, steering_angle_velocity=0.5, speed=speed,
            acceleration=1.0, jerk=0.0))
    return bytes(TYPESTORE.serialize_cdr(message, ACKERMANN_TYPE, little_endian=little_endian))


def rclpy_cdr(steering_angle, sec=0, nanosec=0, frame_id='base_link'):
    """Return AckermannDriveStamped as rclpy serialises it (the built package)."""
    message = AckermannDriveStamped()
    message.header.stamp.sec, message.header.stamp.nanosec = sec, nanosec
    message.header.frame_id = frame_id
    message.drive.steering_angle, message.drive.speed = steering_angle, 2.0
    return serialize_message(message)


# --- wire.decode_ackermann_drive_stamped --------------------------------------------------------

@pytest.mark.parametrize('frame_id', ['', 'a', 'ab', 'abc', 'abcd', 'base_link', 'räder'])
@pytest.mark.parametrize('angle', [0.0, -0.5, 0.3141592653589793, math.inf, math.nan])
def test_decoder_reads_stamp_and_steering_angle(frame_id, angle):
    expected_angle = float(np.float32(angle))
    for data in (rclpy_cdr(angle, 12, 345, frame_id), ackermann_cdr(angle, 12, 345, frame_id),
                 ackermann_cdr(angle, 12, 345, frame_id, little_endian=False)):
        sec, nanosec, steering_angle = decode_ackermann_drive_stamped(data)
        assert (sec, nanosec) == (12, 345)
        assert (steering_angle == expected_angle or
                math.isnan(steering_angle) and math.isnan(expected_angle))


def test_decoder_refuses_malformed_bytes():
    data = ackermann_cdr(0.25, 1, 2, 'frame')
    # Every truncation: the last float32 of the drive (jerk) must be in the data.
    for end in range(len(data)):
        assert decode_ackermann_drive_stamped(data[:end]) is None, end
    assert decode_ackermann_drive_stamped(b'\x00\x02' + data[2:]) is None
    huge_frame_id = data[:12] + (2**31).to_bytes(4, 'little') + data[16:]
    assert decode_ackermann_drive_stamped(huge_frame_id) is None
    assert decode_ackermann_drive_stamped(data + b'\x00' * 5)[2] == np.float32(0.25)


# --- steer_tyre_bag -----------------------------------------------------------------------------

def ackermann_bag(path, messages, storage='mcap'):
    """Write [(bag time ns, CDR bytes)] on TOPIC; return path."""
    with Writer(path, version=9, storage_plugin=STORAGE_PLUGINS[storage]) as writer:
        connection = writer.add_connection(TOPIC, ACKERMANN_TYPE, typestore=TYPESTORE)
        for timestamp, raw in messages:
            writer.write(connection, timestamp, raw)
    return path


@pytest.mark.parametrize('storage', ['mcap', 'sqlite3'])
def test_ackermann_bag_converts_with_psi_solved_into_delta(tmp_path, capsys, storage):
    inputs = [  # (steering angle, header stamp, byte order little-endian)
        (0.3, (0, 0), True), (-0.45, (1234, 5678), True), (math.nan, (0, 0), True),
        (0.1, (7, 0), False), (0.0, (0, 1), True), (-0.05, (0, 0), True)]
    times = bag_times(len(inputs) + 1)
    messages = [(t, ackermann_cdr(angle, *stamp, little_endian=little))
                for t, (angle, stamp, little) in zip(times, inputs)]
    messages.append((times[-1], b'\x00\x01\x00\x00\x01'))   # no message
    ackermann_bag(tmp_path / 'in', messages, storage)

    status, out, err = run_main([tmp_path / 'in', tmp_path / 'out', '--topic', TOPIC,
                                 '--storage', storage, '--tf', 'wheel'], capsys)

    assert (status, err) == (0, '')
    kept = [index for index, (angle, _, _) in enumerate(inputs) if math.isfinite(angle)]
    psi = [float(np.float32(inputs[index][0])) for index in kept]
    deltas = [steering_angle_from_road_wheel_angle(DEFAULT_GEOMETRY, angle) for angle in psi]
    stamps = [inputs[index][1] if inputs[index][1] != (0, 0) else stamp_of(times[index])
              for index in kept]
    kept_times = [times[index] for index in kept]
    _, _, written = read_bag(tmp_path / 'out')
    without_tf = tmp_path / 'without_tf'
    # The outputs of the δ solved from each ψ, stamped with the header stamp when non-zero.
    status, _, _ = run_main([tmp_path / 'in', without_tf, '--topic', TOPIC, '--storage',
                             storage], capsys)
    assert status == 0
    assert_outputs(without_tf, deltas, kept_times, stamps)
    assert_tf(tmp_path / 'out', deltas, kept_times, stamps, child_frame_id='wheel')
    road_wheel_angles = [message.data for topic, _, message in written
                         if topic == '/road_wheel_angle']
    np.testing.assert_allclose(road_wheel_angles, psi, rtol=0, atol=1e-12)
    assert f'Read {len(inputs) + 1} messages on {TOPIC}' in out
    assert 'skipped 2 (1 not decodable as CDR, 1 non-finite steering angle)' in out
    assert (f'{TOPIC} is {ACKERMANN_TYPE}: its drive.steering_angle is the road-wheel angle psi, '
            'solved into delta.') in out


def test_ackermann_angle_is_psi_whatever_input_angle(tmp_path, capsys):
    times = bag_times(3)
    angles = [0.2, -0.3, 0.45]
    ackermann_bag(tmp_path / 'in', [(t, rclpy_cdr(a)) for t, a in zip(times, angles)])
    status, _, err = run_main([tmp_path / 'in', tmp_path / 'out', '--topic', TOPIC,
                               '--input-angle', 'kingpin'], capsys)
    assert (status, err) == (0, '')
    assert_outputs(tmp_path / 'out', [steering_angle_from_road_wheel_angle(
        DEFAULT_GEOMETRY, float(np.float32(a))) for a in angles], times,
        [stamp_of(t) for t in times])


def test_ackermann_angle_beyond_the_reach_is_skipped(tmp_path, capsys):
    steep = KingpinGeometry(math.radians(-60.0), math.radians(20.0), 0.03, -0.02, 0.3)
    params = tmp_path / 'steep.yaml'
    params.write_text('/**:\n  ros__parameters:\n    caster_angle: %r\n    lean_angle: %r\n'
                      % (steep.caster_angle, steep.lean_angle))
    times = bag_times(2)
    ackermann_bag(tmp_path / 'in', [(times[0], rclpy_cdr(0.2)), (times[1], rclpy_cdr(1.2))])
    status, out, err = run_main([tmp_path / 'in', tmp_path / 'out', '--topic', TOPIC,
                                 '--params-file', params], capsys)
    assert (status, err) == (0, '')
    assert 'skipped 1 (1 road-wheel angle beyond reach)' in out
    assert_outputs(tmp_path / 'out', [steering_angle_from_road_wheel_angle(
        steep, float(np.float32(0.2)))], times[:1], [stamp_of(times[0])], geometry=steep)


def test_without_topic_the_error_points_to_the_ackermann_topic(tmp_path, capsys):
    ackermann_bag(tmp_path / 'in', [(bag_times(1)[0], rclpy_cdr(0.1))])
    status, out, err = run_main([tmp_path / 'in', tmp_path / 'out'], capsys)
    assert (status, out) == (1, '')
    assert err == (f'steer_tyre_bag: error: input bag {tmp_path / "in"} has no topic '
                   f'/steering_angle (its topics: {TOPIC}); --topic {TOPIC} reads its '
                   f'{ACKERMANN_TYPE}\n')
    assert not (tmp_path / 'out').exists()


def test_ackermann_with_joint_is_a_type_error(tmp_path, capsys):
    ackermann_bag(tmp_path / 'in', [(bag_times(1)[0], rclpy_cdr(0.1))])
    status, _, err = run_main([tmp_path / 'in', tmp_path / 'out', '--topic', TOPIC,
                               '--joint', 'steer'], capsys)
    assert status == 1
    assert f'has type {ACKERMANN_TYPE}, expected sensor_msgs/msg/JointState' in err
    assert not (tmp_path / 'out').exists()
