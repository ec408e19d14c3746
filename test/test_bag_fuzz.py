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
steer_tyre_bag under attack: damaged, empty, mistyped and unreadable input bags.

A valid mcap and a valid sqlite3 bag (steering angles and tyre wrenches) are damaged by
generated corruptions (hypothesis, derandomised: the same cases every run; their number is the
profile's max_examples / 10 per kind and storage, 20 for 'ci'): truncated at a random offset,
random bytes changed in the storage file or in metadata.yaml, metadata.yaml emptied, truncated,
replaced by garbage or random YAML, one of its values deleted or replaced by a random one, and
messages replaced by random bytes. Every run must end, within a time bound, either with exit 1,
one line on stderr and nothing left beside the input, or with exit 0 and an output equal to
what solve gives for the messages rosbags reads from the damaged input (the damage did not
touch what is read). Never a traceback, never a partial output or a staging directory left
behind. ``--hypothesis-show-statistics`` tallies the
outcomes as events. The runs are in-process (command.main), except where permissions are under
test: those run as a subprocess without the capabilities by which root ignores file modes.
"""

from contextlib import contextmanager
from contextlib import redirect_stderr
from contextlib import redirect_stdout
import ctypes
import io
import math
import os
from pathlib import Path
import re
import shutil
import signal
import subprocess
import sys
import tempfile

from hypothesis import currently_in_test_context
from hypothesis import event
from hypothesis import given
from hypothesis import settings
from hypothesis import strategies as st
import numpy as np
import pytest
from ros_harness import find_executable
from rosbags.rosbag2 import Reader
from rosbags.rosbag2 import Writer
from steer_tyre_kinematics.bag import command
from steer_tyre_kinematics.bag import conversion
from steer_tyre_kinematics.interface import output_numbers
from steer_tyre_kinematics.interface import OUTPUTS
from steer_tyre_kinematics.interface import quantity_values
from steer_tyre_kinematics.kinematics import solve
from steer_tyre_kinematics.messages import MESSAGE_TYPES
from steer_tyre_kinematics.parameters import DEFAULTS
from test_bag import bag_times
from test_bag import DEFAULT_GEOMETRY
from test_bag import FLOAT64
from test_bag import float64_cdr
from test_bag import read_bag
from test_bag import START_NS
from test_bag import STORAGE_PLUGINS
from test_bag import TYPESTORE
from test_bag import write_bag
from test_bag_wrench import steering_and_wrench_bag
from test_bag_wrench import WRENCH
from test_bag_wrench import wrench_cdr
import yaml

STORAGES = sorted(STORAGE_PLUGINS)
STORAGE_FILES = {'mcap': '*.mcap', 'sqlite3': '*.db3'}
# Generated cases per kind of damage and storage: 20 with the 'ci' profile.
CASES = max(1, settings.default.max_examples // 10)
RUN_TIME_BOUND_S = 60
FRAME_ID = DEFAULTS['frame_id']
STATIC_FORCE = (0.0, 0.0, DEFAULTS['vertical_load'])
TIMEOUT_NS = round(DEFAULTS['tyre_wrench_timeout'] * 1e9)


def fuzz(test):
    """Give a fuzz test CASES examples and no per-example deadline (it reads and writes bags)."""
    return settings(max_examples=CASES, deadline=None)(test)


# --- The valid inputs -------------------------------------------------------------------------

def write_valid_bag(path, storage):
    """Write 120 steering angles (one NaN) and 30 tyre wrenches (4 in another frame)."""
    rng = np.random.default_rng(11)
    times = bag_times(150, seed=5)
    wrench_times = times[4::5]
    steering_times = sorted(set(times) - set(wrench_times))
    angles = rng.uniform(-1.0, 1.0, len(steering_times))
    angles[17] = math.nan
    wrenches = [(t, wrench_cdr(rng.normal(0.0, 2000.0, 3), rng.normal(0.0, 50.0, 3),
                               'elsewhere' if index % 8 == 3 else FRAME_ID))
                for index, t in enumerate(wrench_times)]
    steering_and_wrench_bag(path, angles, steering_times, wrenches, storage)
    return path


@pytest.fixture(scope='module')
def valid_bags(tmp_path_factory):
    """Return {storage: a valid input bag}; the examples damage copies of them."""
    base = tmp_path_factory.mktemp('valid')
    return {storage: write_valid_bag(base / storage, storage) for storage in STORAGES}


@contextmanager
def copy_of(bag):
    """Yield (work directory, a copy of bag in it as 'in'), removed afterwards."""
    with tempfile.TemporaryDirectory() as work:
        work = Path(work)
        shutil.copytree(bag, work / 'in')
        yield work, work / 'in'


def storage_file(bag):
    (path,) = [*bag.glob('*.mcap'), *bag.glob('*.db3')]
    return path


# --- Running the tool and judging the run -----------------------------------------------------

class Hung(BaseException):
    """Raised by SIGALRM in a run past RUN_TIME_BOUND_S; no handler of the tool catches it."""


def _alarm(signum, frame):
    raise Hung(f'the run did not end within {RUN_TIME_BOUND_S} s')


def run_in_process(argv):
    """Run command.main(argv) within RUN_TIME_BOUND_S; return (status, stdout, stderr)."""
    out, err = io.StringIO(), io.StringIO()
    previous = signal.signal(signal.SIGALRM, _alarm)
    signal.alarm(RUN_TIME_BOUND_S)
    try:
        with redirect_stdout(out), redirect_stderr(err):
            try:
                status = command.main([str(argument) for argument in argv])
            except Hung:
                raise
            except BaseException as error:  # noqa: B902 a crash is what is tested for
                pytest.fail(f'steer_tyre_bag crashed: {type(error).__name__}: {error}')
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, previous)
    return status, out.getvalue(), err.getvalue()


def expected_conversion(bag):
    """
    Return (angles, times, wrenches in force) of the messages rosbags reads from bag.

    Decoded with rosbags' deserialize_cdr, not the tool's decoders; undecodable or non-finite
    angles are skipped and wrenches applied as the node does (the latest valid one at or before
    the angle's bag time, unexpired). Raises what rosbags raises on an unreadable bag.
    """
    angles, times, in_force = [], [], []
    latest = None  # (bag time, force, torque) of the latest valid wrench
    with Reader(bag) as reader:
        steering = [c for c in reader.connections if c.topic == '/steering_angle']
        wrench = [c for c in reader.connections if c.topic == '/tyre_wrench']
        for connection, timestamp, raw in reader.messages(connections=steering + wrench):
            try:
                message = TYPESTORE.deserialize_cdr(raw, connection.msgtype)
            except Exception:  # noqa: B902 rosbags raises any error on malformed bytes
                continue
            if connection.topic == '/tyre_wrench':
                force, torque = message.wrench.force, message.wrench.torque
                vectors = ((force.x, force.y, force.z), (torque.x, torque.y, torque.z))
                if (message.header.frame_id in ('', FRAME_ID)
                        and all(map(math.isfinite, vectors[0] + vectors[1]))
                        and (latest is None or timestamp >= latest[0])):
                    latest = (timestamp, *vectors)
            elif math.isfinite(message.data):
                angles.append(message.data)
                times.append(timestamp)
                if latest is None or timestamp - latest[0] > TIMEOUT_NS:
                    in_force.append((STATIC_FORCE, None))
                else:
                    in_force.append(latest[1:])
    return angles, times, in_force


def assert_output_is_the_conversion(output, angles, times, in_force):
    """Check every message of output against solve of the expected angles, to round-off."""
    _, connections, messages = read_bag(output)
    count = len(OUTPUTS)
    assert [(c.topic, c.msgtype) for c in connections] == [
        ('/' + o.topic, o.msgtype) for o in OUTPUTS]
    assert [c.msgcount for c in connections] == [len(angles)] * count
    assert [(topic, t) for topic, t, _ in messages] == [
        ('/' + o.topic, t) for t in times for o in OUTPUTS]
    for index, (delta, time, wrench) in enumerate(zip(angles, times, in_force)):
        values = quantity_values(DEFAULT_GEOMETRY, solve(DEFAULT_GEOMETRY, float(delta)), *wrench)
        row = [message for _, _, message in messages[count * index:count * (index + 1)]]
        for output, message in zip(OUTPUTS, row, strict=True):
            # Moments of a damaged wrench can be huge: relative round-off as well.
            np.testing.assert_allclose(MESSAGE_TYPES[output.msgtype].read(message),
                                       output_numbers(output, values), rtol=1e-12, atol=1e-12,
                                       err_msg=output.topic)
            if hasattr(message, 'header'):
                assert (message.header.stamp.sec, message.header.stamp.nanosec) == divmod(
                    time, 1_000_000_000)
                assert message.header.frame_id == FRAME_ID


def tally(outcome):
    """Count the outcome of a generated example as a hypothesis event."""
    if currently_in_test_context():
        event(outcome)


def judge(kind, work, status, out, err):
    """
    Check a finished run in work (input 'in', output 'out') and tally its outcome as an event.

    Exit 1: one error line, no traceback, nothing but the input left. Exit 0: nothing on
    stderr, the output and the input only, the output the conversion of what rosbags reads.
    """
    left = sorted(os.listdir(work))
    assert 'Traceback' not in err, err
    if status == 0:
        tally(f'{kind}: exit 0, output correct')
        assert err == '' and out.startswith('Read '), (out, err)
        assert left == ['in', 'out'], left
        assert_output_is_the_conversion(work / 'out', *expected_conversion(work / 'in'))
    else:
        tally(f'{kind}: exit {status}')
        assert status == 1, (status, err)
        assert out == '', out
        assert len(err.splitlines()) == 1 and err.endswith('\n'), err
        assert err.startswith('steer_tyre_bag: error: '), err
        assert left == ['in'], left


def test_the_valid_bags_convert(valid_bags):
    """The undamaged inputs: exit 0 with every valid message converted."""
    for storage, bag in valid_bags.items():
        with copy_of(bag) as (work, copy):
            status, out, err = run_in_process([copy, work / 'out'])
            judge(f'{storage} undamaged', work, status, out, err)
            angles, _, in_force = expected_conversion(copy)
            assert len(angles) == 119
            assert sum(force is not STATIC_FORCE for force, _ in in_force) > 50


# --- Damaged storage files --------------------------------------------------------------------

@pytest.mark.parametrize('storage', STORAGES)
@fuzz
@given(fraction=st.floats(0.0, 1.0, exclude_max=True))
def test_truncated_storage_file(valid_bags, storage, fraction):
    with copy_of(valid_bags[storage]) as (work, bag):
        path = storage_file(bag)
        data = path.read_bytes()
        path.write_bytes(data[:int(fraction * len(data))])
        judge(f'{storage} truncated', work, *run_in_process([bag, work / 'out']))


FLIPS = st.lists(st.tuples(st.floats(0.0, 1.0, exclude_max=True), st.integers(1, 255)),
                 min_size=1, max_size=8)


def flip_bytes(path, flips):
    """XOR the byte at each fraction of path's length with its mask."""
    data = bytearray(path.read_bytes())
    for fraction, mask in flips:
        data[int(fraction * len(data))] ^= mask
    path.write_bytes(bytes(data))


@pytest.mark.parametrize('storage', STORAGES)
@fuzz
@given(flips=FLIPS)
def test_bytes_changed_in_the_storage_file(valid_bags, storage, flips):
    with copy_of(valid_bags[storage]) as (work, bag):
        flip_bytes(storage_file(bag), flips)
        judge(f'{storage} bytes changed', work, *run_in_process([bag, work / 'out']))


# --- Damaged metadata.yaml --------------------------------------------------------------------

YAML_VALUES = st.recursive(
    st.one_of(st.none(), st.booleans(), st.integers(-2**70, 2**70), st.floats(), st.text(
        max_size=12)),
    lambda children: st.one_of(st.lists(children, max_size=3),
                               st.dictionaries(st.text(max_size=8), children, max_size=3)),
    max_leaves=6)


def mutated(document, data):
    """Return document with one value anywhere in it deleted or replaced by a random value."""
    paths = []

    def walk(node, path):
        items = node.items() if isinstance(node, dict) else enumerate(
            node if isinstance(node, list) else ())
        for key, child in items:
            paths.append(path + (key,))
            walk(child, path + (key,))
    walk(document, ())
    path = data.draw(st.sampled_from(paths), label='path')
    parent = document
    for key in path[:-1]:
        parent = parent[key]
    if data.draw(st.booleans(), label='delete'):
        del parent[path[-1]]
    else:
        parent[path[-1]] = data.draw(YAML_VALUES, label='value')
    return document


@pytest.mark.parametrize('storage', STORAGES)
@fuzz
@given(data=st.data())
def test_damaged_metadata(valid_bags, storage, data):
    with copy_of(valid_bags[storage]) as (work, bag):
        path = bag / 'metadata.yaml'
        text = path.read_bytes()
        how = data.draw(st.sampled_from(['empty', 'garbage', 'random YAML', 'truncated',
                                         'bytes changed']), label='how')
        if how == 'empty':
            path.write_bytes(b'')
        elif how == 'garbage':
            path.write_bytes(data.draw(st.binary(min_size=1, max_size=200), label='garbage'))
        elif how == 'random YAML':
            path.write_text(yaml.safe_dump(data.draw(YAML_VALUES, label='document')))
        elif how == 'truncated':
            path.write_bytes(text[:data.draw(st.integers(0, len(text) - 1), label='length')])
        else:
            flip_bytes(path, data.draw(FLIPS, label='flips'))
        judge(f'{storage} metadata {how}', work, *run_in_process([bag, work / 'out']))


@pytest.mark.parametrize('storage', STORAGES)
@fuzz
@given(data=st.data())
def test_metadata_with_one_value_changed(valid_bags, storage, data):
    """
    A value anywhere in metadata.yaml deleted or replaced by a random one of any YAML type.

    It may leave the bag readable and even change what is read (message counts, QoS, types):
    the reference reads the same damaged bag.
    """
    with copy_of(valid_bags[storage]) as (work, bag):
        path = bag / 'metadata.yaml'
        path.write_text(yaml.safe_dump(mutated(yaml.safe_load(path.read_bytes()), data)))
        judge(f'{storage} metadata value changed', work, *run_in_process([bag, work / 'out']))


def write_two_topics(path, storage, steering, wrenches):
    """Write [(bag time, bytes)] on /steering_angle (Float64) and /tyre_wrench (WrenchStamped)."""
    with Writer(path, version=9, storage_plugin=STORAGE_PLUGINS[storage]) as writer:
        steering_connection = writer.add_connection('/steering_angle', FLOAT64,
                                                    typestore=TYPESTORE)
        wrench_connection = writer.add_connection('/tyre_wrench', WRENCH, typestore=TYPESTORE)
        for timestamp, connection, raw in sorted(
                [(t, steering_connection, raw) for t, raw in steering]
                + [(t, wrench_connection, raw) for t, raw in wrenches], key=lambda m: m[0]):
            writer.write(connection, timestamp, raw)


@pytest.mark.parametrize('storage', STORAGES)
@fuzz
@given(payloads=st.lists(st.binary(max_size=80), min_size=1, max_size=30),
       on_wrench=st.booleans())
def test_random_bytes_as_messages(storage, payloads, on_wrench):
    """Float64 or WrenchStamped messages whose bytes are random: skipped or decoded, no crash."""
    with tempfile.TemporaryDirectory() as work:
        work = Path(work)
        times = bag_times(len(payloads) + 1, seed=len(payloads))
        raws = list(zip(times, payloads))
        if on_wrench:
            write_two_topics(work / 'in', storage, [(times[-1], float64_cdr(0.5))], raws)
        else:
            write_two_topics(work / 'in', storage, raws, [])
        judge(f'{storage} random message bytes', work,
              *run_in_process([work / 'in', work / 'out']))


OTHER_TYPES = ['sensor_msgs/msg/JointState', 'std_msgs/msg/String', 'std_msgs/msg/Float32',
               'std_msgs/msg/Int64', 'geometry_msgs/msg/WrenchStamped']


@pytest.mark.parametrize('storage', STORAGES)
@pytest.mark.parametrize('msgtype', OTHER_TYPES)
def test_steering_topic_of_another_type(tmp_path, storage, msgtype):
    """Refused by its recorded type, before any message is read: the bytes do not matter."""
    write_bag(tmp_path / 'in', '/steering_angle', msgtype, [(1, float64_cdr(0.1))], storage)
    status, out, err = run_in_process([tmp_path / 'in', tmp_path / 'out'])
    judge(f'{storage} steering of type {msgtype}', tmp_path, status, out, err)
    assert status == 1 and f'has type {msgtype}, expected {FLOAT64}' in err


@pytest.mark.parametrize('storage', STORAGES)
def test_wrench_topic_of_another_type(tmp_path, storage):
    steering_and_wrench_bag(tmp_path / 'in', [0.1], [1], [(2, float64_cdr(3.0))], storage,
                            wrench_type=FLOAT64)
    status, out, err = run_in_process([tmp_path / 'in', tmp_path / 'out'])
    judge(f'{storage} wrench of another type', tmp_path, status, out, err)
    assert status == 1 and f'has type {FLOAT64}, expected {WRENCH}' in err


@pytest.mark.parametrize('storage', STORAGES)
def test_zero_messages(tmp_path, storage):
    """A steering topic without messages: an output with every topic and no message."""
    write_bag(tmp_path / 'in', '/steering_angle', FLOAT64, [], storage)
    status, out, err = run_in_process([tmp_path / 'in', tmp_path / 'out'])
    judge(f'{storage} zero messages', tmp_path, status, out, err)
    assert status == 0 and 'Read 0 messages' in out and 'no messages' in out


@pytest.mark.parametrize('storage', STORAGES)
def test_no_topic_at_all(tmp_path, storage):
    with Writer(tmp_path / 'in', version=9, storage_plugin=STORAGE_PLUGINS[storage]):
        pass
    status, out, err = run_in_process([tmp_path / 'in', tmp_path / 'out'])
    judge(f'{storage} no topic', tmp_path, status, out, err)
    assert status == 1 and 'has no topic /steering_angle (its topics: none)' in err


# --- Directories without a bag ----------------------------------------------------------------

def no_bag_cases():
    """Yield (case id, builder(work, valid bag) making work/'in')."""
    def empty(work, bag):
        (work / 'in').mkdir()

    def random_files(work, bag):
        (work / 'in').mkdir()
        (work / 'in' / 'notes.txt').write_text('not a bag')
        (work / 'in' / 'in_0.mcap').write_bytes(os.urandom(300))

    def without(pattern):
        def build(work, bag):
            shutil.copytree(bag, work / 'in')
            for path in (work / 'in').glob(pattern):
                path.unlink()
        return build

    def regular_file(work, bag):
        shutil.copy(storage_file(bag), work / 'in')

    def storage_file_alone(work, bag):
        shutil.copy(storage_file(bag), work / ('in' + storage_file(bag).suffix))
        (work / 'in').symlink_to(work / ('in' + storage_file(bag).suffix))

    def dangling_symlink(work, bag):
        (work / 'in').symlink_to(work / 'nowhere')

    def metadata_is_a_directory(work, bag):
        shutil.copytree(bag, work / 'in')
        (work / 'in' / 'metadata.yaml').unlink()
        (work / 'in' / 'metadata.yaml').mkdir()

    yield 'empty directory', empty
    yield 'random files', random_files
    yield 'no metadata.yaml', without('metadata.yaml')
    yield 'no storage file', without('*.[md][cb]*')
    yield 'metadata.yaml a directory', metadata_is_a_directory
    yield 'a storage file, not a directory', regular_file
    yield 'a symlink to a storage file', storage_file_alone
    yield 'a dangling symlink', dangling_symlink


NO_BAG_CASES = list(no_bag_cases())


@pytest.mark.parametrize('storage', STORAGES)
@pytest.mark.parametrize('build', [case[1] for case in NO_BAG_CASES],
                         ids=[case[0] for case in NO_BAG_CASES])
def test_no_bag(tmp_path, valid_bags, storage, build):
    build(tmp_path, valid_bags[storage])
    before = sorted(os.listdir(tmp_path))
    status, out, err = run_in_process([tmp_path / 'in', tmp_path / 'out'])
    assert status == 1, (out, err)
    assert len(err.splitlines()) == 1 and err.startswith('steer_tyre_bag: error: '), err
    assert 'Traceback' not in err and out == ''
    assert sorted(os.listdir(tmp_path)) == before


# --- Permissions, without root's powers over them ----------------------------------------------

# capability.h: the two that let root read, write and search whatever the modes say.
CAP_DAC_OVERRIDE, CAP_DAC_READ_SEARCH = 1, 2
PR_CAPBSET_DROP = 24


def without_file_powers():
    """
    In the child before exec: drop the capabilities that bypass file modes.

    A process of uid 0 gets its bounding set as its capabilities at exec, so dropping both from
    it is enough. It stays root otherwise: it still runs the interpreter under /root, where the
    user nobody (the obvious other way) cannot even reach it on this machine.
    """
    libc = ctypes.CDLL(None, use_errno=True)
    for capability in (CAP_DAC_OVERRIDE, CAP_DAC_READ_SEARCH):
        if libc.prctl(PR_CAPBSET_DROP, capability, 0, 0, 0) != 0:
            raise OSError(ctypes.get_errno(), 'prctl(PR_CAPBSET_DROP)')


PREEXEC = without_file_powers if os.geteuid() == 0 else None


@pytest.fixture(scope='module')
def modes_apply(tmp_path_factory):
    """Skip unless the tool's process would be refused a file of mode 000."""
    probe = tmp_path_factory.mktemp('probe') / 'unreadable'
    probe.write_text('secret')
    probe.chmod(0o000)
    try:
        result = subprocess.run([sys.executable, '-c', f'open({str(probe)!r}).read()'],
                                preexec_fn=PREEXEC, capture_output=True, text=True,
                                timeout=RUN_TIME_BOUND_S)
    except (OSError, subprocess.SubprocessError) as error:
        pytest.skip(f'cannot drop the capabilities that bypass file modes: {error}')
    if 'PermissionError' not in result.stderr:
        pytest.skip('file modes do not apply to the tool here (root with CAP_DAC_OVERRIDE?): '
                    f'{result.returncode} {result.stderr.strip()}')


def run_without_file_powers(argv):
    """Run the console script, modes applying, within RUN_TIME_BOUND_S; (status, out, err)."""
    result = subprocess.run([find_executable('steer_tyre_bag')] + [str(a) for a in argv],
                            preexec_fn=PREEXEC, capture_output=True, text=True,
                            timeout=RUN_TIME_BOUND_S)
    return result.returncode, result.stdout, result.stderr


PERMISSION_CASES = {
    # case: what is denied, its mode
    'metadata.yaml unreadable': (lambda bag: bag / 'metadata.yaml', 0o000),
    'storage file unreadable': (storage_file, 0o000),
    'input directory unsearchable': (lambda bag: bag, 0o600),
    'input directory unlistable': (lambda bag: bag, 0o300),     # converts: it lists nothing
    'output directory read-only': (lambda bag: bag.parent, 0o500),
}


@pytest.mark.parametrize('storage', STORAGES)
@pytest.mark.parametrize('case', PERMISSION_CASES)
def test_permission_denied(tmp_path, valid_bags, modes_apply, storage, case):
    target, mode = PERMISSION_CASES[case]
    bag = tmp_path / 'in'
    shutil.copytree(valid_bags[storage], bag)
    denied = target(bag)
    saved = denied.stat().st_mode
    denied.chmod(mode)
    try:
        status, out, err = run_without_file_powers([bag, tmp_path / 'out'])
    finally:
        denied.chmod(saved)
    judge(f'{storage} {case}', tmp_path, status, out, err)
    if case == 'input directory unlistable':
        assert status == 0
    else:
        assert status == 1
        # sqlite says 'unable to open database file', without the errno's words.
        assert 'Permission denied' in err or 'unable to open' in err, err


@pytest.mark.parametrize('storage', STORAGES)
def test_the_valid_bag_converts_without_file_powers(tmp_path, valid_bags, modes_apply, storage):
    """The permission tests' control: with every mode allowing it, the run succeeds."""
    shutil.copytree(valid_bags[storage], tmp_path / 'in')
    status, out, err = run_without_file_powers([tmp_path / 'in', tmp_path / 'out'])
    judge(f'{storage} without file powers', tmp_path, status, out, err)
    assert status == 0


@pytest.mark.parametrize(('times', 'problem'), [
    ([START_NS, START_NS + 5.0e-3], 'a bag time that is not an integer number of ns'),
    ([START_NS, -1], 'a bag time a ROS stamp cannot hold (before 1970 or after 2038)'),
    ([START_NS, 2 ** 31 * 10 ** 9], 'a bag time a ROS stamp cannot hold'),
    ([START_NS + 10, START_NS], 'bag times out of order'),
])
def test_damaged_bag_times_are_one_line(tmp_path, times, problem):
    """What a damaged sqlite3 index or record can return: rosbags passes it on unchecked."""
    with pytest.raises(conversion.BagError, match=re.escape(
            f'input bag {tmp_path} is damaged: it has {problem}')):
        conversion._check_bag_times(tmp_path, times, 0)
    assert conversion._check_bag_times(tmp_path, times[:1], 0) == times[0]
    with pytest.raises(conversion.BagError, match='out of order'):
        conversion._check_bag_times(tmp_path, times[:1], times[0] + 1)
