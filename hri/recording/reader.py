"""A reader of MCAP recordings that recovers what is intact and says where a file is broken.

The file is read record by record (the MCAP framing is ``opcode:u8 length:u64 body``), not with
the summary-first reader, so a recording cut short by SIGKILL or a full disk yields every chunk
finished before the cut. Damage is reported as :class:`Damage` entries naming the byte offset:

* a record cut off by the end of the file (*truncated*: a recording that was not closed);
* a chunk whose CRC, compression or inner records are wrong (*damaged*): that chunk is skipped
  and reading goes on with the next record, since the framing is still sound;
* a record header that makes no sense (unknown opcode, length past the end of a closed file):
  reading resumes at the next chunk listed in the file's summary, when the footer is intact.

Channel and schema definitions lost with a damaged chunk are taken from the summary (the
writer repeats them there); messages whose channel stays unknown are counted and reported.
"""

from __future__ import annotations

import io
import json
import struct
import zlib
from collections import Counter
from collections.abc import Iterator
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import Any

import zstandard
from mcap.data_stream import ReadDataStream
from mcap.opcode import Opcode
from mcap.records import Channel, Chunk, ChunkIndex, Footer, Message, Metadata, MetadataIndex, Schema

MAGIC = bytes([137, 77, 67, 65, 80, 48, 13, 10])
_KNOWN = {int(o) for o in Opcode}
_HEAD = struct.Struct("<BQ")


class RecordingError(Exception):
    """The file cannot be read as a recording at all (missing, empty, not MCAP)."""


@dataclass(frozen=True)
class ChannelInfo:
    id: int
    topic: str
    message_encoding: str
    schema_name: str
    schema_encoding: str
    metadata: dict[str, str] = field(default_factory=dict)


@dataclass(frozen=True)
class Recorded:
    """One recorded message: its key, raw JSON payload, receive time and stamp (both ns)."""

    key: str
    data: bytes
    log_time: int
    publish_time: int
    sequence: int
    schema_name: str
    index: int

    @property
    def stamp(self) -> float:
        """Simulation time of the message (its ``header.stamp``), in seconds."""
        return self.publish_time / 1e9

    @cached_property
    def json(self) -> Any:
        try:
            return json.loads(self.data)
        except ValueError:
            return None

    @property
    def header(self) -> dict:
        j = self.json
        return (j.get("header") or {}) if isinstance(j, dict) else {}

    @property
    def source(self) -> str | None:
        return self.header.get("source")


@dataclass(frozen=True)
class Damage:
    """Where and how a file is broken, and what was lost."""

    offset: int
    kind: str
    reason: str

    def __str__(self) -> str:
        return f"byte {self.offset}: {self.kind}: {self.reason}"


class Recording:
    """An MCAP recording on disk. Iterate :meth:`messages`; then read :attr:`damage` etc.

    ``metadata`` maps metadata record names to their dicts; ``channels`` maps channel ids to
    :class:`ChannelInfo`; ``complete`` is True when the file ends with a footer and magic.
    """

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        if not self.path.exists():
            raise RecordingError(f"{self.path}: no such recording")
        if self.path.is_dir():
            raise RecordingError(f"{self.path} is a directory, not an MCAP file")
        self.size = self.path.stat().st_size
        with open(self.path, "rb") as f:
            head = f.read(len(MAGIC))
        if len(head) < len(MAGIC):
            raise RecordingError(f"{self.path}: empty or cut off before the MCAP magic ({self.size} bytes)")
        if head != MAGIC:
            raise RecordingError(f"{self.path} is not an MCAP file (bad magic {head[:8]!r})")
        self._reset()
        self._read = False

    def _reset(self) -> None:
        self.metadata: dict[str, dict[str, str]] = {}
        self.schemas: dict[int, Schema] = {}
        self.channels: dict[int, ChannelInfo] = {}
        self._raw_channels: dict[int, Channel] = {}
        self.damage: list[Damage] = []
        self.complete = False
        self.count = 0
        self.unknown_channel: Counter = Counter()
        self._summary: dict | None = None
        self._summary_loaded = False

    # -- status ---------------------------------------------------------------------------------
    @property
    def status(self) -> str:
        """``complete``, ``truncated`` (not closed, e.g. SIGKILL) or ``damaged`` (corrupt bytes)."""
        if not self._read:
            self.scan()
        if any(d.kind != "truncated" for d in self.damage):
            return "damaged"
        if not self.complete or self.damage:
            return "truncated"
        return "complete"

    def problems(self) -> list[str]:
        if not self._read:
            self.scan()
        out = [str(d) for d in self.damage]
        for cid, n in sorted(self.unknown_channel.items()):
            out.append(f"{n} message(s) on channel {cid}, whose definition was lost with a damaged part; skipped")
        return out

    def scan(self) -> "Recording":
        """Read the whole file once (fills metadata, channels, damage, count)."""
        for _ in self.messages():
            pass
        return self

    @property
    def start_metadata(self) -> dict[str, str]:
        from .writer import METADATA_START

        if METADATA_START not in self.metadata and not self._read:
            # The recorder writes it before the first message: read just far enough to meet it
            # (a selection needs the namespace before the messages are read).
            it = self.messages()
            for _ in it:
                if METADATA_START in self.metadata:
                    break
            found = dict(self.metadata.get(METADATA_START, {}))
            it.close()
            self._reset()
            self._read = False
            self.metadata[METADATA_START] = found
        return self.metadata.get(METADATA_START, {})

    # -- reading --------------------------------------------------------------------------------
    def messages(self) -> Iterator[Recorded]:
        """Every intact message in file order (= receive order). Damage is collected on the way."""
        self._reset()
        with open(self.path, "rb") as f:
            f.seek(len(MAGIC))
            pos = len(MAGIC)
            while True:
                head = f.read(_HEAD.size)
                if not head:
                    self._note(pos, "truncated", "the file ends without a footer: the recording was not "
                               "closed (killed, or still being written); everything before is intact")
                    break
                if len(head) < _HEAD.size:
                    self._note(pos, "truncated", f"a record header is cut off ({len(head)} of 9 bytes)")
                    break
                opcode, length = _HEAD.unpack(head)
                left = self.size - pos - _HEAD.size
                if opcode not in _KNOWN or opcode == Opcode.FOOTER and length != 20:
                    yield from self._resync(pos, f"unknown record type 0x{opcode:02x}" if opcode not in _KNOWN
                                            else "malformed footer")
                    break
                if length > left:
                    if self._tail_ok():
                        yield from self._resync(pos, f"{_name(opcode)} record claims {length} bytes, "
                                                f"only {left} remain")
                    else:
                        self._note(pos, "truncated", f"the last {_name(opcode)} record is cut off "
                                   f"({left} of {length} bytes): its messages are lost, everything before is intact")
                    break
                body = f.read(length)
                if opcode == Opcode.DATA_END:
                    self.complete = self._tail_ok()
                    if not self.complete:
                        self._note(pos, "truncated", "the summary section after the data is cut off")
                    break
                if opcode == Opcode.FOOTER:
                    self.complete = True
                    break
                yield from self._record(opcode, body, pos)
                pos += _HEAD.size + length
        self._read = True

    def _record(self, opcode: int, body: bytes, pos: int) -> Iterator[Recorded]:
        try:
            stream = ReadDataStream(io.BytesIO(body))
            if opcode == Opcode.CHUNK:
                yield from self._chunk(Chunk.read(stream), pos)
            elif opcode == Opcode.SCHEMA:
                self._add_schema(Schema.read(stream))
            elif opcode == Opcode.CHANNEL:
                self._add_channel(Channel.read(stream))
            elif opcode == Opcode.MESSAGE:
                m = self._message(Message.read(stream, len(body)))
                if m is not None:
                    yield m
            elif opcode == Opcode.METADATA:
                md = Metadata.read(stream)
                self.metadata[md.name] = dict(md.metadata)
        except _Broken as exc:
            self._note(pos, "damaged", str(exc))
        except Exception as exc:  # any parse error of one record: skip it, framing is intact
            self._note(pos, "damaged", f"{_name(opcode)} record does not parse ({type(exc).__name__}: {exc}); skipped")

    def _chunk(self, chunk: Chunk, pos: int) -> Iterator[Recorded]:
        what = f"chunk of {_ns_range(chunk.message_start_time, chunk.message_end_time)}"
        if chunk.compression == "zstd":
            try:
                data = zstandard.ZstdDecompressor().decompress(chunk.data, max_output_size=chunk.uncompressed_size)
            except zstandard.ZstdError as exc:
                raise _Broken(f"{what} does not decompress ({exc}); its messages are lost") from None
        elif chunk.compression == "":
            data = chunk.data
        else:
            raise _Broken(f"{what} uses unsupported compression '{chunk.compression}'")
        if len(data) != chunk.uncompressed_size or (chunk.uncompressed_crc and zlib.crc32(data) != chunk.uncompressed_crc):
            raise _Broken(f"{what} fails its CRC check; its messages are lost")
        out: list[Recorded] = []
        stream = ReadDataStream(io.BytesIO(data))
        n = len(data)
        try:
            while stream.count < n:
                opcode = stream.read1()
                length = stream.read8()
                start = stream.count
                if opcode == Opcode.MESSAGE:
                    m = self._message(Message.read(stream, length))
                    if m is not None:
                        out.append(m)
                elif opcode == Opcode.CHANNEL:
                    self._add_channel(Channel.read(stream))
                elif opcode == Opcode.SCHEMA:
                    self._add_schema(Schema.read(stream))
                rest = length - (stream.count - start)
                if rest > 0:
                    stream.read(rest)
        except Exception as exc:
            raise _Broken(f"{what} holds a malformed record ({type(exc).__name__}); its messages are lost") from None
        yield from out

    def _add_schema(self, s: Schema) -> None:
        self.schemas.setdefault(s.id, s)

    def _add_channel(self, c: Channel) -> None:
        if c.id in self.channels:
            return
        self._raw_channels[c.id] = c
        s = self.schemas.get(c.schema_id)
        self.channels[c.id] = ChannelInfo(c.id, c.topic, c.message_encoding, s.name if s else "",
                                          s.encoding if s else "", dict(c.metadata))

    def _message(self, m: Message) -> Recorded | None:
        ch = self.channels.get(m.channel_id)
        if ch is None and self._load_summary():
            ch = self.channels.get(m.channel_id)
        if ch is None:
            self.unknown_channel[m.channel_id] += 1
            return None
        rec = Recorded(ch.topic, m.data, m.log_time, m.publish_time, m.sequence, ch.schema_name, self.count)
        self.count += 1
        return rec

    def _note(self, offset: int, kind: str, reason: str) -> None:
        self.damage.append(Damage(offset, kind, reason))

    # -- summary (for recovery after damage) ----------------------------------------------------
    def _tail_ok(self) -> bool:
        if self.size < 2 * len(MAGIC) + _HEAD.size + 20:
            return False
        with open(self.path, "rb") as f:
            f.seek(self.size - len(MAGIC))
            return f.read(len(MAGIC)) == MAGIC

    def _load_summary(self) -> bool:
        """Schemas, channels, chunk and metadata indexes of a closed file; False if unavailable."""
        if self._summary_loaded:
            return self._summary is not None
        self._summary_loaded = True
        if not self._tail_ok():
            return False
        try:
            with open(self.path, "rb") as f:
                f.seek(self.size - len(MAGIC) - _HEAD.size - 20)
                opcode, length = _HEAD.unpack(f.read(_HEAD.size))
                if opcode != Opcode.FOOTER or length != 20:
                    return False
                footer = Footer.read(ReadDataStream(io.BytesIO(f.read(20))))
                if not footer.summary_start or footer.summary_start >= self.size:
                    return False
                f.seek(footer.summary_start)
                data = f.read(self.size - len(MAGIC) - _HEAD.size - 20 - footer.summary_start)
        except (OSError, struct.error, ValueError):
            return False
        chunks, metas = [], []
        stream = ReadDataStream(io.BytesIO(data))
        try:
            while stream.count < len(data):
                opcode, length = stream.read1(), stream.read8()
                start = stream.count
                if opcode == Opcode.SCHEMA:
                    self._add_schema(Schema.read(stream))
                elif opcode == Opcode.CHANNEL:
                    ch = Channel.read(stream)
                    self._add_channel(ch)
                elif opcode == Opcode.CHUNK_INDEX:
                    chunks.append(ChunkIndex.read(stream))
                elif opcode == Opcode.METADATA_INDEX:
                    metas.append(MetadataIndex.read(stream))
                rest = length - (stream.count - start)
                if rest > 0:
                    stream.read(rest)
        except Exception:
            pass
        # channels seen before their schema: refresh names
        for cid, c in self._raw_channels.items():
            s = self.schemas.get(c.schema_id)
            if s is not None and not self.channels[cid].schema_name:
                self.channels[cid] = ChannelInfo(cid, c.topic, c.message_encoding, s.name, s.encoding, dict(c.metadata))
        self._summary = {"chunks": chunks, "metadata": metas}
        return True

    def _resync(self, pos: int, reason: str) -> Iterator[Recorded]:
        if not self._load_summary():
            self._note(pos, "damaged", f"{reason}; the file has no intact summary to resume from, "
                       "so nothing after this point can be read")
            return
        assert self._summary is not None
        later = [c for c in self._summary["chunks"] if c.chunk_start_offset > pos]
        self._note(pos, "damaged", f"{reason}; resuming at the {len(later)} later chunk(s) listed in the summary")
        with open(self.path, "rb") as f:
            for m in self._summary["metadata"]:
                if m.offset > pos and m.name not in self.metadata:
                    f.seek(m.offset)
                    head = f.read(_HEAD.size)
                    if len(head) == _HEAD.size:
                        yield from self._record(Opcode.METADATA, f.read(_HEAD.unpack(head)[1]), m.offset)
            for c in later:
                f.seek(c.chunk_start_offset)
                head = f.read(_HEAD.size)
                if len(head) < _HEAD.size or _HEAD.unpack(head)[0] != Opcode.CHUNK:
                    self._note(c.chunk_start_offset, "damaged", "the summary points at a chunk that is not there")
                    continue
                yield from self._record(Opcode.CHUNK, f.read(_HEAD.unpack(head)[1]), c.chunk_start_offset)
        self.complete = True


class _Broken(Exception):
    pass


def _name(opcode: int) -> str:
    try:
        return Opcode(opcode).name
    except ValueError:
        return f"0x{opcode:02x}"


def _ns_range(a: int, b: int) -> str:
    """A chunk's receive-time range, readable (UTC)."""
    from datetime import datetime, timezone

    fa = datetime.fromtimestamp(a / 1e9, timezone.utc).strftime("%Y-%m-%d %H:%M:%S.%f")[:-3]
    fb = datetime.fromtimestamp(b / 1e9, timezone.utc).strftime("%H:%M:%S.%f")[:-3]
    return f"messages received {fa}..{fb} UTC"
