"""Bus adapter of `sim`: runs :class:`sim.core.Simulator` and publishes what each tick produced.

Thesis 3.3 and 5.2.2.1: the simulator stands in for the robot, the humans and perception.

* Input: ``robot/commands`` (queued; they take effect at the next tick, ``stop`` first); and,
  for the timeline's ``wait_until`` steps, ``speech``, ``tasks/status/{task}``, ``goals/status`` and (for ``follow_plan``) ``plans/current``
  (feedback: what arrived before a tick is seen by that tick).
* Per tick, in this order: ``perception/entities``, ``perception/events``,
  ``actions/ground_truth``, ``robot/state``, the requests of the timeline's ``goal`` / ``task`` /
  ``ui`` steps (``goals/requests``, ``tasks/requests``, ``ui/commands``), diagnostics for timeline
  problems, then ``clock`` (which closes the tick).
* Lockstep (``HRI_TIME_MODE=lockstep``): before tick 0 wait until every participant is alive
  (``HRI_PARTICIPANTS``, a comma list set by the launcher / runner, else every barrier service
  alive), plus the observers named by ``HRI_SIM_WAIT_FOR`` (e.g. the scenario runner, the
  recorder) so nobody misses tick 0; after each clock wait for every participant's ack
  (:class:`hri.service.Barrier`). A participant that does not ack within ``ack_timeout`` is
  reported and dropped. After the last tick (``finished=True``) the process exits.
* Rejoin (issue 18.1): the barrier follows the participants' liveliness tokens. When one that
  has not acked the tick goes away (killed, its link or the router lost) the simulation pauses;
  once every participant is alive again (within ``rejoin_timeout``) the tick's data is published
  again and its clock re-sent with ``resync=True``, and the barrier waits again. A participant
  that does not come back in time is dropped like a late one.
* Every clock carries the run id (``HRI_RUN_ID``, else one made at start from the scenario, the
  UTC time and the process id): a restarted simulator is a new run.
* Real time (``hri up``): ticks are paced by the wall clock and nobody is waited for, except at
  tick 0: the acks of tick 0 of the participants alive then (at most :data:`START_WAIT` s), so that
  the state at t = 0 everywhere comes from the perception of t = 0, and the pacing starts after
  it (each later tick has one period for the same-tick pipeline; tick 0 also carries every
  service's first-message costs). After the scenario ends the simulation keeps ticking with idle
  humans.

Seed: ``HRI_SEED`` when non-zero, else the scenario's ``seed``. Rate: ``HRI_SIM_RATE_HZ``, else
the scenario's ``rate_hz`` (default 20 Hz of simulated time).
"""

from __future__ import annotations

import logging
import os
import signal
import threading
import time

from hri import dataflow
from hri.service import Barrier, Service
from schemas.enums import Severity
from schemas.perception import Clock
from schemas.robot import RobotCommand
from sim.core import Simulator, TickOutput
from sim.loader import ScenarioError, load_scenario

log = logging.getLogger("sim")

RESYNC_RETRY = 5.0
"""Wall seconds between two resyncs of one tick while a participant has not acked it."""
START_WAIT = 5.0
"""Real time: wall seconds tick 0 waits at most for the acks of the participants alive then; a
participant that is alive and has not acked tick 0 by then is late (logged), and real time starts."""
REJOIN_SETTLE = 0.2
"""Wall seconds between seeing a participant's token again and re-sending the tick (its
declarations reach the router before its token; this only covers routers that reorder them)."""


def new_run_id(scenario: str) -> str:
    """A run id: the scenario, the UTC start time and the process id (unique per start)."""
    safe = "".join(c if c.isalnum() or c in "_-" else "_" for c in scenario)[:60]
    return f"{safe}-{time.strftime('%Y%m%dT%H%M%S', time.gmtime())}-{os.getpid()}"


def env_list(name: str) -> list[str] | None:
    raw = os.environ.get(name)
    if raw is None:
        return None
    return [x.strip() for x in raw.split(",") if x.strip()]


class SimService(Service):
    name = "sim"

    def __init__(self, settings) -> None:
        super().__init__(settings)
        self.sim: Simulator | None = None
        self._lock = threading.Lock()
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        self.exit_when_done = True

    def setup(self, bus) -> None:
        super().setup(bus)
        try:
            loaded = load_scenario(self.settings.scenario)
        except ScenarioError as exc:
            log.error("%s", exc)
            bus.diagnose(str(exc), severity=Severity.ERROR)
            raise SystemExit(2) from None
        seed = self.settings.seed or None
        rate = float(os.environ["HRI_SIM_RATE_HZ"]) if os.environ.get("HRI_SIM_RATE_HZ") else None
        self.sim = Simulator(loaded, seed=seed, rate_hz=rate)
        self.run_id = os.environ.get("HRI_RUN_ID") or new_run_id(loaded.scenario.name)
        self.barrier = Barrier(bus, watch=self.settings.time_mode == "lockstep")
        self.rejoins: list[tuple[int, list[str], float]] = []
        bus.subscribe("robot/commands", self._on_command)
        bus.subscribe("speech", self._on_heard)
        bus.subscribe("tasks/status/{task}", self._on_heard)
        bus.subscribe("goals/status", self._on_heard)
        bus.subscribe("plans/current", self._on_heard)
        self._thread = threading.Thread(target=self._run, name="sim-loop", daemon=True)
        self._thread.start()

    def _on_command(self, cmd: RobotCommand, _) -> None:
        with self._lock:
            assert self.sim is not None
            self.sim.command(cmd)

    def _on_heard(self, msg, where) -> None:
        with self._lock:
            assert self.sim is not None
            self.sim.hear(where.template, msg, msg.header.stamp if msg.header else self.sim.time)

    # -- loop -------------------------------------------------------------------------------
    def _participants(self) -> set[str]:
        names = env_list("HRI_PARTICIPANTS")
        if names is not None:
            return {n for n in names if n != self.name}
        alive = self.bus.alive_services(timeout=1.0)
        return {n for n in alive if n in dataflow.BY_NAME and dataflow.spec(n).barrier}

    def _wait_alive(self, names: set[str]) -> bool:
        last_log = 0.0
        while not self._stop.is_set():
            alive = self.bus.alive_services(timeout=0.5)
            missing = names - alive
            if not missing:
                return True
            now = time.monotonic()
            if now - last_log > 5.0:
                log.info("sim waiting for %s", ", ".join(sorted(missing)))
                last_log = now
            time.sleep(0.05)
        return False

    def _run(self) -> None:
        try:
            lockstep = self.settings.time_mode == "lockstep"
            parts = self._participants() if lockstep else set()
            wait_for = set(env_list("HRI_SIM_WAIT_FOR") or [])
            if not self._wait_alive(parts | wait_for):
                return
            log.info("sim starting '%s' (%s, %d ticks at %.1f Hz, participants: %s)", self.sim.scenario.name,
                     self.settings.time_mode, self.sim.n_ticks, 1 / self.sim.dt, ", ".join(sorted(parts)) or "none")
            start = time.monotonic()
            while not self._stop.is_set():
                with self._lock:
                    out = self.sim.step()
                self._publish(out, sorted(parts), lockstep)
                if lockstep:
                    late = self._wait_acks(out, parts)
                    if late:
                        msg = (f"no ack of tick {out.tick} within {self.settings.ack_timeout}s from "
                               f"{', '.join(sorted(late))}; continuing without them")
                        log.error(msg)
                        self.bus.diagnose(msg, severity=Severity.ERROR)
                        parts -= late
                    if out.finished:
                        break
                else:
                    if out.tick == 0:
                        self._first_tick(out)
                        start = time.monotonic()  # tick 1 is due one period from now
                    due = start + (out.tick + 1) * self.sim.dt
                    delay = due - time.monotonic()
                    if delay > 0:
                        self._stop.wait(delay)
            if lockstep and self.exit_when_done and not self._stop.is_set():
                log.info("sim finished '%s' after %d ticks", self.sim.scenario.name, self.sim.tick)
                os.kill(os.getpid(), signal.SIGTERM)
        except Exception as exc:  # report, never die silently
            log.exception("sim loop failed")
            self.bus.diagnose(f"sim loop failed: {exc}", severity=Severity.ERROR)
            if self.settings.time_mode == "lockstep":
                os.kill(os.getpid(), signal.SIGTERM)

    def _first_tick(self, out: TickOutput) -> None:
        """Real time: wait (at most :data:`START_WAIT` s) until the participants alive now acked tick 0."""
        names = self._participants() & self.bus.alive_services(timeout=0.5)
        t0 = time.monotonic()
        late = self.barrier.wait(out.tick, names, START_WAIT, self._stop)
        if late:
            log.warning("real time starts without the ack of tick 0 of %s (%.1f s)", ", ".join(sorted(late)), START_WAIT)
        else:
            log.info("tick 0 acked by %d participant(s) in %.2f s; real time starts", len(names), time.monotonic() - t0)

    def _wait_acks(self, out: TickOutput, parts: set[str]) -> set[str]:
        """The barrier of one tick, with the rejoin protocol; returns the participants to drop.

        After a resync the tick is re-sent again every :data:`RESYNC_RETRY` seconds while some
        participant has not acked (a resync is idempotent): after a router restart the first one
        can reach the router before every subscription was declared again there."""
        resynced = False
        deadline = time.monotonic() + self.settings.ack_timeout
        while True:
            left = deadline - time.monotonic()
            late, lost = self.barrier.wait_or_lost(out.tick, parts, min(left, RESYNC_RETRY) if resynced else left,
                                                     self._stop)
            if self._stop.is_set():
                return set()
            if lost:
                missing = self._rejoin(out, lost)
                if missing:
                    return missing | (late - lost)  # not back in time: dropped (and reported) by the caller
                self._publish(out, sorted(parts), True, resync=True)
                resynced = True
                deadline = time.monotonic() + self.settings.ack_timeout
                continue
            if not late or time.monotonic() >= deadline:
                return late
            if resynced:
                log.info("tick %d: still no ack from %s after a resync; re-sending it", out.tick, ", ".join(sorted(late)))
                self._publish(out, sorted(parts), True, resync=True)

    def _rejoin(self, out: TickOutput, lost: set[str]) -> set[str]:
        """Pause until every one of ``lost`` is alive again; returns those that did not come back."""
        names = ", ".join(sorted(lost))
        msg = f"{names} went away during tick {out.tick}; paused until back (rejoin)"
        log.warning(msg)
        self.bus.diagnose(msg, severity=Severity.WARNING)
        t0 = time.monotonic()
        missing = self.barrier.wait_alive(lost, self.settings.rejoin_timeout, self._stop)
        if missing or self._stop.is_set():
            return missing
        self._stop.wait(REJOIN_SETTLE)
        waited = time.monotonic() - t0
        self.rejoins.append((out.tick, sorted(lost), waited))
        msg = f"{names} back after {waited:.1f}s; tick {out.tick} re-sent (resync)"
        log.warning(msg)
        self.bus.diagnose(msg, severity=Severity.WARNING)
        return set()

    def _publish(self, out: TickOutput, participants: list[str], lockstep: bool, resync: bool = False) -> None:
        bus, t, k = self.bus, out.time, out.tick  # every message of the tick has source tick k
        bus.publish("perception/entities", out.frame, stamp=t, source_tick=k)
        for e in out.events:
            bus.publish("perception/events", e, stamp=t, source_tick=k)
        for a in out.actions:
            bus.publish("actions/ground_truth", a, stamp=t, source_tick=k)
        for s in out.robot_states:
            bus.publish("robot/state", s, stamp=t, source_tick=k)
        for template, msg in out.requests:
            bus.publish(template, msg, stamp=t, source_tick=k)
        for p in out.problems if not resync else ():  # reported once, not again on a resync
            bus.diagnose(p, severity=Severity.ERROR)
        clock = Clock(tick=out.tick, time=t, dt=self.sim.dt, mode="lockstep" if lockstep else "realtime",
                      scenario=self.sim.scenario.name, finished=out.finished,
                      participants=participants if lockstep else [], run_id=self.run_id, resync=resync)
        bus.publish("clock", clock, stamp=t, source_tick=k)

    def terminate(self) -> None:
        self._stop.set()
        if self._thread is not None and self._thread is not threading.current_thread():
            self._thread.join(timeout=5)
        if self.sim is not None:
            self.sim.close()


SERVICE = SimService
