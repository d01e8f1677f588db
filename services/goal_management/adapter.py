"""Bus adapter of `goal_management` (2.3, 4.3): warnings -> ``speech``, intentions -> help goals.

The rules live in :mod:`services.goal_management.rules`; this only decodes and publishes, stamped
with the time of the message that caused the output.
"""

from __future__ import annotations

import logging

from hri.service import Service
from schemas.domain import Domain
from schemas.enums import Severity
from schemas.goals import GoalRequest

from .rules import GoalManager

log = logging.getLogger("goal_management")


class GoalManagementService(Service):
    name = "goal_management"

    def setup(self, bus) -> None:
        super().setup(bus)
        from sim.loader import ScenarioError, load_scenario

        try:
            domain = load_scenario(self.settings.scenario).domain
        except (ScenarioError, OSError) as exc:
            bus.diagnose(f"cannot load scenario '{self.settings.scenario}': {exc}", severity=Severity.ERROR)
            domain = Domain(name="empty")
        self.manager = GoalManager(domain)
        bus.subscribe("intentions/{human}/warnings", self._on_warning)
        bus.subscribe("intentions/{human}", self._on_estimate)
        bus.subscribe("ui/commands", self._on_ui)
        bus.subscribe("goals/status", self._on_status)

    def _stamp(self, msg) -> float:
        return msg.header.stamp if msg.header else 0.0

    def _emit(self, outs, stamp: float) -> None:
        for m in outs:
            if isinstance(m, GoalRequest):
                self.bus.publish("goals/requests", m, stamp=stamp)
            elif m.schema_name() == "GoalStatus":
                self.bus.publish("goals/status", m, stamp=stamp)
            else:
                self.bus.publish("speech", m, stamp=stamp)

    def _on_warning(self, msg, where) -> None:
        self._emit(self.manager.on_warning(msg), self._stamp(msg))

    def _on_estimate(self, msg, where) -> None:
        self._emit(self.manager.on_estimate(msg), self._stamp(msg))

    def _on_ui(self, msg, where) -> None:
        self._emit(self.manager.on_ui(msg), self._stamp(msg))

    def _on_status(self, msg, where) -> None:
        if msg.header and msg.header.source == self.name:
            return
        self.manager.on_status(msg)


SERVICE = GoalManagementService
