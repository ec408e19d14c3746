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
steer_tyre_bag killed mid-write (SIGKILL): the next run over the same output removes what it left.

A run stages its output in .<output name>.<pid>.<8 hex digits> beside it, holding a lock file in
it for its life. SIGKILL runs no clean-up, so that directory stays; the next run writing the same
output removes it once its lock can be taken (before the lock exists: once its pid is gone), and
never a live run's.
"""

import fcntl
from itertools import islice
import os
import subprocess
import time

import numpy as np
import pytest
from ros_harness import find_executable
from rosbags.rosbag2 import Reader
from steer_tyre_kinematics.bag import cdr
from steer_tyre_kinematics.bag import conversion
from steer_tyre_kinematics.bag.storage import BulkWriter
from steer_tyre_kinematics.interface import output_numbers
from steer_tyre_kinematics.interface import OUTPUTS
from steer_tyre_kinematics.interface import quantity_values
from steer_tyre_kinematics.kinematics import solve
from steer_tyre_kinematics.messages import MESSAGE_TYPES
from test_bag import DEFAULT_GEOMETRY
from test_bag import FLOAT64
from test_bag import float64_bag
from test_bag import run_main
from test_bag import START_NS
from test_bag import STATIC_FORCE
from test_bag import STORAGE_PLUGINS
from test_bag import TYPESTORE
import yaml

# Enough for several seconds of writing, so that the kill lands mid-write.
LARGE_COUNT = 400_000
# Staged output, bytes, past which the run is killed: it is writing by then.
KILL_AFTER_BYTES = 2 ** 20
STORAGES = sorted(STORAGE_PLUGINS)


@pytest.fixture(scope='module')
def large_input(tmp_path_factory):
    """Return (an mcap bag of LARGE_COUNT Float64 angles, the angles, rad), written in bulk."""
    path = tmp_path_factory.mktemp('large') / 'in'
    angles = np.random.default_rng(4).uniform(-1.0, 1.0, LARGE_COUNT)
    with BulkWriter(path, version=9, storage_plugin=STORAGE_PLUGINS['mcap']) as writer:
        connection = writer.add_connection('/steering_angle', FLOAT64, typestore=TYPESTORE)
        writer.write_rows(START_NS + 1000 * np.arange(LARGE_COUNT, dtype=np.int64),
                          [(connection, cdr.cdr_float64(angles))])
    return path, angles


def scratch_dirs(directory, name='out'):
    return sorted(path for path in directory.iterdir()
                  if path.name.startswith(f'.{name}.') and path.is_dir())


def staged_bytes(directory):
    """Return the bytes written so far into the staged outputs in directory."""
    return sum(path.stat().st_size for scratch in scratch_dirs(directory)
               for path in (scratch / 'out').glob('*') if path.is_file())


def start_large_run(large_input, output, *options):
    """Start the console script on the large input; return the process once it is writing."""
    process = subprocess.Popen([find_executable('steer_tyre_bag'), large_input[0], output,
                                *options], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                               text=True)
    deadline = time.monotonic() + 60
    while (staged_bytes(output.parent) < KILL_AFTER_BYTES and process.poll() is None
           and time.monotonic() < deadline):
        time.sleep(0.005)
    assert process.poll() is None, f'the run ended before writing: {process.communicate()}'
    assert staged_bytes(output.parent) >= KILL_AFTER_BYTES, 'the run did not start writing'
    return process


def assert_large_output(path, angles, storage):
    """Check the output of the large input: complete counts, and its first rows' values."""
    with open(path / 'metadata.yaml', encoding='utf-8') as stream:
        metadata = yaml.safe_load(stream)['rosbag2_bagfile_information']
    assert metadata['storage_identifier'] == storage
    assert metadata['message_count'] == len(OUTPUTS) * len(angles)
    with Reader(path) as reader:
        assert [c.msgcount for c in reader.connections] == [len(angles)] * len(OUTPUTS)
        rows = 50
        messages = list(islice(reader.messages(), rows * len(OUTPUTS)))
    for index in range(rows):
        values = quantity_values(DEFAULT_GEOMETRY, solve(DEFAULT_GEOMETRY, float(angles[index])),
                                 STATIC_FORCE)
        for output, (connection, _, raw) in zip(
                OUTPUTS, messages[index * len(OUTPUTS):(index + 1) * len(OUTPUTS)], strict=True):
            assert connection.topic == '/' + output.topic
            message = TYPESTORE.deserialize_cdr(raw, connection.msgtype)
            np.testing.assert_allclose(MESSAGE_TYPES[output.msgtype].read(message),
                                       output_numbers(output, values), rtol=0, atol=1e-12)


@pytest.mark.parametrize('storage', STORAGES)
def test_the_next_run_removes_what_a_killed_run_left(tmp_path, capsys, large_input, storage):
    process = start_large_run(large_input, tmp_path / 'out', '--storage', storage)
    process.kill()
    process.communicate(timeout=60)
    assert process.returncode == -9
    (left,) = scratch_dirs(tmp_path)
    assert left.name.startswith(f'.out.{process.pid}.')
    assert staged_bytes(tmp_path) >= KILL_AFTER_BYTES
    assert sorted(os.listdir(tmp_path)) == [left.name]

    status, out, err = run_main([large_input[0], tmp_path / 'out', '--storage', storage], capsys)

    assert (status, err) == (0, '')
    assert f'wrote {len(OUTPUTS) * LARGE_COUNT} ' in out
    assert os.listdir(tmp_path) == ['out']
    assert_large_output(tmp_path / 'out', large_input[1], storage)


def test_a_live_run_keeps_its_staging_directory(tmp_path, capsys, large_input):
    """A second run replacing the same output (--force) while the first writes it."""
    first = start_large_run(large_input, tmp_path / 'out')
    (staging,) = scratch_dirs(tmp_path)
    float64_bag(tmp_path / 'small', [0.1, 0.2])

    status, _, err = run_main([tmp_path / 'small', tmp_path / 'out', '--force'], capsys)

    assert (status, err) == (0, '')
    assert first.poll() is None, 'the first run ended before the second: nothing was tested'
    assert staging.is_dir()
    out, err = first.communicate(timeout=120)
    assert (first.returncode, err) == (0, ''), err
    assert sorted(os.listdir(tmp_path)) == ['out', 'small']
    assert_large_output(tmp_path / 'out', large_input[1], 'mcap')


def dead_pid():
    """Return the pid of a process that has ended (and been reaped)."""
    process = subprocess.Popen(['true'])
    process.wait()
    return process.pid


def make_scratch(directory, pid, lock):
    """
    Make a staging directory of output 'out' as process pid would; return (path, open lock).

    lock: 'held' (by this process, as a live run holds it), 'free' (as a dead run leaves it) or
    'absent' (as just after mkdir).
    """
    path = directory / f'.out.{pid}.0123abcd'
    (path / 'out').mkdir(parents=True)
    (path / 'out' / 'out_0.mcap').write_bytes(b'partial')
    handle = None
    if lock != 'absent':
        handle = open(path / ('out' + conversion.LOCK_SUFFIX), 'wb')
        if lock == 'held':
            fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
        else:
            handle.close()
    return path, handle


@pytest.mark.parametrize(('lock', 'pid_alive', 'removed'), [
    ('held', True, False),
    ('held', False, False),     # the lock decides: e.g. a run in another pid namespace
    ('free', True, True),       # a dead run whose pid another process has now
    ('free', False, True),
    ('absent', True, False),    # a run between its mkdir and its lock
    ('absent', False, True),    # killed then
])
def test_a_staging_directory_is_removed_only_if_its_run_is_dead(tmp_path, capsys, lock,
                                                                pid_alive, removed):
    float64_bag(tmp_path / 'in', [0.1, 0.2])
    scratch, handle = make_scratch(tmp_path, os.getpid() if pid_alive else dead_pid(), lock)
    try:
        status, _, err = run_main([tmp_path / 'in', tmp_path / 'out'], capsys)
        assert (status, err) == (0, '')
        assert scratch.exists() is not removed
        expected = ['in', 'out'] + ([] if removed else [scratch.name])
        assert sorted(os.listdir(tmp_path)) == sorted(expected)
    finally:
        if handle is not None:
            handle.close()


def test_only_staging_directories_of_the_same_output_are_candidates(tmp_path, capsys):
    float64_bag(tmp_path / 'in', [0.1, 0.2])
    pid = dead_pid()
    others = [f'.other.{pid}.0123abcd', f'.out.{pid}.0123abc', f'.out.{pid}.0123ABCD',
              f'.out.x{pid}.0123abcd', f'.out.{pid}.0123abcd.old', f'out.{pid}.0123abcd']
    for name in others:
        (tmp_path / name).mkdir()
    (tmp_path / f'.out.{pid}.fedcba98').write_text('a file, not a staging directory')
    status, _, err = run_main([tmp_path / 'in', tmp_path / 'out'], capsys)
    assert (status, err) == (0, '')
    assert sorted(os.listdir(tmp_path)) == sorted(
        ['in', 'out', f'.out.{pid}.fedcba98', *others])


def test_an_old_output_a_killed_run_had_moved_aside_is_put_back(tmp_path):
    """Killed between its two renames with --force: the old output was in its staging dir."""
    scratch, _ = make_scratch(tmp_path, dead_pid(), 'free')
    aside = scratch / ('out' + conversion.REPLACED_SUFFIX)
    aside.mkdir()
    (aside / 'metadata.yaml').write_text('old')
    conversion._remove_dead_scratch(tmp_path / 'out')
    assert os.listdir(tmp_path) == ['out']
    assert (tmp_path / 'out' / 'metadata.yaml').read_text() == 'old'


def test_an_output_named_as_a_staging_file_is_replaced(tmp_path, capsys):
    """The staging directory's own files are named after the output, so any name works."""
    times = float64_bag(tmp_path / 'in', [0.1, -0.1])
    for name in ('replaced', 'lock', 'out.lock', 'out.replaced'):
        for _ in range(2):
            status, _, err = run_main([tmp_path / 'in', tmp_path / name, '--force'], capsys)
            assert (status, err) == (0, ''), name
        with Reader(tmp_path / name) as reader:
            assert [t for _, t, _ in reader.messages()][::len(OUTPUTS)] == times
    assert sorted(os.listdir(tmp_path)) == sorted(
        ['in', 'replaced', 'lock', 'out.lock', 'out.replaced'])
