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
steer_tyre_bag --axle: the steered axle's outputs of recorded steering, read back with rosbags.

Expected values come from the core per float, axle.solve_axle and
interface.axle_quantity_values of a Python float (the node's path), with the tyre wrenches in
force by the node's rule written out here again; inputs are written with rosbags.
"""

from contextlib import redirect_stderr
from contextlib import redirect_stdout
import io
import math
import os
from pathlib import Path
import tempfile
import warnings

from hypothesis import given
from hypothesis import settings
from hypothesis import strategies as st
import numpy as np
import pytest
from rosbags.rosbag2 import Reader
from rosbags.rosbag2 import Writer
from steer_tyre_kinematics.axle import solve_axle
from steer_tyre_kinematics.axle import steering_wheel_angle_from_bicycle_angle
from steer_tyre_kinematics.bag import command
from steer_tyre_kinematics.bag import conversion
from steer_tyre_kinematics.bag import models
from steer_tyre_kinematics.interface import ACKERMANN_TYPE
from steer_tyre_kinematics.interface import AXLE_OUTPUTS
from steer_tyre_kinematics.interface import AXLE_QUANTITIES
from steer_tyre_kinematics.interface import axle_quantity_values
from steer_tyre_kinematics.interface import output_numbers
from steer_tyre_kinematics.messages import MESSAGE_TYPES
from steer_tyre_kinematics.parameters import AXLE_DEFAULTS
from steer_tyre_kinematics.parameters import axle_from_parameters
from steer_tyre_kinematics.tf_frames import wheel_frames
from steer_tyre_kinematics.tf_frames import wheel_transforms
from test_bag import bag_times
from test_bag import FLOAT64
from test_bag import float64_cdr
from test_bag import JOINT_STATE
from test_bag import joint_state_cdr
from test_bag import read_bag
from test_bag import run_cli
from test_bag import run_main
from test_bag import stamp_of
from test_bag import STORAGE_PLUGINS
from test_bag import TYPESTORE
from test_bag_ackermann import ackermann_bag
from test_bag_ackermann import ackermann_cdr
from test_bag_ackermann import TOPIC as ACKERMANN_TOPIC
from test_bag_fleet import cluster  # noqa: F401 the Dask fixture
from test_bag_tf import transform_of
from test_bag_wrench import WRENCH
from test_bag_wrench import wrench_cdr
from test_tf_frames import compose
import yaml

FRAME_ID = 'front_axle'
TF = '/tf'
MS = 1_000_000
# The params file of the agreement tests: other loads on each wheel, a shorter timeout.
PARAMETERS = {'left.vertical_load': 3500.0, 'right.vertical_load': 4700.0,
              'tyre_wrench_timeout': 0.05}
INPUT_TOPICS = {'steering_wheel': '/steering_wheel_angle', 'bicycle': '/bicycle_angle_cmd',
                'joint': '/joint_states'}
WRENCH_TOPICS = ('/left/tyre_wrench', '/right/tyre_wrench')


# --- Input bags and params files ----------------------------------------------------------------

def write_topics(path, storage, topics):
    """Write {topic: (type, [(bag time ns, CDR bytes)])} into a new rosbag2, by bag time."""
    with Writer(path, version=9, storage_plugin=STORAGE_PLUGINS[storage]) as writer:
        messages = []
        for topic, (msgtype, entries) in topics.items():
            connection = writer.add_connection(topic, msgtype, typestore=TYPESTORE)
            messages += [(timestamp, connection, raw) for timestamp, raw in entries]
        for timestamp, connection, raw in sorted(messages, key=lambda message: message[0]):
            writer.write(connection, timestamp, raw)
    return path


def params_file(path, **values):
    """Write an axle params file with values (dotted names) over the defaults; return path."""
    path.write_text(yaml.safe_dump({'/**': {'ros__parameters': values}}))
    return path


def axle_of(values):
    """Return the AxleGeometry and the parameter values of values over the defaults."""
    merged = {**AXLE_DEFAULTS, **values}
    return axle_from_parameters(merged), merged


def input_angles(axle, kind, count, seed):
    """Return count input angles (rad) of the input kind, a tenth beyond the reach, one NaN."""
    low, high = axle.bicycle_angle_reach if kind == 'bicycle' else axle.reach
    angles = np.random.default_rng(seed).uniform(1.1 * low, 1.1 * high, count)
    angles[3] = math.nan
    angles[5] = 0.0
    return angles


def input_messages(kind, angles, times):
    """Return [(bag time, CDR)] of the angles: Float64, or the joint 'steer' in JointStates."""
    if kind != 'joint':
        return [(t, float64_cdr(angle)) for t, angle in zip(times, angles)]
    return [(t, joint_state_cdr(['other', 'steer'], [9.0, angle], index, 7 * index))
            for index, (t, angle) in enumerate(zip(times, angles))]


def input_argv(kind):
    return {'steering_wheel': [], 'bicycle': ['--input', 'bicycle'],
            'joint': ['--joint', 'steer']}[kind]


# --- What the node would publish ----------------------------------------------------------------

def published_outputs(linkage, theta_is_input):
    """Return the axle outputs the node publishes: rack_force with a rack, theta if not input."""
    return [output for output in AXLE_OUTPUTS if output.published
            and not (output.topic == 'steering_wheel_angle' and theta_is_input)
            and not (output.topic == 'rack_force' and linkage == 'ackermann')]


def wrenches_in_force(times, wrenches, timeout_ns, load):
    """Return per bag time the (force, torque) the node applies: the latest valid, unexpired."""
    in_force = []
    for time in times:
        wrench = ((0.0, 0.0, load), None)
        for wrench_time, (force, torque, frame) in wrenches:
            if (wrench_time <= time and frame in ('', FRAME_ID)
                    and all(map(math.isfinite, (*force, *torque)))):
                expired = timeout_ns and time - wrench_time > timeout_ns
                wrench = ((0.0, 0.0, load), None) if expired else (force, torque)
        in_force.append(wrench)
    return in_force


def expected_values(axle, theta, wrenches):
    """Return the tuple over AXLE_QUANTITIES of the core at float theta under the wrenches."""
    return axle_quantity_values(axle, solve_axle(axle, float(theta)), wrenches)


def assert_axle_outputs(path, axle, outputs, thetas, times, stamps, wrenches, namespace=''):
    """
    Check the output bag: the outputs in table order per kept input, values to 1e-12.

    1e-12 absolute, and relative beyond 1: a rack force of 5 kN is only known to 1e-12 N
    within 2 ulp. thetas: the steering-wheel angles, rad, of the kept inputs; times: their bag
    times, ns; stamps: the header (sec, nanosec) of each; wrenches: per input ((force, torque)
    left, the same right).
    """
    metadata, connections, messages = read_bag(path)
    topics = [f'{namespace}/{output.topic}' for output in outputs]
    tf = [c for c in connections if c.topic == TF]
    assert [(c.topic, c.msgtype) for c in connections if c.topic != TF] == [
        (topic, output.msgtype) for topic, output in zip(topics, outputs)]
    assert [c.msgcount for c in connections] == [len(thetas)] * len(connections)
    messages = [(topic, t, message) for topic, t, message in messages if topic != TF]
    assert [(topic, t) for topic, t, _ in messages] == [
        (topic, t) for t in times for topic in topics]
    count = len(outputs)
    for index, (theta, stamp) in enumerate(zip(thetas, stamps)):
        values = expected_values(axle, theta, wrenches[index])
        row = [message for _, _, message in messages[count * index:count * (index + 1)]]
        for output, message in zip(outputs, row, strict=True):
            np.testing.assert_allclose(
                MESSAGE_TYPES[output.msgtype].read(message),
                output_numbers(output, values, quantities=AXLE_QUANTITIES), rtol=1e-12,
                atol=1e-12, err_msg=output.topic)
            if hasattr(message, 'header'):
                assert (message.header.stamp.sec, message.header.stamp.nanosec) == stamp
                assert message.header.frame_id == FRAME_ID
    return metadata, tf


# --- Agreement with the core ------------------------------------------------------------------

@pytest.mark.parametrize('storage', sorted(STORAGE_PLUGINS))
@pytest.mark.parametrize('linkage', ['rack', 'ackermann'])
@pytest.mark.parametrize('kind', sorted(INPUT_TOPICS))
def test_axle_bag_agrees_with_the_core(tmp_path, capsys, storage, linkage, kind):
    axle, values = axle_of({**PARAMETERS, 'linkage': linkage})
    angles = input_angles(axle, kind, 160, seed=len(kind) + len(linkage))
    times = bag_times(len(angles))
    write_topics(tmp_path / 'in', storage,
                 {INPUT_TOPICS[kind]: (JOINT_STATE if kind == 'joint' else FLOAT64,
                                       input_messages(kind, angles, times))})
    params = params_file(tmp_path / 'axle.yaml', **PARAMETERS, linkage=linkage)

    status, out, err = run_main([tmp_path / 'in', tmp_path / 'out', '--axle', params,
                                 '--storage', storage, *input_argv(kind)], capsys)

    assert (status, err) == (0, '')
    thetas = (steering_wheel_angle_from_bicycle_angle(axle, angles) if kind == 'bicycle'
              else np.where((angles >= axle.reach[0]) & (angles <= axle.reach[1]), angles,
                            math.nan))
    kept = [index for index, theta in enumerate(thetas) if math.isfinite(theta)]
    unreachable = len(angles) - len(kept) - 1
    assert 0 < unreachable < len(angles) // 5
    stamps = [stamp_of(times[i]) if kind != 'joint' else
              ((i, 7 * i) if i else stamp_of(times[i])) for i in kept]
    static = tuple(((0.0, 0.0, values[f'{side}.vertical_load']), None)
                   for side in ('left', 'right'))
    outputs = published_outputs(linkage, kind == 'steering_wheel')
    metadata, _ = assert_axle_outputs(tmp_path / 'out', axle, outputs, thetas[kept],
                                      [times[i] for i in kept], stamps, [static] * len(kept))
    assert metadata['storage_identifier'] == storage
    reason = (models.SKIP_BICYCLE_UNREACHABLE if kind == 'bicycle'
              else models.SKIP_STEERING_WHEEL_UNREACHABLE)
    assert (f'skipped {unreachable + 1} (1 {conversion.SKIP_NON_FINITE}, {unreachable} '
            f'{reason})') in out
    assert f'wrote {len(outputs) * len(kept)} ({len(kept)} on each of /' in out
    assert sorted(os.listdir(tmp_path)) == ['axle.yaml', 'in', 'out']


def test_the_ackermann_percentage_is_no_topic_and_both_wheels_are_in_frame_a(tmp_path, capsys):
    """The sweep-only column is not written; the left wheel is at +track/2, the right at -."""
    write_topics(tmp_path / 'in', 'mcap', {'/steering_wheel_angle': (FLOAT64, [
        (t, float64_cdr(0.0)) for t in bag_times(1)])})
    assert run_main([tmp_path / 'in', tmp_path / 'out', '--axle',
                     params_file(tmp_path / 'axle.yaml')], capsys)[0] == 0
    _, connections, messages = read_bag(tmp_path / 'out')
    assert '/ackermann_percentage' not in [c.topic for c in connections]
    poses = {topic: message.pose.position.y for topic, _, message in messages
             if topic.endswith('wheel_pose')}
    assert poses == pytest.approx({'/left/wheel_pose': AXLE_DEFAULTS['track'] / 2,
                                   '/right/wheel_pose': -AXLE_DEFAULTS['track'] / 2})


@pytest.mark.parametrize('storage', sorted(STORAGE_PLUGINS))
@pytest.mark.parametrize('linkage', ['rack', 'ackermann'])
def test_ackermann_drive_is_the_bicycle_angle(tmp_path, capsys, storage, linkage):
    """
    An AckermannDriveStamped --topic: drive.steering_angle is psi_b, whatever input says.

    The outputs are those of the equal Float64 bicycle angle (the float32 field's value), with
    the header stamp when non-zero; unreachable and non-finite angles skipped and counted.
    """
    axle, _ = axle_of({'linkage': linkage})
    angles = input_angles(axle, 'bicycle', 90, seed=len(linkage))
    psi_b = angles.astype(np.float32).astype(float)
    times = bag_times(len(angles))
    header_stamps = [(100 + index, 7 * index) if index % 3 == 0 else (0, 0)
                     for index in range(len(angles))]
    ackermann_bag(tmp_path / 'in', [(t, ackermann_cdr(float(angle), *stamp)) for t, angle, stamp
                                    in zip(times, psi_b, header_stamps)], storage)
    params = params_file(tmp_path / 'axle.yaml', linkage=linkage)

    status, out, err = run_main([tmp_path / 'in', tmp_path / 'out', '--axle', params,
                                 '--topic', ACKERMANN_TOPIC, '--storage', storage], capsys)

    assert (status, err) == (0, '')
    thetas = steering_wheel_angle_from_bicycle_angle(axle, psi_b)
    kept = [index for index, theta in enumerate(thetas) if math.isfinite(theta)]
    unreachable = len(angles) - len(kept) - 1
    assert 0 < unreachable < len(angles) // 5
    stamps = [header_stamps[i] if header_stamps[i] != (0, 0) else stamp_of(times[i])
              for i in kept]
    static = tuple(((0.0, 0.0, AXLE_DEFAULTS[f'{side}.vertical_load']), None)
                   for side in ('left', 'right'))
    outputs = published_outputs(linkage, False)
    assert_axle_outputs(tmp_path / 'out', axle, outputs, thetas[kept], [times[i] for i in kept],
                        stamps, [static] * len(kept))
    assert (f'skipped {unreachable + 1} (1 {conversion.SKIP_NON_FINITE}, {unreachable} '
            f'{models.SKIP_BICYCLE_UNREACHABLE})') in out
    assert (f'{ACKERMANN_TOPIC} is {ACKERMANN_TYPE}: its drive.steering_angle is the bicycle '
            'angle psi_b, solved into the steering-wheel angle theta.') in out
    # The same numbers as the Float64 bicycle angles through --input bicycle.
    write_topics(tmp_path / 'float', storage, {
        '/bicycle_angle_cmd': (FLOAT64, input_messages('bicycle', psi_b, times))})
    assert run_main([tmp_path / 'float', tmp_path / 'float_out', '--axle', params, '--input',
                     'bicycle', '--storage', storage], capsys)[0] == 0
    assert_same_outputs(tmp_path / 'out', tmp_path / 'float_out')


def assert_same_outputs(path, other):
    """Assert that two output bags have the same topics and messages, time and numbers."""
    _, connections, messages = read_bag(path)
    _, other_connections, other_messages = read_bag(other)
    assert [(c.topic, c.msgtype) for c in connections] == [
        (c.topic, c.msgtype) for c in other_connections]
    assert [(topic, t) for topic, t, _ in messages] == [
        (topic, t) for topic, t, _ in other_messages]
    types = {c.topic: c.msgtype for c in connections}
    for (topic, _, message), (_, _, other_message) in zip(messages, other_messages):
        read = MESSAGE_TYPES[types[topic]].read
        np.testing.assert_array_equal(read(message), read(other_message), err_msg=topic)


def test_input_ackermann_is_the_nodes(tmp_path, capsys):
    """
    With input ackermann the tool reads the node's /ackermann_cmd, and a joint as psi_b.

    Without --topic the tool reads AckermannDriveStamped on /ackermann_cmd, as the node with
    input ackermann subscribes to it; with --joint the position is the bicycle angle, as the
    node's for every input but steering_wheel. Each gives the outputs of input bicycle.
    """
    axle, _ = axle_of({})
    psi_b = input_angles(axle, 'bicycle', 40, seed=7).astype(np.float32).astype(float)
    times = bag_times(len(psi_b))
    ackermann_bag(tmp_path / 'drive', [(t, ackermann_cdr(angle)) for t, angle in
                                       zip(times, psi_b)])
    write_topics(tmp_path / 'joint', 'mcap', {
        '/joint_states': (JOINT_STATE, input_messages('joint', psi_b, times))})
    ackermann = params_file(tmp_path / 'ackermann.yaml', input='ackermann')
    bicycle = params_file(tmp_path / 'bicycle.yaml', input='bicycle')
    for name, argv in (('drive', []), ('joint', ['--joint', 'steer'])):
        for params in (ackermann, bicycle):
            topic = ['--topic', ACKERMANN_TOPIC] if params == bicycle and name == 'drive' else []
            status, out, err = run_main([tmp_path / name, tmp_path / f'{name}_{params.stem}',
                                         '--axle', params, *topic, *argv], capsys)
            assert (status, err) == (0, ''), err
        assert_same_outputs(tmp_path / f'{name}_ackermann', tmp_path / f'{name}_bicycle')
    # psi_b taken for theta would have given other steering-wheel angles.
    _, _, messages = read_bag(tmp_path / 'joint_ackermann')
    thetas = [MESSAGE_TYPES[FLOAT64].read(message) for topic, _, message in messages
              if topic == '/steering_wheel_angle']
    kept = steering_wheel_angle_from_bicycle_angle(axle, psi_b)
    np.testing.assert_allclose(np.ravel(thetas), kept[np.isfinite(kept)], rtol=1e-12)


# --- Tyre wrenches -------------------------------------------------------------------------------

def wrench_series(rng, times, frame_every):
    """Return [(bag time, (force, torque, frame))]: valid ones, one in another frame, a NaN."""
    wrenches = []
    for index, time in enumerate(sorted(rng.choice(times[:len(times) // 2], 25, replace=False))):
        force = tuple(rng.normal(scale=2000.0, size=3))
        torque = tuple(rng.normal(scale=50.0, size=3))
        frame = 'other_frame' if index == frame_every else ('' if index % 2 else FRAME_ID)
        if index == 2 * frame_every:
            torque = (0.0, math.inf, 0.0)
        wrenches.append((int(time) + 3 * MS, (force, torque, frame)))
    return wrenches


@pytest.mark.parametrize('storage', sorted(STORAGE_PLUGINS))
@pytest.mark.parametrize('chunk', [conversion.CHUNK_MESSAGES, 37])
def test_each_wheels_wrenches_apply_by_bag_time(tmp_path, capsys, monkeypatch, storage, chunk):
    monkeypatch.setattr(conversion, 'CHUNK_MESSAGES', chunk)
    rng = np.random.default_rng(21)
    axle, values = axle_of(PARAMETERS)
    thetas = rng.uniform(0.9 * axle.reach[0], 0.9 * axle.reach[1], 250)
    times = bag_times(len(thetas), seed=8)
    wrenches = (wrench_series(rng, times, 5), wrench_series(rng, times, 7))
    # The left wheel's under a name of the user's; the right's on its default topic.
    wrench_topics = ('/wrenches/front_left', WRENCH_TOPICS[1])
    write_topics(tmp_path / 'in', storage, {
        '/steering_wheel_angle': (FLOAT64, [(t, float64_cdr(a)) for t, a in zip(times, thetas)]),
        **{topic: (WRENCH, [(t, wrench_cdr(*wrench)) for t, wrench in series])
           for topic, series in zip(wrench_topics, wrenches)}})

    status, out, err = run_main([tmp_path / 'in', tmp_path / 'out', '--axle',
                                 params_file(tmp_path / 'axle.yaml', **PARAMETERS),
                                 '--left-wrench-topic', wrench_topics[0]], capsys)

    assert (status, err) == (0, '')
    timeout_ns = round(PARAMETERS['tyre_wrench_timeout'] * 1e9)
    in_force = list(zip(*(wrenches_in_force(times, series, timeout_ns,
                                            values[f'{side}.vertical_load'])
                          for series, side in zip(wrenches, ('left', 'right')))))
    assert len({wrench for wrench, _ in in_force}) > 10   # wrenches and loads, left and right
    assert_axle_outputs(tmp_path / 'out', axle, published_outputs('rack', True), thetas, times,
                        [stamp_of(t) for t in times], in_force)
    for topic, series in zip(wrench_topics, wrenches):
        assert (f'Tyre wrenches on {topic}: applied {len(series) - 2} (each for 0.05 s; else '
                f'the vertical load') in out
        assert (f'ignored 2 (1 {conversion.IGNORE_FRAME}, 1 {conversion.IGNORE_NON_FINITE})'
                in out)


def test_one_wrench_topic_for_both_wheels_gives_each_its_wrenches(tmp_path, capsys):
    # As the node with both wheels' wrench topics remapped to one: each wheel takes each one.
    rng = np.random.default_rng(22)
    axle, values = axle_of(PARAMETERS)
    thetas = rng.uniform(0.9 * axle.reach[0], 0.9 * axle.reach[1], 120)
    times = bag_times(len(thetas), seed=9)
    series = wrench_series(rng, times, 5)
    write_topics(tmp_path / 'in', 'mcap', {
        '/steering_wheel_angle': (FLOAT64, [(t, float64_cdr(a)) for t, a in zip(times, thetas)]),
        '/w': (WRENCH, [(t, wrench_cdr(*wrench)) for t, wrench in series])})
    status, out, err = run_main([tmp_path / 'in', tmp_path / 'out', '--axle',
                                 params_file(tmp_path / 'axle.yaml', **PARAMETERS),
                                 '--left-wrench-topic', '/w', '--right-wrench-topic', '/w'],
                                capsys)
    assert (status, err) == (0, '')
    timeout_ns = round(PARAMETERS['tyre_wrench_timeout'] * 1e9)
    in_force = list(zip(*(wrenches_in_force(times, series, timeout_ns,
                                            values[f'{side}.vertical_load'])
                          for side in ('left', 'right'))))
    assert_axle_outputs(tmp_path / 'out', axle, published_outputs('rack', True), thetas, times,
                        [stamp_of(t) for t in times], in_force)
    assert out.count(f'Tyre wrenches on /w: applied {len(series) - 2} ') == 2


def test_a_wrench_topic_of_another_type_is_one_line(tmp_path, capsys):
    write_topics(tmp_path / 'in', 'mcap', {
        '/steering_wheel_angle': (FLOAT64, [(1, float64_cdr(0.1))]),
        WRENCH_TOPICS[1]: (FLOAT64, [(2, float64_cdr(3.0))])})
    status, out, err = run_main([tmp_path / 'in', tmp_path / 'out', '--axle',
                                 params_file(tmp_path / 'axle.yaml')], capsys)
    assert (status, out) == (1, '')
    assert err == (f'steer_tyre_bag: error: topic {WRENCH_TOPICS[1]} in {tmp_path / "in"} has '
                   f'type {FLOAT64}, expected {WRENCH}\n')
    assert sorted(os.listdir(tmp_path)) == ['axle.yaml', 'in']


# --- /tf --------------------------------------------------------------------------------------

@pytest.mark.parametrize('storage', sorted(STORAGE_PLUGINS))
def test_tf_carries_both_wheels_poses_and_contact_frames(tmp_path, capsys, storage):
    axle, _ = axle_of({})
    thetas = input_angles(axle, 'steering_wheel', 50, seed=4)
    thetas = thetas[np.isfinite(thetas) & (np.abs(thetas) <= axle.reach[1])]
    times = bag_times(len(thetas))
    write_topics(tmp_path / 'in', storage, {'/steering_wheel_angle': (FLOAT64, [
        (t, float64_cdr(a)) for t, a in zip(times, thetas)])})

    status, out, err = run_main([tmp_path / 'in', tmp_path / 'out', '--axle',
                                 params_file(tmp_path / 'axle.yaml'), '--tf',
                                 'front_{side}_wheel', '--namespace', '/car'], capsys)

    assert (status, err) == (0, '')
    assert (f'Also wrote {len(thetas)} on /tf (tf2_msgs/msg/TFMessage), each the transforms '
            f"from '{FRAME_ID}' to 'front_left_wheel' (the wheel pose) and from "
            "'front_left_wheel' to 'front_left_wheel_contact' (the tyre contact frame), and "
            f"from '{FRAME_ID}' to 'front_right_wheel' (the wheel pose) and from "
            "'front_right_wheel' to 'front_right_wheel_contact' (the tyre contact "
            'frame).') in out
    static = tuple(((0.0, 0.0, AXLE_DEFAULTS[f'{side}.vertical_load']), None)
                   for side in ('left', 'right'))
    _, (tf,) = assert_axle_outputs(tmp_path / 'out', axle, published_outputs('rack', True),
                                   thetas, times, [stamp_of(t) for t in times],
                                   [static] * len(thetas), namespace='/car')
    assert tf.msgtype == 'tf2_msgs/msg/TFMessage'
    _, _, messages = read_bag(tmp_path / 'out')
    outputs = {(topic, t): message for topic, t, message in messages}
    transforms = [(t, message.transforms) for topic, t, message in messages if topic == TF]
    assert [t for t, _ in transforms] == times
    for (time, entries), theta in zip(transforms, thetas):
        assert [(entry.header.frame_id, entry.child_frame_id) for entry in entries] == [
            *wheel_frames(FRAME_ID, 'front_left_wheel'),
            *wheel_frames(FRAME_ID, 'front_right_wheel')]
        assert {(entry.header.stamp.sec, entry.header.stamp.nanosec)
                for entry in entries} == {stamp_of(time)}
        wheels = solve_axle(axle, float(theta)).wheels
        for side, wheel, (pose, contact) in zip(('left', 'right'), wheels,
                                                (entries[:2], entries[2:])):
            for entry, expected in zip((pose, contact), wheel_transforms(wheel)):
                for got, want in zip(transform_of(entry), expected):
                    np.testing.assert_allclose(got, want, rtol=0, atol=1e-12)
            # The wheel_pose output's numbers; C -> W -> contact frame lands on contact_point,
            # z up, x at that wheel's road_wheel_angle psi.
            wheel_pose = outputs[f'/car/{side}/wheel_pose', time].pose
            assert transform_of(pose) == (
                (wheel_pose.position.x, wheel_pose.position.y, wheel_pose.position.z),
                (wheel_pose.orientation.x, wheel_pose.orientation.y, wheel_pose.orientation.z,
                 wheel_pose.orientation.w))
            point = outputs[f'/car/{side}/contact_point', time].point
            psi = outputs[f'/car/{side}/road_wheel_angle', time].data
            translation, rotation = compose(transform_of(pose), transform_of(contact))
            np.testing.assert_allclose(translation, (point.x, point.y, point.z), rtol=0,
                                       atol=1e-12)
            np.testing.assert_allclose(rotation, [[math.cos(psi), -math.sin(psi), 0.0],
                                                  [math.sin(psi), math.cos(psi), 0.0],
                                                  [0.0, 0.0, 1.0]], rtol=0, atol=1e-12)


# --- Many bags -----------------------------------------------------------------------------------

@pytest.mark.parametrize('mode', ['jobs', 'scheduler'])
def test_a_fleet_of_axle_bags_is_each_bags_single_conversion(tmp_path, capsys, request, mode):
    """--jobs 2 (worker processes) or --scheduler (a Dask LocalCluster of test_bag_fleet)."""
    where = (['--jobs', '2'] if mode == 'jobs'
             else ['--scheduler', request.getfixturevalue('cluster').scheduler_address])
    axle, _ = axle_of({'linkage': 'ackermann'})
    params = params_file(tmp_path / 'axle.yaml', linkage='ackermann')
    inputs = []
    for index in range(3):
        angles = input_angles(axle, 'bicycle', 200 + index, seed=index)
        times = bag_times(len(angles), seed=index)
        inputs.append(write_topics(tmp_path / f'drive_{index}', 'mcap', {
            '/bicycle_angle_cmd': (FLOAT64, input_messages('bicycle', angles, times))}))
    options = ['--axle', params, '--input', 'bicycle', '--storage', 'sqlite3']

    status, out, err = run_main([*inputs, '--output-dir', tmp_path / 'fleet', *where, *options],
                                capsys)

    assert (status, err) == (0, '')
    assert out.splitlines()[-1].split()[:2] == ['total', f'{200 + 201 + 202:,}']
    for path in inputs:
        assert run_main([path, tmp_path / f'single_{path.name}', *options], capsys)[0] == 0
        with Reader(tmp_path / 'fleet' / path.name) as fleet, \
                Reader(tmp_path / f'single_{path.name}') as single:
            assert [(c.topic, c.msgtype) for c in fleet.connections] == [
                (c.topic, c.msgtype) for c in single.connections]
            assert '/steering_wheel_angle' in [c.topic for c in fleet.connections]
            assert '/rack_force' not in [c.topic for c in fleet.connections]
            assert [(c.topic, t, bytes(raw)) for c, t, raw in fleet.messages()] == [
                (c.topic, t, bytes(raw)) for c, t, raw in single.messages()]


# --- Bad arguments -------------------------------------------------------------------------------

def bad_axle_cases():
    """Yield (case id, params file text or None for none written, extra argv, expected text)."""
    yield 'missing file', None, [], 'cannot read params file'
    yield 'not YAML', '/**: {ros__parameters: [}', [], 'is not valid YAML'
    yield 'wrong type', '/**: {ros__parameters: {track: wide}}', [], 'track must be a double'
    yield 'nested out of range', '/**: {ros__parameters: {left: {caster_angle: 3.0}}}', [], (
        'left.caster_angle must be a double in [-1.5, 1.5] rad')
    yield 'zero tie rod', ('/**: {ros__parameters: {right: {tie_rod_inner: [0.1, -0.5, 0.0], '
                           'tie_rod_outer: [0.1, -0.5, 0.0]}}}'), [], (
        'right.tie_rod_inner and right.tie_rod_outer must be apart')
    yield 'bad linkage', '/**: {ros__parameters: {linkage: chain}}', [], (
        "linkage must be one of 'rack', 'ackermann'")
    yield 'bad input in the file', '/**: {ros__parameters: {input: wheel}}', [], (
        "input must be one of 'steering_wheel', 'bicycle', 'ackermann'")
    yield 'one tf frame for both wheels', '{}', ['--tf', 'wheel'], (
        "--tf 'wheel' names every wheel the same: put {side} in it")
    yield 'tf frame is frame_id', '{}', ['--tf', '{side}', '--frame-id', 'left'], (
        "--tf 'left' is frame_id")
    yield 'a contact frame is frame_id', '{}', ['--tf', '{side}', '--frame-id', 'right_contact'], (
        "--tf 'right': its contact frame 'right_contact' is frame_id, a loop in the TF tree")
    yield 'a mapping in itself', '/**: {ros__parameters: &a {left: {right: *a}}}', [], (
        'left.right holds a mapping that holds it (a YAML alias loop)')
    yield 'no such input topic', '{}', ['--input', 'bicycle'], (
        'has no topic /bicycle_angle_cmd (its topics: /steering_wheel_angle)')


BAD_AXLE_CASES = list(bad_axle_cases())


@pytest.mark.parametrize('text, argv, expected', [case[1:] for case in BAD_AXLE_CASES],
                         ids=[case[0] for case in BAD_AXLE_CASES])
def test_bad_axle_file_or_option_is_one_line_and_leaves_nothing(tmp_path, text, argv, expected):
    write_topics(tmp_path / 'in', 'mcap', {'/steering_wheel_angle': (FLOAT64, [
        (t, float64_cdr(0.1)) for t in bag_times(3)])})
    if text is not None:
        (tmp_path / 'axle.yaml').write_text(text)
    before = sorted(os.listdir(tmp_path))
    result = run_cli([tmp_path / 'in', tmp_path / 'out', '--axle', tmp_path / 'axle.yaml',
                      *argv])
    assert (result.returncode, result.stdout) == (1, '')
    assert len(result.stderr.splitlines()) == 1, result.stderr
    assert result.stderr.startswith('steer_tyre_bag: error: ')
    assert expected in result.stderr
    assert sorted(os.listdir(tmp_path)) == before


@pytest.mark.parametrize('argv, expected', [
    (['--axle', 'axle.yaml', '--input-angle', 'road_wheel'], '--input-angle is not an option '
                                                             'of the axle (--axle)'),
    (['--axle', 'axle.yaml', '--vertical-load', '10'], '--vertical-load is not an option'),
    (['--axle', 'axle.yaml', '--params-file', 'wheel.yaml'], '--params-file is not an option'),
    (['--axle', 'axle.yaml', '--wrench-topic', '/w'], '--wrench-topic is not an option'),
    (['--input', 'bicycle'], '--input is not an option of the wheel (without --axle)'),
    (['--left-wrench-topic', '/w'], '--left-wrench-topic is not an option of the wheel'),
    (['--axle', 'axle.yaml', '--input', 'rack'], "argument --input: invalid choice: 'rack'"),
])
def test_options_of_the_other_model_are_usage_errors(tmp_path, argv, expected):
    result = run_cli(['in', 'out', *argv], cwd=tmp_path)
    assert (result.returncode, result.stdout) == (2, '')
    assert len(result.stderr.splitlines()) == 1, result.stderr
    assert expected in result.stderr
    assert os.listdir(tmp_path) == []


# --- Damaged inputs ------------------------------------------------------------------------------

def run_quietly(argv):
    """Run command.main in-process; return (exit status, stdout, stderr), warnings included."""
    out, err = io.StringIO(), io.StringIO()
    with redirect_stdout(out), redirect_stderr(err), \
            warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter('always')
        status = command.main([str(argument) for argument in argv])
    return status, out.getvalue(), err.getvalue() + ''.join(
        f'{warning.category.__name__}: {warning.message}\n' for warning in caught)


def expected_from_rosbags(bag, axle, values, kind):
    """
    Return (thetas, times, wrenches in force) of what rosbags decodes from bag.

    Decoded with rosbags' deserialize_cdr, not the tool's decoders; non-finite and unreachable
    angles skipped, each wheel's latest valid wrench at or before applied, unexpired.
    """
    timeout_ns = round(values['tyre_wrench_timeout'] * 1e9)
    static = [((0.0, 0.0, values[f'{side}.vertical_load']), None) for side in ('left', 'right')]
    latest = [None, None]
    thetas, times, in_force = [], [], []
    with Reader(bag) as reader:
        for connection, timestamp, raw in reader.messages():
            try:
                message = TYPESTORE.deserialize_cdr(raw, connection.msgtype)
            except Exception:  # noqa: B902 rosbags raises any error on malformed bytes
                continue
            if connection.topic in WRENCH_TOPICS:
                force, torque = message.wrench.force, message.wrench.torque
                vectors = ((force.x, force.y, force.z), (torque.x, torque.y, torque.z))
                if (message.header.frame_id in ('', FRAME_ID)
                        and all(map(math.isfinite, vectors[0] + vectors[1]))):
                    latest[WRENCH_TOPICS.index(connection.topic)] = (timestamp, vectors)
                continue
            angle = message.data
            theta = (steering_wheel_angle_from_bicycle_angle(axle, angle) if kind == 'bicycle'
                     else angle if axle.reach[0] <= angle <= axle.reach[1] else math.nan)
            if math.isfinite(theta):
                thetas.append(theta)
                times.append(timestamp)
                in_force.append(tuple(
                    static[side] if wrench is None or timestamp - wrench[0] > timeout_ns
                    else wrench[1] for side, wrench in enumerate(latest)))
    return thetas, times, in_force


@pytest.mark.parametrize('storage', sorted(STORAGE_PLUGINS))
@settings(max_examples=max(1, settings.default.max_examples // 20), deadline=None)
@given(payloads=st.lists(st.binary(max_size=80), min_size=1, max_size=20),
       on=st.sampled_from(['input'] + list(WRENCH_TOPICS)),
       kind=st.sampled_from(['steering_wheel', 'bicycle']),
       angles=st.lists(st.floats(allow_nan=True, allow_infinity=True, width=64), min_size=1,
                       max_size=20))
def test_random_bytes_and_any_double_on_the_axle_inputs(storage, payloads, on, kind, angles):
    """
    Random bytes on the input or one wheel's wrench topic, any double as theta or psi_b.

    Each run ends with exit 0 and what the core gives for what rosbags decodes, or exit 1 with
    one line and nothing left: never a crash or a hang of the bicycle angle's inverse.
    """
    axle, values = axle_of({})
    input_topic = INPUT_TOPICS[kind]
    times = bag_times(len(payloads) + len(angles) + 1, seed=len(payloads))
    angle_times, payload_times = times[:len(angles)], times[len(angles):-1]
    wrench_topic = WRENCH_TOPICS[0] if on == 'input' else on
    steering = [(t, float64_cdr(a)) for t, a in zip(angle_times, angles)]
    topics = {input_topic: (FLOAT64, steering),
              wrench_topic: (WRENCH, [(times[-1], wrench_cdr((1.0, 2.0, 3.0), (0.0,) * 3))])}
    topics[input_topic if on == 'input' else on][1].extend(zip(payload_times, payloads))
    with tempfile.TemporaryDirectory() as work:
        work = Path(work)
        write_topics(work / 'in', storage, topics)
        status, out, err = run_quietly([work / 'in', work / 'out', '--axle',
                                        params_file(work / 'axle.yaml'), *input_argv(kind)])
        assert 'Traceback' not in err
        if status == 0:
            assert err == ''
            thetas, stamps_at, in_force = expected_from_rosbags(work / 'in', axle, values, kind)
            assert_axle_outputs(work / 'out', axle, published_outputs('rack', kind != 'bicycle'),
                                thetas, stamps_at, [stamp_of(t) for t in stamps_at], in_force)
        else:
            assert (status, out) == (1, '')
            assert len(err.splitlines()) == 1 and err.startswith('steer_tyre_bag: error: ')
            assert sorted(os.listdir(work)) == ['axle.yaml', 'in']


@pytest.mark.parametrize('payload, reason', [
    (b'', conversion.SKIP_UNDECODABLE),
    (b'\x00\x01\x00\x00', conversion.SKIP_UNDECODABLE),
    (joint_state_cdr(['steer'], [0.1])[:-3], conversion.SKIP_UNDECODABLE),
    (joint_state_cdr(['steer'], [0.1, 0.2]), conversion.SKIP_LENGTH_MISMATCH),
    (joint_state_cdr(['wheel'], [0.1]), conversion.SKIP_JOINT_ABSENT),
    (joint_state_cdr(['steer'], [math.inf]), conversion.SKIP_NON_FINITE),
    (joint_state_cdr(['steer'], [20.0]), models.SKIP_STEERING_WHEEL_UNREACHABLE),
])
def test_damaged_joint_states_are_skipped(tmp_path, capsys, payload, reason):
    """A damaged JointState input is one skip for its reason; the others convert."""
    axle, _ = axle_of({})
    times = bag_times(3)
    write_topics(tmp_path / 'in', 'mcap', {'/joint_states': (JOINT_STATE, [
        (times[0], joint_state_cdr(['steer'], [0.5])), (times[1], payload),
        (times[2], joint_state_cdr(['steer'], [-0.5]))])})
    status, out, err = run_main([tmp_path / 'in', tmp_path / 'out', '--axle',
                                 params_file(tmp_path / 'axle.yaml'), '--joint', 'steer'], capsys)
    assert (status, err) == (0, '')
    assert f'skipped 1 (1 {reason})' in out
    static = tuple(((0.0, 0.0, AXLE_DEFAULTS[f'{side}.vertical_load']), None)
                   for side in ('left', 'right'))
    assert_axle_outputs(tmp_path / 'out', axle, published_outputs('rack', False), [0.5, -0.5],
                        [times[0], times[2]], [stamp_of(times[0]), stamp_of(times[2])],
                        [static] * 2)
