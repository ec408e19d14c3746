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
Time steer_tyre_bag against its floor: input Float64 messages per second, mcap and sqlite3.

For each storage a bag of Float64 steering angles (a slow sine sweep at 1 kHz bag time) is
written in a temporary directory, and one of as many steering-wheel angles for the axle (the
same sweep, ten times wider: +-6 rad, within the default axle's reach). Each repetition then
runs three processes, the tool, its floor and the tool on the axle, in an order that rotates
from one repetition to the next; each is timed by wall clock from its start to its exit,
interpreter start-up and imports included (as a user of the console script pays them; they take
about 0.2 s in either), and by the CPU time (user + system) it used:

- tool: the installed console script steer_tyre_bag, writing a bag of the same storage;
- axle: steer_tyre_bag --axle config/axle.yaml on the axle's bag: every output of both wheels
  and of the axle (interface.AXLE_OUTPUTS as the axle node publishes them for a Float64
  steering-wheel input, 22 topics against the wheel's 7);
- floor: this script with --floor, which does with rosbags' public API only the I/O the tool
  must do. It opens the input with rosbags' Reader and iterates Reader.messages() over the
  steering connection (raw CDR bytes, not deserialised); for each message it calls rosbags'
  Writer.write once per output of interface.OUTPUTS at the input's bag time, on the tool's
  output topics (the same names, types and offered QoS, taken from steer_tyre_kinematics.bag),
  with content serialised once before the loop: stamped messages with a zero stamp and the
  default frame_id, Float64 0.0, so messages of the tool's sizes. There are no kinematics and
  no per-message (de)serialisation.

For mcap the tool runs once per --compression of the chunks (none, zstd, lz4), and once with
--compression-mode file (the whole file compressed with zstd: 'file' below), in each
repetition, beside the floor and the axle, in an order that rotates; its figures against the
floor and the axle's are those of the default compression, and each compression's wall time,
CPU time (user and system, less disturbed by other load on the machine than the wall time) and
output size are compared with none's. The floor writes uncompressed chunks, as rosbags' Writer
does by default.

After each run the output's topics, types, QoS and message counts are checked to be those of
every other run of the wheel (of the axle). Figures are medians over the repetitions; ratio is
tool time over floor time; the axle's wheel_ratio is its time over the tool's on as many inputs.
The tool writes through bulk storage writers (bag.storage.BulkWriter), so it can beat the floor,
which writes a message per call as rosbags' public API does. On a machine shared with other
work the wall times include waiting for a core: the CPU times and the ratios of one run are the
figures to compare.

Usage: python bench/bench_bag.py [--messages N] [--repeats N]
"""

import argparse
import math
import os
from pathlib import Path
import resource
import shutil
import statistics
import struct
import subprocess
import sys
import tempfile
import time

from rosbags.rosbag2 import Reader
from rosbags.rosbag2 import Writer
from steer_tyre_kinematics.bag.cdr import CDR_LE_HEADER
from steer_tyre_kinematics.bag.cdr import TYPESTORE
from steer_tyre_kinematics.bag.conversion import OUTPUT_QOS
from steer_tyre_kinematics.bag.conversion import output_topics
from steer_tyre_kinematics.bag.storage import COMPRESSIONS
from steer_tyre_kinematics.bag.storage import DEFAULT_COMPRESSION
from steer_tyre_kinematics.bag.storage import FILE_COMPRESSION
from steer_tyre_kinematics.bag.storage import STORAGES
from steer_tyre_kinematics.files import find_executable
from steer_tyre_kinematics.interface import OUTPUTS
from steer_tyre_kinematics.interface import published_axle_outputs
from steer_tyre_kinematics.interface import STEERING_WHEEL_ANGLE_TOPIC
from steer_tyre_kinematics.parameters import AXLE_DEFAULTS
from steer_tyre_kinematics.parameters import DEFAULTS

STEERING_TOPIC = '/steering_angle'
START_NS = 1_700_000_000_000_000_000
PERIOD_NS = 1_000_000
OUTPUTS_PER_INPUT = len(OUTPUTS)
AXLE_PARAMS = Path(__file__).resolve().parents[1] / 'config' / 'axle.yaml'
# A Float64 steering-wheel input: every published output but steering_wheel_angle.
AXLE_OUTPUTS_PER_INPUT = len(published_axle_outputs(True, AXLE_DEFAULTS['linkage']))


def write_steering_bag(path, storage, count, topic=STEERING_TOPIC, amplitude=0.6):
    """Write count Float64 steering angles (a slow sine sweep, rad) at 1 kHz bag time."""
    with Writer(path, version=9, storage_plugin=STORAGES[storage]) as writer:
        connection = writer.add_connection(topic, 'std_msgs/msg/Float64', typestore=TYPESTORE)
        for index in range(count):
            data = struct.pack('<4sd', CDR_LE_HEADER, amplitude * math.sin(index * 1e-4))
            writer.write(connection, START_NS + index * PERIOD_NS, data)


def fixed_outputs():
    """Return {output topic: (type, CDR bytes)}: the floor's content, serialised by rosbags."""
    types = TYPESTORE.types
    header = types['std_msgs/msg/Header'](
        stamp=types['builtin_interfaces/msg/Time'](sec=0, nanosec=0),
        frame_id=DEFAULTS['frame_id'])
    point = types['geometry_msgs/msg/Point'](x=0.0, y=0.0, z=0.0)
    messages = {
        'geometry_msgs/msg/PoseStamped': types['geometry_msgs/msg/PoseStamped'](
            header=header, pose=types['geometry_msgs/msg/Pose'](
                position=point,
                orientation=types['geometry_msgs/msg/Quaternion'](x=0.0, y=0.0, z=0.0, w=1.0))),
        'std_msgs/msg/Float64': types['std_msgs/msg/Float64'](data=0.0),
        'geometry_msgs/msg/PointStamped': types['geometry_msgs/msg/PointStamped'](
            header=header, point=point),
    }
    return {topic: (msgtype, bytes(TYPESTORE.serialize_cdr(messages[msgtype], msgtype)))
            for topic, msgtype in output_topics('/').items()}


def floor(input_bag, output_bag, storage):
    """Read input_bag and write its fixed outputs per message (see the module docstring)."""
    outputs = fixed_outputs()
    with Reader(input_bag) as reader, \
            Writer(output_bag, version=9, storage_plugin=STORAGES[storage]) as writer:
        connections = [c for c in reader.connections if c.topic == STEERING_TOPIC]
        written = [(writer.add_connection(topic, msgtype, typestore=TYPESTORE,
                                          offered_qos_profiles=[OUTPUT_QOS]), data)
                   for topic, (msgtype, data) in outputs.items()]
        # Bound once: the loop's own cost stays small beside rosbags' write.
        write = writer.write
        for _, timestamp, _ in reader.messages(connections=connections):
            for connection, data in written:
                write(connection, timestamp, data)


def children_cpu_s():
    """Return the CPU time, user and system, s, of this process's waited-for children."""
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def timed_run(command, output_bag):
    """
    Run command, which writes output_bag.

    Return (wall time s, CPU time s, output description, bytes).
    """
    shutil.rmtree(output_bag, ignore_errors=True)
    start, start_cpu = time.perf_counter(), children_cpu_s()
    completed = subprocess.run(command, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                               text=True)
    seconds, cpu_seconds = time.perf_counter() - start, children_cpu_s() - start_cpu
    if completed.returncode:
        raise RuntimeError(f'{" ".join(command)} failed:\n{completed.stderr}')
    with Reader(output_bag) as reader:
        description = [(c.topic, c.msgtype, c.msgcount, str(c.ext.offered_qos_profiles))
                       for c in reader.connections]
    size = sum(path.stat().st_size for path in output_bag.iterdir())
    shutil.rmtree(output_bag)
    return seconds, cpu_seconds, description, size


# The mcap compressions timed: the chunks' and 'file', --compression-mode file.
MCAP_COMPRESSIONS = (*COMPRESSIONS, 'file')


def tool_command(input_bag, output_bag, storage, compression):
    """Return the command line of the installed tool writing output_bag; compression: a label."""
    options = (['--compression', FILE_COMPRESSION, '--compression-mode', 'file']
               if compression == 'file' else ['--compression', compression])
    return [find_executable('steer_tyre_bag'), str(input_bag), str(output_bag), '--storage',
            storage, *options]


def measure(messages=1_000_000, repeats=3, storages=('mcap', 'sqlite3')):
    """
    Time the tool, its floor and the tool on the axle on messages Float64 inputs, repeats times.

    Return {storage: figures}: messages; tool_s, floor_s (median wall times, s) and every run's
    in tool_runs_s, floor_runs_s; tool_cpu_s, floor_cpu_s (median CPU times, user and system,
    of the process and its children, s); tool_msgs_per_s, floor_msgs_per_s (input messages
    over the median); tool_output_msgs_per_s; ratio = tool_s / floor_s; tool_bytes, floor_bytes
    (size of the output bag); axle: the same of the tool on the axle (s, runs_s, cpu_s,
    msgs_per_s, cpu_msgs_per_s (inputs per CPU second), output_msgs_per_s, outputs_per_input,
    bytes) with wheel_ratio = its s / tool_s and wheel_cpu_ratio = its cpu_s / tool_cpu_s.
    mcap's tool and axle figures are those of compression, the default; its compressions (of
    MCAP_COMPRESSIONS): {compression: tool_s, tool_runs_s, tool_msgs_per_s, bytes, time_ratio
    (tool_s over none's), tool_cpu_s, tool_cpu_runs_s, cpu_ratio (tool_cpu_s over none's),
    size_ratio (none's bytes over bytes)}. Raises RuntimeError if a run fails or writes another
    output than the other runs of the wheel (of the axle).
    """
    results = {}
    with tempfile.TemporaryDirectory(prefix='bench_bag_') as directory:
        for storage in storages:
            input_bag, output_bag = Path(directory) / 'input', Path(directory) / 'output'
            axle_bag = Path(directory) / 'axle_input'
            write_steering_bag(input_bag, storage, messages)
            write_steering_bag(axle_bag, storage, messages, '/' + STEERING_WHEEL_ANGLE_TOPIC, 6.0)
            # The tool's run of each compression: 'tool' that of the default.
            compressions = {'tool': DEFAULT_COMPRESSION}
            if storage == 'mcap':
                compressions.update({compression: compression
                                     for compression in MCAP_COMPRESSIONS
                                     if compression != DEFAULT_COMPRESSION})
            commands = {name: tool_command(input_bag, output_bag, storage, compression)
                        for name, compression in compressions.items()}
            commands['floor'] = [sys.executable, os.path.abspath(__file__), '--floor',
                                 str(input_bag), str(output_bag), storage]
            commands['axle'] = tool_command(axle_bag, output_bag, storage,
                                            DEFAULT_COMPRESSION) + ['--axle', str(AXLE_PARAMS)]
            runs = {name: [] for name in commands}
            cpu_runs = {name: [] for name in commands}
            sizes = {}
            descriptions = {'wheel': set(), 'axle': set()}
            names = list(commands)
            for repeat in range(repeats):
                for name in names[repeat % len(names):] + names[:repeat % len(names)]:
                    seconds, cpu_seconds, description, sizes[name] = timed_run(
                        commands[name], output_bag)
                    runs[name].append(seconds)
                    cpu_runs[name].append(cpu_seconds)
                    descriptions['axle' if name == 'axle' else 'wheel'].add(tuple(description))
            shutil.rmtree(input_bag)
            shutil.rmtree(axle_bag)
            for kind, outputs in (('wheel', OUTPUTS_PER_INPUT), ('axle', AXLE_OUTPUTS_PER_INPUT)):
                counts = [count for description in descriptions[kind]
                          for _, _, count, _ in description]
                if (len(descriptions[kind]) != 1 or set(counts) != {messages}
                        or len(counts) != outputs):
                    raise RuntimeError(f'{storage}: the {kind} runs wrote other outputs: '
                                       f'{descriptions[kind]}')
            medians = {name: statistics.median(seconds) for name, seconds in runs.items()}
            cpu_medians = {name: statistics.median(seconds)
                           for name, seconds in cpu_runs.items()}
            tool_s, floor_s, axle_s = medians['tool'], medians['floor'], medians['axle']
            results[storage] = {
                'messages': messages, 'tool_s': tool_s, 'floor_s': floor_s,
                'tool_msgs_per_s': messages / tool_s, 'floor_msgs_per_s': messages / floor_s,
                'tool_output_msgs_per_s': OUTPUTS_PER_INPUT * messages / tool_s,
                'ratio': tool_s / floor_s, 'tool_runs_s': runs['tool'],
                'floor_runs_s': runs['floor'], 'tool_cpu_s': cpu_medians['tool'],
                'floor_cpu_s': cpu_medians['floor'], 'tool_bytes': sizes['tool'],
                'floor_bytes': sizes['floor'],
                'axle': {
                    's': axle_s, 'runs_s': runs['axle'], 'cpu_s': cpu_medians['axle'],
                    'msgs_per_s': messages / axle_s,
                    'cpu_msgs_per_s': messages / cpu_medians['axle'],
                    'output_msgs_per_s': AXLE_OUTPUTS_PER_INPUT * messages / axle_s,
                    'outputs_per_input': AXLE_OUTPUTS_PER_INPUT, 'bytes': sizes['axle'],
                    'wheel_ratio': axle_s / tool_s,
                    'wheel_cpu_ratio': cpu_medians['axle'] / cpu_medians['tool'],
                },
            }
            if storage == 'mcap':
                name = {compression: name for name, compression in compressions.items()}
                none = name['none']
                results[storage]['compression'] = DEFAULT_COMPRESSION
                results[storage]['compressions'] = {
                    compression: {
                        'tool_s': medians[name[compression]],
                        'tool_runs_s': runs[name[compression]],
                        'tool_msgs_per_s': messages / medians[name[compression]],
                        'bytes': sizes[name[compression]],
                        'time_ratio': medians[name[compression]] / medians[none],
                        'tool_cpu_s': cpu_medians[name[compression]],
                        'tool_cpu_runs_s': cpu_runs[name[compression]],
                        'cpu_ratio': cpu_medians[name[compression]] / cpu_medians[none],
                        'size_ratio': sizes[none] / sizes[name[compression]]}
                    for compression in MCAP_COMPRESSIONS}
    return results


def compression_rows(figures):
    """Return the printed rows of the compressions of mcap figures, one per compression."""
    return [f'{compression:8s} {each["tool_s"]:7.2f} {each["tool_msgs_per_s"]:10,.0f} '
            f'{each["bytes"] / 1e6:9.1f} {each["time_ratio"]:9.2f}x {each["tool_cpu_s"]:7.2f} '
            f'{each["cpu_ratio"]:9.2f}x {each["size_ratio"]:9.2f}x'
            for compression, each in figures['compressions'].items()]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('--messages', type=int, default=1_000_000)
    parser.add_argument('--repeats', type=int, default=3)
    parser.add_argument('--floor', nargs=3, metavar=('INPUT_BAG', 'OUTPUT_BAG', 'STORAGE'),
                        help='run the floor once instead (what the benchmark times)')
    arguments = parser.parse_args()
    if arguments.floor:
        floor(Path(arguments.floor[0]), Path(arguments.floor[1]), arguments.floor[2])
        return
    print(f'{os.cpu_count()} cores; {arguments.messages} Float64 input messages, '
          f'{OUTPUTS_PER_INPUT} output messages each ({AXLE_OUTPUTS_PER_INPUT} for the axle); '
          f'median of {arguments.repeats} runs, tool, floor and axle in rotation')
    print(f'{"storage":8s} {"tool s":>7s} {"floor s":>7s} {"ratio":>6s} '
          f'{"tool in/s":>10s} {"floor in/s":>10s} {"tool out/s":>10s} {"axle s":>7s} '
          f'{"axle in/s":>10s} {"in/CPU s":>10s} {"x wheel":>7s} {"x CPU":>6s}')
    results = measure(arguments.messages, arguments.repeats)
    for storage, figures in results.items():
        axle = figures['axle']
        print(f'{storage:8s} {figures["tool_s"]:7.2f} {figures["floor_s"]:7.2f} '
              f'{figures["ratio"]:6.2f} {figures["tool_msgs_per_s"]:10,.0f} '
              f'{figures["floor_msgs_per_s"]:10,.0f} {figures["tool_output_msgs_per_s"]:10,.0f} '
              f'{axle["s"]:7.2f} {axle["msgs_per_s"]:10,.0f} {axle["cpu_msgs_per_s"]:10,.0f} '
              f'{axle["wheel_ratio"]:7.2f} {axle["wheel_cpu_ratio"]:6.2f}')
    print(f'mcap chunks (the tool above: {DEFAULT_COMPRESSION}) and file (the whole file, zstd); '
          'time and size against none')
    print(f'{"compress":8s} {"tool s":>7s} {"tool in/s":>10s} {"MB":>9s} {"time":>10s} '
          f'{"CPU s":>7s} {"CPU":>10s} {"smaller":>10s}')
    print('\n'.join(compression_rows(results['mcap'])))


if __name__ == '__main__':
    main()
