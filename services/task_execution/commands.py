"""Ground an action's declared robot commands and failure facts (7.3), and check its preconditions.

Every domain action the robot may perform declares its robot commands in the domain file
(:class:`schemas.domain.CommandSpec`): the executor never hard-codes a domain. This module binds
an action's variables from a task request, grounds the command targets and the facts a failure
teaches, and names the first precondition that does not hold in the robot's belief model.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from dataclasses import dataclass, field

from reasoning import logic
from schemas.domain import Action, CommandSpec, Neq, Not
from schemas.facts import Value
from schemas.tasks import FailureFact, TaskRequest

VAR_IN_PREDICATE = re.compile(r"\$(\w+)")


class TaskError(ValueError):
    """A task request that cannot be executed; the text names the problem."""


@dataclass
class GroundCommand:
    """One command of a task, its target an entity id (or None), its failure facts ground."""

    kind: str
    target: str | None
    failure_facts: list[FailureFact] = field(default_factory=list)


def binding_of(req: TaskRequest, action: Action, robot: str) -> dict[str, str]:
    """``$name -> id`` from the request's parameters; ``$agent`` defaults to the robot.

    Raises :class:`TaskError` for an unknown parameter or a missing one."""
    unknown = sorted(set(req.parameters) - set(action.parameters))
    if unknown:
        raise TaskError(f"task '{req.name}' has no parameter {', '.join(unknown)} "
                        f"(parameters: {', '.join(action.parameters)})")
    b = {f"${k}": v for k, v in req.parameters.items()}
    if "agent" in action.parameters:
        b.setdefault("$agent", robot)
    missing = [k for k in action.parameters if f"${k}" not in b]
    if missing:
        raise TaskError(f"task '{req.name}' needs parameter(s) {', '.join(missing)}")
    return b


def _ground_term(term, binding: Mapping[str, str]):
    if isinstance(term, str) and term.startswith("$"):
        if term not in binding:
            raise TaskError(f"variable {term} is not a parameter of the task")
        return binding[term]
    if isinstance(term, str) and "$" in term:
        def sub(m: re.Match) -> str:
            var = f"${m.group(1)}"
            if var not in binding:
                raise TaskError(f"variable {var} (in '{term}') is not a parameter of the task")
            return binding[var]
        return VAR_IN_PREDICATE.sub(sub, term)
    return term


def ground_commands(specs: list[CommandSpec], binding: Mapping[str, str]) -> list[GroundCommand]:
    out = []
    for spec in specs:
        target = _ground_term(spec.target, binding) if spec.target is not None else None
        moved = [str(_ground_term(v, binding)) for v in spec.until_moved]
        facts = []
        for pat in spec.on_failure:
            s, p, v = (_ground_term(t, binding) for t in pat)
            facts.append(FailureFact(subject=str(s), predicate=str(p), value=v, until_moved=moved))
        out.append(GroundCommand(spec.kind, target, facts))
    return out


def _term(t, binding) -> object:
    if isinstance(t, str) and (pv := logic.predicate_var(t)) is not None:
        return f"{pv[0]}:{binding.get(pv[1], pv[1])}"
    return binding.get(t, t) if isinstance(t, str) else t


def _show(pattern, binding) -> str:
    return "[" + ", ".join(str(_term(t, binding)) for t in pattern) + "]"


def unmet_precondition(action: Action, binding: Mapping[str, str], state: Mapping[tuple[str, str], Value],
                       unobserved: frozenset[str] | set[str] = frozenset()) -> str | None:
    """The first precondition of ``action`` that does not hold in ``state`` under ``binding``
    (with what the model holds instead), or None when they all hold.

    A perception predicate (pairwise, ``[$object, isReachableBy:$agent, true]``) about an entity in
    ``unobserved`` (the robot does not perceive it now) is unknown rather than false: it does not
    fail the check, and the motion will tell (7.2.1: the robot acts on a model that may be faulty)."""
    return check_preconditions(action, binding, state, unobserved)[0]


def free_command_vars(action: Action, binding: Mapping[str, str]) -> list[str]:
    """Variables the action's commands name that the request does not bind (``$surface`` of the
    brackets domain's ``fix``: the surface the agent stands at, bound by the preconditions)."""
    out: list[str] = []
    for spec in action.commands:
        terms = [spec.target, *spec.until_moved, *(t for pat in spec.on_failure for t in pat)]
        for t in terms:
            for m in VAR_IN_PREDICATE.finditer(t) if isinstance(t, str) else ():
                var = f"${m.group(1)}"
                if var not in binding and var not in out:
                    out.append(var)
    return out


def check_preconditions(action: Action, binding: Mapping[str, str], state: Mapping[tuple[str, str], Value],
                        unobserved: frozenset[str] | set[str] = frozenset()) -> tuple[str | None, dict]:
    """:func:`unmet_precondition`, and the binding the preconditions extend ``binding`` to when they
    hold (their other variables, e.g. ``$surface`` in ``[$agent, isAt, $surface]``, bound on the
    robot's model: the first match, in the order of the preconditions)."""
    b: dict = dict(binding)
    for cond in action.preconditions:
        if isinstance(cond, Neq):
            x, y = (b.get(t, t) for t in cond.neq)
            if x == y:
                return f"precondition {cond.neq[0]} != {cond.neq[1]} does not hold (both are {x})", b
            continue
        if isinstance(cond, Not):
            if any(True for _ in logic.match_pattern(cond.not_, state, b)):
                return f"precondition not {_show(cond.not_, b)} does not hold in the robot's model", b
            continue
        found = next(iter(logic.match_pattern(cond, state, b)), None)
        if found is None and logic.is_pairwise(cond[1]) and _term(cond[0], b) in unobserved \
                and (_term(cond[0], b), _term(cond[1], b)) not in state:
            continue
        if found is None:
            s, p = _term(cond[0], b), _term(cond[1], b)
            have = state.get((s, p)) if not logic.is_var(s) else None
            why = f"the robot believes {s} {p} {have}" if have is not None else \
                f"the robot's model has no ({s}, {p})"
            return f"precondition {_show(cond, b)} does not hold: {why}", b
        b = found
    return None, b
