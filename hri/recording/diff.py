"""Key-by-key comparison of recorded outputs with replayed ones (the determinism check).

Two messages are the same when their JSON bodies are equal and their headers agree on schema,
version and stamp; ``header.source`` and ``header.seq`` are ignored (a restarted service counts
again from 0, and the source of a replayed message is the same service anyway). The first
difference, in simulation time, is shown as the field path that differs and a unified diff of
the two messages as pretty JSON.
"""

from __future__ import annotations

import difflib
import json
import math
from collections import defaultdict
from dataclasses import dataclass, field
from typing import Any

IGNORED_HEADER = ("source", "seq")


def normalized(message: Any) -> Any:
    """The message without the header fields that may legitimately differ."""
    if isinstance(message, (bytes, bytearray, str)):
        try:
            message = json.loads(message)
        except ValueError:
            return {"<not json>": message.decode(errors="replace") if isinstance(message, (bytes, bytearray)) else message}
    if isinstance(message, dict) and isinstance(message.get("header"), dict):
        message = {**message, "header": {k: v for k, v in message["header"].items() if k not in IGNORED_HEADER}}
    return message


def first_path(a: Any, b: Any, path: str = "") -> str | None:
    """Dotted path of the first place where ``a`` and ``b`` differ (None when equal)."""
    if isinstance(a, dict) and isinstance(b, dict):
        for k in list(a) + [k for k in b if k not in a]:
            if k not in a or k not in b:
                return f"{path}.{k}".lstrip(".")
            p = first_path(a[k], b[k], f"{path}.{k}")
            if p is not None:
                return p
        return None
    if isinstance(a, list) and isinstance(b, list):
        for i, (x, y) in enumerate(zip(a, b)):
            p = first_path(x, y, f"{path}[{i}]")
            if p is not None:
                return p
        return f"{path}[{min(len(a), len(b))}]".lstrip(".") if len(a) != len(b) else None
    if type(a) is not type(b) and not (isinstance(a, (int, float)) and isinstance(b, (int, float))):
        return path.lstrip(".") or "<message>"
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return None
    return None if a == b else (path.lstrip(".") or "<message>")


def _pretty(x: Any) -> list[str]:
    return json.dumps(x, indent=2, sort_keys=True, default=str).splitlines()


@dataclass
class Difference:
    """One message that is not the same: ``differs``, ``missing`` (not replayed) or ``extra``."""

    key: str
    position: int
    kind: str
    stamp: float
    expected: Any = None
    actual: Any = None
    path: str | None = None

    def render(self, context: int = 3, max_lines: int = 80) -> str:
        text = self._render(context).splitlines()
        if len(text) > max_lines:
            text = text[:max_lines] + [f"  ... ({len(text) - max_lines} more diff lines)"]
        return "\n".join(text)

    def _render(self, context: int) -> str:
        head = f"{self.key} message #{self.position} (stamp {self.stamp:.3f} s): "
        if self.kind == "missing":
            return head + "recorded but not published by the replayed services:\n" + "\n".join(
                "  " + line for line in _pretty(self.expected))
        if self.kind == "extra":
            return head + "published by the replayed services but not in the recording:\n" + "\n".join(
                "  " + line for line in _pretty(self.actual))
        diff = difflib.unified_diff(_pretty(self.expected), _pretty(self.actual), "recorded", "replayed",
                                    n=context, lineterm="")
        return head + f"differs at '{self.path}'\n" + "\n".join("  " + line for line in diff)


@dataclass
class KeyCount:
    recorded: int = 0
    replayed: int = 0
    same: int = 0


@dataclass
class Comparison:
    keys: dict[str, KeyCount] = field(default_factory=dict)
    differences: list[Difference] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return not self.differences

    @property
    def first(self) -> Difference | None:
        return min(self.differences, key=lambda d: (d.stamp, d.position, d.key)) if self.differences else None

    def table(self) -> str:
        w = max([len(k) for k in self.keys] + [3])
        rows = [f"{'key':{w}s} {'recorded':>9s} {'replayed':>9s} {'same':>9s}"]
        for k in sorted(self.keys):
            c = self.keys[k]
            mark = "" if c.recorded == c.replayed == c.same else "  <-"
            rows.append(f"{k:{w}s} {c.recorded:9d} {c.replayed:9d} {c.same:9d}{mark}")
        return "\n".join(rows)


def _stamp(msg: Any) -> float:
    try:
        return float(msg["header"]["stamp"])
    except (TypeError, KeyError, ValueError):
        return math.inf


def compare(expected: list[tuple[str, Any]], actual: list[tuple[str, Any]]) -> Comparison:
    """Compare ``(key, message)`` sequences (messages as bytes, str or dicts), key by key, in order."""
    exp: dict[str, list[Any]] = defaultdict(list)
    act: dict[str, list[Any]] = defaultdict(list)
    for k, m in expected:
        exp[k].append(normalized(m))
    for k, m in actual:
        act[k].append(normalized(m))
    out = Comparison()
    for key in sorted(set(exp) | set(act)):
        e, a = exp.get(key, []), act.get(key, [])
        count = out.keys[key] = KeyCount(recorded=len(e), replayed=len(a))
        for i in range(max(len(e), len(a))):
            if i >= len(a):
                out.differences.append(Difference(key, i, "missing", _stamp(e[i]), expected=e[i]))
            elif i >= len(e):
                out.differences.append(Difference(key, i, "extra", _stamp(a[i]), actual=a[i]))
            else:
                path = first_path(e[i], a[i])
                if path is None:
                    count.same += 1
                else:
                    out.differences.append(Difference(key, i, "differs", min(_stamp(e[i]), _stamp(a[i])),
                                                      expected=e[i], actual=a[i], path=path))
    return out
