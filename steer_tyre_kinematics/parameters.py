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
The node's parameters: names, defaults, ranges and descriptions, in one place.

The node declares its ROS parameters from PARAMETERS; the command-line tools read the same ROS 2
params YAML files through load_parameters_file(); the files in config/ are written by
render_parameters_yaml(). No rclpy import: the tools work without a ROS graph.

Run ``python -m steer_tyre_kinematics.parameters CONFIG_DIR`` to rewrite config/.
"""

from dataclasses import dataclass
import math
import os
import re
import sys

import yaml

from .interface import NODE_NAME
from .kinematics import KingpinGeometry

INPUT_QOS_CHOICES = ('reliable', 'best_effort')
# What the steering input is; the first is the default.
INPUT_ANGLE_CHOICES = ('kingpin', 'road_wheel')
# The first is the default: the fastest correct executor measured by bench/run.py.
EXECUTOR_CHOICES = ('events', 'single_threaded')


@dataclass(frozen=True)
class ParameterSpec:
    """One ROS parameter: its name, default, meaning, unit, paper symbol and allowed values."""

    name: str
    default: object
    meaning: str
    unit: str = ''
    symbol: str = ''
    minimum: float = None
    maximum: float = None
    choices: tuple = ()
    read_only: bool = False

    @property
    def description(self):
        """Return the ParameterDescriptor description: meaning, unit and paper symbol."""
        if not self.unit:
            return self.meaning
        symbol = f', paper symbol {self.symbol}' if self.symbol else ''
        return f'{self.meaning} [{self.unit}]{symbol}'

    def allowed(self):
        """Return the allowed values in words, e.g. 'a double in [-1.5, 1.5] rad'."""
        if self.minimum is not None:
            return f'a double in [{self.minimum}, {self.maximum}] {self.unit}'
        if self.choices:
            return 'one of ' + ', '.join(repr(choice) for choice in self.choices)
        return 'a string'

    def reason_to_reject(self, value):
        """Return why value is not allowed for this parameter, or None when it is."""
        expected = float if self.minimum is not None else str
        if not isinstance(value, expected):
            return f'{self.name} must be {self.allowed()}, got {type(value).__name__} {value!r}'
        if self.minimum is not None and not (
                math.isfinite(value) and self.minimum <= value <= self.maximum):
            return f'{self.name} must be {self.allowed()}, got {value!r}'
        if self.choices and value not in self.choices:
            return f'{self.name} must be {self.allowed()}, got {value!r}'
        return None


PARAMETERS = (
    ParameterSpec(
        'caster_angle', math.radians(-5.0),
        'Caster angle of the kingpin, about y_c; negative tilts its top rearwards '
        "(the paper's example: -5 deg)", 'rad', 'phi', -1.5, 1.5),
    ParameterSpec(
        'lean_angle', math.radians(13.0),
        'Lean (inclination) angle of the kingpin, about x_c; positive tilts its top towards -y, '
        "inwards for a left wheel (the paper's example: 13 deg)", 'rad', 'theta', -1.5, 1.5),
    ParameterSpec(
        'kingpin_offset_x', 0.03,
        'x_c of the point P where the kingpin axis meets the ground; positive is ahead of the '
        'wheel centre', 'm', 's_a', -2.0, 2.0),
    ParameterSpec(
        'kingpin_offset_y', -0.02,
        'y_c of the point P where the kingpin axis meets the ground; negative is to the right, '
        'inboard of a left wheel', 'm', 's_b', -2.0, 2.0),
    ParameterSpec(
        'wheel_radius', 0.3,
        'Radius of the rigid wheel disc; the ground is at z_c = -R_w', 'm', 'R_w', 0.01, 5.0),
    ParameterSpec(
        'vertical_load', 4000.0,
        'Vertical load of the ground on the tyre at T, used for kingpin_moment while no '
        'tyre_wrench is in force (4000 N: the front-left load of a 1,600 kg car with 51 % on '
        'the front axle)', 'N', 'F_z', 0.0, 200000.0),
    ParameterSpec(
        'tyre_wrench_timeout', 0.5,
        'Age on the node clock after which the last tyre_wrench no longer applies and the '
        'static vertical_load does again; 0: it never expires', 's', '', 0.0, 3600.0),
    ParameterSpec(
        'marker_rate', 10.0,
        'Highest rate of the RViz markers (visualization_msgs/msg/MarkerArray on markers), '
        'published with the latest state only while subscribed; 0: no markers', 'Hz', '',
        0.0, 100.0),
    ParameterSpec(
        'wheel_width', 0.2,
        'Width of the wheel cylinder in the markers', 'm', '', 0.01, 2.0),
    ParameterSpec(
        'diagnostics_period', 1.0,
        'Period of the status of the steering input on /diagnostics; 0: no diagnostics', 's', '',
        0.0, 3600.0),
    ParameterSpec(
        'input_timeout', 1.0,
        'Age on the node clock of the last valid steering input after which /diagnostics warns',
        's', '', 0.01, 3600.0),
    ParameterSpec(
        'frame_id', 'wheel_body',
        'Header frame_id of the outputs: frame C, fixed to the car at the unsteered wheel '
        'centre'),
    ParameterSpec(
        'tf_child_frame', '',
        'TF frame of the wheel: when set, the node publishes on /tf (tf2_msgs/msg/TFMessage) '
        'per input the transforms from frame_id to it (the wheel pose) and from it to '
        '<tf_child_frame>_contact (the tyre contact frame); empty: no TF'),
    ParameterSpec(
        'steering_joint', '',
        'JointState joint whose position is the steering angle delta [rad]; empty: subscribe '
        'to steering_angle (std_msgs/msg/Float64) instead'),
    ParameterSpec(
        'input_angle', INPUT_ANGLE_CHOICES[0],
        'What the steering input is: kingpin (delta [rad], the rotation about the kingpin '
        'axis) or road_wheel (psi [rad], the heading of the wheel in the ground plane, positive '
        'left; the node solves delta from it)', choices=INPUT_ANGLE_CHOICES),
    ParameterSpec(
        'input_qos', 'reliable',
        'Reliability of the input subscription, reliable or best_effort; read-only',
        choices=INPUT_QOS_CHOICES, read_only=True),
    ParameterSpec(
        'executor', EXECUTOR_CHOICES[0],
        'Executor the node spins on: events (rclpy.experimental.EventsExecutor) or '
        "single_threaded (rclpy's SingleThreadedExecutor); read-only",
        choices=EXECUTOR_CHOICES, read_only=True),
)

SPECS = {spec.name: spec for spec in PARAMETERS}
DEFAULTS = {spec.name: spec.default for spec in PARAMETERS}
GEOMETRY_PARAMETERS = ('caster_angle', 'lean_angle', 'kingpin_offset_x', 'kingpin_offset_y',
                       'wheel_radius')
MIRRORED_PARAMETERS = ('lean_angle', 'kingpin_offset_y')


class ParameterError(ValueError):
    """A parameter value or params file that cannot be used; the message is one line."""


def geometry_from_parameters(values):
    """
    Return the KingpinGeometry of a mapping of parameter values.

    Missing geometry parameters take their defaults; every present one is checked against its
    spec. Raises ParameterError naming the parameter and its allowed values.
    """
    merged = {name: values.get(name, DEFAULTS[name]) for name in GEOMETRY_PARAMETERS}
    for name, value in merged.items():
        reason = SPECS[name].reason_to_reject(value)
        if reason:
            raise ParameterError(reason)
    try:
        return KingpinGeometry(**merged)
    except ValueError as error:
        raise ParameterError(str(error)) from None


def mirrored(values):
    """Return the parameter values of the mirror-image wheel (y -> -y)."""
    return {name: -value if name in MIRRORED_PARAMETERS else value
            for name, value in values.items()}


def node_key_matches(key, fully_qualified_name):
    """Return whether a params-file key such as '/**' or 'ns/name' selects the node."""
    key = key if key.startswith('/') else '/' + key
    pattern = ''.join(
        '(/[^/]+)*' if token == '**' else '/' + re.escape(token).replace(r'\*', '[^/]*')
        for token in key.strip('/').split('/'))
    return re.fullmatch(pattern, fully_qualified_name) is not None


def load_parameters_file(path, namespace='/', node_name=NODE_NAME):
    """
    Return the parameter values a ROS 2 params YAML file gives the node, over the defaults.

    Keys select the node as ros2 does: its name, its namespaced name or wildcards ('/**').
    Entries apply in file order, later ones winning. Unknown parameters (use_sim_time, say)
    are ignored; known ones are checked against their specs. Raises ParameterError.
    """
    try:
        with open(path, encoding='utf-8') as stream:
            document = yaml.safe_load(stream)
    except OSError as error:
        raise ParameterError(f'cannot read params file {path}: {error.strerror}') from None
    except yaml.YAMLError as error:
        raise ParameterError(f'params file {path} is not valid YAML: '
                             f'{" ".join(str(error).split())}') from None
    if not isinstance(document, dict):
        raise ParameterError(f'params file {path} must map node names to ros__parameters')
    fully_qualified_name = '/'.join(('', namespace.strip('/'), node_name)).replace('//', '/')
    values = dict(DEFAULTS)
    for key, entry in document.items():
        if not node_key_matches(str(key), fully_qualified_name):
            continue
        parameters = entry.get('ros__parameters') if isinstance(entry, dict) else None
        if not isinstance(parameters, dict):
            raise ParameterError(f'params file {path}: {key} has no ros__parameters mapping')
        for name, value in parameters.items():
            if name in SPECS:
                reason = SPECS[name].reason_to_reject(value)
                if reason:
                    raise ParameterError(f'params file {path}: {reason}')
                values[name] = value
    geometry_from_parameters(values)
    return values


def render_parameters_yaml(values, comment):
    """Return a params YAML document for every node ('/**') holding the given values."""
    lines = [f'# {comment}', '# Written by: python -m steer_tyre_kinematics.parameters config',
             '/**:', '  ros__parameters:']
    for spec in PARAMETERS:
        value = values[spec.name]
        lines.append(f'    # {spec.description}')
        lines.append(f'    {spec.name}: {value!r}' if not isinstance(value, str)
                     else f"    {spec.name}: '{value}'")
    return '\n'.join(lines) + '\n'


CONFIG_FILES = {
    'front_left.yaml': ("Front-left wheel: the node's defaults.", DEFAULTS),
    'front_right.yaml': ('Front-right wheel: the mirror image of front_left.yaml.',
                         mirrored(DEFAULTS)),
}


def main(argv=None):
    """Write the config/ YAML files into the directory given on the command line."""
    argv = sys.argv[1:] if argv is None else argv
    if len(argv) != 1:
        print('usage: python -m steer_tyre_kinematics.parameters CONFIG_DIR', file=sys.stderr)
        return 2
    for file_name, (comment, values) in CONFIG_FILES.items():
        with open(os.path.join(argv[0], file_name), 'w', encoding='utf-8') as stream:
            stream.write(render_parameters_yaml(values, comment))
    return 0


if __name__ == '__main__':
    sys.exit(main())
