"""Bus adapter of `plan_management` (thesis 6.2.2, 6.5): the planners behind ``planner/{name}`` and
the plan manager.

Inputs: ``goals/requests`` (the tablet, goal management, a scenario's ``goal`` steps),
``beliefs/{agent}`` and ``world/facts`` (what a ``PlanRequest`` carries), ``actions/detected``
(intention recognition: the humans' actions, 6.6.1); as feedback ``tasks/status/{task}`` (the task
executor), ``ui/commands`` (pause, resume, stop, cancel, set_modality) and ``goals/status`` (a help
goal cancelled by goal management, 4.5). Outputs: ``plans/current``, ``tasks/requests``, ``speech``,
``goals/status``.

The core is :class:`~services.plan_management.manager.PlanManager`. It decides at every tick
(``on_tick``): in lockstep that makes a plan depend on the inputs of the tick, not on the order in
which they arrived, so that a recording replays identically. In real time it also decides right
after a goal, a task status, a detected action or a tablet command (event-driven; ``hri bench
coworker`` measures it). The planner is called in-process when this process serves it (the default
``htn``), else queried on ``planner/{name}``; either way the request's budget keeps the answer
below :data:`~schemas.plans.PLANNER_QUERY_TIMEOUT`, so a plan never holds a lockstep ack back for
long. The planners this process serves answer other clients on a thread of their own.
"""

from __future__ import annotations

import logging

from hri.service import Service
from schemas.enums import PlanErrorKind, Severity
from schemas.plans import PLANNER_QUERY_TIMEOUT, PlanError, PlanRequest, SharedPlan

from .manager import Outputs, PlanManager
from .planners import PlannerServer

log = logging.getLogger("plan_management")


def scenario_entities(loaded) -> dict[str, str]:
    """Entity id -> domain type of every id a plan may name (world and agents of a scenario)."""
    world, sc = loaded.world, loaded.scenario
    ents: dict[str, str] = {}
    for room in world.rooms:
        ents[room.id] = "room"
    for loc in world.locations:
        ents[loc.id] = "location"
    for area in world.areas:
        ents[area.id] = "area"
    for f in world.furniture:
        ents[f.id] = f.type
    for o in world.objects:
        ents[o.id] = o.type
    ents[sc.agents.robot.id] = "robot"
    for h in sc.agents.humans:
        ents[h.id] = "human"
    return ents


class PlanManagementService(Service):
    name = "plan_management"

    def __init__(self, settings) -> None:
        super().__init__(settings)
        self.planners = PlannerServer(getattr(settings, "planners", "htn"))
        self.core: PlanManager | None = None
        self.event_driven = getattr(settings, "time_mode", "realtime") == "realtime"

    def setup(self, bus) -> None:
        super().setup(bus)
        from sim.loader import ScenarioError, load_scenario

        try:
            loaded = load_scenario(self.settings.scenario)
        except (ScenarioError, OSError) as exc:
            self.planners.serve(bus)
            bus.diagnose(f"cannot load scenario '{self.settings.scenario}': {exc}", severity=Severity.ERROR)
            log.error("cannot load scenario %s: %s", self.settings.scenario, exc)
        else:
            sc = loaded.scenario
            plan_settings = sc.plan_settings(loaded.domain)
            self.planners.add(plan_settings.planner)  # the planner the domain declares (brackets: mamdp), served too
            self.planners.serve(bus)
            kw = dict(domain_ref=str(loaded.domain_path or sc.domain), entities=scenario_entities(loaded),
                      robot=sc.agents.robot.id, humans=[h.id for h in sc.agents.humans],
                      planner=self._planner(plan_settings.planner), settings=plan_settings, modality=sc.modality,
                      seed=sc.seed)
            # the MAMDP's hierarchy is built in the background from now on (the first goal waits for it)
            self.planners.prepare(plan_settings.planner, kw["domain_ref"], [kw["robot"], *kw["humans"]])
            teacher = sc.teacher_settings(loaded.domain)
            if teacher.enabled:  # the teacher of chapter 10 (services/plan_management/teacher.py)
                from .teacher import TeachingPlanManager, knowledge_from_db

                humans = kw["humans"]
                self.core = TeachingPlanManager(loaded.domain, teacher=teacher, knowledge=sc.knowledge,
                                                restore=lambda: knowledge_from_db(bus, humans), **kw)
            else:
                self.core = PlanManager(loaded.domain, **kw)
        bus.subscribe("goals/requests", self._event("on_goal"))
        bus.subscribe("actions/detected", self._event("on_action"))
        bus.subscribe("tasks/status/{task}", self._event("on_task_status"))
        bus.subscribe("ui/commands", self._event("on_ui"))
        bus.subscribe("goals/status", self._on_goal_status)
        bus.subscribe("beliefs/{agent}", self._state("on_belief"))
        bus.subscribe("world/facts", self._state("on_facts"))
        bus.subscribe("intentions/{human}", self._state("on_intentions"))  # feedback: engagement (9.7.1)
        bus.subscribe("perception/events", self._speech)

    def _planner(self, name: str):
        if name in self.planners.planners:
            return lambda req: self.planners.answer(name, req)

        def query(req: PlanRequest) -> SharedPlan | PlanError:
            assert self.bus is not None
            try:
                replies = self.bus.get(f"planner/{name}", payload=req, timeout=PLANNER_QUERY_TIMEOUT)
            except Exception as exc:
                return PlanError(request_id=req.request_id, planner=name, goal=req.goal, kind=PlanErrorKind.INTERNAL,
                                 error=f"query of planner/{name} failed: {exc}")
            for r in replies:
                if isinstance(r.message, (SharedPlan, PlanError)):
                    return r.message
            return PlanError(request_id=req.request_id, planner=name, goal=req.goal,
                             kind=PlanErrorKind.UNKNOWN_PLANNER,
                             error=f"no answer from planner/{name} within {PLANNER_QUERY_TIMEOUT:g} s")

        return query

    # -- handlers --------------------------------------------------------------------------------
    def _stamp(self, msg) -> float:
        return msg.header.stamp if msg.header is not None else 0.0

    def _event(self, method: str):
        def handle(msg, where) -> None:
            if self.core is None:
                return
            getattr(self.core, method)(msg)
            if self.event_driven:
                self._step(self._stamp(msg))
        return handle

    def _state(self, method: str):
        def handle(msg, where) -> None:
            if self.core is not None:
                getattr(self.core, method)(msg)
        return handle

    def _speech(self, msg, where) -> None:
        """The human's yes / no to the teacher's questions (10.5.1.3)."""
        if self.core is not None and hasattr(self.core, "on_event"):
            self._event("on_event")(msg, where)

    def _on_goal_status(self, msg, where) -> None:
        if msg.header is not None and msg.header.source == self.name:
            return
        self._event("on_goal_status")(msg, where)

    def on_tick(self, clock) -> None:
        if self.core is not None:
            self._step(clock.time)

    def _step(self, now: float) -> None:
        assert self.core is not None
        try:
            out = self.core.step(now)
        except Exception as exc:
            log.exception("plan management step failed")
            assert self.bus is not None
            self.bus.diagnose(f"plan management failed: {type(exc).__name__}: {exc}", severity=Severity.ERROR)
            return
        self.publish(out, self.core.now)

    def publish(self, out: Outputs, stamp: float) -> None:
        bus = self.bus
        assert bus is not None
        for p in out.plans:
            bus.publish("plans/current", p, stamp=stamp)
        for t in out.tasks:
            bus.publish("tasks/requests", t, stamp=stamp)
        for u in out.utterances:
            bus.publish("speech", u, stamp=stamp)
        for g in out.goals:
            bus.publish("goals/status", g, stamp=stamp)
        for k in getattr(out, "knowledge", ()):
            bus.publish("knowledge/{human}", k, stamp=stamp, human=k.human)
        for p in out.problems:
            log.warning("%s", p)
            bus.diagnose(p, severity=Severity.WARNING, key="goals/requests")

    def terminate(self) -> None:
        self.planners.close()
        super().terminate()


SERVICE = PlanManagementService
