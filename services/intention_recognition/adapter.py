"""Bus adapter of `intention_recognition` (thesis ch. 4): decodes, calls the cores, encodes.

Inputs: ``beliefs/{agent}`` (belief models), ``perception/entities`` (poses), ``perception/events``
(context changes), ``world/facts`` (validated and counted; the observation classes are computed
from the poses). The scenario (``settings.scenario``) gives the domain, the world's entities and
the contexts known at the start.

Feedback: ``plans/current``. While a shared plan with a stream for a human is being executed, his
Intention Graph has only his applicable actions and their observations (4.2.5, 6.6.1); it gets its
intentions back when the plan ends. A help goal's plan (``beneficiary``, 4.3.2) is the robot's own
initiative: his intentions stay, so that a change of intention is seen (4.5), and his MDPs are
evaluated with the robot's part of that plan done on the objects it has begun acting on
(``HumanRecognizer.set_help``); once his own stream is done, his graph is that of a shared plan. In the coworker domain, whose actions name perception
relations (``isReachableBy:greg``), the applicable actions are found in his belief model plus the
pairwise facts of ``world/facts`` (as the planner does, 8.3).

While a multi-agent MDP plan runs (``SharedPlan.planner == 'mamdp'``), each of its model instances
(the plan's HTN tree) is a *plan intention* of the graph of each human with a stream in it, beside
the domain's own intentions, with the context *have a shared plan* observed true (9.7.1): the
hierarchy is built here, in a background thread, from the domain's model file
(:mod:`.plan_intentions`).

Outputs, each tick (``on_tick``): ``intentions/{human}`` for every present monitored human,
``actions/detected`` when an action is detected, ``intentions/{human}/warnings`` for a new
divergent belief (never the same warning twice).

Restarts (issue 18.2): after each tick, once its outputs are published, the recognizers' state
(:meth:`HumanRecognizer.state`: the action counter, the warnings given, detection state), the
pose tracker's history and the contexts go into ``{data_dir}/intention_recognition-SCENARIO.sqlite``
(:class:`hri.persist.StateStore`) with the tick's number and run id. A restarted service
continues from it when the first clock names the same (non-empty) run id; a tick it already
completed is not stepped again. A clock without a run id never continues a stored state.
Beliefs are rebuilt (belief management publishes them every tick).
"""

from __future__ import annotations

import logging

from hri.service import Service
from schemas.enums import EventKind, PlanState, Severity, TaskState

from .entities import EntityTable, state_of
from .mdp import MDPCache
from .observations import PoseTracker, furniture_tops, static_positions
from .recognizer import HumanRecognizer

log = logging.getLogger("intention_recognition")


def preload_pgmpy() -> None:
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", FutureWarning)
        import pgmpy.inference  # noqa: F401
        import pgmpy.models  # noqa: F401


class IntentionRecognitionService(Service):
    name = "intention_recognition"

    def __init__(self, settings) -> None:
        super().__init__(settings)
        self.recognizers: dict[str, HumanRecognizer] = {}
        self.contexts: dict[str, object] = {}
        self.received = 0
        self.loaded = None
        self.plan_models = None
        """The domain's multi-agent MDP hierarchy, built at the first MAMDP plan (plan intentions, 9.7.1)."""
        self.background_models = True
        """Build it in a background thread (tests may set False to build it in the handler)."""

    def setup(self, bus) -> None:
        super().setup(bus)
        from hri.persist import StateStore, state_path
        from sim.loader import ScenarioError, load_scenario

        self.store = StateStore(state_path(self.settings.data_dir, self.name, self._scenario_name()))
        self.run_id: str | None = None
        self.restored_tick: int | None = None

        try:
            self.loaded = load_scenario(self.settings.scenario)
        except (ScenarioError, OSError) as exc:
            bus.diagnose(f"cannot load scenario '{self.settings.scenario}': {exc}", severity=Severity.ERROR)
            log.error("cannot load scenario %s: %s", self.settings.scenario, exc)
        else:
            self._build(self.loaded)
            preload_pgmpy()  # importing pgmpy takes seconds: do it before the first tick
        bus.subscribe("beliefs/{agent}", self._on_belief)
        bus.subscribe("perception/entities", self._on_frame)
        bus.subscribe("perception/events", self._on_event)
        bus.subscribe("world/facts", self._on_facts)
        bus.subscribe("plans/current", self._on_plan)

    def _build(self, loaded) -> None:
        domain, sc = loaded.domain, loaded.scenario
        entities = EntityTable.from_scenario(loaded).by_type
        pos, flat = static_positions(loaded.world)
        self.tracker = PoseTracker(domain, pos, flat, furniture_tops(loaded.world))
        mdps = MDPCache()
        radius = {loc.id: loc.radius for loc in loaded.world.locations}
        self.contexts = {k: v for k, v in sc.contexts.items() if k in domain.contexts}
        for h in sc.agents.humans:
            if h.monitored:
                self.recognizers[h.id] = HumanRecognizer(
                    domain, entities, h.id, self.tracker, mdps, robot=sc.agents.robot.id,
                    belief_source=sc.belief_source, location_radius=radius, intentions=sc.intentions)

    # -- handlers -----------------------------------------------------------------------------
    def _on_belief(self, msg, where) -> None:
        self.received += 1
        state = state_of(msg.facts)
        for r in self.recognizers.values():
            r.set_belief(msg.agent, state, present=msg.present)

    def _on_frame(self, msg, where) -> None:
        self.received += 1
        if self.recognizers:
            self.tracker.update(msg, msg.header.stamp if msg.header else 0.0)

    def _on_event(self, msg, where) -> None:
        self.received += 1
        if msg.kind is EventKind.CONTEXT:
            if not msg.name or msg.value is None:
                self.bus.diagnose("context event without name or value", key=where.key)
                return
            if self.loaded is not None and msg.name not in self.loaded.domain.contexts:
                self.bus.diagnose(f"unknown context '{msg.name}' (domain has {sorted(self.loaded.domain.contexts)})",
                                  key=where.key)
                return
            self.contexts[msg.name] = msg.value

    def _on_facts(self, msg, where) -> None:
        self.received += 1
        pairwise = {(f.subject, f.predicate): f.value for f in msg.facts if ":" in f.predicate and f.until is None}
        for r in self.recognizers.values():
            if r.uses_perception:
                r.set_perception(pairwise)

    def _on_plan(self, msg, where) -> None:
        self.received += 1
        active = msg.state in (PlanState.EXECUTING, PlanState.REPLANNING, PlanState.PROPOSED)
        for human, r in self.recognizers.items():
            mine = any(s.agent == human and s.nodes for s in msg.streams)
            helped = msg.beneficiary == human  # the robot helps him on its own initiative (4.3.2): 4.5 goes on
            # Once his own part of the help is done, the robot finishes the rest: with its part
            # laid over, his intention is achieved and nothing he does can be told apart from
            # another intention. His graph is then that of a shared plan until the plan ends.
            his_done = mine and all(n.state is TaskState.SUCCEEDED for s in msg.streams if s.agent == human
                                    for n in s.nodes)
            r.set_shared_plan(active and mine and (not helped or his_done))
            r.set_help(self._robot_part(msg) if active and helped else {})
        self._plan_intentions(msg, active)

    def _plan_intentions(self, plan, active: bool) -> None:
        """A multi-agent MDP plan (``planner == 'mamdp'``): its model instances become plan intentions of
        the graph of each human with a stream in it (9.7.1, :mod:`.plan_intentions`)."""
        from .plan_intentions import PlanModels

        mamdp = active and plan.planner == "mamdp" and plan.htn is not None and self.loaded is not None
        if mamdp and self.plan_models is None:
            self.plan_models = PlanModels(self.loaded.domain.name, background=self.background_models)
        if self.plan_models is not None:
            robot = self.loaded.scenario.agents.robot.id
            state = next((r.beliefs.get(robot) or r.beliefs.get(h) for h, r in self.recognizers.items()
                          if r.beliefs.get(robot) or r.beliefs.get(h)), None)
            tasks = [g.task for g in self.loaded.domain.goals.values() if g.task]
            self.plan_models.set_plan(plan if mamdp else None, tasks, state)
        for human, r in self.recognizers.items():
            mine = any(s.agent == human and s.nodes for s in plan.streams)
            r.set_plan_models(self.plan_models if mamdp and mine else None)

    def _robot_part(self, plan) -> dict[tuple[str, str], object]:
        """What the robot's part of a help plan does to the objects it has begun acting on: the effects of
        its stream, in order, on those objects (the glass the robot took is, for his intentions, in the
        kitchen where it takes it). Objects the robot has not touched yet stay as he believes them, so
        that a change of his intention before the robot acts on them shows as in 4.5."""
        from reasoning import logic

        if self.loaded is None:
            return {}
        robot = self.loaded.scenario.agents.robot.id
        begun = (TaskState.RUNNING, TaskState.PAUSED, TaskState.SUCCEEDED)
        out: dict[tuple[str, str], object] = {}
        for stream in plan.streams:
            if stream.agent != robot:
                continue
            effects = []
            touched: set[str] = set()
            for node in stream.nodes:
                action = self.loaded.domain.actions.get(node.task)
                if action is None:
                    continue
                try:
                    posts = logic.postconditions(action, {f"${k}": v for k, v in node.parameters.items()})
                except KeyError:
                    continue
                objects = {v for k, v in node.parameters.items() if action.parameters.get(k) not in ("agent", "location")}
                if node.state in begun:
                    touched |= objects
                effects += [(str(subj), str(pred), value) for subj, pred, value in posts]
            for subj, pred, value in effects:
                if subj in touched:
                    out[(subj, pred)] = value
        return out

    def _scenario_name(self) -> str:
        from pathlib import Path

        return Path(str(self.settings.scenario)).stem

    # -- restart ------------------------------------------------------------------------------
    def _state(self) -> dict:
        docs = {f"recognizer/{h}": r.state() for h, r in self.recognizers.items()}
        if self.recognizers:
            docs["tracker"] = self.tracker.state()
        docs["contexts"] = dict(self.contexts)
        return docs

    def on_run(self, clock) -> None:
        """The first clock (or one of another run) decides whether the stored state continues."""
        stored = self.store.run_id
        if self.run_id is not None and self.loaded is not None:  # a new run while running: start afresh
            self.recognizers = {}
            self._build(self.loaded)
        if stored is not None and stored != clock.run_id:
            kept = self.store.rotate()
            log.info("new run %r: state of run %r kept as %s", clock.run_id, stored, kept)
        elif clock.run_id and stored == clock.run_id and not self.store.empty() and self.run_id is None:
            docs = self.store.load()
            for h, r in self.recognizers.items():
                if f"recognizer/{h}" in docs:
                    r.restore(docs[f"recognizer/{h}"])
            if "tracker" in docs and self.recognizers:
                self.tracker.restore(docs["tracker"])
            self.contexts.update(docs.get("contexts", {}))
            self.restored_tick = self.store.tick
            log.info("continuing run %r from tick %s (%s)", clock.run_id, self.store.tick, self.store.path)
        self.run_id = clock.run_id

    # -- tick ---------------------------------------------------------------------------------
    def on_tick(self, clock) -> None:
        if clock is None or not self.recognizers:
            return
        if clock.run_id != self.run_id:
            self.on_run(clock)  # (hri.service.run calls it when the clock arrives; this is for other drivers)
        done = self.restored_tick
        if done is not None and clock.tick <= done:
            log.info("tick %d was completed before a restart (last: %d): not stepped again", clock.tick, done)
            return
        self.restored_tick = None
        self._step(clock)
        self.store.save(self._state(), tick=clock.tick, run_id=clock.run_id)

    def _step(self, clock) -> None:
        for human, r in self.recognizers.items():
            try:
                res = r.step(clock.time, self.contexts)
            except Exception as exc:  # a bad belief must not stop the other humans
                log.exception("recognition of %s failed", human)
                self.bus.diagnose(f"intention recognition of '{human}' failed: {exc}", severity=Severity.ERROR)
                continue
            if res is None:
                continue
            for d in res.detected:
                self.bus.publish("actions/detected", d, stamp=clock.time)
            if res.warning is not None:
                self.bus.publish("intentions/{human}/warnings", res.warning, stamp=clock.time, human=human)
            self.bus.publish("intentions/{human}", res.estimate, stamp=clock.time, human=human)


    def terminate(self) -> None:
        store = getattr(self, "store", None)
        if store is not None:
            store.close()


SERVICE = IntentionRecognitionService
