"""Plan intentions and a human's engagement in a shared plan (thesis 9.7.1).

"While performing a shared plan, we create ... a new intention for each MAMDP model in the domain.
We associate to these intentions the linked MAMDP and the context node *have a shared plan*, which
is treated as evidence with a true value. We call these intentions *plan intentions*." (9.7.1)

* :func:`plan_intentions` — one plan intention per MAMDP model instance (parametrised name) that is
  running for the plan: the top model and each macro on the policy's stack.
* :func:`human_action_distribution` — ``P(a_h | I)`` of a plan intention: formula 4.1,
  ``P(a | I) = Q(s, a) / sum_b Q(s, b)``, over the model's joint actions, projected onto the
  human's share of each joint action and marginalised over the other agents' shares. The MAMDP's
  ``Q`` is a *cost* (lower is better) where formula 4.1 reads a value (higher is better, 4.2.2);
  *deviation*: the value 4.1 divides is ``V(s) / Q(s, a)`` (1 for an optimal action, toward 0 for
  costly ones; 0 for a dead end), so that the best actions are the most likely as in 4.1.
* :func:`human_primitive_distribution` — the same weights with each macro action expanded into its
  sub-model's (recursively), so that the plan intention scores the human's *primitive* actions, the
  action nodes of the Intention Graph (4.2): a macro's weight is shared among the human's actions
  in its sub-model as that sub-model's own formula 4.1 shares it.
* :func:`expected_length` — a plan intention's expected length: ``expectedCost`` of its model from
  the current state (the costs are seconds, 9.4.6); a domain intention's is declared
  (``Intention.expected_length``).
* :func:`human_goal_reached` — whether the human's own goal in a model holds (his task *completed*).
* :func:`grouped_intention` — his most likely intention, the plan intentions taken together (4.2.4 twice).
* :func:`judge` — what the monitor reports for one human (the five cases of 9.7.1).

Pure: no bus, no ``hri`` import.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from schemas.enums import Engagement

from . import names as N
from .errors import ModelError
from .hierarchy import Bound
from .policy import RealState, Stack

HAVE_A_SHARED_PLAN = "have_a_shared_plan"
"""The context of every plan intention, observed true while a shared plan runs (9.7.1)."""


def plan_intentions(stack: Stack) -> list[str]:
    """The plan intentions of a running policy: the parametrised name of each model on its stack, top first."""
    return [f.bound.parametrized_name for f in stack]


def human_action_distribution(bound: Bound, state: RealState, human: str) -> dict[str, float] | None:
    """``P(a_h | I)`` for the plan intention ``bound`` in ``state`` (formula 4.1, see the module docstring).

    Keys are the human's shares of the model's actions as real names (``greg.clean.surface1``,
    ``greg.assemble.bracket1.surface1`` for a macro share, ``greg.wait``). ``None`` when the model
    does not have the state, is at its goal, or ``human`` is not one of its agents.
    """
    i = bound.state_index(state)
    if i < 0 or bound.model.goal[i]:
        return None
    v = float(bound.model.value[i])
    if not np.isfinite(v):
        return None
    weights: dict[str, float] = {}
    for a, q in bound.model.q_values(i).items():
        real = N.convert_real(bound.model.actions[a].name, bound.space.parameters)
        share = next((seg for seg in N.split_agents(real) if N.subject(seg) == human), None)
        if share is None:
            continue
        w = 0.0 if not np.isfinite(q) else (1.0 if q <= 0 else v / q)
        weights[share] = weights.get(share, 0.0) + w
    total = sum(weights.values())
    if not weights or total <= 0:
        return None
    return {k: w / total for k, w in sorted(weights.items())}


def _weights(bound: Bound, state: RealState) -> tuple[int, dict[int, float]] | None:
    """``V(s) / Q(s, a)`` for every applicable action of ``bound`` (the module docstring), or None."""
    try:
        i = bound.state_index(state)
    except ModelError:
        return None
    if i < 0 or bound.model.goal[i]:
        return None
    v = float(bound.model.value[i])
    if not np.isfinite(v):
        return None
    out = {}
    for a, q in bound.model.q_values(i).items():
        w = 0.0 if not np.isfinite(q) else (1.0 if q <= 0 else v / q)
        if w > 0:
            out[a] = w
    return i, out


def human_primitive_distribution(hierarchy, bound: Bound, state: RealState, human: str,
                                 memo: dict | None = None) -> dict[str, float] | None:
    """``P(a_h | I)`` over the human's *primitive* actions for the plan intention ``bound`` in ``state``.

    Formula 4.1 as in :func:`human_action_distribution` (weights ``V(s) / Q(s, a)``, the human's
    share, summed over the other agents' shares); a macro action's weight is shared among the
    human's primitive actions as its sub-model's own distribution in ``state`` shares it (recursively,
    A.2: the sub-model runs until its goal). A macro whose sub-model cannot run from ``state``
    (outside its states, at its goal, a dead end) gives nothing, as the policy would not start it.

    Keys are real names of one agent's primitive share (``greg.clean.surface1``, ``greg.wait``,
    ``greg.receive.glue.robot``). ``None`` when the model does not have the state, is at its goal,
    or ``human`` is not one of its agents. ``memo`` (one per state) keeps each sub-model's answer.
    """
    if human not in bound.space.parameters.values():
        return None
    memo = {} if memo is None else memo
    key = bound.parametrized_name
    if key in memo:
        return memo[key]
    memo[key] = None  # (a macro cycle gives nothing)
    got = _weights(bound, state)
    if got is None:
        return None
    _, weights = got
    out: dict[str, float] = {}
    for a, w in weights.items():
        action = bound.model.actions[a]
        real = N.convert_real(action.name, bound.space.parameters)
        if action.is_macro:
            sub = hierarchy.sub_model(bound.model, a, bound.space)
            d = None if sub is None else human_primitive_distribution(hierarchy, sub, state, human, memo)
            if d is None:
                continue
            for k, p in d.items():
                out[k] = out.get(k, 0.0) + w * p
            continue
        share = next((seg for seg in N.split_agents(real) if N.subject(seg) == human), None)
        if share is None:
            share = f"{human}.{N.WAIT}"  # an action of the others only: he is not acting in it
        out[share] = out.get(share, 0.0) + w
    total = sum(out.values())
    result = None if total <= 0 else {k: x / total for k, x in sorted(out.items())}
    memo[key] = result
    return result


def expected_length(bound: Bound, state: RealState) -> float:
    """A plan intention's expected length: ``expectedCost`` of its model from ``state`` (inf if unknown)."""
    i = bound.state_index(state)
    return float(bound.model.value[i]) if i >= 0 else float("inf")


def human_goal_reached(bound: Bound, state: RealState, human: str) -> bool | None:
    """Whether ``human``'s own goal in the model ``bound`` holds in ``state``: his slot's goal (9.4.5).

    A joint model's ``G`` is *any* agent's goal (OR, 9.4.5), so the robot's part done puts the joint
    GetObject-GetObject at a goal state while Greg has not taken his bracket yet. The monitor of *his*
    task asks for his own goal. An idle slot (his wait through a macro) never reaches its goal. None:
    the model does not have the state, or he is not one of its agents.
    """
    slots = [N.subject(seg) for seg in N.split_agents(bound.parametrized_name)]
    if human not in slots:
        return None
    try:
        i = bound.state_index(state)
    except ModelError:
        return None
    if i < 0:
        return None
    model = bound.model
    if not model._slot_goal:
        model.compile_tests()
    k = slots.index(human)
    row = model.states[i:i + 1]
    return bool(model._slot_goal[k](model.single(k, row))[0])


TASK = "(his task)"
"""The key of his task's plan intentions taken together (:func:`grouped_intention`)."""


def _stands_out(groups: Mapping[str, float], delta1: float, delta2: float) -> tuple[str | None, bool]:
    """4.2.4's rule: the most likely key and whether ``P > delta1`` and ``P > P(b) + delta2`` for every other."""
    if not groups or max(groups.values()) <= 0:
        return None, False
    best = max(sorted(groups), key=lambda k: groups[k])
    p = groups[best]
    return best, p > delta1 and all(p > q + delta2 for k, q in groups.items() if k != best)


def grouped_intention(intentions: Mapping[str, float], mine: set[str], plan_intentions: set[str],
                      delta1: float, delta2: float) -> tuple[str | None, bool]:
    """His most likely intention, the plan intentions taken together, and whether it stands out.

    The plan intentions are one engagement, his part of the shared plan, at the levels of the MAMDP
    hierarchy, and the Intention Graph's intentions are exclusive (one intention, 4.2): the
    probability that his intention is one of a set of them is the sum of their posteriors. So 4.2.4's
    rule (``P > delta1`` and ``P > P(b) + delta2`` for every other) is applied twice, as the monitor
    asks (9.7.1: is he on the plan; then, on which task of it):

    1. the plan intentions together against each domain intention: a domain intention that stands out
       is returned (an interruption or an abandonment);
    2. if the plan stands out, ``mine`` (his task, the models enclosing it, those inside it, those over
       his later nodes) together against the other plan intentions together: :data:`TASK`, or the
       most likely other plan intention (another task of the shared goal).

    ``(None, False)`` when nothing has any weight; ``(key, False)`` when nothing stands out.
    """
    plan = sum(p for k, p in intentions.items() if k in mine or k in plan_intentions)
    top = {"(the plan)": plan, **{k: p for k, p in intentions.items() if k not in mine and k not in plan_intentions}}
    best, ok = _stands_out(top, delta1, delta2)
    if best != "(the plan)":
        return best, ok
    if not ok:
        return TASK, False
    others = {k: p for k, p in intentions.items() if k in plan_intentions and k not in mine}
    inner, ok = _stands_out({TASK: plan - sum(others.values()), "(another task)": sum(others.values())}, delta1, delta2)
    if inner == TASK or not others:
        return TASK, ok
    return max(sorted(others), key=lambda k: others[k]), ok


@dataclass(frozen=True)
class Verdict:
    """What the monitor reports for one human (9.7.1)."""

    engagement: Engagement
    error: bool
    """The monitor returns an error: the plan manager replans."""
    why: str


def judge(most_likely: str | None, *, task: str, plan_intentions: Mapping[str, object] | set[str],
          lengths: Mapping[str, float | None], short: float, completed: bool,
          interrupted_for: float, allowed: float) -> Verdict:
    """The monitor's report for a human whose task is the plan intention ``task`` (9.7.1).

    ``most_likely``: his most likely intention (``None``: none stands out, read as still on the
    task); ``plan_intentions``: every plan intention of the shared goal; ``lengths``: expected
    lengths of the domain's intentions (s); ``short``: the short / long threshold;
    ``interrupted_for``: how long he has been on a short, non-plan intention; ``allowed``: the
    allowed interruption time.
    """
    if completed:
        return Verdict(Engagement.COMPLETED, False, f"{task} reached a goal state")
    if most_likely is None or most_likely == task:
        return Verdict(Engagement.WORKING, False, f"his most likely intention is {task}")
    if most_likely in plan_intentions:
        return Verdict(Engagement.OTHER_TASK, True, f"he is doing {most_likely}, another task of the shared goal")
    length = lengths.get(most_likely)
    if length is None:
        return Verdict(Engagement.ABANDONED, True,
                       f"his intention {most_likely} has no expected length: taken as long")
    if length > short:
        return Verdict(Engagement.ABANDONED, True,
                       f"his intention {most_likely} is long ({length:g} s > {short:g} s): he abandoned {task}")
    if interrupted_for > allowed:
        return Verdict(Engagement.ABANDONED, True,
                       f"interrupted by {most_likely} for {interrupted_for:g} s, more than the allowed {allowed:g} s")
    return Verdict(Engagement.INTERRUPTED, False,
                   f"momentarily interrupted by {most_likely} ({length:g} s <= {short:g} s)")
