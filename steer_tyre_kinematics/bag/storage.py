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
rosbags' storage writers extended with a bulk write of fixed-size messages, and mcap CRCs.

With reading.py, the only code on rosbags internals (0.11.9's McapWriter and Sqlite3Writer here,
pinned in requirements.txt and in the bag extra): BulkWriter.write_rows() writes many rows of
messages per call, a row holding one message of each of several connections at one bag time.

The mcap files carry what rosbags 0.11.9 leaves at 0, "not available": every chunk's CRC-32 of
its uncompressed records, the data section's CRC-32 (from the file's first byte to the DataEnd
record) and the summary's (from the summary's start through the footer's summary_offset_start),
as the mcap specification defines them. Their chunks are compressed with one of COMPRESSIONS, or,
in the compression mode 'file', the whole storage file (mcap or sqlite3) is, with zstd, as
rosbag2's file compression does it: <name>.mcap.zstd, which rosbags and rosbag2 decompress
before they read it.
"""

from collections import defaultdict
from io import BytesIO
import json
import struct
import zlib

import lz4.frame
import numpy as np
from rosbags.rosbag2 import CompressionFormat
from rosbags.rosbag2 import CompressionMode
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
import zstandard

STORAGES = {'mcap': StoragePlugin.MCAP, 'sqlite3': StoragePlugin.SQLITE3}
# --compression: of the mcap chunks; sqlite3 bags are not compressed. zstd at level 1, its
# fastest standard level: on the chunks of the tool's outputs level 3 compressed under 2 % more
# at 0.7 to 0.9 times the speed.
COMPRESSIONS = ('none', 'zstd', 'lz4')
DEFAULT_COMPRESSION = 'zstd'
ZSTD_LEVEL = 1
# --compression-mode: 'chunk', each mcap chunk compressed (readers seek and read chunk by chunk);
# 'file', the whole storage file compressed with zstd (rosbag2's compression_mode file; mcap
# chunks then uncompressed): smaller, because MCAP never compresses the message index that
# follows each chunk, 16 bytes per message, but a reader must decompress the whole file first.
# rosbags writes the file at zstd's default level, 3.
COMPRESSION_MODES = ('chunk', 'file')
DEFAULT_COMPRESSION_MODE = 'chunk'
FILE_COMPRESSION = 'zstd'

# rosbags' McapWriter closes a chunk once it holds this many bytes.
MCAP_CHUNK_BYTES = 2 ** 20
MCAP_MESSAGE_OPCODE = 0x05
MCAP_MESSAGE_INDEX_OPCODE = 0x07
MCAP_CHUNK_OPCODE = 0x06
MCAP_DATA_END_OPCODE = 0x0F
MCAP_FOOTER_OPCODE = 0x02
MCAP_MAGIC = b'\x89MCAP0\r\n'
# Opcode and length of a record, the fields of the DataEnd record and of the Footer record.
MCAP_RECORD_PREFIX = struct.Struct('<BQ')
MCAP_DATA_END = struct.Struct('<BQI')
MCAP_FOOTER = struct.Struct('<BQQQI')


def _chunk_compressor(compression):
    """Return (the chunk record's compression field, a compressor of bytes) of a COMPRESSIONS."""
    if compression == 'zstd':
        return 'zstd', zstandard.ZstdCompressor(level=ZSTD_LEVEL).compress
    if compression == 'lz4':
        return 'lz4', lz4.frame.compress
    if compression == 'none':
        return '', bytes
    raise ValueError(f'unknown chunk compression {compression!r}: expected one of '
                     f'{", ".join(COMPRESSIONS)}')


def check_compression(compression, compression_mode):
    """Raise ValueError unless compression and compression_mode make a valid pair."""
    _chunk_compressor(compression)
    if compression_mode not in COMPRESSION_MODES:
        raise ValueError(f'unknown compression mode {compression_mode!r}: expected one of '
                         f'{", ".join(COMPRESSION_MODES)}')
    if compression_mode == 'file' and compression != FILE_COMPRESSION:
        raise ValueError(f'compression mode file compresses with {FILE_COMPRESSION} only (as '
                         f'rosbag2 does), not {compression}')


class _Crc32File:
    """A binary file being written that keeps the CRC-32 of every byte written to it."""

    def __init__(self, file, crc):
        self.file = file
        self.crc = crc

    def write(self, data):
        """Write data (bytes or a buffer); return the count written."""
        self.crc = zlib.crc32(data, self.crc)
        return self.file.write(data)

    def tell(self):
        """Return the position, bytes from the start of the file."""
        return self.file.tell()

    def close(self):
        """Close the file."""
        self.file.close()


class _McapBulkStorage(McapWriter):
    """McapWriter whose chunks and message indexes are built as numpy arrays, with CRCs."""

    def __init__(self, path, compression):
        super().__init__(path, compression)
        # rosbags has written the magic and the header record: their CRC starts the data
        # section's, which the file then keeps as it is written.
        self.bio.flush()
        self.bio = _Crc32File(self.bio, zlib.crc32(self.path.read_bytes()))

    def compress_chunks(self, compression):
        """Compress the chunks closed from now on as compression, one of COMPRESSIONS."""
        self.compression, self.compressor = _chunk_compressor(compression)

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
        write_uint32(rec, zlib.crc32(chunk_data))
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

    def close(self, version, metadata):
        """Close as rosbags does, then write the data section's and the summary's CRCs."""
        if self.chunk.bio.tell():
            self.close_chunk()
        # What rosbags writes from here to its DataEnd record (the rosbag2 metadata record) is
        # read back to complete the data section's CRC.
        known_end, known_crc = self.bio.tell(), self.bio.crc
        super().close(version, metadata)
        with open(self.path, 'r+b') as file:
            _write_data_end_and_summary_crcs(file, known_end, known_crc)


def _write_data_end_and_summary_crcs(file, known_end, known_crc):
    """
    Write the CRCs of the data section and of the summary into a closed mcap file.

    known_crc: the CRC-32 of the file's bytes before known_end, in the data section.
    """
    file.seek(-MCAP_FOOTER.size - len(MCAP_MAGIC), 2)
    footer_start = file.tell()
    opcode, length, summary_start, _, _ = MCAP_FOOTER.unpack(file.read(MCAP_FOOTER.size))
    data_end_start = summary_start - MCAP_DATA_END.size
    file.seek(data_end_start)
    if ((opcode, length) != (MCAP_FOOTER_OPCODE, MCAP_FOOTER.size - MCAP_RECORD_PREFIX.size)
            or MCAP_DATA_END.unpack(file.read(MCAP_DATA_END.size))[:2] != (
                MCAP_DATA_END_OPCODE, MCAP_DATA_END.size - MCAP_RECORD_PREFIX.size)):
        raise RuntimeError(f'{file.name}: not the mcap layout rosbags 0.11.9 writes')
    file.seek(known_end)
    data_crc = zlib.crc32(file.read(data_end_start - known_end), known_crc)
    file.seek(data_end_start + MCAP_RECORD_PREFIX.size)
    file.write(struct.pack('<I', data_crc))
    file.seek(summary_start)
    # Through the footer's summary_offset_start: all of it but its CRC and the magic after it.
    summary = file.read(footer_start + MCAP_FOOTER.size - 4 - summary_start)
    file.write(struct.pack('<I', zlib.crc32(summary)))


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
    """
    rosbags Writer with write_rows(): many fixed-size messages per call; mcap with CRCs.

    compression: of the mcap chunks, one of COMPRESSIONS (ignored by sqlite3), or, with
    compression_mode 'file', of the whole file (mcap or sqlite3), which must be zstd.
    """

    STORAGE_PLUGINS = {StoragePlugin.SQLITE3: _Sqlite3BulkStorage,
                       StoragePlugin.MCAP: _McapBulkStorage}

    def __init__(self, path, *, version, storage_plugin, compression=DEFAULT_COMPRESSION,
                 compression_mode=DEFAULT_COMPRESSION_MODE):
        super().__init__(path, version=version, storage_plugin=storage_plugin)
        check_compression(compression, compression_mode)  # before anything is written
        self.chunk_compression = compression if compression_mode == 'chunk' else 'none'
        if compression_mode == 'file':
            self.set_compression(CompressionMode.FILE, CompressionFormat.ZSTD)

    def open(self):  # noqa: A003 the name of rosbags' Writer.open
        """Open as rosbags does; mcap chunks are compressed with the writer's compression."""
        super().open()
        if self.storage_plugin == StoragePlugin.MCAP:
            self.storage.compress_chunks(self.chunk_compression)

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
