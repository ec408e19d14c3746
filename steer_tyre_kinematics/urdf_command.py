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
steer_tyre_urdf: a wheel's or an axle's params file from a URDF, and a URDF from a params file.

``steer_tyre_urdf import ROBOT.urdf --steering-joint J [--wheel-link L] [--base-frame B]
[-o PARAMS.yaml]`` derives one wheel (urdf.wheel_from_urdf) and writes the wheel node's params
file; ``--left-joint JL --right-joint JR`` an axle (urdf.axle_from_urdf) and the axle node's,
nested left:/right: as config/axle.yaml. Either way it prints the report a vehicle engineer
reads, in their signs: caster, kingpin inclination, scrub radius, mechanical trail, the kingpin
offset at the wheel centre, static camber and toe, the wheel radius, the joint limits, and the
track.

``steer_tyre_urdf export PARAMS.yaml [--prefix P] [--xacro] [-o FILE]`` is the other way: the
URDF (urdf.description_from_parameters), or with --xacro a xacro macro, of a wheel node's or
an axle node's params file; the file is an axle's when its parameters have left.* or right.*
(nested left:/right:, as config/axle.yaml) or track, else a wheel's.

Errors are one line and exit 1; the output file is replaced whole or not at all.
"""

import math
import shlex
import sys

import yaml

from .cli import ArgumentParser
from .files import read_limited
from .files import write_atomically
from .parameters import AXLE_DEFAULTS
from .parameters import axle_from_parameters
from .parameters import AXLE_TABLE
from .parameters import DEFAULTS
from .parameters import flattened
from .parameters import load_parameters_file
from .parameters import ParameterError
from .parameters import render_parameters_yaml
from .parameters import SPECS
from .parameters import WHEEL_TABLE
from .urdf import axle_from_urdf
from .urdf import AXLE_MACRO
from .urdf import description_from_parameters
from .urdf import MAX_DESCRIPTION_BYTES
from .urdf import UrdfError
from .urdf import wheel_from_urdf
from .urdf import WHEEL_MACRO

PROG = 'steer_tyre_urdf'
# The linkage the axle's params file names: a URDF has no tie rods, and the rack's default
# hardpoints are a passenger car's.
AXLE_LINKAGE = 'ackermann'
# Wheel centres further apart than this in x or z, m, are not mirror images: the report says so.
MIRROR_TOLERANCE = 1e-9


class UrdfCommandError(Exception):
    """Input the import cannot use; the message is one line for stderr."""


def build_parser():
    """Return the command-line parser of steer_tyre_urdf."""
    parser = ArgumentParser(
        prog=PROG, description='Derive the steering geometry of a wheel or an axle from the '
                               "vehicle's URDF: the nodes' params file and a report (import); "
                               'or write the URDF of a params file (export).')
    commands = parser.add_subparsers(dest='command', required=True, metavar='COMMAND',
                                     parser_class=ArgumentParser)
    _add_import_parser(commands)
    _add_export_parser(commands)
    return parser


def _add_import_parser(commands):
    """Add the import command's parser."""
    command = commands.add_parser(
        'import', help="write the wheel or axle node's params file from a URDF and report its "
                       'steering geometry',
        description="Write the wheel node's params file (--steering-joint) or the axle node's "
                    '(--left-joint and --right-joint) with the geometry the URDF gives, every '
                    'joint at 0, and print the steering-geometry report.')
    command.add_argument('urdf', metavar='ROBOT.urdf', help='the URDF file (xacro expanded)')
    add_wheel_arguments(command, 'one wheel')
    command.add_argument('--left-joint', metavar='JL', help='an axle: one steering joint')
    command.add_argument('--right-joint', metavar='JR', help='an axle: the other one (the '
                         'wheel on +y of the base frame is left, whatever the names)')
    command.add_argument('--left-wheel-link', metavar='L', help='the wheel link of --left-joint')
    command.add_argument('--right-wheel-link', metavar='L',
                         help='the wheel link of --right-joint')
    command.add_argument('-o', '--output', metavar='PARAMS.yaml',
                         help='write the params file here (replaced whole or not at all)')


def _add_export_parser(commands):
    """Add the export command's parser."""
    command = commands.add_parser(
        'export', help="write the URDF (or a xacro macro) of a wheel's or an axle's params file",
        description="Write the URDF of the wheel node's or the axle node's params file: root "
                    'link frame_id (frame C, or A for an axle), per wheel a knuckle on a '
                    'revolute steering joint about the kingpin (q = +delta, limits the reach '
                    'of delta) and a wheel on a continuous spin joint, mounted with its static '
                    "camber and toe. The file is an axle's when its parameters have left.* or "
                    'right.* (nested left: and right:, as config/axle.yaml) or track, else a '
                    "wheel's.")
    command.add_argument('params', metavar='PARAMS.yaml',
                         help="the wheel node's or the axle node's ROS 2 params file")
    command.add_argument('--prefix', metavar='P', default='',
                         help='written before every link and joint name but the root '
                              '(letters, digits, underscores; with --xacro the default of '
                              "the macro's prefix argument)")
    command.add_argument('--xacro', action='store_true',
                         help=f'write a xacro macro ({WHEEL_MACRO} or {AXLE_MACRO}, arguments '
                              'parent and prefix) for a robot xacro to include, instead of a '
                              'URDF')
    command.add_argument('-o', '--output', metavar='FILE',
                         help='write it here (replaced whole or not at all); default: stdout')


def add_wheel_arguments(parser, context):
    """
    Add --steering-joint, --wheel-link and --base-frame to parser: one wheel of a URDF.

    context: what the flags are for, at the start of their help ('with --urdf').
    """
    parser.add_argument('--steering-joint', metavar='J',
                        help=f'{context}: the steering joint (revolute or continuous)')
    parser.add_argument('--wheel-link', metavar='L',
                        help=f'{context}: the wheel link (default: the link below the joint '
                             'with the largest cylinder within 45 deg of y)')
    parser.add_argument('--base-frame', metavar='B',
                        help='the link of frame B of the URDF (REP-103: x forward, z up; '
                             'default: base_link, else the root)')


def _arguments_problem(arguments):
    """Return why the joint flags do not describe one wheel or one axle, or None."""
    axle = (arguments.left_joint, arguments.right_joint, arguments.left_wheel_link,
            arguments.right_wheel_link)
    if arguments.steering_joint is not None:
        if any(value is not None for value in axle):
            return ('--steering-joint is one wheel; --left-joint, --right-joint and their '
                    'wheel links an axle: give one or the other')
        return None
    if arguments.wheel_link is not None:
        return '--wheel-link goes with --steering-joint (an axle has --left-wheel-link, ...)'
    if arguments.left_joint is None or arguments.right_joint is None:
        return 'give --steering-joint J (a wheel) or both --left-joint and --right-joint (an axle)'
    return None


def read_description(path):
    """Return the bytes of a URDF file; UrdfCommandError when it cannot be read or is too large."""
    try:
        return read_limited(path, MAX_DESCRIPTION_BYTES)
    except OSError as error:
        raise UrdfCommandError(f'cannot read {path}: {error.strerror or error}') from None
    except ValueError as error:
        raise UrdfCommandError(f'{error}, more than a robot description may') from None


def _degrees(angle):
    return f'{math.degrees(angle):+.3f} deg'


def _outboard(wheel):
    """Return +1.0 for a wheel on +y of B (left), -1.0 on -y: the outboard direction."""
    return -1.0 if wheel.origin[1] < 0.0 else 1.0


def _limits_text(wheel):
    (lower, upper), (low, high) = wheel.joint_limits, wheel.steering_limits
    if not math.isfinite(lower):
        return 'none (continuous)'
    return (f'q in [{lower:.6g}, {upper:.6g}] rad, delta in [{math.degrees(low):.3f}, '
            f'{math.degrees(high):.3f}] deg')


def wheel_report(wheel, title):
    """
    Return the lines of one wheel's steering-geometry report, in the vehicle engineer's signs.

    Caster positive with the kingpin's top rearwards, kingpin inclination positive with its top
    inboard, scrub radius positive with the kingpin's ground point inboard of the contact point,
    mechanical trail positive with it ahead, camber negative with the wheel's top inboard, toe
    positive toe-in; each with the parameter it comes from (the package's signs).
    """
    p, g = wheel.parameters, wheel.geometry
    out = _outboard(wheel)
    camber, toe = p['static_camber'], p['static_toe']
    # The lowest rim point at zero steer, -R_w z_w(0), and P, both in C.
    contact = (p['wheel_radius'] * -math.sin(toe) * math.sin(camber),
               p['wheel_radius'] * math.cos(toe) * math.sin(camber))
    ground_x, ground_y, ground_z = g.ground_point
    u = g.kingpin_axis
    along = -(ground_x * u[0] + ground_y * u[1] + ground_z * u[2])
    offset = math.dist((0.0, 0.0, 0.0), tuple(c + along * a for c, a in zip(g.ground_point, u)))
    x, y, z = wheel.origin
    sign = 'q = +delta: the axis points up' if wheel.joint_sign > 0 else \
        'q = -delta: the axis points down'
    rows = (
        ('wheel centre (C)', f'x {x:.6f}  y {y:.6f}  z {z:.6f} m in {wheel.base_frame}'),
        ('wheel radius', f'{p["wheel_radius"]:.6g} m (width {wheel.wheel_width:.6g} m)'),
        ('caster', f'{_degrees(-p["caster_angle"])}, positive: top of the kingpin rearwards '
                   f'(caster_angle {p["caster_angle"]:.6g} rad)'),
        ('kingpin inclination', f'{_degrees(out * p["lean_angle"])}, positive: top inboard '
                                f'(lean_angle {p["lean_angle"]:.6g} rad)'),
        ('scrub radius', f'{out * (contact[1] - ground_y):+.6f} m, positive: kingpin at the '
                         f'ground inboard of the contact point (kingpin_offset_y '
                         f'{ground_y:.6g} m)'),
        ('mechanical trail', f'{ground_x - contact[0]:+.6f} m, positive: kingpin at the ground '
                             f'ahead of the contact point (kingpin_offset_x {ground_x:.6g} m)'),
        ('kingpin offset', f'{offset:.6f} m from the wheel centre to the kingpin axis'),
        ('static camber', f'{_degrees(-out * camber)}, negative: top inboard (static_camber '
                          f'{camber:.6g} rad)'),
        ('static toe', f'{_degrees(-out * toe)}, positive: toe-in (static_toe {toe:.6g} rad)'),
        ('joint limits', _limits_text(wheel)),
        ('joint sign', sign),
    )
    lines = [f'{title}: steering joint {wheel.steering_joint}, wheel link {wheel.wheel_link}']
    lines.extend(f'  {name:<21}{value}' for name, value in rows)
    return lines


def _wheel_values(wheel):
    """Return the wheel node's parameter values of a UrdfWheel over its defaults."""
    values = dict(DEFAULTS, **wheel.parameters, steering_joint_name=wheel.steering_joint)
    if SPECS['wheel_width'].reason_to_reject(wheel.wheel_width) is None:
        values['wheel_width'] = wheel.wheel_width
    return values


def _axle_values(axle):
    """Return the axle node's parameter values of a UrdfAxle over its defaults, checked."""
    values = dict(AXLE_DEFAULTS, linkage=AXLE_LINKAGE)
    values.update(axle.parameters)
    values.update((f'{side}.steering_joint_name', getattr(axle, side).steering_joint)
                  for side in ('left', 'right'))
    width = min(axle.left.wheel_width, axle.right.wheel_width)
    if AXLE_TABLE.specs['wheel_width'].reason_to_reject(width) is None:
        values['wheel_width'] = width
    try:
        axle_from_parameters(values)
    except ParameterError as error:
        raise UrdfCommandError(f'the axle does not fit the axle node: {error}') from None
    return values


def axle_report(axle):
    """Return the lines of an axle's report: each wheel's, then the track and frame A."""
    lines = []
    for side in ('left', 'right'):
        lines += wheel_report(getattr(axle, side), f'{side} wheel')
    x, y, z = axle.origin
    lines.append(f'axle: track {axle.track:.6f} m; frame A at x {x:.6f}  y {y:.6f}  z {z:.6f} m '
                 f'in {axle.base_frame}')
    (xl, _, zl), (xr, _, zr) = axle.left.origin, axle.right.origin
    if max(abs(xl - xr), abs(zl - zr)) > MIRROR_TOLERANCE:
        lines.append(f'  note: the wheel centres differ by x {xl - xr:+.3g} m, z {zl - zr:+.3g} '
                     'm; the params file places them at y = +-track/2 in A')
    lines.append(f'  linkage: not in a URDF; the params file says {AXLE_LINKAGE} with the '
                 'default wheelbase and steering_ratio: set them for this vehicle')
    return lines


def run_import(arguments, command):
    """
    Run steer_tyre_urdf import; return the report's lines.

    command: the command line, for the params file's header. Raises UrdfCommandError or
    UrdfError.
    """
    problem = _arguments_problem(arguments)
    if problem:
        raise UrdfCommandError(problem)
    description = read_description(arguments.urdf)
    if arguments.steering_joint is not None:
        wheel = wheel_from_urdf(description, arguments.steering_joint, arguments.wheel_link,
                                arguments.base_frame)
        lines = wheel_report(wheel, 'wheel')
        text = render_parameters_yaml(
            _wheel_values(wheel), f'Wheel of steering joint {wheel.steering_joint} of '
            f'{arguments.urdf}; frame C at {wheel.origin} m in {wheel.base_frame}.',
            WHEEL_TABLE, command)
    else:
        axle = axle_from_urdf(description, arguments.left_joint, arguments.right_joint,
                              arguments.left_wheel_link, arguments.right_wheel_link,
                              arguments.base_frame)
        lines = axle_report(axle)
        text = render_parameters_yaml(
            _axle_values(axle), f'Axle of steering joints {axle.left.steering_joint} (left) '
            f'and {axle.right.steering_joint} of {arguments.urdf}; frame A at {axle.origin} m '
            f'in {axle.base_frame}.', AXLE_TABLE, command)
    if arguments.output:
        try:
            write_atomically(arguments.output, text)
        except OSError as error:
            raise UrdfCommandError(f'cannot write {arguments.output}: '
                                   f'{error.strerror or error}') from None
        lines.append(f'wrote {arguments.output}')
    return lines


def is_axle_file(path):
    """
    Return whether a params file is an axle node's: its parameters have left.*, right.* or track.

    Whichever node its keys name; False for a file that does not read as YAML (the loader then
    says why).
    """
    try:
        with open(path, encoding='utf-8') as stream:
            document = yaml.safe_load(stream)
    except (OSError, ValueError, yaml.YAMLError, RecursionError):
        return False
    entries = document.values() if isinstance(document, dict) else ()
    for entry in entries:
        parameters = entry.get('ros__parameters') if isinstance(entry, dict) else None
        if isinstance(parameters, dict):
            try:
                names = [name for name, _ in flattened(parameters)]
            except ParameterError:
                return False
            if any(name == 'track' or name.startswith(('left.', 'right.')) for name in names):
                return True
    return False


def run_export(arguments, command):
    """
    Run steer_tyre_urdf export; return the lines to print (the text itself without -o).

    command: the command line, for the output's header. Raises UrdfCommandError or UrdfError.
    """
    axle = is_axle_file(arguments.params)
    try:
        values = load_parameters_file(arguments.params, table=AXLE_TABLE if axle else WHEEL_TABLE)
    except ParameterError as error:
        raise UrdfCommandError(str(error)) from None
    text = description_from_parameters(
        values, axle, arguments.prefix, arguments.xacro,
        f"{'Axle' if axle else 'Wheel'} of {arguments.params}.\nWritten by {command}")
    if not arguments.output:
        return [text.rstrip('\n')]
    try:
        write_atomically(arguments.output, text)
    except OSError as error:
        raise UrdfCommandError(f'cannot write {arguments.output}: '
                               f'{error.strerror or error}') from None
    return [f'wrote {arguments.output}']


def main(argv=None):
    """Entry point of steer_tyre_urdf; returns the process exit status."""
    argv = sys.argv[1:] if argv is None else list(argv)
    parser = build_parser()
    arguments = parser.parse_args(argv)
    run = run_export if arguments.command == 'export' else run_import
    try:
        print('\n'.join(run(arguments, shlex.join([PROG, *argv]))))
    except (UrdfCommandError, UrdfError) as error:
        print(f'{PROG}: error: {error}', file=sys.stderr)
        return 1
    except OSError as error:    # stdout closed early: steer_tyre_urdf import ... | head
        print(f'{PROG}: error: {error.strerror or error}', file=sys.stderr)
        return 1
    return 0


if __name__ == '__main__':
    sys.exit(main())
