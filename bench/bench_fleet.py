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
Time steer_tyre_bag over a fleet of bags: --jobs 1, --jobs 2, Dask clusters, single runs.

Writes 16 bags of 10^5 Float64 steering angles each (bench_bag's sine sweep at 1 kHz bag
time, mcap) and one bag of all their messages (16 x 10^5) in a temporary directory, starts two
distributed.LocalClusters of 2 single-threaded worker processes on 127.0.0.1 (no dashboard),
one in this process and one in another Python program (cluster_host.py, which imports
matplotlib as an analysis script would; spawned workers import their host's main module, so
the two clusters' workers hold different heaps), then times, by wall clock from the start of
the command to its exit (interpreter start-up included), each repetition running every mode
once in an order that alternates:

- jobs1: steer_tyre_bag BAGS... --output-dir DIR --jobs 1 (in one process);
- jobs2: the same with --jobs 2 (two worker processes);
- dask: the same with --scheduler ADDRESS of the LocalCluster of this process (started once,
  before; its start-up is reported apart, as a cluster outlives the runs it serves);
- dask_other_host: the same on the LocalCluster of cluster_host.py;
- sequential: 16 runs of steer_tyre_bag INPUT_BAG OUTPUT_BAG, one after the other (the floor
  the fleet form must beat: what a shell loop does);
- one_bag: one run of steer_tyre_bag on the bag of 16 x 10^5 messages (the same work with one
  start-up and one bag).

With --fleet-only, neither sequential nor one_bag nor the bulky bag below (nor the figures
drawn from them). With --unfrozen, also dask_unfrozen and dask_other_host_unfrozen: the Dask
modes with the workers' convert_bag leaving the heap to the garbage collector, as it did
before it froze it (see fleet._frozen_heap); the before of that change, in the same
repetitions.

Each repetition also runs two CPU-bound Python processes one after the other and then at once:
machine_parallel_speedup is what the machine gives two processes then (2 on two free cores,
less when others' work takes a core). efficiency is, per repetition, a mode's speed-up over
jobs1 divided by the machine's of that repetition (target >= 0.85), as median and range.

Each repetition then converts one bag (convert_bag, timed inside the call) in a process of
its own and on a worker of each cluster: per_bag is the CPU time of the thread that converted
it, the garbage collector's full collections in it and the objects the collector tracked
before (process CPU time shows others' load less than wall time does).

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

Usage: python bench/bench_fleet.py [--bags N] [--messages N] [--repeats N] [--fleet-only]
                                   [--unfrozen] [--output FIGURES.json]
"""

import argparse
import contextlib
import gc
import json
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
from steer_tyre_kinematics.bag.fleet import convert_bag
from steer_tyre_kinematics.bag.fleet import output_path
from steer_tyre_kinematics.bag.storage import STORAGES
from steer_tyre_kinematics.files import find_executable

BENCH = Path(__file__).resolve().parent
MODES = ('jobs1', 'jobs2', 'dask', 'dask_other_host', 'sequential', 'one_bag')
SINGLE_RUN_MODES = ('sequential', 'one_bag')
# The Dask modes as convert_bag was before it froze the heap (--unfrozen).
UNFROZEN_MODES = ('dask_unfrozen', 'dask_other_host_unfrozen')
TARGETS = {'jobs2_speedup': 1.7, 'dask_speedup': 1.6}
# A parallel mode's speed-up over jobs1, over the machine's own two-process one.
EFFICIENCY_TARGET = 0.85
# Where one bag is converted for per_bag, by probe_bag: a process of its own, or a cluster.
PROBE_PROCESS = 'process'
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


def start_other_host(workers):
    """Return (cluster_host.py's process, its scheduler's address, start-up s)."""
    start = time.perf_counter()
    host = subprocess.Popen([sys.executable, str(BENCH / 'cluster_host.py'), str(workers)],
                            stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                            stderr=subprocess.DEVNULL, text=True)
    address = host.stdout.readline().strip()
    if not address:
        host.kill()
        raise RuntimeError(f'cluster_host.py gave no address (exit status {host.wait()})')
    return host, address, time.perf_counter() - start


def unfreeze_on_worker(unfrozen):
    """On a Dask worker: make convert_bag freeze the heap (as it does) or not (as before)."""
    from steer_tyre_kinematics.bag import fleet
    frozen_heap = fleet.__dict__.setdefault('_bench_frozen_heap', fleet._frozen_heap)
    fleet._frozen_heap = contextlib.nullcontext if unfrozen else frozen_heap


def probe_bag(input_path, output_dir):
    """
    Convert input_path into output_dir with convert_bag; return what it cost, from inside.

    {thread_cpu_s, wall_s, full_collections, full_collections_s, objects}: the CPU time (user
    and system) of the calling thread, the wall time, the garbage collector's full collections
    during the call and their thread CPU time, and the objects it tracked before the call.
    """
    full = []

    def on_collection(phase, info):
        if info['generation'] == 2:
            full.append(time.thread_time() if phase == 'stop' else -time.thread_time())

    objects = len(gc.get_objects())
    gc.callbacks.append(on_collection)
    start, start_cpu = time.perf_counter(), time.thread_time()
    try:
        result = convert_bag(input_path, output_dir)
    finally:
        gc.callbacks.remove(on_collection)
    if result.failed:
        raise RuntimeError(f'{input_path}: {result.error}')
    return {'thread_cpu_s': time.thread_time() - start_cpu,
            'wall_s': time.perf_counter() - start, 'full_collections': len(full) // 2,
            'full_collections_s': sum(full), 'objects': objects}


# probe_bag in a process of its own: argv[1:] are its arguments, its result the JSON printed.
PROBE_COMMAND = [sys.executable, '-c', f'import json, sys; sys.path.insert(0, {str(BENCH)!r}); '
                 'import bench_fleet; print(json.dumps(bench_fleet.probe_bag(*sys.argv[1:])))']


def probe(where, input_path, output_dir):
    """Return probe_bag's figures of input_path in PROBE_PROCESS or on a Client's worker."""
    shutil.rmtree(output_path(input_path, output_dir), ignore_errors=True)
    if where == PROBE_PROCESS:
        completed = subprocess.run([*PROBE_COMMAND, input_path, output_dir], check=True,
                                   stdout=subprocess.PIPE, text=True)
        return json.loads(completed.stdout)
    return where.submit(probe_bag, str(input_path), str(output_dir), pure=False).result()


def spread(values):
    """Return {median, min, max, runs} of values."""
    return {'median': statistics.median(values), 'min': min(values), 'max': max(values),
            'runs': list(values)}


def measure(bags=16, messages=100_000, repeats=3, unfrozen=False, single_runs=True):
    """
    Time the modes (see the module docstring) on bags bags of messages Float64 inputs each.

    Return {bags, messages_per_bag, messages, input_bytes, output_bytes, cores,
    cluster_startup_s, other_host_startup_s, modes: {mode: {s, runs_s, msgs_per_s,
    input_mb_per_s}}, jobs2_speedup, dask_speedup, sequential_speedup (jobs1 over sequential),
    the first two of the fastest runs too (jobs2_speedup_best, dask_speedup_best: on a machine
    shared with others' work the medians show their load as much as ours), efficiency: {mode:
    spread()} of the parallel modes, per_bag: {where: {figure: spread()}} of probe_bag,
    single_run_overhead_s, fleet_bag_overhead_s (per bag; *_best_s of the fastest runs),
    bulk: {...}, machine_parallel_speedup(_best), load_average}. unfrozen: also run
    UNFROZEN_MODES; not single_runs: neither SINGLE_RUN_MODES nor bulk (nor sequential_speedup
    and the *_overhead_* figures). Raises RuntimeError if a run fails or writes wrong outputs.
    """
    from distributed import Client
    tool = find_executable('steer_tyre_bag')
    total = bags * messages
    modes = tuple(mode for mode in MODES if single_runs or mode not in SINGLE_RUN_MODES) + (
        UNFROZEN_MODES if unfrozen else ())
    load_before = os.getloadavg()[0]
    with tempfile.TemporaryDirectory(prefix='bench_fleet_') as directory, \
            contextlib.ExitStack() as stack:
        directory = Path(directory)
        inputs = [directory / 'in' / f'drive_{index:02d}' for index in range(bags)]
        bench_bag.write_steering_bag(inputs[0], 'mcap', messages)
        for path in inputs[1:]:
            shutil.copytree(inputs[0], path)
        one_bag = directory / 'one' / 'drive_all'
        if single_runs:
            bench_bag.write_steering_bag(one_bag, 'mcap', total)
        input_bytes = sum(bag_bytes(path) for path in inputs)
        cluster, cluster_startup_s = start_cluster(2)
        stack.callback(cluster.close)
        host, other_address, other_host_startup_s = start_other_host(2)
        stack.callback(host.wait, 60)
        stack.callback(host.stdin.close)
        # This process's own clients of the clusters: they set how the workers convert.
        clients = {'dask': stack.enter_context(Client(cluster.scheduler_address,
                                                      set_as_default=False)),
                   'dask_other_host': stack.enter_context(Client(other_address,
                                                                 set_as_default=False))}
        out = directory / 'out'
        dask = {mode: (clients[mode.removesuffix('_unfrozen')], mode.endswith('_unfrozen'))
                for mode in modes if mode.startswith('dask')}
        addresses = {'dask': cluster.scheduler_address, 'dask_other_host': other_address}
        commands = {
            'jobs1': [[tool, *inputs, '--output-dir', out, '--jobs', '1']],
            'jobs2': [[tool, *inputs, '--output-dir', out, '--jobs', '2']],
            **{mode: [[tool, *inputs, '--output-dir', out, '--scheduler',
                       addresses[mode.removesuffix('_unfrozen')]]] for mode in dask},
            'sequential': [[tool, path, out / path.name] for path in inputs],
            'one_bag': [[tool, one_bag, out / one_bag.name]],
        }

        def prepare(mode):
            """Set the workers of a Dask mode to convert as it says; return where it runs."""
            if mode not in dask:
                return PROBE_PROCESS
            client, unfreeze = dask[mode]
            client.run(unfreeze_on_worker, unfreeze)
            return client

        runs = {mode: [] for mode in modes}
        probes = {where: [] for where in (PROBE_PROCESS, *dask)}
        ceiling = []
        output_bytes = None
        for repeat in range(repeats):
            ceiling.append(parallel_ceiling())
            for mode in (modes if repeat % 2 == 0 else modes[::-1]):
                shutil.rmtree(out, ignore_errors=True)
                out.mkdir()
                prepare(mode)
                runs[mode].append(sum(timed(command) for command in commands[mode]))
                if mode == 'one_bag':
                    check_outputs([out / one_bag.name], total)
                else:
                    check_outputs([out / path.name for path in inputs], messages)
                    output_bytes = sum(bag_bytes(out / path.name) for path in inputs)
            for where in (list(probes) if repeat % 2 == 0 else list(probes)[::-1]):
                probes[where].append(probe(prepare(where), inputs[0], out))
        bulk = measure_bulk(directory / 'bulk', tool, messages, repeats) if single_runs else None
    seconds = {mode: statistics.median(runs[mode]) for mode in modes}
    best = {mode: min(runs[mode]) for mode in modes}
    machine = [one / two for one, two in ceiling]
    figures = {
        'bags': bags, 'messages_per_bag': messages, 'messages': total,
        'input_bytes': input_bytes, 'output_bytes': output_bytes, 'cores': os.cpu_count(),
        'cluster_startup_s': cluster_startup_s, 'other_host_startup_s': other_host_startup_s,
        'modes': {mode: {'s': seconds[mode], 'runs_s': runs[mode],
                         'msgs_per_s': total / seconds[mode],
                         'input_mb_per_s': input_bytes / 1e6 / seconds[mode],
                         'best_s': best[mode], 'best_msgs_per_s': total / best[mode]}
                  for mode in modes},
        'jobs2_speedup': seconds['jobs1'] / seconds['jobs2'],
        'dask_speedup': seconds['jobs1'] / seconds['dask'],
        # Of the fastest run of each mode: what the machine gives when others leave it alone.
        'jobs2_speedup_best': best['jobs1'] / best['jobs2'],
        'dask_speedup_best': best['jobs1'] / best['dask'],
        # Two CPU-bound processes at once against one after the other, in the same repetitions.
        'machine_parallel_speedup': statistics.median(machine),
        'machine_parallel_speedup_best': max(machine),
        'efficiency': {mode: spread([one / parallel / two for one, parallel, two
                                     in zip(runs['jobs1'], runs[mode], machine)])
                       for mode in ('jobs2', *dask)},
        'per_bag': {where: {figure: spread([bag[figure] for bag in probes[where]])
                            for figure in probes[where][0]} for where in probes},
        # The 1-minute load average before and after: others' work on a shared machine shows.
        'load_average': [load_before, os.getloadavg()[0]],
    }
    if single_runs:
        figures.update({
            'sequential_speedup': seconds['sequential'] / seconds['jobs1'],
            'single_run_overhead_s': (seconds['sequential'] - seconds['one_bag']) / bags,
            'fleet_bag_overhead_s': (seconds['jobs1'] - seconds['one_bag']) / bags,
            'single_run_overhead_best_s': (best['sequential'] - best['one_bag']) / bags,
            'fleet_bag_overhead_best_s': (best['jobs1'] - best['one_bag']) / bags,
            'bulk': bulk})
    return figures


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
    rows = [f"fleet {mode:24s} {modes[mode]['s']:6.2f} s  {modes[mode]['msgs_per_s']:9,.0f} "
            f"msg/s  {modes[mode]['input_mb_per_s']:5.1f} MB/s of input; fastest run "
            f"{modes[mode]['best_s']:6.2f} s  {modes[mode]['best_msgs_per_s']:9,.0f} msg/s"
            for mode in modes]
    sequential = ('; --jobs 1 over sequential single runs '
                  f"{figures['sequential_speedup']:.2f}x" if 'sequential' in modes else '')
    rows.append(f"fleet speed-ups over --jobs 1: --jobs 2 {figures['jobs2_speedup']:.2f}x "
                f"(target >= {TARGETS['jobs2_speedup']}x), Dask {figures['dask_speedup']:.2f}x "
                f"(target >= {TARGETS['dask_speedup']}x); of the fastest runs "
                f"{figures['jobs2_speedup_best']:.2f}x and {figures['dask_speedup_best']:.2f}x"
                + sequential)
    rows.append('fleet machine: two CPU-bound processes at once '
                f"{figures['machine_parallel_speedup']:.2f}x one after the other (best "
                f"{figures['machine_parallel_speedup_best']:.2f}x); 1-minute load average "
                + ' then '.join(f'{load:.1f}' for load in figures['load_average']))
    rows.append("fleet speed-up over the machine's, per repetition (target >= "
                f'{EFFICIENCY_TARGET}): ' + ', '.join(
                    f"{mode} {ratio['median']:.2f} ({ratio['min']:.2f} to {ratio['max']:.2f})"
                    for mode, ratio in figures['efficiency'].items()))
    rows.append(f"fleet per bag of {figures['messages_per_bag']:,}, CPU s of the converting "
                'thread (range; full collections s; objects before): ' + ', '.join(
                    f"{where} {bag['thread_cpu_s']['median']:.2f} ("
                    f"{bag['thread_cpu_s']['min']:.2f} to {bag['thread_cpu_s']['max']:.2f}; "
                    f"{bag['full_collections_s']['median']:.2f} s; "
                    f"{bag['objects']['median']:,.0f})"
                    for where, bag in figures['per_bag'].items()))
    single_runs = (
        f"single run {figures['single_run_overhead_s']:.3f} s (fastest runs "
        f"{figures['single_run_overhead_best_s']:.3f} s), in a fleet run "
        f"{figures['fleet_bag_overhead_s']:.3f} s ({figures['fleet_bag_overhead_best_s']:.3f} "
        f"s); a bulky bag ({figures['bulk']['bytes'] / 1e6:.0f} MB) "
        f"{figures['bulk']['mb_per_s']:.0f} MB/s (fastest {figures['bulk']['best_mb_per_s']:.0f}"
        '); ' if 'sequential' in modes else '')
    rows.append(f'fleet start-up per bag: {single_runs}LocalCluster start-up '
                f"{figures['cluster_startup_s']:.2f} s here, "
                f"{figures['other_host_startup_s']:.2f} s in cluster_host.py")
    return rows


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('--bags', type=int, default=16)
    parser.add_argument('--messages', type=int, default=100_000)
    parser.add_argument('--repeats', type=int, default=3)
    parser.add_argument('--fleet-only', action='store_true',
                        help='neither the single-run modes nor the bulky bag')
    parser.add_argument('--unfrozen', action='store_true',
                        help='also run the Dask modes as convert_bag was before it froze the '
                        'heap')
    parser.add_argument('--output', help='JSON file to write the figures to')
    arguments = parser.parse_args()
    print(f'{os.cpu_count()} cores; {arguments.bags} bags of {arguments.messages} Float64 '
          f'input messages; median of {arguments.repeats} runs of each mode, alternating')
    figures = measure(arguments.bags, arguments.messages, arguments.repeats, arguments.unfrozen,
                      not arguments.fleet_only)
    if arguments.output:
        Path(arguments.output).write_text(json.dumps(figures, indent=1) + '\n')
    print('\n'.join(table_rows(figures)))


if __name__ == '__main__':
    main()
