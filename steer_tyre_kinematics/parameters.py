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

Run ``python -m steer_tyre_kinematics.parameters CONFIG_DIR`` to rewrite config/: the params
files, and the URDF and xacro files of the default car that urdf.py makes of them.
"""

from collections.abc import Sequence
from dataclasses import dataclass
from dataclasses import replace
from functools import cached_property
import math
import os
import re
import sys

import yaml

from .axle import AxleGeometry
from .axle import AxleSide
from .axle import LINKAGES
from .axle import SIDES
from .files import write_atomically
from .interface import AXLE_NODE_NAME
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
    length: int = 0
    """0: a scalar; else a double array of this many elements, each in [minimum, maximum]."""

    @property
    def description(self):
        """Return the ParameterDescriptor description: meaning, unit and paper symbol."""
        if not self.unit:
            return self.meaning
        symbol = f', paper symbol {self.symbol}' if self.symbol else ''
        return f'{self.meaning} [{self.unit}]{symbol}'

    def allowed(self):
        """Return the allowed values in words, e.g. 'a double in [-1.5, 1.5] rad'."""
        if self.length:
            return (f'an array of {self.length} doubles, each in [{self.minimum}, '
                    f'{self.maximum}] {self.unit}')
        if self.minimum is not None:
            return f'a double in [{self.minimum}, {self.maximum}] {self.unit}'
        if self.choices:
            return 'one of ' + ', '.join(repr(choice) for choice in self.choices)
        return 'a string'

    def reason_to_reject(self, value):
        """Return why value is not allowed for this parameter, or None when it is."""
        if self.length:
            if isinstance(value, (str, bytes)) or not isinstance(value, Sequence):
                return (f'{self.name} must be {self.allowed()}, got {type(value).__name__} '
                        f'{value!r}')
            elements = list(value)
            if len(elements) != self.length or not all(
                    isinstance(element, float) for element in elements):
                return f'{self.name} must be {self.allowed()}, got {elements!r}'
        else:
            elements = [value]
            expected = float if self.minimum is not None else str
            if not isinstance(value, expected):
                return (f'{self.name} must be {self.allowed()}, got {type(value).__name__} '
                        f'{value!r}')
        if self.minimum is not None and not all(
                math.isfinite(element) and self.minimum <= element <= self.maximum
                for element in elements):
            return f'{self.name} must be {self.allowed()}, got {value!r}'
        if self.choices and value not in self.choices:
            return f'{self.name} must be {self.allowed()}, got {value!r}'
        if isinstance(value, str) and not is_utf8(value):
            return f'{self.name} must be UTF-8 text, got {value!r}'
        return None


def is_utf8(text):
    """Return whether a str encodes as UTF-8, as a ROS string field must (no lone surrogates)."""
    try:
        text.encode('utf-8')
    except UnicodeEncodeError:
        return False
    return True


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
        'Radius of the rigid wheel disc; the ground is the plane through its lowest point at '
        'delta = 0, z_c = -R_w for an upright wheel (-R_w cos(gamma0) with static camber)', 'm',
        'R_w', 0.01, 5.0),
    ParameterSpec(
        'static_camber', 0.0,
        'Static camber gamma0: the camber of the wheel as mounted on the knuckle, at delta = 0; '
        'positive tilts its spin axis up, the top of the wheel towards -y (inwards for a left '
        'wheel, which vehicle engineers call negative camber); 0: upright. Camber outputs '
        'include it', 'rad', '', -0.5, 0.5),
    ParameterSpec(
        'static_toe', 0.0,
        'Static toe tau0: the road-wheel angle of the wheel as mounted on the knuckle, at '
        'delta = 0; positive heads it left, towards +y (toe-out for a left wheel); 0: straight '
        'ahead. Road-wheel angle outputs and inputs include it', 'rad', '', -0.5, 0.5),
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
        'robot_description', '',
        "The vehicle's URDF (XML text, as robot_state_publisher takes it), read while "
        'urdf_steering_joint is set; empty: the latest on the robot_description topic '
        '(std_msgs/msg/String, transient local) instead'),
    ParameterSpec(
        'urdf_steering_joint', '',
        'URDF joint (revolute or continuous) the wheel steers about: when set, the geometry '
        '(caster_angle to wheel_radius, static camber and toe) and frame_id come from the '
        'URDF, set by the node, and the outputs are in frame B; empty: from the parameters'),
    ParameterSpec(
        'urdf_wheel_link', '',
        "URDF link of the wheel, whose cylinder gives the wheel's centre, radius and spin "
        'axis; empty: the wheel link below urdf_steering_joint'),
    ParameterSpec(
        'urdf_base_frame', '',
        'URDF link of frame B, the frame of the outputs with a URDF geometry; empty: base_link '
        'if the URDF has it, else its root link'),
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
                       'wheel_radius', 'static_camber', 'static_toe')
# Negated in the mirror-image wheel (y -> -y); of the arrays, the y component.
MIRRORED_PARAMETERS = ('lean_angle', 'kingpin_offset_y', 'static_camber', 'static_toe')
MIRRORED_ARRAYS = ('tie_rod_inner', 'tie_rod_outer')

# The steered axle's own parameters; each wheel's come after, under left. and right.
AXLE_PARAMETERS_OWN = (
    ParameterSpec(
        'track', 1.6,
        'Track of the axle: the distance between its two unsteered wheel centres, which lie at '
        'y_A = +-track/2', 'm', '', 0.1, 10.0),
    ParameterSpec(
        'wheelbase', 2.7,
        'Wheelbase: the distance from this axle back to the rear axle, on whose line ideal '
        'Ackermann steering places the turn centre', 'm', '', 0.1, 20.0),
    ParameterSpec(
        'wheel_radius', 0.3,
        'Radius of both rigid wheel discs; the ground under each is the plane through its '
        'lowest point at zero steer, z_A = -R_w for upright wheels', 'm', 'R_w', 0.01, 5.0),
    ParameterSpec(
        'linkage', LINKAGES[0],
        'How the steering-wheel angle steers the wheels: rack (a rack and two tie rods, from '
        'the hardpoints) or ackermann (bicycle angle = steering-wheel angle / steering_ratio, '
        'then an Ackermann map of ackermann_percentage)', choices=LINKAGES),
    ParameterSpec(
        'rack_gain', 0.008,
        'Rack travel per radian of steering-wheel angle (rack linkage); 0.008: 50 mm per turn',
        'm/rad', '', 0.0001, 1.0),
    ParameterSpec(
        'steering_ratio', 15.0,
        'Steering-wheel angle per bicycle angle (ackermann linkage)', '', '', 1.0, 100.0),
    ParameterSpec(
        'ackermann_percentage', 100.0,
        'Ackermann map of the ackermann linkage: 100 ideal Ackermann, 0 parallel steer, '
        'negative anti-Ackermann', '%', '', -200.0, 200.0),
)


def _lowered(meaning):
    """Return a meaning with its first letter in lower case, unless it starts an acronym (TF)."""
    return meaning if meaning[:2].isupper() else meaning[0].lower() + meaning[1:]


def mirrored(values):
    """Return the parameter values of the mirror-image wheel (y -> -y)."""
    def mirror(name, value):
        if name in MIRRORED_PARAMETERS:
            return 0.0 - value      # 0.0, not -0.0, for an upright, straight wheel
        if name in MIRRORED_ARRAYS:
            return [value[0], -value[1], value[2]]
        return value
    return {name: mirror(name, value) for name, value in values.items()}


def _side_parameters(side, specs):
    """Return the ParameterSpecs of one wheel of the axle, named side.name; right: mirrored."""
    defaults = {spec.name: spec.default for spec in specs}
    if side == 'right':
        defaults = mirrored(defaults)
    return tuple(replace(spec, name=f'{side}.{spec.name}', default=defaults[spec.name],
                         meaning=f'{side.capitalize()} wheel: {_lowered(spec.meaning)}')
                 for spec in specs)


# What the axle node's steering input angle is, and what steer_tyre_sweep --axle --input sweeps;
# the first is the default.
AXLE_INPUT_ANGLES = ('steering_wheel', 'bicycle')
# The axle node's inputs: those angles on their Float64 topics, or ackermann: the bicycle angle
# as drive.steering_angle of an AckermannDriveStamped.
AXLE_INPUT_CHOICES = AXLE_INPUT_ANGLES + ('ackermann',)
# Per wheel of the axle node, as left. and right.: the wheel node's TF frame of the wheel.
SIDE_NODE_PARAMETERS = (
    replace(SPECS['tf_child_frame'], meaning=(
        'TF child frame: when set, the TFMessage that the node publishes on /tf per input '
        "holds the transforms from frame_id to it (this wheel's pose in A) and from it to its "
        "name with the suffix _contact (its tyre contact frame); empty: none of this wheel's")),
    replace(SPECS['urdf_steering_joint'], meaning=(
        "URDF joint (revolute or continuous) this wheel steers about: with both wheels' set, "
        "the axle's geometry (track, wheel_radius, each wheel's kingpin, static camber and toe) "
        'and frame_id come from the URDF, set by the node, and the outputs are in frame B; '
        'both empty: from the parameters')),
    replace(SPECS['urdf_wheel_link'], meaning=(
        "URDF link of the wheel, whose cylinder gives the wheel's centre, radius and spin "
        "axis; empty: the wheel link below this wheel's urdf_steering_joint")),
)
# The axle node's own parameters: its input, then the wheel node's where they mean the same,
# then each wheel's TF frame and URDF joint and link.
AXLE_NODE_PARAMETERS = (
    ParameterSpec(
        'input', AXLE_INPUT_CHOICES[0],
        'What the steering input is: steering_wheel (theta [rad], the steering-wheel angle, '
        'positive left, on steering_wheel_angle), bicycle (psi_b [rad], the bicycle angle, '
        'on bicycle_angle_cmd; the node solves theta from it) or ackermann (psi_b as '
        'drive.steering_angle of ackermann_msgs/msg/AckermannDriveStamped on ackermann_cmd, '
        'the outputs stamped with its header stamp when non-zero)', choices=AXLE_INPUT_CHOICES),
    replace(SPECS['steering_joint'], meaning=(
        'JointState joint whose position is the steering input [rad]: theta for input '
        'steering_wheel, else psi_b; empty: subscribe to the topic of input instead')),
    replace(SPECS['frame_id'], default='front_axle', meaning=(
        'Header frame_id of the outputs: frame A, fixed to the car midway between the two '
        'unsteered wheel centres')),
) + tuple(SPECS[name] for name in (
    'tyre_wrench_timeout', 'marker_rate', 'wheel_width', 'diagnostics_period', 'input_timeout',
    'input_qos', 'executor')) + (
    replace(SPECS['robot_description'], meaning=(
        "The vehicle's URDF (XML text, as robot_state_publisher takes it), read while "
        'left.urdf_steering_joint and right.urdf_steering_joint are set; empty: the latest on '
        'the robot_description topic (std_msgs/msg/String, transient local) instead')),
    SPECS['urdf_base_frame'],
) + tuple(
    spec for side in SIDES for spec in _side_parameters(side, SIDE_NODE_PARAMETERS))

# Per wheel: the wheel's own kingpin and load parameters, then its tie rod in frame A.
SIDE_WHEEL_PARAMETERS = ('caster_angle', 'lean_angle', 'kingpin_offset_x', 'kingpin_offset_y',
                         'static_camber', 'static_toe', 'vertical_load')
# A wheel's geometry parameters of its own; the axle has one wheel_radius for both.
SIDE_GEOMETRY_PARAMETERS = tuple(name for name in GEOMETRY_PARAMETERS if name != 'wheel_radius')
TIE_ROD_PARAMETERS = (
    ParameterSpec(
        'tie_rod_inner', [-0.14, 0.38, -0.05],
        'Rack-end ball joint of the tie rod, (x, y, z) in the axle frame A with the rack '
        'centred (rack linkage)', 'm', '', -5.0, 5.0, length=3),
    ParameterSpec(
        'tie_rod_outer', [-0.14, 0.68, -0.05],
        'Steering-arm ball joint of the tie rod, (x, y, z) in A at delta = 0; it turns with '
        'the knuckle about the kingpin (rack linkage)', 'm', '', -5.0, 5.0, length=3),
)
SIDE_PARAMETERS = tuple(SPECS[name] for name in SIDE_WHEEL_PARAMETERS) + TIE_ROD_PARAMETERS


class ParameterError(ValueError):
    """A parameter value or params file that cannot be used; the message is one line."""


def _check(specs, values):
    """Raise ParameterError naming the first value in values that its spec rejects."""
    for name, value in values.items():
        reason = specs[name].reason_to_reject(value)
        if reason:
            raise ParameterError(reason)


def geometry_from_parameters(values):
    """
    Return the KingpinGeometry of a mapping of parameter values.

    Missing geometry parameters take their defaults; every present one is checked against its
    spec. Raises ParameterError naming the parameter and its allowed values.
    """
    merged = {name: values.get(name, DEFAULTS[name]) for name in GEOMETRY_PARAMETERS}
    _check(SPECS, merged)
    try:
        return KingpinGeometry(**merged)
    except ValueError as error:
        raise ParameterError(str(error)) from None


def axle_from_parameters(values):
    """
    Return the axle.AxleGeometry of a mapping of the axle's parameter values.

    Missing parameters take their defaults; every present one is checked against its spec,
    then the geometry as a whole (a tie rod of zero length, a steering arm that toggles at
    centre). Raises ParameterError naming the parameter.
    """
    merged = dict(AXLE_DEFAULTS)
    merged.update((name, value) for name, value in values.items() if name in AXLE_SPECS)
    _check(AXLE_SPECS, merged)
    try:
        sides = tuple(
            AxleSide(side, KingpinGeometry(**{
                name: merged[f'{side}.{name}'] for name in SIDE_GEOMETRY_PARAMETERS},
                wheel_radius=merged['wheel_radius']),
                (0.0, offset * 0.5 * merged['track'], 0.0),
                tuple(merged[f'{side}.tie_rod_inner']), tuple(merged[f'{side}.tie_rod_outer']))
            for side, offset in zip(SIDES, (1.0, -1.0)))
        axle = AxleGeometry(*sides, **{name: merged[name] for name in (
            'track', 'wheelbase', 'linkage', 'rack_gain', 'steering_ratio',
            'ackermann_percentage')})
        # The reaches (the rack's takes milliseconds) are worked out here, not at the node's
        # first input after a change, and their failure is the geometry's.
        axle.reach, axle.bicycle_angle_reach    # cached properties
        return axle
    except ValueError as error:
        raise ParameterError(str(error)) from None


@dataclass(frozen=True)
class ParameterTable:
    """The parameters of one node: its name, its specs in order and what builds its geometry."""

    node_name: str
    parameters: tuple
    build: object
    """values -> the geometry (KingpinGeometry, AxleGeometry); raises ParameterError."""

    @cached_property
    def specs(self):
        """{name: ParameterSpec}."""
        return {spec.name: spec for spec in self.parameters}

    @cached_property
    def defaults(self):
        """{name: default value}."""
        return {spec.name: spec.default for spec in self.parameters}


AXLE_PARAMETERS = AXLE_PARAMETERS_OWN + AXLE_NODE_PARAMETERS + tuple(
    spec for side in SIDES for spec in _side_parameters(side, SIDE_PARAMETERS))
AXLE_SPECS = {spec.name: spec for spec in AXLE_PARAMETERS}
AXLE_DEFAULTS = {spec.name: spec.default for spec in AXLE_PARAMETERS}
WHEEL_TABLE = ParameterTable(NODE_NAME, PARAMETERS, geometry_from_parameters)
AXLE_TABLE = ParameterTable(AXLE_NODE_NAME, AXLE_PARAMETERS, axle_from_parameters)


def node_key_matches(key, fully_qualified_name):
    """Return whether a params-file key such as ``/**`` or ``ns/name`` selects the node."""
    key = key if key.startswith('/') else '/' + key
    pattern = ''.join(
        '(/[^/]+)*' if token == '**' else '/' + re.escape(token).replace(r'\*', '[^/]*')
        for token in key.strip('/').split('/'))
    return re.fullmatch(pattern, fully_qualified_name) is not None


def flattened(parameters, prefix='', outer=()):
    """
    Yield (name, value) of a ros__parameters mapping, nested mappings as dotted names.

    outer: the mappings that hold parameters. Raises ParameterError for a mapping that holds
    itself, as YAML aliases can write (``&a {left: *a}``).
    """
    outer = (*outer, parameters)
    for key, value in parameters.items():
        name = f'{prefix}{key}'
        if isinstance(value, dict):
            if any(value is mapping for mapping in outer):
                raise ParameterError(f'{name} holds a mapping that holds it (a YAML alias loop)')
            yield from flattened(value, name + '.', outer)
        else:
            yield name, value


def load_parameters_file(path, namespace='/', table=WHEEL_TABLE):
    """
    Return the parameter values a ROS 2 params YAML file gives the table's node, over defaults.

    Keys select the node as ros2 does: its name, its namespaced name or wildcards (``/**``).
    Entries apply in file order, later ones winning; nested mappings are dotted names
    (left: {caster_angle: ...} is left.caster_angle). Unknown parameters (use_sim_time, say)
    are ignored; known ones are checked against their specs, then the geometry they give is
    built (table.build). Raises ParameterError.
    """
    try:
        with open(path, encoding='utf-8') as stream:
            document = yaml.safe_load(stream)
    except OSError as error:
        raise ParameterError(f'cannot read params file {path}: {error.strerror}') from None
    except yaml.YAMLError as error:
        raise ParameterError(f'params file {path} is not valid YAML: '
                             f'{" ".join(str(error).split())}') from None
    except UnicodeDecodeError:
        raise ParameterError(f'params file {path} is not UTF-8 text') from None
    except RecursionError:
        raise ParameterError(f'params file {path} nests too deeply for the YAML parser') from None
    if not isinstance(document, dict):
        raise ParameterError(f'params file {path} must map node names to ros__parameters')
    fully_qualified_name = '/'.join(('', namespace.strip('/'), table.node_name)).replace(
        '//', '/')
    values = dict(table.defaults)
    for key, entry in document.items():
        if not node_key_matches(str(key), fully_qualified_name):
            continue
        parameters = entry.get('ros__parameters') if isinstance(entry, dict) else None
        if not isinstance(parameters, dict):
            raise ParameterError(f'params file {path}: {key} has no ros__parameters mapping')
        try:
            named = list(flattened(parameters))
        except ParameterError as error:
            raise ParameterError(f'params file {path}: {error}') from None
        for name, value in named:
            if name in table.specs:
                reason = table.specs[name].reason_to_reject(value)
                if reason:
                    raise ParameterError(f'params file {path}: {reason}')
                values[name] = value
    try:
        table.build(values)
    except ParameterError as error:
        raise ParameterError(f'params file {path}: {error}') from None
    return values


# The command that writes config/.
CONFIG_COMMAND = 'python -m steer_tyre_kinematics.parameters config'


def render_parameters_yaml(values, comment, table=WHEEL_TABLE, written_by=CONFIG_COMMAND):
    """
    Return a params YAML document for every node (``/**``) holding the given values.

    Its first lines are comments: comment, then 'Written by: ' and written_by (the command).

    Dotted names are written nested (left.caster_angle under left:), as ROS 2 reads them: each
    group once, where its first parameter is in the table, holding all of its parameters in
    table order (a mapping cannot repeat a key).
    """
    lines = [f'# {comment}', f'# Written by: {written_by}',
             '/**:', '  ros__parameters:']
    groups = {}
    for spec in table.parameters:
        groups.setdefault(spec.name.rpartition('.')[0], []).append(spec)
    for prefix, specs in groups.items():
        if prefix:
            lines.append(f'    {prefix}:')
        indent = '      ' if prefix else '    '
        for spec in specs:
            name, value = spec.name.rpartition('.')[2], values[spec.name]
            lines.append(f'{indent}# {spec.description}')
            lines.append(f"{indent}{name}: '{value}'" if isinstance(value, str)
                         else f'{indent}{name}: {list(value) if spec.length else value!r}')
    return '\n'.join(lines) + '\n'


CONFIG_FILES = {
    'front_left.yaml': ("Front-left wheel: the node's defaults.", DEFAULTS, WHEEL_TABLE),
    'front_right.yaml': ('Front-right wheel: the mirror image of front_left.yaml.',
                         mirrored(DEFAULTS), WHEEL_TABLE),
    'axle.yaml': ("Steered front axle: the axle's defaults, a passenger car with the rack "
                  'behind the axle.', AXLE_DEFAULTS, AXLE_TABLE),
}


def main(argv=None):
    """Write config/'s params files, URDFs and xacro into the directory on the command line."""
    # Imported here: urdf.py imports this module.
    from .urdf import config_descriptions
    argv = sys.argv[1:] if argv is None else argv
    if len(argv) != 1:
        print('usage: python -m steer_tyre_kinematics.parameters CONFIG_DIR', file=sys.stderr)
        return 2
    files = [(file_name, render_parameters_yaml(values, comment, table))
             for file_name, (comment, values, table) in CONFIG_FILES.items()]
    for file_name, text in files + list(config_descriptions()):
        write_atomically(os.path.join(argv[0], file_name), text)
    return 0


if __name__ == '__main__':
    sys.exit(main())
