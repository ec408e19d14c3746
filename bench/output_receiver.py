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
Benchmark receiver: the arrival time of every output of the node (or of its relay floor).

Subscribes raw (no deserialisation) to output topics of interface.OUTPUTS (or, with TABLE
axle, of the axle node's AXLE_OUTPUTS as it publishes them with a steering_joint and the rack
linkage) under NAMESPACE with a deep reliable queue, so that it is not the bottleneck, on
rclpy's EventsExecutor: to all of them, to none, or to those named (comma-separated) by
SUBSCRIBED (default all). Prints 'ready' SETTLE_S after every subscribed topic has a publisher:
that count says the receiver has matched the node's writers, not that they have matched it, and
without the wait (and with the native receiver's arrays not yet faulted in) a receiver of all
23 axle outputs lost up to 227 of a trial's first inputs, which a receiver started earlier got.
On SIGINT writes a JSON file: for the stamped outputs the header stamps and wall-clock arrival
times (ns), for the others (Float64) the counts and the arrival times in order. The times
are kept in arrays of int64, not in lists of Python ints and tuples: the garbage collector's
full passes over a million tracked tuples stalled the receiver for tens of milliseconds late in
a 60 s trial at 23 outputs, long enough for reliable outputs to be lost from the node's
KEEP_LAST history.

With RECEIVER native, the same subscriptions, 'ready' line and record come from
bench/native_receiver.c on rcl instead, which this script compiles against the environment's rcl
(once, into the environment's lib/) and then runs in its place: a C receiver costs the machine a
fraction of the Python one's CPU time per message, as a stack's C++ consumers would.

Usage: python bench/output_receiver.py NAMESPACE OUTPUT_JSON [all|none|TOPIC,...] [wheel|axle]
           [python|native]
"""

from array import array
import json
import os
from pathlib import Path
import struct
import subprocess
import sys
import sysconfig
import time

import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.experimental import EventsExecutor
from rclpy.node import Node
from rclpy.qos import QoSProfile
from rclpy.qos import ReliabilityPolicy
from steer_tyre_kinematics.axle_node import advertised_outputs
from steer_tyre_kinematics.interface import OUTPUTS
from steer_tyre_kinematics.messages import message_class

QUEUE_DEPTH = 10000
# After every topic has a publisher, the time the publishers get to match this receiver too, s.
SETTLE_S = 1.0
# The outputs of each node the benchmark runs: the axle node reads a joint (steering_wheel_angle
# is then an output too) on the rack linkage.
TABLES = {'wheel': OUTPUTS,
          'axle': advertised_outputs({'input': 'steering_wheel', 'steering_joint': 'steer'},
                                     'rack')}
# CDR: a 4-byte encapsulation header, then header.stamp as int32 sec, uint32 nanosec.
STAMP = struct.Struct('<iI')
NATIVE_SOURCE = Path(__file__).with_name('native_receiver.c')
NATIVE_RECEIVER = Path(sys.prefix) / 'lib' / 'steer_tyre_bench' / 'native_receiver'


class OutputReceiver(Node):
    """Records stamps and arrival times of the stamped outputs and counts the others."""

    def __init__(self, namespace, topics, table=OUTPUTS):
        super().__init__('output_receiver', namespace=namespace)
        qos = QoSProfile(depth=QUEUE_DEPTH, reliability=ReliabilityPolicy.RELIABLE)
        outputs = [output for output in table if output.topic in topics]
        stamped = {output.topic: is_stamped(output) for output in outputs}
        # Per stamped topic: (header stamps, arrival times); per other topic: arrival times.
        self.arrivals = {topic: (array('q'), array('q'))
                         for topic, has_header in stamped.items() if has_header}
        self.ordered_arrivals = {topic: array('q')
                                 for topic, has_header in stamped.items() if not has_header}
        self.subscriptions_by_topic = {
            output.topic: self.create_subscription(
                message_class(output), output.topic,
                self._stamped_callback(output.topic) if output.topic in self.arrivals
                else self._counting_callback(output.topic), qos, raw=True)
            for output in outputs}

    def _stamped_callback(self, topic):
        stamps, arrivals = self.arrivals[topic]
        append_stamp, append_arrival = stamps.append, arrivals.append

        def record(data):
            append_arrival(time.time_ns())
            sec, nanosec = STAMP.unpack_from(data, 4)
            append_stamp(sec * 1_000_000_000 + nanosec)
        return record

    def _counting_callback(self, topic):
        append = self.ordered_arrivals[topic].append

        def count(data):
            append(time.time_ns())
        return count

    def record(self):
        """Return the JSON record: arrivals as [stamp, arrival] pairs, the counts, in order."""
        return {'arrivals': {topic: [list(pair) for pair in zip(stamps, arrivals)]
                             for topic, (stamps, arrivals) in self.arrivals.items()},
                'counts': {topic: len(times) for topic, times in self.ordered_arrivals.items()},
                'ordered_arrivals': {topic: times.tolist()
                                     for topic, times in self.ordered_arrivals.items()}}

    def ready(self):
        """Return whether every output topic has a publisher."""
        return all(subscription.get_publisher_count() > 0
                   for subscription in self.subscriptions_by_topic.values())


def subscribed_topics(argument='all', table=OUTPUTS):
    """Return the output topics a SUBSCRIBED argument names: 'all', 'none' or 'a,b'."""
    if argument == 'all':
        return [output.topic for output in table]
    if argument == 'none':
        return []
    topics = argument.split(',')
    unknown = set(topics) - {output.topic for output in table}
    if unknown:
        raise SystemExit(f'output_receiver: no such outputs: {sorted(unknown)}')
    return topics


def is_stamped(output):
    """Return whether an output's message starts with a std_msgs/Header (its stamp)."""
    return hasattr(message_class(output), 'header')


def built_native_receiver():
    """
    Return the path of the native receiver, compiled first if its source is newer.

    It links the environment's rcl (the ROS wheels' libraries in sys.prefix, or a ROS
    installation's) and, as the wheels' librcl needs it, the interpreter's libpython; the
    library directories are its RPATH, so that it runs without LD_LIBRARY_PATH.
    """
    if (NATIVE_RECEIVER.exists()
            and NATIVE_RECEIVER.stat().st_mtime >= NATIVE_SOURCE.stat().st_mtime):
        return NATIVE_RECEIVER
    prefix = Path(sys.prefix)
    includes = [f'-I{directory}' for directory in sorted((prefix / 'include').iterdir())
                if directory.is_dir()]
    library_directories = [prefix / 'lib',
                           *sorted(Path(sysconfig.get_path('platlib')).glob('ros_*.libs')),
                           Path(sysconfig.get_config_var('LIBDIR'))]
    libraries = [flag for directory in library_directories
                 for flag in (f'-L{directory}', f'-Wl,-rpath,{directory}')]
    NATIVE_RECEIVER.parent.mkdir(parents=True, exist_ok=True)
    partial = NATIVE_RECEIVER.with_name(f'.{NATIVE_RECEIVER.name}.{os.getpid()}')
    subprocess.run([os.environ.get('CC', 'cc'), '-O2', '-o', str(partial), str(NATIVE_SOURCE),
                    *includes, *libraries, '-Wl,--disable-new-dtags', '-lrcl', '-lrmw',
                    '-lrcutils', '-Wl,--no-as-needed',
                    f'-lpython{sysconfig.get_config_var("LDVERSION")}', '-ldl'], check=True)
    os.replace(partial, NATIVE_RECEIVER)
    return NATIVE_RECEIVER


def native_arguments(namespace, output_path, topics, table):
    """Return the native receiver's command line: queue and wait as here, each topic's type."""
    return [str(built_native_receiver()), namespace, str(output_path), str(QUEUE_DEPTH),
            str(SETTLE_S),
            *(argument for output in table if output.topic in topics
              for argument in (output.topic, output.msgtype, str(int(is_stamped(output)))))]


def main():
    """Receive until SIGINT, then write the record."""
    namespace, output_path = sys.argv[1], sys.argv[2]
    table = TABLES[sys.argv[4] if len(sys.argv) > 4 else 'wheel']
    topics = subscribed_topics(*sys.argv[3:4], table=table)
    if sys.argv[5:6] == ['native']:
        arguments = native_arguments(namespace, output_path, topics, table)
        os.execv(arguments[0], arguments)
    rclpy.init()
    node = OutputReceiver(namespace, topics, table)
    executor = EventsExecutor()
    executor.add_node(node)
    try:
        while not node.ready():
            executor.spin_once(timeout_sec=0.05)
        settled = time.monotonic() + SETTLE_S
        while time.monotonic() < settled:
            executor.spin_once(timeout_sec=0.05)
        print('ready', flush=True)
        while rclpy.ok():
            executor.spin_once(timeout_sec=1.0)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    with open(output_path, 'w', encoding='utf-8') as stream:
        json.dump(node.record(), stream)
    executor.shutdown()
    node.destroy_node()
    rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main())
