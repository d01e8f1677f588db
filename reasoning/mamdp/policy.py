"""Running a hierarchy of MAMDPs: policy queries on real states, macro stacks, horizons (9.2, 9.7).

:class:`MamdpPlanner` builds the top model for the agents present (one MAMDP of the top model for
two or more agents, the single-agent model for one) from the current real state, and answers:

* :meth:`MamdpPlanner.decide`: the primitive joint action to take now. Execution is hierarchical
  (A.2): a macro runs its sub-model until that reaches one of its goal states, then the parent
  chooses again (9.4.5); the *stack* of running models is the caller's (:class:`Stack`), so the
  plan manager can ask again as the state changes. A model asked about a state where its choice
  cannot run (the sub-model is at a dead end there) takes its next best action by ``Q``.
* :meth:`MamdpPlanner.horizon`: ``h`` policy steps ahead, each with its most likely outcome
  (9.7), for :func:`reasoning.mamdp.plan.to_shared_plan`.

A real state is ``{(entity, attribute): value}`` (the facts of the domain, as in
:mod:`reasoning.logic`).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from itertools import count

import numpy as np

from . import names as N
from .actions import CAction, Kind, outcomes
from .errors import ModelError
from .hierarchy import Bound, Hierarchy
from .space import Slot
from .spec import Library

RealState = Mapping[tuple[str, str], str]
DEFAULT_HORIZON = 12
"""Policy steps turned into a plan (9.7): enough for both agents to assemble one bracket each
(about six steps each) and start on the next."""

_serial = count(1)


@dataclass
class Frame:
    """A running model: the macro that started it (its real name) and the bound model."""

    bound: Bound
    label: str
    serial: int = field(default_factory=lambda: next(_serial))


Stack = list[Frame]


@dataclass
class Part:
    """One node of a step: an agent's action, or a joint action of several agents."""

    task: str
    agents: list[str]
    args: list[str]
    joint: bool
    reads: frozenset
    writes: frozenset
    duration: float


@dataclass
class Step:
    """One primitive step of the policy, with the models that chose it (top first)."""

    action: str
    parts: list[Part]
    frames: list[tuple[int, str, dict, str]]
    """(serial, label, parameter instance, model name) of each running model, top first."""
    cost: float
    duration: float
    probability: float
    """Of the outcome followed (the most likely)."""
    before: dict
    after: dict
    waiting: list[str]
    """Agents of the step's model who wait during it."""


class MamdpPlanner:
    """The multi-agent MDP planner over a model file (see the module docstring)."""

    def __init__(self, library: Library, top: str, *, hierarchy: Hierarchy | None = None):
        self.library = library
        self.top = library.model(top)
        self.hierarchy = hierarchy or Hierarchy(library)
        self._tops: dict[tuple[str, ...], Bound] = {}
        self._starts: dict[tuple[str, ...], np.ndarray] = {}
        self.resolves = 0
        """How many times a top model was explored (again): a state it did not have."""

    # -- the top model ------------------------------------------------------------------------------
    def top_slots(self, agents: list[str]) -> list[Slot]:
        agent_param = N.subject(self.top.name)
        if len(agents) == 1:
            return [Slot(self.top, {agent_param: agents[0]}, 0)]
        return [Slot(self.top, {agent_param: a}, i + 1) for i, a in enumerate(agents)]

    def prepare(self, agents: list[str]) -> None:
        """Build the hierarchy below the top model for ``agents`` (:meth:`Hierarchy.prepare`), so that
        :meth:`solve` from a state only explores and solves the top model."""
        self.hierarchy.prepare(self.top_slots(list(agents)))

    def solve(self, state: RealState, agents: list[str]) -> Bound:
        """The top model for ``agents``, explored from ``state`` (again if ``state`` is new to it).

        The top model is explored from the states it was asked about (not from all of ``S0``):
        a new one extends it; what its macros learnt is kept, so that costs little.
        """
        agents = list(agents)
        if not agents:
            raise ModelError("no agent to plan for")
        unknown = [a for a in agents if a not in self.library.agents]
        if unknown:
            raise ModelError(f"agents {unknown} are not agents of {self.library.source} ({self.library.agents})")
        key = tuple(agents)
        slots = self.top_slots(agents)
        space = self.hierarchy.space(slots)
        row = space.convert_par(state)
        bound = self._tops.get(key)
        if bound is not None and bound.model.index(row)[0] >= 0:
            return bound
        starts = self._starts.get(key, np.zeros((0, len(row)), dtype=np.int64))
        starts = np.concatenate([starts, row[None, :]])
        self._starts[key] = starts
        bound = self.hierarchy.bind(slots, start=starts)
        self._tops[key] = bound
        self.resolves += 1
        return bound

    # -- decisions ------------------------------------------------------------------------------------
    def _runnable(self, bound: Bound, a_idx: int, state: RealState) -> Bound | None | bool:
        """The sub-model of a macro if it can run from ``state`` (True for a primitive, False if not)."""
        action = bound.model.actions[a_idx]
        if not action.is_macro:
            return True
        sub = self.hierarchy.sub_model(bound.model, a_idx, bound.space)
        if sub is None:
            return False
        i = sub.state_index(state)
        if i < 0 or sub.model.goal[i] or not np.isfinite(sub.model.value[i]):
            return False
        return sub

    def _choose(self, bound: Bound, state: RealState) -> tuple[int, Bound | bool]:
        i = bound.state_index(state)
        if i < 0:
            raise ModelError(f"{bound.parametrized_name}: the state is not one the model can reach")
        a = bound.model.policy_action(i)
        if a >= 0:
            r = self._runnable(bound, a, state)
            if r is not False:
                return a, r
        for a2, q in sorted(bound.model.q_values(i).items(), key=lambda kv: (kv[1], kv[0])):
            if not np.isfinite(q) or a2 == a:
                continue
            r = self._runnable(bound, a2, state)
            if r is not False:
                return a2, r
        raise ModelError(f"{bound.parametrized_name}: no action can run in this state (a dead end)")

    def at_goal(self, bound: Bound, state: RealState) -> bool:
        row = bound.space.convert_par(state)
        return bool(bound.model.goal_of(row[None, :])[0])

    def choose(self, state: RealState, agents: list[str], stack: Stack | None = None
               ) -> tuple[tuple[Bound, CAction, str] | None, Stack]:
        """The model, primitive action and its real name to take in ``state``, and the new stack.

        ``None`` when the top model is in a goal state. Pass the returned stack to the next call
        (an empty or None stack starts from the top model).
        """
        stack = list(stack or [])
        while stack and self.at_goal(stack[-1].bound, state):
            stack.pop()
        if not stack:
            top = self.solve(state, agents)
            if self.at_goal(top, state):
                return None, []
            stack = [Frame(top, top.parametrized_name)]
        while True:
            frame = stack[-1]
            try:
                a, sub = self._choose(frame.bound, state)
            except ModelError:
                if len(stack) == 1:
                    raise
                stack.pop()
                continue
            action = frame.bound.model.actions[a]
            real = N.convert_real(action.name, frame.bound.space.parameters)
            if isinstance(sub, Bound):
                stack.append(Frame(sub, real))
                continue
            return (frame.bound, action, real), stack

    def decide(self, state: RealState, agents: list[str], stack: Stack | None = None) -> tuple[Step | None, Stack]:
        """:meth:`choose`, with the chosen step described (parts, most likely outcome)."""
        choice, stack = self.choose(state, agents, stack)
        if choice is None:
            return None, stack
        bound, action, real = choice
        return self._step(bound, action, real, state, stack), stack

    def next_action(self, state: RealState, agents: list[str], stack: Stack | None = None) -> str | None:
        """The real name of the primitive joint action to take now (``None`` at the goal)."""
        choice, _ = self.choose(state, agents, stack)
        return None if choice is None else choice[2]

    def horizon(self, state: RealState, agents: list[str], h: int = DEFAULT_HORIZON,
                stack: Stack | None = None, stacks: list | None = None) -> list[Step]:
        """``h`` steps of the policy from ``state``, following the most likely outcome of each (9.7).

        ``stacks``: if given, receives the running models' stack *before* each step (one per step), so
        that a caller who executes the steps can ask again with the stack of the step it is at."""
        steps: list[Step] = []
        cur = dict(state)
        stack = [Frame(f.bound, f.label, f.serial) for f in (stack or [])]
        for _ in range(h):
            if stacks is not None:
                stacks.append([Frame(f.bound, f.label, f.serial) for f in stack])
            step, stack = self.decide(cur, agents, stack)
            if step is None:
                break
            steps.append(step)
            cur = dict(step.after)
        return steps

    # -- steps ------------------------------------------------------------------------------------------
    def _step(self, bound: Bound, action: CAction, real: str, state: RealState, stack: Stack) -> Step:
        space = bound.space
        row = space.convert_par(state)
        app, src, dst, prob = outcomes(space, action, row[None, :])
        if not len(app):
            raise ModelError(f"{bound.parametrized_name}: {real} cannot run in this state")
        k = int(np.argmax(prob))
        after = dict(state)
        for v, old, new in zip(space.variables, row, dst[k]):
            if old == new:
                continue
            img = v.images[int(new)]
            cur = after.get(v.real)
            after[v.real] = cur if cur in img else sorted(img)[0]
        frames = [(f.serial, f.label, dict(f.bound.space.parameters), f.bound.model.name) for f in stack]
        parts, waiting = self._parts(bound, action, real)
        return Step(action=real, parts=parts, frames=frames, cost=action.cost, duration=action.duration,
                    probability=float(prob[k]), before=dict(state), after=after, waiting=waiting)

    def _parts(self, bound: Bound, action: CAction, real: str) -> tuple[list[Part], list[str]]:
        space = bound.space
        segs = N.split_agents(real)
        reads_of, writes_of = _footprint(bound, action)
        atomic = bool(action.components and action.components[0].decl is not None and action.components[0].decl.cases
                      and len(action.components[0].decl.parts) > 1) or (action.kind is Kind.PRIMITIVE and action.joint)
        if atomic:
            agents = [N.subject(s) for s in segs if N.verb(s) != N.WAIT]
            head = segs[0]
            ps = N.parts(head)
            reads = frozenset().union(*reads_of.values()) if reads_of else frozenset()
            writes = frozenset().union(*writes_of.values()) if writes_of else frozenset()
            return [Part(ps[1], agents, ps[2:], True, reads, writes, action.duration)], []
        parts, waiting = [], []
        durations = _part_durations(action)
        for j, seg in enumerate(segs):
            ps = N.parts(seg)
            if ps[1] == N.WAIT:
                waiting.append(ps[0])
                continue
            parts.append(Part(ps[1], [ps[0]], ps[2:], False, reads_of.get(j, frozenset()),
                              writes_of.get(j, frozenset()), durations.get(j, action.duration)))
        return parts, waiting


def _part_durations(action: CAction) -> dict[int, float]:
    out = {}
    if len(action.components) > 1:
        for j, c in enumerate(action.components):
            if c.decl is not None:
                out[j] = c.decl.duration
    elif action.components and action.components[0].decl is not None:
        for j, p in enumerate(action.components[0].decl.parts):
            out[j] = p.primitive.duration
    return out


def _footprint(bound: Bound, action: CAction) -> tuple[dict[int, frozenset], dict[int, frozenset]]:
    """Real variables each agent's share reads (preconditions) and writes (effects), by segment."""
    space = bound.space
    reads: dict[int, set] = {}
    writes: dict[int, set] = {}
    if len(action.components) > 1:
        for j, c in enumerate(action.components):
            if c.decl is None:
                continue
            slot = space.slots[c.slot]
            cases = list(c.decl.cases) + [x for p in c.decl.parts for x in (p.cases or ())]
            for case in cases:
                for var in case.pre.variables():
                    reads.setdefault(j, set()).add(space.variables[space.var_index[slot.var(var)]].real)
                for _, assign in case.outcomes:
                    for var, _v in assign:
                        writes.setdefault(j, set()).add(space.variables[space.var_index[slot.var(var)]].real)
    elif action.components and action.components[0].decl is not None:
        decl = action.components[0].decl
        for j, part in enumerate(decl.parts):
            for case in list(part.cases or ()) + (list(decl.cases) if j == 0 else []):
                for var in case.pre.variables():
                    reads.setdefault(j, set()).add(space.variables[space.var_index[var]].real)
                for _, assign in case.outcomes:
                    for var, _v in assign:
                        writes.setdefault(j, set()).add(space.variables[space.var_index[var]].real)
    elif action.joint is not None:
        roles = action.joint_roles
        for j, who in enumerate((roles["giver_real"], roles["receiver_real"])):
            reads.setdefault(j, set()).update({(who, "isAt"), (roles["object_real"], action.joint.attribute)})
            writes.setdefault(j, set()).add((roles["object_real"], action.joint.attribute))
    return ({k: frozenset(v) for k, v in reads.items()}, {k: frozenset(v) for k, v in writes.items()})
