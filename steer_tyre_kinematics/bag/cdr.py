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
CDR of the outputs and the steering input: whole numpy arrays of messages, little-endian.

Each encoder returns (n,) fixed-size numpy void messages byte-equal to rosbags' serialize_cdr;
ENCODERS has one per message type of interface.OUTPUTS and AXLE_OUTPUTS, all called as
encode(sec, nanosec, frame_id, *quantities); cdr_tf_message encodes the wheels' transforms as
/tf.
"""

import math

import numpy as np
from rosbags.typesys import get_typestore
from rosbags.typesys import Stores

from ..interface import AXLE_OUTPUTS
from ..interface import FLOAT64
from ..interface import OUTPUTS
from ..interface import POINT_STAMPED
from ..interface import POSE_STAMPED
from ..interface import STEERING_ANGLE_TYPE

TYPESTORE = get_typestore(Stores.ROS2_JAZZY)

# CDR encapsulation header of little-endian plain CDR (representation id 0x0001, options 0).
CDR_LE_HEADER = b'\x00\x01\x00\x00'
FLOAT64_CDR_SIZE = len(CDR_LE_HEADER) + 8


def _cdr_dtype(frame_id, value_count):
    """
    Return the packed numpy dtype of a stamped CDR message with value_count float64 fields.

    Layout: encapsulation header, Header (int32 sec, uint32 nanosec, string frame_id as uint32
    length with the NUL, bytes, NUL), padding to 8-byte alignment (counted after the
    encapsulation header), then the float64 values. frame_id: str.
    """
    encoded = frame_id.encode() + b'\x00'
    end_of_header = 4 + 4 + 4 + len(encoded)
    padding = -end_of_header % 8
    fields = [('encapsulation', 'V4'), ('sec', '<i4'), ('nanosec', '<u4'),
              ('frame_id_length', '<u4'), ('frame_id', f'S{len(encoded)}')]
    if padding:
        fields.append(('padding', f'V{padding}'))
    fields.append(('values', '<f8', (value_count,)))
    return np.dtype(fields), encoded


def _stamped_cdr(sec, nanosec, frame_id, values):
    """Return (n,) fixed-size void CDR messages: Header (sec, nanosec, frame_id), values (n, k)."""
    values = np.asarray(values, dtype=float)
    dtype, encoded = _cdr_dtype(frame_id, values.shape[1])
    messages = np.zeros(len(values), dtype)
    messages['encapsulation'] = np.void(CDR_LE_HEADER)
    messages['sec'] = sec
    messages['nanosec'] = nanosec
    messages['frame_id_length'] = len(encoded)
    messages['frame_id'] = encoded
    messages['values'] = values
    return messages.view(f'V{dtype.itemsize}')


def cdr_float64(values):
    """Return (n,) CDR std_msgs/msg/Float64 messages (numpy void, 12 bytes) of values (n,)."""
    messages = np.empty(len(values), [('encapsulation', 'V4'), ('data', '<f8')])
    messages['encapsulation'] = np.void(CDR_LE_HEADER)
    messages['data'] = values
    return messages.view(f'V{FLOAT64_CDR_SIZE}')


def cdr_point_stamped(sec, nanosec, frame_id, points):
    """Return (n,) CDR geometry_msgs/msg/PointStamped messages; points (n, 3), m."""
    return _stamped_cdr(sec, nanosec, frame_id, points)


def cdr_pose_stamped(sec, nanosec, frame_id, positions, orientations):
    """Return (n,) CDR geometry_msgs/msg/PoseStamped messages; positions (n, 3), m, xyzw (n, 4)."""
    return _stamped_cdr(sec, nanosec, frame_id, np.concatenate(
        (np.asarray(positions, dtype=float), np.asarray(orientations, dtype=float)), axis=1))


def _tf_message_dtype(frames):
    """
    Return the packed numpy dtype of a CDR tf2_msgs/msg/TFMessage of len(frames) transforms.

    Layout: encapsulation header, uint32 sequence length, then per TransformStamped: Header
    (int32 sec, uint32 nanosec, string frame_id), string child_frame_id aligned to 4, padding
    to 8-byte alignment, Transform (translation x, y, z, rotation x, y, z, w, float64). A string
    is a uint32 length counting its NUL, its UTF-8 bytes, a NUL; alignment is counted after the
    encapsulation header. frames: (frame_id, child_frame_id) per transform, str.
    """
    fields, offset = [('encapsulation', 'V4'), ('count', '<u4')], 4
    for index, names in enumerate(frames):
        fields += [(f'sec{index}', '<i4'), (f'nanosec{index}', '<u4')]
        offset += 8
        for name, text in zip(('frame_id', 'child_frame_id'), names):
            encoded = text.encode() + b'\x00'
            padding = -offset % 4
            if padding:
                fields.append((f'padding_{name}{index}', f'V{padding}'))
            fields += [(f'{name}_length{index}', '<u4'), (f'{name}{index}', f'S{len(encoded)}')]
            offset += padding + 4 + len(encoded)
        padding = -offset % 8
        if padding:
            fields.append((f'padding_transform{index}', f'V{padding}'))
        fields.append((f'values{index}', '<f8', (7,)))
        offset += padding + 7 * 8
    return np.dtype(fields)


def cdr_tf_message(sec, nanosec, frames, transforms):
    """
    Return (n,) CDR tf2_msgs/msg/TFMessage messages, each of len(frames) TransformStamped.

    Transform j of message i is from frames[j][0] to frames[j][1] (tf_frames.wheel_frames) at
    stamp (sec[i], nanosec[i]); transforms[j] = (positions (n, 3), m, orientations (n, 4), x,
    y, z, w), as tf_frames.wheel_transforms gives them for an array state.
    """
    dtype = _tf_message_dtype(frames)
    messages = np.zeros(len(sec), dtype)
    messages['encapsulation'] = np.void(CDR_LE_HEADER)
    messages['count'] = len(frames)
    for index, (names, (positions, orientations)) in enumerate(
            zip(frames, transforms, strict=True)):
        messages[f'sec{index}'] = sec
        messages[f'nanosec{index}'] = nanosec
        for name, text in zip(('frame_id', 'child_frame_id'), names):
            encoded = text.encode() + b'\x00'
            messages[f'{name}_length{index}'] = len(encoded)
            messages[f'{name}{index}'] = encoded
        messages[f'values{index}'][:, :3] = positions
        messages[f'values{index}'][:, 3:] = orientations
    return messages.view(f'V{dtype.itemsize}')


def decode_float64(raws):
    """
    Return (values, decodable) of CDR std_msgs/msg/Float64 messages raws (sequence of bytes).

    Little-endian 12-byte messages are read in bulk; any other (big-endian, padded) goes through
    rosbags' deserialiser. values: (n,) rad, NaN where not decodable (decodable False).
    """
    values = np.full(len(raws), math.nan)
    decodable = np.ones(len(raws), dtype=bool)
    fast = np.fromiter((len(raw) == FLOAT64_CDR_SIZE and raw[:4] == CDR_LE_HEADER
                        for raw in raws), dtype=bool, count=len(raws))
    if fast.any():
        joined = b''.join(raw for raw, is_fast in zip(raws, fast) if is_fast)
        values[fast] = np.frombuffer(joined, [('encapsulation', 'V4'), ('data', '<f8')])['data']
    for index in np.flatnonzero(~fast):
        try:
            values[index] = TYPESTORE.deserialize_cdr(raws[index], STEERING_ANGLE_TYPE).data
        except Exception:  # noqa: B902 rosbags raises any error on malformed bytes
            decodable[index] = False
    return values, decodable


ENCODERS = {
    FLOAT64: lambda sec, nanosec, frame_id, data: cdr_float64(data),
    POINT_STAMPED: cdr_point_stamped,
    POSE_STAMPED: cdr_pose_stamped,
}

_missing = sorted({output.msgtype for output in OUTPUTS + AXLE_OUTPUTS} - ENCODERS.keys())
if _missing:
    raise ImportError(f'interface outputs use message types without a CDR encoder: {_missing}')
