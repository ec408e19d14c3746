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
The rclpy messages of the outputs: per message type its class, how to fill it and to read it.

The node fills its preallocated messages with fill(message, stamp, frame_id, values, indices):
values is a tuple over interface.QUANTITIES, indices (interface.quantity_indices) the positions
of the output's quantities in it. The demo, the tests and the benchmark read them back with
read(message): the numbers in the order of the output's interface.Column entries.

Without a message, the node publishes the serialised bytes of each output directly:
encoder(frame_id) returns encode(sec, nanosec, values, indices), the CDR (little-endian plain
CDR, as rmw_fastrtps serialises on this machine) of the message that fill() gives, byte-equal to
rclpy's serialize_message of it (test_messages.py). The frame_id's part of the bytes is built
once per frame_id. tf_message_encoder does the same for the node's /tf, joint_state_encoder
for its joint_states.
"""

import struct
from typing import Callable
from typing import NamedTuple

from geometry_msgs.msg import PointStamped
from geometry_msgs.msg import PoseStamped
from std_msgs.msg import Float64

from .interface import FLOAT64
from .interface import OUTPUTS
from .interface import POINT_STAMPED
from .interface import POSE_STAMPED


class MessageType(NamedTuple):
    """How one ROS message type carries an output."""

    message_class: type
    fill: Callable
    read: Callable
    encoder: Callable


# The CDR encapsulation header of little-endian plain CDR (representation id 0x0001, options 0).
CDR_LE_HEADER = b'\x00\x01\x00\x00'


def _encode_float64(frame_id):
    pack = struct.Struct('<d').pack

    def encode(sec, nanosec, values, indices):
        return CDR_LE_HEADER + pack(values[indices[0]])
    return encode


def _header_struct(frame_id, value_count):
    """
    Return the struct.Struct of a stamped message of value_count float64 fields, and its tail.

    Layout: encapsulation header, Header (int32 sec, uint32 nanosec, string frame_id as uint32
    length counting the NUL, the UTF-8 bytes, NUL), padding to 8-byte alignment (counted after
    the encapsulation header), the float64 values. The tail (frame_id and padding) is packed
    as one fixed bytes field.
    """
    encoded = frame_id.encode() + b'\x00'
    tail = struct.pack('<I', len(encoded)) + encoded + bytes(-(12 + len(encoded)) % 8)
    return struct.Struct(f'<4siI{len(tail)}s{value_count}d'), tail


def _encode_point_stamped(frame_id):
    layout, tail = _header_struct(frame_id, 3)
    pack = layout.pack

    def encode(sec, nanosec, values, indices):
        return pack(CDR_LE_HEADER, sec, nanosec, tail, *values[indices[0]])
    return encode


def _encode_pose_stamped(frame_id):
    layout, tail = _header_struct(frame_id, 7)
    pack = layout.pack

    def encode(sec, nanosec, values, indices):
        return pack(CDR_LE_HEADER, sec, nanosec, tail, *values[indices[0]], *values[indices[1]])
    return encode


def tf_message_encoder(frames):
    """
    Return encode(sec, nanosec, transforms) -> bytes of a tf2_msgs/msg/TFMessage.

    frames: the (parent, child) frame ids of its TransformStamped entries, in order
    (tf_frames.wheel_frames); transforms: one (translation, rotation) per entry, m and
    (x, y, z, w), all stamped (sec, nanosec). The CDR is rclpy's serialize_message of the
    message: encapsulation header, uint32 entry count, then per entry Header (int32 sec, uint32
    nanosec, string frame_id), string child_frame_id at 4-byte alignment, padding to 8, the 7
    float64 of the Transform; the frame ids and paddings are packed once, here.
    """
    layout, tails, offset = ['<4sI'], [], 4    # offset counted after the encapsulation header
    for parent, child in frames:
        offset += 8     # sec, nanosec
        tail = b''
        for name in (parent, child):
            encoded = name.encode() + b'\x00'
            tail += bytes(-(offset + len(tail)) % 4) + struct.pack('<I', len(encoded)) + encoded
        tail += bytes(-(offset + len(tail)) % 8)
        offset += len(tail) + 7 * 8
        layout.append(f'iI{len(tail)}s7d')
        tails.append(tail)
    pack, count = struct.Struct(''.join(layout)).pack, len(tails)

    def encode(sec, nanosec, transforms):
        fields = []
        for tail, (translation, rotation) in zip(tails, transforms, strict=True):
            fields += (sec, nanosec, tail, *translation, *rotation)
        return pack(CDR_LE_HEADER, count, *fields)
    return encode


def _joint_state_layout(names):
    """
    Return (middle, tail) of a JointState of these names: the bytes between stamp and positions.

    middle: frame_id '' and the names (each string at 4-byte alignment), the position count and
    the padding to 8; tail: the empty velocity and effort (uint32 count 0 each). Offsets are
    counted after the encapsulation header, where sec and nanosec take the first 8 bytes.
    """
    def aligned(data, size):
        return data + bytes(-(8 + len(data)) % size)
    middle = struct.pack('<I', 1) + b'\x00'             # frame_id ''
    middle = aligned(middle, 4) + struct.pack('<I', len(names))
    for name in names:
        encoded = name.encode() + b'\x00'
        middle = aligned(middle, 4) + struct.pack('<I', len(encoded)) + encoded
    middle = aligned(aligned(middle, 4) + struct.pack('<I', len(names)), 8)
    return middle, struct.pack('<II', 0, 0)


def joint_state_encoder(names):
    """
    Return encode(sec, nanosec, positions) -> bytes of a sensor_msgs/msg/JointState.

    names: the joint names, in order; positions: one float per name (rad), stamped (sec,
    nanosec); header frame_id empty, velocity and effort empty. The CDR is rclpy's
    serialize_message of the message: encapsulation header, Header (int32 sec, uint32 nanosec,
    string frame_id), string[] name (uint32 count, each string at 4-byte alignment), float64[]
    position (uint32 count, padding to 8, the floats), then the empty velocity and effort
    (uint32 count 0 each); everything but the stamp and the positions is packed once, here.
    """
    middle, tail = _joint_state_layout(names)
    pack = struct.Struct(f'<4siI{len(middle)}s{len(names)}d{len(tail)}s').pack
    count = len(names)

    def encode(sec, nanosec, positions):
        if len(positions) != count:
            raise ValueError(f'{len(positions)} positions for {count} joints')
        return pack(CDR_LE_HEADER, sec, nanosec, middle, *positions, tail)
    return encode


def joint_state_matcher(names):
    """
    Return matches(data) -> whether bytes are a JointState that joint_state_encoder(names) wrote.

    Any stamp and positions; the same encapsulation, frame_id, names and empty velocity and
    effort. A byte comparison, without decoding: how a node tells its own messages from inputs.
    """
    middle, tail = _joint_state_layout(names)
    size = 12 + len(middle) + 8 * len(names) + len(tail)
    end = 12 + len(middle)

    def matches(data):
        return len(data) == size and data[12:end] == middle and data[:4] == CDR_LE_HEADER \
            and data[-len(tail):] == tail
    return matches


def _fill_float64(message, stamp, frame_id, values, indices):
    message.data = values[indices[0]]


def _read_float64(message):
    return (message.data,)


def _fill_point_stamped(message, stamp, frame_id, values, indices):
    message.header.stamp, message.header.frame_id = stamp, frame_id
    point = message.point
    point.x, point.y, point.z = values[indices[0]]


def _read_point_stamped(message):
    point = message.point
    return (point.x, point.y, point.z)


def _fill_pose_stamped(message, stamp, frame_id, values, indices):
    message.header.stamp, message.header.frame_id = stamp, frame_id
    position, orientation = message.pose.position, message.pose.orientation
    position.x, position.y, position.z = values[indices[0]]
    orientation.x, orientation.y, orientation.z, orientation.w = values[indices[1]]


def _read_pose_stamped(message):
    position, orientation = message.pose.position, message.pose.orientation
    return (position.x, position.y, position.z,
            orientation.x, orientation.y, orientation.z, orientation.w)


MESSAGE_TYPES = {
    FLOAT64: MessageType(Float64, _fill_float64, _read_float64, _encode_float64),
    POINT_STAMPED: MessageType(PointStamped, _fill_point_stamped, _read_point_stamped,
                               _encode_point_stamped),
    POSE_STAMPED: MessageType(PoseStamped, _fill_pose_stamped, _read_pose_stamped,
                              _encode_pose_stamped),
}

_missing = sorted({output.msgtype for output in OUTPUTS} - MESSAGE_TYPES.keys())
if _missing:
    raise ImportError(f'interface.OUTPUTS uses message types without a MessageType: {_missing}')


def message_class(output):
    """Return the rclpy message class of an interface.Output."""
    return MESSAGE_TYPES[output.msgtype].message_class
