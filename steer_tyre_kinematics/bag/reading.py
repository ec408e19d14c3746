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
An input bag's messages in blocks: rosbags' Reader.messages(), in its order, read in bulk.

message_blocks(reader, connections, size) yields MessageBlock tuples of at most size messages:
which of connections each message is on, its bag time and its raw CDR bytes, in exactly the
order and with exactly the messages of reader.messages(connections=connections). rosbags reads
an mcap chunk a record at a time through BytesIO, and builds and merges a tuple per message:
about 3.7 µs a message here, a third of the time of an axle conversion. For a bag of one mcap
file with chunks (as rosbags and ros2 bag record write them) this module reads each chunk
itself: decompressed and CRC-checked by rosbags' own decompress(), its records walked with
struct, or, where the rest of a chunk is records of one size (a topic of fixed-size messages),
sliced with numpy at once. Any other bag (sqlite3, several files, message-compressed, mcap
without chunks) is read through reader.messages(). rosbags internals used: Reader.storage,
DirectoryReader.storages and metadata, McapReader.chunks, connections and bio, and
storage_mcap's decompress and read_exact (rosbags 0.11.9, pinned in requirements.txt and in
the bag extra).

The order, as rosbags' McapReader.messages() gives it: a chunk's messages of the connections,
those within its [message_start_time, message_end_time], sorted by bag time (stable, so in file
order for equal times); the chunks merged by bag time, equal times by chunk offset. Chunks whose
index counts no message of the connections are not read.
"""

from itertools import islice
import struct
from typing import NamedTuple

import numpy as np
from rosbags.rosbag2.reader import DirectoryReader
from rosbags.rosbag2.storage_mcap import decompress
from rosbags.rosbag2.storage_mcap import McapReader
from rosbags.rosbag2.storage_mcap import read_exact
from rosbags.rosbag2.storage_mcap import ReaderError

MESSAGE_OPCODE = 0x05
# A record: opcode (uint8), length (uint64), then its fields. A message record's fields:
# channel id (uint16), sequence (uint32), log time (uint64, read as int64 as rosbags does),
# publish time (uint64), then the data.
RECORD_PREFIX_BYTES = 9
MESSAGE_FIELDS_BYTES = 22
MESSAGE_HEAD = struct.Struct('<BQH4xq')
RECORD_HEAD = struct.Struct('<BQ')
# In a chunk record (after its opcode and length): message_start_time, message_end_time,
# uncompressed_size, then the uncompressed CRC-32 at this offset; the compressed data follows
# the compression string and the compressed size.
CHUNK_CRC_OFFSET = 24
CHUNK_FIXED_BYTES = 40


class MessageBlock(NamedTuple):
    """Consecutive messages of a bag, as reader.messages() yields them."""

    connections: np.ndarray
    """Per message, the index of its connection in message_blocks()' connections (int)."""
    timestamps: object
    """Per message, its bag time, ns: an int64 array, or from rosbags a list as it gave them."""
    raws: list
    """Per message, its serialised bytes."""


def message_blocks(reader, connections, size):
    """Yield MessageBlock tuples of at most size messages of connections of an open Reader."""
    storage, channels = _mcap_storage(reader, connections)
    if storage is not None:
        yield from _mcap_blocks(storage, channels, size)
        return
    positions = {id(connection): index for index, connection in enumerate(connections)}
    messages = reader.messages(connections=connections)
    while block := list(islice(messages, size)):
        connections_of, timestamps, raws = zip(*block)
        # A sqlite3 data cell that is not a BLOB comes as an int, float or str: no CDR bytes.
        yield MessageBlock(np.array([positions[id(connection)] for connection in connections_of],
                                    dtype=np.intp), list(timestamps),
                           [raw if isinstance(raw, (bytes, memoryview)) else b'' for raw in raws])


def _mcap_storage(reader, connections):
    """
    Return (the McapReader with chunks of reader, {channel id: index in connections}).

    As rosbags maps them: a bag directory's connections (its metadata's) to its file's channels
    by topic, type, QoS and digest; a bare mcap file's connections are its channels. (None,
    None) unless the bag is one mcap file with chunks whose messages are not each compressed.
    """
    storage = reader.storage
    if isinstance(storage, McapReader):
        return (storage, {connection.id: index for index, connection in enumerate(connections)}) \
            if storage.chunks else (None, None)
    if not (isinstance(storage, DirectoryReader) and len(storage.storages) == 1
            and isinstance(storage.storages[0], McapReader) and storage.storages[0].chunks
            and storage.metadata.compression_mode != 'message'):
        return None, None
    indices = {}
    for channel in storage.storages[0].connections:
        index = next((index for index, connection in enumerate(connections)
                      if connection.topic == channel.topic
                      and connection.msgtype == channel.msgtype
                      and connection.ext == channel.ext
                      and (not channel.digest or not connection.digest
                           or connection.digest == channel.digest)), None)
        if index is not None:
            indices[channel.id] = index
    return storage.storages[0], indices


def _mcap_blocks(storage, channels, size):
    """Yield the blocks of channels ({id: connection index}) of an McapReader, as rosbags."""
    lookup = np.full(2 ** 16, -1, dtype=np.intp)   # channel ids are uint16
    for channel, index in channels.items():
        lookup[channel] = index
    chunks = sorted((chunk for chunk in storage.chunks
                     if any(chunk.channel_count.get(channel, 0) for channel in channels)),
                    key=lambda chunk: (chunk.message_start_time, chunk.chunk_start_offset))
    # Messages read but not yet yielded: a later chunk may hold some that go before them.
    pending = []
    for number, chunk in enumerate(chunks):
        pending.append(_chunk_messages(storage.bio, chunk, channels, lookup))
        bound = chunks[number + 1].message_start_time if number + 1 < len(chunks) else None
        ready, pending = _merge_before(pending, bound)
        if ready is not None:
            yield from _split(ready, size)


def _merge_before(parts, bound):
    """
    Return (the messages of parts before bag time bound, merged in order; the rest as parts).

    parts: (timestamps, chunk offsets, connections, raws) tuples of arrays (raws a list); bound
    None: all of them. The merged messages are None when there are none.
    """
    timestamps, offsets, connections = (np.concatenate([part[field] for part in parts])
                                        for field in range(3))
    raws = [raw for part in parts for raw in part[3]]
    ready = np.ones(timestamps.size, dtype=bool) if bound is None else timestamps < bound
    rest = np.flatnonzero(~ready)
    remaining = [(timestamps[rest], offsets[rest], connections[rest],
                  [raws[index] for index in rest])] if rest.size else []
    ready = np.flatnonzero(ready)
    if not ready.size:
        return None, remaining
    # lexsort is stable: a chunk's messages of equal bag times stay in file order.
    order = ready[np.lexsort((offsets[ready], timestamps[ready]))]
    return (timestamps[order], connections[order], [raws[index] for index in order]), remaining


def _split(messages, size):
    """Yield the MessageBlock tuples of at most size messages of merged messages."""
    timestamps, connections, raws = messages
    for start in range(0, timestamps.size, size):
        stop = start + size
        yield MessageBlock(connections[start:stop], timestamps[start:stop], raws[start:stop])


def _chunk_records(bio, chunk):
    """Return the uncompressed records of an mcap chunk: bytes, CRC-checked as rosbags does."""
    bio.seek(chunk.chunk_start_offset + RECORD_PREFIX_BYTES + CHUNK_CRC_OFFSET)
    (crc,) = struct.unpack('<I', read_exact(bio, 4))
    bio.seek(chunk.chunk_start_offset + RECORD_PREFIX_BYTES + CHUNK_FIXED_BYTES
             + len(chunk.compression))
    return decompress(read_exact(bio, chunk.compressed_size), chunk.compression,
                      chunk.uncompressed_size, crc)


def _chunk_messages(bio, chunk, channels, lookup):
    """
    Return (timestamps, chunk offsets, connections, raws) of a chunk's messages of channels.

    Those within the chunk's time range, in file order (_merge_before's stable sort puts them
    in rosbags' order). channels: {channel id: connection index}; lookup: the same as an array
    over all channel ids, -1 for the others.
    """
    records = _chunk_records(bio, chunk)
    end = len(records)
    timestamps, connections, raws = [], [], []
    uniform = None
    # The rest of the chunk may be uniform from its first message record, or from the first
    # after other records (a schema, a channel): tried only there.
    try_uniform = True
    position = 0
    while position < end:
        if end - position < RECORD_PREFIX_BYTES:
            raise ReaderError('Truncated record in a chunk.')
        opcode, length = RECORD_HEAD.unpack_from(records, position)
        stop = position + RECORD_PREFIX_BYTES + length
        if stop > end:
            raise ReaderError('A record exceeds its chunk.')
        if opcode == MESSAGE_OPCODE:
            if length < MESSAGE_FIELDS_BYTES:
                raise ReaderError(f'Invalid message record length {length}.')
            if try_uniform:
                uniform = _uniform_messages(records, position, length, lookup)
                if uniform is not None:
                    break
                try_uniform = False
            _, _, channel, timestamp = MESSAGE_HEAD.unpack_from(records, position)
            if channel in channels:
                timestamps.append(timestamp)
                connections.append(channels[channel])
                raws.append(records[position + RECORD_PREFIX_BYTES + MESSAGE_FIELDS_BYTES:stop])
        else:
            try_uniform = True
        position = stop
    timestamps = np.array(timestamps, dtype=np.int64)
    connections = np.array(connections, dtype=np.intp)
    if uniform is not None:
        timestamps = np.concatenate((timestamps, uniform[0]))
        connections = np.concatenate((connections, uniform[1]))
        raws += uniform[2]
    inside = (timestamps >= chunk.message_start_time) & (timestamps <= chunk.message_end_time)
    if not inside.all():
        timestamps, connections = timestamps[inside], connections[inside]
        raws = [raws[index] for index in np.flatnonzero(inside).tolist()]
    return (timestamps, np.full(timestamps.size, chunk.chunk_start_offset, dtype=np.int64),
            connections, raws)


def _uniform_messages(records, position, length, lookup):
    """
    Return (timestamps, connections, raws) of lookup's channels in the records from position on.

    If those records are all message records of this length, which fill the chunk to its end
    exactly: read at once with numpy. Else None.
    """
    record_bytes = RECORD_PREFIX_BYTES + length
    count, left = divmod(len(records) - position, record_bytes)
    if left or count < 2:
        return None
    rows = np.frombuffer(records, dtype=np.uint8, offset=position).reshape(count, record_bytes)
    if not (rows[:, 0] == MESSAGE_OPCODE).all():
        return None
    if not (_column(rows, 1, '<u8') == length).all():
        return None
    connections = lookup[_column(rows, RECORD_PREFIX_BYTES, '<u2')]
    wanted = connections >= 0
    if not wanted.all():
        rows, connections = rows[wanted], connections[wanted]
    data = rows[:, RECORD_PREFIX_BYTES + MESSAGE_FIELDS_BYTES:]
    width = data.shape[1]
    blob = data.tobytes()
    return (_column(rows, RECORD_PREFIX_BYTES + 6, '<i8'), connections,
            [blob[start:start + width] for start in range(0, len(blob), width)])


def _column(rows, offset, dtype):
    """Return the field of dtype at byte offset of each row of a uint8 (n, size) array."""
    width = np.dtype(dtype).itemsize
    return rows[:, offset:offset + width].copy().view(dtype).ravel()
