"""``hri log info`` and ``hri log export``: what a recording holds, and its messages as JSONL/CSV."""

from __future__ import annotations

import csv
import io
import json
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field
from datetime import datetime, timezone
from typing import IO, Any

from .reader import Recorded, Recording
from .selection import KeyFilter, Window


@dataclass
class ChannelSummary:
    key: str
    schema: str
    encoding: str
    count: int = 0
    first_stamp: float | None = None
    last_stamp: float | None = None


@dataclass
class Info:
    path: str
    size: int
    status: str
    problems: list[str]
    metadata: dict[str, dict[str, str]]
    messages: int
    log_start: int | None
    log_end: int | None
    channels: list[ChannelSummary] = field(default_factory=list)

    def as_dict(self) -> dict[str, Any]:
        return {
            "path": self.path, "size": self.size, "status": self.status, "problems": self.problems,
            "metadata": self.metadata, "messages": self.messages,
            "log_time": {"start": _iso(self.log_start), "end": _iso(self.log_end),
                         "seconds": _span(self.log_start, self.log_end)},
            "channels": [c.__dict__ for c in self.channels],
        }

    def render(self) -> str:
        lines = [f"file:      {self.path} ({self.size} bytes)", f"status:    {self.status}"]
        lines += [f"  problem: {p}" for p in self.problems]
        lines.append(f"messages:  {self.messages}")
        lines.append(f"received:  {_iso(self.log_start)} .. {_iso(self.log_end)} "
                     f"({_span(self.log_start, self.log_end):.3f} s)")
        stamps = [c.first_stamp for c in self.channels if c.first_stamp is not None]
        ends = [c.last_stamp for c in self.channels if c.last_stamp is not None]
        if stamps:
            lines.append(f"sim time:  {min(stamps):.3f} .. {max(ends):.3f} s")
        for name, md in self.metadata.items():
            lines.append(f"metadata {name}:")
            lines += [f"  {k}: {v}" for k, v in md.items() if k != "settings"]
        w = max([len(c.key) for c in self.channels] + [7])
        sw = max([len(c.schema) for c in self.channels] + [6])
        lines.append(f"channels:  {len(self.channels)}")
        lines.append(f"  {'key':{w}s}  {'schema':{sw}s}  {'count':>7s}  {'first':>9s}  {'last':>9s}")
        for c in self.channels:
            lines.append(f"  {c.key:{w}s}  {c.schema or '-':{sw}s}  {c.count:7d}  {_f(c.first_stamp):>9s}  {_f(c.last_stamp):>9s}")
        return "\n".join(lines)


def _f(x: float | None) -> str:
    return "-" if x is None else f"{x:.3f}"


def _iso(ns: int | None) -> str | None:
    if ns is None:
        return None
    return datetime.fromtimestamp(ns / 1e9, timezone.utc).isoformat(timespec="milliseconds")


def _span(a: int | None, b: int | None) -> float:
    return 0.0 if a is None or b is None else (b - a) / 1e9


def info(recording: Recording) -> Info:
    """Channels, counts, time ranges, schema names, metadata and damage of a recording."""
    by_key: dict[str, ChannelSummary] = {}
    start = end = None
    for m in recording.messages():
        c = by_key.get(m.key)
        if c is None:
            ch = next((x for x in recording.channels.values() if x.topic == m.key), None)
            c = by_key[m.key] = ChannelSummary(m.key, m.schema_name, ch.message_encoding if ch else "")
        c.count += 1
        c.first_stamp = m.stamp if c.first_stamp is None else min(c.first_stamp, m.stamp)
        c.last_stamp = m.stamp if c.last_stamp is None else max(c.last_stamp, m.stamp)
        start = m.log_time if start is None else min(start, m.log_time)
        end = m.log_time if end is None else max(end, m.log_time)
    for ch in recording.channels.values():  # channels declared but without messages
        by_key.setdefault(ch.topic, ChannelSummary(ch.topic, ch.schema_name, ch.message_encoding))
    return Info(str(recording.path), recording.size, recording.status, recording.problems(), recording.metadata,
                recording.count, start, end, sorted(by_key.values(), key=lambda c: c.key))


def select(recording: Recording, keys: KeyFilter, window: Window) -> Iterator[Recorded]:
    for m in recording.messages():
        if keys(m.key) and window(m):
            yield m


def row(m: Recorded) -> dict[str, Any]:
    return {"key": m.key, "log_time": m.log_time, "stamp": m.stamp, "schema": m.schema_name,
            "message": m.json if m.json is not None else m.data.decode(errors="replace")}


def export_jsonl(messages: Iterable[Recorded], out: IO[str]) -> int:
    n = 0
    for m in messages:
        out.write(json.dumps(row(m), separators=(",", ":")) + "\n")
        n += 1
    return n


def flatten(value: Any, prefix: str = "") -> dict[str, Any]:
    """Nested dicts as dotted columns; lists stay JSON text (a cell per list)."""
    if isinstance(value, dict):
        out: dict[str, Any] = {}
        for k, v in value.items():
            out.update(flatten(v, f"{prefix}.{k}" if prefix else str(k)))
        return out
    if isinstance(value, list):
        return {prefix: json.dumps(value, separators=(",", ":"))}
    return {prefix or "value": value}


def export_csv(messages: Iterable[Recorded], out: IO[str]) -> int:
    """One row per message: key, log_time, stamp, schema, then the message's fields flattened."""
    rows = []
    columns: dict[str, None] = {"key": None, "log_time": None, "stamp": None, "schema": None}
    for m in messages:
        r = {"key": m.key, "log_time": m.log_time, "stamp": m.stamp, "schema": m.schema_name}
        body = m.json
        r.update(flatten(body) if isinstance(body, dict) else {"value": m.data.decode(errors="replace")})
        for c in r:
            columns.setdefault(c, None)
        rows.append(r)
    w = csv.DictWriter(out, fieldnames=list(columns), extrasaction="ignore", lineterminator="\n")
    w.writeheader()
    for r in rows:
        w.writerow(r)
    return len(rows)


def export(messages: Iterable[Recorded], fmt: str, out: IO[str] | None = None) -> tuple[int, str | None]:
    buf = out or io.StringIO()
    n = export_jsonl(messages, buf) if fmt == "jsonl" else export_csv(messages, buf)
    return n, None if out is not None else buf.getvalue()
