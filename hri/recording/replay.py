"""Publish recorded messages back on a bus: at recorded speed, at a multiple, or in lockstep.

The replayer takes the clock-source role of the simulator (architecture 4, lockstep): messages
are published as recorded (bytes untouched, so headers, stamps and sources are those of the
run), in file order. Pacing:

* ``speed > 0`` — the gaps between receive times of the recording, divided by ``speed``;
* ``speed == 0`` (``--fast``) — as fast as the services keep up: after each ``clock`` the replayer
  waits, like the simulator, for the ``sync/ack`` of that tick from the participants that are
  running (:class:`hri.service.Barrier`); without clock messages, as fast as the bus accepts.

Recorded ``sync/ack`` messages are not replayed unless asked for (the live services produce
their own), and recorder annotations (liveliness) never are.
"""

from __future__ import annotations

import logging
import threading
import time
from collections import Counter
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field

from .reader import Recorded
from .selection import KeyFilter, Window, is_annotation

log = logging.getLogger("hri.replay")


@dataclass
class ReplayStats:
    published: int = 0
    ticks: int = 0
    first_time: float | None = None
    last_time: float | None = None
    wall_seconds: float = 0.0
    late: Counter = field(default_factory=Counter)

    @property
    def sim_seconds(self) -> float:
        if self.first_time is None or self.last_time is None:
            return 0.0
        return self.last_time - self.first_time

    @property
    def speed_x(self) -> float:
        """Simulated seconds replayed per wall second."""
        return self.sim_seconds / self.wall_seconds if self.wall_seconds > 0 else float("inf")


def clock_of(m: Recorded) -> dict | None:
    j = m.json
    return j if isinstance(j, dict) and isinstance(j.get("tick"), int) else None


class Replayer:
    """Replays ``messages`` (an iterable of :class:`Recorded`) on ``bus``."""

    def __init__(self, bus, ns: str, *, speed: float = 1.0, keys: KeyFilter | None = None, window: Window | None = None,
                 with_acks: bool = False, running: Callable[[], set[str]] | None = None,
                 ack_timeout: float = 30.0, stop: threading.Event | None = None) -> None:
        if speed < 0:
            raise ValueError("speed must be >= 0 (0 = as fast as the services keep up)")
        self.bus = bus
        self.ns = ns
        self.speed = speed
        self.keys = keys or KeyFilter()
        self.window = window or Window()
        self.with_acks = with_acks
        self.running = running
        self.ack_timeout = ack_timeout
        self.stop = stop or threading.Event()
        self.stats = ReplayStats()
        self._barrier = None
        self._clock_key = f"{ns}/clock"
        self._ack_prefix = f"{ns}/sync/ack/"

    def selected(self, m: Recorded) -> bool:
        if is_annotation(self.ns, m.key):
            return False
        if not self.with_acks and m.key.startswith(self._ack_prefix):
            return False
        return self.keys(m.key) and self.window(m)

    def barrier(self):
        if self._barrier is None:
            from hri.service import Barrier

            self._barrier = Barrier(self.bus)
        return self._barrier

    def run(self, messages: Iterable[Recorded]) -> ReplayStats:
        if self.speed == 0:
            self.barrier()
        t0_log: int | None = None
        w0 = time.monotonic()
        running = self.running() if (self.speed == 0 and self.running) else None
        for m in messages:
            if self.stop.is_set():
                break
            if not self.selected(m):
                continue
            if self.speed > 0:
                if t0_log is None:
                    t0_log, w0 = m.log_time, time.monotonic()
                delay = w0 + (m.log_time - t0_log) / 1e9 / self.speed - time.monotonic()
                if delay > 0 and self.stop.wait(delay):
                    break
            self.publish(m)
            if m.key == self._clock_key:
                self._on_clock(m, running)
        self.stats.wall_seconds = time.monotonic() - w0
        return self.stats

    def publish(self, m: Recorded) -> None:
        self.bus.publish_raw(m.key, m.data)
        self.stats.published += 1

    def _on_clock(self, m: Recorded, running: set[str] | None) -> None:
        clock = clock_of(m)
        if clock is None:
            return
        t = float(clock.get("time", m.stamp))
        if self.stats.first_time is None:
            self.stats.first_time = t
        self.stats.last_time = t
        self.stats.ticks += 1
        if self.speed != 0 or clock.get("mode") != "lockstep":
            return
        wait_for = set(clock.get("participants") or ())
        if running is not None:
            wait_for &= running
        if wait_for:
            late = self.barrier().wait(clock["tick"], wait_for, self.ack_timeout)
            for s in late:
                self.stats.late[s] += 1
                log.warning("%s did not ack tick %d within %.1fs", s, clock["tick"], self.ack_timeout)


def describe(stats: ReplayStats) -> str:
    late = ", ".join(f"{s} x{n}" for s, n in sorted(stats.late.items()))
    text = (f"replayed {stats.published} messages, {stats.ticks} ticks, {stats.sim_seconds:.2f} simulated s "
            f"in {stats.wall_seconds:.2f} wall s")
    if stats.sim_seconds > 0 and stats.wall_seconds > 0:
        text += f" ({stats.speed_x:.1f}x real time)"
    return text + (f"; late acks: {late}" if late else "")

