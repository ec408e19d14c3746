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

"""steer_tyre_bag with tyre wrenches, applied by bag time as the node does; road-wheel input."""

import math

import numpy as np
import pytest
from rosbags.rosbag2 import Writer
from steer_tyre_kinematics.bag import conversion
from steer_tyre_kinematics.bag import models
from steer_tyre_kinematics.kinematics import kingpin_moment
from steer_tyre_kinematics.kinematics import road_wheel_angle_reach
from steer_tyre_kinematics.kinematics import solve
from steer_tyre_kinematics.kinematics import steering_angle_from_road_wheel_angle
from steer_tyre_kinematics.parameters import DEFAULTS
from steer_tyre_kinematics.parameters import geometry_from_parameters
from test_bag import bag_times
from test_bag import DEFAULT_GEOMETRY
from test_bag import float64_cdr
from test_bag import read_bag
from test_bag import run_main
from test_bag import START_NS
from test_bag import STORAGE_PLUGINS
from test_bag import TYPESTORE

FLOAT64 = 'std_msgs/msg/Float64'
WRENCH = 'geometry_msgs/msg/WrenchStamped'
MS = 1_000_000


def wrench_cdr(force, torque, frame_id=''):
    """Return geometry_msgs/msg/WrenchStamped as rosbags serialises it."""
    types = TYPESTORE.types
    header = types['std_msgs/msg/Header'](
        stamp=types['builtin_interfaces/msg/Time'](sec=0, nanosec=0), frame_id=frame_id)
    vector = types['geometry_msgs/msg/Vector3']
    message = types[WRENCH](header=header, wrench=types['geometry_msgs/msg/Wrench'](
        force=vector(*map(float, force)), torque=vector(*map(float, torque))))
    return bytes(TYPESTORE.serialize_cdr(message, WRENCH))


def steering_and_wrench_bag(path, angles, times, wrenches, storage='mcap',
                            wrench_topic='/tyre_wrench', wrench_type=WRENCH):
    """Write Float64 angles at times and [(bag time, CDR bytes)] wrenches into one bag."""
    with Writer(path, version=9, storage_plugin=STORAGE_PLUGINS[storage]) as writer:
        steering = writer.add_connection('/steering_angle', FLOAT64, typestore=TYPESTORE)
        wrench = writer.add_connection(wrench_topic, wrench_type, typestore=TYPESTORE)
        messages = [(t, steering, float64_cdr(a)) for t, a in zip(times, angles)]
        messages += [(t, wrench, raw) for t, raw in wrenches]
        for timestamp, connection, raw in sorted(messages, key=lambda item: item[0]):
            writer.write(connection, timestamp, raw)


def expected_moments(angles, times, wrenches, timeout_ns, load, frame_id='wheel_body'):
    """Return the moments by the node's rule: the latest valid wrench at or before, unexpired."""
    moments = []
    for delta, time in zip(angles, times):
        force, torque = (0.0, 0.0, load), (0.0, 0.0, 0.0)
        for wrench_time, (wrench_force, wrench_torque, wrench_frame) in wrenches:
            valid = (wrench_frame in ('', frame_id)
                     and all(map(math.isfinite, (*wrench_force, *wrench_torque))))
            if valid and wrench_time <= time:
                if not timeout_ns or time - wrench_time <= timeout_ns:
                    force, torque = wrench_force, wrench_torque
                else:
                    force, torque = (0.0, 0.0, load), (0.0, 0.0, 0.0)
        moments.append(kingpin_moment(DEFAULT_GEOMETRY, float(delta), force, torque))
    return moments


def written_moments(path):
    _, _, messages = read_bag(path)
    return [message.data for topic, _, message in messages if topic.endswith('kingpin_moment')]


def wrench_case(count=400):
    """Steering every 1-20 ms; wrenches valid, in another frame, non-finite, and a long gap."""
    rng = np.random.default_rng(11)
    angles = rng.uniform(-0.8, 0.8, count)
    times = bag_times(count, seed=5)
    wrench_times = sorted(rng.choice(times[: count // 2], 30, replace=False) + 3 * MS)
    wrenches = []
    for index, time in enumerate(wrench_times):
        force = tuple(rng.normal(scale=2000.0, size=3))
        torque = tuple(rng.normal(scale=50.0, size=3))
        frame = 'other_frame' if index == 7 else ('' if index % 2 else 'wheel_body')
        if index == 12:
            force = (math.nan, 0.0, 1.0)
        wrenches.append((int(time), (force, torque, frame)))
    return angles, times, wrenches


@pytest.mark.parametrize('storage', ['mcap', 'sqlite3'])
@pytest.mark.parametrize('chunk', [conversion.CHUNK_MESSAGES, 37])
def test_wrenches_apply_by_bag_time_as_the_node_does(tmp_path, capsys, monkeypatch, storage,
                                                     chunk):
    monkeypatch.setattr(conversion, 'CHUNK_MESSAGES', chunk)
    angles, times, wrenches = wrench_case()
    steering_and_wrench_bag(tmp_path / 'in', angles, times, [
        (t, wrench_cdr(*entry)) for t, entry in wrenches], storage)
    status, out, err = run_main([tmp_path / 'in', tmp_path / 'out'], capsys)
    assert (status, err) == (0, '')
    np.testing.assert_allclose(written_moments(tmp_path / 'out'), expected_moments(
        angles, times, wrenches, 500 * MS, 4000.0), rtol=0, atol=1e-9)
    assert f'Read {len(angles)} messages on /steering_angle' in out
    assert ('Tyre wrenches on /tyre_wrench: applied 28 (each for 0.5 s; else the vertical load '
            '4000 N), ignored 2 (1 in another frame, 1 non-finite).') in out


def test_timeout_and_vertical_load_come_from_the_params_file_and_flag(tmp_path, capsys):
    angles, times, wrenches = wrench_case()
    steering_and_wrench_bag(tmp_path / 'in', angles, times, [
        (t, wrench_cdr(*entry)) for t, entry in wrenches])
    (tmp_path / 'params.yaml').write_text(
        '/**:\n  ros__parameters:\n    tyre_wrench_timeout: 0.0\n    vertical_load: 5000.0\n')
    status, out, _ = run_main([tmp_path / 'in', tmp_path / 'never', '--params-file',
                               tmp_path / 'params.yaml'], capsys)
    assert status == 0 and 'none expiring' in out
    np.testing.assert_allclose(written_moments(tmp_path / 'never'), expected_moments(
        angles, times, wrenches, 0, 5000.0), rtol=0, atol=1e-9)
    status, out, _ = run_main([tmp_path / 'in', tmp_path / 'heavier', '--params-file',
                               tmp_path / 'params.yaml', '--vertical-load', '7000',
                               '--wrench-topic', '/absent'], capsys)
    assert status == 0 and 'Tyre wrenches' not in out
    np.testing.assert_allclose(written_moments(tmp_path / 'heavier'), [
        kingpin_moment(DEFAULT_GEOMETRY, float(delta), (0.0, 0.0, 7000.0)) for delta in angles],
        rtol=0, atol=1e-9)


def test_frame_id_flag_decides_which_wrenches_are_in_frame(tmp_path, capsys):
    angles = np.array([0.3, 0.4])
    times = [START_NS, START_NS + 10 * MS]
    wrench = ((100.0, 200.0, 3000.0), (1.0, 2.0, 3.0), 'hub')
    steering_and_wrench_bag(tmp_path / 'in', angles, times,
                            [(START_NS - MS, wrench_cdr(*wrench))])
    status, out, _ = run_main([tmp_path / 'in', tmp_path / 'out', '--frame-id', 'hub'], capsys)
    assert status == 0 and 'applied 1' in out
    np.testing.assert_allclose(written_moments(tmp_path / 'out'), [
        kingpin_moment(DEFAULT_GEOMETRY, float(delta), *wrench[:2]) for delta in angles],
        rtol=0, atol=1e-9)


@pytest.mark.parametrize(('argv', 'message'), [
    (['--vertical-load', '-5'], '--vertical-load -5.0: vertical_load must be a double in '
                                '[0.0, 200000.0] N, got -5.0'),
    (['--vertical-load', 'nan'], '--vertical-load nan: vertical_load must be a double in'),
    (['--wrench-topic', '/steering_angle'], 'topic /steering_angle in'),
])
def test_bad_load_or_wrench_topic_is_one_line(tmp_path, capsys, argv, message):
    steering_and_wrench_bag(tmp_path / 'in', [0.1], [START_NS], [], wrench_type=FLOAT64)
    status, out, err = run_main([tmp_path / 'in', tmp_path / 'out', *argv], capsys)
    assert status == 1 and out == ''
    assert len(err.splitlines()) == 1 and message in err
    assert not (tmp_path / 'out').exists()
    assert [path.name for path in tmp_path.iterdir()] == ['in']


def test_wrench_topic_of_another_type_is_one_line(tmp_path, capsys):
    steering_and_wrench_bag(tmp_path / 'in', [0.1], [START_NS], [], wrench_type=FLOAT64)
    status, _, err = run_main([tmp_path / 'in', tmp_path / 'out'], capsys)
    assert status == 1
    assert err.strip().endswith(
        f'topic /tyre_wrench in {tmp_path / "in"} has type {FLOAT64}, expected {WRENCH}')


def test_road_wheel_input_is_solved_and_unreachable_angles_skipped(tmp_path, capsys):
    steep = {'caster_angle': math.radians(-60.0), 'lean_angle': math.radians(20.0)}
    geometry = geometry_from_parameters(dict(DEFAULTS, **steep))
    low, high = road_wheel_angle_reach(geometry)
    psi = np.array([0.0, 0.5 * low, 0.9 * high, high + 0.1, low - 0.1, math.nan])
    times = bag_times(len(psi))
    steering_and_wrench_bag(tmp_path / 'in', psi, times, [])
    (tmp_path / 'params.yaml').write_text(
        '/**:\n  ros__parameters:\n    input_angle: road_wheel\n'
        f"    caster_angle: {steep['caster_angle']!r}\n    lean_angle: {steep['lean_angle']!r}\n")
    status, out, err = run_main([tmp_path / 'in', tmp_path / 'out', '--params-file',
                                 tmp_path / 'params.yaml'], capsys)
    assert (status, err) == (0, '')
    assert (f'skipped 3 (1 {conversion.SKIP_NON_FINITE}, 2 {models.SKIP_ROAD_WHEEL_UNREACHABLE})'
            in out)
    _, _, messages = read_bag(tmp_path / 'out')
    written = [m.data for topic, _, m in messages if topic.endswith('road_wheel_angle')]
    np.testing.assert_allclose(written, psi[:3], rtol=0, atol=1e-12)
    drifts = [m.data for topic, _, m in messages if topic.endswith('contact_drift')]
    np.testing.assert_allclose(drifts, solve(geometry, steering_angle_from_road_wheel_angle(
        geometry, psi[:3])).contact_drift, rtol=0, atol=1e-12)
    # --input-angle over the params file: the same angles read as delta.
    status, out, _ = run_main([tmp_path / 'in', tmp_path / 'kingpin', '--params-file',
                               tmp_path / 'params.yaml', '--input-angle', 'kingpin'], capsys)
    assert status == 0 and f'skipped 1 (1 {conversion.SKIP_NON_FINITE})' in out
