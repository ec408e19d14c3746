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
The conversion: steering messages of an input bag in, the node's outputs out, in bulk.

convert() reads the steering angle (std_msgs/msg/Float64, one joint's position in
sensor_msgs/msg/JointState, or drive.steering_angle of ackermann_msgs/msg/AckermannDriveStamped)
and the tyre wrenches (geometry_msgs/msg/WrenchStamped, one topic per wheel) if the bag has
them, skips what the node would ignore and counts why, solves a chunk of angles at a time with
the vectorised core of its model (models.WheelModel: kinematics.solve, the outputs of
interface.OUTPUTS; models.AxleModel: axle.solve_axle, those of interface.AXLE_OUTPUTS), encodes
every output as whole arrays of CDR and writes them through storage.BulkWriter, at the input's
bag times, into a staging directory renamed into place once complete. A run first removes the
staging directories that killed runs left beside the same output (see _remove_dead_scratch).
"""

from collections import Counter
import fcntl
import math
import os
import re
import shutil
import uuid

import numpy as np
from rosbags.interfaces import Qos
from rosbags.interfaces import QosDurability
from rosbags.interfaces import QosHistory
from rosbags.interfaces import QosLiveliness
from rosbags.interfaces import QosReliability
from rosbags.interfaces import QosTime
from rosbags.rosbag2 import Reader

from .cdr import cdr_tf_message
from .cdr import decode_float64
from .cdr import ENCODERS
from .cdr import TYPESTORE
from .models import MODELS
from .models import SIDE_PLACEHOLDER
from .reading import message_blocks
from .storage import BulkWriter
from .storage import DEFAULT_COMPRESSION
from .storage import DEFAULT_COMPRESSION_MODE
from .storage import STORAGES
from ..interface import ACKERMANN_TYPE
from ..interface import JOINT_STATES_TYPE
from ..interface import OUTPUT_QOS_DEPTH
from ..interface import quantity_indices
from ..interface import STEERING_ANGLE_TYPE
from ..interface import TF_QOS_DEPTH
from ..interface import TF_TOPIC
from ..interface import TF_TYPE
from ..interface import TYRE_WRENCH_TYPE
from ..tf_frames import frames_problem
from ..tf_frames import wheel_frames
from ..tf_frames import wheel_transforms
from ..wire import decode_ackermann_drive_stamped

# Input messages solved and written together; bounds the memory used.
CHUNK_MESSAGES = 10_000
NANOSECONDS_PER_SECOND = 1_000_000_000

# rosbag2 records an infinite QoS duration as the largest rmw_time_t.
INFINITE_DURATION = QosTime(9223372036, 854775807)
OUTPUT_QOS = Qos(QosHistory.KEEP_LAST, OUTPUT_QOS_DEPTH, QosReliability.RELIABLE,
                 QosDurability.VOLATILE, INFINITE_DURATION, INFINITE_DURATION,
                 QosLiveliness.AUTOMATIC, INFINITE_DURATION, False)
# As the node offers /tf (tf2_ros's TransformBroadcaster's reliability and durability), so as
# ros2 bag record records it.
TF_QOS = Qos(QosHistory.KEEP_LAST, TF_QOS_DEPTH, QosReliability.RELIABLE,
             QosDurability.VOLATILE, INFINITE_DURATION, INFINITE_DURATION,
             QosLiveliness.AUTOMATIC, INFINITE_DURATION, False)

# Why an input message gives no output, in the node's order of checks.
SKIP_UNDECODABLE = 'not decodable as CDR'
SKIP_LENGTH_MISMATCH = 'name/position length mismatch'
SKIP_JOINT_ABSENT = 'joint absent'
SKIP_NON_FINITE = 'non-finite steering angle'
# Why a tyre wrench is ignored, in the node's order of checks.
IGNORE_UNDECODABLE = 'not decodable as CDR'
IGNORE_FRAME = 'in another frame'
IGNORE_NON_FINITE = 'non-finite'


class BagError(Exception):
    """A bag or an argument the tool cannot use; the message is one line."""


def output_topics(namespace, outputs=MODELS['wheel'].outputs):
    """Return {topic: type} of outputs under namespace ('/' or '/front_left')."""
    prefix = '/' + namespace.strip('/') if namespace.strip('/') else ''
    return {f'{prefix}/{output.topic}': output.msgtype for output in outputs}


class _NoBar:
    """What progress_bar returns off a terminal: tqdm's calls, doing nothing."""

    def __enter__(self):
        return self

    def __exit__(self, *exception):
        return False

    def update(self, count=1):
        pass

    def set_description_str(self, description, refresh=True):
        pass

    def close(self):
        pass


def progress_bar(total, stream, **options):
    """
    Return a tqdm bar of total input messages on stream if it is a terminal, else a _NoBar.

    A terminal that reports no size (a new pseudo-terminal) counts as 80 by 24, where tqdm would
    draw nothing. options go to tqdm. Off a terminal tqdm is not even imported: it would create
    a multiprocessing lock, which a worker process killed while holding it would leak.
    """
    if stream is None or not stream.isatty():
        return _NoBar()
    from tqdm import tqdm
    try:
        size = os.get_terminal_size(stream.fileno())
    except (AttributeError, OSError, ValueError):
        size = os.terminal_size((0, 0))
    return tqdm(total=total, file=stream, unit='msg', ncols=size.columns or 80,
                nrows=size.lines or 24, **options)


class _Steering:
    """
    Decodes chunks of input messages of type msgtype into the model's solved angles and stamps.

    The model (models.Model) turns the input angles into the angles it solves (psi into delta,
    psi_b into theta); those it cannot reach are skipped and counted as model.unreachable.
    joint: the joint of JointState input.
    """

    def __init__(self, msgtype, joint, model):
        self.msgtype = msgtype
        self.joint = joint
        self.model = model
        self.skipped = Counter()

    def decode(self, timestamps, raws):
        """
        Return (keep, delta, sec, nanosec) of a chunk of messages at bag times timestamps, ns.

        keep: which messages give outputs; delta: their solved angles, rad; sec, nanosec: their
        output header stamps (the JointState or AckermannDriveStamped stamp when non-zero, else
        the bag time).
        """
        sec = timestamps // NANOSECONDS_PER_SECOND
        nanosec = timestamps % NANOSECONDS_PER_SECOND
        if self.msgtype == STEERING_ANGLE_TYPE:
            delta, decodable = decode_float64(raws)
            self.skipped[SKIP_UNDECODABLE] += int(np.count_nonzero(~decodable))
        else:
            delta = np.full(len(raws), math.nan)
            decodable = np.zeros(len(raws), dtype=bool)
            decode = (self._decode_joint_state if self.msgtype == JOINT_STATES_TYPE
                      else self._decode_ackermann)
            for index, raw in enumerate(raws):
                stamp = decode(raw, delta, index)
                if stamp is not None:
                    decodable[index] = True
                    if stamp != (0, 0):
                        sec[index], nanosec[index] = stamp
        finite = np.isfinite(delta)
        self.skipped[SKIP_NON_FINITE] += int(np.count_nonzero(decodable & ~finite))
        if self.model.unreachable is not None:
            delta = self.model.solve_inputs(delta)
            reached = np.isfinite(delta)
            self.skipped[self.model.unreachable] += int(
                np.count_nonzero(decodable & finite & ~reached))
            finite &= reached
        keep = decodable & finite
        return keep, delta[keep], sec[keep], nanosec[keep]

    def _decode_joint_state(self, raw, delta, index):
        """Store the joint's position in delta[index]; return the stamp or None if skipped."""
        try:
            message = TYPESTORE.deserialize_cdr(raw, JOINT_STATES_TYPE)
        except Exception:  # noqa: B902 rosbags raises any error on malformed bytes
            self.skipped[SKIP_UNDECODABLE] += 1
            return None
        if len(message.name) != len(message.position):
            self.skipped[SKIP_LENGTH_MISMATCH] += 1
            return None
        if self.joint not in message.name:
            self.skipped[SKIP_JOINT_ABSENT] += 1
            return None
        delta[index] = message.position[message.name.index(self.joint)]
        return (message.header.stamp.sec, message.header.stamp.nanosec)

    def _decode_ackermann(self, raw, delta, index):
        """Store drive.steering_angle in delta[index]; return the stamp or None if skipped."""
        decoded = decode_ackermann_drive_stamped(raw)
        if decoded is None:
            self.skipped[SKIP_UNDECODABLE] += 1
            return None
        sec, nanosec, delta[index] = decoded
        return (sec, nanosec)


class _TyreWrenches:
    """
    The tyre wrenches of one wheel, applied to the steering messages by bag time as the node does.

    A wrench applies to the steering messages at its bag time and after, until one more recent
    replaces it or it is older than the timeout (0: never); else the static vertical load.
    """

    def __init__(self, topic, frame_id, timeout_s, vertical_load):
        self.topic = topic
        self.frame_id = frame_id
        self.timeout_ns = round(timeout_s * NANOSECONDS_PER_SECOND)
        self.vertical_load = vertical_load
        self.static_force = np.array([0.0, 0.0, vertical_load])
        self.applied = 0
        self.ignored = Counter()
        # Bag times (ns), forces (N) and couples (N m) of the valid wrenches of this chunk, after
        # the last valid one of the chunks before.
        self._times, self._forces, self._torques = [], [], []

    def add(self, timestamp, raw):
        """Take the wrench message raw at bag time timestamp, ns, or count why it is ignored."""
        try:
            message = TYPESTORE.deserialize_cdr(raw, TYRE_WRENCH_TYPE)
        except Exception:  # noqa: B902 rosbags raises any error on malformed bytes
            self.ignored[IGNORE_UNDECODABLE] += 1
            return
        if message.header.frame_id not in ('', self.frame_id):
            self.ignored[IGNORE_FRAME] += 1
            return
        force, torque = message.wrench.force, message.wrench.torque
        force, torque = (force.x, force.y, force.z), (torque.x, torque.y, torque.z)
        if not all(map(math.isfinite, force + torque)):
            self.ignored[IGNORE_NON_FINITE] += 1
            return
        self.applied += 1
        self._times.append(timestamp)
        self._forces.append(force)
        self._torques.append(torque)

    def in_force(self, timestamps):
        """Return (forces, torques), (n, 3), in force at bag times timestamps (ns, (n,))."""
        forces = np.broadcast_to(self.static_force, (len(timestamps), 3)).copy()
        torques = np.zeros((len(timestamps), 3))
        if self._times:
            times = np.array(self._times, dtype=np.int64)
            latest = np.searchsorted(times, timestamps, side='right') - 1
            valid = latest >= 0
            if self.timeout_ns:
                valid &= timestamps - times[np.maximum(latest, 0)] <= self.timeout_ns
            forces[valid] = np.array(self._forces)[latest[valid]]
            torques[valid] = np.array(self._torques)[latest[valid]]
            del self._times[:-1], self._forces[:-1], self._torques[:-1]
        return forces, torques


def _open_input(path, topic, expected_types):
    """
    Open the input bag; return (reader, connections of topic, their type). Raises BagError.

    The topic's connections must all have one of expected_types.
    """
    if not path.exists():
        raise BagError(f'input bag {path} does not exist')
    try:
        reader = Reader(path)
        reader.open()
    except Exception as error:  # noqa: B902 rosbags raises many kinds on unreadable bags
        raise BagError(f'cannot read input bag {path}: {_one_line(error)}') from None
    for connection in reader.connections:
        # rosbags takes these from metadata.yaml as they are, of any YAML type.
        if not (type(connection.topic) is str and type(connection.msgtype) is str
                and type(connection.msgcount) is int and connection.msgcount >= 0):
            reader.close()
            raise BagError(f'cannot read input bag {path}: its metadata gives a topic of name '
                           f'{connection.topic!r}, type {connection.msgtype!r} and message count '
                           f'{connection.msgcount!r}')
    connections = [connection for connection in reader.connections if connection.topic == topic]
    topics = ', '.join(sorted({connection.topic for connection in reader.connections})) or 'none'
    types = sorted({connection.msgtype for connection in connections})
    wrong = [msgtype for msgtype in types if msgtype not in expected_types]
    ackermann = sorted({c.topic for c in reader.connections if c.msgtype == ACKERMANN_TYPE})
    if not connections or wrong or len(types) > 1:
        reader.close()
    if not connections:
        hint = (f'; --topic {ackermann[0]} reads its {ACKERMANN_TYPE}' if ackermann
                and ACKERMANN_TYPE in expected_types else '')
        raise BagError(f'input bag {path} has no topic {topic} (its topics: {topics}){hint}')
    if wrong:
        hint = (' (use --joint NAME for JointState input)' if JOINT_STATES_TYPE in wrong
                else '')
        raise BagError(f'topic {topic} in {path} has type {", ".join(wrong)}, '
                       f'expected {" or ".join(expected_types)}{hint}')
    if len(types) > 1:
        raise BagError(f'topic {topic} in {path} has several types: {", ".join(types)}')
    return reader, connections, types[0]


# Bag times a header stamp can carry: builtin_interfaces/msg/Time has int32 seconds.
LATEST_STAMP_NS = 2 ** 31 * NANOSECONDS_PER_SECOND


def _check_bag_times(path, timestamps, previous):
    """
    Return the last of the bag times timestamps (of a MessageBlock), after previous.

    Raises BagError if one is not an integer in [previous, LATEST_STAMP_NS), ns: a bag whose
    storage was damaged (sqlite3 returns what its pages hold, in its index's order).
    """
    times = np.array(timestamps)
    problem = None
    if times.dtype != np.int64 and not all(type(time) is int for time in times.tolist()):
        problem = 'a bag time that is not an integer number of ns'
    elif times.min() < 0 or times.max() >= LATEST_STAMP_NS:
        problem = 'a bag time a ROS stamp cannot hold (before 1970 or after 2038)'
    elif times[0] < previous or np.any(np.diff(times) < 0):
        problem = 'bag times out of order'
    if problem:
        raise BagError(f'input bag {path} is damaged: it has {problem}')
    return int(times[-1])


def _one_line(error):
    return ' '.join(str(error).split()) or type(error).__name__


def _tf_frames(model, frame_id, tf_child_frame):
    """
    Return the (parent, child) frames of --tf: tf_frames.wheel_frames of each wheel of model.

    Raises BagError unless tf2 takes each wheel's (tf_frames.frames_problem) and the wheels'
    child frames differ. model: a models.Model class.
    """
    child_frame_ids = model.tf_child_frames(tf_child_frame)
    for child_frame_id in child_frame_ids:
        problem = frames_problem(frame_id, child_frame_id, '--tf')
        if problem:
            raise BagError(problem)
    if len(set(child_frame_ids)) < len(child_frame_ids):
        raise BagError(f'--tf {tf_child_frame!r} names every wheel the same: put '
                       f'{SIDE_PLACEHOLDER} in it for the side (e.g. {SIDE_PLACEHOLDER}_wheel '
                       'gives left_wheel and right_wheel)')
    return [frames for child_frame_id in child_frame_ids
            for frames in wheel_frames(frame_id, child_frame_id)]


def _open_wrenches(input_path, reader, model, wrench_topics):
    """Return a _TyreWrenches per wheel of the model and the input's connections of them."""
    wrenches = [_TyreWrenches(topic, model.frame_id, model.tyre_wrench_timeout, load)
                for topic, load in zip(wrench_topics, model.vertical_loads, strict=True)]
    connections = [c for c in reader.connections if c.topic in wrench_topics]
    for topic in wrench_topics:
        wrong = sorted({c.msgtype for c in connections
                        if c.topic == topic and c.msgtype != TYRE_WRENCH_TYPE})
        if wrong:
            raise BagError(f'topic {topic} in {input_path} has type {", ".join(wrong)}, '
                           f'expected {TYRE_WRENCH_TYPE}')
    return wrenches, connections


def convert(input_path, output_path, values, topic, joint, storage, namespace, progress_stream,
            wrench_topics=None, tf_child_frame=None, *, model='wheel',
            compression=DEFAULT_COMPRESSION, compression_mode=DEFAULT_COMPRESSION_MODE,
            on_progress=None, counts=None):
    """
    Write the output bag of the input bag; return the summary paragraph.

    model: a key of models.MODELS, 'wheel' or 'axle'. values: its parameter values (geometry,
    frame_id, the input angle, the vertical loads, tyre_wrench_timeout). wrench_topics: the
    topics of each wheel's tyre wrenches, if the bag has them (None: the model's defaults,
    /tyre_wrench, or /left/tyre_wrench and /right/tyre_wrench). The output is written in a
    temporary sibling directory and moved to output_path only once complete; an existing
    output_path is replaced then. Raises BagError, and ParameterError for invalid values.

    tf_child_frame: if not None, also write TF_TOPIC, per input the transforms of
    tf_frames.wheel_frames(frame_id, tf_child_frame) of each wheel: the wheel pose and the tyre
    contact frame, stamped and timed as the outputs; the axle's two wheels' four in one message,
    {side} in tf_child_frame replaced by left and right.

    topic: the steering topic, of std_msgs/msg/Float64 or AckermannDriveStamped
    (drive.steering_angle: the wheel's road-wheel angle psi whatever values' input_angle, the
    axle's bicycle angle psi_b whatever values' input), or of sensor_msgs/msg/JointState when
    joint is given.

    compression: of the chunks of an mcap output, one of storage.COMPRESSIONS; compression_mode:
    one of storage.COMPRESSION_MODES, 'file' for the whole storage file compressed with zstd.

    progress_stream: where a tqdm bar is drawn when it is a terminal (None: nowhere).
    on_progress(done, total): called after each chunk with the input messages read so far and
    in all. counts: a dict to fill, when complete, with read (steering messages read), written
    (output messages written) and skipped (steering messages that gave no output).
    """
    model_class = MODELS[model]
    frame_id = values['frame_id']
    if tf_child_frame is not None:
        tf_frames = _tf_frames(model_class, frame_id, tf_child_frame)
    expected_types = (STEERING_ANGLE_TYPE, ACKERMANN_TYPE) if joint is None \
        else (JOINT_STATES_TYPE,)
    reader, connections, msgtype = _open_input(input_path, topic, expected_types)
    try:
        model = model_class(values, joint, msgtype)
        wrench_topics = model.wrench_topics if wrench_topics is None else tuple(wrench_topics)
        wrenches, wrench_connections = _open_wrenches(input_path, reader, model, wrench_topics)
    except BaseException:
        reader.close()
        raise
    # Per topic, the wheels' tyre wrenches it gives (both wheels', if both read one topic).
    wrenches_of = {}
    for wrench in wrenches:
        wrenches_of.setdefault(wrench.topic, []).append(wrench)
    total = sum(connection.msgcount for connection in connections + wrench_connections)
    steering = _Steering(msgtype, joint, model)
    output_indices = [quantity_indices(output, model.quantities) for output in model.outputs]
    read = written = done = 0
    first_time = last_time = None
    latest_time = 0
    # Named before it exists, so that an interrupt at any point leaves nothing behind.
    scratch = output_path.parent / f'.{output_path.name}.{os.getpid()}.{uuid.uuid4().hex[:8]}'
    # Every name in scratch differs from the output's, which may be any name ('replaced' too).
    staged, replaced = scratch / output_path.name, scratch / (output_path.name + REPLACED_SUFFIX)
    lock = None
    try:
        _remove_dead_scratch(output_path)
        scratch.mkdir(mode=0o700)
        lock = _lock_scratch(scratch, output_path.name)
        with progress_bar(total, progress_stream) as progress, \
                BulkWriter(staged, version=9, storage_plugin=STORAGES[storage],
                           compression=compression,
                           compression_mode=compression_mode) as writer:
            connections_out = [writer.add_connection(name, output_type, typestore=TYPESTORE,
                                                     offered_qos_profiles=[OUTPUT_QOS])
                               for name, output_type in output_topics(namespace,
                                                                      model.outputs).items()]
            if tf_child_frame is not None:
                tf_connection = writer.add_connection(TF_TOPIC, TF_TYPE, typestore=TYPESTORE,
                                                      offered_qos_profiles=[TF_QOS])
            read_connections = connections + wrench_connections
            # Per read connection, the tyre wrenches its messages are, none for steering ones.
            wrench_of = [wrenches_of.get(connection.topic, ()) for connection in read_connections]
            is_wrench = np.array([bool(wheels) for wheels in wrench_of])
            blocks = message_blocks(reader, read_connections, CHUNK_MESSAGES)
            while True:
                try:
                    block = next(blocks, None)
                except Exception as error:  # noqa: B902 as in _open_input
                    raise BagError(f'cannot read input bag {input_path}: '
                                   f'{_one_line(error)}') from None
                if block is None:
                    break
                latest_time = _check_bag_times(input_path, block.timestamps, latest_time)
                done += len(block.raws)
                progress.update(len(block.raws))
                if on_progress is not None:
                    on_progress(done, total)
                timestamps, raws = np.asarray(block.timestamps, dtype=np.int64), block.raws
                wrench_messages = is_wrench[block.connections]
                if wrench_messages.any():
                    for index in np.flatnonzero(wrench_messages).tolist():
                        for wrench in wrench_of[block.connections[index]]:
                            wrench.add(int(timestamps[index]), raws[index])
                    steering_messages = np.flatnonzero(~wrench_messages)
                    timestamps = timestamps[steering_messages]
                    raws = [raws[index] for index in steering_messages.tolist()]
                if not raws:
                    continue
                read += len(raws)
                first_time = int(timestamps[0]) if first_time is None else first_time
                last_time = int(timestamps[-1])
                keep, delta, sec, nanosec = steering.decode(timestamps, raws)
                state = model.solve(delta)
                quantities = model.quantity_values(state, [
                    wrench.in_force(timestamps[keep]) for wrench in wrenches])
                columns = [
                    (connection, ENCODERS[output.msgtype](
                        sec, nanosec, frame_id, *(quantities[index] for index in indices)))
                    for connection, output, indices in zip(
                        connections_out, model.outputs, output_indices, strict=True)]
                if tf_child_frame is not None:
                    columns.append((tf_connection, cdr_tf_message(
                        sec, nanosec, tf_frames, [
                            transform for wheel in model.wheel_states(state)
                            for transform in wheel_transforms(wheel)])))
                writer.write_rows(timestamps[keep], columns)
                written += len(delta)
        if output_path.exists():
            os.rename(output_path, replaced)
        os.rename(staged, output_path)
    finally:
        reader.close()
        if replaced.exists() and not output_path.exists():
            os.rename(replaced, output_path)  # interrupted between the two renames
        shutil.rmtree(scratch, ignore_errors=True)
        if lock is not None:
            lock.close()
    summary = _summary(input_path, output_path, topic, read, written, steering.skipped,
                       storage, namespace, first_time, last_time, model.outputs)
    if msgtype == ACKERMANN_TYPE:
        summary += (f' {topic} is {ACKERMANN_TYPE}: its drive.steering_angle is '
                    f'{model.ackermann_angle}.')
    for wrench in wrenches:
        if any(connection.topic == wrench.topic for connection in wrench_connections):
            summary += ' ' + _wrench_summary(wrench, model.tyre_wrench_timeout)
    if tf_child_frame is not None:
        transforms = ', and '.join(
            f'from {wheel[0]!r} to {wheel[1]!r} (the wheel pose) and from {contact[0]!r} to '
            f'{contact[1]!r} (the tyre contact frame)'
            for wheel, contact in zip(tf_frames[::2], tf_frames[1::2]))
        summary += (f' Also wrote {written} on {TF_TOPIC} ({TF_TYPE}), each the transforms '
                    f'{transforms}.')
    if counts is not None:
        counts.update(read=read,
                      written=(len(model.outputs) + (tf_child_frame is not None)) * written,
                      skipped=sum(steering.skipped.values()))
    return summary


def _reasons(counts):
    """Return ' (2 joint absent, 1 non-finite ...)' of a Counter of reasons, '' if none."""
    reasons = ', '.join(f'{count} {reason}' for reason, count in counts.items() if count)
    return f' ({reasons})' if reasons else ''


def _summary(input_path, output_path, topic, read, written, skipped, storage, namespace,
             first_time, last_time, outputs):
    span = ('no messages' if first_time is None else
            f'bag time {_seconds(first_time)} s to {_seconds(last_time)} s, '
            f'a span of {_seconds(last_time - first_time)} s')
    return (f'Read {read} messages on {topic} from {input_path}; wrote {len(outputs) * written} '
            f'({written} on each of {", ".join(output_topics(namespace, outputs))}) to '
            f'{output_path} ({storage}); skipped {sum(skipped.values())}{_reasons(skipped)}; '
            f'{span}.')


def _wrench_summary(wrenches, timeout):
    expiry = f'each for {timeout:g} s' if timeout else 'none expiring'
    return (f'Tyre wrenches on {wrenches.topic}: applied {wrenches.applied} ({expiry}; else the '
            f'vertical load {wrenches.vertical_load:g} N), ignored '
            f'{sum(wrenches.ignored.values())}{_reasons(wrenches.ignored)}.')


def _seconds(nanoseconds):
    """Return an integer time in ns as exact decimal seconds, '12.000000345'."""
    return f'{nanoseconds // NANOSECONDS_PER_SECOND}.{nanoseconds % NANOSECONDS_PER_SECOND:09d}'


# A run's staging directory beside its output NAME is .NAME.<pid>.<8 hex digits>. It holds the
# output being written as NAME, the old output moved aside (--force) as NAME.replaced and the
# lock file NAME.lock, locked (flock) for the life of the run.
REPLACED_SUFFIX = '.replaced'
LOCK_SUFFIX = '.lock'


def _lock_scratch(scratch, name):
    """Create the lock file of scratch already locked; return it open, holding the lock."""
    pending = scratch / (name + LOCK_SUFFIX + '.pending')
    lock = open(pending, 'wb')
    try:
        fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        os.rename(pending, scratch / (name + LOCK_SUFFIX))   # so it is never seen unlocked
    except BaseException:
        lock.close()
        raise
    return lock


def _scratch_is_dead(scratch, name, pid):
    """
    Return whether no live run owns the staging directory scratch of output name, made by pid.

    Its lock decides: the kernel releases a flock when its holder dies, however it dies, so a
    lock that can be taken is a dead run's, whether or not pid now belongs to another process.
    Before its lock exists (just after mkdir, or if killed then), pid decides.
    """
    try:
        lock = open(scratch / (name + LOCK_SUFFIX), 'rb')
    except FileNotFoundError:
        try:
            os.kill(pid, 0)
        except ProcessLookupError:
            return True
        except (OSError, OverflowError):    # alive but another user's, or no pid at all
            return False
        return False
    except OSError:
        return False
    with lock:
        try:
            fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            return False
    return True


def _remove_dead_scratch(output_path):
    """
    Remove the staging directories of output_path that dead runs (SIGKILL, a crash) left.

    Never a live run's (see _scratch_is_dead). An old output a dead run had moved aside to replace
    it (--force) and not yet replaced goes back to output_path.
    """
    pattern = re.compile(rf'\.{re.escape(output_path.name)}\.([0-9]+)\.[0-9a-f]{{8}}')
    try:
        entries = list(os.scandir(output_path.parent))
    except OSError:
        return      # then mkdir reports what is wrong with the directory
    for entry in entries:
        match = pattern.fullmatch(entry.name)
        if (match is None or not entry.is_dir(follow_symlinks=False)
                or not _scratch_is_dead(output_path.parent / entry.name, output_path.name,
                                        int(match[1]))):
            continue
        replaced = output_path.parent / entry.name / (output_path.name + REPLACED_SUFFIX)
        try:
            if replaced.is_dir() and not (output_path.exists() or output_path.is_symlink()):
                os.rename(replaced, output_path)
        except OSError:
            pass
        shutil.rmtree(entry.path, ignore_errors=True)
