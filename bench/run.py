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
The benchmark: the core, the node and the bag tool, each against its floor in the same run.

Writes a JSON report (atomically) and prints a short table. Every figure is the median of the
repetitions; the floors are measured in the same run, interleaved with what they bound:

* core, arrays: solve() on 10^6 angles against np.sin + np.cos on the same array;
* core, scalar: solve() on one float per call;
* node: steer_tyre_node against a relay node with its interface and no kinematics, per
  executor, over DDS with sender, node and receiver in processes of their own (bench_node.py);
* outputs: at 1 kHz on the events executor, the node and the relay with every output
  subscribed, only camber and none, and with none also the subscription that does nothing
  (deserialised and raw, bench/null_node.py): the cost per subscribed output
  (bench_node.measure_outputs);
* axle: at 1 kHz on the events executor, steer_axle_node with every output subscribed and with
  only steering_wheel_torque, beside steer_tyre_node with every output subscribed, received in
  C (bench/native_receiver.c), each on Fast DDS' defaults and with config/fastdds.xml, and the
  axle node's outputs all received in Python as above (bench_node.measure_axle);
* urdf: at 1 kHz, steer_tyre_node with its geometry from a URDF (the robot_description
  parameter) against the same geometry from its parameters, interleaved
  (bench_node.measure_urdf);
* joints: at 1 kHz, steer_tyre_node with a URDF geometry with publish_joint_states against
  without, interleaved, with its input on joint_states and on steering_angle
  (bench_node.measure_joints);
* bag tool: steer_tyre_bag on a 10^6-message Float64 bag against reading it and writing the
  output topics with rosbags and no kinematics, for mcap each --compression of the chunks
  against none, in time and in output size, and steer_tyre_bag --axle on as many
  steering-wheel angles beside it (bench_bag.py);
* fleet: steer_tyre_bag over 16 bags of 10^5 Float64, --jobs 1 against --jobs 2, Dask
  LocalClusters of 2 single-threaded workers (one started by the benchmark, one by another
  program) and 16 single-bag runs in sequence (bench_fleet.py).

Usage: python bench/run.py [--output REPORT.json] [--quick] [--only SECTION]
(--quick: fewer and shorter repetitions, to check that the benchmark runs, not for figures;
--only axle, --only urdf, --only joints: that section alone, e.g. into
bench/records/axle_benchmark.json.)
"""

import argparse
import datetime
import importlib.metadata
import json
import os
from pathlib import Path
import platform
import sys

import bench_bag
import bench_core
import bench_fleet
import bench_node
import soak
from steer_tyre_kinematics.files import write_atomically

FULL = {
    'core': {'repeats': 7},
    'node': {'rates': (100, 500, 1000), 'duration': 10.0, 'repeats': 5, 'search_duration': 5.0},
    'outputs': {'rate': 1000, 'duration': 10.0, 'repeats': 3},
    'axle': {'rate': 1000, 'duration': 60.0, 'repeats': 3},
    'urdf': {'rate': 1000, 'duration': 30.0, 'repeats': 2},
    'joints': {'rate': 1000, 'duration': 30.0, 'repeats': 2},
    'bag': {'messages': 1_000_000, 'repeats': 3},
    'fleet': {'bags': 16, 'messages': 100_000, 'repeats': 3},
}
QUICK = {
    'core': {'repeats': 3, 'angles': 100_000, 'scalar_calls': 2000},
    # The quick trials are short and do not wait the 3 s of Fast DDS's heartbeat for the
    # acknowledgement of the last inputs (the sender's ack_timeout): their figures show that the
    # benchmark runs, not what the node does.
    'node': {'rates': (1000,), 'duration': 0.5, 'repeats': 1, 'search_duration': 0.0,
             'ack_timeout': 0.2},
    'outputs': {'rate': 1000, 'duration': 0.5, 'repeats': 1, 'ack_timeout': 0.2},
    'axle': {'rate': 1000, 'duration': 0.5, 'repeats': 1, 'ack_timeout': 0.2},
    'urdf': {'rate': 1000, 'duration': 0.5, 'repeats': 1, 'ack_timeout': 0.2},
    'joints': {'rate': 1000, 'duration': 0.5, 'repeats': 1, 'ack_timeout': 0.2},
    'bag': {'messages': 10_000, 'repeats': 1},
    'fleet': {'bags': 4, 'messages': 2_000, 'repeats': 1},
    # The full soak is make soak (bench/soak.py, 10 minutes); --quick shows that it runs.
    'soak': {'rate': 1000.0, 'duration': 3.0},
}
TARGETS = {'core_array_ratio': 4.0, 'core_scalar_us': 10.0, 'core_axle_ratio': 2.5,
           'core_axle_scalar_us': 30.0, 'node_p50_ratio': 1.05,
           'node_cpu_ratio': 1.05, 'urdf_cpu_ratio': 1.05, 'joints_cpu_ratio': 1.10,
           'axle_p99_us': 5000.0,
           'axle_cpu_ratio_all': 1.8,
           'axle_cpu_ratio_torque': 0.8, 'bag_msgs_per_s': 100_000, 'bag_ratio': 1.5,
           'bag_zstd_size_ratio': 3.0, 'bag_axle_msgs_per_s': 100_000,
           'fleet_jobs2_speedup': bench_fleet.TARGETS['jobs2_speedup'],
           'fleet_dask_speedup': bench_fleet.TARGETS['dask_speedup']}


def machine():
    """Return what the figures were measured on."""
    model = next((line.split(':', 1)[1].strip()
                  for line in Path('/proc/cpuinfo').read_text().splitlines()
                  if line.startswith('model name')), platform.processor())
    versions = {name: importlib.metadata.version(name)
                for name in ('numpy', 'rosbags', 'ros-jazzy-rclpy', 'tqdm', 'distributed')}
    return {'cpu': model, 'cores': os.cpu_count(), 'system': platform.platform(),
            'python': platform.python_version(), **versions,
            'rmw': os.environ.get('RMW_IMPLEMENTATION', 'rmw_fastrtps_cpp (default)'),
            'date': datetime.date.today().isoformat()}


def ratio(numerator, denominator):
    """Return numerator / denominator, or None when either is missing."""
    return numerator / denominator if numerator is not None and denominator else None


def node_rows(node):
    """Return the table rows of the node section, one per executor and rate."""
    rows = []
    for executor, subjects in node['executors'].items():
        for node_rate, relay_rate, paired in zip(subjects['node']['rates'],
                                                 subjects['relay']['rates'],
                                                 subjects['paired_ratios']):
            rows.append(
                f"node {executor:15s} {node_rate['rate_hz']:5.0f} Hz  "
                f"p50 {node_rate['p50_us']:5.0f} us / relay {relay_rate['p50_us']:5.0f} = "
                f"{ratio(node_rate['p50_us'], relay_rate['p50_us']):.2f}x "
                f"(paired {paired['p50']:.2f}x)  p99 {node_rate['p99_us']:5.0f} us  "
                f"CPU {node_rate['cpu_us_per_input']:4.0f} us/input / relay "
                f"{relay_rate['cpu_us_per_input']:4.0f} = "
                f"{ratio(node_rate['cpu_us_per_input'], relay_rate['cpu_us_per_input']):.2f}x "
                f"(paired {paired['cpu']:.2f}x)  "
                f"lost {node_rate['lost']}/{node_rate['sent']} "
                f"(relay {relay_rate['lost']}/{relay_rate['sent']}), longest gap "
                f"{node_rate['longest_gap_ms']:.0f} ms (relay {relay_rate['longest_gap_ms']:.0f})")
        if 'highest_lossless_hz' in subjects['node']:
            rows.append(f'node {executor:15s} highest lossless rate: node '
                        f"{lossless(subjects['node'])}, relay {lossless(subjects['relay'])}")
    return rows


def figure(value, style='.0f'):
    """Return a figure formatted, or '-' when it is missing (None)."""
    return '-' if value is None else format(value, style)


def outputs_rows(outputs):
    """Return the table rows of the outputs section, one per subject and subscribed set."""
    paired = {ratios['subscribed']: ratios for ratios in outputs['paired_ratios']}
    rows = []
    for cell in outputs['cells']:
        ratios = paired[cell['subscribed']] if cell['subject'] == 'node' else None
        rows.append(
            f"outputs {cell['subject']:8s} {cell['subscribed']:6s} {cell['rate_hz']:.0f} Hz  CPU "
            f"{cell['cpu_us_per_input']:4.0f} us/input (main thread "
            f"{cell['cpu_main_thread_us_per_input']:4.0f})  p50 {figure(cell['p50_us']):>5s} us"
            f"  p99 {figure(cell['p99_us']):>6s} us  lost {figure(cell['lost'], 'd')}"
            f"/{cell['sent']}" + (f"  node/relay paired: CPU {figure(ratios['cpu'], '.2f')}x, "
                                  f"p50 {figure(ratios['p50'], '.2f')}x" if ratios else ''))
    return rows


AXLE_CELL_WORDS = {'wheel_all': 'steer_tyre_node, all {count} outputs subscribed',
                   'axle_all': 'steer_axle_node, all {count} outputs subscribed',
                   'axle_torque': 'steer_axle_node, only steering_wheel_torque subscribed',
                   'axle_all_python': 'steer_axle_node, all {count} outputs subscribed, received '
                                      'in Python'}
# The words of an axle cell on the package's Fast DDS profile, after those of its name.
PROFILE_WORDS = 'with `config/fastdds.xml`'
# The cells whose p99 and losses have targets, and the words of each ratio of measure_axle().
AXLE_TARGET_CELLS = ('axle_all', 'axle_all_profile')
AXLE_RATIO_WORDS = {'all': ('all subscribed', 'axle_cpu_ratio_all'),
                    'torque': ('steering_wheel_torque only', 'axle_cpu_ratio_torque')}


def trial_cores(cell):
    """Return the cores a trial's subject, receiver and sender used together while it sent."""
    per_input_us = (cell['cpu_us_per_input'] + cell['receiver_cpu_us_per_input']
                    + cell['sender_cpu_us_per_input'])
    return per_input_us * cell['sent_hz'] / 1e6


def receiver(cell):
    """Return the receiver of an axle cell: 'native' or 'python' (reports before 2026-12-22)."""
    return cell.get('receiver', 'python')


def on_defaults(name):
    """Return (the name of an axle cell or ratio on Fast DDS' defaults, whether name's is not)."""
    base = name.removesuffix('_profile')
    return base, base != name


def cell_words(name, cell):
    """Return what an axle cell measures, for the Performance table."""
    base, profile = on_defaults(name)
    words = AXLE_CELL_WORDS[base].format(count=cell['outputs_subscribed'])
    return f'{words}, {PROFILE_WORDS}' if profile else words


def ratio_rows(axle):
    """Return (ratio name, words, target key, on the profile) of each ratio an axle report has."""
    rows = []
    for name in axle['cpu_ratio_to_wheel_all']:
        base, profile = on_defaults(name)
        rows.append((name, *AXLE_RATIO_WORDS[base], profile))
    return rows


def sender_pause(cell):
    """Return the words of the sender's longest pause in a cell ('' in reports without it)."""
    pause = cell.get('longest_send_gap_ms')
    return '' if pause is None else f' (the sender paused {pause:.1f} ms at most)'


def trials_words(axle, cell):
    """Return how long an axle cell ran: its trial's duration, and their count if several."""
    count = cell['repetitions']
    return f"{axle['duration_s']:g} s" + (f' × {count}, the medians' if count > 1 else '')


def axle_ratio(axle, name, sign):
    """Return a ratio of measure_axle() in words: the median, and each repetition's if several."""
    each = axle.get('cpu_ratios_per_repetition', {}).get(name, ())
    words = f"{axle['cpu_ratio_to_wheel_all'][name]:.2f}{sign}"
    if len(each) < 2:
        return words
    return f"{words} (median of {', '.join(f'{value:.2f}{sign}' for value in each)})"


def axle_rows(axle):
    """Return the printed table's rows of the axle section."""
    rows = [f"axle {name:19s} {cell['rate_hz']:.0f} Hz  CPU {cell['cpu_us_per_input']:4.0f} "
            f"us/input  p50 {figure(cell['p50_us']):>5s} us  p99 {figure(cell['p99_us']):>6s} "
            f"us  lost {figure(cell['lost'], 'd')}/{cell['sent']}{sender_pause(cell)}  "
            f"{receiver(cell)} receiver {cell['receiver_cpu_us_per_input']:4.0f}, sender "
            f"{cell['sender_cpu_us_per_input']:3.0f} us/input: {trial_cores(cell):.2f} cores"
            for name, cell in axle['cells'].items()]
    rows += [f"axle CPU per input / the wheel node's, all subscribed"
             f"{', both with config/fastdds.xml' if profile else ''}: {words} "
             f"{axle_ratio(axle, name, 'x')} (target <= {TARGETS[target]}x)"
             for name, words, target, profile in ratio_rows(axle)]
    return rows


def axle_markdown_rows(axle):
    """Return the Performance table's rows of the axle section: each cell, then the ratios."""
    rows = []
    for name, cell in axle['cells'].items():
        latency = ('' if cell['p50_us'] is None else
                   f", p50 {cell['p50_us']:.0f} µs, p99 {cell['p99_us']:.0f} µs")
        rows.append(f"| {cell_words(name, cell)}, `{axle['executor']}`, {cell['rate_hz']:.0f} "
                    f'Hz for {trials_words(axle, cell)}: CPU per input | '
                    f"{cell['cpu_us_per_input']:.0f} µs"
                    f"{latency}, lost {cell['lost']} of {cell['sent']:,}{sender_pause(cell)}; "
                    f"{receiver(cell)} receiver {cell['receiver_cpu_us_per_input']:.0f} µs, "
                    'sender '
                    f"{cell['sender_cpu_us_per_input']:.0f} µs: {trial_cores(cell):.2f} cores "
                    '| — | — | '
                    f"{'p99 ≤ 5 ms, none lost' if name in AXLE_TARGET_CELLS else ''} |".replace(
                        '|  |', '| |'))
    for name, words, target, profile in ratio_rows(axle):
        both = f', {PROFILE_WORDS}' if profile else ''
        rows.append(f'| steer_axle_node, {words}{both}: CPU per input against '
                    f"steer_tyre_node's | — | steer_tyre_node, all subscribed{both} | "
                    f"{axle_ratio(axle, name, '×')} | ≤ {TARGETS[target]}× |")
    return rows


def lossless(subject):
    """Return the highest lossless rate of a subject in words."""
    rate = subject['highest_lossless_hz']
    bound = '>= ' if subject['highest_lossless_limited_by_sender'] else ''
    return 'none' if rate is None else f'{bound}{rate} Hz'


def urdf_rows(urdf):
    """Return the printed rows of the wheel node with a URDF geometry against parameters."""
    cells = urdf['cells']
    return [f"node, URDF     {urdf['rate_hz']:.0f} Hz, {urdf['duration_s']:g} s x "
            f"{cells['urdf']['repetitions']}: cpu {cells['urdf']['cpu_us_per_input']:.1f} us "
            'per input with the geometry from a URDF, '
            f"{cells['parameters']['cpu_us_per_input']:.1f} us from parameters: paired ratio "
            f"{urdf['cpu_ratio_urdf_to_parameters']:.3f} (target <= "
            f"{TARGETS['urdf_cpu_ratio']}); lost {cells['urdf']['lost']} and "
            f"{cells['parameters']['lost']}",
            f"node, URDF     callback in process: {urdf['callback_us']['urdf']:.2f} us with the "
            f"URDF geometry, {urdf['callback_us']['parameters']:.2f} us from parameters: "
            f"ratio {urdf['callback_ratio_urdf_to_parameters']:.3f}"]


def joints_rows(joints):
    """Return the printed rows of the joints section: publish_joint_states on and off by input."""
    rows = []
    for steering_input, figures in joints['inputs'].items():
        cells, callbacks = figures['cells'], figures['callback_us']
        rows += [f"node, joints   input on {steering_input}, {joints['rate_hz']:.0f} Hz, "
                 f"{joints['duration_s']:g} s x {cells['with']['repetitions']}: cpu "
                 f"{cells['with']['cpu_us_per_input']:.1f} us per input with "
                 f"publish_joint_states, {cells['without']['cpu_us_per_input']:.1f} us without: "
                 f"paired ratio {figures['cpu_ratio_with_to_without']:.3f} (target <= "
                 f"{TARGETS['joints_cpu_ratio']}); lost {cells['with']['lost']} and "
                 f"{cells['without']['lost']}",
                 f'node, joints   input on {steering_input}, callback in process: '
                 f"{callbacks['with']:.2f} us with publish_joint_states, "
                 f"{callbacks['without']:.2f} us without"]
    return rows


# --only SECTION: what measures it, and its printed rows.
SECTIONS = {'axle': (bench_node.measure_axle, axle_rows),
            'urdf': (bench_node.measure_urdf, urdf_rows),
            'joints': (bench_node.measure_joints, joints_rows)}


def table(report):
    """Return the printed table of a report."""
    if 'core' not in report:  # --only axle, --only urdf
        return '\n'.join(row for name, (_, rows) in SECTIONS.items() if name in report
                         for row in rows(report[name]))
    array, scalar, axle = (report['core'][part] for part in ('array', 'scalar', 'axle'))
    startup = report['node']['startup']
    rows = [f"core, arrays   solve {array['angles']} angles {array['solve_ms']:.1f} ms / floor "
            f"{array['floor_ms']:.1f} ms = {array['ratio']:.2f}x; into reused out= "
            f"{array['solve_reused_ms']:.1f} ms = {array['reused_ratio']:.2f}x (target <= "
            f"{TARGETS['core_array_ratio']}x)",
            f"core, scalar   solve one float {scalar['us_per_call']:.2f} us per call, solve_float "
            f"{scalar['solve_float_us']:.2f} us (target <= {TARGETS['core_scalar_us']} us)",
            f"core, axle     solve_axle {axle['angles']} angles {axle['solve_axle_ms']:.1f} ms = "
            f"{axle['ratio_to_wheel']:.2f}x the one-wheel solve (target <= "
            f"{TARGETS['core_axle_ratio']}x); one float {axle['us_per_call']:.2f} us per call "
            f"(target <= {TARGETS['core_axle_scalar_us']} us)",
            f"node           callback in process: {report['node']['callback_us']['node']:.1f} us"
            f", relay {report['node']['callback_us']['relay']:.1f} us",
            f"start-up       import kinematics {startup['import_kinematics_ms']:.0f} ms, node "
            f"+{startup['import_node_more_ms']:.0f} ms; first solve_float "
            f"{startup['first_solve_float_us']:.0f} us"]
    rows += node_rows(report['node'])
    rows += outputs_rows(report['outputs'])
    if 'axle' in report:
        rows += axle_rows(report['axle'])
    if 'urdf' in report:
        rows += urdf_rows(report['urdf'])
    if 'joints' in report:
        rows += joints_rows(report['joints'])
    for storage, figures in report['bag'].items():
        rows.append(f"bag, {storage:8s}  {figures['tool_msgs_per_s']:9,.0f} msg/s / floor "
                    f"{figures['floor_msgs_per_s']:9,.0f} msg/s: time ratio "
                    f"{figures['ratio']:.2f}x (targets >= {TARGETS['bag_msgs_per_s']:,} msg/s, "
                    f"<= {TARGETS['bag_ratio']}x)")
        if 'axle' in figures:
            axle = figures['axle']
            rows[-1] += (f"; axle {axle['msgs_per_s']:,.0f} msg/s ({axle['cpu_msgs_per_s']:,.0f} "
                         f"per CPU s), {axle['wheel_ratio']:.2f}x the wheel's time (target >= "
                         f"{TARGETS['bag_axle_msgs_per_s']:,} msg/s)")
    if 'compressions' in report['bag'].get('mcap', {}):
        rows.append('bag, mcap compressions ' + '; '.join(
            f"{compression} {each['tool_msgs_per_s']:,.0f} msg/s {each['bytes'] / 1e6:.1f} MB "
            f"({each['time_ratio']:.2f}x the time, {each['cpu_ratio']:.2f}x the CPU, "
            f"{each['size_ratio']:.2f}x smaller than none)"
            for compression, each in report['bag']['mcap']['compressions'].items()))
    if 'fleet' in report:
        rows += bench_fleet.table_rows(report['fleet'])
    return '\n'.join(rows)


def listed(subject, key, style):
    """Return a figure of a subject at each rate, comma-separated, e.g. '0, 0, 42'."""
    return ', '.join(format(figures[key], style) for figures in subject['rates'])


def outputs_markdown_rows(outputs):
    """Return the Performance table's rows of the node's cost by subscribed outputs, at 1 kHz."""
    cells = {(cell['subject'], cell['subscribed']): cell for cell in outputs['cells']}
    paired = {ratio['subscribed']: ratio for ratio in outputs['paired_ratios']}
    rows = []
    for subscribed in outputs['subscribed_sets']:
        node, relay = cells['node', subscribed], cells['relay', subscribed]
        count = node['outputs_subscribed']
        what = (f"node, `{outputs['executor']}`, {outputs['rate_hz']:.0f} Hz, {count} "
                f"output{'' if count == 1 else 's'} subscribed ({subscribed})")
        latency = ('' if node['p50_us'] is None else
                   f", p50 {node['p50_us']:.0f} µs, p99 {node['p99_us']:.0f} µs")
        relay_latency = '' if relay['p50_us'] is None else f", p50 {relay['p50_us']:.0f} µs"
        lost = '' if node['lost'] is None else f", lost {node['lost']}"
        rows.append(f"| {what}: CPU per input | {node['cpu_us_per_input']:.0f} µs{latency}"
                    f"{lost} | relay: {relay['cpu_us_per_input']:.0f} µs{relay_latency} | "
                    f"{node['cpu_us_per_input'] / relay['cpu_us_per_input']:.2f}× (paired "
                    f"{paired[subscribed]['cpu']:.2f}×) | ≤ 1.05× |")
    for subject in bench_node.NULL_SUBJECTS:
        if (subject, 'none') in cells:
            cpu = cells[subject, 'none']['cpu_us_per_input']
            rows.append(f'| a subscription doing nothing ({subject}): CPU per input | '
                        f'{cpu:.0f} µs | — | — | |')
    return rows


def markdown_table(report):
    """Return the Performance table (doc/performance.md) of a report: figure, floor, ratio."""
    rows = ['| what | figure | floor, same run | ratio | target |', '|---|---|---|---|---|']
    if 'core' not in report:  # --only axle
        return '\n'.join(rows + axle_markdown_rows(report['axle']))
    array, scalar, axle = (report['core'][part] for part in ('array', 'scalar', 'axle'))
    rows += [
            f"| core: `solve`, 10⁶ angles | {array['solve_ms']:.1f} ms | np.sin + np.cos: "
            f"{array['floor_ms']:.1f} ms | {array['ratio']:.2f}× | ≤ 4× |",
            f"| core: `solve`, 10⁶ angles, `out=` reused | {array['solve_reused_ms']:.1f} ms | "
            f"the same | {array['reused_ratio']:.2f}× | ≤ 4× |",
            f"| core: `solve`, one float | {scalar['us_per_call']:.2f} µs per call | — | — | "
            '≤ 10 µs |',
            f"| core: `solve_float`, one float | {scalar['solve_float_us']:.2f} µs per call | — "
            '| — | |',
            f"| core: `solve_axle`, 10⁶ steering-wheel angles | {axle['solve_axle_ms']:.1f} ms | "
            f"`solve`, 10⁶ angles: {array['solve_ms']:.1f} ms | {axle['ratio_to_wheel']:.2f}× | "
            '≤ 2.5× |',
            f"| core: `solve_axle`, one float | {axle['us_per_call']:.2f} µs per call | — | — | "
            '≤ 30 µs |']
    for executor, subjects in report['node']['executors'].items():
        node, relay = subjects['node'], subjects['relay']
        top, relay_top = node['rates'][-1], relay['rates'][-1]
        paired = subjects['paired_ratios'][-1]
        rate = f"{top['rate_hz']:.0f} Hz"
        rows += [
            f"| node, `{executor}`, {rate}: latency p50 | {top['p50_us']:.0f} µs | relay: "
            f"{relay_top['p50_us']:.0f} µs | {top['p50_us'] / relay_top['p50_us']:.2f}× "
            f"(paired {paired['p50']:.2f}×) | ≤ 1.05× |",
            f"| node, `{executor}`, {rate}: latency p99 | {top['p99_us']:.0f} µs | relay: "
            f"{relay_top['p99_us']:.0f} µs | {top['p99_us'] / relay_top['p99_us']:.2f}× | |",
            f"| node, `{executor}`, {rate}: CPU per input | {top['cpu_us_per_input']:.0f} µs | "
            f"relay: {relay_top['cpu_us_per_input']:.0f} µs | "
            f"{top['cpu_us_per_input'] / relay_top['cpu_us_per_input']:.2f}× "
            f"(paired {paired['cpu']:.2f}×) | ≤ 1.05× |",
            f"| node, `{executor}`: inputs lost at {listed(node, 'rate_hz', '.0f')} Hz | "
            f"{listed(node, 'lost', 'd')} of {listed(node, 'sent', ',')} | relay: "
            f"{listed(relay, 'lost', 'd')} | — | none up to 1 kHz |"]
        if 'highest_lossless_hz' in node:
            rows.append(f'| node, `{executor}`: highest lossless rate | {lossless(node)} | '
                        f'relay: {lossless(relay)} | — | |')
    rows += outputs_markdown_rows(report['outputs'])
    if 'axle' in report:
        rows += axle_markdown_rows(report['axle'])
    for storage, figures in report['bag'].items():
        rows.append(f'| `steer_tyre_bag`, 10⁶ Float64, {storage} | '
                    f"{figures['tool_msgs_per_s']:,.0f} msg/s | rosbags read + write: "
                    f"{figures['floor_msgs_per_s']:,.0f} msg/s | {figures['ratio']:.2f}× the "
                    'time | ≥ 100,000 msg/s, ≤ 1.5× |')
        if 'axle' in figures:
            axle = figures['axle']
            rows.append(f'| `steer_tyre_bag --axle`, 10⁶ Float64, {storage} | '
                        f"{axle['msgs_per_s']:,.0f} msg/s, {axle['cpu_msgs_per_s']:,.0f} per CPU "
                        f"s | the wheel's: {figures['tool_msgs_per_s']:,.0f} msg/s | "
                        f"{axle['wheel_ratio']:.2f}× the time, {axle['wheel_cpu_ratio']:.2f}× "
                        f"the CPU | ≥ {TARGETS['bag_axle_msgs_per_s']:,} msg/s |")
    compressions = report['bag'].get('mcap', {}).get('compressions', {})
    for compression, each in compressions.items():
        if compression != 'none':
            target = (f" ≥ {TARGETS['bag_zstd_size_ratio']:g}× smaller |"
                      if compression in ('zstd', 'file') else ' |')
            option = ('--compression-mode file' if compression == 'file'
                      else f'--compression {compression}')
            rows.append(
                f'| `steer_tyre_bag`, 10⁶ Float64, mcap, `{option}` | '
                f"{each['tool_msgs_per_s']:,.0f} msg/s, {each['bytes'] / 1e6:.1f} MB | "
                f"`--compression none`: {compressions['none']['tool_msgs_per_s']:,.0f} msg/s, "
                f"{compressions['none']['bytes'] / 1e6:.1f} MB | {each['time_ratio']:.2f}× the "
                f"time, {each['cpu_ratio']:.2f}× the CPU, {each['size_ratio']:.2f}× smaller |"
                f'{target}')
    if 'fleet' in report:
        rows += fleet_markdown_rows(report['fleet'])
    return '\n'.join(rows)


def fleet_markdown_rows(fleet):
    """Return the Performance table's rows of the fleet section of a report."""
    modes = fleet['modes']
    bags = f"{fleet['bags']} bags × {fleet['messages_per_bag']:,}"
    return [
        f'| `steer_tyre_bag --output-dir`, {bags} Float64, `--jobs 2` | '
        f"{modes['jobs2']['msgs_per_s']:,.0f} msg/s | `--jobs 1`: "
        f"{modes['jobs1']['msgs_per_s']:,.0f} msg/s | {fleet['jobs2_speedup']:.2f}× the "
        f"rate | ≥ {TARGETS['fleet_jobs2_speedup']}× |",
        f'| `steer_tyre_bag --scheduler`, {bags} Float64, LocalCluster of 2 | '
        f"{modes['dask']['msgs_per_s']:,.0f} msg/s | `--jobs 1`: "
        f"{modes['jobs1']['msgs_per_s']:,.0f} msg/s | {fleet['dask_speedup']:.2f}× the rate "
        f"| ≥ {TARGETS['fleet_dask_speedup']}× |",
        f"| `steer_tyre_bag --jobs 1`, {bags} Float64 | {modes['jobs1']['msgs_per_s']:,.0f} "
        f"msg/s | {fleet['bags']} single runs in sequence: "
        f"{modes['sequential']['msgs_per_s']:,.0f} msg/s | {fleet['sequential_speedup']:.2f}× "
        'the rate | |',
        f"| `steer_tyre_bag`: start-up per bag | {fleet['single_run_overhead_s'] * 1e3:.0f} ms "
        f"a single run, {fleet['fleet_bag_overhead_s'] * 1e3:.0f} ms in a fleet run | — | — | |",
    ]


def main():
    """Run the benchmark, write the report, print the table."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('--output', default='benchmark.json', help='JSON report to write')
    parser.add_argument('--quick', action='store_true',
                        help='a short run that checks the benchmark works; figures are noise')
    parser.add_argument('--only', choices=tuple(SECTIONS),
                        help='measure this section alone (with the machine and settings)')
    parser.add_argument('--markdown-from', metavar='REPORT',
                        help='print the documented table of an earlier report; measure nothing')
    arguments = parser.parse_args()
    if arguments.markdown_from:
        print(markdown_table(json.loads(Path(arguments.markdown_from).read_text())))
        return 0
    settings = QUICK if arguments.quick else FULL
    if arguments.only:
        settings = {arguments.only: settings[arguments.only]}
        report = {'machine': machine(), 'settings': settings, 'targets': TARGETS,
                  arguments.only: SECTIONS[arguments.only][0](**settings[arguments.only])}
        write_atomically(arguments.output, json.dumps(report, indent=2) + '\n')
        print(table(report))
        return 0
    report = {'machine': machine(), 'settings': settings, 'targets': TARGETS,
              'core': bench_core.measure(**settings['core']),
              'node': bench_node.measure(**settings['node']),
              'outputs': bench_node.measure_outputs(**settings['outputs']),
              'axle': bench_node.measure_axle(**settings['axle']),
              'urdf': bench_node.measure_urdf(**settings['urdf']),
              'joints': bench_node.measure_joints(**settings['joints']),
              'bag': bench_bag.measure(**settings['bag']),
              'fleet': bench_fleet.measure(**settings['fleet'])}
    if 'soak' in settings:
        report['soak'] = soak.soak(**settings['soak'])
    write_atomically(arguments.output, json.dumps(report, indent=2) + '\n')
    print(table(report))
    return 0


if __name__ == '__main__':
    sys.exit(main())
