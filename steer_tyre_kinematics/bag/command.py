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
The command line of steer_tyre_bag: arguments, path checks, one-line errors, exit status.

``steer_tyre_bag INPUT_BAG OUTPUT_BAG`` reads the steering angle (std_msgs/msg/Float64 on
/steering_angle, or with ``--joint NAME`` that joint's position in sensor_msgs/msg/JointState on
/joint_states; an ackermann_msgs/msg/AckermannDriveStamped ``--topic`` gives the road-wheel
angle) from a rosbag2 directory (sqlite3 or mcap, metadata version 8 or 9) and writes every
output of interface.OUTPUTS, each message stamped and valued as the live node would publish it,
at the input's bag time (with ``--tf CHILD_FRAME`` also the wheel pose and the tyre contact
frame on /tf). No ROS installation or graph is needed.

``steer_tyre_bag INPUT_BAG... --output-dir DIR [--jobs N | --scheduler ADDRESS]`` converts many
bags, each into DIR/<its name>, with the same options (bag.fleet).

``steer_tyre_bag INPUT_BAG OUTPUT_BAG --axle PARAMS.yaml`` converts for the steered axle
instead (bag.models.AxleModel): the steering-wheel angle (Float64 on /steering_wheel_angle, or a
JointState joint), or with ``--input bicycle`` the bicycle angle (Float64 on
/bicycle_angle_cmd; an AckermannDriveStamped ``--topic`` gives it too; ``--input ackermann``
reads one on /ackermann_cmd), to every output of
interface.AXLE_OUTPUTS the axle node publishes (with ``--tf`` both wheels' poses and contact
frames).
"""

import argparse
from pathlib import Path
import re
import signal
import sys

from . import fleet
from .conversion import BagError
from .conversion import convert
from .models import AxleModel
from .models import MODELS
from .models import SIDE_PLACEHOLDER
from .models import WheelModel
from .storage import check_compression
from .storage import COMPRESSION_MODES
from .storage import COMPRESSIONS
from .storage import DEFAULT_COMPRESSION
from .storage import DEFAULT_COMPRESSION_MODE
from .storage import STORAGES
from ..cli import ArgumentParser
from ..interface import ACKERMANN_CMD_TOPIC
from ..interface import ACKERMANN_TYPE
from ..interface import BICYCLE_ANGLE_CMD_TOPIC
from ..interface import JOINT_STATES_TOPIC
from ..interface import OUTPUTS
from ..interface import STEERING_ANGLE_TOPIC
from ..interface import STEERING_WHEEL_ANGLE_TOPIC
from ..interface import TF_TOPIC
from ..interface import TF_TYPE
from ..interface import TYRE_WRENCH_TOPIC
from ..parameters import AXLE_DEFAULTS
from ..parameters import AXLE_INPUT_CHOICES
from ..parameters import DEFAULTS
from ..parameters import INPUT_ANGLE_CHOICES
from ..parameters import load_parameters_file
from ..parameters import ParameterError
from ..parameters import SPECS

PROGRAM = 'steer_tyre_bag'
ROS_NAMESPACE = re.compile(r'/?([A-Za-z_][A-Za-z0-9_]*(/[A-Za-z_][A-Za-z0-9_]*)*)?/?')


def _argument_parser():
    parser = ArgumentParser(
        prog=PROGRAM,
        usage=f'{PROGRAM} [options] INPUT_BAG OUTPUT_BAG\n'
              f'       {PROGRAM} [options] INPUT_BAG... --output-dir DIR '
              '[--jobs N | --scheduler ADDRESS]',
        description='Compute the steer_tyre_kinematics outputs ('
                    + ', '.join(output.topic for output in OUTPUTS) + ') of every steering '
                    'message in a rosbag2 and write them to a new rosbag2, at the input bag '
                    'times; with --axle, those of steer_axle_kinematics.')
    parser.add_argument('bags', type=Path, nargs='+', metavar='BAG',
                        help='INPUT_BAG OUTPUT_BAG: the input rosbag2 directory (sqlite3 or '
                             'mcap) and the output one to create; with --output-dir, the input '
                             'bags')
    parser.add_argument('--params-file', type=Path,
                        help='ROS 2 params YAML file with the wheel geometry (default: the '
                             "node's defaults)")
    parser.add_argument('--topic', help=f'steering topic (default /{STEERING_ANGLE_TOPIC}, or '
                                        f'/{JOINT_STATES_TOPIC} with --joint; with --axle '
                                        "the node's topic of --input: "
                                        f'/{STEERING_WHEEL_ANGLE_TOPIC}, '
                                        f'/{BICYCLE_ANGLE_CMD_TOPIC} or /{ACKERMANN_CMD_TOPIC}); '
                                        f'one of {ACKERMANN_TYPE} '
                                        'gives its drive.steering_angle as the road-wheel angle '
                                        'psi, with --axle as the bicycle angle psi_b')
    parser.add_argument('--joint', help='read the steering angle as the position of this joint '
                                        'in sensor_msgs/msg/JointState messages')
    parser.add_argument('--wrench-topic',
                        help='topic of geometry_msgs/msg/WrenchStamped tyre wrenches for the '
                             'kingpin moment, applied as the node does if the bag has it '
                             f'(default /{TYRE_WRENCH_TOPIC})')
    parser.add_argument('--vertical-load', type=float, metavar='N',
                        help='vertical load F_z, N, for the kingpin moment without a wrench '
                             "(default: from the params file, else the node's "
                             f"{DEFAULTS['vertical_load']:g})")
    parser.add_argument('--input-angle', choices=INPUT_ANGLE_CHOICES,
                        help='what the steering messages hold: kingpin (delta) or road_wheel '
                             '(psi, solved into delta as the node does; default: from the params '
                             f"file, else {DEFAULTS['input_angle']})")
    parser.add_argument('--storage', choices=sorted(STORAGES), default='mcap',
                        help='output storage (default mcap)')
    parser.add_argument('--compression', choices=COMPRESSIONS, default=DEFAULT_COMPRESSION,
                        help='compression of the chunks of an mcap output (default '
                             f'{DEFAULT_COMPRESSION}; sqlite3 outputs are not compressed), or '
                             'with --compression-mode file of the whole file')
    parser.add_argument('--compression-mode', choices=COMPRESSION_MODES,
                        default=DEFAULT_COMPRESSION_MODE,
                        help='chunk: compress each mcap chunk (default; readers seek in the '
                             'bag); file: compress the whole storage file with zstd, as '
                             "rosbag2's --compression-mode file (mcap or sqlite3; smaller, but "
                             'read only after decompressing all of it)')
    axle = parser.add_argument_group(
        'the steered axle', 'with --axle the bag is converted for the steer_axle_kinematics '
                            'node: every output of both wheels (left/, right/) and of the axle; '
                            '--params-file, --input-angle, --vertical-load and --wrench-topic '
                            "are the wheel's")
    axle.add_argument('--axle', type=Path, metavar='PARAMS_YAML',
                      help='ROS 2 params YAML file with the axle geometry (config/axle.yaml)')
    axle.add_argument('--input', choices=AXLE_INPUT_CHOICES,
                      help="what the steering messages hold, as the node's input: "
                           f'steering_wheel (theta, on /{STEERING_WHEEL_ANGLE_TOPIC}), bicycle '
                           f'(psi_b, on /{BICYCLE_ANGLE_CMD_TOPIC}, solved into theta as the '
                           'node does) or ackermann (psi_b as drive.steering_angle of '
                           f'{ACKERMANN_TYPE} on /{ACKERMANN_CMD_TOPIC}); a --joint position is '
                           'theta for steering_wheel, else psi_b (default: from the params '
                           f"file, else {AXLE_DEFAULTS['input']})")
    for side, topic in zip(AxleModel.wheels, AxleModel.wrench_topics):
        axle.add_argument(f'--{side}-wrench-topic', metavar='TOPIC',
                          help=f'topic of the {side} tyre wrenches (default {topic})')
    parser.add_argument('--namespace', default='/',
                        help='namespace of the output topics and of the node in the params '
                             'file (default /)')
    parser.add_argument('--frame-id', help='header frame_id of the outputs (default: from the '
                                           f"params file, else {DEFAULTS['frame_id']!r}, with "
                                           f"--axle {AXLE_DEFAULTS['frame_id']!r})")
    parser.add_argument('--tf', metavar='CHILD_FRAME',
                        help=f'also write {TF_TOPIC} ({TF_TYPE}): per input the wheel pose as '
                             'the transform from frame_id to CHILD_FRAME and the tyre contact '
                             'frame as the one from CHILD_FRAME to CHILD_FRAME_contact, stamped '
                             "as the outputs; with --axle both wheels', "
                             f'{SIDE_PLACEHOLDER} in CHILD_FRAME standing for left and right '
                             f'({SIDE_PLACEHOLDER}_wheel)')
    parser.add_argument('--force', action='store_true',
                        help='replace OUTPUT_BAG if it exists (only once the new one is '
                             'complete); with --output-dir, convert again the bags whose output '
                             'is complete')
    many = parser.add_argument_group(
        'many bags', 'each input bag becomes DIR/<its name>; bags whose output is complete are '
                     'kept, so running the same command again resumes an interrupted run')
    many.add_argument('--output-dir', type=Path, metavar='DIR',
                      help='directory of the output bags (created if missing)')
    where = many.add_mutually_exclusive_group()
    where.add_argument('--jobs', type=_positive_int, metavar='N',
                       help='bags converted at once, each in a process of its own (default: the '
                            'cores; 1: in this process)')
    where.add_argument('--scheduler', metavar='ADDRESS',
                       help='convert on the workers of this Dask distributed scheduler, a '
                            'tcp:// address (e.g. tcp://scheduler:8786), inputs and DIR on '
                            'storage they share')
    return parser


def _positive_int(text):
    try:
        value = int(text)
    except ValueError:
        value = 0
    if value < 1:
        raise argparse.ArgumentTypeError(f'expected a whole number >= 1, not {text!r}')
    return value


def _split_bags(parser, arguments):
    """Set input_bag and output_bag of the single form, or check the fleet form's arguments."""
    if arguments.output_dir is None:
        if arguments.jobs is not None or arguments.scheduler is not None:
            parser.error('--jobs and --scheduler need --output-dir DIR')
        if len(arguments.bags) != 2:
            parser.error('expected INPUT_BAG OUTPUT_BAG, or input bags and --output-dir DIR')
        arguments.input_bag, arguments.output_bag = arguments.bags


# Options of one model only, by model.
MODEL_OPTIONS = {WheelModel.kind: ('params_file', 'input_angle', 'vertical_load', 'wrench_topic'),
                 AxleModel.kind: ('input', 'left_wrench_topic', 'right_wrench_topic')}


def _model_of(parser, arguments):
    """Return the model kind of the command line; refuse options of the other model."""
    kind = AxleModel.kind if arguments.axle is not None else WheelModel.kind
    for other, names in MODEL_OPTIONS.items():
        for name in names:
            if other != kind and getattr(arguments, name) is not None:
                option = '--' + name.replace('_', '-')
                parser.error(f'{option} is not an option of the {kind}'
                             + (' (without --axle)' if kind == WheelModel.kind else ' (--axle)'))
    return kind


def _wrench_topics(arguments, kind):
    """Return the tyre wrench topics the options give, one per wheel, or None: the defaults."""
    if kind == WheelModel.kind:
        return None if arguments.wrench_topic is None else (arguments.wrench_topic,)
    topics = [getattr(arguments, f'{side}_wrench_topic') for side in AxleModel.wheels]
    return tuple(topic or default for topic, default in zip(topics, AxleModel.wrench_topics))


def _values_from_arguments(arguments, kind):
    """Return the parameter values: params file or defaults, then the flags over them."""
    if ROS_NAMESPACE.fullmatch(arguments.namespace) is None:
        raise BagError(f'invalid namespace {arguments.namespace!r}: expected names of letters, '
                       'digits and underscores separated by /')
    table = MODELS[kind].table
    path = arguments.axle if kind == AxleModel.kind else arguments.params_file
    if path is None:
        values = dict(table.defaults)
    else:
        values = load_parameters_file(path, namespace=arguments.namespace, table=table)
    if arguments.frame_id is not None:
        reason = table.specs['frame_id'].reason_to_reject(arguments.frame_id)
        if reason:
            raise BagError(f'--frame-id: {reason}')
        values['frame_id'] = arguments.frame_id
    if arguments.input_angle is not None:
        values['input_angle'] = arguments.input_angle
    if arguments.input is not None:
        values['input'] = arguments.input
    if arguments.vertical_load is not None:
        reason = SPECS['vertical_load'].reason_to_reject(arguments.vertical_load)
        if reason:
            raise BagError(f'--vertical-load {arguments.vertical_load!r}: {reason}')
        values['vertical_load'] = arguments.vertical_load
    return values


def _check_paths(arguments):
    input_path, output_path = arguments.input_bag, arguments.output_bag
    if output_path.name in ('', '..'):
        raise BagError(f'output bag {output_path}: it must name the directory to create, not . '
                       'or ..')
    if output_path.exists() or output_path.is_symlink():
        if not arguments.force:
            raise BagError(f'output bag {output_path} exists; pass --force to replace it')
        if not output_path.is_dir():
            raise BagError(f'output bag {output_path} exists and is not a directory')
        if input_path.exists() and output_path.resolve() == input_path.resolve():
            raise BagError(f'output bag {output_path} is the input bag')
        if input_path.exists() and input_path.resolve().is_relative_to(output_path.resolve()):
            raise BagError(f'output bag {output_path} holds the input bag {input_path}')
    if not output_path.parent.is_dir():
        raise BagError(f'directory {output_path.parent} of the output bag does not exist')


def _raise_keyboard_interrupt(signum, frame):
    raise KeyboardInterrupt


def main(argv=None):
    """Run the command line; return the exit status (0 ok, 1 error, 2 usage, 130 interrupted)."""
    parser = _argument_parser()
    arguments = parser.parse_args(argv)
    _split_bags(parser, arguments)
    try:
        check_compression(arguments.compression, arguments.compression_mode)
    except ValueError as error:
        parser.error(f'--compression {arguments.compression} --compression-mode '
                     f'{arguments.compression_mode}: {error}')
    kind = _model_of(parser, arguments)
    wrench_topics = _wrench_topics(arguments, kind)
    previous_sigterm = signal.signal(signal.SIGTERM, _raise_keyboard_interrupt)
    try:
        values = _values_from_arguments(arguments, kind)
        topic = arguments.topic or MODELS[kind].input_topic(values, arguments.joint)
        if arguments.output_dir is not None:
            return fleet.main(arguments, values, topic, kind, wrench_topics)
        _check_paths(arguments)
        summary = convert(arguments.input_bag, arguments.output_bag, values, topic,
                          arguments.joint, arguments.storage, arguments.namespace, sys.stderr,
                          wrench_topics, tf_child_frame=arguments.tf, model=kind,
                          compression=arguments.compression,
                          compression_mode=arguments.compression_mode)
    except (BagError, ParameterError) as error:
        print(f'{PROGRAM}: error: {error}', file=sys.stderr)
        return 1
    except OSError as error:
        print(f'{PROGRAM}: error: {error.filename or ""}: {error.strerror or error}',
              file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print(f'{PROGRAM}: interrupted; no output written', file=sys.stderr)
        return 130
    finally:
        signal.signal(signal.SIGTERM, previous_sigterm)
    print(summary)
    return 0


if __name__ == '__main__':
    sys.exit(main())
