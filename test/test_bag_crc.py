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
steer_tyre_bag's mcap outputs: CRCs and chunk compression, checked by an independent reader.

The reader is the mcap library's, with CRC validation.

Each output kind (a single bag, a single bag with /tf, a fleet converted in worker processes,
and the same three for the steered axle, --axle) is written with each --compression of the
chunks, and with --compression-mode file (the whole file compressed with zstd, its chunks not:
the checks below then read the file decompressed, and a byte flipped in the compressed file
must fail its decompression or the CRCs of what it decompresses to). The mcap
library checks the chunk CRCs as its readers do when they open a chunk, and the data section's
CRC as its streaming reader does; the summary's CRC, which it does not check, is computed here
from the spec. A byte flipped in each kind of record of the data section must fail these
checks; rosbags, the project's reader, must read every compression as the same messages, and
refuse a chunk whose CRC fails, as the tool then refuses such an input.
"""

from io import BytesIO
from pathlib import Path
import shutil
import struct
import zlib

from mcap.data_stream import ReadDataStream
from mcap.exceptions import InvalidMagic
from mcap.exceptions import RecordLengthLimitExceeded
from mcap.reader import NonSeekingReader
from mcap.reader import SeekingReader
from mcap.records import Chunk
from mcap.stream_reader import CRCValidationError
from mcap.stream_reader import get_chunk_data_stream
from mcap.stream_reader import StreamReader
import numpy as np
import pytest
from rosbags.rosbag2 import Reader
from rosbags.rosbag2 import ReaderError
from steer_tyre_kinematics.bag import command
from steer_tyre_kinematics.bag.storage import BulkWriter
from steer_tyre_kinematics.bag.storage import COMPRESSIONS
from steer_tyre_kinematics.bag.storage import DEFAULT_COMPRESSION
from test_bag import assert_outputs
from test_bag import FLOAT64
from test_bag import float64_bag
from test_bag import float64_cdr
from test_bag import run_main
from test_bag import stamp_of
from test_bag import STORAGE_PLUGINS
from test_bag import TYPESTORE
import yaml
import zstandard

# Enough inputs for several 1 MiB chunks.
ANGLES = np.linspace(-0.6, 0.6, 8000)
FLEET = ('drive_a', 'drive_b')
KINDS = ('single', 'tf', 'fleet', 'axle', 'axle tf', 'axle fleet')
# The outputs' compressions: each of the chunks', and 'file', --compression-mode file.
LABELS = (*COMPRESSIONS, 'file')
# Every compression for the wheel's outputs; the axle's, written by the same storage code, with
# the default one (zstd) and file only, which keeps the file's run time down.
CASES = [(kind, compression) for kind in KINDS for compression in LABELS
         if not kind.startswith('axle') or compression in (DEFAULT_COMPRESSION, 'file')]
# The axle reads the same Float64 angles as steering-wheel angles, within its reach.
AXLE_OPTIONS = ['--axle', Path(__file__).resolve().parents[1] / 'config' / 'axle.yaml',
                '--topic', '/steering_angle']
CHUNK_FIELD = {'none': '', 'zstd': 'zstd', 'lz4': 'lz4', 'file': ''}
OPTIONS = {'none': ['--compression', 'none'], 'zstd': ['--compression', 'zstd'],
           'lz4': ['--compression', 'lz4'], 'file': ['--compression-mode', 'file']}
CHUNK_OPCODE, MESSAGE_INDEX_OPCODE, METADATA_OPCODE, DATA_END_OPCODE = 0x06, 0x07, 0x0C, 0x0F
# What a reader raises on damaged chunks besides the mcap library's errors: zstandard's, and
# lz4.frame's RuntimeError.
DECOMPRESSION_ERRORS = (zstandard.ZstdError, RuntimeError)


@pytest.fixture(scope='module')
def inputs(tmp_path_factory):
    """Return (the directory of the input bags, their bag times, ns)."""
    directory = tmp_path_factory.mktemp('inputs')
    times = float64_bag(directory / 'drive', ANGLES)
    for name in FLEET:
        float64_bag(directory / name, ANGLES)
    return directory, times


@pytest.fixture(scope='module')
def outputs(inputs, tmp_path_factory):
    """
    Return {(kind, compression): the mcap files of that output}, each written by the tool.

    With the compression mode file, the files are <name>.mcap.zstd; mcap_data decompresses them.
    """
    directory, _ = inputs
    files = {}
    for compression in LABELS:
        work = tmp_path_factory.mktemp(compression)
        argvs = {
            'single': [directory / 'drive', work / 'single'],
            'tf': [directory / 'drive', work / 'tf', '--tf', 'wheel'],
            'fleet': [*(directory / name for name in FLEET), '--output-dir', work / 'fleet',
                      '--jobs', '2'],
            'axle': [directory / 'drive', work / 'axle', *AXLE_OPTIONS],
            'axle tf': [directory / 'drive', work / 'axle_tf', '--tf', '{side}_wheel',
                        *AXLE_OPTIONS],
            'axle fleet': [*(directory / name for name in FLEET), '--output-dir',
                           work / 'axle_fleet', '--jobs', '2', *AXLE_OPTIONS],
        }
        for kind, argv in argvs.items():
            if (kind, compression) not in CASES:
                continue
            assert command_status(argv + OPTIONS[compression]) == 0
            files[kind, compression] = sorted((work / kind.replace(' ', '_')).glob(
                '**/*.mcap.zstd' if compression == 'file' else '**/*.mcap'))
    return files


def command_status(argv):
    """Run steer_tyre_bag in-process; return its exit status."""
    return command.main([str(argument) for argument in argv])


def mcap_data(path):
    """Return the mcap bytes of an output's file, decompressed if it is a .zstd one."""
    if path.suffix != '.zstd':
        return path.read_bytes()
    with open(path, 'rb') as stream:
        return zstandard.ZstdDecompressor().stream_reader(stream).read()


def records(data):
    """Return [(opcode, start, end)] of the records of the data section of an mcap file."""
    found, position = [], 8
    while True:
        opcode, length = struct.unpack_from('<BQ', data, position)
        found.append((opcode, position, position + 9 + length))
        if opcode == DATA_END_OPCODE:
            return found
        position += 9 + length


def read_all(data, reader):
    """Read mcap bytes with CRC validation; return [(topic, log time, data)] of its messages."""
    return [(channel.topic, message.log_time, message.data)
            for _, channel, message in reader(BytesIO(data), validate_crcs=True).iter_messages()]


def validated_chunks(data):
    """
    Check the CRCs of mcap bytes as the mcap readers do; return the uncompressed chunks.

    Its streaming reader checks the data section's CRC as it reads the records; the chunks'
    CRCs are checked as its readers check them when they open a chunk.
    """
    chunks = [record for record in StreamReader(BytesIO(data), validate_crcs=True,
                                                emit_chunks=True).records
              if isinstance(record, Chunk)]
    return [get_chunk_data_stream(chunk, validate_crc=True)[0].read(chunk.uncompressed_size)
            for chunk in chunks]


def read_chunk(data, chunk_index):
    """Return the uncompressed records of the chunk of a chunk index, its CRC checked."""
    stream = BytesIO(data)
    stream.seek(chunk_index.chunk_start_offset + 9)
    chunk = Chunk.read(ReadDataStream(stream))
    return get_chunk_data_stream(chunk, validate_crc=True)[0].read(chunk.uncompressed_size)


def read_rosbags(path):
    """Return [(topic, bag time, CDR bytes)] of a bag as rosbags reads it."""
    with Reader(path) as reader:
        return [(connection.topic, timestamp, bytes(data))
                for connection, timestamp, data in reader.messages()]


def flipped(data, position):
    """Return data with the lowest bit of the byte at position flipped."""
    damaged = bytearray(data)
    damaged[position] ^= 0x01
    return bytes(damaged)


@pytest.mark.parametrize(('kind', 'compression'), CASES)
def test_every_crc_is_written_and_valid(outputs, kind, compression):
    paths = outputs[kind, compression]
    assert len(paths) == (len(FLEET) if kind.endswith('fleet') else 1)
    for path in paths:
        data = mcap_data(path)
        stream_records = list(StreamReader(BytesIO(data), emit_chunks=True).records)
        chunks = [record for record in stream_records if isinstance(record, Chunk)]
        assert len(chunks) >= 3
        for chunk in chunks:
            assert chunk.compression == CHUNK_FIELD[compression]
            assert chunk.uncompressed_crc != 0
        (data_end_opcode, data_end_start, _), = [
            record for record in records(data) if record[0] == DATA_END_OPCODE]
        data_section_crc, = struct.unpack_from('<I', data, data_end_start + 9)
        assert data_section_crc == zlib.crc32(data[:data_end_start])
        # Footer: opcode, length, summary_start, summary_offset_start, summary_crc; magic.
        footer_start = len(data) - 8 - 29
        summary_start, _, summary_crc = struct.unpack_from('<QQI', data, footer_start + 9)
        assert summary_start == data_end_start + 13
        assert summary_crc == zlib.crc32(data[summary_start:len(data) - 8 - 4])
        assert len(validated_chunks(data)) == len(chunks)


@pytest.mark.parametrize(('kind', 'compression'),
                         [case for case in CASES if case[0] in ('tf', 'axle tf')])
def test_the_mcap_readers_read_every_message(outputs, kind, compression):
    (path,) = outputs[kind, compression]
    data = mcap_data(path)
    messages = read_all(data, NonSeekingReader)
    assert messages == read_rosbags(path.parent)
    assert sorted(messages) == sorted(read_all(data, SeekingReader))


def positions_to_flip(data):
    """
    Return {what: position} in the data section: a byte of each kind of record.

    Flipped, each but the magic and compressed chunk data leaves a file that parses: only a
    CRC can tell.
    """
    found = records(data)
    chunks = [(start, end) for opcode, start, end in found if opcode == CHUNK_OPCODE]
    index_start = next(start for opcode, start, _ in found if opcode == MESSAGE_INDEX_OPCODE)
    metadata_opcode, metadata_start, _ = found[-2]
    assert metadata_opcode == METADATA_OPCODE
    return {
        'magic': 3,
        'header record': 8 + 9 + 4,  # the first letter of its profile, 'ros2'
        'chunk data': sum(chunks[1]) // 2,
        'chunk data, last byte': chunks[1][1] - 1,
        'chunk record fields': chunks[2][0] + 9 + 16,  # its uncompressed size
        'message index entry': index_start + 9 + 2 + 4 + 16 * 10,  # a log time
        'metadata record': metadata_start + 9 + 4,  # the first letter of 'rosbag2'
    }


@pytest.mark.parametrize(('kind', 'compression'), CASES)
def test_a_flipped_byte_fails_the_crc_validating_reader(outputs, kind, compression):
    data = mcap_data(outputs[kind, compression][0])
    intact = validated_chunks(data)
    # Compressed, damaged chunk data may fail to decompress before its CRC is checked.
    chunk_errors = CRCValidationError if not CHUNK_FIELD[compression] else (
        CRCValidationError, *DECOMPRESSION_ERRORS)
    for what, position in positions_to_flip(data).items():
        damaged = flipped(data, position)
        # The data section's CRC covers every byte of it.
        errors = {'magic': InvalidMagic}.get(
            what, chunk_errors if what.startswith('chunk data') else CRCValidationError)
        with pytest.raises(errors):
            validated_chunks(damaged)
        if what.startswith('chunk data'):
            # A seeking reader checks the CRC of the chunk it opens, of its uncompressed
            # records, not the data section's: that fails, or the flip left the records intact
            # (zstd ignores the low bit of the last byte of these chunks).
            (chunk,) = [record for record in SeekingReader(BytesIO(damaged)).get_summary()
                        .chunk_indexes if record.chunk_start_offset < position
                        < record.chunk_start_offset + record.chunk_length]
            try:
                records = read_chunk(damaged, chunk)
            except chunk_errors:
                continue
            assert CHUNK_FIELD[compression] and records in intact


def reference_case(kind):
    """Return the case whose messages every compression of kind must give: uncompressed."""
    return (kind, 'none') if (kind, 'none') in CASES else (kind, DEFAULT_COMPRESSION)


@pytest.mark.parametrize(('kind', 'compression'),
                         [case for case in CASES if case != reference_case(case[0])])
def test_rosbags_reads_every_compression_as_the_same_messages(outputs, kind, compression):
    """The same messages as uncompressed, whose content test_bag.py (test_bag_axle.py) checks."""
    for path, reference in zip(outputs[kind, compression], outputs[reference_case(kind)],
                               strict=True):
        assert read_rosbags(path.parent) == read_rosbags(reference.parent)


@pytest.mark.parametrize('kind', ['single', 'axle tf'])
def test_a_byte_flipped_in_a_compressed_file_fails_its_reader(outputs, kind):
    """
    Flipped anywhere, a byte fails the decompression or the CRCs of the mcap it decompresses to.

    The zstd frame has no checksum of its own (rosbags and rosbag2 write none), and a flip in a
    block of raw literals decompresses to other bytes: the mcap CRCs must catch those.
    """
    (path,) = outputs[kind, 'file']
    compressed = path.read_bytes()
    intact = mcap_data(path)
    altered = 0
    for position in np.linspace(0, len(compressed) - 1, 41).astype(int):
        try:
            data = zstandard.ZstdDecompressor().stream_reader(
                BytesIO(flipped(compressed, position))).read()
        except zstandard.ZstdError:
            continue
        if data == intact:
            continue
        altered += 1
        # A flip in a record's length field can fail the reader before any CRC: a length beyond
        # what the reader takes.
        with pytest.raises((CRCValidationError, InvalidMagic, RecordLengthLimitExceeded,
                            *DECOMPRESSION_ERRORS)):
            validated_chunks(data)
    assert altered > 0


@pytest.mark.parametrize('storage', ['mcap', 'sqlite3'])
def test_file_compression_writes_what_rosbag2_writes(inputs, outputs, tmp_path, capsys,
                                                     storage):
    """compression_mode file, format zstd, <name>.<suffix>.zstd: rosbag2's file compression."""
    directory, _ = inputs
    status, _, _ = run_main([directory / 'drive', tmp_path / 'out', '--storage', storage,
                             '--compression-mode', 'file'], capsys)
    assert status == 0
    info = yaml.safe_load((tmp_path / 'out' / 'metadata.yaml').read_text())[
        'rosbag2_bagfile_information']
    assert (info['compression_format'], info['compression_mode']) == ('zstd', 'file')
    suffix = {'mcap': '.mcap', 'sqlite3': '.db3'}[storage]
    assert info['relative_file_paths'] == [f'out{suffix}.zstd']
    assert sorted(path.name for path in (tmp_path / 'out').iterdir()) == [
        'metadata.yaml', f'out{suffix}.zstd']
    with open(tmp_path / 'out' / f'out{suffix}.zstd', 'rb') as stream:
        assert stream.read(4) == b'\x28\xb5\x2f\xfd'    # a zstd frame
    assert read_rosbags(tmp_path / 'out') == read_rosbags(outputs['single', 'none'][0].parent)


@pytest.mark.parametrize('compression', ['none', 'lz4'])
def test_file_compression_is_zstd_only(inputs, tmp_path, capsys, compression):
    directory, _ = inputs
    with pytest.raises(SystemExit) as exit_info:
        run_main([directory / 'drive', tmp_path / 'out', '--compression', compression,
                  '--compression-mode', 'file'], capsys)
    assert exit_info.value.code == 2
    out, err = capsys.readouterr()
    assert out == '' and err.count('\n') == 1
    assert err.splitlines()[-1] == (
        f'steer_tyre_bag: error: --compression {compression} --compression-mode file: '
        f'compression mode file compresses with zstd only (as rosbag2 does), not {compression} '
        '(see steer_tyre_bag --help)')
    assert not (tmp_path / 'out').exists()
    with pytest.raises(ValueError, match='zstd only'):
        BulkWriter(tmp_path / 'direct', version=9, storage_plugin=STORAGE_PLUGINS['mcap'],
                   compression=compression, compression_mode='file')


def test_the_default_is_zstd_and_sqlite3_is_not_compressed(inputs, outputs, tmp_path, capsys):
    directory, _ = inputs
    assert DEFAULT_COMPRESSION == 'zstd'
    status, _, _ = run_main([directory / 'drive', tmp_path / 'default'], capsys)
    assert status == 0
    (path,) = (tmp_path / 'default').glob('*.mcap')
    with open(path, 'rb') as stream:
        assert {record.compression for record in StreamReader(stream, emit_chunks=True).records
                if isinstance(record, Chunk)} == {'zstd'}
    for compression in ('none', 'lz4'):
        status, _, _ = run_main([directory / 'drive', tmp_path / compression, '--storage',
                                 'sqlite3', '--compression', compression], capsys)
        assert status == 0
        metadata = yaml.safe_load((tmp_path / compression / 'metadata.yaml').read_text())
        info = metadata['rosbag2_bagfile_information']
        assert (info['compression_format'], info['compression_mode']) == ('', '')
        assert [Path(name).suffix for name in info['relative_file_paths']] == ['.db3']
        assert read_rosbags(tmp_path / compression) == read_rosbags(
            outputs['single', 'none'][0].parent)


@pytest.mark.parametrize('compression', LABELS)
def test_compressed_input_bags_convert(tmp_path, capsys, compression):
    """An input bag compressed as ros2 bag record compresses it, chunks or file, converts alike."""
    angles = ANGLES[:300]
    times = float64_bag(tmp_path / 'plain', angles)
    file_mode = compression == 'file'
    with BulkWriter(tmp_path / 'in', version=9, storage_plugin=STORAGE_PLUGINS['mcap'],
                    compression='zstd' if file_mode else compression,
                    compression_mode='file' if file_mode else 'chunk') as writer:
        connection = writer.add_connection('/steering_angle', FLOAT64, typestore=TYPESTORE)
        for timestamp, angle in zip(times, angles):
            writer.write(connection, timestamp, float64_cdr(angle))
    (path,) = (tmp_path / 'in').glob('*.mcap.zstd' if file_mode else '*.mcap')
    assert {record.compression for record in StreamReader(BytesIO(mcap_data(path)),
                                                          emit_chunks=True).records
            if isinstance(record, Chunk)} == {CHUNK_FIELD[compression]}
    assert run_main([tmp_path / 'in', tmp_path / 'out'], capsys)[0] == 0
    assert_outputs(tmp_path / 'out', angles, times, [stamp_of(t) for t in times])


def test_rosbags_and_the_tool_refuse_a_chunk_with_a_flipped_byte(outputs, tmp_path, capsys):
    """The chunk CRCs that rosbags finds it checks, so the tool refuses such a bag as input."""
    (path,) = outputs['single', 'none']
    damaged = tmp_path / 'damaged'
    shutil.copytree(path.parent, damaged)
    data = path.read_bytes()
    position = positions_to_flip(data)['chunk data']
    (damaged / path.name).write_bytes(flipped(data, position))
    with Reader(damaged) as reader, pytest.raises(ReaderError, match='checksum'):
        list(reader.messages())
    # Its /camber is Float64: read as steering angles, through the damaged chunk.
    status, out, err = run_main([damaged, tmp_path / 'out', '--topic', '/camber'], capsys)
    assert (status, out) == (1, '')
    assert err == (f'steer_tyre_bag: error: cannot read input bag {damaged}: Chunk checksum '
                   'mismatch.\n')
    assert not (tmp_path / 'out').exists()
