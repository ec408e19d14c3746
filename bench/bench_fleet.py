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
Time steer_tyre_bag over a fleet of bags: --jobs 1, --jobs 2, a Dask cluster, single runs.

Writes 16 bags of 10^5 Float64 steering angles each (bench_bag's sine sweep at 1 kHz bag
time, mcap) and one bag of all their messages (16 x 10^5) in a temporary directory, starts a
distributed.LocalCluster of 2 single-threaded worker processes on 127.0.0.1 (no dashboard),
then times, by wall clock from the start of the command to its exit (interpreter start-up
included), each repetition running every mode once in an order that alternates:

- jobs1: steer_tyre_bag BAGS... --output-dir DIR --jobs 1 (in one process);
- jobs2: the same with --jobs 2 (two worker processes);
- dask: the same with --scheduler ADDRESS of the LocalCluster (started once, before; its
  start-up is reported apart, as a cluster outlives the runs it serves);
- sequential: 16 runs of steer_tyre_bag INPUT_BAG OUTPUT_BAG, one after the other (the floor
  the fleet form must beat: what a shell loop does);
- one_bag: one run of steer_tyre_bag on the bag of 16 x 10^5 messages (the same work with one
  start-up and one bag).

Each repetition also runs two CPU-bound Python processes one after the other and then at once:
machine_parallel_speedup is what the machine gives two processes then (2 on two free cores,
less when others' work takes a core).

Per-bag start-up overhead: of a single run, (sequential - one_bag) / 16 (the interpreter,
the imports, opening and closing the bags); of a bag inside one fleet run,
(jobs1 - one_bag) / 16 (opening and closing the bags). bulk_mb_per_s is the rate at which
the tool gets through a bag whose bytes are mostly on another topic (an incompressible 200 kB
blob at 10 Hz beside the steering at 1 kHz), as a fleet's recordings are: what it has to
read, not the steering messages alone, then bounds it.

After each run the outputs are checked: every bag's output has every output topic with one
message per input. Figures are medians over the repetitions; speed-ups are in messages per
second over jobs1's, of the medians and of the fastest runs (on a shared machine the median
shows others' load as much as ours).

Usage: python bench/bench_fleet.py [--bags N] [--messages N] [--repeats N]
"""

import argparse
import math
import os
from pathlib import Path
import shutil
import statistics
import struct
import subprocess
import sys
import tempfile
import time

import bench_bag
from rosbags.rosbag2 import Reader
from rosbags.rosbag2 import Writer
from steer_tyre_kinematics.bag.cdr import CDR_LE_HEADER
from steer_tyre_kinematics.bag.cdr import TYPESTORE
from steer_tyre_kinematics.bag.conversion import output_topics
from steer_tyre_kinematics.bag.storage import STORAGES
from steer_tyre_kinematics.files import find_executable

MODES = ('jobs1', 'jobs2', 'dask', 'sequential', 'one_bag')
TARGETS = {'jobs2_speedup': 1.7, 'dask_speedup': 1.6}
BULK_TOPIC = '/camera/image_raw'
BULK_BYTES = 200_000
BULK_EVERY = 100  # a blob per 100 steering messages: 10 Hz beside 1 kHz


def write_bulk_bag(path, count):
    """Write count steering angles at 1 kHz and a BULK_BYTES random blob every BULK_EVERY."""
    rng = os.urandom
    with Writer(path, version=9, storage_plugin=STORAGES['mcap']) as writer:
        steering = writer.add_connection(bench_bag.STEERING_TOPIC, 'std_msgs/msg/Float64',
                                         typestore=TYPESTORE)
        bulk = writer.add_connection(BULK_TOPIC, 'std_msgs/msg/String', typestore=TYPESTORE)
        for index in range(count):
            timestamp = bench_bag.START_NS + index * bench_bag.PERIOD_NS
            writer.write(steering, timestamp,
                         struct.pack('<4sd', CDR_LE_HEADER, 0.6 * math.sin(index * 1e-4)))
            if index % BULK_EVERY == 0:
                text = rng(BULK_BYTES // 2).hex().encode()
                writer.write(bulk, timestamp, CDR_LE_HEADER + struct.pack('<I', len(text) + 1)
                             + text + b'\0')


def bag_bytes(path):
    """Return the size of a bag directory's files, bytes."""
    return sum(file.stat().st_size for file in Path(path).iterdir())


def check_outputs(outputs, messages):
    """Raise RuntimeError unless every output bag has every output topic, messages each."""
    expected = {(topic, messages) for topic in output_topics('/')}
    for output in outputs:
        with Reader(output) as reader:
            found = {(c.topic, c.msgcount) for c in reader.connections}
        if found != expected:
            raise RuntimeError(f'{output}: {sorted(found)}, expected {sorted(expected)}')


def timed(command):
    """Run command; return its wall time, s. Raises RuntimeError if it fails."""
    start = time.perf_counter()
    completed = subprocess.run(command, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                               text=True)
    seconds = time.perf_counter() - start
    if completed.returncode:
        raise RuntimeError(f'{" ".join(map(str, command))} failed:\n{completed.stderr}')
    return seconds


# CPU-bound work of about half a second, in a process of its own: what two cores give two.
SPIN = [sys.executable, '-c', 'sum(i * i for i in range(10_000_000))']


def parallel_ceiling():
    """Return (s for two SPIN processes one after the other, s for the two at once)."""
    start = time.perf_counter()
    for _ in range(2):
        subprocess.run(SPIN, check=True)
    sequential = time.perf_counter() - start
    start = time.perf_counter()
    processes = [subprocess.Popen(SPIN) for _ in range(2)]
    if any(process.wait() for process in processes):
        raise RuntimeError('the ceiling processes failed')
    return sequential, time.perf_counter() - start


def start_cluster(workers):
    """Return (LocalCluster of workers single-threaded processes on 127.0.0.1, start-up s)."""
    from distributed import LocalCluster
    start = time.perf_counter()
    cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                           host='127.0.0.1', dashboard_address=None)
    return cluster, time.perf_counter() - start


def measure(bags=16, messages=100_000, repeats=3):
    """
    Time the modes (see the module docstring) on bags bags of messages Float64 inputs each.

    Return {bags, messages_per_bag, messages, input_bytes, output_bytes, cores,
    cluster_startup_s, modes: {mode: {s, runs_s, msgs_per_s, input_mb_per_s}},
    jobs2_speedup, dask_speedup, sequential_speedup (jobs1 over sequential), the first two of
    the fastest runs too (jobs2_speedup_best, dask_speedup_best: on a machine shared with others'
    work the medians show their load as much as ours),
    single_run_overhead_s, fleet_bag_overhead_s (per bag; *_best_s of the fastest runs),
    bulk: {...}, machine_parallel_speedup(_best), load_average}.
    Raises RuntimeError if a run fails or writes wrong outputs.
    """
    tool = find_executable('steer_tyre_bag')
    total = bags * messages
    load_before = os.getloadavg()[0]
    with tempfile.TemporaryDirectory(prefix='bench_fleet_') as directory:
        directory = Path(directory)
        inputs = [directory / 'in' / f'drive_{index:02d}' for index in range(bags)]
        bench_bag.write_steering_bag(inputs[0], 'mcap', messages)
        for path in inputs[1:]:
            shutil.copytree(inputs[0], path)
        one_bag = directory / 'one' / 'drive_all'
        bench_bag.write_steering_bag(one_bag, 'mcap', total)
        input_bytes = sum(bag_bytes(path) for path in inputs)
        cluster, cluster_startup_s = start_cluster(2)
        out = directory / 'out'
        commands = {
            'jobs1': [[tool, *inputs, '--output-dir', out, '--jobs', '1']],
            'jobs2': [[tool, *inputs, '--output-dir', out, '--jobs', '2']],
            'dask': [[tool, *inputs, '--output-dir', out, '--scheduler',
                      cluster.scheduler_address]],
            'sequential': [[tool, path, out / path.name] for path in inputs],
            'one_bag': [[tool, one_bag, out / one_bag.name]],
        }
        runs = {mode: [] for mode in MODES}
        ceiling = []
        output_bytes = None
        try:
            for repeat in range(repeats):
                ceiling.append(parallel_ceiling())
                for mode in (MODES if repeat % 2 == 0 else MODES[::-1]):
                    shutil.rmtree(out, ignore_errors=True)
                    out.mkdir()
                    runs[mode].append(sum(timed(command) for command in commands[mode]))
                    if mode == 'one_bag':
                        check_outputs([out / one_bag.name], total)
                    else:
                        check_outputs([out / path.name for path in inputs], messages)
                        output_bytes = sum(bag_bytes(out / path.name) for path in inputs)
        finally:
            cluster.close()
        bulk = measure_bulk(directory / 'bulk', tool, messages, repeats)
    seconds = {mode: statistics.median(runs[mode]) for mode in MODES}
    best = {mode: min(runs[mode]) for mode in MODES}
    return {
        'bags': bags, 'messages_per_bag': messages, 'messages': total,
        'input_bytes': input_bytes, 'output_bytes': output_bytes, 'cores': os.cpu_count(),
        'cluster_startup_s': cluster_startup_s,
        'modes': {mode: {'s': seconds[mode], 'runs_s': runs[mode],
                         'msgs_per_s': total / seconds[mode],
                         'input_mb_per_s': input_bytes / 1e6 / seconds[mode],
                         'best_s': best[mode], 'best_msgs_per_s': total / best[mode]}
                  for mode in MODES},
        'jobs2_speedup': seconds['jobs1'] / seconds['jobs2'],
        'dask_speedup': seconds['jobs1'] / seconds['dask'],
        # Of the fastest run of each mode: what the machine gives when others leave it alone.
        'jobs2_speedup_best': best['jobs1'] / best['jobs2'],
        'dask_speedup_best': best['jobs1'] / best['dask'],
        # Two CPU-bound processes at once against one after the other, in the same repetitions.
        'machine_parallel_speedup': statistics.median(one / two for one, two in ceiling),
        'machine_parallel_speedup_best': max(one / two for one, two in ceiling),
        'sequential_speedup': seconds['sequential'] / seconds['jobs1'],
        'single_run_overhead_s': (seconds['sequential'] - seconds['one_bag']) / bags,
        'fleet_bag_overhead_s': (seconds['jobs1'] - seconds['one_bag']) / bags,
        'single_run_overhead_best_s': (best['sequential'] - best['one_bag']) / bags,
        'fleet_bag_overhead_best_s': (best['jobs1'] - best['one_bag']) / bags,
        'bulk': bulk,
        # The 1-minute load average before and after: others' work on a shared machine shows.
        'load_average': [load_before, os.getloadavg()[0]],
    }


def measure_bulk(directory, tool, messages, repeats):
    """Time single runs on a bag of messages steering angles and bulky blobs beside them."""
    directory.mkdir()
    path = directory / 'bulky'
    write_bulk_bag(path, messages)
    size = bag_bytes(path)
    runs = []
    for _ in range(repeats):
        shutil.rmtree(directory / 'out', ignore_errors=True)
        runs.append(timed([tool, path, directory / 'out']))
        check_outputs([directory / 'out'], messages)
    seconds = statistics.median(runs)
    return {'messages': messages, 'bytes': size, 's': seconds, 'runs_s': runs,
            'msgs_per_s': messages / seconds, 'mb_per_s': size / 1e6 / seconds,
            'best_s': min(runs), 'best_mb_per_s': size / 1e6 / min(runs)}


def table_rows(figures):
    """Return the printed rows of a report's fleet section."""
    modes = figures['modes']
    rows = [f"fleet {mode:10s} {modes[mode]['s']:6.2f} s  {modes[mode]['msgs_per_s']:9,.0f} "
            f"msg/s  {modes[mode]['input_mb_per_s']:5.1f} MB/s of input; fastest run "
            f"{modes[mode]['best_s']:6.2f} s  {modes[mode]['best_msgs_per_s']:9,.0f} msg/s"
            for mode in MODES]
    rows.append(f"fleet speed-ups over --jobs 1: --jobs 2 {figures['jobs2_speedup']:.2f}x "
                f"(target >= {TARGETS['jobs2_speedup']}x), Dask {figures['dask_speedup']:.2f}x "
                f"(target >= {TARGETS['dask_speedup']}x); of the fastest runs "
                f"{figures['jobs2_speedup_best']:.2f}x and {figures['dask_speedup_best']:.2f}x; "
                f"--jobs 1 over sequential single runs {figures['sequential_speedup']:.2f}x")
    rows.append('fleet machine: two CPU-bound processes at once '
                f"{figures['machine_parallel_speedup']:.2f}x one after the other (best "
                f"{figures['machine_parallel_speedup_best']:.2f}x)")
    rows.append(f"fleet start-up per bag: single run {figures['single_run_overhead_s']:.3f} s "
                f"(fastest runs {figures['single_run_overhead_best_s']:.3f} s), in a fleet run "
                f"{figures['fleet_bag_overhead_s']:.3f} s "
                f"({figures['fleet_bag_overhead_best_s']:.3f} s); LocalCluster start-up "
                f"{figures['cluster_startup_s']:.2f} s; a bulky bag "
                f"({figures['bulk']['bytes'] / 1e6:.0f} MB) {figures['bulk']['mb_per_s']:.0f} "
                f"MB/s (fastest {figures['bulk']['best_mb_per_s']:.0f})")
    return rows


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('--bags', type=int, default=16)
    parser.add_argument('--messages', type=int, default=100_000)
    parser.add_argument('--repeats', type=int, default=3)
    arguments = parser.parse_args()
    print(f'{os.cpu_count()} cores; {arguments.bags} bags of {arguments.messages} Float64 '
          f'input messages; median of {arguments.repeats} runs of each mode, alternating')
    print('\n'.join(table_rows(measure(arguments.bags, arguments.messages,
                                       arguments.repeats))))


if __name__ == '__main__':
    main()
