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
steer_tyre_bag over many bags: --output-dir, --jobs, --scheduler; bag.convert_bag and friends.

The fleet holds good bags (mcap and sqlite3, of several sizes), a corrupt one, one without the
steering topic and one that does not exist; outputs are checked as test_bag checks a single
run's, and against each other byte for byte across runners.
"""

import gc
import os
from pathlib import Path
import pickle
import re
import signal
import struct
import subprocess
import sys
import threading
import time

import numpy as np
import pytest
from ros_harness import find_executable
from steer_tyre_kinematics import bag
from steer_tyre_kinematics.bag import cdr
from steer_tyre_kinematics.bag import fleet
from steer_tyre_kinematics.interface import OUTPUTS
from test_bag import assert_outputs
from test_bag import FLOAT64
from test_bag import float64_bag
from test_bag import read_bag
from test_bag import read_terminal
from test_bag import run_main
from test_bag import stamp_of
from test_bag import START_NS
from test_bag import write_bag

ROOT = Path(__file__).resolve().parents[1]
# name: (count of angles, storage); each a linear sweep of its own.
GOOD = {'drive_a': (1500, 'mcap'), 'drive_b': (40, 'sqlite3'), 'drive_c': (700, 'mcap')}
CORRUPT_MESSAGES = 500  # its metadata.yaml intact, its mcap file garbage
FAILING = {
    'corrupt': 'cannot read input bag',
    'other_topic': 'has no topic /steering_angle (its topics: /other)',
    'absent': 'does not exist',
}


def angles_of(name):
    count, _ = GOOD[name]
    return np.linspace(-0.6, 0.6, count) + 0.01 * len(name)


@pytest.fixture(scope='module')
def fleet_inputs(tmp_path_factory):
    """Return ({good name: (path, bag times)}, [paths of every input, failing ones among them])."""
    directory = tmp_path_factory.mktemp('inputs')
    good = {}
    for name, (_, storage) in GOOD.items():
        good[name] = (directory / name, float64_bag(directory / name, angles_of(name), storage))
    float64_bag(directory / 'corrupt', np.zeros(CORRUPT_MESSAGES))
    (mcap,) = (directory / 'corrupt').glob('*.mcap')
    mcap.write_bytes(b'not a bag ' * 100)
    float64_bag(directory / 'other_topic', [0.1, 0.2], topic='/other')
    order = ['drive_a', 'corrupt', 'drive_b', 'other_topic', 'absent', 'drive_c']
    return good, [directory / name for name in order]


def assert_good_outputs(output_dir, good):
    for name, (_, times) in good.items():
        assert_outputs(output_dir / name, angles_of(name), times, [stamp_of(t) for t in times])


def table_rows(out):
    """Return {bag: cells} of the printed table, and the total line's cells under 'total'."""
    lines = out.strip().splitlines()
    assert lines[0].split() == list(fleet.COLUMNS)
    return {line.split()[0]: line.split() for line in lines[1:]}


def file_identities(output_dir):
    """Return {path: (inode, mtime ns)} of every file under output_dir."""
    return {path: (path.stat().st_ino, path.stat().st_mtime_ns)
            for path in sorted(output_dir.rglob('*'))}


def file_contents(output_dir):
    return {path.relative_to(output_dir): path.read_bytes()
            for path in sorted(output_dir.rglob('*')) if path.is_file()}


# --- Local runs -------------------------------------------------------------------------------

def test_good_bags_are_written_and_the_table_lists_the_failures(tmp_path, capsys,
                                                                fleet_inputs):
    good, inputs = fleet_inputs
    status, out, err = run_main([*inputs, '--output-dir', tmp_path / 'out', '--jobs', '2'],
                                capsys)

    assert status == 1
    assert err == f'steer_tyre_bag: error: {len(FAILING)} of {len(inputs)} bags failed (see the ' \
                  'table)\n'
    assert_good_outputs(tmp_path / 'out', good)
    assert sorted(os.listdir(tmp_path / 'out')) == sorted(GOOD)  # no scratch, no failed output
    rows = table_rows(out)
    assert list(rows) == [path.name for path in inputs] + ['total']
    for name, (count, _) in GOOD.items():
        assert rows[name][1:5] == ['written', f'{count:,}', f'{len(OUTPUTS) * count:,}', '0']
    lines = {line.split()[0]: line for line in out.splitlines()}
    for name, expected in FAILING.items():
        assert rows[name][1:5] == ['failed', '-', '-', '-']
        assert expected in lines[name]
    read = sum(count for count, _ in GOOD.values())
    assert rows['total'][1:4] == [f'{read:,}', f'{len(OUTPUTS) * read:,}', '0']
    assert f'{len(inputs)} bags: 3 written, 3 failed;' in lines['total']


def test_rerun_keeps_complete_outputs_and_force_rewrites_them(tmp_path, capsys, fleet_inputs):
    good, inputs = fleet_inputs
    argv = [*inputs, '--output-dir', tmp_path / 'out', '--jobs', '1']
    assert run_main(argv, capsys)[0] == 1
    written = file_identities(tmp_path / 'out')

    status, out, _ = run_main(argv, capsys)
    assert status == 1
    assert file_identities(tmp_path / 'out') == written
    rows = table_rows(out)
    assert [rows[name][1] for name in GOOD] == ['complete'] * len(GOOD)
    assert [rows[name][1] for name in FAILING] == ['failed'] * len(FAILING)
    assert f'{len(inputs)} bags: 3 complete, 3 failed;' in out

    status, out, _ = run_main(argv + ['--force'], capsys)
    assert status == 1
    rewritten = file_identities(tmp_path / 'out')
    assert rewritten.keys() == written.keys()
    assert all(rewritten[path][0] != written[path][0] for path in written)
    assert [table_rows(out)[name][1] for name in GOOD] == ['written'] * len(GOOD)
    assert_good_outputs(tmp_path / 'out', good)


def test_an_output_that_is_not_a_complete_bag_is_replaced_only_with_force(tmp_path, capsys,
                                                                          fleet_inputs):
    good, _ = fleet_inputs
    path, times = good['drive_b']
    (tmp_path / 'out' / 'drive_b').mkdir(parents=True)
    (tmp_path / 'out' / 'drive_b' / 'precious').write_text('not a bag')

    status, out, _ = run_main([path, '--output-dir', tmp_path / 'out'], capsys)
    assert status == 1
    assert 'exists and is not a complete bag; pass --force to replace it' in out
    assert os.listdir(tmp_path / 'out' / 'drive_b') == ['precious']

    status, out, _ = run_main([path, '--output-dir', tmp_path / 'out', '--force'], capsys)
    assert status == 0
    assert_outputs(tmp_path / 'out' / 'drive_b', angles_of('drive_b'), times,
                   [stamp_of(t) for t in times])


def test_jobs_1_and_jobs_2_write_the_same_bytes(tmp_path, capsys, fleet_inputs):
    _, inputs = fleet_inputs
    for jobs in ('1', '2'):
        assert run_main([*inputs, '--output-dir', tmp_path / jobs, '--jobs', jobs,
                         '--storage', 'sqlite3'], capsys)[0] == 1
    one, two = file_contents(tmp_path / '1'), file_contents(tmp_path / '2')
    assert len(one) == 2 * len(GOOD)  # metadata.yaml and a .db3 each
    assert one == two


def test_output_dir_is_created(tmp_path, capsys, fleet_inputs):
    good, _ = fleet_inputs
    status, _, err = run_main([good['drive_b'][0], '--output-dir', tmp_path / 'new' / 'out'],
                              capsys)
    assert (status, err) == (0, '')
    assert os.listdir(tmp_path / 'new' / 'out') == ['drive_b']


def up_front_error_cases():
    """Yield (case id, builder(tmp_path, inputs) -> argv, text of the one-line error)."""
    yield 'duplicate names', lambda tmp_path, inputs: [
        inputs[0], tmp_path / 'elsewhere' / inputs[0].name, '--output-dir', tmp_path / 'out'], (
        'have the same name drive_a: their outputs would both be')
    yield 'output is an input', lambda tmp_path, inputs: [
        inputs[0], '--output-dir', inputs[0].parent], 'is the input bag'

    def output_dir_is_a_file(tmp_path, inputs):
        (tmp_path / 'file').write_text('')
        return [inputs[0], '--output-dir', tmp_path / 'file']
    yield 'output dir is a file', output_dir_is_a_file, 'exists and is not a directory'


UP_FRONT_ERROR_CASES = list(up_front_error_cases())


@pytest.mark.parametrize('build, expected', [case[1:] for case in UP_FRONT_ERROR_CASES],
                         ids=[case[0] for case in UP_FRONT_ERROR_CASES])
def test_up_front_errors_are_one_line_and_convert_nothing(tmp_path, capsys, fleet_inputs,
                                                          build, expected):
    _, inputs = fleet_inputs
    (tmp_path / 'elsewhere' / inputs[0].name).mkdir(parents=True)
    argv = build(tmp_path, inputs)
    before = sorted(tmp_path.rglob('*')), sorted(os.listdir(inputs[0].parent))
    status, out, err = run_main(argv, capsys)
    assert (status, out) == (1, '')
    assert err.startswith('steer_tyre_bag: error: ') and err.count('\n') == 1
    assert expected in err
    assert (sorted(tmp_path.rglob('*')), sorted(os.listdir(inputs[0].parent))) == before


@pytest.mark.parametrize('argv, expected', [
    (['a', 'b', '--jobs', '2'], '--jobs and --scheduler need --output-dir DIR'),
    (['a', 'b', 'c'], 'expected INPUT_BAG OUTPUT_BAG, or input bags and --output-dir DIR'),
    (['a', '--output-dir', 'd', '--jobs', '0'], "expected a whole number >= 1, not '0'"),
    (['a', '--output-dir', 'd', '--jobs', '2', '--scheduler', 'x'], 'not allowed with'),
], ids=['jobs without output dir', 'three bags', 'zero jobs', 'jobs and scheduler'])
def test_usage_errors(tmp_path, capsys, argv, expected):
    with pytest.raises(SystemExit) as exit_info:
        run_main([tmp_path / argument if argument in {'a', 'b', 'c', 'd'} else argument
                  for argument in argv],
                 capsys)
    assert exit_info.value.code == 2
    err = capsys.readouterr().err
    assert err.startswith('steer_tyre_bag: error: ') and err.count('\n') == 1
    assert expected in err
    assert os.listdir(tmp_path) == []


# --- Processes: progress, interrupts, a dying worker ------------------------------------------

def test_one_progress_bar_over_all_bags_on_a_tty(tmp_path, fleet_inputs):
    good, inputs = fleet_inputs
    controller, terminal = os.openpty()
    process = subprocess.Popen([find_executable('steer_tyre_bag'), *inputs, '--output-dir',
                                tmp_path / 'out', '--jobs', '2'],
                               stdout=subprocess.DEVNULL, stderr=terminal)
    os.close(terminal)
    shown = read_terminal(controller)
    assert process.wait(timeout=60) == 1
    # As their metadata count them: the corrupt bag's, intact, counts its messages.
    total = sum(count for count, _ in GOOD.values()) + CORRUPT_MESSAGES
    bars = re.findall(r'(\d+)/(\d+) bags: +(\d+)%\|[^|\r\n]*\| (\d+)/(\d+) \[', shown.decode())
    assert bars[0] == ('0', str(len(inputs)), '0', '0', str(total))
    assert bars[-1] == (str(len(inputs)), str(len(inputs)), '100', str(total), str(total))
    assert b'steer_tyre_bag: error: 3 of 6 bags failed' in shown


@pytest.fixture(scope='module')
def large_bags(tmp_path_factory):
    """Return two Float64 bags that take a second or so each to convert."""
    directory = tmp_path_factory.mktemp('large')
    data = struct.pack('<4sd', cdr.CDR_LE_HEADER, 0.25)
    write_bag(directory / 'large_1', '/steering_angle', FLOAT64,
              ((START_NS + 1000 * index, data) for index in range(250_000)))
    (directory / 'large_2').mkdir()
    for path in (directory / 'large_1').iterdir():
        os.link(path, directory / 'large_2' / path.name)
    return [directory / 'large_1', directory / 'large_2']


def start_fleet(inputs, output_dir, *arguments):
    """Start the console script over inputs in a session of its own; wait until it writes."""
    process = subprocess.Popen([find_executable('steer_tyre_bag'), *inputs, '--output-dir',
                                output_dir, *arguments], stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE, text=True, start_new_session=True)
    deadline = time.monotonic() + 30
    while (not list(output_dir.glob('.large_1.*/large_1')) and process.poll() is None
           and time.monotonic() < deadline):
        time.sleep(0.01)
    assert list(output_dir.glob('.large_1.*/large_1')), 'no worker started writing large_1'
    return process


@pytest.mark.parametrize('how', ['SIGINT to the terminal group', 'SIGTERM'])
def test_interrupted_fleet_stops_and_leaves_no_partial_output(tmp_path, large_bags, how):
    process = start_fleet(large_bags, tmp_path / 'out', '--jobs', '2')
    if how == 'SIGTERM':
        process.send_signal(signal.SIGTERM)
    else:
        os.killpg(process.pid, signal.SIGINT)
    out, err = process.communicate(timeout=30)
    assert process.returncode == 130, err
    assert (out, err) == ('', 'steer_tyre_bag: interrupted after writing 0 of 2 bags; no '
                              'partial output is left (run the same command again to resume)\n')
    assert os.listdir(tmp_path / 'out') == []


def test_a_worker_that_dies_fails_its_bag_only(tmp_path, large_bags, fleet_inputs):
    good, _ = fleet_inputs
    process = start_fleet(large_bags + [good['drive_c'][0]], tmp_path / 'out', '--jobs', '2')
    (scratch,) = (tmp_path / 'out').glob('.large_1.*')
    os.kill(int(scratch.name.split('.')[2]), signal.SIGKILL)  # .large_1.<pid>.<random>
    out, err = process.communicate(timeout=60)
    assert process.returncode == 1
    assert err == 'steer_tyre_bag: error: 1 of 3 bags failed (see the table)\n'
    rows = table_rows(out)
    assert rows['large_1'][1] == 'failed'
    assert 'the worker process converting it died (signal SIGKILL)' in out
    assert [rows['large_2'][1], rows['drive_c'][1]] == ['written', 'written']
    assert sorted(os.listdir(tmp_path / 'out')) == ['drive_c', 'large_2']


# --- Dask -------------------------------------------------------------------------------------

@pytest.fixture(scope='module')
def cluster():
    """Return a LocalCluster of 2 single-threaded worker processes on the loopback only."""
    distributed = pytest.importorskip('distributed')
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  host='127.0.0.1', dashboard_address=None) as local_cluster:
        yield local_cluster


def test_dask_workers_run_this_tree_on_the_loopback(cluster):
    import distributed
    with distributed.Client(cluster.scheduler_address, set_as_default=False) as client:
        files = client.run(lambda: __import__('steer_tyre_kinematics').__file__)
    assert len(files) == 2
    for address, path in files.items():
        assert address.startswith('tcp://127.0.0.1:')
        assert Path(path).is_relative_to(ROOT)
    assert cluster.scheduler_address.startswith('tcp://127.0.0.1:')


def test_dask_cluster_gives_the_local_outputs_and_isolates_failures(tmp_path, capsys, cluster,
                                                                    fleet_inputs):
    good, inputs = fleet_inputs
    argv = [*inputs, '--output-dir', tmp_path / 'dask', '--scheduler', cluster.scheduler_address]
    status, out, err = run_main(argv, capsys)

    assert status == 1
    assert err == f'steer_tyre_bag: error: {len(FAILING)} of {len(inputs)} bags failed (see the ' \
                  'table)\n'
    rows = table_rows(out)
    assert [rows[name][1] for name in GOOD] == ['written'] * len(GOOD)
    for name, expected in FAILING.items():
        assert rows[name][1] == 'failed'
        assert expected in next(line for line in out.splitlines() if line.startswith(name))
    assert_good_outputs(tmp_path / 'dask', good)
    assert run_main([*inputs, '--output-dir', tmp_path / 'local', '--jobs', '1'], capsys)[0] == 1
    assert file_contents(tmp_path / 'dask') == file_contents(tmp_path / 'local')

    written = file_identities(tmp_path / 'dask')
    status, out, _ = run_main(argv, capsys)
    assert status == 1
    assert [table_rows(out)[name][1] for name in GOOD] == ['complete'] * len(GOOD)
    assert file_identities(tmp_path / 'dask') == written
    import distributed
    with distributed.Client(cluster.scheduler_address, set_as_default=False) as client:
        assert set(client.run(gc.get_freeze_count).values()) == {0}  # unfrozen after the bags


@pytest.mark.parametrize('address, reason', [
    ('nowhere://x', "unknown address scheme 'nowhere'"),
    ('tcp://', 'the address names no host'),
    ('tls://127.0.0.1:1', 'tls:// needs settings that steer_tyre_bag does not take'),
    ('inproc://x', 'inproc:// needs settings'),
    ('[::1', "invalid address '[::1'"),
])
def test_an_unusable_scheduler_is_one_line(tmp_path, capsys, monkeypatch, fleet_inputs,
                                           address, reason):
    # Refused before a Client is made: one that fails to connect hangs a minute deleting itself.
    distributed = pytest.importorskip('distributed')

    def no_client(*arguments, **keywords):
        raise AssertionError(f'a Client for {address}')
    monkeypatch.setattr(distributed, 'Client', no_client)
    good, _ = fleet_inputs
    status, out, err = run_main([good['drive_b'][0], '--output-dir', tmp_path / 'out',
                                 '--scheduler', address], capsys)
    assert (status, out) == (1, '')
    assert err.startswith(f'steer_tyre_bag: error: cannot connect to the Dask scheduler '
                          f'{address}: {reason}')
    assert err.count('\n') == 1


# --- The Python API ---------------------------------------------------------------------------

def test_convert_bag_returns_results_and_never_raises_for_a_bag(tmp_path, fleet_inputs):
    good, inputs = fleet_inputs
    path, _ = good['drive_c']
    options = bag.BagOptions(storage='sqlite3')
    result = bag.convert_bag(path, tmp_path, options)
    count = GOOD['drive_c'][0]
    assert (result.input_bag, result.output_bag, result.status) == (
        path, tmp_path / 'drive_c', fleet.WRITTEN)
    assert (result.read, result.written, result.skipped, result.error) == (
        count, len(OUTPUTS) * count, 0, None)
    assert result.summary.startswith(f'Read {count} messages on /steering_angle')
    assert result.seconds > 0 and not result.failed
    assert bag.convert_bag(path, tmp_path, options).status == fleet.COMPLETE

    corrupt = bag.convert_bag(inputs[1], tmp_path, options)
    assert corrupt.failed and 'cannot read input bag' in corrupt.error
    assert corrupt.output_bag == tmp_path / 'corrupt'
    assert pickle.loads(pickle.dumps((options, result, corrupt))) == (options, result, corrupt)
    assert {'BagOptions', 'BagResult', 'convert_bag', 'convert_bags'} <= set(bag.__all__)


def collectable(thing):
    """Return whether thing is in a generation the collector visits (not frozen)."""
    return any(other is thing for other in gc.get_objects())


def test_a_bag_converts_with_the_older_heap_frozen_and_unfreezes_it(tmp_path, fleet_inputs):
    good, inputs = fleet_inputs
    older = [object()]  # tracked by the collector before the conversion
    during = []

    def on_progress(done, total):
        during.append((gc.get_freeze_count(), collectable(older)))

    assert gc.get_freeze_count() == 0 and collectable(older)
    assert bag.convert_bag(good['drive_a'][0], tmp_path, on_progress=on_progress).status == (
        fleet.WRITTEN)
    assert during and all(count > 0 and not visited for count, visited in during)
    assert gc.get_freeze_count() == 0 and collectable(older)
    assert bag.convert_bag(inputs[1], tmp_path).failed and gc.get_freeze_count() == 0


def test_the_heap_stays_frozen_until_the_last_conversion_of_the_process_ends(tmp_path,
                                                                             fleet_inputs):
    good, _ = fleet_inputs
    first_in, second_in, first_out = threading.Event(), threading.Event(), threading.Event()
    seen = {}

    def first_progress(done, total):
        first_in.set()
        assert second_in.wait(30)

    def second_progress(done, total):
        second_in.set()
        assert first_out.wait(30)
        seen.setdefault('second, after the first ended', gc.get_freeze_count())

    def first():
        seen['first'] = bag.convert_bag(good['drive_a'][0], tmp_path / 'first',
                                        on_progress=first_progress).status
        first_out.set()

    thread = threading.Thread(target=first)
    thread.start()
    assert first_in.wait(30)
    seen['second'] = bag.convert_bag(good['drive_c'][0], tmp_path / 'second',
                                     on_progress=second_progress).status
    thread.join()
    assert seen['first'] == seen['second'] == fleet.WRITTEN
    assert seen['second, after the first ended'] > 0
    assert gc.get_freeze_count() == 0


def test_a_heap_frozen_before_is_left_frozen(tmp_path, fleet_inputs):
    good, _ = fleet_inputs
    older = [object()]
    gc.freeze()
    try:
        assert bag.convert_bag(good['drive_b'][0], tmp_path).status == fleet.WRITTEN
        assert gc.get_freeze_count() > 0 and not collectable(older)
    finally:
        gc.unfreeze()


# In a process of its own: the minor page faults of fifty 1 MiB arrays allocated and freed,
# outside a conversion's heap settings, inside them, and outside again after.
PAGE_FAULT_PROBE = """
import resource
import numpy as np
from steer_tyre_kinematics.bag import fleet

def faults():
    before = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
    for _ in range(50):
        np.ones(2 ** 17)
    return resource.getrusage(resource.RUSAGE_SELF).ru_minflt - before

outside = faults()
with fleet._kept_array_memory(), fleet._kept_array_memory():
    faults()
    inside = faults()
print(fleet._environment_mallopt() is not None, outside, inside, faults())
"""


@pytest.mark.parametrize('environment', [{'MALLOC_TRIM_THRESHOLD_': '65536'},
                                         {'MALLOC_MMAP_THRESHOLD_': '131072'}, {}])
def test_a_conversion_reuses_the_heap_where_the_environment_fixed_mallocs_thresholds(
        environment):
    """As Dask's nanny fixes them: inside, arrays reuse the heap; after, the environment's hold."""
    variables = {name: value for name, value in os.environ.items()
                 if not name.startswith('MALLOC_')}
    completed = subprocess.run([sys.executable, '-c', PAGE_FAULT_PROBE], capture_output=True,
                               text=True, env={**variables, **environment}, timeout=60)
    assert completed.returncode == 0, completed.stderr
    adjusted, outside, inside, after = completed.stdout.split()
    outside, inside, after = int(outside), int(inside), int(after)
    pages = 50 * 2 ** 20 // os.sysconf('SC_PAGE_SIZE')
    if environment:
        # Each array mapped and faulted in anew, but not inside; after, as before.
        assert adjusted == 'True'
        assert outside > pages // 2 and after > pages // 2 and inside < pages // 10
    else:
        # glibc's own thresholds: the heap is reused everywhere, and nothing is changed.
        assert adjusted == 'False'
        assert inside < pages // 10 and after < pages // 10


def test_convert_bags_returns_results_in_input_order(tmp_path, fleet_inputs):
    good, inputs = fleet_inputs
    seen = []
    results = bag.convert_bags(inputs, tmp_path / 'out', jobs=2, on_result=seen.append)
    assert [result.input_bag for result in results] == inputs
    assert sorted(map(id, seen)) == sorted(map(id, results))
    assert [result.status for result in results] == [
        fleet.FAILED if path.name in FAILING else fleet.WRITTEN for path in inputs]
    assert_good_outputs(tmp_path / 'out', good)


def test_table_aligns_columns_and_totals(tmp_path):
    results = [
        fleet.BagResult(Path('a_long_bag_name'), None, fleet.WRITTEN, 1200, 8400, 3, 1.5),
        fleet.BagResult(Path('b'), None, fleet.COMPLETE, seconds=0.01),
        fleet.BagResult(Path('c'), None, fleet.FAILED, seconds=0.02, error='broken'),
    ]
    lines = fleet.table(results, 2.0).splitlines()
    assert lines == [
        'bag              status     read  written  skipped  seconds  error',
        'a_long_bag_name  written   1,200    8,400        3     1.50',
        'b                complete      -        -        -     0.01',
        'c                failed        -        -        -     0.02  broken',
        'total                      1,200    8,400        3     2.00  3 bags: 1 written, 1 '
        'complete, 1 failed; 2.00 s of wall time, 600 messages read per second',
    ]


def test_tf_is_written_for_every_bag_of_a_fleet(tmp_path, capsys, fleet_inputs):
    good, inputs = fleet_inputs
    assert run_main([*inputs, '--output-dir', tmp_path, '--jobs', '2', '--tf', 'wheel'],
                    capsys)[0] == 1
    for name, (_, times) in good.items():
        _, connections, messages = read_bag(tmp_path / name)
        assert [c.topic for c in connections][-1] == '/tf'
        transforms = [message for topic, _, message in messages if topic == '/tf']
        assert [transform.transforms[0].child_frame_id for transform in transforms] == \
            ['wheel'] * len(times)
