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


"""The axle node's /tf: both wheels' poses and tyre contact frames, one TFMessage per input."""

import math

from builtin_interfaces.msg import Time
import numpy as np
import pytest
from ros_harness import AXLE
from ros_harness import NodeProcess
from ros_harness import RosClient
from steer_tyre_kinematics.axle import SIDES
from steer_tyre_kinematics.parameters import AXLE_DEFAULTS
from steer_tyre_kinematics.parameters import axle_from_parameters
from steer_tyre_kinematics.parameters import AXLE_PARAMETERS
from test_axle_node import assert_axle_outputs_match
from test_axle_node import input_theta
from test_axle_node import reconfigure
from test_node_tf import ask
from test_node_tf import node_with_tf
from test_node_tf import tf_publishers_in
from test_node_tf import transform_of
from test_tf_frames import compose

NAMESPACE = '/tf_axle'
FRAME_ID = 'tf_axle'
CHILDREN = {'left': 'front_left_wheel', 'right': 'front_right_wheel'}
PARAMETERS = {'frame_id': FRAME_ID, 'diagnostics_period': 0.0,
              **{f'{side}.tf_child_frame': child for side, child in CHILDREN.items()}}


@pytest.fixture(scope='module')
def tf_axle():
    """Yield (process, client, /tf listener) of an axle node with both wheels' child frames."""
    with node_with_tf(NAMESPACE, PARAMETERS, AXLE, keep=lambda message: any(
            entry.header.frame_id == FRAME_ID for entry in message.transforms)) as node:
        yield node


def node_values(client):
    """Return the node's parameter values."""
    return client.get_parameters([spec.name for spec in AXLE_PARAMETERS])


def frames_of(message):
    """Return the (parent, child) frame ids of a TFMessage's transforms."""
    return [(entry.header.frame_id, entry.child_frame_id) for entry in message.transforms]


def assert_wheel_tf_matches(outputs, side, wheel, contact):
    """Check one wheel's two transforms against its wheel_pose, contact_point and psi outputs."""
    pose = outputs[f'{side}/wheel_pose'].pose
    assert transform_of(wheel) == (
        (pose.position.x, pose.position.y, pose.position.z),
        (pose.orientation.x, pose.orientation.y, pose.orientation.z, pose.orientation.w))
    translation, rotation = compose(transform_of(wheel), transform_of(contact))
    point = outputs[f'{side}/contact_point'].point
    np.testing.assert_allclose(translation, (point.x, point.y, point.z), rtol=0, atol=1e-12)
    np.testing.assert_allclose(rotation @ rotation.T, np.eye(3), rtol=0, atol=1e-12)
    psi = outputs[f'{side}/road_wheel_angle'].data
    np.testing.assert_allclose(rotation[:, 2], (0.0, 0.0, 1.0), rtol=0, atol=1e-12)
    np.testing.assert_allclose(rotation[:, 0], (math.cos(psi), math.sin(psi), 0.0),
                               rtol=0, atol=1e-12)
    np.testing.assert_allclose(rotation[:, 1], (-math.sin(psi), math.cos(psi), 0.0),
                               rtol=0, atol=1e-12)


def test_tf_composes_to_both_wheels_pose_and_contact_point(tf_axle):
    process, client, listener = tf_axle
    values = node_values(client)
    low, high = axle_from_parameters(values).reach
    for theta in np.linspace(0.95 * low, 0.95 * high, 7).tolist() + [0.3]:
        outputs, message = ask(client, listener, theta, values)
        assert_axle_outputs_match(outputs, values, theta)
        assert frames_of(message) == [
            pair for child in CHILDREN.values()
            for pair in ((FRAME_ID, child), (child, f'{child}_contact'))]
        # Stamped as the outputs.
        stamp = outputs['left/wheel_pose'].header.stamp
        assert all(entry.header.stamp == stamp for entry in message.transforms)
        for index, side in enumerate(SIDES):
            assert_wheel_tf_matches(outputs, side, *message.transforms[2 * index:2 * index + 2])
    assert (f'/tf ({FRAME_ID} -> front_left_wheel, front_left_wheel -> front_left_wheel_contact, '
            f'{FRAME_ID} -> front_right_wheel, front_right_wheel -> front_right_wheel_contact) '
            'per input') in process.stderr()
    assert 'Traceback' not in process.stderr()


def test_tf_of_an_ackermann_input_carries_its_header_stamp(tf_axle):
    process, client, listener = tf_axle
    try:
        values = reconfigure(process, client, {'input': 'ackermann'})
        listener.received.clear()
        stamp = Time(sec=777, nanosec=888)
        outputs, message = ask(client, listener, -0.2, values, stamp)
        assert_axle_outputs_match(outputs, values, input_theta(values, -0.2))
        assert all(entry.header.stamp == stamp for entry in message.transforms)
        for index, side in enumerate(SIDES):
            assert_wheel_tf_matches(outputs, side, *message.transforms[2 * index:2 * index + 2])
    finally:
        reconfigure(process, client, {'input': 'steering_wheel'})
        listener.received.clear()


def test_tf_frames_follow_parameter_changes_and_bad_frames_are_refused(tf_axle):
    process, client, listener = tf_axle
    values = node_values(client)
    names = ['frame_id', 'left.tf_child_frame', 'right.tf_child_frame']
    try:
        # One wheel only: its two transforms.
        (result,) = client.set_parameters({'left.tf_child_frame': ''})
        assert result.successful, result.reason
        _, message = ask(client, listener, 0.4, values)
        assert frames_of(message) == [(FRAME_ID, 'front_right_wheel'),
                                      ('front_right_wheel', 'front_right_wheel_contact')]
        # Swapped at once: accepted, though each alone would collide with the other.
        assert client.set_parameters_atomically({
            'left.tf_child_frame': 'front_right_wheel',
            'right.tf_child_frame': 'front_left_wheel'}).successful
        outputs, message = ask(client, listener, 0.4, values)
        assert frames_of(message)[::2] == [(FRAME_ID, 'front_right_wheel'),
                                           (FRAME_ID, 'front_left_wheel')]
        assert_wheel_tf_matches(outputs, 'left', *message.transforms[:2])
        before = client.get_parameters(names)
        for request, reason in [
                ({'left.tf_child_frame': '/hub'},
                 "left.tf_child_frame '/hub': tf2 frame ids cannot start with '/'"),
                ({'right.tf_child_frame': FRAME_ID},
                 f"right.tf_child_frame '{FRAME_ID}' is frame_id"),
                ({'right.tf_child_frame': 'front_right_wheel'},
                 "right.tf_child_frame 'front_right_wheel' collides with left.tf_child_frame "
                 "'front_right_wheel': both give frame 'front_right_wheel' a parent"),
                ({'right.tf_child_frame': 'front_right_wheel_contact'},
                 "right.tf_child_frame 'front_right_wheel_contact' collides with "
                 "left.tf_child_frame 'front_right_wheel'"),
                ({'left.tf_child_frame': 'front_left_wheel_contact'},
                 "right.tf_child_frame 'front_left_wheel' collides with left.tf_child_frame "
                 "'front_left_wheel_contact': both give frame 'front_left_wheel_contact'"),
                ({'frame_id': 'front_left_wheel'},
                 "right.tf_child_frame 'front_left_wheel' is frame_id"),
                ({'frame_id': 'front_right_wheel_contact'},
                 "left.tf_child_frame 'front_right_wheel': its contact frame "
                 "'front_right_wheel_contact' is frame_id"),
                ({'frame_id': ''},
                 "frame_id '' (the parent frame of left.tf_child_frame): tf2 frame ids cannot "
                 'be empty')]:
            (result,) = client.set_parameters(request)
            assert not result.successful
            assert reason in result.reason
            # All or none: a valid change beside it does not apply either.
            result = client.set_parameters_atomically(dict(request, track=1.55))
            assert not result.successful and reason in result.reason
        assert client.get_parameters(names + ['track']) == dict(before, track=values['track'])
        # Both emptied: no /tf.
        assert client.set_parameters_atomically({'left.tf_child_frame': '',
                                                 'right.tf_child_frame': ''}).successful
        assert client.spin_until(lambda: tf_publishers_in(client, NAMESPACE) == 0, 10.0)
        start = len(listener.received)
        client.publish_input(values, 0.1)
        client.collect(1)
        client.spin_for(0.3)
        assert len(listener.received) == start
    finally:
        assert client.set_parameters_atomically(
            {name: PARAMETERS[name] for name in names}).successful
        assert client.spin_until(lambda: tf_publishers_in(client, NAMESPACE) == 1, 10.0)
    _, message = ask(client, listener, 0.4, values)
    assert [child for _, child in frames_of(message)[::2]] == list(CHILDREN.values())
    assert 'Traceback' not in process.stderr()


def test_no_tf_by_default():
    assert all(AXLE_DEFAULTS[f'{side}.tf_child_frame'] == '' for side in SIDES)
    namespace = '/tf_axle_off'
    with NodeProcess(namespace=namespace, subject=AXLE) as process, \
            RosClient(namespace, subject=AXLE) as client:
        client.wait_for_node(process)
        assert tf_publishers_in(client, namespace) == 0
        assert '/tf (' not in process.stderr()
        assert process.stop() == 0
