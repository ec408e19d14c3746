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

"""The node's own CDR: output encoders against rclpy's serialiser, input decoders against it."""

from builtin_interfaces.msg import Time
from geometry_msgs.msg import WrenchStamped
import numpy as np
import pytest
from rclpy.serialization import deserialize_message
from rclpy.serialization import serialize_message
from rosbags.typesys import get_typestore
from rosbags.typesys import Stores
from sensor_msgs.msg import JointState
from steer_tyre_kinematics.interface import FLOAT64
from steer_tyre_kinematics.interface import OUTPUTS
from steer_tyre_kinematics.interface import quantity_indices
from steer_tyre_kinematics.interface import quantity_values
from steer_tyre_kinematics.kinematics import solve_float
from steer_tyre_kinematics.messages import joint_state_encoder
from steer_tyre_kinematics.messages import joint_state_matcher
from steer_tyre_kinematics.messages import message_class
from steer_tyre_kinematics.messages import MESSAGE_TYPES
from steer_tyre_kinematics.parameters import DEFAULTS
from steer_tyre_kinematics.parameters import geometry_from_parameters
from steer_tyre_kinematics.wire import decode_float64
from steer_tyre_kinematics.wire import decode_joint_state
from steer_tyre_kinematics.wire import decode_wrench_stamped

TYPESTORE = get_typestore(Stores.ROS2_JAZZY)
# frame_id lengths 0 to 8 cover every padding before the doubles; one is not ASCII.
FRAME_IDS = ['', 'a', 'ab', 'abc', 'abcd', 'wheel_body', 'abcdefgh', 'rad_ä']


@pytest.mark.parametrize('frame_id', FRAME_IDS)
@pytest.mark.parametrize('delta', [-0.7, 0.0, 0.31])
def test_encoders_give_the_bytes_of_the_filled_message(frame_id, delta):
    geometry = geometry_from_parameters(DEFAULTS)
    values = quantity_values(geometry, solve_float(geometry, delta), (1.0, -2.0, 3000.0))
    sec, nanosec = 1_700_000_000, 123_456_789
    for output in OUTPUTS:
        message_type = MESSAGE_TYPES[output.msgtype]
        message, indices = message_class(output)(), quantity_indices(output)
        message_type.fill(message, Time(sec=sec, nanosec=nanosec), frame_id, values, indices)
        encoded = message_type.encoder(frame_id)(sec, nanosec, values, indices)
        serialised = serialize_message(message)
        assert len(encoded) == len(serialised), output.topic
        # rclpy leaves its alignment padding uninitialised (junk); the encoders write zeros,
        # as rosbags does. Every other byte is the same.
        padding = padding_offsets(output.msgtype, frame_id)
        assert all(encoded[offset] == 0 for offset in padding)
        assert ([byte for offset, byte in enumerate(encoded) if offset not in padding] ==
                [byte for offset, byte in enumerate(serialised) if offset not in padding])
        assert deserialize_message(encoded, type(message)) == message
        assert encoded == bytes(TYPESTORE.serialize_cdr(
            TYPESTORE.deserialize_cdr(encoded, output.msgtype), output.msgtype))


@pytest.mark.parametrize('names', [['steer'], ['front_left_steering_joint', 'r'],
                                   ['', 'abc', 'abcd'], ['ä', 'abcdefg'], ['ab'] * 4])
def test_joint_state_encoder_gives_the_bytes_of_the_message(names):
    positions = [0.25 * index - 0.6 for index in range(len(names))]
    encoded = joint_state_encoder(names)(1_700_000_000, 123_456_789, positions)
    message = JointState(name=names, position=positions)
    message.header.stamp = Time(sec=1_700_000_000, nanosec=123_456_789)
    assert deserialize_message(encoded, JointState) == message
    # rosbags writes the padding as zeros, as the encoder does; rclpy leaves it junk.
    assert encoded == bytes(TYPESTORE.serialize_cdr(
        TYPESTORE.deserialize_cdr(encoded, 'sensor_msgs/msg/JointState'),
        'sensor_msgs/msg/JointState'))
    assert decode_joint_state(encoded) == (1_700_000_000, 123_456_789,
                                           [name.encode() for name in names], tuple(positions))
    with pytest.raises(ValueError):
        joint_state_encoder(names)(0, 0, positions + [0.0])
    # The node's own messages, told by their bytes: any stamp and positions, these names only.
    matches = joint_state_matcher(names)
    assert matches(encoded) and matches(joint_state_encoder(names)(0, 7, [1.5] * len(names)))
    for other in (names + ['x'], names[:-1] + ['y'], ['steering_column']):
        assert not matches(joint_state_encoder(other)(0, 0, [0.0] * len(other)))
    with_velocity = JointState(name=names, position=positions, velocity=positions)
    assert not matches(serialize_message(with_velocity)[:len(encoded)])
    assert not matches(encoded[:-1]) and not matches(b'\x00\x00' + encoded[2:])


def padding_offsets(msgtype, frame_id):
    """Return the offsets of the alignment padding of an output's CDR: after frame_id."""
    if msgtype == FLOAT64:
        return set()
    end = 4 + 12 + len(frame_id.encode()) + 1
    return set(range(end, end + (-(end - 4) % 8)))


def joint_state_cdr(names, positions, little_endian=True, frame_id='f', velocity=()):
    message = TYPESTORE.types['sensor_msgs/msg/JointState'](
        header=TYPESTORE.types['std_msgs/msg/Header'](
            stamp=TYPESTORE.types['builtin_interfaces/msg/Time'](sec=12, nanosec=34),
            frame_id=frame_id),
        name=names, position=np.array(positions, dtype=float),
        velocity=np.array(velocity, dtype=float), effort=np.array([], dtype=float))
    return bytes(TYPESTORE.serialize_cdr(message, 'sensor_msgs/msg/JointState',
                                         little_endian=little_endian))


@pytest.mark.parametrize('little_endian', [True, False])
@pytest.mark.parametrize('names, positions, frame_id', [
    (['steer'], [0.25], ''), (['a', 'steer', 'ä'], [1.0, -0.5, 2.0], 'xyz'),
    ([], [], 'f'), (['a', 'b'], [1.0], 'frame'), (['abc'], [], 'ab')])
def test_joint_state_decodes_in_either_byte_order(little_endian, names, positions, frame_id):
    data = joint_state_cdr(names, positions, little_endian, frame_id, velocity=[3.0])
    assert data[:2] == (b'\x00\x01' if little_endian else b'\x00\x00')
    assert decode_joint_state(data) == (12, 34, [name.encode() for name in names],
                                        tuple(positions))
    # Trailing bytes are ignored, as rmw_fastrtps ignores them.
    assert decode_joint_state(data + b'\xff' * 9) == decode_joint_state(data)


def test_joint_state_as_rclpy_serialises_it():
    message = JointState(name=['steer'], position=[0.5])
    message.header.stamp.sec, message.header.stamp.nanosec = 7, 8
    assert decode_joint_state(serialize_message(message)) == (7, 8, [b'steer'], (0.5,))


def assert_malformed_give_none(decode, valid, fields):
    """Check decode on every truncation of valid, on PL_CDR and on huge lengths or values."""
    for length in range(len(valid)):
        assert decode(valid[:length]) is None, length
    assert decode(b'\x00\x02' + valid[2:]) is None  # PL_CDR: not plain CDR
    for offset in range(4, len(valid) - 3, 4):
        huge = valid[:offset] + b'\xff\xff\xff\x7f' + valid[offset + 4:]
        decoded = decode(huge)  # never raises
        assert decoded is None or len(decoded) == fields


def test_malformed_joint_states_give_none():
    assert_malformed_give_none(decode_joint_state,
                               joint_state_cdr(['steer'], [0.25], velocity=[1.0]), 4)


def wrench_stamped_cdr(frame_id, force, torque, little_endian=True):
    """Return a geometry_msgs/msg/WrenchStamped's CDR bytes as rosbags serialises it."""
    types = TYPESTORE.types
    vector = types['geometry_msgs/msg/Vector3']
    message = types['geometry_msgs/msg/WrenchStamped'](
        header=types['std_msgs/msg/Header'](
            stamp=types['builtin_interfaces/msg/Time'](sec=5, nanosec=6), frame_id=frame_id),
        wrench=types['geometry_msgs/msg/Wrench'](force=vector(*force), torque=vector(*torque)))
    return bytes(TYPESTORE.serialize_cdr(message, 'geometry_msgs/msg/WrenchStamped',
                                         little_endian=little_endian))


@pytest.mark.parametrize('little_endian', [True, False])
@pytest.mark.parametrize('frame_id', ['', 'a', 'abc', 'wheel_body', 'ä_frame'])
def test_wrench_stamped_decodes_in_either_byte_order(little_endian, frame_id):
    force, torque = (1.0, -2.5, 3000.0), (0.125, 4.0, -5.0)
    data = wrench_stamped_cdr(frame_id, force, torque, little_endian)
    assert decode_wrench_stamped(data) == (frame_id.encode(), force, torque)
    assert decode_wrench_stamped(data + b'\xff' * 9) == decode_wrench_stamped(data)


def test_wrench_stamped_as_rclpy_serialises_it():
    message = WrenchStamped()
    message.header.frame_id = 'hub'
    message.wrench.force.z, message.wrench.torque.x = 4000.0, -1.5
    assert decode_wrench_stamped(serialize_message(message)) == (
        b'hub', (0.0, 0.0, 4000.0), (-1.5, 0.0, 0.0))


def test_malformed_wrench_stamped_give_none():
    assert_malformed_give_none(decode_wrench_stamped, wrench_stamped_cdr(
        'frame', (1.0, 2.0, 3.0), (4.0, 5.0, 6.0)), 3)


def test_float64_decodes_in_either_byte_order():
    assert decode_float64(b'\x00\x01\x00\x00' + np.float64(0.5).tobytes()) == 0.5
    assert decode_float64(b'\x00\x00\x00\x00' + np.float64(-2.0).byteswap().tobytes()) == -2.0
    assert decode_float64(b'\x00\x01\x00\x00' + b'\x00' * 7) is None
    assert decode_float64(b'\x00\x03\x00\x00' + b'\x00' * 8) is None


def test_the_node_counts_malformed_input_bytes_as_ignored():
    import rclpy
    from steer_tyre_kinematics.diagnostics import MALFORMED
    from steer_tyre_kinematics.node import SteerTyreNode
    rclpy.init(args=['--ros-args', '-p', 'steering_joint:=steer'])
    try:
        node = SteerTyreNode()
        valid = joint_state_cdr(['steer'], [0.25])
        for data in (b'', valid[:20], b'\x00\x02' + valid[2:], valid[:-1]):
            node._on_joint_state(data)
        node._on_steering_angle(b'\x00\x01\x00\x00\x00')
        assert node._ignored[MALFORMED] == 5 and node._accepted == 0
        node._on_joint_state(valid + b'junk')
        node._on_steering_angle(b'\x00\x00\x00\x00' + np.float64(0.1).byteswap().tobytes())
        assert node._accepted == 2 and node._ignored[MALFORMED] == 5
        wrench = wrench_stamped_cdr('', (1.0, 2.0, 3.0), (4.0, 5.0, 6.0))
        for data in (b'', wrench[:8], wrench[:-1], b'\x00\x02' + wrench[2:]):
            node._on_tyre_wrench('tyre_wrench', data)
        assert node._wrenches_ignored[MALFORMED] == 4 and node._wrenches['tyre_wrench'] is None
        node._on_tyre_wrench('tyre_wrench', wrench)
        assert node._wrenches['tyre_wrench'][:2] == ((1.0, 2.0, 3.0), (4.0, 5.0, 6.0))
        node.destroy_node()
    finally:
        rclpy.try_shutdown()
