"""Test helpers: a lockstep clock source standing in for the simulator, and recording readers."""

from __future__ import annotations

from hri.router import wait_until  # noqa: F401 (also used by importers of this module)
import time

from hri.service import Barrier
from schemas.enums import EventKind
from schemas.perception import Clock, PerceptionEvent


def drive(bus, ticks: int, participants: list[str], *, dt: float = 0.1, scenario: str = "",
          label_every: int = 5, timeout: float = 30.0) -> list[int]:
    """Publish ``ticks`` lockstep ticks (a label event every few ticks, then the clock); wait acks.

    Returns the ticks whose acks were late (empty when every participant kept up).
    """
    barrier = Barrier(bus)
    late = []
    for t in range(ticks):
        now = round(t * dt, 9)
        if t % label_every == 0:
            bus.publish("perception/events", PerceptionEvent(kind=EventKind.LABEL, label=f"mark_{t}"), stamp=now)
        bus.publish("clock", Clock(tick=t, time=now, dt=dt, scenario=scenario, participants=participants,
                                   finished=t == ticks - 1), stamp=now)
        if participants and barrier.wait(t, set(participants), timeout):
            late.append(t)
    return late


def rewrite(src, dst, change=None, chunk_size: int = 256 * 1024) -> int:
    """Copy a recording, passing each message through ``change(recorded) -> bytes | None``.

    Returns how many messages were changed (``None`` keeps a message as it is).
    """
    from hri.recording import Recording, RecordingWriter

    rec = Recording(src)
    msgs = list(rec.messages())
    meta = dict(rec.start_metadata)
    ns = meta.pop("namespace", "hri")
    changed = 0
    with RecordingWriter(dst, ns, metadata=meta, chunk_size=chunk_size) as w:
        for m in msgs:
            data = change(m) if change else None
            if data is not None:
                changed += 1
            w.write(m.key, data if data is not None else m.data, m.log_time)
    return changed
