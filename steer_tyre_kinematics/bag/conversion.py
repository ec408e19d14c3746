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

convert() reads the steering angle (std_msgs/msg/Float64, or one joint's position in
sensor_msgs/msg/JointState), skips what the node would ignore and counts why, solves a chunk of
angles at a time with the vectorised kinematics.solve, encodes every output of
interface.OUTPUTS as whole arrays of CDR and writes them through storage.BulkWriter, at the
input's bag times, into a staging directory renamed into place once complete.
"""

from collections import Counter
from itertools import islice
import math
import os
import shutil
import time
import uuid

import numpy as np
from rosbags.interfaces import Qos
from rosbags.interfaces import QosDurability
from rosbags.interfaces import QosHistory
from rosbags.interfaces import QosLiveliness
from rosbags.interfaces import QosReliability
from rosbags.interfaces import QosTime
from rosbags.rosbag2 import Reader

from .cdr import decode_float64
from .cdr import ENCODERS
from .cdr import TYPESTORE
from .storage import BulkWriter
from .storage import STORAGES
from ..interface import JOINT_STATES_TYPE
from ..interface import OUTPUT_QOS_DEPTH
from ..interface import OUTPUTS
from ..interface import quantity_indices
from ..interface import quantity_values
from ..interface import STEERING_ANGLE_TYPE
from ..kinematics import solve
from ..parameters import geometry_from_parameters

# Input messages solved and written together; bounds the memory used.
CHUNK_MESSAGES = 10_000
NANOSECONDS_PER_SECOND = 1_000_000_000

# rosbag2 records an infinite QoS duration as the largest rmw_time_t.
INFINITE_DURATION = QosTime(9223372036, 854775807)
OUTPUT_QOS = Qos(QosHistory.KEEP_LAST, OUTPUT_QOS_DEPTH, QosReliability.RELIABLE,
                 QosDurability.VOLATILE, INFINITE_DURATION, INFINITE_DURATION,
                 QosLiveliness.AUTOMATIC, INFINITE_DURATION, False)

# Why an input message gives no output, in the node's order of checks.
SKIP_UNDECODABLE = 'not decodable as CDR'
SKIP_LENGTH_MISMATCH = 'name/position length mismatch'
SKIP_JOINT_ABSENT = 'joint absent'
SKIP_NON_FINITE = 'non-finite steering angle'


class BagError(Exception):
    """A bag or an argument the tool cannot use; the message is one line."""


def output_topics(namespace):
    """Return {topic: type} of interface.OUTPUTS under namespace ('/' or '/front_left')."""
    prefix = '/' + namespace.strip('/') if namespace.strip('/') else ''
    return {f'{prefix}/{output.topic}': output.msgtype for output in OUTPUTS}


class _ProgressBar:
    """A one-line progress bar on a terminal; silent when the stream is not a TTY."""

    WIDTH = 40
    PERIOD_S = 0.1

    def __init__(self, total, stream):
        self._total = max(total, 1)
        self._stream = stream
        self._enabled = stream.isatty()
        self._last_draw = -math.inf

    def update(self, done, force=False):
        now = time.monotonic()
        if not self._enabled or (not force and now - self._last_draw < self.PERIOD_S):
            return
        self._last_draw = now
        fraction = min(done / self._total, 1.0)
        filled = round(fraction * self.WIDTH)
        self._stream.write(f'\r[{"#" * filled}{"." * (self.WIDTH - filled)}] '
                           f'{100 * fraction:5.1f}% {done}/{self._total} messages')
        self._stream.flush()

    def close(self, done):
        if self._enabled:
            self.update(done, force=True)
            self._stream.write('\n')
            self._stream.flush()


class _Steering:
    """Decodes chunks of input messages into steering angles and header stamps."""

    def __init__(self, joint):
        self.joint = joint
        self.skipped = Counter()

    def decode(self, timestamps, raws):
        """
        Return (keep, delta, sec, nanosec) of a chunk of messages at bag times timestamps, ns.

        keep: which messages give outputs; delta: their angles, rad; sec, nanosec: their output
        header stamps (the JointState stamp when non-zero, else the bag time).
        """
        sec = timestamps // NANOSECONDS_PER_SECOND
        nanosec = timestamps % NANOSECONDS_PER_SECOND
        if self.joint is None:
            delta, decodable = decode_float64(raws)
            self.skipped[SKIP_UNDECODABLE] += int(np.count_nonzero(~decodable))
        else:
            delta = np.full(len(raws), math.nan)
            decodable = np.zeros(len(raws), dtype=bool)
            for index, raw in enumerate(raws):
                stamp = self._decode_joint_state(raw, delta, index)
                if stamp is not None:
                    decodable[index] = True
                    if stamp != (0, 0):
                        sec[index], nanosec[index] = stamp
        finite = np.isfinite(delta)
        self.skipped[SKIP_NON_FINITE] += int(np.count_nonzero(decodable & ~finite))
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


def _open_input(path, topic, expected_type):
    """Open the input bag; return (reader, connections of topic). Raises BagError."""
    if not path.exists():
        raise BagError(f'input bag {path} does not exist')
    try:
        reader = Reader(path)
        reader.open()
    except Exception as error:  # noqa: B902 rosbags raises many kinds on unreadable bags
        raise BagError(f'cannot read input bag {path}: {_one_line(error)}') from None
    connections = [connection for connection in reader.connections if connection.topic == topic]
    topics = ', '.join(sorted({connection.topic for connection in reader.connections})) or 'none'
    wrong = sorted({c.msgtype for c in connections if c.msgtype != expected_type})
    if not connections or wrong:
        reader.close()
    if not connections:
        raise BagError(f'input bag {path} has no topic {topic} (its topics: {topics})')
    if wrong:
        hint = (' (use --joint NAME for JointState input)' if JOINT_STATES_TYPE in wrong
                else '')
        raise BagError(f'topic {topic} in {path} has type {", ".join(wrong)}, '
                       f'expected {expected_type}{hint}')
    return reader, connections


def _one_line(error):
    return ' '.join(str(error).split()) or type(error).__name__


def convert(input_path, output_path, values, topic, joint, storage, namespace, progress_stream):
    """
    Write the output bag of the input bag; return the summary paragraph.

    values: parameter values (geometry and frame_id). The output is written in a temporary
    sibling directory and moved to output_path only once complete; an existing output_path
    is replaced then. Raises BagError.
    """
    geometry = geometry_from_parameters(values)
    frame_id = values['frame_id']
    expected_type = STEERING_ANGLE_TYPE if joint is None else JOINT_STATES_TYPE
    reader, connections = _open_input(input_path, topic, expected_type)
    total = sum(connection.msgcount for connection in connections)
    steering = _Steering(joint)
    output_indices = [quantity_indices(output) for output in OUTPUTS]
    read = written = 0
    first_time = last_time = None
    # Named before it exists, so that an interrupt at any point leaves nothing behind.
    scratch = output_path.parent / f'.{output_path.name}.{os.getpid()}.{uuid.uuid4().hex[:8]}'
    staged, replaced = scratch / output_path.name, scratch / 'replaced'
    try:
        scratch.mkdir(mode=0o700)
        progress = _ProgressBar(total, progress_stream)
        with BulkWriter(staged, version=9, storage_plugin=STORAGES[storage]) as writer:
            connections_out = [writer.add_connection(name, msgtype, typestore=TYPESTORE,
                                                     offered_qos_profiles=[OUTPUT_QOS])
                               for name, msgtype in output_topics(namespace).items()]
            messages = reader.messages(connections=connections)
            while True:
                try:
                    chunk = list(islice(messages, CHUNK_MESSAGES))
                except Exception as error:  # noqa: B902 as in _open_input
                    raise BagError(f'cannot read input bag {input_path}: '
                                   f'{_one_line(error)}') from None
                if not chunk:
                    break
                _, times, raws = zip(*chunk)
                timestamps = np.array(times, dtype=np.int64)
                read += len(chunk)
                first_time = times[0] if first_time is None else first_time
                last_time = times[-1]
                keep, delta, sec, nanosec = steering.decode(timestamps, raws)
                values = quantity_values(geometry, solve(geometry, delta))
                writer.write_rows(timestamps[keep], [
                    (connection, ENCODERS[output.msgtype](
                        sec, nanosec, frame_id, *(values[index] for index in indices)))
                    for connection, output, indices in zip(
                        connections_out, OUTPUTS, output_indices, strict=True)])
                written += len(delta)
                progress.update(read)
        progress.close(read)
        if output_path.exists():
            os.rename(output_path, replaced)
        os.rename(staged, output_path)
    finally:
        reader.close()
        if replaced.exists() and not output_path.exists():
            os.rename(replaced, output_path)  # interrupted between the two renames
        shutil.rmtree(scratch, ignore_errors=True)
    return _summary(input_path, output_path, topic, read, written, steering.skipped, storage,
                    namespace, first_time, last_time)


def _summary(input_path, output_path, topic, read, written, skipped, storage, namespace,
             first_time, last_time):
    skipped_total = sum(skipped.values())
    reasons = ', '.join(f'{count} {reason}' for reason, count in skipped.items() if count)
    span = ('no messages' if first_time is None else
            f'bag time {_seconds(first_time)} s to {_seconds(last_time)} s, '
            f'a span of {_seconds(last_time - first_time)} s')
    return (f'Read {read} messages on {topic} from {input_path}; wrote {len(OUTPUTS) * written} '
            f'({written} on each of {", ".join(output_topics(namespace))}) to {output_path} '
            f'({storage}); skipped {skipped_total}' + (f' ({reasons})' if reasons else '')
            + f'; {span}.')


def _seconds(nanoseconds):
    """Return an integer time in ns as exact decimal seconds, '12.000000345'."""
    return f'{nanoseconds // NANOSECONDS_PER_SECOND}.{nanoseconds % NANOSECONDS_PER_SECOND:09d}'
