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
Many bags: the per-bag function convert_bag, its runners (local processes, Dask) and the table.

convert_bag(input, output_dir, options) converts one bag into output_dir/<input name> and
returns a BagResult; a bag's own failure (corrupt, absent topic, unwritable output) is returned
as its error line, never raised, so one bag cannot stop the others. An output that is already
complete is left alone unless options.force: outputs appear only through convert()'s atomic
rename, so an output directory whose metadata rosbags opens is one a run finished, and running
the same fleet again resumes it. Arguments and results pickle, for Dask. While a bag converts,
the objects of its process that are older than the conversion are frozen out of the garbage
collector's reach (see _frozen_heap): a Dask worker's heap is twice to four times the tool's;
and where the environment fixed glibc's malloc thresholds, as Dask's nanny does for its
workers, they are raised as glibc's own would rise (see _kept_array_memory).

convert_bags() runs convert_bag over many inputs: in this process (jobs=1), in worker processes
of this machine (jobs>1, forkserver-started, one bag at a time each), or on a Dask distributed
cluster (scheduler=ADDRESS or client=Client). main() is steer_tyre_bag's fleet form.
"""

from contextlib import contextmanager
import ctypes
from dataclasses import dataclass
from dataclasses import field
import gc
import glob
import multiprocessing
from multiprocessing.connection import wait
import os
from pathlib import Path
import shutil
import signal
import sys
import threading
import time
import uuid

from rosbags.rosbag2 import Reader
import yaml

from .conversion import BagError
from .conversion import convert
from .conversion import progress_bar
from .models import MODELS
from .storage import DEFAULT_COMPRESSION
from .storage import DEFAULT_COMPRESSION_MODE
from ..parameters import DEFAULTS
from ..parameters import ParameterError

PROGRAM = 'steer_tyre_bag'
# BagResult.status: the output was written now, was complete already (and kept), or is absent.
WRITTEN = 'written'
COMPLETE = 'complete'
FAILED = 'failed'
# How often the parent redraws the bar from its workers' reports, s.
POLL_S = 0.1
# A Dask scheduler's port when its address gives none.
DASK_SCHEDULER_PORT = 8786


@dataclass(frozen=True)
class BagOptions:
    """
    How each bag is converted: steer_tyre_bag's options, as convert() takes them.

    model: 'wheel' or 'axle' (--axle). values: the model's parameter values (geometry,
    frame_id, the input angle, vertical loads, tyre_wrench_timeout), e.g.
    parameters.load_parameters_file(path, namespace=..., table=...); default the wheel node's
    defaults. topic: the steering topic (default: the model's, models.Model.input_topic).
    wrench_topics: the tyre wrench topic of each wheel (default: the model's). tf_child_frame:
    also write /tf with the wheel poses and tyre contact frames to this frame (--tf).
    compression: of the chunks of mcap outputs, one of storage.COMPRESSIONS; compression_mode:
    one of storage.COMPRESSION_MODES ('file': each whole storage file). force: replace complete
    outputs too.
    """

    values: dict = field(default_factory=lambda: dict(DEFAULTS))
    topic: str | None = None
    joint: str | None = None
    storage: str = 'mcap'
    namespace: str = '/'
    wrench_topics: tuple | None = None
    tf_child_frame: str | None = None
    compression: str = DEFAULT_COMPRESSION
    compression_mode: str = DEFAULT_COMPRESSION_MODE
    force: bool = False
    model: str = 'wheel'

    @property
    def steering_topic(self):
        """Return the steering topic: topic, else the default of the model and input type."""
        return self.topic or MODELS[self.model].input_topic(self.values, self.joint)


@dataclass(frozen=True)
class BagResult:
    """
    What convert_bag did with one bag.

    status: WRITTEN, COMPLETE (the output was complete already and is kept) or FAILED (error
    says why, in one line; no output was written). read: steering messages read; written:
    output messages written (on all topics); skipped: steering messages that gave no output
    (all three 0 unless WRITTEN). seconds: wall time of the call. summary: convert()'s paragraph.
    """

    input_bag: Path
    output_bag: Path | None
    status: str
    read: int = 0
    written: int = 0
    skipped: int = 0
    seconds: float = 0.0
    error: str | None = None
    summary: str | None = None

    @property
    def failed(self):
        """Return whether the bag failed."""
        return self.status == FAILED


def output_path(input_path, output_dir):
    """Return output_dir/<name of input_path>; raises BagError if the input has no name."""
    name = Path(os.path.abspath(input_path)).name
    if not name:
        raise BagError(f'input bag {input_path} has no name to give its output')
    return Path(output_dir) / name


def is_complete(path):
    """Return whether path is a complete output: a directory whose metadata rosbags opens."""
    path = Path(path)
    if not (path / 'metadata.yaml').is_file():
        return False
    try:
        with Reader(path):
            return True
    except Exception:  # noqa: B902 rosbags raises many kinds on unreadable bags
        return False


def convert_bag(input_path, output_dir, options=None, *, progress_stream=None,
                on_progress=None):
    """
    Convert the input bag into output_dir/<input name>; return a BagResult, never raise for it.

    A complete output (is_complete) is kept unless options.force; anything else at the output
    path is replaced only with options.force, and only once the new output is complete.
    output_dir is created if missing. options: BagOptions (default: the defaults).
    progress_stream and on_progress(done, total) are convert()'s. Raises KeyboardInterrupt (and
    other BaseExceptions) only, leaving no partial output. While it converts, the process's
    older objects are out of the garbage collector's reach (_frozen_heap).
    """
    options = BagOptions() if options is None else options
    start = time.perf_counter()
    input_path = Path(input_path)
    output = None

    def result(status, **fields):
        return BagResult(input_path, output, status, seconds=time.perf_counter() - start,
                         **fields)

    try:
        output = output_path(input_path, output_dir)
        if input_path.exists() and output.resolve() == input_path.resolve():
            raise BagError(f'output bag {output} is the input bag')
        if not options.force and is_complete(output):
            return result(COMPLETE)
        if (output.exists() or output.is_symlink()) and not options.force:
            raise BagError(f'output bag {output} exists and is not a complete bag; pass --force '
                           'to replace it')
        if output.exists() and not output.is_dir():
            raise BagError(f'output bag {output} exists and is not a directory')
        output.parent.mkdir(parents=True, exist_ok=True)
        counts = {}
        with _frozen_heap(), _kept_array_memory():
            summary = convert(input_path, output, options.values, options.steering_topic,
                              options.joint, options.storage, options.namespace,
                              progress_stream, options.wrench_topics, options.tf_child_frame,
                              model=options.model, compression=options.compression,
                              compression_mode=options.compression_mode,
                              on_progress=on_progress, counts=counts)
        return result(WRITTEN, summary=summary, **counts)
    except (BagError, ParameterError) as error:
        return result(FAILED, error=str(error))
    except OSError as error:
        return result(FAILED, error=f'{error.filename or ""}: {error.strerror or error}')
    except Exception as error:  # noqa: B902 one bag's unforeseen failure must not stop the rest
        return result(FAILED, error=f'{type(error).__name__}: {_one_line(error)}')


def _one_line(error):
    return ' '.join(str(error).split()) or type(error).__name__


# Conversions under way in this process (Dask workers may run several at once, in threads) and
# whether the first of them froze the heap, which the last then unfreezes.
_conversions = 0
_froze_heap = False
_conversions_lock = threading.Lock()


@contextmanager
def _frozen_heap():
    """
    Keep the objects of this process older than the conversion out of garbage collections.

    A conversion's chunks of messages outlive the young generations, so it sets off a full
    collection every 35,000 or so input messages, and each visits every object of the process:
    about 40,000 in the tool's own process, 80,000 to 96,000 in a Dask worker (distributed,
    tornado) and more when the worker was spawned by a program that imports much (a spawned
    worker imports its host's main module again): 140,000 with matplotlib. Measured on 4 * 10^5
    inputs, the 12 full collections of a bag took 0.15 s of its 2.2 to 2.4 s of CPU in the
    tool's process, 0.45 to 0.95 s on a Dask worker; frozen, 0.03 to 0.06 s. gc.freeze() moves
    those objects to the permanent generation, which no collection visits, until the last
    conversion under way ends (gc.unfreeze()); garbage among them waits until then. A heap that
    something else froze before is left as it is.
    """
    global _conversions, _froze_heap
    with _conversions_lock:
        if not _conversions:
            _froze_heap = not gc.get_freeze_count()
        if _froze_heap:
            gc.freeze()
        _conversions += 1
    try:
        yield
    finally:
        with _conversions_lock:
            _conversions -= 1
            if not _conversions and _froze_heap:
                gc.unfreeze()


def plan(input_paths, output_dir):
    """
    Return [(input, output)] of the inputs; raises BagError before anything is converted.

    Refused: two inputs of one name (their outputs would collide), an output that is its input,
    an output directory that is not a directory.
    """
    output_dir = Path(output_dir)
    if output_dir.exists() and not output_dir.is_dir():
        raise BagError(f'output directory {output_dir} exists and is not a directory')
    tasks, seen = [], {}
    for input_path in map(Path, input_paths):
        output = output_path(input_path, output_dir)
        if output.name in seen:
            raise BagError(f'input bags {seen[output.name]} and {input_path} have the same name '
                           f'{output.name}: their outputs would both be {output}')
        seen[output.name] = input_path
        if input_path.exists() and output.resolve() == input_path.resolve():
            raise BagError(f'output bag {output} is the input bag {input_path}')
        tasks.append((input_path, output))
    return tasks


# glibc's mallopt() parameters (malloc.h), its default for both thresholds, the variables by
# which a process's environment fixes them, and the thresholds a conversion runs with: arrays up
# to 32 MiB come from the heap, and up to twice that of freed memory stays in it.
_M_TRIM_THRESHOLD, _M_MMAP_THRESHOLD = -1, -3
_GLIBC_DEFAULT_THRESHOLD = 128 * 1024
_ENVIRONMENT_THRESHOLDS = {_M_TRIM_THRESHOLD: 'MALLOC_TRIM_THRESHOLD_',
                           _M_MMAP_THRESHOLD: 'MALLOC_MMAP_THRESHOLD_'}
_CONVERSION_THRESHOLDS = {_M_MMAP_THRESHOLD: 32 * 2 ** 20, _M_TRIM_THRESHOLD: 64 * 2 ** 20}
# Conversions under way with the conversion's thresholds, which the last sets back.
_kept_conversions = 0
_kept_lock = threading.Lock()


def _environment_mallopt():
    """Return glibc's mallopt if the environment fixed this process's thresholds, else None."""
    if not any(name in os.environ for name in _ENVIRONMENT_THRESHOLDS.values()):
        return None
    try:
        return ctypes.CDLL(None).mallopt
    except (OSError, AttributeError):   # not glibc
        return None


def _environment_threshold(parameter):
    """Return the value, bytes, the environment gave a threshold (else glibc's default)."""
    try:
        return int(os.environ[_ENVIRONMENT_THRESHOLDS[parameter]])
    except (KeyError, ValueError):
        return _GLIBC_DEFAULT_THRESHOLD


@contextmanager
def _kept_array_memory():
    """
    Let the conversion's arrays reuse the heap where the environment fixed malloc's thresholds.

    glibc raises its thresholds as a process frees large blocks, so that a conversion's chunk
    arrays soon come from the heap and their pages stay mapped. Setting either threshold in the
    environment turns that off, and Dask's nanny starts every worker with
    MALLOC_TRIM_THRESHOLD_=65536 (distributed.nanny.pre-spawn-environ): every array of 128 KiB
    or more is then mapped by its allocation and unmapped when freed, and its pages are faulted
    in again each time. Measured on a bag of 4 * 10^5 inputs in a process of its own: 47,000
    page faults and 2.23 to 2.40 s of CPU; with that environment, 227,000 and 2.75 to 3.37 s.
    Where the environment fixed a threshold (on glibc), the first conversion under way sets
    both to what glibc's own would rise to and the last sets them back to the environment's
    (or glibc's default); elsewhere this does nothing.
    """
    global _kept_conversions
    mallopt = _environment_mallopt()
    if mallopt is None:
        yield
        return
    with _kept_lock:
        if not _kept_conversions:
            for parameter, value in _CONVERSION_THRESHOLDS.items():
                mallopt(parameter, value)
        _kept_conversions += 1
    try:
        yield
    finally:
        with _kept_lock:
            _kept_conversions -= 1
            if not _kept_conversions:
                for parameter in _CONVERSION_THRESHOLDS:
                    mallopt(parameter, _environment_threshold(parameter))


def _failed(input_path, output_dir, error, seconds=0.0):
    """Return the BagResult of a bag whose convert_bag did not return."""
    try:
        output = output_path(input_path, output_dir)
    except BagError:
        output = None
    return BagResult(Path(input_path), output, FAILED, seconds=seconds, error=error)


def _planned_messages(input_path, topics):
    """Return the messages on topics that input_path's metadata.yaml counts, 0 if unreadable."""
    try:
        with open(Path(input_path) / 'metadata.yaml', encoding='utf-8') as stream:
            information = yaml.safe_load(stream)['rosbag2_bagfile_information']
        return sum(int(entry['message_count'])
                   for entry in information['topics_with_message_count']
                   if entry['topic_metadata']['name'] in topics)
    except Exception:  # noqa: B902 a bag that cannot be counted is counted as empty
        return 0


class _FleetBar:
    """One tqdm bar over all bags: messages done of messages to do, and bags done."""

    def __init__(self, inputs, output_dir, options, stream):
        enabled = stream is not None and stream.isatty()
        topics = {options.steering_topic, *(options.wrench_topics
                                            or MODELS[options.model].wrench_topics)}
        # Counted only for a bar: it reads every input's (and output's) metadata.
        self._totals = [
            0 if not enabled or (not options.force and is_complete(
                output_path(input_path, output_dir)))
            else _planned_messages(input_path, topics) for input_path in inputs]
        self._done = [0] * len(inputs)
        self._finished = 0
        self._bar = progress_bar(sum(self._totals), stream, desc=self._description())

    def _description(self):
        return f'{self._finished}/{len(self._done)} bags'

    def update(self, index, done):
        """Take that bag index has done messages of its own."""
        done = min(done, self._totals[index])
        self._bar.update(done - self._done[index])
        self._done[index] = done

    def finish(self, index):
        """Take that bag index is done, whatever it read."""
        self._finished += 1
        self._bar.set_description_str(self._description(), refresh=False)
        self.update(index, self._totals[index])

    def close(self):
        self._bar.close()


def convert_bags(input_paths, output_dir, options=None, *, jobs=None, scheduler=None,
                 client=None, progress_stream=None, on_result=None):
    """
    Run convert_bag over the inputs; return their BagResults in input order.

    jobs: processes on this machine (default: its cores; 1: this process). scheduler: the
    address of a Dask distributed scheduler, or client: a distributed.Client, to run on its
    workers instead (inputs and output_dir on storage they share, at the same paths; the
    package installed on them). progress_stream: where one bar over all bags is drawn when it is
    a terminal. on_result(result): called as each bag ends. Raises BagError before converting
    anything (see plan) and KeyboardInterrupt, after the bags under way stopped and left no
    partial output (on Dask: were cancelled, or finish on their own). With jobs > 1 the
    workers' forkserver imports the main module, as multiprocessing does: call from under
    ``if __name__ == '__main__':`` in a script.
    """
    options = BagOptions() if options is None else options
    inputs = [Path(os.path.abspath(path)) for path in input_paths]
    output_dir = Path(os.path.abspath(output_dir))
    plan(inputs, output_dir)
    if jobs is None:
        jobs = len(os.sched_getaffinity(0)) if hasattr(os, 'sched_getaffinity') else (
            os.cpu_count() or 1)
    if jobs < 1:
        raise BagError(f'jobs must be at least 1, not {jobs}')
    dask = scheduler is not None or client is not None
    if not dask:
        output_dir.mkdir(parents=True, exist_ok=True)
    results = [None] * len(inputs)
    bar = _FleetBar(inputs, output_dir, options, progress_stream)
    if dask:
        runner = _run_dask(inputs, output_dir, options, scheduler, client)
    elif jobs == 1 or len(inputs) == 1:
        runner = _run_here(inputs, output_dir, options, bar)
    else:
        runner = _run_processes(inputs, output_dir, options, min(jobs, len(inputs)), bar)
    try:
        for index, result in runner:
            results[index] = result
            bar.finish(index)
            if on_result is not None:
                on_result(result)
    finally:
        runner.close()
        bar.close()
    return results


def _run_here(inputs, output_dir, options, bar):
    """Yield (index, result) of each bag, converted in this process."""
    for index, input_path in enumerate(inputs):
        yield index, convert_bag(input_path, output_dir, options, on_progress=(
            lambda done, total, index=index: bar.update(index, done)))


# --- Worker processes on this machine ---------------------------------------------------------

def _worker_main(connection):
    """
    Convert the bags the parent sends over connection, one at a time, until it sends None.

    Reports ('progress', index, done) per chunk and ('result', index, BagResult). SIGINT is the
    parent's to handle; SIGTERM (the parent stopping the run) interrupts the bag under way, whose
    scratch directory convert() removes, and ends the worker quietly.
    """
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, _raise_keyboard_interrupt)
    try:
        while True:
            task = connection.recv()
            if task is None:
                return
            index, input_path, output_dir, options = task
            result = convert_bag(input_path, output_dir, options, on_progress=(
                lambda done, total: connection.send(('progress', index, done))))
            connection.send(('result', index, result))
    except (KeyboardInterrupt, EOFError, BrokenPipeError):
        return  # stopped by the parent, or the parent is gone


def _raise_keyboard_interrupt(signum, frame):
    raise KeyboardInterrupt


class _Worker:
    """A worker process, its end of the connection and the bag it converts (or None)."""

    def __init__(self, context):
        self.connection, child = context.Pipe()
        self.process = context.Process(target=_worker_main, args=(child,), daemon=True,
                                       name='steer_tyre_bag worker')
        self.process.start()
        child.close()
        self.index = self.started = None


def _context():
    """
    Return the multiprocessing context of the workers: forkserver, this module preloaded.

    The server imports numpy and rosbags once and forks each worker from that state, so a
    worker starts in milliseconds, and none inherits this process's threads (tqdm's monitor)
    as a plain fork would.
    """
    context = multiprocessing.get_context('forkserver')
    context.set_forkserver_preload([__name__])
    return context


def _run_processes(inputs, output_dir, options, jobs, bar):
    """
    Yield (index, result) of each bag, converted by jobs worker processes.

    A worker that dies (killed, out of memory) fails its bag only: what it left of its scratch
    directory is removed and a new worker takes the next bag.
    """
    context = _context()
    waiting = list(range(len(inputs)))[::-1]
    workers = []

    def start_worker():
        worker = _Worker(context)
        workers.append(worker)
        assign(worker)

    def assign(worker):
        worker.index, worker.started = waiting.pop(), time.perf_counter()
        worker.connection.send((worker.index, inputs[worker.index], output_dir, options))

    try:
        for _ in range(jobs):
            start_worker()
        while workers:
            ready = set(wait([worker.connection for worker in workers]
                             + [worker.process.sentinel for worker in workers], POLL_S))
            for worker in list(workers):
                result, closed = None, False
                while worker.connection in ready and result is None and not closed:
                    try:
                        if not worker.connection.poll():
                            break
                        kind, index, value = worker.connection.recv()
                    except (EOFError, OSError):
                        closed = True
                        break
                    if kind == 'progress':
                        bar.update(index, value)
                    else:
                        result = value
                index = worker.index
                if closed or worker.process.sentinel in ready:
                    worker.process.join()
                    workers.remove(worker)
                    worker.connection.close()
                    if result is None:
                        _remove_scratch(output_dir, inputs[index], worker.process.pid)
                        result = _failed(inputs[index], output_dir,
                                         'the worker process converting it died ('
                                         f'{_exit_reason(worker.process.exitcode)})',
                                         time.perf_counter() - worker.started)
                    if waiting:
                        start_worker()
                elif result is None:
                    continue
                elif waiting:
                    assign(worker)
                else:
                    worker.index = None
                    worker.connection.send(None)
                    workers.remove(worker)
                    worker.process.join()
                    worker.connection.close()
                yield index, result
    finally:
        _stop(workers)


def _exit_reason(exitcode):
    if exitcode is not None and exitcode < 0:
        return f'signal {signal.Signals(-exitcode).name}'
    return f'exit status {exitcode}'


def _remove_scratch(output_dir, input_path, pid):
    """Remove what a dead worker of pid left of convert()'s scratch directory for input_path."""
    name = glob.escape(Path(input_path).name)
    for scratch in Path(output_dir).glob(f'.{name}.{pid}.*'):
        shutil.rmtree(scratch, ignore_errors=True)


def _stop(workers):
    """
    End the workers still converting: SIGTERM stops them, their scratch directory removed.

    Further SIGINT and SIGTERM are ignored until they have exited.
    """
    previous = {signum: signal.signal(signum, signal.SIG_IGN)
                for signum in (signal.SIGINT, signal.SIGTERM)}
    try:
        for worker in workers:
            worker.process.terminate()
        for worker in workers:
            worker.process.join()
            worker.connection.close()
    finally:
        for signum, handler in previous.items():
            signal.signal(signum, handler)


# --- Dask -------------------------------------------------------------------------------------

def _run_dask(inputs, output_dir, options, scheduler, client):
    """Yield (index, result) of each bag, converted by the workers of a Dask cluster."""
    try:
        import distributed
    except ImportError:
        raise BagError('--scheduler needs dask and distributed: pip install '
                       "'steer_tyre_kinematics[cluster]'") from None
    from distributed.comm.addressing import parse_address
    from distributed.comm.addressing import parse_host_port
    from distributed.comm.registry import get_backend
    own_client = client is None
    if own_client:
        try:
            # Checked first: Client refuses an unknown scheme or an address it cannot reach
            # this way, then hangs a minute deleting itself.
            scheme, location = parse_address(scheduler)
            get_backend(scheme)
            if scheme != 'tcp':
                raise ValueError(f'{scheme}:// needs settings that steer_tyre_bag does not '
                                 "take: give the scheduler's tcp:// address")
            if not parse_host_port(location, DASK_SCHEDULER_PORT)[0]:
                raise ValueError('the address names no host')
            client = distributed.Client(scheduler, set_as_default=False)
        except (OSError, ValueError, TypeError) as error:
            raise BagError(f'cannot connect to the Dask scheduler {scheduler}: '
                           f'{_one_line(error)}') from None
    run = uuid.uuid4().hex[:8]
    futures = []
    try:
        futures = client.map(convert_bag, inputs, [output_dir] * len(inputs),
                             [options] * len(inputs), pure=False,
                             key=[f'steer_tyre_bag-{run}-{index}' for index in
                                  range(len(inputs))])
        index_of = {future.key: index for index, future in enumerate(futures)}
        for future in distributed.as_completed(futures, loop=client.loop):
            index = index_of[future.key]
            try:
                result = future.result()
            except Exception as error:  # noqa: B902 a lost worker, a task Dask gave up on
                result = _failed(inputs[index], output_dir,
                                 f'the Dask task failed: {type(error).__name__}: '
                                 f'{_one_line(error)}')
            yield index, result
    finally:
        if futures:
            client.cancel([future for future in futures if not future.done()])
        if own_client:
            client.close()


# --- The command line -------------------------------------------------------------------------

COLUMNS = ('bag', 'status', 'read', 'written', 'skipped', 'seconds', 'error')


def table(results, wall_seconds):
    """Return the summary table: a row per bag, in input order, and a total line."""
    rows = [COLUMNS]
    for result in results:
        counted = result.status == WRITTEN
        rows.append((result.input_bag.name, result.status,
                     *(f'{number:,}' if counted else '-'
                       for number in (result.read, result.written, result.skipped)),
                     f'{result.seconds:.2f}', result.error or ''))
    statuses = [result.status for result in results]
    read = sum(result.read for result in results)
    rate = (f', {read / wall_seconds:,.0f} messages read per second'
            if read and wall_seconds > 0 else '')
    rows.append(('total', '', f'{read:,}', f'{sum(result.written for result in results):,}',
                 f'{sum(result.skipped for result in results):,}', f'{wall_seconds:.2f}',
                 f'{len(results)} bags: ' + ', '.join(
                     f'{statuses.count(status)} {status}' for status in (WRITTEN, COMPLETE, FAILED)
                     if status in statuses) + f'; {wall_seconds:.2f} s of wall time{rate}'))
    widths = [max(len(row[column]) for row in rows) for column in range(len(COLUMNS) - 1)]
    right = {'read', 'written', 'skipped', 'seconds'}
    lines = []
    for row in rows:
        cells = [cell.rjust(width) if name in right else cell.ljust(width)
                 for cell, width, name in zip(row, widths, COLUMNS)]
        lines.append('  '.join(cells + [row[-1]]).rstrip())
    return '\n'.join(lines)


def main(arguments, values, topic, model, wrench_topics):
    """
    Run steer_tyre_bag's fleet form; return the exit status (0, 1 if a bag failed, 130).

    arguments: the parsed command line (bags, output_dir, jobs, scheduler and the conversion
    options); values: the model's parameter values; topic: the steering topic; model: 'wheel'
    or 'axle'; wrench_topics: per wheel, or None for the model's. Raises BagError before
    converting anything.
    """
    options = BagOptions(values=values, topic=topic, joint=arguments.joint,
                         storage=arguments.storage, namespace=arguments.namespace,
                         wrench_topics=wrench_topics, tf_child_frame=arguments.tf,
                         compression=arguments.compression,
                         compression_mode=arguments.compression_mode, force=arguments.force,
                         model=model)
    written = []
    start = time.perf_counter()
    try:
        results = convert_bags(arguments.bags, arguments.output_dir, options,
                               jobs=arguments.jobs, scheduler=arguments.scheduler,
                               progress_stream=sys.stderr,
                               on_result=lambda result: written.append(result.status == WRITTEN))
    except KeyboardInterrupt:
        print(f'{PROGRAM}: interrupted after writing {sum(written)} of {len(arguments.bags)} '
              'bags; no partial output is left (run the same command again to resume)',
              file=sys.stderr)
        return 130
    print(table(results, time.perf_counter() - start))
    failed = sum(result.failed for result in results)
    if failed:
        print(f'{PROGRAM}: error: {failed} of {len(results)} bags failed (see the table)',
              file=sys.stderr)
        return 1
    return 0
