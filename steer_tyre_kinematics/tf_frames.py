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

With a URDF (robot_state_publisher publishing its links), a wheel's frame under the URDF is its
tyre contact frame alone, as a child of the knuckle link (the steering joint's child, which
turns with the steering and not with the spin): knuckle_mount and knuckle_contact_transform
give knuckle -> contact frame, urdf_frames_problem refuses a frame that is a link of the URDF.
"""

from typing import NamedTuple

import numpy as np

from .kinematics import contact_frame
from .kinematics import quaternion_product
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


class KnuckleMount(NamedTuple):
    """Frame W at zero steer in the knuckle link's frame: a constant of the wheel in the URDF."""

    translation: tuple
    """W's origin (the wheel centre) in the knuckle frame, m."""
    rotation: tuple
    """W's axes in the knuckle frame, as three rows."""
    quaternion: tuple
    """The same rotation as (x, y, z, w)."""


def quaternion_from_rotation(rotation):
    """Return (x, y, z, w), w >= 0, of a rotation matrix (Shepperd's method: any rotation)."""
    m = np.asarray(rotation, dtype=float)
    trace = np.trace(m)
    candidates = (trace, m[0, 0], m[1, 1], m[2, 2])
    largest = int(np.argmax(candidates))
    if largest == 0:
        w = 0.5 * np.sqrt(1.0 + trace)
        q = ((m[2, 1] - m[1, 2]) / (4 * w), (m[0, 2] - m[2, 0]) / (4 * w),
             (m[1, 0] - m[0, 1]) / (4 * w), w)
    else:
        i = largest - 1
        j, k = (i + 1) % 3, (i + 2) % 3
        v = [0.0, 0.0, 0.0]
        v[i] = 0.5 * np.sqrt(1.0 + m[i, i] - m[j, j] - m[k, k])
        v[j] = (m[j, i] + m[i, j]) / (4 * v[i])
        v[k] = (m[k, i] + m[i, k]) / (4 * v[i])
        q = (*v, (m[k, j] - m[j, k]) / (4 * v[i]))
    sign = -1.0 if q[3] < 0.0 else 1.0
    return tuple(sign * float(c) for c in q)


def knuckle_mount(knuckle_pose, wheel):
    """
    Return the KnuckleMount of a wheel: T_K_W0 = T_B_K(0)^-1 T_B_W(0).

    knuckle_pose: (translation, rotation rows) of the knuckle link in B at q = 0
    (urdf.UrdfWheel.knuckle_pose); wheel: its kinematics.PlacedKingpin or axle.AxleSide in B,
    whose origin is W's at delta = 0 (the wheel centre) and whose kingpin's mounting R0 (the
    static camber and toe; the identity for none) W's rotation then.
    """
    translation, rotation = (np.asarray(part, dtype=float) for part in knuckle_pose)
    mounting = wheel.kingpin.mounting
    mount = rotation.T @ (np.eye(3) if mounting is None else np.asarray(mounting.rotation))
    return KnuckleMount(
        tuple(float(c) for c in rotation.T @ (np.asarray(wheel.origin, dtype=float)
                                              - translation)),
        tuple(tuple(float(c) for c in row) for row in mount), quaternion_from_rotation(mount))


def knuckle_contact_transform(mount, state):
    """
    Return (translation, quaternion) of the tyre contact frame in the knuckle frame.

    state: the wheel's solve_float WheelState, positions in B. The knuckle turns with the wheel
    frame W about the kingpin line, T_B_K(q) = Rot(u, delta) T_B_K(0) as T_B_W(delta) =
    Rot(u, delta) T_B_W(0) (eqs. 4-5), so the exact transform T_B_K(q)^-1 (T, q_z(psi)) is
    T_K_W0 T_B_W(delta)^-1 (T, q_z(psi)): the constant mount composed with contact_frame(state).
    Floats, without numpy.
    """
    (t1, t2, t3), quaternion = contact_frame(state)
    (r11, r12, r13), (r21, r22, r23), (r31, r32, r33) = mount.rotation
    m1, m2, m3 = mount.translation
    x, y, z, w = quaternion_product(mount.quaternion, quaternion)
    if w < 0.0:
        x, y, z, w = -x, -y, -z, -w
    return ((m1 + r11 * t1 + r12 * t2 + r13 * t3, m2 + r21 * t1 + r22 * t2 + r23 * t3,
             m3 + r31 * t1 + r32 * t2 + r33 * t3), (x, y, z, w))


def default_contact_frame_id(wheel_link):
    """Return the TF frame id of a URDF wheel's contact frame without a configured name."""
    return wheel_link + CONTACT_FRAME_SUFFIX


def urdf_frames_problem(links, frames):
    """
    Return why the node must not publish these child frames beside a URDF's links, or None.

    links: the URDF's link names (robot_state_publisher publishes each); frames: (setting,
    frame id) of each child frame the node would publish ('contact_frame', 'tf_child_frame's
    contact frame', ...). A frame that is a link, or one given twice, would have two parents.
    """
    owners = {}
    for setting, frame in frames:
        if frame in links:
            return (f'{setting} {frame!r} collides with link {frame!r} of the URDF, which '
                    'robot_state_publisher publishes: a TF frame has one parent')
        if frame in owners:
            return (f'{setting} {frame!r} collides with {owners[frame]} {frame!r}: a TF frame '
                    'has one parent')
        owners[frame] = setting
    return None
