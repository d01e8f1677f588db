"""The lifecycle every service follows, and the lockstep barrier.

Lifecycle (after py_trees' behaviour skeleton):

* ``__init__(settings)`` — cheap: store settings, build pure-Python cores. No bus, no I/O.
* ``setup(bus)`` — declare subscriptions and queryables; load files; open databases.
* handlers — called on the bus worker, one message at a time, in arrival order. Non-blocking.
* ``on_tick(clock)`` — called once per simulation tick, after every input of that tick was
  handled (see :class:`TickGate`). Publish the tick's outputs here when they depend on all inputs.
* ``terminate()`` — release resources; called once on shutdown, also after a failure.

Lockstep: the simulator publishes everything of tick t, then ``clock`` (t) which closes the tick,
and waits until every participant has published ``sync/ack/{service}`` for t. A service acks t
after it has handled the clock of t and the acks of t of its upstream services (those that
publish keys it subscribes to, per :mod:`hri.dataflow`). Zenoh keeps the order of messages of
one publisher session, so an upstream's ack arrives after the data it published for t.
"""

from __future__ import annotations

import logging
import signal
import threading
import time
from collections.abc import Callable
from typing import ClassVar

from schemas.perception import Clock
from schemas.sync import SyncAck

from . import dataflow
from .bus import BaseBus, Delivery

log = logging.getLogger("hri.service")


class Service:
    """Base of every service adapter. Subclasses set ``name`` and override the hooks."""

    name: ClassVar[str] = ""

    def __init__(self, settings) -> None:
        self.settings = settings
        self.bus: BaseBus | None = None

    def setup(self, bus: BaseBus) -> None:
        """Declare subscriptions; called once with a connected bus."""
        self.bus = bus

    def on_tick(self, clock: Clock) -> None:
        """Every input of tick ``clock.tick`` has been handled."""

    def terminate(self) -> None:
        """Release resources."""


class TickGate:
    """Calls ``on_tick`` and acks a tick once the clock and every upstream ack have been handled."""

    def __init__(self, bus: BaseBus, service: str, on_tick: Callable[[Clock], None], *, ack: bool = True) -> None:
        self.bus = bus
        self.service = service
        self.on_tick = on_tick
        self.ack = ack
        self.acks: dict[str, int] = {}
        self.pending: Clock | None = None
        self.last_done = -1
        self.participants: frozenset[str] = frozenset()
        self._upstream: set[str] = set()
        bus.subscribe("clock", self._on_clock)
        bus.subscribe("sync/ack/{service}", self._on_ack)

    def _on_clock(self, clock: Clock, _: Delivery) -> None:
        if clock.tick == self.last_done:
            return  # a duplicate of the tick just closed
        if clock.tick < self.last_done or (self.pending is not None and clock.tick < self.pending.tick):
            log.info("%s: clock went back to tick %d: a new run; lockstep state reset", self.service, clock.tick)
            self.acks.clear()
            self.pending = None
            self.last_done = -1
        if self.pending is not None:  # realtime: the next tick arrived first, finish the old one
            self._fire()
        parts = frozenset(getattr(clock, "participants", ()) or ())
        if parts != self.participants:
            self.participants = parts
            self._upstream = dataflow.upstream(self.service, parts) if self.service in dataflow.BY_NAME else set()
        self.pending = clock
        self._check()

    def _on_ack(self, ack: SyncAck, _: Delivery) -> None:
        if ack.service == self.service:
            return
        self.acks[ack.service] = max(ack.tick, self.acks.get(ack.service, -1))
        self._check()

    def _check(self) -> None:
        if self.pending is None:
            return
        t = self.pending.tick
        if all(self.acks.get(u, -1) >= t for u in self._upstream):
            self._fire()

    def _fire(self) -> None:
        clock, self.pending = self.pending, None
        assert clock is not None
        try:
            self.on_tick(clock)
        except Exception:
            log.exception("%s: on_tick(%d) failed", self.service, clock.tick)
        self.last_done = clock.tick
        if self.ack and clock.mode == "lockstep":
            self.bus.publish("sync/ack/{service}", SyncAck(service=self.service, tick=clock.tick),
                             stamp=clock.time, service=self.service)


class Barrier:
    """The clock source's side of lockstep: wait until every participant acked a tick."""

    def __init__(self, bus: BaseBus) -> None:
        self.bus = bus
        self.acks: dict[str, int] = {}
        self._cond = threading.Condition()
        bus.subscribe("sync/ack/{service}", self._on_ack)

    def _on_ack(self, ack: SyncAck, _: Delivery) -> None:
        with self._cond:
            self.acks[ack.service] = max(ack.tick, self.acks.get(ack.service, -1))
            self._cond.notify_all()

    def wait(self, tick: int, participants: set[str], timeout: float) -> set[str]:
        """Block until all ``participants`` acked ``tick``; return those that did not in time."""
        deadline = time.monotonic() + timeout
        with self._cond:
            while True:
                late = {p for p in participants if self.acks.get(p, -1) < tick}
                left = deadline - time.monotonic()
                if not late or left <= 0:
                    return late
                self._cond.wait(min(left, 0.5))


def run(service_cls: type[Service], settings, *, stop: threading.Event | None = None) -> int:
    """Run one service until SIGINT/SIGTERM (or ``stop`` is set). Returns an exit code."""
    from .bus import ZenohBus

    stop = stop or threading.Event()
    if threading.current_thread() is threading.main_thread():
        for sig in (signal.SIGINT, signal.SIGTERM):
            signal.signal(sig, lambda *_: stop.set())
    service = service_cls(settings)
    bus = ZenohBus(service_cls.name, settings)
    try:
        service.setup(bus)
        spec = dataflow.BY_NAME.get(service_cls.name)
        TickGate(bus, service_cls.name, service.on_tick, ack=spec is None or spec.barrier)
        bus.announce()
        log.info("%s up (namespace %s)", service_cls.name, settings.namespace)
        while not stop.wait(0.2):
            pass
        return 0
    finally:
        try:
            service.terminate()
        finally:
            bus.close()
            log.info("%s down", service_cls.name)
