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
Offline node: turn a recorded steering bag into the bag of the outputs the node would publish.

``steer_tyre_bag INPUT_BAG OUTPUT_BAG`` reads the steering angle (std_msgs/msg/Float64 on
/steering_angle, or with ``--joint NAME`` that joint's position in sensor_msgs/msg/JointState on
/joint_states) from a rosbag2 directory (sqlite3 or mcap, metadata version 8 or 9) and writes
wheel_pose, camber, contact_drift and contact_point, each message stamped and valued as the live
node would publish it, at the input's bag time. No ROS installation or graph is needed: bags are
read and written with rosbags.

Speed: angles are solved a chunk at a time with the vectorised kinematics.solve, the outputs are
serialised as whole numpy arrays of fixed-layout CDR, and written through rosbags' storage
writers extended with a bulk write (rosbags 0.11.9, pinned in requirements.txt).
"""

from collections import Counter
from collections import defaultdict
from io import BytesIO
from itertools import islice
import json
import math
import os
from pathlib import Path
import re
import shutil
import signal
import sys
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
from rosbags.rosbag2 import StoragePlugin
from rosbags.rosbag2 import Writer
from rosbags.rosbag2.storage_mcap import McapWriter
from rosbags.rosbag2.storage_mcap import PendingChunk
from rosbags.rosbag2.storage_mcap import write_record
from rosbags.rosbag2.storage_mcap import write_string
from rosbags.rosbag2.storage_mcap import write_uint16
from rosbags.rosbag2.storage_mcap import write_uint32
from rosbags.rosbag2.storage_mcap import write_uint64
from rosbags.rosbag2.storage_sqlite3 import Sqlite3Writer
from rosbags.typesys import get_typestore
from rosbags.typesys import Stores

from .cli import ArgumentParser
from .interface import JOINT_STATES_TOPIC
from .interface import JOINT_STATES_TYPE
from .interface import OUTPUT_QOS_DEPTH
from .interface import OUTPUT_TOPICS
from .interface import STEERING_ANGLE_TOPIC
from .interface import STEERING_ANGLE_TYPE
from .kinematics import solve
from .parameters import DEFAULTS
from .parameters import geometry_from_parameters
from .parameters import load_parameters_file
from .parameters import ParameterError

PROGRAM = 'steer_tyre_bag'
TYPESTORE = get_typestore(Stores.ROS2_JAZZY)

# Input messages solved and written together; bounds the memory used.
CHUNK_MESSAGES = 10_000
# CDR encapsulation header of little-endian plain CDR (representation id 0x0001, options 0).
CDR_LE_HEADER = b'\x00\x01\x00\x00'
FLOAT64_CDR_SIZE = len(CDR_LE_HEADER) + 8
NANOSECONDS_PER_SECOND = 1_000_000_000

# rosbag2 records an infinite QoS duration as the largest rmw_time_t.
INFINITE_DURATION = QosTime(9223372036, 854775807)
OUTPUT_QOS = Qos(QosHistory.KEEP_LAST, OUTPUT_QOS_DEPTH, QosReliability.RELIABLE,
                 QosDurability.VOLATILE, INFINITE_DURATION, INFINITE_DURATION,
                 QosLiveliness.AUTOMATIC, INFINITE_DURATION, False)

STORAGES = {'mcap': StoragePlugin.MCAP, 'sqlite3': StoragePlugin.SQLITE3}
ROS_NAMESPACE = re.compile(r'/?([A-Za-z_][A-Za-z0-9_]*(/[A-Za-z_][A-Za-z0-9_]*)*)?/?')

# Why an input message gives no output, in the node's order of checks.
SKIP_UNDECODABLE = 'not decodable as CDR'
SKIP_LENGTH_MISMATCH = 'name/position length mismatch'
SKIP_JOINT_ABSENT = 'joint absent'
SKIP_NON_FINITE = 'non-finite steering angle'


class BagError(Exception):
    """A bag or an argument the tool cannot use; the message is one line."""


# ---------------------------------------------------------------------------------------------
# CDR: whole arrays of messages, little-endian, byte-equal to rosbags' serialize_cdr.

def _cdr_dtype(frame_id, value_count):
    """
    Return the packed numpy dtype of a stamped CDR message with value_count float64 fields.

    Layout: encapsulation header, Header (int32 sec, uint32 nanosec, string frame_id as uint32
    length with the NUL, bytes, NUL), padding to 8-byte alignment (counted after the
    encapsulation header), then the float64 values. frame_id: str.
    """
    encoded = frame_id.encode() + b'\x00'
    end_of_header = 4 + 4 + 4 + len(encoded)
    padding = -end_of_header % 8
    fields = [('encapsulation', 'V4'), ('sec', '<i4'), ('nanosec', '<u4'),
              ('frame_id_length', '<u4'), ('frame_id', f'S{len(encoded)}')]
    if padding:
        fields.append(('padding', f'V{padding}'))
    fields.append(('values', '<f8', (value_count,)))
    return np.dtype(fields), encoded


def _stamped_cdr(sec, nanosec, frame_id, values):
    """Return (n,) fixed-size void CDR messages: Header (sec, nanosec, frame_id), values (n, k)."""
    values = np.asarray(values, dtype=float)
    dtype, encoded = _cdr_dtype(frame_id, values.shape[1])
    messages = np.zeros(len(values), dtype)
    messages['encapsulation'] = np.void(CDR_LE_HEADER)
    messages['sec'] = sec
    messages['nanosec'] = nanosec
    messages['frame_id_length'] = len(encoded)
    messages['frame_id'] = encoded
    messages['values'] = values
    return messages.view(f'V{dtype.itemsize}')


def cdr_float64(values):
    """Return (n,) CDR std_msgs/msg/Float64 messages (numpy void, 12 bytes) of values (n,)."""
    messages = np.empty(len(values), [('encapsulation', 'V4'), ('data', '<f8')])
    messages['encapsulation'] = np.void(CDR_LE_HEADER)
    messages['data'] = values
    return messages.view(f'V{FLOAT64_CDR_SIZE}')


def cdr_point_stamped(sec, nanosec, frame_id, points):
    """Return (n,) CDR geometry_msgs/msg/PointStamped messages; points (n, 3), m."""
    return _stamped_cdr(sec, nanosec, frame_id, points)


def cdr_pose_stamped(sec, nanosec, frame_id, positions, orientations):
    """Return (n,) CDR geometry_msgs/msg/PoseStamped messages; positions (n, 3), m, xyzw (n, 4)."""
    return _stamped_cdr(sec, nanosec, frame_id, np.concatenate(
        (np.asarray(positions, dtype=float), np.asarray(orientations, dtype=float)), axis=1))


def decode_float64(raws):
    """
    Return (values, decodable) of CDR std_msgs/msg/Float64 messages raws (sequence of bytes).

    Little-endian 12-byte messages are read in bulk; any other (big-endian, padded) goes through
    rosbags' deserialiser. values: (n,) rad, NaN where not decodable (decodable False).
    """
    values = np.full(len(raws), math.nan)
    decodable = np.ones(len(raws), dtype=bool)
    fast = np.fromiter((len(raw) == FLOAT64_CDR_SIZE and raw[:4] == CDR_LE_HEADER
                        for raw in raws), dtype=bool, count=len(raws))
    if fast.any():
        joined = b''.join(raw for raw, is_fast in zip(raws, fast) if is_fast)
        values[fast] = np.frombuffer(joined, [('encapsulation', 'V4'), ('data', '<f8')])['data']
    for index in np.flatnonzero(~fast):
        try:
            values[index] = TYPESTORE.deserialize_cdr(raws[index], STEERING_ANGLE_TYPE).data
        except Exception:  # noqa: B902 rosbags raises any error on malformed bytes
            decodable[index] = False
    return values, decodable


# ---------------------------------------------------------------------------------------------
# rosbags writers extended with a bulk write of fixed-size messages.

# rosbags' McapWriter closes a chunk once it holds this many bytes.
MCAP_CHUNK_BYTES = 2 ** 20
MCAP_MESSAGE_OPCODE = 0x05
MCAP_MESSAGE_INDEX_OPCODE = 0x07
MCAP_CHUNK_OPCODE = 0x06


class _McapBulkStorage(McapWriter):
    """McapWriter whose chunks and message indexes are built as numpy arrays."""

    def write_rows(self, timestamps, columns):
        """
        Write row i of every column at timestamps[i] (ns), in column order.

        timestamps: (n,) int64. columns: list of (connection, payload), payload (n,) numpy void,
        one message per row.
        """
        fields = []
        for column, (_, payload) in enumerate(columns):
            fields += [(f'opcode{column}', 'u1'), (f'length{column}', '<u8'),
                       (f'channel{column}', '<u2'), (f'sequence{column}', '<u4'),
                       (f'log_time{column}', '<u8'), (f'publish_time{column}', '<u8'),
                       (f'data{column}', payload.dtype)]
        row_dtype = np.dtype(fields)
        start = 0
        while start < len(timestamps):
            room = max(1, (MCAP_CHUNK_BYTES - self.chunk.bio.tell()) // row_dtype.itemsize)
            stop = min(len(timestamps), start + room)
            self._write_rows_into_chunk(timestamps, columns, row_dtype, start, stop)
            if self.chunk.bio.tell() >= MCAP_CHUNK_BYTES:
                self.close_chunk()
            start = stop

    def _write_rows_into_chunk(self, timestamps, columns, row_dtype, start, stop):
        times = timestamps[start:stop].astype('<u8')
        rows = np.empty(stop - start, row_dtype)
        chunk_offset = self.chunk.bio.tell()
        row_offsets = chunk_offset + np.arange(stop - start, dtype='<u8') * row_dtype.itemsize
        for column, (connection, payload) in enumerate(columns):
            rows[f'opcode{column}'] = MCAP_MESSAGE_OPCODE
            rows[f'length{column}'] = 22 + payload.dtype.itemsize
            rows[f'channel{column}'] = connection.id
            rows[f'sequence{column}'] = 0
            rows[f'log_time{column}'] = times
            rows[f'publish_time{column}'] = times
            rows[f'data{column}'] = payload[start:stop]
            record_offsets = row_offsets + row_dtype.fields[f'opcode{column}'][1]
            self.chunk.msgs[connection.id].append(np.stack((times, record_offsets), axis=1))
            self.channel_stats[connection.id] += stop - start
        self.chunk.bio.write(rows.tobytes())
        first, last = int(times.min()), int(times.max())
        self.chunk.message_start_time = min(first, self.chunk.message_start_time)
        self.chunk.message_end_time = max(last, self.chunk.message_end_time)
        self.message_start_time = min(first, self.message_start_time)
        self.message_end_time = max(last, self.message_end_time)

    def close_chunk(self):
        """Close the pending chunk: the chunk record, its message indexes, its chunk index."""
        chunk_data = self.chunk.bio.getvalue()
        rec = BytesIO()
        write_uint64(rec, self.chunk.message_start_time)
        write_uint64(rec, self.chunk.message_end_time)
        write_uint64(rec, len(chunk_data))
        write_uint32(rec, 0)
        compressed = self.compressor(chunk_data)
        write_string(rec, self.compression)
        write_uint64(rec, len(compressed))
        rec.write(compressed)

        chunk_start = self.bio.tell()
        write_record(self.bio, MCAP_CHUNK_OPCODE, rec)
        chunk_end = self.bio.tell()

        index_offsets = []
        for channel_id, parts in self.chunk.msgs.items():
            entries = np.concatenate(parts).astype('<u8')
            index_offsets.append((channel_id, self.bio.tell()))
            rec = BytesIO()
            write_uint16(rec, channel_id)
            write_uint32(rec, entries.nbytes)
            rec.write(entries.tobytes())
            write_record(self.bio, MCAP_MESSAGE_INDEX_OPCODE, rec)

        rec = BytesIO()
        write_uint64(rec, self.chunk.message_start_time)
        write_uint64(rec, self.chunk.message_end_time)
        write_uint64(rec, chunk_start)
        write_uint64(rec, chunk_end - chunk_start)
        write_uint32(rec, len(index_offsets) * 10)
        for channel_id, offset in index_offsets:
            write_uint16(rec, channel_id)
            write_uint64(rec, offset)
        write_uint64(rec, self.bio.tell() - chunk_end)
        write_string(rec, self.compression)
        write_uint64(rec, len(compressed))
        write_uint64(rec, len(chunk_data))
        self.chunks.append(rec)

        self.chunk = PendingChunk(2**63 - 1, 0, BytesIO(), defaultdict(list))


class _Sqlite3BulkStorage(Sqlite3Writer):
    """Sqlite3Writer with one INSERT per column and batch; the timestamp index is built last."""

    # Row i of a batch: bag time i of a JSON array, bytes [i size, (i + 1) size) of one blob.
    INSERT_ROWS = ('INSERT INTO messages (topic_id, timestamp, data) '
                   'SELECT ?1, times.value, substr(?2, times.key * ?3 + 1, ?3) '
                   'FROM json_each(?4) AS times')

    def __init__(self, path, compression):
        super().__init__(path, compression)
        # Sorting once is cheaper than updating the index for every row.
        self.conn.execute('DROP INDEX timestamp_idx')

    def write_rows(self, timestamps, columns):
        """
        Write row i of every column at timestamps[i] (ns) (see _McapBulkStorage.write_rows).

        The rows of a column get consecutive ids, so readers, which order by the timestamp
        index, return the messages of one bag time in column order.
        """
        times = json.dumps(timestamps.tolist())
        for connection, payload in columns:
            self.cursor.execute(self.INSERT_ROWS, (connection.id, payload.tobytes(),
                                                   payload.dtype.itemsize, times))

    def close(self, version, metadata):
        """Build the timestamp index, then close as rosbags does."""
        self.conn.execute('CREATE INDEX timestamp_idx ON messages (timestamp ASC)')
        super().close(version, metadata)


class BulkWriter(Writer):
    """rosbags Writer with write_rows(): many fixed-size messages per call."""

    STORAGE_PLUGINS = {StoragePlugin.SQLITE3: _Sqlite3BulkStorage,
                       StoragePlugin.MCAP: _McapBulkStorage}

    def write(self, connection, timestamp, data):
        """Write one message at timestamp, ns, as a batch of one row: the storages take rows."""
        payload = np.frombuffer(bytes(data), np.uint8).view(f'V{len(data)}')
        self.write_rows(np.array([timestamp], dtype=np.int64), [(connection, payload)])

    def write_rows(self, timestamps, columns):
        """
        Write row i of every column at bag time timestamps[i], ns, in column order.

        timestamps: (n,) int64. columns: list of (connection, payload (n,) numpy void).
        """
        if not len(timestamps):
            return
        self.storage.write_rows(timestamps, columns)
        for connection, _ in columns:
            self.counts[connection.id] += len(timestamps)
        self.min_timestamp = min(self.min_timestamp, int(timestamps.min()))
        self.max_timestamp = max(self.max_timestamp, int(timestamps.max()))


# ---------------------------------------------------------------------------------------------
# The conversion.

def output_topics(namespace):
    """Return {topic: type} of the four outputs under namespace ('/' or '/front_left')."""
    prefix = '/' + namespace.strip('/') if namespace.strip('/') else ''
    return {f'{prefix}/{name}': msgtype for name, msgtype in OUTPUT_TOPICS.items()}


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
    read = written = 0
    first_time = last_time = None
    # Named before it exists, so that an interrupt at any point leaves nothing behind.
    scratch = output_path.parent / f'.{output_path.name}.{os.getpid()}.{uuid.uuid4().hex[:8]}'
    staged, replaced = scratch / output_path.name, scratch / 'replaced'
    try:
        scratch.mkdir(mode=0o700)
        progress = _ProgressBar(total, progress_stream)
        with BulkWriter(staged, version=9, storage_plugin=STORAGES[storage]) as writer:
            outputs = [writer.add_connection(name, msgtype, typestore=TYPESTORE,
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
                state = solve(geometry, delta)
                writer.write_rows(timestamps[keep], list(zip(outputs, (
                    cdr_pose_stamped(sec, nanosec, frame_id, state.wheel_center,
                                     state.quaternion),
                    cdr_float64(state.camber),
                    cdr_float64(state.contact_drift),
                    cdr_point_stamped(sec, nanosec, frame_id, state.contact_point)))))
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
    return (f'Read {read} messages on {topic} from {input_path}; wrote {4 * written} '
            f'({written} on each of {", ".join(output_topics(namespace))}) to {output_path} '
            f'({storage}); skipped {skipped_total}' + (f' ({reasons})' if reasons else '')
            + f'; {span}.')


def _seconds(nanoseconds):
    """Return an integer time in ns as exact decimal seconds, '12.000000345'."""
    return f'{nanoseconds // NANOSECONDS_PER_SECOND}.{nanoseconds % NANOSECONDS_PER_SECOND:09d}'


def _argument_parser():
    parser = ArgumentParser(
        prog=PROGRAM,
        description='Compute the steer_tyre_kinematics outputs (wheel_pose, camber, '
                    'contact_drift, contact_point) of every steering message in a rosbag2 and '
                    'write them to a new rosbag2, at the input bag times.')
    parser.add_argument('input_bag', type=Path, help='input rosbag2 directory (sqlite3 or mcap)')
    parser.add_argument('output_bag', type=Path, help='output rosbag2 directory to create')
    parser.add_argument('--params-file', type=Path,
                        help='ROS 2 params YAML file with the wheel geometry (default: the '
                             "node's defaults)")
    parser.add_argument('--topic', help=f'steering topic (default /{STEERING_ANGLE_TOPIC}, or '
                                        f'/{JOINT_STATES_TOPIC} with --joint)')
    parser.add_argument('--joint', help='read the steering angle as the position of this joint '
                                        'in sensor_msgs/msg/JointState messages')
    parser.add_argument('--storage', choices=sorted(STORAGES), default='mcap',
                        help='output storage (default mcap)')
    parser.add_argument('--namespace', default='/',
                        help='namespace of the output topics and of the node in the params '
                             'file (default /)')
    parser.add_argument('--frame-id', help='header frame_id of the outputs (default: from the '
                                           f"params file, else {DEFAULTS['frame_id']!r})")
    parser.add_argument('--force', action='store_true',
                        help='replace OUTPUT_BAG if it exists (only once the new one is complete)')
    return parser


def _values_from_arguments(arguments):
    """Return the parameter values: params file or defaults, --frame-id over them."""
    if ROS_NAMESPACE.fullmatch(arguments.namespace) is None:
        raise BagError(f'invalid namespace {arguments.namespace!r}: expected names of letters, '
                       'digits and underscores separated by /')
    if arguments.params_file is None:
        values = dict(DEFAULTS)
    else:
        values = load_parameters_file(arguments.params_file, namespace=arguments.namespace)
    if arguments.frame_id is not None:
        values['frame_id'] = arguments.frame_id
    return values


def _check_paths(arguments):
    input_path, output_path = arguments.input_bag, arguments.output_bag
    if output_path.exists() or output_path.is_symlink():
        if not arguments.force:
            raise BagError(f'output bag {output_path} exists; pass --force to replace it')
        if not output_path.is_dir():
            raise BagError(f'output bag {output_path} exists and is not a directory')
        if input_path.exists() and output_path.resolve() == input_path.resolve():
            raise BagError(f'output bag {output_path} is the input bag')
    if not output_path.parent.is_dir():
        raise BagError(f'directory {output_path.parent} of the output bag does not exist')


def _raise_keyboard_interrupt(signum, frame):
    raise KeyboardInterrupt


def main(argv=None):
    """Run the command line; return the exit status (0 ok, 1 error, 2 usage, 130 interrupted)."""
    arguments = _argument_parser().parse_args(argv)
    topic = arguments.topic or '/' + (JOINT_STATES_TOPIC if arguments.joint is not None
                                      else STEERING_ANGLE_TOPIC)
    previous_sigterm = signal.signal(signal.SIGTERM, _raise_keyboard_interrupt)
    try:
        values = _values_from_arguments(arguments)
        _check_paths(arguments)
        summary = convert(arguments.input_bag, arguments.output_bag, values, topic,
                          arguments.joint, arguments.storage, arguments.namespace, sys.stderr)
    except (BagError, ParameterError) as error:
        print(f'{PROGRAM}: error: {error}', file=sys.stderr)
        return 1
    except OSError as error:
        print(f'{PROGRAM}: error: {error.filename or ""}: {error.strerror or error}',
              file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print(f'{PROGRAM}: interrupted; no output written', file=sys.stderr)
        return 130
    finally:
        signal.signal(signal.SIGTERM, previous_sigterm)
    print(summary)
    return 0


if __name__ == '__main__':
    sys.exit(main())
