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
Time steer_tyre_bag end to end: input Float64 messages per second, for mcap and sqlite3.

For each storage a bag of Float64 steering angles is written in a temporary directory, then the
installed console script converts it into a bag of the same storage; the figure is input
messages over the wall time of the whole process (start-up included), best of the repeats.

Usage: python bench/bench_bag.py [--messages N] [--repeats N]
"""

import argparse
import math
import os
from pathlib import Path
import shutil
import struct
import subprocess
import sys
import tempfile
import time

from rosbags.rosbag2 import StoragePlugin
from rosbags.rosbag2 import Writer
from rosbags.typesys import get_typestore
from rosbags.typesys import Stores

STORAGES = {'mcap': StoragePlugin.MCAP, 'sqlite3': StoragePlugin.SQLITE3}
START_NS = 1_700_000_000_000_000_000
PERIOD_NS = 1_000_000


def write_steering_bag(path, storage, count):
    """Write count Float64 steering angles (a slow sine sweep, rad) at 1 kHz bag time."""
    typestore = get_typestore(Stores.ROS2_JAZZY)
    with Writer(path, version=9, storage_plugin=STORAGES[storage]) as writer:
        connection = writer.add_connection('/steering_angle', 'std_msgs/msg/Float64',
                                           typestore=typestore)
        for index in range(count):
            data = struct.pack('<4sd', b'\x00\x01\x00\x00', 0.6 * math.sin(index * 1e-4))
            writer.write(connection, START_NS + index * PERIOD_NS, data)


def steer_tyre_bag():
    """Return the path of the installed console script."""
    beside_python = Path(sys.executable).with_name('steer_tyre_bag')
    return str(beside_python) if beside_python.exists() else shutil.which('steer_tyre_bag')


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('--messages', type=int, default=1_000_000)
    parser.add_argument('--repeats', type=int, default=2)
    arguments = parser.parse_args()
    print(f'{os.cpu_count()} cores; {arguments.messages} Float64 input messages, '
          f'4 output messages each; best of {arguments.repeats} runs')
    with tempfile.TemporaryDirectory(prefix='bench_bag_') as directory:
        for storage in STORAGES:
            input_bag = Path(directory) / f'in_{storage}'
            write_steering_bag(input_bag, storage, arguments.messages)
            times = []
            for _ in range(arguments.repeats):
                output_bag = Path(directory) / f'out_{storage}'
                shutil.rmtree(output_bag, ignore_errors=True)
                start = time.perf_counter()
                subprocess.run([steer_tyre_bag(), str(input_bag), str(output_bag),
                                '--storage', storage], check=True, stdout=subprocess.DEVNULL)
                times.append(time.perf_counter() - start)
            best = min(times)
            print(f'{storage:8s} {best:6.2f} s  {arguments.messages / best:10,.0f} input msgs/s  '
                  f'({4 * arguments.messages / best:,.0f} output msgs/s)')
            shutil.rmtree(input_bag)


if __name__ == '__main__':
    main()
