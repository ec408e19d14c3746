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

"""steer_tyre_urdf export: the URDF and xacro of a params file, against the core and the import."""

import math
from pathlib import Path
import random
import subprocess
from types import SimpleNamespace

from documentation import PAGES
import numpy as np
import pytest
import rclpy
from steer_tyre_kinematics import urdf_command
from steer_tyre_kinematics.axle import solve_axle
from steer_tyre_kinematics.files import find_executable
from steer_tyre_kinematics.kinematics import solve_float
from steer_tyre_kinematics.parameters import AXLE_DEFAULTS
from steer_tyre_kinematics.parameters import axle_from_parameters
from steer_tyre_kinematics.parameters import AXLE_TABLE
from steer_tyre_kinematics.parameters import DEFAULTS
from steer_tyre_kinematics.parameters import geometry_from_parameters
from steer_tyre_kinematics.parameters import load_parameters_file
from steer_tyre_kinematics.parameters import render_parameters_yaml
from steer_tyre_kinematics.parameters import WHEEL_TABLE
from steer_tyre_kinematics.urdf import axle_from_urdf
from steer_tyre_kinematics.urdf import AXLE_SIDE_PARAMETERS
from steer_tyre_kinematics.urdf import description_from_parameters
from steer_tyre_kinematics.urdf import parse_description
from steer_tyre_kinematics.urdf import steering_limits
from steer_tyre_kinematics.urdf import UrdfError
from steer_tyre_kinematics.urdf import wheel_from_urdf
from steer_tyre_kinematics.urdf import WHEEL_PARAMETERS
from steer_tyre_kinematics.urdf import WHEEL_STEERING_LIMITS
from test_sweep import run_tool as run
from test_urdf import assert_pose_matches
from urdf_cases import parse
from urdf_cases import urdf_wheel_pose

CONFIG = Path(__file__).resolve().parents[1] / 'config'
SIDES = ('left', 'right')
LINKAGES = ('rack', 'ackermann')
# The tolerance of poses through the URDF's own kinematics (issue 31: 1e-9 rad, 5e-9 m; the
# stricter of the two for both).
POSE_TOLERANCE = 1e-9
# At the root of an axle's URDF, frame A: positions of the core in A need nothing added.
AT_ROOT = SimpleNamespace(origin=(0.0, 0.0, 0.0))


def random_wheel(rng, mounted=True):
    """Return the wheel node's parameter values of a random wheel (upright unless mounted)."""
    values = dict(DEFAULTS, caster_angle=rng.uniform(-0.3, 0.2), lean_angle=rng.uniform(-0.3, 0.3),
                  kingpin_offset_x=rng.uniform(-0.1, 0.1), kingpin_offset_y=rng.uniform(-0.1, 0.1),
                  wheel_radius=rng.uniform(0.05, 0.6), wheel_width=rng.uniform(0.03, 0.4))
    if mounted:
        values.update(static_camber=rng.uniform(-0.05, 0.05), static_toe=rng.uniform(-0.03, 0.03))
    return values


def random_axle(rng, linkage, mounted=True):
    """Return the axle node's parameter values of a random axle, its sides not mirror images."""
    track = rng.uniform(1.0, 2.0)
    values = dict(AXLE_DEFAULTS, linkage=linkage, track=track, wheelbase=rng.uniform(1.5, 3.5),
                  wheel_radius=rng.uniform(0.2, 0.4), wheel_width=rng.uniform(0.1, 0.3))
    for side, outboard in zip(SIDES, (1.0, -1.0)):
        values.update({
            f'{side}.caster_angle': rng.uniform(-0.2, 0.05),
            f'{side}.lean_angle': outboard * rng.uniform(0.0, 0.25),
            f'{side}.kingpin_offset_x': rng.uniform(-0.05, 0.05),
            f'{side}.kingpin_offset_y': -outboard * rng.uniform(0.0, 0.06),
            f'{side}.tie_rod_inner': [-0.14, outboard * 0.2375 * track, -0.05],
            f'{side}.tie_rod_outer': [-0.14, outboard * 0.425 * track, -0.05]})
        if mounted:
            values.update({f'{side}.static_camber': rng.uniform(-0.05, 0.05),
                           f'{side}.static_toe': rng.uniform(-0.03, 0.03)})
    return values


def seeded(count, seed):
    """Return the random.Random of each of count cases, the first two unmounted."""
    return [(random.Random(seed * 1000 + index), index >= 2) for index in range(count)]


@pytest.mark.parametrize('prefix', ['', 'robot1_'])
@pytest.mark.parametrize('rng, mounted', seeded(30, 1))
def test_wheel_export_then_import_gives_the_params_back(rng, mounted, prefix):
    values = random_wheel(rng, mounted)
    wheel = wheel_from_urdf(description_from_parameters(values, prefix=prefix),
                            f'{prefix}steering_joint')
    assert (wheel.base_frame, wheel.wheel_link) == (values['frame_id'], f'{prefix}wheel')
    for name in WHEEL_PARAMETERS:
        assert wheel.parameters[name] == pytest.approx(values[name], rel=0, abs=1e-12), name
    assert wheel.wheel_width == values['wheel_width']
    assert wheel.origin == pytest.approx((0.0, 0.0, 0.0), rel=0, abs=1e-12)
    assert (wheel.joint_sign, wheel.steering_limits) == (1.0, WHEEL_STEERING_LIMITS)


@pytest.mark.parametrize('linkage', LINKAGES)
@pytest.mark.parametrize('rng, mounted', seeded(12, 2))
def test_axle_export_then_import_gives_the_params_back(rng, mounted, linkage):
    values = random_axle(rng, linkage, mounted)
    geometry = axle_from_parameters(values)
    axle = axle_from_urdf(description_from_parameters(values, axle=True, prefix='car_'),
                          'car_left_steering_joint', 'car_right_steering_joint')
    assert set(axle.parameters) == {'track', 'wheel_radius'} | {
        f'{side}.{name}' for side in SIDES for name in AXLE_SIDE_PARAMETERS}
    for name, value in axle.parameters.items():
        assert value == pytest.approx(values[name], rel=0, abs=1e-12), name
    assert axle.origin == pytest.approx((0.0, 0.0, 0.0), rel=0, abs=1e-12)
    for wheel, limits, side in zip((axle.left, axle.right), steering_limits(geometry), SIDES):
        assert wheel.wheel_link == f'car_{side}_wheel'
        assert wheel.wheel_width == values['wheel_width']
        assert (wheel.joint_sign, wheel.steering_limits) == (1.0, limits)


@pytest.mark.parametrize('linkage', LINKAGES)
def test_steering_limits_are_the_kingpin_angles_over_the_linkages_reach(linkage):
    axle = axle_from_parameters(dict(AXLE_DEFAULTS, linkage=linkage))
    states = solve_axle(axle, np.linspace(*axle.reach, 2001))
    for deltas, (low, high) in zip(states.steering_angles, steering_limits(axle)):
        assert low < 0.0 < high
        assert (deltas.min(), deltas.max()) == pytest.approx((low, high), rel=0, abs=1e-12)


def test_the_urdf_page_gives_the_default_cars_limits():
    (left_low, left_high), (right_low, right_high) = (
        [math.degrees(limit) for limit in limits]
        for limits in steering_limits(axle_from_parameters(AXLE_DEFAULTS)))
    assert (f'−{-left_low:.2f}° to +{left_high:.2f}° on the left and −{-right_low:.2f}° to '
            f'+{right_high:.2f}° on the right') in ' '.join(PAGES['urdf'].split())
    assert f'are ±{math.degrees(WHEEL_STEERING_LIMITS[1]):g}°' in PAGES['urdf']


def assert_axle_poses(robot, axle, thetas, prefix, parent):
    """Assert that the URDF's kinematics at the core's kingpin angles gives its wheel poses."""
    for theta in thetas:
        state = solve_axle(axle, float(theta))
        for side, delta, wheel in zip(SIDES, state.steering_angles, state.wheels):
            pose = urdf_wheel_pose(robot, f'{prefix}{side}_steering_joint',
                                   f'{prefix}{side}_wheel', parent, delta)
            assert_pose_matches(AT_ROOT, pose, wheel, POSE_TOLERANCE)


def test_the_default_axles_urdf_gives_the_cores_poses():
    """config/axle.urdf at solve_axle's kingpin angles, ends of the reach included."""
    axle = axle_from_parameters(AXLE_DEFAULTS)
    robot = parse((CONFIG / 'axle.urdf').read_text(encoding='utf-8'))
    assert robot.get_root() == AXLE_DEFAULTS['frame_id']
    assert_axle_poses(robot, axle, np.linspace(*axle.reach, 41), '', 'front_axle')
    for name in ('rack', 'left_tie_rod', 'right_tie_rod'):
        link = robot.link_map[name]
        assert link.visuals and not link.collisions and link.inertial is None
        assert robot.parent_map[name][0] == f'{name}_joint'
        assert robot.joint_map[f'{name}_joint'].type == 'fixed'


@pytest.mark.parametrize('name', ['axle.urdf', 'front_left.urdf'])
def test_an_export_passes_as_a_ros_args_parameter_value(name):
    """-p robot_description:="$(cat ROBOT.urdf)", as robot_state_publisher is started by hand."""
    text = (CONFIG / name).read_text(encoding='utf-8')
    context = rclpy.Context()
    # rcl parses the value as YAML: a ': ' in a comment would make it a mapping, refused.
    rclpy.init(args=['--ros-args', '-p', f'robot_description:={text}'], context=context)
    try:
        node = rclpy.create_node('export_probe', context=context,
                                 automatically_declare_parameters_from_overrides=True)
        value = node.get_parameter('robot_description').value
        node.destroy_node()
    finally:
        rclpy.shutdown(context=context)
    assert isinstance(value, str)
    # Folded onto one line as a YAML plain scalar; the same links and joints.
    robot, folded = parse(text), parse(value)
    assert sorted(robot.link_map) == sorted(folded.link_map)
    assert sorted(robot.joint_map) == sorted(folded.joint_map)


def assert_wheel_poses(text, values):
    """Assert that a wheel's URDF at q over its limits gives the core's poses at delta = q."""
    robot, geometry = parse(text), geometry_from_parameters(values)
    for q in np.linspace(*WHEEL_STEERING_LIMITS, 37).tolist():
        pose = urdf_wheel_pose(robot, 'steering_joint', 'wheel', values['frame_id'], q)
        assert_pose_matches(AT_ROOT, pose, solve_float(geometry, q), POSE_TOLERANCE)


def test_the_default_wheels_urdf_gives_the_cores_poses():
    assert_wheel_poses((CONFIG / 'front_left.urdf').read_text(encoding='utf-8'), DEFAULTS)


@pytest.mark.parametrize('rng, mounted', seeded(4, 6))
def test_a_wheels_export_gives_the_cores_poses(rng, mounted):
    values = random_wheel(rng, mounted)
    assert_wheel_poses(description_from_parameters(values), values)


@pytest.mark.parametrize('rng, mounted', seeded(4, 3))
def test_an_ackermann_axles_export_gives_the_cores_poses(rng, mounted):
    values = random_axle(rng, 'ackermann', mounted)
    axle = axle_from_parameters(values)
    robot = parse(description_from_parameters(values, axle=True))
    assert_axle_poses(robot, axle, np.linspace(*axle.reach, 21), '', 'front_axle')
    assert not {'rack', 'left_tie_rod'} & set(robot.link_map)


def xacro_expanded(tmp_path, body):
    """Return the URDF that the registry's xacro expands of a robot xacro of body."""
    robot = tmp_path / 'robot.urdf.xacro'
    robot.write_text('<?xml version="1.0"?>\n<robot name="car" '
                     f'xmlns:xacro="http://www.ros.org/wiki/xacro">\n{body}\n</robot>\n',
                     encoding='utf-8')
    result = subprocess.run([find_executable('xacro'), str(robot)], capture_output=True,
                            text=True, timeout=60)
    assert result.returncode == 0, result.stderr
    return result.stdout


CHASSIS = ('<link name="base_link"/><link name="front_axle_link"/>'
           '<joint name="front_axle_joint" type="fixed"><parent link="base_link"/>'
           '<child link="front_axle_link"/><origin xyz="1.35 0.0 0.3" rpy="0.01 -0.02 0.1"/>'
           '</joint>')


def test_the_xacro_macro_with_a_prefix_under_a_parent_gives_the_same_poses(tmp_path):
    text = xacro_expanded(tmp_path, (
        f'<xacro:include filename="{CONFIG / "axle.urdf.xacro"}"/>{CHASSIS}'
        '<xacro:steer_tyre_axle prefix="car1_" parent="front_axle_link"/>'
        '<xacro:steer_tyre_axle prefix="car2_" parent="base_link"/>'))
    parse_description(text)     # one tree, names unique
    robot, plain = parse(text), parse((CONFIG / 'axle.urdf').read_text(encoding='utf-8'))
    assert robot.get_root() == 'base_link'
    axle = axle_from_parameters(AXLE_DEFAULTS)
    assert_axle_poses(robot, axle, np.linspace(*axle.reach, 21), 'car1_', 'front_axle_link')
    for side in SIDES:
        joint, original = (urdf.joint_map[f'{prefix}{side}_steering_joint']
                           for urdf, prefix in ((robot, 'car1_'), (plain, '')))
        assert joint.parent == 'front_axle_link'
        assert (joint.limit.lower, joint.limit.upper) == (original.limit.lower,
                                                          original.limit.upper)
    assert {'car1_rack', 'car2_rack', 'car2_left_wheel'} <= set(robot.link_map)


def test_the_xacro_macros_prefix_defaults_to_the_exports(capsys, tmp_path):
    params = tmp_path / 'front_left.yaml'
    params.write_text(render_parameters_yaml(random_wheel(random.Random(4)), 'a wheel'),
                      encoding='utf-8')
    macro = tmp_path / 'wheel.urdf.xacro'
    status, out, err = run(urdf_command.main, capsys, 'export', params, '--xacro', '--prefix',
                           'front_left_', '-o', macro)
    assert (status, out, err) == (0, f'wrote {macro}\n', '')
    text = xacro_expanded(tmp_path, f'<xacro:include filename="{macro}"/>{CHASSIS}'
                                    '<xacro:steer_tyre_wheel parent="front_axle_link"/>')
    wheel = wheel_from_urdf(text, 'front_left_steering_joint', base_frame='front_axle_link')
    values = load_parameters_file(params)
    for name in WHEEL_PARAMETERS:
        assert wheel.parameters[name] == pytest.approx(values[name], rel=0, abs=1e-12), name
    assert wheel.wheel_link == 'front_left_wheel'


@pytest.mark.parametrize('linkage', LINKAGES)
def test_the_command_round_trips_an_axle_through_files(capsys, tmp_path, linkage):
    values = random_axle(random.Random(5), linkage)
    params, exported, imported = (tmp_path / name
                                  for name in ('in.yaml', 'axle.urdf', 'out.yaml'))
    params.write_text(render_parameters_yaml(values, 'an axle', AXLE_TABLE), encoding='utf-8')
    assert run(urdf_command.main, capsys, 'export', params, '--prefix', 'x_', '-o',
               exported)[0] == 0
    status, out, _ = run(urdf_command.main, capsys, 'import', exported, '--left-joint',
                         'x_left_steering_joint', '--right-joint', 'x_right_steering_joint',
                         '-o', imported)
    assert status == 0 and out.endswith(f'wrote {imported}\n')
    back = load_parameters_file(imported, table=AXLE_TABLE)
    for name in axle_from_urdf(exported.read_text(), 'x_left_steering_joint',
                               'x_right_steering_joint').parameters:
        assert back[name] == pytest.approx(values[name], rel=0, abs=1e-12), name
    assert back['wheel_width'] == values['wheel_width']


def test_without_output_the_urdf_goes_to_stdout(capsys):
    status, out, err = run(urdf_command.main, capsys, 'export', CONFIG / 'front_left.yaml')
    assert (status, err) == (0, '')
    wheel = wheel_from_urdf(out, 'steering_joint')
    assert wheel.base_frame == DEFAULTS['frame_id']
    assert wheel.parameters == pytest.approx({name: DEFAULTS[name] for name in WHEEL_PARAMETERS},
                                             rel=0, abs=1e-12)


def test_a_file_is_an_axles_by_its_keys(tmp_path):
    for text, axle in (('/**:\n  ros__parameters:\n    wheel_radius: 0.3\n', False),
                       ('/**:\n  ros__parameters:\n    track: 1.4\n', True),
                       ('steer_axle_kinematics:\n  ros__parameters:\n    left:\n'
                        '      lean_angle: 0.1\n', True),
                       ('/**: [unclosed\n', False)):
        path = tmp_path / 'params.yaml'
        path.write_text(text, encoding='utf-8')
        assert urdf_command.is_axle_file(path) == axle, text
    assert urdf_command.is_axle_file(CONFIG / 'axle.yaml')
    assert not urdf_command.is_axle_file(CONFIG / 'front_right.yaml')


def _bad_exports(tmp_path):
    """Yield (name, arguments, what stderr must say) of exports that must fail."""
    good = CONFIG / 'front_left.yaml'
    broken = tmp_path / 'broken.yaml'
    broken.write_text('/**: [unclosed\n', encoding='utf-8')
    too_large = tmp_path / 'large.yaml'
    too_large.write_text('/**:\n  ros__parameters:\n    wheel_radius: 7.0\n', encoding='utf-8')
    toggling = tmp_path / 'toggling.yaml'
    toggling.write_text('/**:\n  ros__parameters:\n    left:\n      tie_rod_outer: '
                        '[-0.14, 0.38, -0.05]\n', encoding='utf-8')
    no_frame = tmp_path / 'no_frame.yaml'
    no_frame.write_text("/**:\n  ros__parameters:\n    frame_id: ''\n", encoding='utf-8')
    named_wheel = tmp_path / 'named_wheel.yaml'
    named_wheel.write_text("/**:\n  ros__parameters:\n    frame_id: 'wheel'\n", encoding='utf-8')
    yield 'missing file', [tmp_path / 'none.yaml'], 'cannot read params file'
    yield 'not YAML', [broken], 'not valid YAML'
    yield 'out of range', [too_large], 'wheel_radius must be a double in [0.01, 5.0] m'
    yield 'axle that does not fit', [toggling], 'left.tie_rod'
    yield 'empty frame_id', [no_frame], 'frame_id is empty'
    yield 'frame_id a link', [named_wheel], "frame_id 'wheel' is also the name of a link"
    yield 'bad prefix', [good, '--prefix', 'a"b'], 'the prefix must be letters'
    yield 'output directory missing', [good, '-o', tmp_path / 'no' / 'x.urdf'], 'cannot write'


BAD_EXPORTS = ('missing file', 'not YAML', 'out of range', 'axle that does not fit',
               'empty frame_id', 'frame_id a link', 'bad prefix', 'output directory missing')


@pytest.mark.parametrize('name', BAD_EXPORTS)
def test_bad_export_is_one_line_exit_1_and_leaves_the_output_as_it_was(capsys, tmp_path, name):
    cases = {case[0]: case[1:] for case in _bad_exports(tmp_path)}
    assert tuple(cases) == BAD_EXPORTS
    arguments, message = cases[name]
    output = tmp_path / 'kept.urdf'
    output.write_text('kept\n')
    if '-o' not in arguments:
        arguments = arguments + ['-o', output]
    status, out, err = run(urdf_command.main, capsys, 'export', *arguments)
    assert (status, out) == (1, '')
    assert err.count('\n') == 1 and err.startswith('steer_tyre_urdf: error: ')
    assert message in err
    assert output.read_text() == 'kept\n'
    assert [path.name for path in tmp_path.iterdir() if path.name.startswith('.')] == []


def test_description_refuses_what_it_cannot_write():
    with pytest.raises(UrdfError, match='lean_angle must be'):
        description_from_parameters(dict(DEFAULTS, lean_angle=2.0))
    assert math.isfinite(WHEEL_TABLE.defaults['wheel_width'])
