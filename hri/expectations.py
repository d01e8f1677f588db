"""Evaluate the ``expect:`` block of a scenario against the messages of a run (architecture 5).

An expectation names what must hold and when:

* ``at: end`` / ``at: start`` / ``at: SECONDS`` / ``at: LABEL`` — the state at that moment: for
  state-like kinds (belief, fact, divergence, visible, intention, robot, plan, goal, task,
  knowledge, guide) the latest message stamped at or before that time; for event-like kinds
  (action_detected, utterance_contains, warning) any message up to that time.
* ``within: SECONDS`` (optionally ``after: LABEL``) — some message in the window satisfies it.

Every kind may carry ``not: true`` to require the opposite. A kind whose messages were never
published during the run is *not evaluable yet* (the layer that produces them is missing or
silent); it counts as failed and says which key and service it waited for.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from enum import Enum
from typing import Any

from schemas.scenario import Expectation

from . import dataflow


class Outcome(Enum):
    """Result of one expectation."""

    PASSED = "passed"
    """It held."""
    FAILED = "failed"
    """It was evaluable and did not hold."""
    NOT_EVALUABLE = "not_evaluable"
    """The messages it needs were never published; counts as failed."""


@dataclass
class Record:
    """One message the runner received: key template, placeholder values, stamp and model."""

    template: str
    params: dict[str, str]
    stamp: float
    message: Any
    seq: int = 0


@dataclass
class Result:
    index: int
    text: str
    outcome: Outcome
    detail: str = ""
    name: str | None = None

    @property
    def ok(self) -> bool:
        return self.outcome is Outcome.PASSED

    def line(self) -> str:
        tag = {Outcome.PASSED: "PASS", Outcome.FAILED: "FAIL", Outcome.NOT_EVALUABLE: "N/A "}[self.outcome]
        return f"{tag} [{self.index}] {self.text}" + (f" — {self.detail}" if self.detail else "")

    def as_dict(self) -> dict:
        return {"index": self.index, "name": self.name, "expectation": self.text, "outcome": self.outcome.value,
                "passed": self.ok, "detail": self.detail}


@dataclass
class Run:
    """What an evaluation looks at: every record in arrival order, labels, and the end time."""

    records: list[Record]
    labels: dict[str, float] = field(default_factory=dict)
    end: float = 0.0

    def of(self, template: str, **params: str) -> list[Record]:
        return [r for r in self.records if r.template == template and all(r.params.get(k) == v for k, v in params.items())]


def publishers(template: str) -> str:
    names = [s.name for s in dataflow.SERVICES if template in s.publishes]
    return " or ".join(names) or "no service"


def same(a, b) -> bool:
    """Fact values compare as numbers when both are numbers, case-insensitively as strings."""
    if isinstance(a, bool) or isinstance(b, bool):
        if isinstance(a, str) or isinstance(b, str):
            return str(a).lower() == str(b).lower()
        return a is b or a == b and type(a) is type(b)
    if isinstance(a, (int, float)) and isinstance(b, (int, float)):
        return abs(float(a) - float(b)) < 1e-9
    return str(a).lower() == str(b).lower()


def describe(exp: Expectation) -> str:
    when = f"at {exp.at}" if exp.at is not None else f"within {exp.within}s" + (f" after {exp.after}" if exp.after else "")
    body = getattr(exp, exp.kind)
    if isinstance(body, dict):
        inner = ", ".join(f"{k}: {v}" for k, v in body.items())
        what = f"{exp.kind} {{{inner}}}"
    else:
        what = f"{exp.kind} {body!r}"
    return (f"{exp.name}: " if exp.name else "") + f"{when}: {what}"


class Window:
    """The moment (``at``) or the interval (``within``) an expectation is checked in."""

    def __init__(self, exp: Expectation, run: Run) -> None:
        self.point: float | None = None
        self.lo = 0.0
        self.hi = run.end
        self.error = ""
        if exp.at is not None:
            at = exp.at
            if at == "end":
                self.point = run.end
            elif at == "start":
                self.point = 0.0
            elif isinstance(at, (int, float)):
                self.point = float(at)
            elif at in run.labels:
                self.point = run.labels[at]
            else:
                try:
                    self.point = float(at)
                except ValueError:
                    self.error = f"label '{at}' never happened in this run"
            if self.point is not None:
                self.lo, self.hi = 0.0, self.point
        else:
            start = 0.0
            if exp.after is not None:
                if exp.after not in run.labels:
                    self.error = f"label '{exp.after}' never happened in this run"
                start = run.labels.get(exp.after, 0.0)
            self.lo, self.hi = start, start + float(exp.within or 0.0)

    def state(self, recs: list[Record]) -> Iterable[Record]:
        """Records to test: the latest one at ``at``, or each one in the ``within`` window."""
        eps = 1e-6
        if self.point is not None:
            before = [r for r in recs if r.stamp <= self.point + eps]
            return before[-1:]
        return [r for r in recs if self.lo - eps <= r.stamp <= self.hi + eps]

    def events(self, recs: list[Record]) -> Iterable[Record]:
        eps = 1e-6
        return [r for r in recs if self.lo - eps <= r.stamp <= self.hi + eps]


Check = Callable[[Any, dict], tuple[bool, str]]


def _fact_in(facts, s, p, v) -> tuple[bool, str]:
    found = [f for f in facts if f.subject == s and f.predicate == p and getattr(f, "until", None) is None]
    if not found:
        return False, f"no fact ({s}, {p}, ...)"
    vals = [f.value for f in found]
    return any(same(x, v) for x in vals), f"({s}, {p}) is {', '.join(str(x) for x in vals)}"


def _triple(body: dict) -> tuple:
    fact = body.get("fact")
    if not isinstance(fact, list) or len(fact) not in (2, 3):
        raise ValueError("fact must be [subject, predicate, value]")
    return tuple(fact)


def check_belief(msg, body):
    s, p, v = _triple(body)
    return _fact_in(msg.facts, s, p, v)


def check_fact(msg, body):
    s, p, v = _triple(body)
    return _fact_in(msg.facts, s, p, v)


def check_divergence(msg, body):
    fact = _triple(body)
    s, p = fact[0], fact[1]
    items = [d for d in msg.items if d.subject == s and d.predicate == p]
    if not items:
        return False, f"no divergence on ({s}, {p})"
    if len(fact) == 3:
        ok = any(same(d.agent_value, fact[2]) for d in items)
        return ok, f"agent value {items[0].agent_value}, robot value {items[0].reference_value}"
    return True, f"agent value {items[0].agent_value}, robot value {items[0].reference_value}"


def check_visible(msg, body):
    by, ent = body.get("by"), body.get("entity")
    seen = msg.perceived.get(by, [])
    return ent in seen, f"{by} perceives {len(seen)} entities" + ("" if ent in seen else f", not {ent}")


def check_intention(msg, body):
    post = msg.intentions
    if "most_likely" in body:
        want = body["most_likely"]
        best = msg.most_likely_intention or (max(post, key=post.get) if post else None)
        return best == want, f"most likely {best} ({post.get(best, 0):.2f})" if best else "no intentions"
    ok, notes = True, []
    for name, p in (body.get("min") or {}).items():
        got = post.get(name)
        notes.append(f"P({name})={'none' if got is None else f'{got:.2f}'}")
        ok = ok and got is not None and got >= float(p) - 1e-9
    for name, p in (body.get("max") or {}).items():
        got = post.get(name)
        notes.append(f"P({name})={'none' if got is None else f'{got:.2f}'}")
        ok = ok and got is not None and got <= float(p) + 1e-9
    if "action" in body:
        ok = ok and msg.most_likely_action == body["action"]
        notes.append(f"action {msg.most_likely_action}")
    return ok, ", ".join(notes)


def _match_fields(msg, body: dict, fields: tuple[str, ...]) -> tuple[bool, str]:
    for f in fields:
        if f in body and body[f] is not None and not same(getattr(msg, f, None), body[f]):
            return False, f"{f} {getattr(msg, f, None)}"
    return True, ""


def check_action(msg, body):
    ok, why = _match_fields(msg, body, ("agent", "action", "target"))
    return ok, why or f"{msg.agent} {msg.action} {msg.target}"


def check_utterance(msg, text):
    return str(text).lower() in msg.text.lower(), f"said {msg.text!r}"


def check_warning(msg, body):
    ok, why = _match_fields(msg, body, ("human", "intention", "action", "target", "found_by"))
    return ok, why or f"warning {msg.text!r}"


def check_goal(msg, body):
    ok, why = _match_fields(msg, body, ("name", "goal_id", "state"))
    return ok, why or f"goal {msg.name} {msg.state}"


def check_plan(msg, body):
    ok, why = _match_fields(msg, body, ("state", "modality", "goal_id"))
    if not ok:
        return ok, why
    tasks = [n.task for s in msg.streams for n in s.nodes]
    if "contains" in body and body["contains"] not in tasks:
        return False, f"plan tasks {tasks}"
    if "agents" in body:
        agents = {s.agent for s in msg.streams if s.nodes}
        if not set(body["agents"]) <= agents:
            return False, f"plan agents {sorted(agents)}"
    return True, f"plan {msg.state} with {len(tasks)} nodes"


def check_task(msg, body):
    ok, why = _match_fields(msg, body, ("name", "task_id", "state"))
    return ok, why or f"task {msg.name} {msg.state}"


def check_robot(msg, body):
    ok, why = _match_fields(msg, body, ("holding", "command_state", "command_kind", "command_id", "paused", "stopped",
                                        "head_target"))
    if not ok:
        return ok, why
    if "near" in body:
        x, y = body["near"][0], body["near"][1]
        tol = float(body.get("tolerance", 0.5))
        p = msg.base.position
        d = ((p.x - x) ** 2 + (p.y - y) ** 2) ** 0.5
        if d > tol:
            return False, f"base {d:.2f} m from {body['near']}"
    return True, f"robot holding {msg.holding}, command {msg.command_kind} {msg.command_state}"


def check_knowledge(msg, body):
    for e in msg.entries:
        if e.task == body.get("task") and ("level" not in body or same(e.level, body["level"])):
            return True, f"{e.task}: {e.level}"
    return False, "levels " + ", ".join(f"{e.task}={e.level}" for e in msg.entries)


def check_guide(msg, body):
    ok, why = _match_fields(msg, body, ("state", "destination", "follower", "goal_id"))
    return ok, why or f"guide {msg.state} to {msg.destination}"


KINDS: dict[str, tuple[str, str, Check, Callable[[dict], dict]]] = {
    # kind: (key template, 'state' | 'event', check, key params from the body)
    "belief": ("beliefs/{agent}", "state", check_belief, lambda b: {"agent": b.get("agent", "robot")}),
    "fact": ("world/facts", "state", check_fact, lambda b: {}),
    "divergence": ("beliefs/{agent}/divergences", "state", check_divergence, lambda b: {"agent": b.get("agent")}),
    "visible": ("world/facts", "state", check_visible, lambda b: {}),
    "intention": ("intentions/{human}", "state", check_intention, lambda b: {"human": b.get("human")}),
    "action_detected": ("actions/detected", "event", check_action, lambda b: {}),
    "utterance_contains": ("speech", "event", check_utterance, lambda b: {}),
    "warning": ("intentions/{human}/warnings", "event", check_warning, lambda b: {"human": b.get("human")}),
    "goal": ("goals/status", "state", check_goal, lambda b: {}),
    "plan": ("plans/current", "state", check_plan, lambda b: {}),
    "task": ("tasks/status/{task}", "state", check_task, lambda b: {}),
    "robot": ("robot/state", "state", check_robot, lambda b: {}),
    "knowledge": ("knowledge/{human}", "state", check_knowledge, lambda b: {"human": b.get("human")}),
    "guide": ("guide/status", "state", check_guide, lambda b: {}),
}


def evaluate(exp: Expectation, run: Run, index: int = 0) -> Result:
    text = describe(exp)
    kind = exp.kind
    body = getattr(exp, kind)
    negate = bool(body.get("not")) if isinstance(body, dict) else False
    template, style, check, params_of = KINDS[kind]
    if kind == "action_detected" and isinstance(body, dict) and body.get("ground_truth"):
        template = "actions/ground_truth"
    win = Window(exp, run)
    if win.error:
        return Result(index, text, Outcome.FAILED, win.error)
    params = {k: v for k, v in (params_of(body) if isinstance(body, dict) else {}).items() if v is not None}
    recs = run.of(template, **params)
    if kind in ("goal", "task") and isinstance(body, dict) and style == "state" and exp.within is None:
        # state of one goal / task: the latest status of that name
        name = body.get("name")
        recs = [r for r in recs if name is None or getattr(r.message, "name", None) == name]
    if not run.of(template):
        return Result(index, text, Outcome.NOT_EVALUABLE,
                      f"not evaluable yet: nothing was published on {template} (by {publishers(template)})")
    chosen = list(win.state(recs) if style == "state" else win.events(recs))
    if not chosen:
        where = f"at or before t={win.point:.2f}s" if win.point is not None else f"in [{win.lo:.2f}, {win.hi:.2f}]s"
        ok, detail = False, f"no {template} message {where}" + (f" for {params}" if params else "")
        if negate:
            return Result(index, text, Outcome.PASSED, detail)
        return Result(index, text, Outcome.FAILED, detail)
    detail = ""
    any_ok = False
    for r in chosen:
        try:
            ok, detail = check(r.message, body)
        except (ValueError, TypeError, KeyError) as exc:
            return Result(index, text, Outcome.FAILED, f"bad expectation: {exc}")
        if ok:
            any_ok = True
            detail = f"t={r.stamp:.2f}s: {detail}"
            break
    if negate:
        any_ok = not any_ok
    last = chosen[-1]
    if not any_ok and not detail.startswith("t="):
        detail = f"t={last.stamp:.2f}s: {detail}"
    return Result(index, text, Outcome.PASSED if any_ok else Outcome.FAILED, detail)


def evaluate_all(expectations: list[Expectation], run: Run) -> list[Result]:
    results = []
    for i, e in enumerate(expectations):
        r = evaluate(e, run, i)
        r.name = e.name
        results.append(r)
    return results
