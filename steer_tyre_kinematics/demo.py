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
Demo: start steer_tyre_node, steer it lock to lock and print what it answers.

``steer_tyre_demo [--from DEG] [--to DEG] [--step DEG]`` runs the node in its own process with
its default parameters, publishes each steering angle on steering_angle, waits for every
output of interface.OUTPUTS and prints one table row per angle, then stops the node with SIGINT.
The node runs in a namespace of its own, /steer_tyre_demo_<pid>, so other nodes on the domain do
not answer.
"""

import math
import os
import signal
import subprocess
import sys
import tempfile
import time

import rclpy
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor
from rclpy.qos import QoSProfile
from rclpy.qos import ReliabilityPolicy
from rclpy.signals import SignalHandlerOptions
from std_msgs.msg import Float64

from .cli import ArgumentParser
from .files import find_executable
from .interface import NODE_NAME
from .interface import OUTPUTS
from .interface import STEERING_ANGLE_TOPIC
from .messages import message_class
from .messages import MESSAGE_TYPES
from .parameters import DEFAULTS
from .sweep import COLUMNS
from .sweep import steering_angles
from .sweep import SweepError

PROGRAM = 'steer_tyre_demo'
NODE_EXECUTABLE = 'steer_tyre_node'
# The sweep's readable columns: delta, then those of interface.OUTPUTS with a title.
SHOWN = [bool(column.title) for column in COLUMNS]
# Until the node answers, probe it every PROBE_INTERVAL_S; then drop answers for PROBE_SETTLE_S.
PROBE_INTERVAL_S = 0.25
PROBE_SETTLE_S = 0.2
COLUMN_WIDTHS = tuple(max(len(column.title), 9) for column, shown in zip(COLUMNS, SHOWN)
                      if shown)


class DemoError(Exception):
    """The demo cannot go on; the message is one line."""


class SweepClient:
    """Publishes steering angles to the node and gathers its outputs, in its own context."""

    def __init__(self, namespace):
        self.context = Context()
        rclpy.init(context=self.context, signal_handler_options=SignalHandlerOptions.NO)
        self.node = rclpy.create_node(f'{PROGRAM}_client', namespace=namespace,
                                      context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        qos = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
        self.publisher = self.node.create_publisher(Float64, STEERING_ANGLE_TOPIC, qos)
        self.received = {output.topic: [] for output in OUTPUTS}
        self.subscriptions = [
            self.node.create_subscription(
                message_class(output), output.topic, self.received[output.topic].append, qos)
            for output in OUTPUTS]

    def close(self):
        """Destroy the client node and shut its context down."""
        self.executor.shutdown()
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.context)

    def spin_until(self, condition, timeout, node_process):
        """Spin until condition() holds (True) or timeout s pass (False); raise if node exits."""
        deadline = time.monotonic() + timeout
        while not condition():
            if node_process.poll() is not None:
                raise DemoError(f'{NODE_EXECUTABLE} exited with code {node_process.returncode}')
            if time.monotonic() > deadline:
                return False
            self.executor.spin_once(timeout_sec=0.05)
        return True

    def answered(self):
        """Return whether each output has a message waiting."""
        return all(self.received.values())

    def connect(self, timeout, node_process):
        """
        Wait until the node is discovered and answers; then drop every answer so far.

        Our side seeing the node's endpoints does not mean the node sees ours yet, and what we
        publish before it does is lost; so publish delta = 0 until an answer comes.
        """
        deadline = time.monotonic() + timeout
        discovered = self.spin_until(
            lambda: (self.publisher.get_subscription_count() > 0
                     and all(s.get_publisher_count() > 0 for s in self.subscriptions)),
            timeout, node_process)
        answered = False
        while discovered and not answered and time.monotonic() < deadline:
            self.publisher.publish(Float64(data=0.0))
            answered = self.spin_until(self.answered, PROBE_INTERVAL_S, node_process)
        if not answered:
            raise DemoError(f'no answer from {NODE_EXECUTABLE} within {timeout:g} s')
        self.spin_until(lambda: False, PROBE_SETTLE_S, node_process)
        for messages in self.received.values():
            messages.clear()

    def ask(self, delta, timeout, node_process):
        """Publish delta, rad, and return the node's answer: {output topic: message}."""
        self.publisher.publish(Float64(data=delta))
        if not self.spin_until(self.answered, timeout, node_process):
            raise DemoError(f'no answer from {NODE_EXECUTABLE} within {timeout:g} s')
        return {topic: messages.pop(0) for topic, messages in self.received.items()}


def format_row(delta, answer):
    """Return one table row: the shown COLUMNS of delta and the answer, in their units."""
    numbers = [delta] + [number for output in OUTPUTS for number in
                         MESSAGE_TYPES[output.msgtype].read(answer[output.topic])]
    values = [column.scale * number
              for column, shown, number in zip(COLUMNS, SHOWN, numbers, strict=True) if shown]
    return '  '.join(f'{round(value, 3) + 0.0:>{width}.3f}'
                     for width, value in zip(COLUMN_WIDTHS, values))


def parse_arguments(argv):
    """Return the parsed command line, with the sweep's angles (rad) as deltas; bad ones exit 2."""
    parser = ArgumentParser(
        prog=PROGRAM, description='Start steer_tyre_node, send it a steering sweep and print '
        'its answers: camber, contact drift and wheel centre in frame C.')
    parser.add_argument('--from', dest='start', type=float, default=-40.0,
                        help='first steering angle, deg (default -40)')
    parser.add_argument('--to', dest='stop', type=float, default=40.0,
                        help='last steering angle, deg (default 40)')
    parser.add_argument('--step', type=float, default=5.0, help='step, deg (default 5)')
    parser.add_argument('--timeout', type=float, default=20.0,
                        help='seconds to wait for the node to start and for each answer')
    arguments = parser.parse_args(argv)
    if not (math.isfinite(arguments.timeout) and arguments.timeout > 0.0):
        parser.error('--timeout must be a finite number of seconds > 0, got '
                     f'{arguments.timeout!r}')
    try:
        arguments.deltas = steering_angles(arguments.start, arguments.stop, arguments.step)
    except SweepError as error:
        parser.error(str(error))
    return arguments


def run_sweep(arguments, namespace, node_process):
    """Wait for the node, then send the sweep and print one row per answer."""
    client = SweepClient(namespace)
    try:
        client.connect(arguments.timeout, node_process)
        print(f'{namespace}/{NODE_NAME}, default parameters: '
              f'caster phi = {math.degrees(DEFAULTS["caster_angle"]):g} deg, '
              f'lean theta = {math.degrees(DEFAULTS["lean_angle"]):g} deg, '
              f's_a = {DEFAULTS["kingpin_offset_x"]:g} m, '
              f's_b = {DEFAULTS["kingpin_offset_y"]:g} m, '
              f'R_w = {DEFAULTS["wheel_radius"]:g} m; frame {DEFAULTS["frame_id"]}')
        titles = [column.title for column, shown in zip(COLUMNS, SHOWN) if shown]
        print('  '.join(f'{title:>{width}}' for title, width in zip(titles, COLUMN_WIDTHS)))
        for delta in arguments.deltas.tolist():
            answer = client.ask(delta, arguments.timeout, node_process)
            print(format_row(delta, answer), flush=True)
    finally:
        client.close()


def main(argv=None):
    """Run the demo; exit 0, or 1 with one line on stderr if the node fails."""
    arguments = parse_arguments(argv)
    os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    # A namespace of its own, so that the demo talks to its node only.
    namespace = f'/{PROGRAM}_{os.getpid()}'
    with tempfile.TemporaryFile(mode='w+', encoding='utf-8') as node_stderr:
        try:
            node_process = subprocess.Popen(
                [find_executable(NODE_EXECUTABLE), '--ros-args', '-r', f'__ns:={namespace}'],
                stderr=node_stderr)
        except OSError as error:
            print(f'{PROGRAM}: cannot start {NODE_EXECUTABLE}: {error}', file=sys.stderr)
            return 1
        try:
            run_sweep(arguments, namespace, node_process)
        except DemoError as error:
            node_stderr.seek(0)
            # The node's last complaint, not its INFO lines (start-up, parameter changes).
            last_lines = [line for line in node_stderr.read().strip().splitlines()
                          if not line.startswith('[INFO]')][-1:]
            detail = f' ({last_lines[0]})' if last_lines else ''
            print(f'{PROGRAM}: {error}{detail}', file=sys.stderr)
            return 1
        except KeyboardInterrupt:
            return 130
        finally:
            if node_process.poll() is None:
                node_process.send_signal(signal.SIGINT)
                try:
                    node_process.wait(timeout=10.0)
                except subprocess.TimeoutExpired:
                    node_process.kill()
                    node_process.wait()
    if node_process.returncode != 0:
        print(f'{PROGRAM}: {NODE_EXECUTABLE} exited with code {node_process.returncode}',
              file=sys.stderr)
        return 1
    return 0


if __name__ == '__main__':
    sys.exit(main())
