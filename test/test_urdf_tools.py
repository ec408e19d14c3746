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

"""steer_tyre_urdf import and steer_tyre_sweep --urdf against the URDF's own kinematics."""

import math
import os
import subprocess
import sys

from documentation import PAGES
import numpy as np
import pytest
from steer_tyre_kinematics import sweep
from steer_tyre_kinematics import urdf_command
from steer_tyre_kinematics.parameters import axle_from_parameters
from steer_tyre_kinematics.parameters import AXLE_TABLE
from steer_tyre_kinematics.parameters import geometry_from_parameters
from steer_tyre_kinematics.parameters import load_parameters_file
from steer_tyre_kinematics.urdf import axle_from_urdf
from steer_tyre_kinematics.urdf import MAX_DESCRIPTION_BYTES
from steer_tyre_kinematics.urdf import wheel_from_urdf
from test_sweep import read_csv as read_sweep_csv
from test_sweep import run_tool as run
from urdf_cases import Car
from urdf_cases import car_urdf
from urdf_cases import CASES
from urdf_cases import Corner
from urdf_cases import parse
from urdf_cases import quaternion
from urdf_cases import steering_joint
from urdf_cases import urdf_wheel_pose

SIDES = ('left', 'right')
LOAD = 4000.0
# The columns that do not depend on where frame C lies.
FRAME_FREE = ('delta_rad', 'camber_rad', 'contact_drift_rad', 'qx', 'qy', 'qz', 'qw',
              'jacking_height_m', 'kingpin_moment_nm', 'road_wheel_angle_rad')


def read_csv(path):
    """Return {column: array} of a sweep CSV."""
    header, rows = read_sweep_csv(path)
    return dict(zip(header, rows.T))


@pytest.fixture
def written(tmp_path):
    """Return a function writing a case's URDF into tmp_path, returning its path."""
    def write(case):
        path = tmp_path / f'{case}.urdf'
        path.write_text(car_urdf(CASES[case]), encoding='utf-8')
        return path
    return write


@pytest.mark.parametrize('side', SIDES)
@pytest.mark.parametrize('case', CASES)
def test_sweep_columns_are_the_urdf_kinematics(capsys, tmp_path, written, case, side):
    car, path = CASES[case], written(case)
    joint = steering_joint(car, side)
    output = tmp_path / 'sweep.csv'
    assert run(sweep.main, capsys, '--urdf', path, '--steering-joint', joint, '--from', -30,
               '--to', 30, '--step', 2.5, '--vertical-load', LOAD, '--csv', output)[0] == 0
    columns = read_csv(output)
    assert tuple(columns) == tuple(column.csv for column in sweep.URDF_COLUMNS)
    robot, wheel = parse(path.read_text()), wheel_from_urdf(path.read_text(), joint)
    assert len(columns['delta_rad']) == 25
    for row, q in enumerate(columns['joint_position_rad']):
        pose = urdf_wheel_pose(robot, joint, wheel.wheel_link, wheel.base_frame, q)
        assert columns['delta_rad'][row] == wheel.joint_sign * q
        moment = pose.kingpin_axis @ np.cross(pose.contact_point - pose.ground_point,
                                              [0.0, 0.0, LOAD])
        expected = {'camber_rad': pose.camber, 'contact_drift_rad': pose.contact_drift,
                    'road_wheel_angle_rad': pose.road_wheel_angle,
                    'jacking_height_m': pose.jacking_height, 'kingpin_moment_nm': moment}
        expected.update(zip(('wheel_x_m', 'wheel_y_m', 'wheel_z_m'), pose.centre))
        expected.update(zip(('contact_x_m', 'contact_y_m', 'contact_z_m'), pose.contact_point))
        expected.update(zip(('qx', 'qy', 'qz', 'qw'), quaternion(pose.rotation)))
        for name, value in expected.items():
            tolerance = {'_m': 5e-9, 'nm': 5e-9 * LOAD}.get(name[-2:], 1e-9)
            assert columns[name][row] == pytest.approx(value, abs=tolerance), (name, q)


@pytest.mark.parametrize('case', CASES)
def test_import_then_sweep_gives_the_same_frame_free_columns(capsys, tmp_path, written, case):
    car, path = CASES[case], written(case)
    joint = steering_joint(car, 'left')
    params = tmp_path / 'wheel.yaml'
    status, out, err = run(urdf_command.main, capsys, 'import', path, '--steering-joint', joint,
                           '-o', params)
    assert (status, err) == (0, '')
    assert out.splitlines()[-1] == f'wrote {params}'
    wheel = wheel_from_urdf(path.read_text(), joint)
    values = load_parameters_file(params)
    assert geometry_from_parameters(values) == wheel.geometry
    assert values['wheel_width'] == wheel.wheel_width
    from_urdf, from_params = tmp_path / 'urdf.csv', tmp_path / 'params.csv'
    for csv_path, source in ((from_urdf, ['--urdf', path, '--steering-joint', joint]),
                             (from_params, ['--params-file', params])):
        assert run(sweep.main, capsys, *source, '--from', -20, '--to', 20, '--csv',
                   csv_path)[0] == 0
    urdf_columns, params_columns = read_csv(from_urdf), read_csv(from_params)
    for name in FRAME_FREE:
        assert np.array_equal(urdf_columns[name], params_columns[name]), name
    for axis, offset in zip('xyz', wheel.origin):
        for point in ('wheel', 'contact'):
            np.testing.assert_allclose(urdf_columns[f'{point}_{axis}_m'],
                                       params_columns[f'{point}_{axis}_m'] + offset, rtol=0,
                                       atol=1e-15)


def test_axle_import_writes_the_axle_nodes_file(capsys, tmp_path, written):
    car, path = CASES['hinge_decoys_offset_cylinders'], written('hinge_decoys_offset_cylinders')
    params = tmp_path / 'axle.yaml'
    # Given the other way round, the wheel on +y is still left.
    status, out, err = run(urdf_command.main, capsys, 'import', path, '--left-joint',
                           steering_joint(car, 'right'), '--right-joint',
                           steering_joint(car, 'left'), '-o', params)
    assert (status, err) == (0, '')
    axle = axle_from_urdf(path.read_text(), steering_joint(car, 'left'),
                          steering_joint(car, 'right'))
    values = load_parameters_file(params, table=AXLE_TABLE)
    for name, value in axle.parameters.items():
        if name in AXLE_TABLE.specs:
            assert values[name] == value, name
    assert values['linkage'] == urdf_command.AXLE_LINKAGE
    assert axle_from_parameters(values).track == axle.track
    text = params.read_text()
    assert '    left:\n' in text and '    right:\n' in text
    assert out.count('steering joint ') == 2
    assert f'axle: track {axle.track:.6f} m' in out


def test_report_gives_the_engineers_signs_the_same_for_mirrored_wheels(capsys, written):
    car = CASES['cambered_toed']
    path = written('cambered_toed')
    status, out, _ = run(urdf_command.main, capsys, 'import', path, '--left-joint',
                         steering_joint(car, 'left'), '--right-joint',
                         steering_joint(car, 'right'))
    assert status == 0
    left, right = out.split('right wheel: ')
    for report in (left, right):
        assert 'caster               +5.000 deg' in report
        assert 'kingpin inclination  +13.000 deg' in report
        # Static camber -2 deg in the package's sign: the left wheel's top leans to +y, out.
        assert 'static camber        +2.000 deg' in report
        # Static toe +1 deg: the left wheel heads to +y, out: toe-out.
        assert 'static toe           -1.000 deg' in report
        assert 'joint limits         q in [-0.6, 0.6] rad' in report
        trail = float(report.split('mechanical trail')[1].split()[0])
        scrub = float(report.split('scrub radius')[1].split()[0])
        # The lowest rim point of the mounted disc, -R_w z_w(0), lies off the centre's vertical.
        camber, toe = math.radians(2.0), math.radians(1.0)
        assert trail == pytest.approx(0.03 - 0.3 * math.sin(toe) * math.sin(camber), abs=1e-6)
        assert scrub == pytest.approx(0.02 - 0.3 * math.cos(toe) * math.sin(camber), abs=1e-6)
    assert 'wrote' not in out


def test_report_of_an_axis_pointing_down_and_a_continuous_joint(capsys, written):
    car = CASES['axis_down_upside_down']
    status, out, _ = run(urdf_command.main, capsys, 'import', written('axis_down_upside_down'),
                         '--steering-joint', steering_joint(car, 'right'))
    assert status == 0
    assert 'joint limits         none (continuous)' in out
    assert 'joint sign           q = -delta: the axis points down' in out


def _bad_imports(tmp_path):
    """Yield (name, arguments, what stderr must say) of imports that must fail."""
    good = tmp_path / 'car.urdf'
    good.write_text(car_urdf(Car()), encoding='utf-8')
    joint = steering_joint(Car(), 'left')
    huge = tmp_path / 'huge.urdf'
    huge.write_bytes(b' ' * (MAX_DESCRIPTION_BYTES + 1))
    xacro = tmp_path / 'car.urdf.xacro'
    xacro.write_text('<robot xmlns:xacro="http://www.ros.org/wiki/xacro" name="c">'
                     '<xacro:include filename="wheel.xacro"/><link name="a"/></robot>')
    yield 'missing file', [tmp_path / 'none.urdf', '--steering-joint', joint], 'cannot read'
    yield 'a directory', [tmp_path, '--steering-joint', joint], 'cannot read'
    yield 'over 10 MB', [huge, '--steering-joint', joint], 'more than 10485760 bytes'
    yield 'xacro', [xacro, '--steering-joint', joint], 'expand it first'
    yield 'no joint', [good], 'give --steering-joint J'
    yield 'one axle joint', [good, '--left-joint', joint], 'both --left-joint and --right-joint'
    yield 'wheel and axle', [good, '--steering-joint', joint, '--left-joint', joint], \
        'give one or the other'
    yield 'missing joint', [good, '--steering-joint', 'steer'], "'steer' is not a joint"
    yield 'output directory missing', [good, '--steering-joint', joint, '-o',
                                       tmp_path / 'no' / 'x.yaml'], 'cannot write'


BAD_IMPORTS = ('missing file', 'a directory', 'over 10 MB', 'xacro', 'no joint',
               'one axle joint', 'wheel and axle', 'missing joint', 'output directory missing')


@pytest.mark.parametrize('name', BAD_IMPORTS)
def test_bad_import_is_one_line_exit_1_and_leaves_the_output_as_it_was(capsys, tmp_path, name):
    cases = {case[0]: case[1:] for case in _bad_imports(tmp_path)}
    assert tuple(cases) == BAD_IMPORTS
    arguments, message = cases[name]
    output = tmp_path / 'kept.yaml'
    output.write_text('kept\n')
    if '-o' not in arguments:
        arguments = arguments + ['-o', output]
    status, out, err = run(urdf_command.main, capsys, 'import', *arguments)
    assert status == 1
    assert out == ''
    assert err.count('\n') == 1 and err.startswith('steer_tyre_urdf: error: ')
    assert message in err
    assert output.read_text() == 'kept\n'
    assert [path.name for path in tmp_path.iterdir() if path.name.startswith('.')] == []


def test_sweep_urdf_flag_problems_are_one_line(capsys, tmp_path, written):
    path = written('paper')
    joint = steering_joint(Car(), 'left')
    for arguments, message in (
            (['--urdf', path], '--urdf needs --steering-joint'),
            (['--steering-joint', joint], '--steering-joint need --urdf'),
            (['--urdf', path, '--steering-joint', joint, '--lean', 3], '--lean cannot go'),
            (['--urdf', path, '--steering-joint', joint, '--axle', path], '--axle cannot go'),
            (['--urdf', path, '--steering-joint', joint, '--from', -40],
             'beyond the reach of joint front_left_steering_joint of --urdf, -34.3775 to '
             '34.3775 deg'),
            (['--urdf', path, '--steering-joint', 'steer'], "'steer' is not a joint")):
        status, out, err = run(sweep.main, capsys, *arguments)
        assert (status, out) == (1, ''), arguments
        assert err.count('\n') == 1 and message in err, (arguments, err)


def test_sweep_default_range_is_cut_to_the_joint_limits(capsys, written):
    status, out, _ = run(sweep.main, capsys, '--urdf', written('paper'), '--steering-joint',
                         steering_joint(Car(), 'left'), '--step', 5)
    assert status == 0
    rows = out.splitlines()[1:]
    assert float(rows[0].split()[0]) == -30.0 and float(rows[-1].split()[0]) == 30.0
    assert rows[0].split()[-1] == '-30.000'


def test_steer_tyre_urdf_is_a_console_script(tmp_path):
    path = tmp_path / 'car.urdf'
    path.write_text(car_urdf(Car(Corner(limits=None))), encoding='utf-8')
    result = subprocess.run(
        [sys.executable, '-c', 'import sys; from steer_tyre_kinematics.urdf_command import main; '
         'sys.exit(main())', 'import', str(path), '--steering-joint', 'front_left_steering'],
        capture_output=True, text=True, timeout=60)
    assert result.returncode == 1
    assert result.stderr.count('\n') == 1 and 'Traceback' not in result.stderr


def test_a_reader_that_closes_early_is_one_line_not_a_traceback(tmp_path):
    path, car = tmp_path / 'car.urdf', Car(Corner())
    path.write_text(car_urdf(car), encoding='utf-8')
    read_end, write_end = os.pipe()
    os.close(read_end)    # as `steer_tyre_urdf import ... | head` once head has exited
    try:
        result = subprocess.run(
            [sys.executable, '-c', 'import sys; from steer_tyre_kinematics.urdf_command import '
             'main; sys.exit(main())', 'import', str(path), '--steering-joint',
             steering_joint(car, 'left')], stdout=write_end, stderr=subprocess.PIPE, text=True,
            timeout=60)
    finally:
        os.close(write_end)
    assert result.returncode == 1
    assert result.stderr.count('\n') == 1 and 'Broken pipe' in result.stderr, result.stderr


def test_the_urdf_page_shows_what_the_import_prints(capsys, tmp_path, monkeypatch):
    page = PAGES['urdf']
    command = page.split("print(car_urdf(CASES['cambered_toed']), end='')\" > car.urdf\n")[1]
    command = command.split('\n')[0].split()
    assert command[:2] == ['steer_tyre_urdf', 'import']
    monkeypatch.chdir(tmp_path)
    (tmp_path / 'car.urdf').write_text(car_urdf(CASES['cambered_toed']), encoding='utf-8')
    status, out, _ = run(urdf_command.main, capsys, *command[1:])
    assert status == 0
    assert f'```text\n{out}```\n' in page


def test_sweep_urdf_of_road_wheel_angles_includes_the_static_toe(capsys, tmp_path, written):
    car, path = CASES['cambered_toed'], written('cambered_toed')
    output = tmp_path / 'psi.csv'
    assert run(sweep.main, capsys, '--urdf', path, '--steering-joint',
               steering_joint(car, 'left'), '--input-angle', 'road_wheel', '--from', -10,
               '--to', 10, '--step', 5, '--csv', output)[0] == 0
    columns = read_csv(output)
    np.testing.assert_allclose(columns['road_wheel_angle_rad'],
                               np.radians([-10, -5, 0, 5, 10]), rtol=0, atol=1e-12)
    # At psi = 0 the wheel toed 1 deg out is steered 1 deg back, about: delta < 0.
    assert columns['delta_rad'][2] < 0.0
    np.testing.assert_array_equal(columns['joint_position_rad'], columns['delta_rad'])
