"""Typed entities, belief states and grounded human actions shared by the IG and the MDPs (4.2).

A *state* is the mapping ``(subject, predicate) -> value`` of :mod:`reasoning.logic`, built from a
:class:`~schemas.facts.BeliefModel` (facts that still hold). A grounded action is named
``name(arg1,arg2,...)`` with its arguments in the order of the action's parameters, so the
Intention Graph's action nodes and the MDPs' actions share ids.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field

from reasoning import logic
from schemas.domain import Action, Domain
from schemas.facts import Fact


@dataclass(frozen=True)
class GroundedAction:
    """One applicable ``(name, binding)`` of a domain action for one actor."""

    id: str
    name: str
    binding: tuple[tuple[str, object], ...]
    target: str | None
    bound: tuple[tuple[str, object], ...] = ()
    """Variables that are not parameters but the preconditions bind (``$surface`` of the brackets
    domain's ``fix``, the place the agent stands at): its target and postconditions name them."""

    @property
    def bind(self) -> dict[str, object]:
        return {**dict(self.bound), **dict(self.binding)}

    def parameters(self) -> dict[str, str]:
        return {k[1:]: str(v) for k, v in self.binding}


def ancestors(domain: Domain, typ: str) -> list[str]:
    """``typ`` and its parent types, nearest first (the domain's ``types`` table)."""
    out, seen = [], set()
    t: str | None = typ
    while t is not None and t not in seen:
        out.append(t)
        seen.add(t)
        t = domain.types.get(t)
    return out


@dataclass
class EntityTable:
    """Entity ids by type (with every ancestor type), from the world and the agents of a scenario."""

    by_type: dict[str, list[str]] = field(default_factory=dict)

    def add(self, domain: Domain, entity: str, typ: str) -> None:
        for t in ancestors(domain, typ):
            bucket = self.by_type.setdefault(t, [])
            if entity not in bucket:
                bucket.append(entity)

    def frozen(self) -> tuple[tuple[str, tuple[str, ...]], ...]:
        return tuple(sorted((t, tuple(sorted(ids))) for t, ids in self.by_type.items()))

    @classmethod
    def from_scenario(cls, loaded) -> "EntityTable":
        """Entities of a :class:`sim.loader.LoadedScenario` (world, robot and humans)."""
        domain, world, sc = loaded.domain, loaded.world, loaded.scenario
        table = cls()
        for loc in world.locations:
            table.add(domain, loc.id, "location")
        for room in world.rooms:
            table.add(domain, room.id, "room")
        for area in world.areas:
            table.add(domain, area.id, "area")
        for f in world.furniture:
            table.add(domain, f.id, f.type)
            table.add(domain, f.id, "furniture")
        for o in world.objects:
            table.add(domain, o.id, o.type)
            table.add(domain, o.id, "object")
        table.add(domain, sc.agents.robot.id, "robot")
        table.add(domain, sc.agents.robot.id, "agent")
        for h in sc.agents.humans:
            table.add(domain, h.id, "human")
            table.add(domain, h.id, "agent")
        return table


def state_of(facts: Iterable[Fact]) -> dict[tuple[str, str], object]:
    """The current state of a belief model: facts whose interval is still open."""
    return {(f.subject, f.predicate): f.value for f in facts if f.until is None}


def actor_parameter(action: Action, entities: Mapping[str, list[str]], actor: str) -> str | None:
    """The parameter that names who performs ``action``: the first one whose type ``actor`` has."""
    for name, typ in action.parameters.items():
        if actor in entities.get(typ, ()):
            return name
    return None


def human_actions(domain: Domain, entities: Mapping[str, list[str]], human: str) -> dict[str, tuple[Action, str]]:
    """Domain actions a human may perform, with the parameter bound to the human."""
    out = {}
    for name, action in domain.actions.items():
        if "human" not in action.agents:
            continue
        actor = actor_parameter(action, entities, human)
        if actor is not None:
            out[name] = (action, actor)
    return out


def action_id(name: str, action: Action, binding: Mapping[str, object]) -> str:
    return f"{name}({','.join(str(binding[f'${p}']) for p in action.parameters)})"


def bindings(action: Action, state: logic.State, entities: Mapping[str, list[str]],
             fixed: Mapping[str, object]) -> list[dict[str, object]]:
    """The bindings :func:`reasoning.logic.groundings` gives, found precondition-first.

    The positive preconditions are matched against the state first (they bind most parameters
    directly), then the remaining parameters are enumerated by type and the ``not`` / ``neq``
    conditions checked. Much faster than enumerating every typed combination first when the
    state is small, which is what the MDPs do thousands of times.
    """
    positives = [c for c in action.preconditions if isinstance(c, list)]
    negatives = [c for c in action.preconditions if not isinstance(c, list)]
    start = {f"${k}": v for k, v in fixed.items()}
    params = list(action.parameters.items())
    out, seen = [], set()
    for b in logic.satisfy(positives, state, start):
        if any(f"${p}" in b and b[f"${p}"] not in entities.get(t, ()) for p, t in params):
            continue
        free = [(p, t) for p, t in params if f"${p}" not in b]

        def rec(i: int, cur: dict) -> None:
            if i == len(free):
                for full in logic.satisfy(negatives, state, cur):
                    key = tuple(str(full[f"${p}"]) for p, _ in params)
                    if key not in seen:
                        seen.add(key)
                        out.append(full)
                return
            p, t = free[i]
            for ent in entities.get(t, ()):
                rec(i + 1, {**cur, f"${p}": ent})

        rec(0, dict(b))
    return out


def ground(name: str, action: Action, actor: str, human: str, state: logic.State,
           entities: Mapping[str, list[str]]) -> list[GroundedAction]:
    """Every grounding of ``action`` performed by ``human`` whose preconditions hold in ``state``."""
    out = []
    for b in bindings(action, state, entities, {actor: human}):
        params = {f"${p}": b[f"${p}"] for p in action.parameters}
        target = b.get(action.target)
        named = {t for post in action.postconditions for t in post if isinstance(t, str)} | {action.target}
        bound = tuple(sorted((k, v) for k, v in b.items() if k not in params and k in named))
        out.append(GroundedAction(action_id(name, action, params), name, tuple(sorted(params.items())),
                                  None if target is None else str(target), bound))
    return out


def applicable(domain: Domain, entities: Mapping[str, list[str]], human: str, state: logic.State) -> list[GroundedAction]:
    """Action nodes of an IG: the human's actions whose preconditions hold in ``state`` (4.2)."""
    out: list[GroundedAction] = []
    for name, (action, actor) in human_actions(domain, entities, human).items():
        out.extend(ground(name, action, actor, human, state, entities))
    return sorted(out, key=lambda g: g.id)


def precondition_predicates(domain: Domain) -> frozenset[str] | None:
    """Base predicates (the part before a ``:``) named by the preconditions of the domain's human
    actions, ``not`` included; None when one of them is a variable.

    :func:`applicable` reads only the facts of these predicates (a pattern matches a fact of its
    own predicate, a pairwise one every fact of its base), so its answer is a function of them."""
    out: set[str] = set()
    for action in domain.actions.values():
        if "human" not in action.agents:
            continue
        for c in action.preconditions:
            pattern = c if isinstance(c, list) else getattr(c, "not_", None)
            if pattern is None:
                continue  # neq: compares bindings only
            pred = pattern[1]
            if not isinstance(pred, str) or logic.is_var(pred):
                return None
            out.add(pred.partition(":")[0])
    return frozenset(out)


class ApplicableCache:
    """:func:`applicable` for one human, remembered per state restricted to
    :func:`precondition_predicates` (in the state's order): a recognizer asks every tick with a
    belief that rarely changes, and grounding the domain's actions is most of its tick (issue 19)."""

    MAX_STATES = 256

    def __init__(self, domain: Domain, entities: Mapping[str, list[str]], human: str) -> None:
        self.domain = domain
        self.entities = entities
        self.human = human
        self.relevant = precondition_predicates(domain)
        self._memo: dict[tuple, list[GroundedAction]] = {}
        self.hits = 0

    def __call__(self, state: logic.State) -> list[GroundedAction]:
        rel = self.relevant
        if rel is None:
            key = tuple(state.items())
        else:
            key = tuple(item for item in state.items() if item[0][1].partition(":")[0] in rel)
        acts = self._memo.get(key)
        if acts is None:
            acts = applicable(self.domain, self.entities, self.human, state)
            if len(self._memo) >= self.MAX_STATES:
                self._memo.clear()
            self._memo[key] = acts
        else:
            self.hits += 1
        return list(acts)
