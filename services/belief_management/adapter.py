"""Bus adapter of `belief_management` (thesis 3.5) and of the Database (2.3).

Inputs: the robot's world state (``world/facts``), and the executed actions: the simulator's
timeline on ``actions/ground_truth`` (marked ground truth; used when the scenario sets
``ground_truth_actions: true``) or inferred actions on ``actions/detected`` (otherwise); and, as
feedback, the robot's own tasks on ``tasks/status/{task}``: the postconditions of a succeeded task
and the failure facts of a failed one go into the robot's model as inferred facts
(:mod:`.task_feedback`, 7.2.1, 7.3). Each tick (``on_tick``) the tick's actions are applied, then
the ended tasks, then perception, then the changes go to the SQLite
Database and every model is published on ``beliefs/{agent}`` with its divergences from the
robot's model on ``beliefs/{agent}/divergences``. ``db/**`` answers queries (see
:mod:`.database`). On start the models are reloaded from the Database file and continue, with
the humans already initialised (the scenario's ``initial_beliefs``, 5.2.2.1 / 3.5) and the start
model: a restarted service never seeds a returning human again.

Restarts and runs (issue 18): the detected actions and ended tasks queued for the next tick are
written to the Database as they arrive (table ``inputs``) and marked applied by the transaction
of the tick that applies them, together with the tick's number, so a restarted service applies
what was queued, never applies an input twice (a re-published copy has the same id), and a tick
it already committed is only published again (the rejoin protocol re-sends it). The Database
belongs to one run (``Clock.run_id``): a clock of another run moves the file aside as
``beliefs-SCENARIO.N.sqlite`` and starts an empty one; a clock that goes back within a run is
ignored by the lockstep gate and never deletes anything. The last perception frame is not kept:
the resync re-sends it (situation assessment re-publishes its last output), and in real time the
next one arrives within a tick. A Database file that cannot be read is kept aside as
``beliefs-SCENARIO.broken.N.sqlite`` (an ERROR on the log and on ``diagnostics/belief_management``
names it) and the run starts afresh.
"""

from __future__ import annotations

import json
import logging
import re

from hri.bus import QueryError, QueryRequest
from hri.service import Service
from schemas.actions import DetectedAction
from schemas.db import DbReply
from schemas.facts import BeliefModel, Divergences, FactFrame
from schemas.keys import ID
from schemas.enums import Severity, TaskState
from schemas.perception import Clock
from schemas.tasks import TaskStatus

from .beliefs import BeliefManager
from .task_feedback import TaskFeedback
from .database import FactDatabase, SelectorError, parse_selector
from .knowledge_store import KnowledgeStore, parse_knowledge_selector

log = logging.getLogger("hri.belief_management")


def db_path(settings, scenario_name: str):
    safe = re.sub(r"[^a-zA-Z0-9_\-]", "_", scenario_name)
    return settings.data_dir / f"beliefs-{safe}.sqlite"


class BeliefManagementService(Service):
    name = "belief_management"

    def setup(self, bus) -> None:
        super().setup(bus)
        from sim.loader import load_scenario

        loaded = load_scenario(self.settings.scenario)
        sc = loaded.scenario
        self.ground_truth = sc.ground_truth_actions
        self.humans = [h.id for h in sc.agents.humans]
        self.core = BeliefManager(domain=loaded.domain, robot=sc.agents.robot.id,
                                  entities=set(loaded.entity_ids()) | {r.id for r in loaded.world.rooms},
                                  initial_beliefs=sc.initial_beliefs,
                                  initial_rules={h.id: sc.initial_beliefs_of(h.id) for h in sc.agents.humans})
        for h in sc.agents.humans:
            self.core.add_agent(h.id, present=h.present)
        self.db = FactDatabase(db_path(self.settings, sc.name))
        self.core.feedback = TaskFeedback(self.core)
        self.frame: FactFrame | None = None
        self.run_id: str | None = None
        self._run_start = 0.0
        self._restore()
        self.knowledge = KnowledgeStore(self.db.conn)
        self.last_t: float | None = None
        bus.subscribe("world/facts", self._on_facts)
        bus.subscribe("actions/ground_truth", self._on_ground_truth)
        bus.subscribe("actions/detected", self._on_detected)
        bus.subscribe("tasks/status/{task}", self._on_task)
        bus.subscribe("perception/events", lambda msg, where: None)
        bus.subscribe("knowledge/{human}", self._on_knowledge)
        bus.queryable("db/**", self.answer)

    def _restore(self) -> None:
        """Models, initialised humans and the queued inputs from the Database (a restart)."""
        models = self.db.load()
        for kept, why in self.db.broken:  # said on the bus too: a broken Database is a fault to see
            self.bus.diagnose(f"fact database {self.db.path}: {why}; kept as {kept}, starting afresh",
                              severity=Severity.ERROR)
        self.db.broken = []
        if models:
            start = self.db.start_stamp()
            self.core.restore(models, self.db.presence(), first_seen=self.db.first_seen(),
                              start={f.key: f for f in self.db.at(self.core.robot, start)} if start is not None else None,
                              start_stamp=start)
            log.info("continuing from %s (run %r, tick %s, stamp %s; initialised: %s)", self.db.path,
                     self.db.meta("run"), self.db.tick(), self.db.last_stamp(),
                     ", ".join(sorted(self.core.first_seen)) or "nobody")
        self.start_saved = self.db.start_stamp() is not None
        self.done_tick = -1
        self.last_clock: Clock | None = None
        """The clock of the last tick committed (this process, this run)."""
        feedback = self.db.meta("feedback")
        self.feedback_saved = feedback or ""
        if feedback:
            self.core.feedback.restore(json.loads(feedback))
        self.pending: list[DetectedAction] = []
        self.task_ends: list[TaskStatus] = []
        self.queued: list[tuple[str, str]] = []
        self.known_inputs = self.db.input_idents()
        for kind, ident, payload in self.db.queued_inputs():
            try:
                if kind == "action":
                    self.pending.append(DetectedAction.model_validate_json(payload))
                else:
                    self.task_ends.append(TaskStatus.model_validate_json(payload))
            except ValueError as exc:  # a row this version cannot read: say so, keep the row
                log.error("queued input %s %s in %s cannot be read: %s", kind, ident, self.db.path, exc)
                continue
            self.queued.append((kind, ident))
        if self.queued:
            log.info("%d queued input(s) restored from %s", len(self.queued), self.db.path)

    # -- inputs -----------------------------------------------------------------------------------
    def _queue(self, kind: str, ident: str, msg) -> bool:
        """Keep an input for the next tick, in the Database first; False for a copy already known."""
        if (kind, ident) in self.known_inputs:
            return False
        self.known_inputs.add((kind, ident))
        self.db.queue_input(kind, ident, msg.model_dump_json(exclude={"header"}),
                            msg.header.stamp if msg.header else 0.0)
        self.queued.append((kind, ident))
        return True

    def _on_facts(self, frame: FactFrame, _) -> None:
        self.frame = frame
        last = self.last_clock
        if last is not None and last.mode != "lockstep" and self.done_tick < 0 and frame.tick <= last.tick:
            # real time: the run's first perception came after its tick was handled without any (the
            # deadline or the next clock); observed at once, as of that tick, rather than a tick later
            log.info("facts of tick %d after tick %d was handled without perception: observed as of tick %d",
                     frame.tick, last.tick, last.tick)
            self.core.observe(frame, last.time, self.humans)
            self.done_tick = frame.tick
            self._commit(last)

    def _on_ground_truth(self, action: DetectedAction, _) -> None:
        if self.ground_truth and self._queue("action", action.action_id, action):
            self.pending.append(action)

    def _on_task(self, status: TaskStatus, _) -> None:
        if status.state in (TaskState.SUCCEEDED, TaskState.FAILED) and \
                self._queue("task", f"{status.task_id}:{status.state.value}", status):
            self.task_ends.append(status)

    def _on_knowledge(self, msg, _) -> None:
        """Task knowledge of a human (10.2.1) from plan management: into the Database, with its history."""
        stamp = msg.header.stamp if msg.header is not None else (self.last_t or 0.0)
        self.knowledge.record(msg, stamp)

    def _on_detected(self, action: DetectedAction, _) -> None:
        if not self.ground_truth and self._queue("action", action.action_id, action):
            self.pending.append(action)

    # -- runs -------------------------------------------------------------------------------------
    def on_run(self, clock: Clock) -> None:
        """The first clock (or one of a new run) decides whether the Database's run continues."""
        run = clock.run_id
        self._run_start = clock.time
        stored = self.db.meta("run")
        if stored is None:
            last = self.db.last_stamp()
            if self.db.has_data() and last is not None and clock.time + 1e-6 < last:
                log.info("the Database (no run id, last stamp %.3f) is older than this run (%r, stamp %.3f)",
                         last, run, clock.time)
                self.new_run(run)
            else:
                self.db.set_meta("run", run)
        elif stored != run:
            log.info("clock of run %r; the Database belongs to run %r", run, stored)
            self.new_run(run)
        self.run_id = run

    def new_run(self, run_id: str = "") -> None:
        """A new run in the same data directory: the Database of the previous one is kept as
        ``beliefs-SCENARIO.N.sqlite`` (nothing is deleted) and every model starts empty."""
        from hri.persist import rotate

        # inputs that arrived for the new run's first tick (stamps not after its clock) go on with it
        carry = [("action", a.action_id, a) for a in self.pending
                 if a.header is None or a.header.stamp <= self._run_start + 1e-9] + \
                [("task", f"{st.task_id}:{st.state.value}", st) for st in self.task_ends
                 if st.header is None or st.header.stamp <= self._run_start + 1e-9]
        path = self.db.path
        knowledge = self.knowledge.dump()  # a user's long-term model goes on with the new run (10.2.1)
        self.db.close()
        kept = rotate(path)
        self.db = FactDatabase(path)
        self.knowledge = KnowledgeStore(self.db.conn)
        self.knowledge.load(knowledge)
        self.db.set_meta("run", run_id)
        self.core.reset()  # (self.frame stays: it arrived before this clock, for the new run's first tick)
        self._restore()
        for kind, ident, msg in carry:
            if self._queue(kind, ident, msg):
                (self.pending if kind == "action" else self.task_ends).append(msg)
        log.info("new run %r: previous Database kept as %s", run_id, kept)
        if kept is not None:
            self.bus.diagnose(f"new run {run_id!r}: the Database of the previous run is kept as {kept.name}",
                              key="clock")

    # -- the tick -----------------------------------------------------------------------------------
    def on_tick(self, clock: Clock) -> None:
        t = clock.time
        self.last_t = t
        if clock.run_id != self.run_id:
            self.on_run(clock)  # (hri.service.run calls it when the clock arrives; this is for other drivers)
        done = self.db.tick()
        if done is not None and clock.tick <= done:
            # committed before a restart (the rejoin protocol re-sends it): publish, do not apply again
            log.info("tick %d was applied before (last applied: %d): models published again", clock.tick, done)
            self.publish(t)
            return
        actions, self.pending = self.pending, []
        applied, self.queued = self.queued, []
        for a in sorted(actions, key=lambda a: (a.ended if a.ended is not None else t, a.action_id)):
            if a.agent not in self.core.models:
                self.bus.diagnose(f"action {a.action_id} ({a.action}) names unknown agent '{a.agent}'; "
                                  f"agents: {', '.join(sorted(self.core.models))}", key="actions")
                continue
            self.core.apply_action(a, self.frame, t)
        ends, self.task_ends = self.task_ends, []
        for status in ends:
            self.core.feedback.apply(status, self.frame, t)
        frame = self.frame
        if frame is not None and frame.tick != self.done_tick:
            self.core.observe(frame, t, self.humans)
            self.done_tick = frame.tick
        self._commit(clock, applied)

    def _commit(self, clock: Clock, applied=()) -> None:
        """The tick's changes into the Database (one transaction), then every model published."""
        t = clock.time
        self.last_clock = clock
        meta = {}
        if self.core.start_stamp is not None and not self.start_saved:
            meta["start"], self.start_saved = str(self.core.start_stamp), True
        feedback = json.dumps(self.core.feedback.state(), separators=(",", ":"))
        if feedback != self.feedback_saved:
            meta["feedback"] = self.feedback_saved = feedback
        self.db.apply(self.core.take_changes(), t, present=dict(self.core.present), meta=meta,
                      first_seen=self.core.take_first_seen(), tick=clock.tick, applied=applied)
        self.publish(t)

    def publish(self, t: float) -> None:
        for agent in sorted(self.core.models):
            if not ID.match(agent):
                continue
            self.bus.publish("beliefs/{agent}", BeliefModel(agent=agent, facts=self.core.model(agent),
                                                              present=self.core.present.get(agent, True)),
                             stamp=t, agent=agent)
            if agent != self.core.robot:
                self.bus.publish("beliefs/{agent}/divergences",
                                 Divergences(agent=agent, reference=self.core.robot, items=self.core.divergences(agent)),
                                 stamp=t, agent=agent)

    # -- the Database queryable ------------------------------------------------------------------------
    def answer(self, req: QueryRequest) -> DbReply:
        rel = req.key[len(self.settings.namespace) + 1:] if req.key.startswith(self.settings.namespace + "/") else req.key
        parts = rel.split("/")
        if len(parts) >= 2 and parts[0] == "db" and parts[1] == "knowledge":
            return self._answer_knowledge(parts, req)
        try:
            q = parse_selector(req.key, req.parameters, self.settings.namespace)
        except SelectorError as exc:
            raise QueryError(str(exc)) from None
        if q.kind == "agents":
            return DbReply(query="agents", agents=self.db.agents())
        known = self.db.agents()
        if q.agent not in known:
            raise QueryError(f"unknown agent '{q.agent}'; agents with a model: {', '.join(known) or 'none yet'}")
        if q.kind == "model":
            facts = self.db.current(q.agent) if q.at is None else self.db.at(q.agent, q.at)
            return DbReply(query="model", agent=q.agent, at=q.at, facts=facts)
        return DbReply(query="history", agent=q.agent, facts=self.db.history(q.agent, q.subject, q.predicate))

    def _answer_knowledge(self, parts: list[str], req: QueryRequest) -> DbReply:
        """``db/knowledge[/HUMAN[/history]]`` (:mod:`.knowledge_store`)."""
        try:
            q = parse_knowledge_selector(parts, req.parameters, req.key)
        except SelectorError as exc:
            raise QueryError(str(exc)) from None
        if q.kind == "humans":
            return DbReply(query="knowledge_humans", agents=self.knowledge.humans())
        known = self.knowledge.humans()
        if q.human not in known:
            raise QueryError(f"no knowledge of '{q.human}'; humans with knowledge: {', '.join(known) or 'none yet'}")
        if q.kind == "current":
            entries = self.knowledge.current(q.human) if q.at is None else self.knowledge.at(q.human, q.at)
            return DbReply(query="knowledge", agent=q.human, at=q.at, knowledge=entries)
        return DbReply(query="knowledge_history", agent=q.human, knowledge=self.knowledge.history(q.human, q.task))

    def terminate(self) -> None:
        db = getattr(self, "db", None)
        if db is not None:
            db.close()


SERVICE = BeliefManagementService
