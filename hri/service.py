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

Runs and rejoins (issue 18; docs/architecture.md, Lockstep): every clock names its run
(``Clock.run_id``). A clock of another run resets the gate (a new run); within a run, a clock
that goes back is stale or forged and is ignored. A clock marked ``resync`` re-sends a tick after
a participant came back: a service that already completed the tick re-publishes its last
outputs (:class:`hri.rejoin.LockstepBus`) and acks again, one still waiting keeps waiting, and
one that never saw the tick (it was restarted) handles it as usual.

Real time (issue 19.2, the same-tick pipeline): the same gate, but nobody waits for the clock
source. A service handles tick t once the acks of t of its *live* upstream services (those that
acked within :data:`LIVE_SECONDS`) have arrived, or at the deadline (``tick_deadline``, default
one tick period after the clock), or when the next clock overtakes it, whichever comes first; so
belief management uses the facts of t, not those of t-1. Every output carries the tick of the
perception it was computed from in ``header.source_tick`` (:meth:`TickGate.source_tick`), which
is where a deadline that fired before an upstream shows.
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

LIVE_SECONDS = 1.0
"""Real time: an upstream service is waited for while its last ack is at most this old (wall
seconds); one that stopped acking (stopped, restarted, hung) is not waited for until it acks again."""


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

    def on_run(self, clock: Clock) -> None:
        """The first clock, or a clock of another run than the previous one (``clock.run_id``):
        restore the state stored for this run, or keep the stored state aside and start afresh.
        Under :func:`run` it is called when the clock arrives, before the inputs held until then
        are handled and before the lockstep gate sees the clock."""

    def terminate(self) -> None:
        """Release resources."""


class TickGate:
    """Calls ``on_tick`` and acks a tick once the clock and every upstream ack have been handled.

    ``realtime_gate`` (real-time clocks only): ``"upstream"`` waits for the live upstream services'
    acks of the tick up to ``deadline`` wall seconds after the clock (None: the clock's ``dt``);
    ``"clock"`` handles each tick as soon as its clock arrives (the behaviour before issue 19.2,
    kept as the baseline of ``hri bench pipeline``). ``timer=False`` leaves expiring the deadline
    to the caller (:meth:`expire`; unit tests on a synchronous bus).
    """

    def __init__(self, bus: BaseBus, service: str, on_tick: Callable[[Clock], None], *, ack: bool = True,
                 deadline: float | None = None, realtime_gate: str = "upstream", timer: bool = True) -> None:
        if realtime_gate not in ("upstream", "clock"):
            raise ValueError(f"realtime_gate must be 'upstream' or 'clock', not {realtime_gate!r}")
        self.bus = bus
        self.service = service
        self.on_tick = on_tick
        self.ack = ack
        self.deadline = deadline
        self.realtime_gate = realtime_gate
        self.acks: dict[str, int] = {}
        self.src: dict[str, int] = {}
        """Per upstream service, the source tick its last ack carried (the perception its outputs used)."""
        self.heard: dict[str, float] = {}
        """Per upstream service, the monotonic time its last ack arrived (liveness in real time)."""
        self.pending: Clock | None = None
        self.last_done = -1
        self.participants: frozenset[str] = frozenset()
        self._upstream: set[str] = set()
        self.run_id: str | None = None
        """Run of the clocks handled so far (None before the first clock)."""
        self.stale = 0
        """Clocks ignored because they went back within one run (stale or forged)."""
        self.resyncs = 0
        """Resync clocks handled (the clock source re-sent a tick after a participant came back)."""
        self.late = 0
        """Real-time ticks handled before every live upstream had acked them (deadline or overtaken)."""
        self._trace = _trace_file(service)
        self._trace_rows: list[tuple] = []
        self._timer = _Deadline(bus, self.expire) if timer and getattr(bus, "worker", None) is not None else None
        bus.subscribe("clock", self._on_clock)
        # only the acks this gate can wait for: the router then sends it none of the others
        self._known = dataflow.upstream(service, set(dataflow.NAMES)) if service in dataflow.BY_NAME else None
        if self._known is None:
            bus.subscribe("sync/ack/{service}", self._on_ack)
        for name in sorted(self._known or ()):
            bus.subscribe("sync/ack/{service}", self._on_ack, service=name)
        self.awaiting: set[str] = set()
        """Real time: upstream services alive (liveliness token) that have not acked yet; waited for
        like live ones until their first ack or one deadline (see :meth:`upstream`)."""
        watch = getattr(bus, "watch_alive", None)
        if watch is not None and self._known:
            watch(self._on_alive)

    def close(self) -> None:
        """Stop the real-time deadline timer: no tick is handled by a deadline afterwards."""
        if self._timer is not None:
            self._timer.close()
        if self._trace is not None and self._trace_rows:
            import json
            with open(self._trace, "w") as f:
                json.dump(self._trace_rows, f)
            self._trace_rows = []

    def _new_run(self, run_id: str) -> None:
        first = self.run_id is None
        self.run_id = run_id
        if first:
            return  # (acks that came before the first clock are kept)
        log.info("%s: clock of run %r: a new run; lockstep state reset", self.service, run_id)
        self.acks.clear()
        self.src.clear()
        self.pending = None
        self.last_done = -1

    def _on_clock(self, clock: Clock, _: Delivery) -> None:
        run_id = getattr(clock, "run_id", "")
        if run_id != self.run_id:
            self._new_run(run_id)
        if getattr(clock, "resync", False):
            self._resync(clock)
            return
        if clock.tick == self.last_done:
            return  # a duplicate of the tick just closed
        if clock.tick < self.last_done or (self.pending is not None and clock.tick < self.pending.tick):
            self.stale += 1
            last = self.pending.tick if self.pending is not None and self.pending.tick > self.last_done else self.last_done
            log.warning("%s: clock of tick %d is before tick %d in the same run (%r): stale or forged, ignored",
                        self.service, clock.tick, last, run_id)
            return
        self._accept(clock)

    def _resync(self, clock: Clock) -> None:
        """The clock source re-sent ``clock.tick`` after a participant came back (see the module docstring)."""
        self.resyncs += 1
        if clock.tick < self.last_done:
            self.stale += 1
            log.warning("%s: resync of tick %d after tick %d was completed: ignored", self.service, clock.tick,
                        self.last_done)
            return
        if self.ack:
            resend = getattr(self.bus, "resend", None)
            if resend is not None:
                resend()
        if clock.tick == self.last_done:
            if self.ack:
                log.info("%s: resync of tick %d, already completed: outputs re-published, ack again", self.service,
                         clock.tick)
            self._publish_ack(clock)
            return
        if self.pending is not None and self.pending.tick == clock.tick:
            self._participants(clock)
            self.pending = clock
            self._check()
            return
        log.info("%s: resync of tick %d, not handled yet: handling it", self.service, clock.tick)
        self._accept(clock)

    def _participants(self, clock: Clock) -> None:
        parts = frozenset(getattr(clock, "participants", ()) or ())
        if parts != self.participants:
            self.participants = parts
            self._upstream = dataflow.upstream(self.service, parts) if self.service in dataflow.BY_NAME else set()

    def _accept(self, clock: Clock) -> None:
        if self.pending is not None:  # realtime: the next tick arrived first, finish the old one
            self.late += 1
            self._fire()
        self._participants(clock)
        self.pending = clock
        if self._trace is not None:
            self._t_clock = time.time()
        if clock.mode != "lockstep" and self._timer is not None and self.realtime_gate == "upstream":
            self._timer.arm(time.monotonic() + (self.deadline if self.deadline is not None else clock.dt), clock.tick)
        self._check()

    def _on_ack(self, ack: SyncAck, _: Delivery) -> None:
        if ack.service == self.service:
            return
        if ack.tick >= self.acks.get(ack.service, -1):
            self.acks[ack.service] = ack.tick
            st = ack.header.source_tick if ack.header is not None else None
            self.src[ack.service] = ack.tick if st is None else st
        self.heard[ack.service] = time.monotonic()
        self.awaiting.discard(ack.service)
        self._check()

    def _on_alive(self, service: str, alive: bool) -> None:
        """A liveliness token of an upstream service appeared or went (real time, :attr:`awaiting`)."""
        if self._known is None or service not in self._known:
            return
        if alive and time.monotonic() - self.heard.get(service, -2 * LIVE_SECONDS) >= LIVE_SECONDS:
            self.awaiting.add(service)
        elif not alive:
            self.awaiting.discard(service)

    def upstream(self, clock: Clock) -> set[str]:
        """The upstream services whose outputs tick ``clock`` takes: the participants' (lockstep),
        or in real time those that acked within :data:`LIVE_SECONDS` and those alive that have not
        acked yet (:attr:`awaiting`: at the first tick of ``hri up`` nobody has acked, and belief
        management handled tick 0 without the facts of tick 0; a started service that never acks
        is waited for until one deadline only)."""
        if clock.mode == "lockstep":
            return self._upstream
        now = time.monotonic()
        return {u for u in (self._known if self._known is not None else self.heard)
                if now - self.heard.get(u, -2 * LIVE_SECONDS) < LIVE_SECONDS} | self.awaiting

    def waited_for(self, clock: Clock) -> set[str]:
        """The upstream services whose ack of ``clock`` this gate waits for."""
        if clock.mode != "lockstep" and self.realtime_gate == "clock":
            return set()
        return self.upstream(clock)

    def _check(self) -> None:
        if self.pending is None:
            return
        t = self.pending.tick
        if all(self.acks.get(u, -1) >= t for u in self.waited_for(self.pending)):
            self._fire()

    def expire(self, tick: int) -> None:
        """The real-time deadline of ``tick`` passed: handle it with what has arrived."""
        if self.pending is not None and self.pending.tick == tick:
            self.late += 1
            self._fire()

    def source_tick(self, clock: Clock) -> int:
        """The tick of the perception the outputs of ``clock`` are computed from: ``clock.tick``,
        or older when an upstream service's outputs of the tick were not in yet (real time)."""
        t = clock.tick
        for u in self.upstream(clock):
            if u in self.src:
                t = min(t, self.src[u])
        return t

    def _fire(self) -> None:
        clock, self.pending = self.pending, None
        assert clock is not None
        if self.awaiting:  # waited for once (until the deadline, or the next clock): not again until they ack
            self.awaiting -= {u for u in self.awaiting if self.acks.get(u, -1) < clock.tick}
        if self._timer is not None:
            self._timer.cancel()
        set_tick = getattr(self.bus, "set_source_tick", None)
        if set_tick is not None:
            set_tick(self.source_tick(clock))
        if self._trace is not None:
            t_fire, c_fire = time.time(), time.process_time()
        try:
            self.on_tick(clock)
        except Exception:
            log.exception("%s: on_tick(%d) failed", self.service, clock.tick)
        self.last_done = clock.tick
        self._publish_ack(clock)
        if self._trace is not None:
            self._trace_rows.append((clock.tick, getattr(self, "_t_clock", 0.0), t_fire, time.time(),
                                     time.process_time() - c_fire, time.process_time()))
        close = getattr(self.bus, "close_window", None)
        if close is not None:
            close()  # what was published for this tick is its output window (hri.rejoin)

    def _publish_ack(self, clock: Clock) -> None:
        if self.ack:  # real time too: the same-tick pipeline waits for upstream acks (issue 19.2)
            self.bus.publish("sync/ack/{service}", SyncAck(service=self.service, tick=clock.tick),
                             stamp=clock.time, service=self.service)


def _trace_file(service: str) -> str | None:
    """``HRI_TICK_TRACE=DIR``: each gate writes, at close, per tick (tick, clock arrived, fired,
    acked, on_tick CPU s, process CPU s) to ``DIR/SERVICE.json`` (wall times ``time.time()``)."""
    import os

    d = os.environ.get("HRI_TICK_TRACE")
    return os.path.join(d, f"{service}.json") if d else None


class _Deadline:
    """One thread per gate that hands ``fn(tick)`` to the bus worker when a tick's deadline passes."""

    def __init__(self, bus: BaseBus, fn: Callable[[int], None]) -> None:
        self._submit = bus.submit
        self._fn = fn
        self._cond = threading.Condition()
        self._due: tuple[float, int] | None = None
        self._thread: threading.Thread | None = None
        self._closed = False

    def arm(self, due: float, tick: int) -> None:
        with self._cond:
            if self._closed:
                return
            self._due = (due, tick)
            if self._thread is None:
                self._thread = threading.Thread(target=self._run, name="tick-deadline", daemon=True)
                self._thread.start()
            self._cond.notify()

    def cancel(self) -> None:
        with self._cond:
            self._due = None

    def close(self) -> None:
        with self._cond:
            self._closed = True
            self._due = None
            self._cond.notify()

    def _run(self) -> None:
        while True:
            with self._cond:
                while self._due is None and not self._closed:
                    self._cond.wait()
                if self._closed:
                    return
                due, tick = self._due
                left = due - time.monotonic()
                if left > 0:
                    self._cond.wait(left)
                    continue
                self._due = None
            self._submit(self._fn, tick)


class Barrier:
    """The clock source's side of lockstep: wait until every participant acked a tick.

    With ``watch=True`` it also follows the participants' liveliness tokens
    (``alive/{service}``), so that :meth:`wait_or_lost` returns as soon as a participant that
    has not acked yet goes away (killed, or its link to the router lost) instead of waiting out
    the ack timeout: the clock source then pauses until it is back (the rejoin protocol).
    """

    def __init__(self, bus: BaseBus, *, watch: bool = False) -> None:
        self.bus = bus
        self.acks: dict[str, int] = {}
        self.alive: dict[str, bool] = {}
        """Liveliness of each service seen so far (``watch=True``): True while its token exists."""
        self._cond = threading.Condition()
        bus.subscribe("sync/ack/{service}", self._on_ack)
        if watch and hasattr(bus, "watch_alive"):
            bus.watch_alive(self._on_alive)

    def _on_ack(self, ack: SyncAck, _: Delivery) -> None:
        with self._cond:
            self.acks[ack.service] = max(ack.tick, self.acks.get(ack.service, -1))
            self._cond.notify_all()

    def _on_alive(self, service: str, alive: bool) -> None:
        with self._cond:
            self.alive[service] = alive
            self._cond.notify_all()

    def gone(self, names: set[str]) -> set[str]:
        """Those of ``names`` whose token was seen and has disappeared."""
        with self._cond:
            return {n for n in names if self.alive.get(n) is False}

    def wait_or_lost(self, tick: int, participants: set[str], timeout: float,
                     stop: threading.Event | None = None) -> tuple[set[str], set[str]]:
        """Block until all ``participants`` acked ``tick``, one of those that have not went away,
        ``timeout``, or ``stop`` is set (a shutdown: returned within 0.1 s). Returns ``(late,
        lost)``: who has not acked, and who of them is gone."""
        deadline = time.monotonic() + timeout
        with self._cond:
            while True:
                late = {p for p in participants if self.acks.get(p, -1) < tick}
                lost = {p for p in late if self.alive.get(p) is False}
                left = deadline - time.monotonic()
                if not late or lost or left <= 0 or (stop is not None and stop.is_set()):
                    return late, lost
                self._cond.wait(min(left, 0.1 if stop is not None else 0.5))

    def wait_alive(self, names: set[str], timeout: float, stop: threading.Event | None = None) -> set[str]:
        """Block until every one of ``names`` has a token again; returns those still missing."""
        deadline = time.monotonic() + timeout
        with self._cond:
            while True:
                missing = {n for n in names if not self.alive.get(n)}
                left = deadline - time.monotonic()
                if not missing or left <= 0 or (stop is not None and stop.is_set()):
                    return missing
                self._cond.wait(min(left, 0.25))

    def wait(self, tick: int, participants: set[str], timeout: float, stop: threading.Event | None = None) -> set[str]:
        """Block until all ``participants`` acked ``tick`` (or ``stop`` is set); return those that did not in time."""
        deadline = time.monotonic() + timeout
        with self._cond:
            while True:
                late = {p for p in participants if self.acks.get(p, -1) < tick}
                left = deadline - time.monotonic()
                if not late or left <= 0 or (stop is not None and stop.is_set()):
                    return late
                self._cond.wait(min(left, 0.1 if stop is not None else 0.5))


STOP_DEADLINE = 8.0
"""Seconds a service process has, after SIGTERM / SIGINT, to stop cleanly before it exits anyway
with :data:`EXIT_FORCED` (``HRI_STOP_DEADLINE``). Well under the scenario runner's and the
launcher's grace (20 s), so that a shutdown that blocks is reported by the process itself, with
the stack of every thread, instead of ending in a SIGKILL that says nothing."""

EXIT_FORCED = 70
"""Exit code of a service that did not stop within :data:`STOP_DEADLINE` (or got a second signal)."""

INPUT_DRAIN = 2.0
"""Seconds the shutdown waits for the handlers already queued (after the input stopped) to run."""


class _Interrupted(BaseException):
    """Raised in the main thread by SIGTERM / SIGINT while the service is still starting."""


class Stopper:
    """SIGTERM / SIGINT handling of a service process (issue 18; docs/reliability.md, Shutdown).

    * The signal sets ``stop``; while the service is still starting (``setup`` solving models,
      connecting) it also interrupts the main thread, so start-up work never delays an exit.
    * A thread woken by the signal's wakeup fd (written by the C-level handler, so it sees the
      signal even while the main thread is inside a long C call) starts the deadline: after
      ``deadline`` seconds it writes every thread's stack to stderr and exits with
      :data:`EXIT_FORCED`; a second signal does that at once.
    """

    def __init__(self, name: str, stop: threading.Event, deadline: float | None = None) -> None:
        import os

        self.name = name
        self.stop = stop
        self.deadline = float(os.environ.get("HRI_STOP_DEADLINE", STOP_DEADLINE)) if deadline is None else deadline
        self.starting = True
        self.signalled_at: float | None = None
        self._signals = 0
        self._installed = False
        self._previous: dict[int, object] = {}
        self._wakeup_old = -1
        self._pair = None

    def install(self) -> bool:
        """Install the handlers (main thread only); returns False elsewhere (nothing installed)."""
        import socket

        if threading.current_thread() is not threading.main_thread():
            return False
        for sig in (signal.SIGINT, signal.SIGTERM):
            self._previous[sig] = signal.signal(sig, self._on_signal)
        r, w = socket.socketpair()
        r.setblocking(True)
        w.setblocking(False)
        self._pair = (r, w)
        self._wakeup_old = signal.set_wakeup_fd(w.fileno(), warn_on_full_buffer=False)
        threading.Thread(target=self._watch, args=(r,), name=f"stop-{self.name}", daemon=True).start()
        self._installed = True
        return True

    def uninstall(self) -> None:
        """Give the signals back (the deadline thread keeps watching the shutdown in progress)."""
        if not self._installed:
            return
        self._installed = False
        for sig, old in self._previous.items():
            signal.signal(sig, old)
        signal.set_wakeup_fd(self._wakeup_old)
        if self._pair is not None:
            for sock in self._pair:  # (the watching thread returns)
                sock.close()
            self._pair = None

    def _on_signal(self, signum: int, _frame) -> None:
        self.stop.set()
        if self.starting:
            self.starting = False  # raise once
            raise _Interrupted(signal.Signals(signum).name)

    def _watch(self, r) -> None:
        while True:
            try:
                data = r.recv(64)
            except OSError:
                return
            if not data:
                return
            for b in data:
                if b in (signal.SIGINT, signal.SIGTERM):
                    self._signalled(signal.Signals(b).name)

    def _signalled(self, what: str) -> None:
        self.stop.set()
        self._signals += 1
        if self._signals > 1:
            self.force(f"a second {what}")
        self.signalled_at = time.monotonic()
        threading.Thread(target=self._deadline, args=(what,), name=f"deadline-{self.name}", daemon=True).start()

    def _deadline(self, what: str) -> None:
        time.sleep(self.deadline)
        self.force(f"{what} {self.deadline:g} s ago, not stopped yet")

    def force(self, why: str) -> None:
        """Write every thread's stack to stderr and exit with :data:`EXIT_FORCED` now."""
        import faulthandler
        import os

        msg = f"CRITICAL hri.service: {self.name}: forced exit ({why}); the stack of every thread follows\n"
        try:
            os.write(2, msg.encode())
            faulthandler.dump_traceback(file=2, all_threads=True)
        finally:
            os._exit(EXIT_FORCED)


def exit_now(code: int) -> None:
    """End the process with ``code`` right after a clean shutdown, without the interpreter's
    teardown (seconds for a process holding pgmpy / scipy / torch objects on a loaded machine, and
    a join of any non-daemon thread a library left running). Everything stored was closed by
    :func:`run` before; logs and standard streams are flushed here."""
    import os
    import sys

    logging.shutdown()
    for f in (sys.stdout, sys.stderr):
        try:
            f.flush()
        except Exception:
            pass
    os._exit(code)


def run(service_cls: type[Service], settings, *, stop: threading.Event | None = None) -> int:
    """Run one service until SIGINT/SIGTERM (or ``stop`` is set). Returns an exit code.

    Shutdown (docs/reliability.md, Shutdown): the input stops first (subscriptions and queryables
    undeclared, the handlers already queued run for at most :data:`INPUT_DRAIN` s), then the
    service's ``terminate()`` releases its resources while nothing calls it any more, then the
    bus closes (liveliness token, publishers, session). In the main thread a :class:`Stopper`
    bounds the whole of it by :data:`STOP_DEADLINE`, start-up included.
    """
    from .rejoin import LockstepBus
    from .transport import connect

    stop = stop or threading.Event()
    stopper = Stopper(service_cls.name, stop)
    stopper.install()
    log.info("%s starting", service_cls.name)
    service = None
    bus = None
    gate: TickGate | None = None
    try:
        service = service_cls(settings)
        spec = dataflow.BY_NAME.get(service_cls.name)
        barrier = spec is None or spec.barrier
        bus = LockstepBus(connect(service_cls.name, settings), hold=barrier and spec is not None)
        current_run: list[str | None] = [None]

        def on_clock(clock: Clock, _: Delivery) -> None:  # before the service's and the gate's handlers
            run_id = getattr(clock, "run_id", "")
            if run_id != current_run[0] or bus.holding:
                current_run[0] = run_id
                try:
                    service.on_run(clock)
                except Exception:
                    log.exception("%s: on_run(%r) failed", service_cls.name, run_id)
                if bus.holding:
                    bus.release()

        bus.subscribe("clock", on_clock)
        service.setup(bus)
        gate = TickGate(bus, service_cls.name, service.on_tick, ack=barrier,
                 deadline=getattr(settings, "tick_deadline", None),
                 realtime_gate=getattr(settings, "realtime_gate", "upstream"))
        if stop.is_set():
            raise _Interrupted("stop")
        bus.announce()
        stopper.starting = False
        log.info("%s up (namespace %s)", service_cls.name, settings.namespace)
        while not stop.wait(0.2):
            pass
        return 0
    except _Interrupted as why:
        log.info("%s: %s while starting: stopping", service_cls.name, why)
        return 0
    finally:
        stopper.starting = False
        t0 = time.monotonic()
        try:
            if gate is not None:
                gate.close()  # no real-time deadline fires once the input stops
            if bus is not None and not bus.quiesce(INPUT_DRAIN):
                log.warning("%s: a handler was still running %.0f s after the input stopped", service_cls.name,
                            INPUT_DRAIN)
            if service is not None:
                service.terminate()
        finally:
            if bus is not None:
                bus.close()
            stopper.uninstall()
            log.info("%s down (shutdown %.2f s)", service_cls.name, time.monotonic() - t0)
