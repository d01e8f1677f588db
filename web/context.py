"""What the tablet offers and the dashboard draws: the loaded world, its agents and the domain's goals.

The tablet lets a person choose a goal among the domain's goals, with parameters (thesis 6.3.2,
human-leader modality), and, in a guide world, pick a destination of the semantic map on a
touchscreen (13.2.2). This module turns a scenario (world + agents + domain) into those choices
and checks a goal request against them, so a wrong goal is refused with a message that names the
field, before anything reaches the bus. It imports nothing from Zenoh or FastAPI.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field
from typing import Any

from schemas.domain import Domain, GoalSpec
from schemas.scenario import Scenario
from schemas.world import World

log = logging.getLogger("web.context")

GUIDE_GOAL = "guide_to"
"""Name of the guide goal (ch. 12); its first parameter is the destination."""


class GoalError(ValueError):
    """A goal request that does not fit the domain; ``loc`` names the offending field."""

    def __init__(self, loc: tuple[str, ...], msg: str) -> None:
        super().__init__(msg)
        self.loc = loc
        self.msg = msg


@dataclass
class UiContext:
    """The scenario as the tablet and dashboard see it. Every part is optional: with no
    scenario loaded the tablet still sends goals, the dashboard still draws what the bus says."""

    scenario: Scenario | None = None
    world: World | None = None
    domain: Domain | None = None
    services: list[str] = field(default_factory=list)
    error: str | None = None

    # -- entities -------------------------------------------------------------------------------
    def _ancestors(self, type_name: str) -> list[str]:
        chain, seen = [type_name], {type_name}
        types = self.domain.types if self.domain else {}
        cur = type_name
        while types.get(cur) and types[cur] not in seen:
            cur = types[cur]
            chain.append(cur)
            seen.add(cur)
        return chain

    def humans(self) -> list[str]:
        return [h.id for h in self.scenario.agents.humans] if self.scenario else []

    def robot(self) -> str:
        return self.scenario.agents.robot.id if self.scenario else "robot"

    def destinations(self) -> list[dict[str, Any]]:
        """Destinations of the semantic map (guide worlds, ch. 12); empty otherwise."""
        if self.world is None or self.world.semantic_map is None:
            return []
        return [
            {"id": n.id, "label": n.label or n.id.replace("_", " "), "position": n.position}
            for n in self.world.semantic_map.nodes if n.destination
        ]

    def candidates(self, type_name: str) -> list[str]:
        """World entities a goal parameter of ``type_name`` may name (subtypes included)."""
        t = type_name.lower()
        if t in ("human", "person"):
            return self.humans()
        if t == "agent":
            return [self.robot(), *self.humans()]
        if t in ("destination",):
            return [d["id"] for d in self.destinations()]
        if self.world is None:
            return []
        out: list[str] = []
        if t in ("location", "place"):
            out += [loc.id for loc in self.world.locations]
            out += [d["id"] for d in self.destinations() if d["id"] not in out]
            return out
        if t == "room":
            return [r.id for r in self.world.rooms]
        for group in (self.world.furniture, self.world.objects):
            for e in group:
                if t in ("entity", "thing") or t in self._ancestors(e.type) or t == e.id:
                    out.append(e.id)
        if not out and t in ("object", "furniture"):
            out = [e.id for e in (self.world.objects if t == "object" else self.world.furniture)]
        return out

    # -- goals ----------------------------------------------------------------------------------
    def goals(self) -> dict[str, GoalSpec]:
        return dict(self.domain.goals) if self.domain else {}

    def goal_options(self) -> list[dict[str, Any]]:
        """Each goal of the domain with its parameters and the values each may take."""
        out = []
        for name, g in self.goals().items():
            out.append({
                "name": name,
                "task": g.task,
                "description": g.description,
                "parameters": [
                    {"name": p, "type": t, "choices": self.candidates(t)} for p, t in g.parameters.items()
                ],
            })
        return out

    def guide_parameter(self) -> str:
        g = self.goals().get(GUIDE_GOAL)
        return next(iter(g.parameters), "destination") if g else "destination"

    def check_goal(self, name: str, parameters: dict[str, str]) -> None:
        """Raise :class:`GoalError` if ``name``/``parameters`` do not fit the loaded domain.

        With no domain loaded every well-formed goal passes (goal management decides)."""
        goals = self.goals()
        if self.domain is None:
            return
        if name == GUIDE_GOAL and name not in goals and self.destinations():
            spec = GoalSpec(task=GUIDE_GOAL, parameters={"destination": "destination"})
        elif name not in goals:
            known = ", ".join(sorted(goals)) or "none"
            raise GoalError(("body", "name"), f"unknown goal '{name}' for domain '{self.domain.name}'; known goals: {known}")
        else:
            spec = goals[name]
        for p in parameters:
            if p not in spec.parameters:
                raise GoalError(("body", "parameters", p),
                                f"goal '{name}' has no parameter '{p}'; its parameters: {', '.join(spec.parameters) or 'none'}")
        for p, t in spec.parameters.items():
            if p not in parameters:
                raise GoalError(("body", "parameters", p), f"goal '{name}' needs parameter '{p}' ({t})")
            choices = self.candidates(t)
            if choices and parameters[p] not in choices:
                raise GoalError(("body", "parameters", p),
                                f"'{parameters[p]}' is not a known {t} for '{p}'; known: {', '.join(choices)}")

    # -- what the browser gets ------------------------------------------------------------------
    def as_dict(self) -> dict[str, Any]:
        sc, w = self.scenario, self.world
        agents = []
        if sc is not None:
            r = sc.agents.robot
            agents.append({"id": r.id, "kind": "robot", "fov": r.fov, "position": r.start.position})
            for h in sc.agents.humans:
                agents.append({"id": h.id, "kind": "human", "fov": h.fov, "position": h.start.position,
                               "present": h.present})
        return {
            "scenario": sc.name if sc else None,
            "description": sc.description if sc else "",
            "domain": self.domain.name if self.domain else None,
            "error": self.error,
            "world": w.model_dump(mode="json", by_alias=True) if w else None,
            "agents": agents,
            "goals": self.goal_options(),
            "guide": {"goal": GUIDE_GOAL, "parameter": self.guide_parameter(), "destinations": self.destinations()},
            "services": self.services,
        }


def load_context(scenario: str | None, services: list[str] | None = None) -> UiContext:
    """The context of scenario ``scenario`` (a name in sim/scenarios/ or a path).

    A scenario that cannot be loaded does not stop the tablet: the reason is kept in ``error``
    and shown on both pages, and stop / pause / resume keep working."""
    ctx = UiContext(services=list(services or []))
    if not scenario:
        return ctx
    try:
        from sim.loader import load_scenario
    except ImportError as exc:
        ctx.error = f"scenario loader unavailable ({exc}); no world or goals loaded"
        log.warning(ctx.error)
        return ctx
    try:
        loaded = load_scenario(scenario)
    except Exception as exc:  # ScenarioError names file, line and field
        ctx.error = f"cannot load scenario '{scenario}': {exc}"
        log.warning(ctx.error)
        return ctx
    ctx.scenario, ctx.world, ctx.domain = loaded.scenario, loaded.world, loaded.domain
    return ctx
