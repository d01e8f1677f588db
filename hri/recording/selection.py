"""Which recorded messages a replay or an export takes: key patterns and a time window.

* Key patterns are Zenoh key expressions (``*`` one segment, ``**`` any number), relative to the
  namespace unless they already start with it: ``perception/**`` is ``hri/perception/**``.
* ``--from`` / ``--to`` take a simulation time in seconds (the messages' ``header.stamp``) or the
  name of a timeline label (a ``perception/events`` message of kind ``label``), which stands for
  that label's stamp. The window is inclusive at both ends.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

from hri.bus import keyexpr_intersects

from .reader import Recorded, Recording


class SelectionError(ValueError):
    """A pattern or a time bound that cannot be used (e.g. a label the recording lacks)."""


def full_pattern(ns: str, pattern: str) -> str:
    p = pattern.strip().strip("/")
    if not p:
        raise SelectionError("empty key pattern")
    return p if p == ns or p.startswith(ns + "/") else f"{ns}/{p}"


@dataclass(frozen=True)
class KeyFilter:
    """``only`` (any of, if given) minus ``exclude`` (none of)."""

    only: tuple[str, ...] = ()
    exclude: tuple[str, ...] = ()

    @classmethod
    def of(cls, ns: str, only: Iterable[str] | None = None, exclude: Iterable[str] | None = None) -> "KeyFilter":
        return cls(tuple(full_pattern(ns, p) for p in only or ()), tuple(full_pattern(ns, p) for p in exclude or ()))

    def __call__(self, key: str) -> bool:
        if self.only and not any(keyexpr_intersects(p, key) for p in self.only):
            return False
        return not any(keyexpr_intersects(p, key) for p in self.exclude)


def labels(recording: Recording, ns: str) -> dict[str, float]:
    """Timeline labels of a recording and the stamp of their first occurrence."""
    out: dict[str, float] = {}
    events = f"{ns}/perception/events"
    for m in recording.messages():
        if m.key == events:
            j = m.json
            if isinstance(j, dict) and j.get("kind") == "label" and j.get("label"):
                out.setdefault(j["label"], m.stamp)
    return out


def parse_bound(text: str | None, recording: Recording, ns: str, what: str) -> float | None:
    """A ``--from`` / ``--to`` value as simulation seconds (None when not given)."""
    if text is None or text == "":
        return None
    try:
        value = float(text)
    except ValueError:
        pass
    else:
        if value < 0:
            raise SelectionError(f"{what} {text}: simulation time cannot be negative")
        return value
    found = labels(recording, ns)
    if text not in found:
        known = ", ".join(sorted(found)) or "none"
        raise SelectionError(f"{what} '{text}' is neither a time in seconds nor a label of this recording "
                             f"(labels: {known})")
    return found[text]


@dataclass(frozen=True)
class Window:
    """Inclusive window of simulation time; ``None`` bounds are open."""

    start: float | None = None
    end: float | None = None

    def __call__(self, m: Recorded) -> bool:
        t = m.stamp
        eps = 1e-9
        return (self.start is None or t >= self.start - eps) and (self.end is None or t <= self.end + eps)

    def past_end(self, m: Recorded) -> bool:
        return self.end is not None and m.stamp > self.end + 1e-9


def is_annotation(ns: str, key: str) -> bool:
    """Recorder annotations (liveliness), which are never published back on the bus."""
    return key.startswith(f"{ns}/alive/")
