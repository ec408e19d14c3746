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

"""The CDR encoder of tf2_msgs/msg/TFMessage against rosbags' serialize_cdr."""

import numpy as np
import pytest
from steer_tyre_kinematics.bag import cdr
from test_bag import special_floats
from test_bag import TYPESTORE

TF_MESSAGE = 'tf2_msgs/msg/TFMessage'


def tf_message_cdr(sec, nanosec, frame_id, child_frame_id, position, orientation):
    """Return tf2_msgs/msg/TFMessage of one TransformStamped as rosbags serialises it."""
    types = TYPESTORE.types
    header = types['std_msgs/msg/Header'](
        stamp=types['builtin_interfaces/msg/Time'](sec=int(sec), nanosec=int(nanosec)),
        frame_id=frame_id)
    transform = types['geometry_msgs/msg/Transform'](
        translation=types['geometry_msgs/msg/Vector3'](*map(float, position)),
        rotation=types['geometry_msgs/msg/Quaternion'](*map(float, orientation)))
    message = types[TF_MESSAGE](transforms=[types['geometry_msgs/msg/TransformStamped'](
        header=header, child_frame_id=child_frame_id, transform=transform)])
    return bytes(TYPESTORE.serialize_cdr(message, TF_MESSAGE))


# --- The encoder against rosbags ----------------------------------------------------------------

# frame_id of 0 to 3 bytes gives each of the 4 paddings before child_frame_id, child_frame_id of
# 0 to 7 bytes then each of the 8 before the transform; then multi-byte UTF-8 and longer names.
FRAME_PAIRS = [(frame_id, child) for frame_id in ('', 'c', 'ab', 'abc')
               for child in ('', 'w', 'wh', 'whe', 'whee', 'wheel', 'wheel_', 'wheel_l')] + [
    ('wheel_body', 'wheel'), ('räder', 'vorderrad_links'), ('車体', '前輪'),
    ('front_left/wheel_body', 'front_left/wheel'), ('ö', 'ü'), ('wheel_body', '')]


@pytest.mark.parametrize('frame_id, child_frame_id', FRAME_PAIRS)
def test_tf_message_cdr_is_rosbags_bytes(frame_id, child_frame_id):
    rng = np.random.default_rng(len(frame_id.encode()) * 16 + len(child_frame_id.encode()))
    count = 60
    sec = rng.integers(-2**31, 2**31, count)
    nanosec = rng.integers(0, 1_000_000_000, count)
    positions = special_floats(rng, 3 * count).reshape(count, 3)
    orientations = rng.standard_normal((count, 4))
    messages = cdr.cdr_tf_message(sec, nanosec, frame_id, child_frame_id, positions,
                                  orientations)
    assert messages.shape == (count,)
    for index in range(count):
        assert messages[index].tobytes() == tf_message_cdr(
            sec[index], nanosec[index], frame_id, child_frame_id, positions[index],
            orientations[index])
        (decoded,) = TYPESTORE.deserialize_cdr(messages[index].tobytes(), TF_MESSAGE).transforms
        assert (decoded.header.frame_id, decoded.child_frame_id) == (frame_id, child_frame_id)


def test_tf_message_cdr_of_no_messages():
    messages = cdr.cdr_tf_message(np.zeros(0, int), np.zeros(0, int), 'a', 'b', np.zeros((0, 3)),
                                  np.zeros((0, 4)))
    assert messages.shape == (0,)
    assert messages.dtype.itemsize == len(tf_message_cdr(0, 0, 'a', 'b', (0,) * 3, (0,) * 4))
