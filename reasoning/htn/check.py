"""Can intention recognition see every action the planner may give a human? (6.2.1, 6.6.1)

"Every action in a planning domain that can be performed by humans need to be present in this
list [of the actions intention recognition knows]." Intention recognition reads the same domain file,
so every action is in its list; what can still be missing is the geometry that detects it. An action
is detected from the distance of the human's body or right hand to the action's target (4.2.3,
``Action.observation``), and situation assessment / the pose tracker measure those distances only to
some kinds of entities (:data:`MEASURED`). :func:`detectability` reports every human action whose
target is not among them, and, as a separate kind, every human action whose preconditions name
perception relations (``isReachableBy:*``): an Intention Graph lists the actions applicable in the
human's belief model, which holds no perception facts (3.5), so such an action is only in his graph
if intention recognition adds his perception facts to that state.

Joint actions are checked for the human as their first actor (the giver): when the human only
receives, the robot's collaborative planner runs the joint action (7.4) and plan management treats
the node as a synchronisation point of the human's stream.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from reasoning import logic
from schemas.domain import Domain

from .model import ancestors

_HAND = ("object", "furniture", "surface", "container", "location", "agent", "human", "robot")
MEASURED: dict[str, tuple[str, ...]] = {
    "hand": _HAND,
    "approach_leave": _HAND,
    "body": ("location", "furniture", "object", "room", "area"),
}
"""Entity types (and their subtypes) whose distance to a human's right hand / body situation
assessment computes (``handDistance:*``, ``distance:*``) and the pose tracker of intention
recognition observes: a location through the top of the furniture it stands for. Agents are
measured since issue 12 (``handDistance:robot``, a give to the robot); before, a human's give was
undetectable."""

PERCEPTION = ("isVisibleBy", "isReachableBy", "isNextTo", "isMoving", "isMovingToward", "isOrientedToward",
              "distance", "handDistance", "isLookingAt", "pose")


@dataclass(frozen=True)
class Undetectable:
    """One problem: the action, what is wrong, and its kind."""

    action: str
    problem: str
    kind: Literal["geometry", "perception"]

    def __str__(self) -> str:
        return f"{self.action}: {self.problem}"


def human_actions(domain: Domain) -> list[str]:
    return [n for n, a in domain.actions.items() if "human" in a.agents]


def detectability(domain: Domain) -> list[Undetectable]:
    """Every human action intention recognition could not detect, with the reason."""
    out: list[Undetectable] = []
    for name in human_actions(domain):
        a = domain.actions[name]
        typ = a.parameters.get(a.target[1:])
        bound = any(isinstance(c, list) and a.target in c for c in a.preconditions)
        if typ is None and not bound:
            out.append(Undetectable(name, f"target {a.target} has no type (not a parameter)", "geometry"))
            continue
        # a target the preconditions bind (the brackets domain's fix: [$agent, isAt, $surface]) is
        # grounded by them; its type is whatever they bind, so the distance check below is skipped
        kinds = (set(ancestors(domain, typ)) if domain.types else {typ}) if typ is not None else None
        measured = MEASURED[a.observation]
        if kinds is not None and not kinds & set(measured):
            out.append(Undetectable(
                name, f"a {a.observation} action on a {typ}: situation assessment measures no {a.observation} "
                      f"distance to a {typ} (only to {', '.join(measured)})", "geometry"))
        perception = sorted({str(c[1]).split(":", 1)[0] for c in a.preconditions
                             if isinstance(c, list) and logic.is_pairwise(c[1])
                             and str(c[1]).split(":", 1)[0] in PERCEPTION})
        if perception:
            out.append(Undetectable(
                name, f"preconditions name perception relations ({', '.join(perception)}) that the human's belief "
                      f"model lacks: his Intention Graph must add them from world/facts", "perception"))
    return out
