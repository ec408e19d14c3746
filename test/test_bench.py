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

"""The benchmark runs end to end and reports every figure; no figure is judged here."""

import json
import math
import os
from pathlib import Path
import signal
import subprocess
import sys
import time

BENCH = Path(__file__).resolve().parents[1] / 'bench'
sys.path.insert(0, str(BENCH))

import bench_fleet  # noqa: E402
import bench_node  # noqa: E402
from geometry_msgs.msg import PoseStamped  # noqa: E402
import output_receiver  # noqa: E402
import pytest  # noqa: E402
import rclpy  # noqa: E402
from rclpy.duration import Duration  # noqa: E402
from rclpy.qos import QoSProfile  # noqa: E402
from rclpy.qos import ReliabilityPolicy  # noqa: E402
import run  # noqa: E402
from std_msgs.msg import Float64  # noqa: E402
from steer_tyre_kinematics.bag.storage import COMPRESSIONS  # noqa: E402
from steer_tyre_kinematics.interface import AXLE_OUTPUTS  # noqa: E402
from steer_tyre_kinematics.interface import OUTPUTS  # noqa: E402
from steer_tyre_kinematics.parameters import EXECUTOR_CHOICES  # noqa: E402
import stops  # noqa: E402


@pytest.fixture(scope='module')
def quick_run(tmp_path_factory):
    """Return the report, the printed table and the output directory of bench/run.py --quick."""
    directory = tmp_path_factory.mktemp('bench')
    completed = subprocess.run(
        [sys.executable, str(BENCH / 'run.py'), '--quick', '--output',
         str(directory / 'report.json')], capture_output=True, text=True, timeout=600)
    assert completed.returncode == 0, completed.stderr
    return json.loads((directory / 'report.json').read_text()), completed.stdout, directory


def test_report_has_every_section_and_the_machine(quick_run):
    report, _, directory = quick_run
    assert set(report) >= {'machine', 'settings', 'targets', 'core', 'node', 'outputs', 'axle',
                           'urdf', 'joints', 'bag', 'fleet'}
    assert report['machine']['cores'] >= 1 and report['machine']['ros-jazzy-rclpy']
    assert [path.name for path in directory.iterdir()] == ['report.json']


def test_core_figures_are_against_the_floor(quick_run):
    report, _, _ = quick_run
    array = report['core']['array']
    assert array['angles'] == run.QUICK['core']['angles']
    assert array['ratio'] == pytest.approx(array['solve_ms'] / array['floor_ms'])
    assert report['core']['scalar']['us_per_call'] > 0


def test_node_trials_count_every_input_on_every_executor(quick_run):
    report, _, _ = quick_run
    settings = run.QUICK['node']
    assert set(report['node']['executors']) == set(EXECUTOR_CHOICES)
    for subjects in report['node']['executors'].values():
        assert [paired['rate_hz'] for paired in subjects['paired_ratios']] == list(
            settings['rates'])
        for subject in bench_node.SUBJECTS:
            rates = subjects[subject]['rates']
            assert [rate['rate_hz'] for rate in rates] == list(settings['rates'])
            for rate in rates:
                assert rate['sent'] == round(rate['rate_hz'] * settings['duration'])
                assert 0 <= rate['lost'] <= rate['sent'] and rate['sender_acked'] in (True, False)
                if rate['lost'] < rate['sent']:
                    # Latencies come from decoded send stamps: positive, not an epoch off.
                    assert 0 < rate['p50_us'] <= rate['p99_us'] < 60e6
                assert rate['cpu_us_per_input'] > 0
                if rate['lost'] == 0:
                    # Stamps one period apart, give or take the sender's jitter.
                    assert rate['longest_gap_ms'] >= 1e3 / rate['rate_hz'] * 0.5
    assert report['node']['callback_us']['node'] > 0
    assert report['node']['callback_us']['relay'] > 0
    assert all(value > 0 for value in report['node']['startup'].values())


def test_outputs_cover_every_subject_and_subscribed_set(quick_run):
    report, _, _ = quick_run
    outputs, settings = report['outputs'], run.QUICK['outputs']
    assert outputs['subscribed_sets'] == list(bench_node.OUTPUT_SETS)
    cells = {(cell['subject'], cell['subscribed']): cell for cell in outputs['cells']}
    assert set(cells) == {(subject, subscribed) for subject in bench_node.SUBJECTS
                          for subscribed in bench_node.OUTPUT_SETS} | {
        (subject, 'none') for subject in bench_node.NULL_SUBJECTS}
    subscribed_counts = {'all': len(OUTPUTS), 'camber': 1, 'none': 0}
    for (subject, subscribed), cell in cells.items():
        assert cell['rate_hz'] == settings['rate'] and cell['repetitions'] == settings['repeats']
        assert cell['sent'] == round(settings['rate'] * settings['duration'])
        assert 0 < cell['cpu_main_thread_us_per_input'] <= cell['cpu_us_per_input']
        if subscribed == 'none':
            # Nothing to time or count: only the sender's acknowledgement and the CPU.
            assert cell['lost'] is None and cell['p50_us'] is None
        else:
            assert 0 <= cell['lost'] <= cell['sent']
            if cell['lost'] == 0:
                # camber has no header: timed by order, which needs every output.
                assert 0 < cell['p50_us'] <= cell['p99_us'] < 60e6
        assert cell['outputs_subscribed'] == subscribed_counts[subscribed]
    assert [ratios['subscribed'] for ratios in outputs['paired_ratios']] == list(
        bench_node.OUTPUT_SETS)


def test_axle_cells_are_beside_the_wheel_node_with_their_ratios(quick_run):
    report, _, _ = quick_run
    axle, settings = report['axle'], run.QUICK['axle']
    assert list(axle['cells']) == [name for name, *_ in bench_node.AXLE_CELLS]
    axle_outputs = len(output_receiver.TABLES['axle'])
    subscribed_counts = {'wheel_all': len(OUTPUTS), 'axle_all': axle_outputs, 'axle_torque': 1,
                         'axle_all_python': axle_outputs}
    receivers = {name: receiver for name, *_, receiver, _ in bench_node.AXLE_CELLS}
    middlewares = {name: middleware for name, *_, middleware in bench_node.AXLE_CELLS}
    assert set(receivers.values()) == {'native', 'python'}
    assert set(middlewares.values()) == {'default', 'profile'}
    for name, cell in axle['cells'].items():
        # outputs_subscribed counts the topics of the receiver's record, native or not.
        assert cell['receiver'] == receivers[name]
        assert cell['middleware'] == middlewares[name]
        assert name.endswith('_profile') == (cell['middleware'] == 'profile')
        name = name.removesuffix('_profile')
        assert cell['rate_hz'] == settings['rate'] and cell['repetitions'] == settings['repeats']
        assert cell['sent'] == round(settings['rate'] * settings['duration'])
        assert cell['outputs_subscribed'] == subscribed_counts[name]
        assert 0 <= cell['lost'] <= cell['sent'] and cell['cpu_us_per_input'] > 0
        assert cell['receiver_cpu_us_per_input'] > 0 and cell['sender_cpu_us_per_input'] > 0
        # The longest pause between two sends is at least their mean interval.
        assert cell['longest_send_gap_ms'] >= 0.9 * 1e3 / settings['rate']
        # The three processes cannot have used more than the machine.
        assert 0 < run.trial_cores(cell) <= os.cpu_count()
    # One repetition: the ratios are those of its cells, each over the wheel node's on the
    # same middleware settings.
    cpu = {name: cell['cpu_us_per_input'] for name, cell in axle['cells'].items()}
    assert axle['cpu_ratio_to_wheel_all'] == pytest.approx({
        'all': cpu['axle_all'] / cpu['wheel_all'],
        'torque': cpu['axle_torque'] / cpu['wheel_all'],
        'all_profile': cpu['axle_all_profile'] / cpu['wheel_all_profile'],
        'torque_profile': cpu['axle_torque_profile'] / cpu['wheel_all_profile']})
    assert axle['cpu_ratios_per_repetition'] == {
        name: [ratio] for name, ratio in axle['cpu_ratio_to_wheel_all'].items()}
    rows = run.axle_markdown_rows(axle)
    assert len(rows) == len(axle['cells']) + 4
    assert not any('median of' in row or ', the medians' in row for row in rows)
    assert sum(run.PROFILE_WORDS in row for row in rows) == 3 + 2
    assert sum('p99 ≤ 5 ms, none lost' in row for row in rows) == 2
    assert sum('(the sender paused ' in row for row in rows) == len(axle['cells'])


def test_joints_cells_differ_by_publish_joint_states_alone(quick_run):
    report, printed, _ = quick_run
    joints, settings = report['joints'], run.QUICK['joints']
    assert list(joints['inputs']) == list(bench_node.STEERING_INPUTS)
    for figures in joints['inputs'].values():
        assert list(figures['cells']) == list(bench_node.JOINTS_CELLS)
        for name, cell in figures['cells'].items():
            assert cell['repetitions'] == settings['repeats']
            assert cell['lost'] == 0 and cell['cpu_us_per_input'] > 0.0
            # Every input timed, on steering_angle by the order of its outputs.
            assert cell['p50_us'] is not None
            assert figures['callback_us'][name] > 0.0
        ratio = figures['cells']['with']['cpu_us_per_input'] / figures['cells']['without'][
            'cpu_us_per_input']
        assert figures['cpu_ratio_with_to_without'] == ratio
    rows = run.joints_rows(joints)
    assert len(rows) == 2 * len(bench_node.STEERING_INPUTS)
    assert all(row in printed for row in rows)
    assert all(sum(f'input on {name}, ' in row for row in rows) == 2
               for name in bench_node.STEERING_INPUTS)
    parameters = bench_node.joints_cell_parameters()
    assert parameters['with'] == dict(parameters['without'], publish_joint_states=True)
    # The input joint (the sender's) is not the one the node publishes.
    assert parameters['with']['urdf_steering_joint'] != bench_node.JOINT


def test_urdf_cells_are_the_same_geometry_from_a_urdf_and_from_parameters(quick_run):
    report, printed, _ = quick_run
    urdf, settings = report['urdf'], run.QUICK['urdf']
    assert list(urdf['cells']) == list(bench_node.URDF_CELLS)
    for name, cell in urdf['cells'].items():
        assert cell['repetitions'] == settings['repeats']
        assert cell['lost'] == 0 and cell['cpu_us_per_input'] > 0.0
        assert urdf['callback_us'][name] > 0.0
    ratio = urdf['cells']['urdf']['cpu_us_per_input'] / urdf['cells']['parameters'][
        'cpu_us_per_input']
    assert urdf['cpu_ratios_per_repetition'] == [ratio]
    assert urdf['cpu_ratio_urdf_to_parameters'] == ratio
    assert all(row in printed for row in run.urdf_rows(urdf))
    # Both cells' parameters give one geometry: the URDF's, derived by urdf.py.
    parameters = bench_node.urdf_cell_parameters()
    assert parameters['urdf']['robot_description'] == bench_node.BENCH_URDF
    assert parameters['parameters']['frame_id'] == 'base_link'


def test_axle_tables_give_each_repetitions_ratio_beside_their_median(quick_run):
    report, _, _ = quick_run
    axle = json.loads(json.dumps(report['axle']))
    axle['cpu_ratios_per_repetition'] = dict.fromkeys(axle['cpu_ratios_per_repetition'],
                                                      [2.0, 1.5, 1.7])
    axle['cpu_ratio_to_wheel_all'] = dict.fromkeys(axle['cpu_ratio_to_wheel_all'], 1.7)
    for cell in axle['cells'].values():
        cell['repetitions'] = 3
    rows = run.axle_markdown_rows(axle)
    assert sum('| 1.70× (median of 2.00×, 1.50×, 1.70×) |' in row for row in rows) == 4
    assert sum(f"for {axle['duration_s']:g} s × 3, the medians:" in row for row in rows) == len(
        axle['cells'])
    printed = run.axle_rows(axle)
    assert sum('1.70x (median of 2.00x, 1.50x, 1.70x) (target <= ' in row
               for row in printed) == 4


def test_subjects_run_on_fast_dds_defaults_or_the_package_profile(monkeypatch):
    monkeypatch.setenv(bench_node.PROFILES_FILE_VARIABLE, '/elsewhere/profile.xml')
    assert bench_node.PROFILES_FILE_VARIABLE not in bench_node.middleware_environment('default')
    profile = bench_node.middleware_environment('profile')[bench_node.PROFILES_FILE_VARIABLE]
    assert Path(profile) == BENCH.parent / 'config' / 'fastdds.xml' and Path(profile).is_file()


@pytest.mark.parametrize('receiver', ['python', 'native'])
def test_receivers_record_every_published_stamp_and_count(tmp_path, receiver):
    # Both receivers, on the same publications: the header stamps of a stamped output in order,
    # and the count and ordered arrival times of a Float64 one.
    namespace, record_path = f'/receiver_{receiver}', tmp_path / 'record.json'
    context = rclpy.Context()
    rclpy.init(context=context)
    node = rclpy.create_node('publisher', namespace=namespace, context=context)
    qos = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)
    poses = node.create_publisher(PoseStamped, 'wheel_pose', qos)
    cambers = node.create_publisher(Float64, 'camber', qos)
    process = bench_node.start_python('output_receiver.py', namespace, record_path,
                                      'wheel_pose,camber', 'wheel', receiver)
    try:
        assert bench_node.read_line(process, 30.0) == 'ready'
        while poses.get_subscription_count() == 0 or cambers.get_subscription_count() == 0:
            time.sleep(0.01)
        stamps = [(index + 1, 1000 * index + 7) for index in range(50)]
        for sec, nanosec in stamps:
            pose = PoseStamped()
            pose.header.stamp.sec, pose.header.stamp.nanosec = sec, nanosec
            poses.publish(pose)
            cambers.publish(Float64(data=float(sec)))
            time.sleep(0.002)
        for publisher in (poses, cambers):
            assert publisher.wait_for_all_acked(Duration(seconds=10.0))
    finally:
        process.send_signal(signal.SIGINT)
        process.wait(timeout=20)
        node.destroy_node()
        rclpy.try_shutdown(context=context)
    assert process.returncode == 0
    record = json.loads(record_path.read_text())
    assert [stamp for stamp, _ in record['arrivals']['wheel_pose']] == [
        sec * 1_000_000_000 + nanosec for sec, nanosec in stamps]
    assert record['counts'] == {'camber': len(stamps)}
    arrivals = record['ordered_arrivals']['camber']
    assert len(arrivals) == len(stamps) and arrivals == sorted(arrivals)


def test_bag_figures_are_against_the_floor(quick_run):
    report, _, _ = quick_run
    for figures in report['bag'].values():
        assert figures['messages'] == run.QUICK['bag']['messages']
        assert figures['ratio'] == pytest.approx(figures['tool_s'] / figures['floor_s'])
    mcap = report['bag']['mcap']
    compressions = mcap['compressions']
    assert list(compressions) == [*COMPRESSIONS, 'file']
    assert compressions[mcap['compression']]['tool_s'] == mcap['tool_s']
    for each in compressions.values():
        assert each['time_ratio'] == pytest.approx(each['tool_s'] / compressions['none']['tool_s'])
        assert each['cpu_ratio'] == pytest.approx(
            each['tool_cpu_s'] / compressions['none']['tool_cpu_s'])
        assert 0 < each['tool_cpu_s']
        assert each['size_ratio'] == pytest.approx(compressions['none']['bytes'] / each['bytes'])
    # Even the quick run's bag is large enough for compression to shrink it.
    assert compressions['zstd']['bytes'] < compressions['none']['bytes']
    assert compressions['file']['bytes'] < compressions['zstd']['bytes']


def test_markdown_table_has_compression_rows_only_with_compression_figures(quick_run):
    report, _, _ = quick_run
    mcap = {key: value for key, value in report['bag']['mcap'].items() if key != 'compressions'}
    without = {**report, 'bag': {**report['bag'], 'mcap': mcap}}
    rows = set(run.markdown_table(report).splitlines())
    added = rows - set(run.markdown_table(without).splitlines())
    assert len(added) == len(COMPRESSIONS)    # all but none's, and the file mode's
    assert all('--compression' in row for row in added)


def test_axle_bag_figures_are_beside_the_wheels(quick_run):
    report, _, _ = quick_run
    # A Float64 steering-wheel input: every published axle output but steering_wheel_angle.
    outputs = [output for output in AXLE_OUTPUTS if output.published]
    for figures in report['bag'].values():
        axle = figures['axle']
        assert axle['outputs_per_input'] == len(outputs) - 1
        assert len(axle['runs_s']) == run.QUICK['bag']['repeats']
        assert axle['msgs_per_s'] == pytest.approx(figures['messages'] / axle['s'])
        assert axle['wheel_ratio'] == pytest.approx(axle['s'] / figures['tool_s'])
        assert axle['wheel_cpu_ratio'] == pytest.approx(axle['cpu_s'] / figures['tool_cpu_s'])
        assert 0 < axle['cpu_s'] and axle['bytes'] > figures['tool_bytes']


def test_fleet_figures_count_every_mode(quick_run):
    report, _, _ = quick_run
    fleet, settings = report['fleet'], run.QUICK['fleet']
    assert (fleet['bags'], fleet['messages_per_bag']) == (settings['bags'], settings['messages'])
    assert fleet['messages'] == settings['bags'] * settings['messages']
    assert set(fleet['modes']) == set(bench_fleet.MODES)
    for figures in fleet['modes'].values():
        assert len(figures['runs_s']) == settings['repeats']
        assert figures['msgs_per_s'] == pytest.approx(fleet['messages'] / figures['s'])
    modes = fleet['modes']
    assert fleet['jobs2_speedup'] == pytest.approx(modes['jobs1']['s'] / modes['jobs2']['s'])
    assert fleet['dask_speedup'] == pytest.approx(modes['jobs1']['s'] / modes['dask']['s'])
    assert fleet['single_run_overhead_s'] == pytest.approx(
        (modes['sequential']['s'] - modes['one_bag']['s']) / settings['bags'])
    assert fleet['input_bytes'] > 0 and fleet['output_bytes'] > fleet['input_bytes']
    assert fleet['cluster_startup_s'] > 0 and fleet['bulk']['mb_per_s'] > 0
    assert 0 < fleet['machine_parallel_speedup'] <= fleet['machine_parallel_speedup_best']


def test_markdown_table_has_fleet_rows_only_with_a_fleet_section(quick_run):
    report, _, _ = quick_run
    without = {key: value for key, value in report.items() if key != 'fleet'}
    rows = run.markdown_table(report).splitlines()
    assert rows[:len(run.markdown_table(without).splitlines())] == (
        run.markdown_table(without).splitlines())
    assert len(rows) - len(run.markdown_table(without).splitlines()) == len(
        run.fleet_markdown_rows(report['fleet']))


def test_table_has_a_row_per_figure(quick_run):
    report, table, _ = quick_run
    assert table.strip() == run.table(report)
    assert len(table.strip().splitlines()) == (
        5 + len(EXECUTOR_CHOICES) + len(report['outputs']['cells']) + len(report['bag']) + 1
        + len(run.axle_rows(report['axle'])) + len(run.urdf_rows(report['urdf']))
        + len(run.joints_rows(report['joints'])) + len(bench_fleet.table_rows(report['fleet'])))


RATE_2 = round(1000 * bench_node.SEARCH_FACTOR)
RATE_3 = round(RATE_2 * bench_node.SEARCH_FACTOR)


@pytest.mark.parametrize('trials, expected', [
    ({1000: (0, 1000), RATE_2: (0, RATE_2), RATE_3: (3, RATE_3)}, (RATE_2, False)),
    ({1000: (0, 1000), RATE_2: (0, 0.9 * RATE_2)}, (1000, True)),
    ({1000: (5, 1000)}, (None, False)),
])
def test_highest_lossless_rate_stops_at_loss_or_at_the_sender(monkeypatch, trials, expected):
    def fake_trial(subject, rate, duration):
        lost, sent_hz = trials[rate]
        return {'lost': lost, 'sent_hz': sent_hz}
    monkeypatch.setattr(bench_node, 'run_trial', fake_trial)
    assert bench_node.highest_lossless_rate(None, 1000, 1.0) == expected


def test_summary_takes_medians_and_sums_losses():
    trials = [{'rate_hz': 100, 'sent': 10, 'lost': lost, 'sent_hz': 100.0, 'p50_us': p50,
               'p99_us': p50 * 2, 'cpu_us_per_input': 1.0, 'longest_gap_ms': p50 / 100,
               'sender_acked': lost != 2}
              for lost, p50 in
              ((0, 300.0), (2, 100.0), (1, 200.0))]
    summary = bench_node.summarise(trials)
    assert summary['lost'] == 3 and summary['sent'] == 30 and summary['repetitions'] == 3
    assert summary['p50_us'] == 200.0 and summary['p99_us'] == 400.0
    assert math.isclose(summary['cpu_us_per_input'], 1.0)
    assert summary['longest_gap_ms'] == 3.0 and summary['sender_acked'] is False


def test_paired_ratios_are_medians_of_adjacent_trials():
    def trial(p50, cpu):
        return {'p50_us': p50, 'cpu_us_per_input': cpu}
    node = [trial(110.0, 220.0), trial(300.0, 100.0), trial(90.0, 100.0)]
    relay = [trial(100.0, 200.0), trial(100.0, 100.0), trial(100.0, 50.0)]
    assert bench_node.paired_ratios(node, relay) == {'p50': 1.1, 'cpu': 1.1}


def test_soak_reports_every_minute(tmp_path):
    output = tmp_path / 'soak.json'
    completed = subprocess.run(
        [sys.executable, str(BENCH / 'soak.py'), '--rate', '400', '--duration', '4',
         '--output', str(output)], capture_output=True, text=True, timeout=300)
    assert completed.returncode == 0, completed.stderr
    report = json.loads(output.read_text())
    assert report['sent'] == 1600
    (minute,) = report['minutes']
    assert minute['sent_at_rate'] == 1600
    assert report['lost'] == report['sent'] - minute['delivered'] >= 0
    assert minute['p50_us'] <= minute['p99_us'] and minute['rss_mb'] > 0
    assert completed.stdout.splitlines()[0].startswith('soak: 400 Hz for 4 s: 1600 sent')


def test_quick_run_has_a_short_soak(quick_run):
    report, _, _ = quick_run
    settings = run.QUICK['soak']
    assert report['soak']['sent'] == round(settings['rate'] * settings['duration'])
    assert len(report['soak']['minutes']) == 1


def test_stops_report_every_stop_on_every_executor(tmp_path):
    output = tmp_path / 'stops.json'
    completed = subprocess.run(
        [sys.executable, str(BENCH / 'stops.py'), '--stops', '2', '--flood-s', '1', '--output',
         str(output)], capture_output=True, text=True, timeout=300)
    assert completed.returncode == 0, completed.stderr
    report = json.loads(output.read_text())
    assert list(report['executors']) == list(EXECUTOR_CHOICES)
    for figures in report['executors'].values():
        assert [stop['signal'] for stop in figures['stops']] == ['SIGINT', 'SIGTERM']
        assert all(0.0 <= stop['delay_s'] <= 1.0 + stops.IDLE_S for stop in figures['stops'])
        assert figures['summary'] == stops.summary(figures['stops'], 1.0)
        assert figures['summary']['exit_0'] == 2, figures['stops']
    assert stops.markdown(report) in completed.stdout


def test_stop_summary_counts_each_outcome():
    runs = [{'signal': 'SIGINT', 'delay_s': delay, 'code': code, 'seconds': seconds,
             'traceback': traceback}
            for delay, code, seconds, traceback in
            ((0.5, 0, 0.3, False), (5.0, None, None, False), (1.0, 1, 0.1, True),
             (2.0, 0, 0.5, False))]
    assert stops.summary(runs, 4.0) == {
        'stops': 4, 'exit_0': 2, 'hangs': 1, 'other_exits': 1, 'tracebacks': 1, 'in_flood': 3,
        'median_s': 0.3, 'max_s': 0.5}
