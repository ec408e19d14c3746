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


"""The wheel's TF: the contact frame's pose, the frames, their checks and the TFMessage encoder."""

import math

from geometry_msgs.msg import TransformStamped
import numpy as np
import pytest
from rclpy.serialization import deserialize_message
from rclpy.serialization import serialize_message
from rosbags.typesys import get_typestore
from rosbags.typesys import Stores
from steer_tyre_kinematics.kinematics import contact_frame
from steer_tyre_kinematics.kinematics import KingpinGeometry
from steer_tyre_kinematics.kinematics import PlacedKingpin
from steer_tyre_kinematics.kinematics import solve
from steer_tyre_kinematics.kinematics import solve_float
from steer_tyre_kinematics.messages import tf_message_encoder
from steer_tyre_kinematics.parameters import DEFAULTS
from steer_tyre_kinematics.parameters import geometry_from_parameters
from steer_tyre_kinematics.tf_frames import frames_problem
from steer_tyre_kinematics.tf_frames import knuckle_contact_transform
from steer_tyre_kinematics.tf_frames import knuckle_mount
from steer_tyre_kinematics.tf_frames import quaternion_from_rotation
from steer_tyre_kinematics.tf_frames import urdf_frames_problem
from steer_tyre_kinematics.tf_frames import wheel_frames
from steer_tyre_kinematics.tf_frames import wheel_transforms
from steer_tyre_kinematics.tf_frames import wheels_frames_problem
from steer_tyre_kinematics.urdf import wheel_from_urdf
from tf2_msgs.msg import TFMessage
from urdf_cases import base_link
from urdf_cases import car_urdf
from urdf_cases import CASES
from urdf_cases import link_pose
from urdf_cases import parse
from urdf_cases import steering_joint

TYPESTORE = get_typestore(Stores.ROS2_JAZZY)
GEOMETRIES = [geometry_from_parameters(DEFAULTS), KingpinGeometry(0.2, -0.3, -0.05, 0.04, 0.35),
              KingpinGeometry(-1.0, 0.35, 0.1, -0.1, 0.5)]
ANGLES = np.linspace(-2.5, 2.5, 41)


def rotation_matrix(quaternion):
    """Return the 3x3 rotation of a unit quaternion (x, y, z, w)."""
    x, y, z, w = quaternion
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def compose(parent_to_middle, middle_to_child):
    """Return (translation, rotation matrix) of child in parent of two (translation, q)."""
    (t1, q1), (t2, q2) = parent_to_middle, middle_to_child
    r1 = rotation_matrix(q1)
    return np.asarray(t1) + r1 @ np.asarray(t2), r1 @ rotation_matrix(q2)


@pytest.mark.parametrize('geometry', GEOMETRIES)
def test_contact_frame_composes_to_t_with_z_up_and_x_at_psi(geometry):
    for delta in ANGLES:
        state = solve_float(geometry, float(delta))
        wheel, contact = wheel_transforms(state)
        translation, rotation = compose(wheel, contact)
        np.testing.assert_allclose(translation, state.contact_point, rtol=0, atol=1e-12)
        np.testing.assert_allclose(rotation @ rotation.T, np.eye(3), rtol=0, atol=1e-12)
        assert np.linalg.det(rotation) == pytest.approx(1.0, abs=1e-12)
        psi = state.road_wheel_angle
        np.testing.assert_allclose(rotation[:, 2], (0.0, 0.0, 1.0), rtol=0, atol=1e-12)
        np.testing.assert_allclose(rotation[:, 0], (math.cos(psi), math.sin(psi), 0.0),
                                   rtol=0, atol=1e-12)
        np.testing.assert_allclose(rotation[:, 1], np.cross(rotation[:, 2], rotation[:, 0]),
                                   rtol=0, atol=1e-12)
        assert contact[1][3] >= 0.0
        assert math.isclose(math.fsum(q * q for q in contact[1]), 1.0, abs_tol=1e-12)


@pytest.mark.parametrize('geometry', GEOMETRIES)
def test_contact_frame_of_arrays_is_the_float_one(geometry):
    translations, quaternions = contact_frame(solve(geometry, ANGLES.reshape(-1, 1)))
    assert translations.shape == (len(ANGLES), 1, 3)
    assert quaternions.shape == (len(ANGLES), 1, 4)
    for delta, translation, quaternion in zip(ANGLES, translations[:, 0], quaternions[:, 0]):
        expected = contact_frame(solve_float(geometry, float(delta)))
        np.testing.assert_allclose(translation, expected[0], rtol=0, atol=1e-15)
        np.testing.assert_allclose(quaternion, expected[1], rtol=0, atol=1e-15)
    # A float delta through solve gives 0-d fields and (3,), (4,) arrays.
    translation, quaternion = contact_frame(solve(geometry, 0.3))
    np.testing.assert_allclose(translation, contact_frame(solve_float(geometry, 0.3))[0],
                               rtol=0, atol=1e-15)
    assert quaternion.shape == (4,)


def test_contact_frame_of_a_non_finite_angle_is_nan():
    translation, quaternion = contact_frame(solve_float(GEOMETRIES[0], math.nan))
    assert all(math.isnan(value) for value in translation + quaternion)


def test_wheel_frames():
    assert wheel_frames('body', 'wheel') == (('body', 'wheel'), ('wheel', 'wheel_contact'))


FRAME_PROBLEMS = [
    ('body', '', "--tf '': tf2 frame ids cannot be empty"),
    ('body', '/w', "--tf '/w': tf2 frame ids cannot start with '/'"),
    ('', 'w', "frame_id '' (the parent frame of --tf): tf2 frame ids cannot be empty"),
    ('/b', 'w', "frame_id '/b' (the parent frame of --tf): tf2 frame ids cannot start with '/'"),
    ('w', 'w', "--tf 'w' is frame_id: tf2 ignores a transform from a frame to itself"),
    ('w_contact', 'w',
     "--tf 'w': its contact frame 'w_contact' is frame_id, a loop in the TF tree"),
    ('body', 'w\udcff', "--tf 'w\\udcff': frame ids must be UTF-8 text"),
]


@pytest.mark.parametrize('frame_id, child, expected', FRAME_PROBLEMS)
def test_frames_problem(frame_id, child, expected):
    assert frames_problem(frame_id, child, '--tf') == expected


@pytest.mark.parametrize('frame_id, child', [('body', 'wheel'), ('c', 'contact'),
                                             ('front_left/body', 'front_left/wheel')])
def test_frames_without_problem(frame_id, child):
    assert frames_problem(frame_id, child, 'tf_child_frame') is None


@pytest.mark.parametrize('left, right, expected', [
    ('fl', 'fr', None), ('fl', '', None), ('', 'fr', None), ('', '', None),
    ('fl_contact_contact', 'fl', None),
    ('w', 'w', "R 'w' collides with L 'w': both give frame 'w' a parent, and a TF frame has one"),
    ('w', 'w_contact', "R 'w_contact' collides with L 'w': both give frame 'w_contact' a parent"),
    ('w_contact', 'w', "R 'w' collides with L 'w_contact': both give frame 'w_contact' a parent"),
    ('/w', 'w', "L '/w': tf2 frame ids cannot start with '/'"),
    ('w', 'axle', "R 'axle' is frame_id"),
])
def test_wheels_frames_problem(left, right, expected):
    children = [(name, child) for name, child in (('L', left), ('R', right)) if child]
    problem = wheels_frames_problem('axle', children)
    if expected is None:
        assert problem is None
    else:
        assert expected in problem


# Frame ids of 0 to 8 bytes give every padding before a string and before the transform.
NAMES = ['', 'a', 'ab', 'abc', 'abcd', 'abcde', 'abcdef', 'abcdefg', 'räder', '前輪']


def test_tf_message_encoder_gives_the_serialised_message():
    rng = np.random.default_rng(7)
    for count in (0, 1, 2, 4):
        for trial in range(30):
            frames = [tuple(rng.choice(NAMES, 2)) for _ in range(count)]
            transforms = [(tuple(rng.standard_normal(3)), tuple(rng.standard_normal(4)))
                          for _ in range(count)]
            sec, nanosec = int(rng.integers(-2**31, 2**31)), int(rng.integers(0, 10**9))
            encoded = tf_message_encoder(frames)(sec, nanosec, transforms)
            message = TFMessage()
            for (parent, child), (translation, rotation) in zip(frames, transforms):
                entry = TransformStamped(child_frame_id=child)
                entry.header.frame_id = parent
                entry.header.stamp.sec, entry.header.stamp.nanosec = sec, nanosec
                vector, quaternion = entry.transform.translation, entry.transform.rotation
                vector.x, vector.y, vector.z = translation
                quaternion.x, quaternion.y, quaternion.z, quaternion.w = rotation
                message.transforms.append(entry)
            # rclpy leaves its padding uninitialised: same length, same message; rosbags
            # writes zero padding as the encoder does, so its bytes are the encoder's.
            assert len(encoded) == len(serialize_message(message))
            assert deserialize_message(encoded, TFMessage) == message
            assert encoded == bytes(TYPESTORE.serialize_cdr(
                TYPESTORE.deserialize_cdr(encoded, 'tf2_msgs/msg/TFMessage'),
                'tf2_msgs/msg/TFMessage'))


def test_tf_message_encoder_needs_one_transform_per_frame_pair():
    encode = tf_message_encoder(wheel_frames('body', 'wheel'))
    with pytest.raises(ValueError):
        encode(0, 0, [((0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0))])


@pytest.mark.parametrize('rotation', [np.eye(3), np.diag([1.0, -1.0, -1.0]),
                                      np.diag([-1.0, 1.0, -1.0]), np.diag([-1.0, -1.0, 1.0]),
                                      rotation_matrix((0.6, -0.48, 0.64, 0.0)),
                                      rotation_matrix((0.1, 0.2, -0.3, 0.927362))])
def test_quaternion_from_rotation_of_any_rotation(rotation):
    """Shepperd's four branches: a trace, then each diagonal element the largest."""
    quaternion = quaternion_from_rotation(rotation)
    assert quaternion[3] >= 0.0
    np.testing.assert_allclose(rotation_matrix(quaternion), rotation, rtol=0, atol=1e-6)


@pytest.mark.parametrize('case', sorted(CASES))
def test_knuckle_contact_frame_on_the_urdfs_knuckle_lands_on_t(case):
    """T_B_K(q) (the URDF's own FK) times knuckle -> contact is (T, q_z(psi)), to 1e-12."""
    car = CASES[case]
    text, joint, base = car_urdf(car), steering_joint(car, 'left'), base_link(car)
    robot, wheel = parse(text), wheel_from_urdf(text, joint)
    placed = PlacedKingpin(wheel.geometry, wheel.origin)
    mount = knuckle_mount(wheel.knuckle_pose, placed)
    for delta in (-0.5, -0.1, 0.0, 0.2, 0.55):
        state = solve_float(placed, delta)
        pose = np.linalg.solve(link_pose(robot, base), link_pose(
            robot, wheel.knuckle_link, {joint: wheel.joint_sign * delta}))
        translation, rotation = compose((pose[:3, 3], quaternion_from_rotation(pose[:3, :3])),
                                        knuckle_contact_transform(mount, state))
        np.testing.assert_allclose(translation, state.contact_point, rtol=0, atol=1e-12)
        psi = state.road_wheel_angle
        np.testing.assert_allclose(rotation, [[math.cos(psi), -math.sin(psi), 0.0],
                                              [math.sin(psi), math.cos(psi), 0.0],
                                              [0.0, 0.0, 1.0]], rtol=0, atol=1e-12)


def test_urdf_frames_problem_names_both():
    links = frozenset({'base_link', 'wheel'})
    assert urdf_frames_problem(links, [('contact_frame', 'wheel_contact')]) is None
    assert urdf_frames_problem(links, [('contact_frame', 'wheel')]).startswith(
        "contact_frame 'wheel' collides with link 'wheel' of the URDF")
    assert urdf_frames_problem(links, [('left.contact_frame', 'c'), ('right.contact_frame', 'c')]
                               ) == ("right.contact_frame 'c' collides with left.contact_frame "
                                     "'c': a TF frame has one parent")
