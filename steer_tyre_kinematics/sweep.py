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
steer_tyre_sweep: the wheel state over a range of steering angles, as a table, a CSV or figures.

The geometry comes from a ROS 2 params file (the node's own loader), then the flags on top, then
the node's defaults. Angles on this command line are in degrees and lengths in metres; the CSV is
in SI units (rad, m) with one row per steering angle.

With --urdf ROBOT.urdf --steering-joint J the geometry is the URDF's (urdf.wheel_from_urdf):
positions and orientations are in its base frame B, a last column joint_position_rad gives the
joint's position q at each delta, and angles beyond the joint's limits are beyond the reach.

With --axle PARAMS.yaml the sweep is of the steered axle (axle.py) instead: the steering-wheel
angle theta (or with --input bicycle the bicycle angle psi_b), with the columns of
interface.AXLE_OUTPUTS; the axle's parameters come from that file over the axle's defaults.
"""

import importlib
import math
import os
import sys

import numpy as np

from .axle import solve_axle
from .axle import steering_wheel_angle_from_bicycle_angle
from .cli import ArgumentParser
from .files import write_atomically
from .interface import AXLE_OUTPUTS
from .interface import AXLE_QUANTITIES
from .interface import axle_quantity_values
from .interface import Column
from .interface import DEGREES
from .interface import output_numbers
from .interface import OUTPUTS
from .interface import quantity_values
from .kinematics import road_wheel_angle_reach
from .kinematics import solve
from .kinematics import steering_angle_from_road_wheel_angle
from .parameters import axle_from_parameters
from .parameters import AXLE_INPUT_ANGLES
from .parameters import AXLE_TABLE
from .parameters import DEFAULTS
from .parameters import geometry_from_parameters
from .parameters import INPUT_ANGLE_CHOICES
from .parameters import load_parameters_file
from .parameters import ParameterError
from .parameters import SPECS
from .urdf import state_in_base
from .urdf import UrdfError
from .urdf import wheel_from_urdf
from .urdf_command import add_wheel_arguments
from .urdf_command import read_description
from .urdf_command import UrdfCommandError

# The steering angle, then the columns of interface.OUTPUTS in its order.
COLUMNS = (Column('delta_rad', 'delta[deg]', DEGREES),) + tuple(
    column for output in OUTPUTS for column in output.columns)
CSV_COLUMNS = tuple(column.csv for column in COLUMNS)
# With --urdf: the same, then the URDF joint's position q.
URDF_COLUMNS = COLUMNS + (Column('joint_position_rad', 'q[deg]', DEGREES),)
# The axle's: every column of interface.AXLE_OUTPUTS, the steering-wheel angle first.
AXLE_COLUMNS = tuple(column for output in AXLE_OUTPUTS for column in output.columns)
# The default --from, --to and --step (deg) of what is swept.
RANGES = {'kingpin': (-45.0, 45.0, 1.0), 'road_wheel': (-45.0, 45.0, 1.0),
          'steering_wheel': (-540.0, 540.0, 10.0), 'bicycle': (-35.0, 35.0, 1.0)}

# The flags of the wheel's parameters: flag -> (parameter name, factor from the flag's unit to the
# parameter's SI unit, metavar, help).
PARAMETER_FLAGS = {
    '--caster': ('caster_angle', math.pi / 180.0, 'DEG', 'caster angle phi, deg'),
    '--lean': ('lean_angle', math.pi / 180.0, 'DEG', 'lean angle theta, deg'),
    '--offset-x': ('kingpin_offset_x', 1.0, 'M', 'kingpin offset s_a, m'),
    '--offset-y': ('kingpin_offset_y', 1.0, 'M', 'kingpin offset s_b, m'),
    '--radius': ('wheel_radius', 1.0, 'M', 'wheel radius R_w, m'),
    '--static-camber': ('static_camber', math.pi / 180.0, 'DEG',
                        'static camber gamma0, deg: the camber at delta = 0'),
    '--static-toe': ('static_toe', math.pi / 180.0, 'DEG',
                     'static toe tau0, deg: the road-wheel angle at delta = 0, positive left'),
    '--vertical-load': ('vertical_load', 1.0, 'N',
                        'vertical load F_z on the tyre for the kingpin moment, N '
                        f"(default: the node's, {DEFAULTS['vertical_load']:g})"),
}

VALIDATION_EXTRA = 'pip install steer_tyre_kinematics[validation]'


class SweepError(Exception):
    """Input the sweep cannot use; the message is one line for stderr."""


def build_parser():
    """Return the command-line parser of steer_tyre_sweep."""
    parser = ArgumentParser(
        prog='steer_tyre_sweep',
        description='Sweep the steering angle and report camber, contact drift, wheel pose and '
                    'contact point in frame C (REP-103: x forward, y left, z up).')
    parser.add_argument('--params-file', metavar='YAML',
                        help='ROS 2 params file of the node; flags override its values')
    for flag, (_, _, metavar, help_text) in PARAMETER_FLAGS.items():
        parser.add_argument(flag, type=float, metavar=metavar, help=help_text)
    parser.add_argument('--input-angle', choices=INPUT_ANGLE_CHOICES,
                        help='what --from, --to and --step sweep: kingpin (delta, the default '
                             'unless the params file says otherwise) or road_wheel (psi, the '
                             'heading of the wheel in the ground plane)')
    parser.add_argument('--axle', metavar='YAML',
                        help='sweep the steered axle of this ROS 2 params file (of the axle '
                             'node, steer_axle_kinematics; config/axle.yaml) instead of one '
                             'wheel')
    parser.add_argument('--input', choices=AXLE_INPUT_ANGLES,
                        help='with --axle, what --from, --to and --step sweep: steering_wheel '
                             '(theta, the default) or bicycle (psi_b)')
    parser.add_argument('--urdf', metavar='ROBOT.urdf',
                        help="take the wheel's geometry from this URDF (with --steering-joint); "
                             'positions and orientations are then in its base frame')
    add_wheel_arguments(parser, 'with --urdf')
    parser.add_argument('--from', dest='start', type=float, metavar='DEG',
                        help='first angle swept, deg (default: -45; with --axle -540, or -35 '
                             'for --input bicycle)')
    parser.add_argument('--to', dest='stop', type=float, metavar='DEG',
                        help='last angle swept, deg, included (default: 45; with --axle 540, '
                             'or 35 for --input bicycle)')
    parser.add_argument('--step', type=float, metavar='DEG',
                        help='step of the angle swept, deg, > 0 (default: 1; with --axle 10, '
                             'or 1 for --input bicycle)')
    parser.add_argument('--csv', metavar='FILE',
                        help='write the sweep to FILE as CSV in SI units instead of the table')
    parser.add_argument('--plot-dir', metavar='DIR',
                        help='write PNG figures into DIR (needs matplotlib and mujoco)')
    return parser


def steering_angles(start_deg, stop_deg, step_deg):
    """
    Return the steering angles start, start + step, ..., stop, in rad, as a numpy array.

    Both ends are included; when stop - start is not a whole number of steps (to 1e-9 of a step),
    the last angle is the largest start + k step below stop. Raises SweepError on bad input.
    """
    for name, value in (('--from', start_deg), ('--to', stop_deg), ('--step', step_deg)):
        if not math.isfinite(value):
            raise SweepError(f'{name} must be a finite number of degrees, got {value!r}')
    if not step_deg > 0.0:
        raise SweepError(f'--step must be > 0 deg, got {step_deg!r}')
    if start_deg > stop_deg:
        raise SweepError(f'--from ({start_deg!r} deg) must not exceed --to ({stop_deg!r} deg)')
    steps = (stop_deg - start_deg) / step_deg
    if steps > 1e6:
        raise SweepError(f'--step {step_deg!r} deg gives more than a million angles')
    if abs(steps - round(steps)) < 1e-9:
        count, last_deg = round(steps), stop_deg
    else:
        count = math.floor(steps)
        last_deg = start_deg + count * step_deg
    if count == 0:
        return np.radians(np.array([start_deg]))
    # Interpolating between the ends keeps both exact and symmetric ranges symmetric.
    fractions = np.arange(count + 1) / count
    return np.radians(start_deg * (1.0 - fractions) + last_deg * fractions)


def steering_angles_of_road_wheel_angles(geometry, psi):
    """Return the steering angles (rad) of road-wheel angles psi (rad); SweepError if beyond."""
    deltas = steering_angle_from_road_wheel_angle(geometry, psi)
    if not np.isfinite(deltas).all():
        low, high = road_wheel_angle_reach(geometry)
        raise SweepError(f'road-wheel angles from {math.degrees(psi.min()):g} to '
                         f'{math.degrees(psi.max()):g} deg go beyond the reach of this kingpin, '
                         f'{math.degrees(low):.6g} to {math.degrees(high):.6g} deg')
    return deltas


def urdf_wheel(arguments):
    """Return the urdf.UrdfWheel of --urdf and --steering-joint (and their flags), or None."""
    if arguments.urdf is None:
        return None
    try:
        return wheel_from_urdf(read_description(arguments.urdf), arguments.steering_joint,
                               arguments.wheel_link, arguments.base_frame)
    except (UrdfError, UrdfCommandError) as error:
        raise SweepError(f'--urdf {arguments.urdf}: {error}') from None


def joint_range(wheel, deltas, explicit):
    """
    Return the deltas (rad) of a sweep within the joint's limits.

    explicit: --from or --to was given; then an angle beyond the limits is beyond the reach, a
    SweepError. Else the default range is cut to the limits.
    """
    low, high = wheel.steering_limits
    if explicit and not (low <= deltas.min() and deltas.max() <= high):
        raise SweepError(f'steering angles from {math.degrees(deltas.min()):g} to '
                         f'{math.degrees(deltas.max()):g} deg go beyond the reach of joint '
                         f'{wheel.steering_joint} of --urdf, {math.degrees(low):.6g} to '
                         f'{math.degrees(high):.6g} deg')
    within = deltas[(low <= deltas) & (deltas <= high)]
    if not within.size:
        raise SweepError(f'no angle of the sweep lies within the reach of joint '
                         f'{wheel.steering_joint} of --urdf, {math.degrees(low):.6g} to '
                         f'{math.degrees(high):.6g} deg: set --from and --to')
    return within


def values_from_arguments(arguments, wheel=None):
    """Return the parameter values: params file (or URDF), then flags, then the defaults."""
    values = (load_parameters_file(arguments.params_file) if arguments.params_file
              else dict(DEFAULTS))
    if wheel is not None:
        values.update(wheel.parameters)
    for flag, (name, factor, _, _) in PARAMETER_FLAGS.items():
        value = _flag_value(arguments, flag)
        if value is not None:
            reason = SPECS[name].reason_to_reject(value * factor)
            if reason:
                raise SweepError(f'{flag} {value!r}: {reason}')
            values[name] = value * factor
    if arguments.input_angle is not None:
        values['input_angle'] = arguments.input_angle
    geometry_from_parameters(values)
    return values


def _flag_value(arguments, flag):
    """Return the value of a PARAMETER_FLAGS flag ('--offset-x') in arguments, None if unset."""
    return getattr(arguments, flag.removeprefix('--').replace('-', '_'))


def _geometry_flags_given(arguments):
    """Return the PARAMETER_FLAGS flags of the wheel's geometry (not its load) that are set."""
    return [flag for flag, (name, _, _, _) in PARAMETER_FLAGS.items()
            if name != 'vertical_load' and _flag_value(arguments, flag) is not None]


def urdf_arguments_problem(arguments):
    """Return why the --urdf flags do not go with the others, or None."""
    urdf_flags = [f'--{flag.replace("_", "-")}' for flag in ('steering_joint', 'wheel_link',
                                                             'base_frame')
                  if getattr(arguments, flag) is not None]
    if arguments.urdf is None:
        return f'{", ".join(urdf_flags)} need --urdf' if urdf_flags else None
    if arguments.steering_joint is None:
        return '--urdf needs --steering-joint'
    geometry_flags = _geometry_flags_given(arguments)
    geometry_flags += [flag for flag, value in (('--params-file', arguments.params_file),
                                                ('--axle', arguments.axle)) if value is not None]
    if geometry_flags:
        return f'--urdf gives the geometry: {", ".join(geometry_flags)} cannot go with it'
    return None


def axle_arguments_problem(arguments):
    """Return why the flags do not go with the way the sweep was asked for, or None."""
    urdf_problem = urdf_arguments_problem(arguments)
    if urdf_problem:
        return urdf_problem
    if arguments.axle is None:
        return '--input needs --axle (one wheel sweeps --input-angle)' if arguments.input \
            else None
    wheel_flags = _geometry_flags_given(arguments)
    wheel_flags += [flag for flag, value in (('--params-file', arguments.params_file),
                                             ('--input-angle', arguments.input_angle))
                    if value is not None]
    if wheel_flags:
        return (f'{", ".join(wheel_flags)} set one wheel; with --axle, set left.* and right.* '
                'in the --axle file')
    return None


def axle_values_from_arguments(arguments):
    """Return the axle's parameter values: the --axle file, then --vertical-load for both."""
    values = load_parameters_file(arguments.axle, table=AXLE_TABLE)
    if arguments.vertical_load is not None:
        for side in ('left', 'right'):
            name = f'{side}.vertical_load'
            reason = AXLE_TABLE.specs[name].reason_to_reject(arguments.vertical_load)
            if reason:
                raise SweepError(f'--vertical-load {arguments.vertical_load!r}: {reason}')
            values[name] = arguments.vertical_load
    return values


def axle_steering_wheel_angles(axle, angles, swept):
    """Return theta (rad) of the swept angles (rad): theta or psi_b; SweepError if beyond."""
    if swept == 'bicycle':
        thetas, (low, high), what = (steering_wheel_angle_from_bicycle_angle(axle, angles),
                                     axle.bicycle_angle_reach, 'bicycle angles')
    else:
        thetas, (low, high), what = angles, axle.reach, 'steering-wheel angles'
    if not (np.isfinite(thetas).all() and low <= angles.min() and angles.max() <= high):
        raise SweepError(f'{what} from {math.degrees(angles.min()):g} to '
                         f'{math.degrees(angles.max()):g} deg go beyond the reach of this '
                         f"axle's {axle.linkage} linkage, {math.degrees(low):.6g} to "
                         f'{math.degrees(high):.6g} deg')
    return thetas


def axle_sweep_numbers(axle, thetas, values):
    """
    Return the (n, len(AXLE_COLUMNS)) numbers of an axle sweep over thetas (rad, (n,)), SI.

    Each wheel's kingpin moment is that of its vertical load (side.vertical_load) alone, as the
    node's without tyre wrenches.
    """
    wrenches = [((0.0, 0.0, values[f'{side.name}.vertical_load']), None) for side in axle.sides]
    quantities = axle_quantity_values(axle, solve_axle(axle, thetas), wrenches)
    return np.column_stack([output_numbers(output, quantities, thetas.shape, AXLE_QUANTITIES)
                            for output in AXLE_OUTPUTS])


def sweep_numbers(geometry, deltas, vertical_load, wheel=None):
    """
    Return the (n, len(COLUMNS)) numbers of a sweep over deltas (rad, (n,)), in SI units.

    The kingpin moment is that of the vertical load (N) alone, as the node's without a wrench.
    wheel: a urdf.UrdfWheel of geometry, or None. With it the positions are in its frame B and
    the numbers have URDF_COLUMNS: the last is the joint position q = joint_sign delta.
    """
    state = solve(geometry, deltas)
    values = quantity_values(geometry, state, (0.0, 0.0, vertical_load))
    if wheel is not None:
        values = tuple(state_in_base(state, wheel.origin)) + values[len(state):]
    numbers = [deltas] + [output_numbers(output, values, deltas.shape) for output in OUTPUTS]
    if wheel is not None:
        numbers.append(wheel.joint_sign * deltas)
    return np.column_stack(numbers)


def csv_text(numbers, columns=COLUMNS):
    """
    Return the CSV document (header and one row per angle, floats as repr) of a sweep.

    NaN, a number that is undefined there (the axle's Ackermann percentage near centre, its rack
    force for the ackermann linkage), is an empty field.
    """
    lines = [','.join(column.csv for column in columns)]
    lines.extend(','.join('' if value != value else repr(value) for value in row)
                 for row in numbers.tolist())
    return '\n'.join(lines) + '\n'


def table_text(numbers, columns=COLUMNS):
    """Return a readable table of a sweep: the columns with a title, in their units."""
    shown = [index for index, column in enumerate(columns) if column.title]
    header = [columns[index].title for index in shown]
    columns = numbers[:, shown] * np.array([columns[index].scale for index in shown])
    width = max(len(title) for title in header) + 1
    lines = [''.join(title.rjust(width) for title in header)]
    # Adding 0.0 turns -0.0 into 0.0, so that the unsteered row reads 0.000, not -0.000.
    lines.extend(''.join(f'{value + 0.0:{width}.3f}' for value in row.round(3))
                 for row in columns)
    return '\n'.join(lines) + '\n'


def _figures_module():
    """Return the figures module, raising SweepError when matplotlib or mujoco is missing."""
    try:
        from . import figures
        importlib.import_module('mujoco')
    except ImportError as error:
        missing = (error.name or 'a module').split('.')[0]
        raise SweepError(f'--plot-dir needs the validation extra ({missing} is missing): '
                         f'{VALIDATION_EXTRA}') from None
    return figures


def _check_outputs(arguments):
    """Raise SweepError unless the CSV's directory exists and the plot directory can be made."""
    if arguments.csv:
        directory = os.path.dirname(os.path.realpath(arguments.csv))
        if not os.path.isdir(directory):
            raise SweepError(f'cannot write --csv {arguments.csv}: {directory} is not a directory')
    if arguments.plot_dir:
        try:
            os.makedirs(arguments.plot_dir, exist_ok=True)
        except OSError as error:
            raise SweepError(f'cannot create --plot-dir {arguments.plot_dir}: '
                             f'{error.strerror or error}') from None


def swept_angles(arguments, swept):
    """Return the angles (rad) of --from, --to and --step, each defaulting for what is swept."""
    defaults = RANGES[swept]
    return steering_angles(*(default if value is None else value for value, default in zip(
        (arguments.start, arguments.stop, arguments.step), defaults)))


def run_axle(arguments):
    """Run the axle sweep the parsed arguments describe; raises SweepError or ParameterError."""
    swept = arguments.input or AXLE_INPUT_ANGLES[0]
    angles = swept_angles(arguments, swept)
    values = axle_values_from_arguments(arguments)
    axle = axle_from_parameters(values)
    thetas = axle_steering_wheel_angles(axle, angles, swept)
    figures = _figures_module() if arguments.plot_dir else None
    loads = tuple(values[f'{side}.vertical_load'] for side in ('left', 'right'))
    if figures and not min(loads) > 0.0:
        raise SweepError('--plot-dir needs vertical loads > 0 N: the torque figure shows their '
                         f'steering-wheel torque, got left {loads[0]!r}, right {loads[1]!r}')
    _check_outputs(arguments)
    numbers = axle_sweep_numbers(axle, thetas, values)
    _write_outputs(arguments, numbers, AXLE_COLUMNS, figures and (
        lambda: figures.write_axle_figures(axle, thetas, arguments.plot_dir, loads)))


def _write_outputs(arguments, numbers, columns, write_figures):
    """Write the CSV (or the table on stdout) and the figures (write_figures() or None)."""
    if arguments.csv:
        try:
            write_atomically(arguments.csv, csv_text(numbers, columns))
        except OSError as error:
            raise SweepError(f'cannot write --csv {arguments.csv}: '
                             f'{error.strerror or error}') from None
    if write_figures:
        try:
            paths = write_figures()
        except OSError as error:
            raise SweepError(f'cannot write figures into --plot-dir {arguments.plot_dir}: '
                             f'{error.strerror or error}') from None
        for path in paths:
            print(f'wrote {path}')
    if not arguments.csv:
        sys.stdout.write(table_text(numbers, columns))


def run(arguments):
    """Run the sweep the parsed arguments describe; raises SweepError or ParameterError."""
    problem = axle_arguments_problem(arguments)
    if problem:
        raise SweepError(problem)
    if arguments.axle is not None:
        return run_axle(arguments)
    wheel = urdf_wheel(arguments)
    values = values_from_arguments(arguments, wheel)
    deltas = swept_angles(arguments, values['input_angle'])
    geometry = geometry_from_parameters(values) if wheel is None else wheel.geometry
    if values['input_angle'] == 'road_wheel':
        deltas = steering_angles_of_road_wheel_angles(geometry, deltas)
    if wheel is not None:
        deltas = joint_range(wheel, deltas, (arguments.start, arguments.stop) != (None, None))
    figures = _figures_module() if arguments.plot_dir else None
    if figures and not values['vertical_load'] > 0.0:
        raise SweepError('--plot-dir needs a vertical load > 0 N: the moment figure shows its '
                         f"lever arm, got {values['vertical_load']!r}")
    _check_outputs(arguments)
    numbers = sweep_numbers(geometry, deltas, values['vertical_load'], wheel)
    _write_outputs(arguments, numbers, COLUMNS if wheel is None else URDF_COLUMNS, figures and (
        lambda: figures.write_sweep_figures(geometry, deltas, arguments.plot_dir,
                                            values['vertical_load'])))


def main(argv=None):
    """Entry point of steer_tyre_sweep; returns the process exit status."""
    parser = build_parser()
    arguments = parser.parse_args(argv)
    try:
        run(arguments)
    except (SweepError, ParameterError) as error:
        print(f'{parser.prog}: error: {error}', file=sys.stderr)
        return 1
    except OSError as error:
        print(f'{parser.prog}: error: {error.strerror or error}', file=sys.stderr)
        return 1
    return 0


if __name__ == '__main__':
    sys.exit(main())
