"""Bus adapter of `situation_assessment` (thesis 3.4, 12.3): perception/entities in, world/facts out.

The scene (world, domain, agents' reach and field of view) comes from the scenario named by
``settings.scenario``. Touch events of ``perception/events`` feed the ``touch`` observability rule (3.2.1). Each tick,
the latest EntityFrame is assessed by the pure core
(:class:`~services.situation_assessment.assessment.SituationAssessment`) and the FactFrame is
published in ``on_tick``, stamped with the frame's simulation time.
"""

from __future__ import annotations

import logging

from hri.service import Service
from schemas.enums import EventKind
from schemas.perception import Clock, EntityFrame, PerceptionEvent

from .assessment import AgentModel, SituationAssessment

log = logging.getLogger("hri.situation_assessment")


def agent_models(scenario) -> list[AgentModel]:
    """Reach and field of view of each agent of a scenario."""
    r = scenario.agents.robot
    out = [AgentModel(id=r.id, kind="robot", reach=r.arm_reach, fov=r.fov, height=r.head_height)]
    out += [AgentModel(id=h.id, kind="human", reach=h.reach, fov=h.fov, height=h.height) for h in scenario.agents.humans]
    return out


class SituationAssessmentService(Service):
    name = "situation_assessment"

    def setup(self, bus) -> None:
        super().setup(bus)
        from sim.loader import load_scenario

        loaded = load_scenario(self.settings.scenario)
        self.core = SituationAssessment(loaded.world, loaded.domain, agent_models(loaded.scenario),
                                        robot_id=loaded.scenario.agents.robot.id)
        self.frame: EntityFrame | None = None
        self.done_tick = -1
        self.clock_tick = -1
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

    def on_tick(self, clock: Clock) -> None:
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

    def terminate(self) -> None:
        core = getattr(self, "core", None)
        if core is not None:
            core.close()


SERVICE = SituationAssessmentService
