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
bag.reading.message_blocks against rosbags' Reader.messages(), on generated bags.

The mcap files are written by the mcap library (another writer than the tool's and rosbags'):
schemas and channels inside the chunks, chunks of a few hundred bytes, compressed or not, bag
times out of order across chunks, equal ones, messages of one size and of many. Read through
the bulk path (a bare mcap file, a bag directory of one) and through rosbags (sqlite3), the
blocks must give exactly rosbags' messages, connections and order, for any subset of the
connections and any block size.
"""

from types import SimpleNamespace

from hypothesis import given
from hypothesis import HealthCheck
from hypothesis import settings
from hypothesis import strategies as st
from mcap.writer import CompressionType
from mcap.writer import Writer
import numpy as np
import pytest
from rosbags.rosbag2 import Reader
from rosbags.rosbag2 import ReaderError
from rosbags.rosbag2 import StoragePlugin
from rosbags.rosbag2 import Writer as BagWriter
from rosbags.typesys import get_typestore
from rosbags.typesys import Stores
from steer_tyre_kinematics.bag import reading

TOPICS = ('/a', '/b', '/c')
COMPRESSIONS = {'none': CompressionType.NONE, 'zstd': CompressionType.ZSTD,
                'lz4': CompressionType.LZ4}
START_NS = 1_700_000_000_000_000_000

# Per message: its topic's index, its bag time after START_NS and the length of its data.
MESSAGES = st.lists(st.tuples(st.integers(0, len(TOPICS) - 1), st.integers(0, 40),
                              st.sampled_from((12, 12, 12, 20, 37))), max_size=120)
# Every message on one topic and of one size: the uniform path.
UNIFORM = st.lists(st.tuples(st.just(0), st.integers(0, 400), st.just(12)), min_size=1,
                   max_size=200)


def payload(number, size):
    """Return distinct bytes of a message: its number, repeated to size."""
    return (number.to_bytes(4, 'little') * size)[:size]


def write_mcap(path, messages, chunk_size, compression):
    """Write messages (topic index, time, size) with the mcap library: a ros2 profile file."""
    with path.open('wb') as stream:
        writer = Writer(stream, chunk_size=chunk_size, compression=COMPRESSIONS[compression])
        writer.start(profile='ros2', library='test_bag_reading')
        schema = writer.register_schema('std_msgs/msg/Float64', 'ros2msg', b'float64 data')
        channels = [writer.register_channel(topic, 'cdr', schema,
                                            metadata={'offered_qos_profiles': ''})
                    for topic in TOPICS]
        for number, (topic, time, size) in enumerate(messages):
            writer.add_message(channels[topic], log_time=START_NS + time,
                               publish_time=START_NS + time, data=payload(number, size),
                               sequence=number)
        writer.finish()


def write_sqlite3(path, messages):
    """Write messages (topic index, time, size) as a sqlite3 rosbag2 with rosbags."""
    typestore = get_typestore(Stores.ROS2_JAZZY)
    with BagWriter(path, version=9, storage_plugin=StoragePlugin.SQLITE3) as writer:
        connections = [writer.add_connection(topic, 'std_msgs/msg/Float64', typestore=typestore)
                       for topic in TOPICS]
        for number, (topic, time, size) in enumerate(messages):
            writer.write(connections[topic], START_NS + time, payload(number, size))


def blocks_and_messages(path, topics, size):
    """Return (what message_blocks gives, what rosbags gives) as (topic, time, bytes) lists."""
    with Reader(path) as reader:
        connections = [connection for connection in reader.connections
                       if connection.topic in topics]
        got = []
        for block in reading.message_blocks(reader, connections, size):
            assert 0 < len(block.raws) <= size
            assert len(block.connections) == len(block.timestamps) == len(block.raws)
            got += [(connections[index].topic, int(time), bytes(raw)) for index, time, raw in
                    zip(block.connections.tolist(), block.timestamps, block.raws)]
        expected = [(connection.topic, time, bytes(raw))
                    for connection, time, raw in reader.messages(connections=connections)]
    return got, expected


def mcap_bag_directory(directory, messages, chunk_size, compression):
    """Write a bag directory of one mcap file of messages: metadata.yaml by rosbags' writer."""
    typestore = get_typestore(Stores.ROS2_JAZZY)
    with BagWriter(directory, version=9, storage_plugin=StoragePlugin.MCAP) as writer:
        for topic in TOPICS:
            writer.add_connection(topic, 'std_msgs/msg/Float64', typestore=typestore)
    # rosbags' metadata counts no message: the reader takes the counts from the file.
    (mcap_file,) = directory.glob('*.mcap')
    write_mcap(mcap_file, messages, chunk_size, compression)
    return directory


SETTINGS = settings(max_examples=60, deadline=None,
                    suppress_health_check=[HealthCheck.function_scoped_fixture])


@SETTINGS
@given(messages=st.one_of(MESSAGES, UNIFORM), chunk_size=st.sampled_from((64, 300, 2000)),
       compression=st.sampled_from(sorted(COMPRESSIONS)),
       topics=st.sets(st.sampled_from(TOPICS), min_size=1), size=st.integers(1, 50))
def test_bare_mcap_blocks_are_rosbags_messages(tmp_path_factory, messages, chunk_size,
                                               compression, topics, size):
    path = tmp_path_factory.mktemp('bare') / 'bag.mcap'
    write_mcap(path, messages, chunk_size, compression)
    got, expected = blocks_and_messages(path, topics, size)
    assert got == expected


@SETTINGS
@given(messages=st.one_of(MESSAGES, UNIFORM), chunk_size=st.sampled_from((64, 2000)),
       compression=st.sampled_from(sorted(COMPRESSIONS)), size=st.integers(1, 50))
def test_bag_directory_blocks_are_rosbags_messages(tmp_path_factory, messages, chunk_size,
                                                   compression, size):
    directory = mcap_bag_directory(tmp_path_factory.mktemp('directory') / 'bag', messages,
                                   chunk_size, compression)
    got, expected = blocks_and_messages(directory, {'/a', '/c'}, size)
    assert got == expected


@SETTINGS
@given(messages=MESSAGES, size=st.integers(1, 50))
def test_sqlite3_blocks_are_rosbags_messages(tmp_path_factory, messages, size):
    directory = tmp_path_factory.mktemp('sqlite3') / 'bag'
    write_sqlite3(directory, messages)
    got, expected = blocks_and_messages(directory, set(TOPICS), size)
    assert got == expected


def test_uniform_chunks_are_read_at_once(tmp_path, monkeypatch):
    """A chunk of one fixed-size topic is sliced by numpy: no record is walked one by one."""
    path = tmp_path / 'bag.mcap'
    write_mcap(path, [(0, time, 12) for time in range(500)], 2000, 'zstd')
    walked = []
    head = reading.MESSAGE_HEAD

    class CountingHead:
        def unpack_from(self, buffer, offset):
            walked.append(offset)
            return head.unpack_from(buffer, offset)

    monkeypatch.setattr(reading, 'MESSAGE_HEAD', CountingHead())
    got, expected = blocks_and_messages(path, {'/a'}, 64)
    assert got == expected and len(got) == 500
    assert walked == []


def test_a_flipped_chunk_byte_fails_the_chunk_crc(tmp_path):
    path = tmp_path / 'bag.mcap'
    write_mcap(path, [(0, time, 12) for time in range(50)], 100_000, 'none')
    data = bytearray(path.read_bytes())
    # The last message's data, inside the one chunk.
    data[data.rindex(payload(49, 12))] ^= 0xFF
    path.write_bytes(bytes(data))
    with Reader(path) as reader, pytest.raises(ReaderError, match='Chunk checksum mismatch'):
        list(reading.message_blocks(reader, reader.connections, 10))


def record(opcode, fields):
    """Return an mcap record: opcode, length, fields."""
    return bytes([opcode]) + len(fields).to_bytes(8, 'little') + fields


MESSAGE = record(reading.MESSAGE_OPCODE, (1).to_bytes(2, 'little') + bytes(4)
                 + START_NS.to_bytes(8, 'little') * 2 + payload(0, 12))


@pytest.mark.parametrize(('records', 'problem'), [
    (MESSAGE + MESSAGE[:-1], 'exceeds its chunk'),
    (MESSAGE + MESSAGE[:5], 'Truncated record'),
    (MESSAGE + record(reading.MESSAGE_OPCODE, bytes(21)), 'Invalid message record length 21'),
])
def test_malformed_chunk_records_are_errors(monkeypatch, records, problem):
    """Records as a damaged chunk with a valid CRC holds them: an error, as rosbags raises."""
    monkeypatch.setattr(reading, '_chunk_records', lambda bio, chunk: records)
    chunk = SimpleNamespace(message_start_time=0, message_end_time=2 * START_NS,
                            chunk_start_offset=0)
    lookup = np.full(2 ** 16, -1)
    lookup[1] = 0
    with pytest.raises(ReaderError, match=problem):
        reading._chunk_messages(None, chunk, {1: 0}, lookup)
    # The control: the valid message alone.
    monkeypatch.setattr(reading, '_chunk_records', lambda bio, chunk: MESSAGE)
    timestamps, _, connections, raws = reading._chunk_messages(None, chunk, {1: 0}, lookup)
    assert timestamps.tolist() == [START_NS] and connections.tolist() == [0]
    assert raws == [payload(0, 12)]


def test_messages_outside_their_chunks_time_range_are_left_out(monkeypatch):
    """As rosbags' msgsrc reads a chunk: only times within its declared start and end."""
    later = MESSAGE.replace(START_NS.to_bytes(8, 'little') * 2,
                            (START_NS + 5).to_bytes(8, 'little') * 2)
    monkeypatch.setattr(reading, '_chunk_records', lambda bio, chunk: MESSAGE + later)
    lookup = np.full(2 ** 16, -1)
    lookup[1] = 0
    for end, expected in ((START_NS + 5, [START_NS, START_NS + 5]), (START_NS + 4, [START_NS])):
        chunk = SimpleNamespace(message_start_time=START_NS, message_end_time=end,
                                chunk_start_offset=0)
        timestamps, _, _, raws = reading._chunk_messages(None, chunk, {1: 0}, lookup)
        assert timestamps.tolist() == expected and len(raws) == len(expected)
