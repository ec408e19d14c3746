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
The node's inputs decoded from their serialised CDR bytes, as raw subscriptions take them.

Deserialising a JointState into rclpy's message costs more than the node's use of it (bench/:
the null subscription against the raw one), so the node takes its steering input raw and reads
what it needs here. Plain CDR (XCDR1) only, either byte order: a 4-byte encapsulation header
(representation id 0x0000 big-endian, 0x0001 little-endian, then 2 option bytes), the fields
aligned to their size counted after the header. Malformed bytes (too short, an unknown
representation, a length beyond the data) give None, never an exception; bytes after the
message are ignored, as rmw_fastrtps ignores them. steer_tyre_bag decodes AckermannDriveStamped
here too. The tyre wrenches (geometry_msgs/msg/WrenchStamped) are decoded here as well: a typed
subscription that cannot deserialise a sample (an empty one) stops taking any in rclpy 7.1.6.
"""

import struct

# Representation id (first two bytes) -> struct byte-order character.
BYTE_ORDERS = {b'\x00\x00': '>', b'\x00\x01': '<'}
HEADER_SIZE = 4
_UINT32 = {order: struct.Struct(order + 'I') for order in BYTE_ORDERS.values()}
_FLOAT64 = {order: struct.Struct(order + 'd') for order in BYTE_ORDERS.values()}
_STAMP_AND_LENGTH = {order: struct.Struct(order + 'iII') for order in BYTE_ORDERS.values()}
_FLOAT32 = {order: struct.Struct(order + 'f') for order in BYTE_ORDERS.values()}
# geometry_msgs/msg/Wrench: force x, y, z, then torque x, y, z, float64 each.
_WRENCH = {order: struct.Struct(order + '6d') for order in BYTE_ORDERS.values()}
# ackermann_msgs/msg/AckermannDrive: steering_angle, steering_angle_velocity, speed,
# acceleration, jerk, float32 each.
ACKERMANN_DRIVE_SIZE = 5 * 4


def decode_float64(data):
    """Return the value of a serialised std_msgs/msg/Float64, or None if malformed."""
    order = BYTE_ORDERS.get(bytes(data[:2]))
    if order is None or len(data) < HEADER_SIZE + 8:
        return None
    return _FLOAT64[order].unpack_from(data, HEADER_SIZE)[0]


def decode_float64_angle(data):
    """
    Return (0, 0, value) of a serialised std_msgs/msg/Float64, or None if malformed.

    The form of the stamped inputs' decoders (decode_ackermann_drive_stamped), with the zero
    stamp of a message that has none.
    """
    value = decode_float64(data)
    return None if value is None else (0, 0, value)


def _stamp_and_frame_id(data):
    """
    Return (order, body, sec, nanosec, frame_id, offset) of a serialised stamped message.

    The message's std_msgs/msg/Header: order, the struct byte-order character; body, the bytes
    after the encapsulation header; frame_id, its UTF-8 bytes without the NUL; offset, where the
    message's next field starts in body, before its alignment. None if malformed.
    """
    order = BYTE_ORDERS.get(bytes(data[:2]))
    if order is None:
        return None
    body = memoryview(data)[HEADER_SIZE:]
    try:
        sec, nanosec, length = _STAMP_AND_LENGTH[order].unpack_from(body, 0)
    except struct.error:
        return None
    offset = 12 + length
    if offset > len(body):
        return None
    # The length counts the NUL; Fast CDR reads a length of 0 as ''.
    frame_id = bytes(body[12:offset - 1]) if length else b''
    return order, body, sec, nanosec, frame_id, offset


def decode_joint_state(data):
    """
    Return (sec, nanosec, names, positions) of a serialised sensor_msgs/msg/JointState.

    names: the UTF-8 bytes of each name, without its NUL; positions: a tuple of floats.
    velocity and effort are checked to be in the data and not returned. None if malformed.
    """
    header = _stamp_and_frame_id(data)
    if header is None:
        return None
    order, body, sec, nanosec, _, offset = header   # frame_id, not used
    size = len(body)
    uint32 = _UINT32[order].unpack_from
    try:
        names = []
        offset += -offset % 4
        (count,) = uint32(body, offset)
        offset += 4
        if count > size - offset:  # each name takes at least 4 bytes
            return None
        for _ in range(count):
            offset += -offset % 4
            (length,) = uint32(body, offset)
            offset += 4
            if offset + length > size:
                return None
            # The length counts the NUL; Fast CDR reads a length of 0 as ''.
            names.append(bytes(body[offset:offset + length - 1]) if length else b'')
            offset += length
        positions = None
        for _ in range(3):  # position, velocity, effort: float64[]
            offset += -offset % 4
            (count,) = uint32(body, offset)
            offset += 4
            if count:
                offset += -offset % 8
            if offset + 8 * count > size:
                return None
            if positions is None:
                positions = struct.unpack_from(f'{order}{count}d', body, offset)
            offset += 8 * count
    except struct.error:
        return None
    return sec, nanosec, names, positions


def decode_wrench_stamped(data):
    """
    Return (frame_id, force, torque) of a serialised geometry_msgs/msg/WrenchStamped.

    frame_id: the header's UTF-8 bytes, without the NUL; force (N) and torque (N m): tuples of 3
    floats, in that frame. None if malformed.
    """
    header = _stamp_and_frame_id(data)
    if header is None:
        return None
    order, body, _, _, frame_id, offset = header
    offset += -offset % 8
    if offset + _WRENCH[order].size > len(body):
        return None
    components = _WRENCH[order].unpack_from(body, offset)
    return frame_id, components[:3], components[3:]


def decode_ackermann_drive_stamped(data):
    """
    Return (sec, nanosec, drive.steering_angle) of a serialised AckermannDriveStamped.

    ackermann_msgs/msg/AckermannDriveStamped: the header stamp, and the steering angle, rad, the
    float32 as a float (the yaw of a virtual wheel: a road-wheel or bicycle angle, positive
    left); the other fields of the drive are checked to be in the data and not returned. None if
    malformed.
    """
    header = _stamp_and_frame_id(data)
    if header is None:
        return None
    order, body, sec, nanosec, _, offset = header   # frame_id, not used
    offset += -offset % 4
    if offset + ACKERMANN_DRIVE_SIZE > len(body):
        return None
    return sec, nanosec, _FLOAT32[order].unpack_from(body, offset)[0]


def decode_string(data):
    """
    Return the UTF-8 bytes of a serialised std_msgs/msg/String, without its NUL; None if malformed.

    The bytes are returned as they are: whether they are UTF-8 text is the reader's to check.
    """
    order = BYTE_ORDERS.get(bytes(data[:2]))
    if order is None:
        return None
    try:
        (length,) = _UINT32[order].unpack_from(data, HEADER_SIZE)
    except struct.error:
        return None
    start = HEADER_SIZE + 4
    if start + length > len(data):
        return None
    # The length counts the NUL; Fast CDR reads a length of 0 as ''.
    return bytes(data[start:start + length - 1]) if length else b''
