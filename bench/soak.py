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
Soak: steer_tyre_node at a fixed rate for a long time, with figures per minute.

The node runs in its own process on its default executor, fed JointState inputs by
bench/steering_sender.py at RATE_HZ for DURATION_S and read by bench/output_receiver.py (the
harness of bench_node.py). Every SAMPLE_S the node's resident memory and CPU time are sampled
from /proc. Per minute of send time: inputs delivered (all outputs arrived) against those sent
in that minute at the rate, latency p50/p99 (the last stamped output's arrival minus the send
stamp), resident memory at the minute's end and CPU per input over the minute. In all: inputs
sent, lost, CPU per input, memory growth from the first minute to the last.

Usage: python bench/soak.py [--rate HZ] [--duration S] [--output JSON] [--markdown-from JSON]
(make soak: 1 kHz for 10 minutes; bench/run.py --quick runs a short one.)
"""

import argparse
import json
import math
from pathlib import Path
import sys
import tempfile
import time

from bench_node import read_line
from bench_node import start_python
from bench_node import START_TIMEOUT_S
from bench_node import SubjectProcess
import numpy as np
from steer_tyre_kinematics.files import write_atomically

SAMPLE_S = 5.0
MINUTE_S = 60.0


def resident_mb(pid):
    """Return the resident set size, MB, of process pid."""
    for line in Path(f'/proc/{pid}/status').read_text().splitlines():
        if line.startswith('VmRSS:'):
            return int(line.split()[1]) / 1024.0
    raise RuntimeError(f'no VmRSS for process {pid}')


def minute_figures(record, rate, duration, samples):
    """
    Return the per-minute figures of a soak from the receiver's record and the samples.

    Minutes count from the first delivered send stamp, the sender's start to within a period.
    """
    arrivals = [dict(pairs) for pairs in record['arrivals'].values()]
    stamps = np.array(sorted(set.intersection(*(set(map(int, by)) for by in arrivals))))
    start_ns = int(stamps[0]) if len(stamps) else 0
    latest = {stamp: max(by[stamp] for by in arrivals) for stamp in stamps.tolist()}
    latencies = np.array([latest[stamp] - stamp for stamp in stamps.tolist()]) / 1e3
    minutes = []
    for index in range(math.ceil(duration / MINUTE_S)):
        begin, end = index * MINUTE_S, min((index + 1) * MINUTE_S, duration)
        window = (stamps >= start_ns + begin * 1e9) & (stamps < start_ns + end * 1e9)
        inside = [sample for sample in samples if begin < sample['t'] <= end + SAMPLE_S / 2]
        first = [sample for sample in samples if sample['t'] <= begin + SAMPLE_S / 2]
        cpu_ns = (inside[-1]['cpu_ns'] - first[-1]['cpu_ns']) if inside and first else None
        delivered = int(np.count_nonzero(window))
        minutes.append({
            'minute': index + 1,
            'sent_at_rate': round(rate * (end - begin)),
            'delivered': delivered,
            'p50_us': float(np.percentile(latencies[window], 50)) if delivered else None,
            'p99_us': float(np.percentile(latencies[window], 99)) if delivered else None,
            'rss_mb': inside[-1]['rss_mb'] if inside else None,
            'cpu_us_per_input': cpu_ns / 1e3 / delivered if cpu_ns and delivered else None,
        })
    return minutes


def soak(rate=1000.0, duration=600.0):
    """Run the soak; return its report (see the module docstring)."""
    subject = SubjectProcess('node', 'events')
    try:
        with tempfile.TemporaryDirectory(prefix='soak_') as directory:
            record_path = Path(directory) / 'record.json'
            receiver = start_python('output_receiver.py', subject.namespace, record_path)
            try:
                if read_line(receiver, START_TIMEOUT_S) != 'ready':
                    raise RuntimeError('output_receiver did not get ready')
                sender = start_python('steering_sender.py', subject.namespace, rate, duration)
                if read_line(sender, START_TIMEOUT_S) != 'sending':
                    raise RuntimeError('steering_sender did not start sending')
                start = time.monotonic()
                samples = []
                while sender.poll() is None:
                    samples.append({'t': time.monotonic() - start,
                                    'rss_mb': resident_mb(subject.process.pid),
                                    'cpu_ns': subject.cpu_ns()})
                    time.sleep(min(SAMPLE_S, max(0.0, duration + 1.0 - samples[-1]['t'])))
                sent = json.loads(sender.stdout.read().strip().splitlines()[-1])
                time.sleep(1.0)
            finally:
                receiver.send_signal(2)
                receiver.wait(timeout=60)
            record = json.loads(record_path.read_text())
    finally:
        subject.stop()
    minutes = minute_figures(record, rate, duration, samples)
    delivered = sum(minute['delivered'] for minute in minutes)
    cpu = [minute['cpu_us_per_input'] for minute in minutes if minute['cpu_us_per_input']]
    rss = [minute['rss_mb'] for minute in minutes if minute['rss_mb'] is not None]
    return {'rate_hz': rate, 'duration_s': duration, 'sent': sent['sent'],
            'lost': sent['sent'] - delivered, 'sender_acked': sent['acked'],
            'cpu_us_per_input_median': float(np.median(cpu)) if cpu else None,
            'rss_first_mb': rss[0] if rss else None, 'rss_last_mb': rss[-1] if rss else None,
            'minutes': minutes}


def table(report):
    """Return the report as a readable table, a row per minute."""
    lines = [f"soak: {report['rate_hz']:g} Hz for {report['duration_s']:g} s: "
             f"{report['sent']} sent, {report['lost']} lost; CPU per input (median of the "
             f"minutes) {report['cpu_us_per_input_median'] or math.nan:.0f} us; memory "
             f"{report['rss_first_mb'] or math.nan:.1f} -> {report['rss_last_mb'] or math.nan:.1f}"
             ' MB',
             'minute  sent@rate  delivered  p50[us]  p99[us]  rss[MB]  cpu/input[us]']
    for minute in report['minutes']:
        lines.append(
            f"{minute['minute']:6d}  {minute['sent_at_rate']:9d}  {minute['delivered']:9d}  "
            f"{minute['p50_us'] or math.nan:7.0f}  {minute['p99_us'] or math.nan:7.0f}  "
            f"{minute['rss_mb'] or math.nan:7.1f}  {minute['cpu_us_per_input'] or math.nan:13.0f}")
    return '\n'.join(lines)


def markdown_table(report):
    """Return the table of a soak report in doc/reliability.md, a row per minute."""
    rows = ['| minute | sent at the rate | delivered | latency p50 | latency p99 | '
            'resident memory | CPU per input |', '|---|---|---|---|---|---|---|']
    for minute in report['minutes']:
        rows.append(f"| {minute['minute']} | {minute['sent_at_rate']:,} | "
                    f"{minute['delivered']:,} | {minute['p50_us']:.0f} µs | "
                    f"{minute['p99_us'] / 1e3:.1f} ms | {minute['rss_mb']:.1f} MB | "
                    f"{minute['cpu_us_per_input']:.0f} µs |")
    return '\n'.join(rows)


def main():
    """Run the soak, print its table, write its report."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('--rate', type=float, default=1000.0, help='inputs per second')
    parser.add_argument('--duration', type=float, default=600.0, help='seconds of sending')
    parser.add_argument('--output', help='JSON report to write')
    parser.add_argument('--markdown-from', metavar='REPORT',
                        help='print the documented table of an earlier report; measure nothing')
    arguments = parser.parse_args()
    if arguments.markdown_from:
        print(markdown_table(json.loads(Path(arguments.markdown_from).read_text())))
        return 0
    report = soak(arguments.rate, arguments.duration)
    if arguments.output:
        write_atomically(arguments.output, json.dumps(report, indent=2) + '\n')
    print(table(report))
    return 0


if __name__ == '__main__':
    sys.exit(main())
