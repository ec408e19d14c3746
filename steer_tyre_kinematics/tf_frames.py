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
The steered wheel in TF: its frames and the transforms between them, without rclpy.

Per wheel two transforms: from frame C (``frame_id``) to W (the wheel pose, child frame
``child_frame_id``), and from W to the tyre contact frame ``<child_frame_id>_contact``
(kinematics.contact_frame). The node sends them as one tf2_msgs/msg/TFMessage per input
(tf_publisher.TfPublisher with messages.tf_message_encoder), the bag tool writes them in bulk
(bag.cdr.cdr_tf_message); a node of several wheels (the axle node) concatenates their frames
and transforms into one message, under one frame_id, and checks them with
wheels_frames_problem.
"""

from .kinematics import contact_frame
from .parameters import is_utf8

CONTACT_FRAME_SUFFIX = '_contact'


def contact_frame_id(child_frame_id):
    """Return the TF frame id of the contact frame of the wheel frame child_frame_id."""
    return child_frame_id + CONTACT_FRAME_SUFFIX


def wheel_frames(frame_id, child_frame_id):
    """Return the (parent, child) frame ids of a wheel's transforms: C -> W, W -> contact."""
    return ((frame_id, child_frame_id), (child_frame_id, contact_frame_id(child_frame_id)))


def wheel_transforms(state):
    """
    Return the (translation, rotation) of each transform of wheel_frames, of a WheelState.

    C -> W: the wheel centre (m) and orientation (x, y, z, w) of the wheel pose; W -> contact
    frame: kinematics.contact_frame. Tuples of floats for a solve_float state, arrays for an
    array state (one transform per angle).
    """
    return ((state.wheel_center, state.quaternion), contact_frame(state))


def frames_problem(frame_id, child_frame_id, child_name):
    """
    Return why tf2 would not take wheel_frames(frame_id, child_frame_id), or None if it would.

    Frame ids must be non-empty and not start with '/', and no transform may lead from a frame
    to itself or back to frame_id. child_name names the setting of child_frame_id in the reason
    ('--tf', 'tf_child_frame'); frame_id is the parameter of that name.
    """
    for name, frame in ((f'{child_name} {child_frame_id!r}', child_frame_id),
                        (f'frame_id {frame_id!r} (the parent frame of {child_name})', frame_id)):
        if not frame:
            return f'{name}: tf2 frame ids cannot be empty'
        if frame.startswith('/'):
            return f"{name}: tf2 frame ids cannot start with '/'"
        if not is_utf8(frame):
            return f'{name}: frame ids must be UTF-8 text'
    if child_frame_id == frame_id:
        return (f'{child_name} {child_frame_id!r} is frame_id: tf2 ignores a transform from a '
                'frame to itself')
    if contact_frame_id(child_frame_id) == frame_id:
        return (f'{child_name} {child_frame_id!r}: its contact frame '
                f'{contact_frame_id(child_frame_id)!r} is frame_id, a loop in the TF tree')
    return None


def wheels_frames_problem(frame_id, children):
    """
    Return why tf2 would not take the frames of several wheels under frame_id, or None.

    children: (child_name, child_frame_id) of each wheel with TF, child_name the setting of its
    child frame ('left.tf_child_frame'). Each wheel's frames as frames_problem says; and no
    frame of a wheel (its child frame, its contact frame) may be one of another wheel's: a TF
    frame has one parent.
    """
    owners = {}
    for child_name, child_frame_id in children:
        problem = frames_problem(frame_id, child_frame_id, child_name)
        if problem:
            return problem
        for frame in (child_frame_id, contact_frame_id(child_frame_id)):
            if frame in owners:
                other_name, other_frame_id = owners[frame]
                return (f'{child_name} {child_frame_id!r} collides with {other_name} '
                        f'{other_frame_id!r}: both give frame {frame!r} a parent, and a TF '
                        'frame has one')
            owners[frame] = (child_name, child_frame_id)
    return None
