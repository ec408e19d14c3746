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
Stops: steer_tyre_node stopped by a signal at random moments of a flood, many times.

Per stop, a node in its own process and namespace is fed JointState inputs by
bench/steering_sender.py as fast as it sends (asked for FLOOD_HZ) for FLOOD_S (--flood-s), and
gets SIGINT or SIGTERM (alternating) at a seeded random moment from the flood's start to IDLE_S
after its end, so that some stops land in the flood and some on the idle node. A node that has
not exited HANG_S after its signal is a hang and is killed. Per executor: stops, exits with code
0, hangs, other exits, stops with a traceback on stderr, and the time from signal to exit
(median, max).

Usage: python bench/stops.py [--stops N] [--seed S] [--flood-s S] [--output JSON]
       [--markdown-from JSON]
(make stops: 40 per executor.)
"""

import argparse
import json
from pathlib import Path
import random
import signal
import subprocess
import sys
import tempfile
import time

from bench_node import read_line
from bench_node import start_python
from bench_node import START_TIMEOUT_S
from bench_node import SubjectProcess
import numpy as np
from steer_tyre_kinematics.files import write_atomically
from steer_tyre_kinematics.parameters import EXECUTOR_CHOICES

FLOOD_HZ = 50000
FLOOD_S = 4.0
IDLE_S = 2.0
HANG_S = 10.0
SIGNALS = (signal.SIGINT, signal.SIGTERM)


def stop_once(executor, index, signal_number, delay, flood_s):
    """Flood a fresh node, signal it delay s after the flood starts; return what happened."""
    namespace = f'/stops_{executor}_{index}'
    with tempfile.TemporaryFile(mode='w+', encoding='utf-8') as stderr:
        node = SubjectProcess('node', executor, namespace, stderr).process
        sender = start_python('steering_sender.py', namespace, FLOOD_HZ, flood_s)
        try:
            if read_line(sender, START_TIMEOUT_S) != 'sending':
                raise RuntimeError('steering_sender did not start sending')
            time.sleep(delay)
            start = time.monotonic()
            node.send_signal(signal_number)
            try:
                code = node.wait(timeout=HANG_S)
                seconds = time.monotonic() - start
            except subprocess.TimeoutExpired:
                code, seconds = None, None
        finally:
            for process in (node, sender):
                if process.poll() is None:
                    process.kill()
                process.wait()
        stderr.seek(0)
        traceback = 'Traceback' in stderr.read()
    return {'signal': signal.Signals(signal_number).name, 'delay_s': delay, 'code': code,
            'seconds': seconds, 'traceback': traceback}


def summary(stops, flood_s=FLOOD_S):
    """Return the counts and stop times of one executor's stops."""
    seconds = [stop['seconds'] for stop in stops if stop['seconds'] is not None]
    return {
        'stops': len(stops),
        'exit_0': sum(stop['code'] == 0 for stop in stops),
        'hangs': sum(stop['code'] is None for stop in stops),
        'other_exits': sum(stop['code'] not in (0, None) for stop in stops),
        'tracebacks': sum(stop['traceback'] for stop in stops),
        'in_flood': sum(stop['delay_s'] < flood_s for stop in stops),
        'median_s': float(np.median(seconds)) if seconds else None,
        'max_s': max(seconds) if seconds else None,
    }


def measure(stops, seed, flood_s=FLOOD_S):
    """Run stops stops per executor; return the report."""
    generator = random.Random(seed)
    report = {'date': time.strftime('%Y-%m-%d'), 'seed': seed, 'flood_hz': FLOOD_HZ,
              'flood_s': flood_s, 'idle_s': IDLE_S, 'hang_s': HANG_S, 'executors': {}}
    for executor in EXECUTOR_CHOICES:
        runs = []
        for index in range(stops):
            delay = generator.uniform(0.0, flood_s + IDLE_S)
            runs.append(stop_once(executor, index, SIGNALS[index % len(SIGNALS)], delay,
                                  flood_s))
            print(f'{executor} {index + 1}/{stops}: {runs[-1]}', file=sys.stderr, flush=True)
        report['executors'][executor] = {'summary': summary(runs, flood_s), 'stops': runs}
    return report


def markdown(report):
    """Return the report's summary as a Markdown table."""
    def seconds(value):
        return '–' if value is None else f'{value:.2f}'

    lines = ['| executor | stops (in the flood) | exit 0 | hangs | other exits | tracebacks '
             '| signal to exit, median / max (s) |',
             '|---|---|---|---|---|---|---|']
    for executor, figures in report['executors'].items():
        counts = figures['summary']
        lines.append(
            f"| {executor} | {counts['stops']} ({counts['in_flood']}) | {counts['exit_0']} "
            f"| {counts['hangs']} | {counts['other_exits']} | {counts['tracebacks']} "
            f"| {seconds(counts['median_s'])} / {seconds(counts['max_s'])} |")
    return '\n'.join(lines)


def main():
    """Measure, print the table, write the report."""
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument('--stops', type=int, default=40, help='stops per executor')
    parser.add_argument('--seed', type=int, default=0, help='seed of the moments')
    parser.add_argument('--flood-s', type=float, default=FLOOD_S, help='seconds of flood')
    parser.add_argument('--output', type=Path, help='write the report here (JSON)')
    parser.add_argument('--markdown-from', type=Path, metavar='JSON',
                        help='print the table of a report written before, and exit')
    arguments = parser.parse_args()
    if arguments.markdown_from:
        print(markdown(json.loads(arguments.markdown_from.read_text(encoding='utf-8'))))
        return 0
    report = measure(arguments.stops, arguments.seed, arguments.flood_s)
    print(markdown(report))
    if arguments.output:
        write_atomically(arguments.output, json.dumps(report, indent=1) + '\n')
    return 0


if __name__ == '__main__':
    sys.exit(main())
