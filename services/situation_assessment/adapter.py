"""Bus adapter of `situation_assessment` (thesis 3.4, 12.3): perception/entities in, world/facts out.

The scene (world, domain, agents' reach and field of view) comes from the scenario named by
``settings.scenario``. Touch events of ``perception/events`` feed the ``touch`` observability rule (3.2.1). Each tick,
the latest EntityFrame is assessed by the pure core
(:class:`~services.situation_assessment.assessment.SituationAssessment`) and the FactFrame is
published in ``on_tick``, stamped with the frame's simulation time.

A restart within a run continues where the process stopped (issue 18.2; docs/reliability.md,
State across restarts): after publishing each frame's facts, the state the next frames depend on
(the facts with their ``since``, the bodies' poses, the motion and robot-relative windows, where
objects last lay, the lost objects) is written to ``{data_dir}/situation_assessment-SCENARIO.sqlite``
(:class:`SAStore`; the facts and poses as rows, only those that changed). Assessing a frame is
idempotent on that state, so a process killed after writing tick *t* and given *t* again by the
resync publishes the same facts.
"""

from __future__ import annotations

import json
import logging
import sqlite3
from pathlib import Path

from hri.persist import StateStore, state_path
from hri.service import Service
from schemas.enums import EventKind, Observability
from schemas.facts import Fact
from schemas.perception import Clock, EntityFrame, PerceptionEvent

from .assessment import AgentModel, SituationAssessment

log = logging.getLogger("hri.situation_assessment")


def agent_models(scenario) -> list[AgentModel]:
    """Reach and field of view of each agent of a scenario."""
    r = scenario.agents.robot
    out = [AgentModel(id=r.id, kind="robot", reach=r.arm_reach, fov=r.fov, height=r.head_height)]
    out += [AgentModel(id=h.id, kind="human", reach=h.reach, fov=h.fov, height=h.height) for h in scenario.agents.humans]
    return out


class SAStore(StateStore):
    """The state documents of :class:`~hri.persist.StateStore` plus two tables written by changes:
    ``facts`` (the last frame's facts: value, observability, since) and ``poses`` (the geometric
    model's bodies)."""

    SCHEMA = StateStore.SCHEMA + """
    CREATE TABLE IF NOT EXISTS facts (subject TEXT NOT NULL, predicate TEXT NOT NULL, value TEXT NOT NULL,
                                      observability TEXT NOT NULL, since REAL NOT NULL, PRIMARY KEY (subject, predicate));
    CREATE TABLE IF NOT EXISTS poses (id TEXT PRIMARY KEY, pose TEXT NOT NULL);
    """

    def load_rows(self) -> tuple[list, dict[str, list]] | None:
        """The facts and poses; None (the file kept aside as broken, see :meth:`load`) when a row
        cannot be read."""
        try:
            facts = [Fact(subject=s, predicate=p, value=json.loads(v), model="robot", observability=Observability(o),
                          since=since)
                     for s, p, v, o, since in self.conn.execute("SELECT subject, predicate, value, observability, since FROM facts")]
            poses = {bid: json.loads(pose) for bid, pose in self.conn.execute("SELECT id, pose FROM poses")}
            for pose in poses.values():
                if not (isinstance(pose, list) and len(pose) == 6):
                    raise ValueError(f"a pose is not [kind, x, y, z, yaw, open]: {pose!r}")
            return facts, poses
        except (ValueError, TypeError, sqlite3.DatabaseError) as exc:
            self._keep_broken(f"a fact or pose row cannot be read ({exc})")
            self._open()
            return None

    @staticmethod
    def rows(facts, removed, poses, full: bool):
        """A writer of the fact and pose rows for :meth:`StateStore.save`'s transaction."""
        def write(c) -> None:
            if full:
                c.execute("DELETE FROM facts")
                c.execute("DELETE FROM poses")
            c.executemany("DELETE FROM facts WHERE subject=? AND predicate=?", removed)
            c.executemany("INSERT INTO facts(subject, predicate, value, observability, since) VALUES (?,?,?,?,?) "
                          "ON CONFLICT(subject, predicate) DO UPDATE SET value=excluded.value, "
                          "observability=excluded.observability, since=excluded.since",
                          [(f.subject, f.predicate, json.dumps(f.value), f.observability.value, f.since) for f in facts])
            c.executemany("INSERT INTO poses(id, pose) VALUES (?,?) ON CONFLICT(id) DO UPDATE SET pose=excluded.pose",
                          [(bid, json.dumps(p)) for bid, p in poses.items()])
        return write


class SituationAssessmentService(Service):
    name = "situation_assessment"

    def setup(self, bus) -> None:
        super().setup(bus)
        from sim.loader import load_scenario

        loaded = load_scenario(self.settings.scenario)
        self._new_core = lambda: SituationAssessment(loaded.world, loaded.domain, agent_models(loaded.scenario),
                                                     robot_id=loaded.scenario.agents.robot.id)
        self.core = self._new_core()
        self.frame: EntityFrame | None = None
        self.done_tick = -1
        self.clock_tick = -1
        self.store = SAStore(state_path(self.settings.data_dir, self.name, Path(str(self.settings.scenario)).stem))
        self.run_id: str | None = None
        self._saved: dict[str, str] = {}
        """The state documents as last written (only changed ones are written again)."""
        self._full = True
        """The next write replaces every fact and pose row (after a new run, a restore, a failed write)."""
        bus.subscribe("perception/entities", self._on_entities)
        self.touches: set[tuple[str, str]] = set()
        bus.subscribe("perception/events", self._on_event)

    def _on_entities(self, frame: EntityFrame, _) -> None:
        self.frame = frame
        if self.done_tick < frame.tick <= self.clock_tick:
            self._assess(frame, None)  # arrived after its clock: publish at once rather than lose it

    def _on_event(self, event: PerceptionEvent, _) -> None:
        if event.kind is EventKind.TOUCH and event.agent and event.target:
            self.touches.add((event.agent, event.target))

    # -- restart ------------------------------------------------------------------------------
    def on_run(self, clock: Clock) -> None:
        """The first clock (or one of another run) decides whether the stored state continues."""
        stored = self.store.run_id
        if self.run_id is not None:  # a new run while running: the motion windows etc. start afresh
            self.core.close()
            self.core = self._new_core()
            self.done_tick, self.clock_tick = -1, -1  # (self.frame stays: it came before this clock, for the new run)
        if stored is not None and stored != clock.run_id:
            self.store.rotate()
        elif clock.run_id and stored == clock.run_id and self.run_id is None and not self.store.empty():
            docs = self.store.load()
            rows = self.store.load_rows() if docs else None
            if docs and rows is not None:
                self.core.restore(docs.get("core", {}), *rows)
                log.info("continuing run %r from tick %s (%d facts, %d poses)", clock.run_id, self.store.tick,
                         len(rows[0]), len(rows[1]))
        self._saved = {}
        self._full = True
        self.run_id = clock.run_id

    def _save(self, tick: int) -> None:
        core = self.core
        docs = {"core": core.state()}
        text = {k: json.dumps(v, separators=(",", ":")) for k, v in docs.items()}
        changed = {k: docs[k] for k in docs if self._saved.get(k) != text[k]}
        if self._full:
            facts, removed, moved = core.since_facts(), [], core.poses()
        else:
            facts, removed = core.since_changes
            moved = core.poses(core.scene.moved)
        core.scene.moved.clear()
        try:
            self.store.save(changed, tick=tick, run_id=self.run_id, also=SAStore.rows(facts, removed, moved, self._full))
        except Exception:
            self._full = True  # what this write lacked goes with the next one
            self._saved = {}
            log.exception("the state of tick %d could not be written to %s", tick, self.store.path)
            return
        self._full = False
        self._saved.update({k: text[k] for k in changed})

    def on_tick(self, clock: Clock) -> None:
        if clock.run_id != self.run_id:
            self.on_run(clock)  # (hri.service.run calls it when the clock arrives; this is for other drivers)
        self.clock_tick = max(self.clock_tick, clock.tick)
        frame = self.frame
        if frame is None or frame.tick <= self.done_tick:
            return
        self._assess(frame, clock.time)

    def _assess(self, frame: EntityFrame, clock_time: float | None) -> None:
        stamp = frame.header.stamp if frame.header else (clock_time or 0.0)
        try:
            facts = self.core.assess(frame, stamp, self.touches)
            self.touches = set()
        except Exception as exc:  # a frame the geometry cannot take must not stop the service
            log.exception("frame %d could not be assessed", frame.tick)
            self.bus.diagnose(f"perception frame {frame.tick} could not be assessed: {exc}", key="perception/entities")
            return
        self.done_tick = frame.tick
        self.bus.publish("world/facts", facts, stamp=stamp)
        self._save(frame.tick)

    def terminate(self) -> None:
        store = getattr(self, "store", None)
        if store is not None:
            store.close()
        core = getattr(self, "core", None)
        if core is not None:
            core.close()


SERVICE = SituationAssessmentService
