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

"""steer_tyre_sweep: CSV and table against kinematics.solve, geometry sources, bad input, plots."""

import csv
import math
import os
from pathlib import Path
import subprocess
import sys

import numpy as np
import pytest
from steer_tyre_kinematics.axle import solve_axle
from steer_tyre_kinematics.axle import steering_wheel_torque
from steer_tyre_kinematics.kinematics import kingpin_moment
from steer_tyre_kinematics.kinematics import kingpin_moment_at
from steer_tyre_kinematics.kinematics import KingpinGeometry
from steer_tyre_kinematics.kinematics import solve
from steer_tyre_kinematics.kinematics import steering_angle_from_road_wheel_angle
from steer_tyre_kinematics.parameters import AXLE_DEFAULTS
from steer_tyre_kinematics.parameters import axle_from_parameters
from steer_tyre_kinematics.parameters import DEFAULTS
from steer_tyre_kinematics.sweep import main

CONFIG = Path(__file__).resolve().parents[1] / 'config'

# The columns of the first release, then those appended since, in their order.
COLUMNS = ['delta_rad', 'camber_rad', 'contact_drift_rad', 'wheel_x_m', 'wheel_y_m', 'wheel_z_m',
           'qx', 'qy', 'qz', 'qw', 'contact_x_m', 'contact_y_m', 'contact_z_m',
           'jacking_height_m', 'kingpin_moment_nm', 'road_wheel_angle_rad']
DEFAULT_GEOMETRY = {'caster_angle': DEFAULTS['caster_angle'],
                    'lean_angle': DEFAULTS['lean_angle'],
                    'kingpin_offset_x': DEFAULTS['kingpin_offset_x'],
                    'kingpin_offset_y': DEFAULTS['kingpin_offset_y'],
                    'wheel_radius': DEFAULTS['wheel_radius']}


def run_sweep(capsys, *arguments):
    """Run steer_tyre_sweep in this process; return (exit status, stdout, stderr)."""
    return run_tool(main, capsys, *arguments)


def run_tool(tool_main, capsys, *arguments):
    """Run a tool's main in this process; return (exit status, stdout, stderr)."""
    try:
        status = tool_main([str(argument) for argument in arguments])
    except SystemExit as exit_:
        status = exit_.code
    captured = capsys.readouterr()
    return status, captured.out, captured.err


def read_csv(path):
    """Return the header and the rows (lists of floats) of a CSV file."""
    with open(path, newline='', encoding='utf-8') as stream:
        rows = list(csv.reader(stream))
    return rows[0], np.array([[float(value) for value in row] for row in rows[1:]])


def expected_columns(geometry, deltas, vertical_load=DEFAULTS['vertical_load']):
    """Return the CSV columns of a sweep computed directly with solve, one row per delta."""
    state = solve(geometry, deltas)
    return np.column_stack((deltas, state.camber, state.contact_drift, state.wheel_center,
                            state.quaternion, state.contact_point, state.jacking_height,
                            kingpin_moment(geometry, deltas, (0.0, 0.0, vertical_load)),
                            state.road_wheel_angle))


def write_params(path, text):
    path.write_text(text, encoding='utf-8')
    return path


def test_csv_columns_and_values_equal_solve(capsys, tmp_path):
    output = tmp_path / 'sweep.csv'
    status, out, err = run_sweep(capsys, '--caster', -7, '--lean', 11, '--offset-x', 0.04,
                                 '--offset-y', -0.01, '--radius', 0.33, '--from', -30,
                                 '--to', 30, '--step', 7.5, '--csv', output)
    assert (status, out, err) == (0, '', '')
    header, rows = read_csv(output)
    assert header == COLUMNS
    geometry = KingpinGeometry(math.radians(-7), math.radians(11), 0.04, -0.01, 0.33)
    deltas = np.radians(np.arange(-30.0, 30.0 + 1e-9, 7.5))
    np.testing.assert_allclose(rows[:, 0], deltas, rtol=0, atol=1e-15)
    np.testing.assert_allclose(rows, expected_columns(geometry, rows[:, 0]), rtol=0, atol=1e-15)
    # Every float is written in full: the scalar solve of each parsed delta gives the row back.
    for row in rows:
        state = solve(geometry, float(row[0]))
        assert row[1] == pytest.approx(state.camber, abs=1e-15)
        assert row[10:13] == pytest.approx(state.contact_point, abs=1e-15)


def test_static_camber_and_toe_flags_mount_the_wheel(capsys, tmp_path):
    output = tmp_path / 'sweep.csv'
    status, out, err = run_sweep(capsys, '--static-camber', 1.5, '--static-toe', -0.5, '--from',
                                 -30, '--to', 30, '--step', 10, '--csv', output)
    assert (status, out, err) == (0, '', '')
    _, rows = read_csv(output)
    geometry = KingpinGeometry(**DEFAULT_GEOMETRY, static_camber=math.radians(1.5),
                               static_toe=math.radians(-0.5))
    np.testing.assert_allclose(rows, expected_columns(geometry, rows[:, 0]), rtol=0, atol=1e-15)
    at_centre = rows[3]
    assert at_centre[0] == 0.0
    assert at_centre[1] == pytest.approx(math.radians(1.5), abs=1e-15)
    assert at_centre[15] == pytest.approx(math.radians(-0.5), abs=1e-15)


def test_road_wheel_input_sweeps_psi(capsys, tmp_path):
    output = tmp_path / 'sweep.csv'
    status, _, err = run_sweep(capsys, '--input-angle', 'road_wheel', '--from', -40, '--to', 40,
                               '--step', 10, '--csv', output)
    assert (status, err) == (0, '')
    _, rows = read_csv(output)
    geometry = KingpinGeometry(**DEFAULT_GEOMETRY)
    np.testing.assert_allclose(np.degrees(rows[:, -1]), np.arange(-40.0, 40.1, 10.0), rtol=0,
                               atol=1e-12)
    np.testing.assert_allclose(rows[:, 0], steering_angle_from_road_wheel_angle(
        geometry, rows[:, -1]), rtol=0, atol=1e-15)
    np.testing.assert_allclose(rows, expected_columns(geometry, rows[:, 0]), rtol=1e-14,
                               atol=1e-15)


def test_road_wheel_input_beyond_the_reach_is_one_line(capsys, tmp_path):
    status, out, err = run_sweep(capsys, '--input-angle', 'road_wheel', '--caster', -60,
                                 '--lean', 20, '--from', -30, '--to', 60, '--step', 30)
    assert (status, out) == (1, '')
    assert err == ('steer_tyre_sweep: error: road-wheel angles from -30 to 60 deg go beyond the '
                   'reach of this kingpin, -25.0936 to 48.8284 deg\n')


def test_vertical_load_sets_the_kingpin_moment_column(capsys, tmp_path):
    output = tmp_path / 'sweep.csv'
    status, _, err = run_sweep(capsys, '--vertical-load', 6200, '--step', 5, '--csv', output)
    assert (status, err) == (0, '')
    _, rows = read_csv(output)
    geometry = KingpinGeometry(**DEFAULT_GEOMETRY)
    np.testing.assert_allclose(rows, expected_columns(geometry, rows[:, 0], 6200.0), rtol=1e-14,
                               atol=1e-15)
    status, _, err = run_sweep(capsys, '--vertical-load', -1, '--csv', output)
    assert status == 1
    assert err == ('steer_tyre_sweep: error: --vertical-load -1.0: vertical_load must be a '
                   'double in [0.0, 200000.0] N, got -1.0\n')
    status, _, err = run_sweep(capsys, '--vertical-load', 0, '--plot-dir', tmp_path / 'plots')
    assert status == 1
    assert err == ('steer_tyre_sweep: error: --plot-dir needs a vertical load > 0 N: the moment '
                   'figure shows its lever arm, got 0.0\n')
    assert not (tmp_path / 'plots').exists()


@pytest.mark.parametrize('start, stop, step, expected', [
    (-1.0, 1.0, 0.1, np.linspace(-1.0, 1.0, 21)),
    (0.0, 1.0, 0.3, np.array([0.0, 0.3, 0.6, 0.9])),
    (5.0, 5.0, 1.0, np.array([5.0])),
    (-45.0, 45.0, 1.0, np.arange(-45.0, 46.0)),
])
def test_steering_range_includes_both_ends(capsys, tmp_path, start, stop, step, expected):
    output = tmp_path / 'sweep.csv'
    status, _, err = run_sweep(capsys, '--from', start, '--to', stop, '--step', step,
                               '--csv', output)
    assert (status, err) == (0, '')
    _, rows = read_csv(output)
    np.testing.assert_allclose(np.degrees(rows[:, 0]), expected, rtol=0, atol=1e-12)
    assert rows[0, 0] == math.radians(start)


def test_table_on_stdout_in_degrees_and_millimetres(capsys):
    status, out, err = run_sweep(capsys, '--from', -20, '--to', 40, '--step', 20)
    assert (status, err) == (0, '')
    lines = out.splitlines()
    assert lines[0].split() == ['delta[deg]', 'camber[deg]', 'drift[deg]', 'wheel_x[mm]',
                                'wheel_y[mm]', 'wheel_z[mm]', 'contact_x[mm]', 'contact_y[mm]',
                                'contact_z[mm]', 'jacking[mm]', 'moment[Nm]', 'psi[deg]']
    table = np.array([[float(value) for value in line.split()] for line in lines[1:]])
    deltas = np.radians([-20.0, 0.0, 20.0, 40.0])
    geometry = KingpinGeometry(**DEFAULT_GEOMETRY)
    state = solve(geometry, deltas)
    expected = np.column_stack((np.degrees(deltas), np.degrees(state.camber),
                                np.degrees(state.contact_drift), 1e3 * state.wheel_center,
                                1e3 * state.contact_point, 1e3 * state.jacking_height,
                                kingpin_moment(geometry, deltas,
                                               (0.0, 0.0, DEFAULTS['vertical_load'])),
                                np.degrees(state.road_wheel_angle)))
    np.testing.assert_allclose(table, expected, rtol=0, atol=0.0005 + 1e-9)
    assert '-0.000' not in out


def test_params_file_overrides_defaults_and_flags_override_the_file(capsys, tmp_path):
    params = write_params(tmp_path / 'params.yaml', """\
/**:
  ros__parameters:
    caster_angle: 0.1
    lean_angle: -0.2
    wheel_radius: 0.25
""")
    from_file = tmp_path / 'from_file.csv'
    with_flags = tmp_path / 'with_flags.csv'
    assert run_sweep(capsys, '--params-file', params, '--step', 15, '--csv', from_file)[0] == 0
    assert run_sweep(capsys, '--params-file', params, '--lean', 4, '--radius', 0.4,
                     '--step', 15, '--csv', with_flags)[0] == 0
    _, file_rows = read_csv(from_file)
    file_geometry = KingpinGeometry(**dict(DEFAULT_GEOMETRY, caster_angle=0.1, lean_angle=-0.2,
                                           wheel_radius=0.25))
    np.testing.assert_allclose(file_rows, expected_columns(file_geometry, file_rows[:, 0]),
                               rtol=0, atol=1e-15)
    _, flag_rows = read_csv(with_flags)
    flag_geometry = KingpinGeometry(**dict(DEFAULT_GEOMETRY, caster_angle=0.1,
                                           lean_angle=math.radians(4), wheel_radius=0.4))
    np.testing.assert_allclose(flag_rows, expected_columns(flag_geometry, flag_rows[:, 0]),
                               rtol=0, atol=1e-15)


BAD_INPUTS = {
    'zero step': ['--step', '0'],
    'negative step': ['--step', '-1'],
    'step not a number': ['--step', 'abc'],
    'infinite end': ['--to', 'inf'],
    'from after to': ['--from', '10', '--to', '-10'],
    'caster out of range': ['--caster', '100'],
    'static camber out of range': ['--static-camber', '45'],
    'zero radius': ['--radius', '0'],
    'csv in a missing directory': ['--csv', '{tmp}/missing/sweep.csv'],
    'csv below a file': ['--csv', '{tmp}/existing.csv/sweep.csv'],
    'csv is a directory': ['--csv', '{tmp}'],
    'plot dir below a file': ['--plot-dir', '{tmp}/existing.csv/plots'],
    'missing params file': ['--params-file', '{tmp}/missing.yaml'],
    'params file not YAML': ['--params-file', '{tmp}/broken.yaml'],
    'params file out of range': ['--params-file', '{tmp}/out_of_range.yaml'],
    'axle file missing': ['--axle', '{tmp}/missing.yaml'],
    'axle file with a zero tie rod': ['--axle', '{tmp}/zero_tie_rod.yaml'],
    'axle beyond its reach': ['--axle', '{tmp}/axle.yaml', '--from', '-3000', '--to', '3000'],
    'axle with a wheel flag': ['--axle', '{tmp}/axle.yaml', '--caster', '-3'],
    'axle with a static toe flag': ['--axle', '{tmp}/axle.yaml', '--static-toe', '1'],
    'axle figures of no load': ['--axle', '{tmp}/unloaded_axle.yaml', '--plot-dir',
                                '{tmp}/plots'],
    'axle input without axle': ['--input', 'bicycle'],
}


@pytest.fixture
def prepared_dir(tmp_path):
    """Return a directory holding an existing CSV and bad params files, and its listing."""
    (tmp_path / 'existing.csv').write_text('old contents\n', encoding='utf-8')
    write_params(tmp_path / 'broken.yaml', '/**: [unclosed\n')
    write_params(tmp_path / 'out_of_range.yaml',
                 '/**:\n  ros__parameters:\n    lean_angle: 2.0\n')
    write_params(tmp_path / 'axle.yaml', '/**:\n  ros__parameters:\n    track: 1.5\n')
    write_params(tmp_path / 'unloaded_axle.yaml',
                 '/**:\n  ros__parameters:\n    right:\n      vertical_load: 0.0\n')
    write_params(tmp_path / 'zero_tie_rod.yaml',
                 '/**:\n  ros__parameters:\n    left:\n'
                 '      tie_rod_inner: [-0.14, 0.68, -0.05]\n')
    return tmp_path


def _listing(directory):
    return {path: (directory / path).read_bytes() for path in os.listdir(directory)}


@pytest.mark.parametrize('arguments', BAD_INPUTS.values(), ids=BAD_INPUTS.keys())
def test_bad_input_is_one_line_on_stderr_and_writes_nothing(capsys, prepared_dir, arguments):
    before = _listing(prepared_dir)
    arguments = [argument.format(tmp=prepared_dir) for argument in arguments]
    if '--csv' not in arguments:
        arguments += ['--csv', str(prepared_dir / 'existing.csv')]
    status, out, err = run_sweep(capsys, *arguments)
    assert status not in (0, None)
    assert err.startswith('steer_tyre_sweep: error: ')
    assert err.endswith('\n') and err.count('\n') == 1, err
    assert out == ''
    assert _listing(prepared_dir) == before


def test_bad_input_from_the_command_line_has_no_traceback(prepared_dir):
    before = _listing(prepared_dir)
    for arguments in (['--step', '0'], ['--caster', '95'],
                      ['--csv', str(prepared_dir / 'missing' / 'sweep.csv')]):
        result = subprocess.run([sys.executable, '-m', 'steer_tyre_kinematics.sweep', *arguments],
                                capture_output=True, text=True, timeout=60)
        assert result.returncode != 0
        assert result.stderr.count('\n') == 1 and 'Traceback' not in result.stderr, result.stderr
        assert result.stdout == ''
    assert _listing(prepared_dir) == before


def test_missing_validation_extra_is_named(tmp_path):
    for module in ('matplotlib', 'mujoco'):
        # A None entry in sys.modules makes the import fail as if the package were missing.
        program = (f'import sys; sys.modules[{module!r}] = None; '
                   'from steer_tyre_kinematics.sweep import main; sys.exit(main(sys.argv[1:]))')
        result = subprocess.run(
            [sys.executable, '-c', program, '--plot-dir', str(tmp_path / 'plots'),
             '--csv', str(tmp_path / 'sweep.csv')], capture_output=True, text=True, timeout=60)
        assert result.returncode != 0
        assert result.stderr == (f'steer_tyre_sweep: error: --plot-dir needs the validation '
                                 f'extra ({module} is missing): '
                                 'pip install steer_tyre_kinematics[validation]\n')
        assert os.listdir(tmp_path) == []


def test_plot_dir_gets_every_figure(capsys, tmp_path):
    pytest.importorskip('matplotlib')
    pytest.importorskip('mujoco')
    plots = tmp_path / 'plots'
    status, out, err = run_sweep(capsys, '--from', -30, '--to', 30, '--step', 5,
                                 '--plot-dir', plots, '--csv', tmp_path / 'sweep.csv')
    assert (status, err) == (0, '')
    names = sorted(os.listdir(plots))
    assert names == sorted(['contact_drift_vs_steering.png', 'contact_drift_over_kingpin.png',
                            'camber_full_turn.png', 'steer_jacking.png',
                            'kingpin_moment_vertical_load.png', 'jacking_height.png',
                            'road_wheel_angle.png'])
    for name in names:
        data = (plots / name).read_bytes()
        assert data.startswith(b'\x89PNG\r\n\x1a\n') and len(data) > 10000
        assert f'wrote {plots / name}' in out


AXLE_COLUMNS = (['steering_wheel_angle_rad', 'bicycle_angle_rad']
                + [f'{side}_{name}' for side in ('left', 'right')
                   for name in ['steering_angle_rad'] + COLUMNS[1:]]
                + ['steering_wheel_torque_nm', 'rack_force_n', 'body_lift_m', 'body_roll_rad',
                   'ackermann_error_rad', 'ackermann_percentage'])


def read_axle_csv(path):
    """Return the header and the rows of an axle CSV, empty fields as NaN."""
    with open(path, newline='', encoding='utf-8') as stream:
        rows = list(csv.reader(stream))
    return rows[0], np.array([[float(value) if value else math.nan for value in row]
                              for row in rows[1:]])


def expected_axle_row(axle, theta, loads):
    """Return the CSV row of one steering-wheel angle, from the core's scalar path."""
    state = solve_axle(axle, theta)
    moments = [kingpin_moment_at(side, wheel.contact_point, (0.0, 0.0, load))
               for side, wheel, load in zip(axle.sides, state.wheels, loads)]
    torque = steering_wheel_torque(state, moments)
    wheels = [[delta, wheel.camber, wheel.contact_drift, *wheel.wheel_center,
               *wheel.quaternion, *wheel.contact_point, wheel.jacking_height, moment,
               wheel.road_wheel_angle] for delta, wheel, moment in
              zip(state.steering_angles, state.wheels, moments)]
    return [theta, state.bicycle_angle, *wheels[0], *wheels[1], torque,
            torque / axle.rack_rate, state.body_lift, state.body_roll, state.ackermann_error,
            state.ackermann_percentage]


@pytest.mark.parametrize('linkage', ['rack', 'ackermann'])
def test_axle_csv_columns_and_values_equal_the_core(capsys, tmp_path, linkage):
    params = write_params(tmp_path / 'axle.yaml', (
        '/**:\n  ros__parameters:\n    track: 1.55\n'
        f'    linkage: {linkage}\n    left:\n      vertical_load: 4100.0\n'))
    output = tmp_path / 'axle.csv'
    status, out, err = run_sweep(capsys, '--axle', params, '--from', -500, '--to', 500,
                                 '--step', 125, '--csv', output)
    assert (status, out, err) == (0, '', '')
    header, rows = read_axle_csv(output)
    assert header == AXLE_COLUMNS
    axle = axle_from_parameters(dict(AXLE_DEFAULTS, track=1.55, linkage=linkage))
    np.testing.assert_allclose(np.degrees(rows[:, 0]), np.arange(-500.0, 500.1, 125.0),
                               rtol=0, atol=1e-12)
    expected = np.array([expected_axle_row(axle, theta, (4100.0, 4000.0))
                         for theta in rows[:, 0]])
    np.testing.assert_allclose(rows, expected, rtol=1e-12, atol=1e-12)
    # Undefined numbers are empty fields: near centre, and the ackermann linkage's rack.
    assert np.isnan(rows[4, AXLE_COLUMNS.index('ackermann_percentage')])
    assert np.isnan(rows[:, AXLE_COLUMNS.index('rack_force_n')]).all() == (linkage ==
                                                                           'ackermann')


def test_axle_bicycle_input_sweeps_the_bicycle_angle(capsys, tmp_path):
    output = tmp_path / 'axle.csv'
    status, _, err = run_sweep(capsys, '--axle', CONFIG / 'axle.yaml', '--input', 'bicycle',
                               '--from', -30, '--to', 30, '--step', 15, '--csv', output)
    assert (status, err) == (0, '')
    _, rows = read_axle_csv(output)
    np.testing.assert_allclose(np.degrees(rows[:, 1]), np.arange(-30.0, 30.1, 15.0), rtol=0,
                               atol=1e-10)


def test_axle_beyond_the_reach_is_one_line_with_the_reach(capsys):
    status, out, err = run_sweep(capsys, '--axle', CONFIG / 'axle.yaml', '--input', 'bicycle',
                                 '--from', -50, '--to', 10)
    assert (status, out) == (1, '')
    low, high = axle_from_parameters(AXLE_DEFAULTS).bicycle_angle_reach
    assert err == ('steer_tyre_sweep: error: bicycle angles from -50 to 10 deg go beyond the '
                   f"reach of this axle's rack linkage, {math.degrees(low):.6g} to "
                   f'{math.degrees(high):.6g} deg\n')


def test_axle_table_on_stdout(capsys):
    status, out, err = run_sweep(capsys, '--axle', CONFIG / 'axle.yaml', '--from', -360,
                                 '--to', 360, '--step', 360, '--vertical-load', 3000)
    assert (status, err) == (0, '')
    header, *rows = [line.split() for line in out.splitlines()]
    assert header[:4] == ['theta[deg]', 'psi_b[deg]', 'L_delta[deg]', 'L_camber[deg]']
    assert 'Q[Nm]' in header and 'ack_err[deg]' in header
    assert [float(value) for value in rows[1][:3]] == [0.0, 0.0, 0.0]
    axle = axle_from_parameters(AXLE_DEFAULTS)
    torque = expected_axle_row(axle, math.radians(360.0), (3000.0, 3000.0))[
        AXLE_COLUMNS.index('steering_wheel_torque_nm')]
    assert float(rows[2][header.index('Q[Nm]')]) == pytest.approx(torque, abs=5e-4)
