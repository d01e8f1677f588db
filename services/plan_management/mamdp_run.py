"""Running a multi-agent MDP plan (thesis 9.7): the policy re-queried, and the humans' engagement.

"In general, a MAMDP proposes only the next action in the plan, which is not sufficient to manage
plans and ensure synchronism. To deal with this problem, we can compute an horizon of h actions
from the MAMDP" (9.7). ``planner/mamdp`` answers such a horizon as a ``SharedPlan``; the plan
manager executes it like an HTN plan (streams, causal links, execute / monitor, figure 6.4). What
differs is here, in :class:`MamdpRun`, which the plan manager consults when its planner is the
MAMDP (``plan_management.planner: mamdp``):

* **Re-querying the policy.** After every node that ends and every change of the robot's state
  (world facts overridden by its belief model, with the plan manager's overlay),
  once what succeeded is whole policy steps (:func:`at_step_boundary`), the policy is asked again
  from the current real state (a ``PlanRequest`` as for a
  plan: the answer is the policy's next ``h`` steps there). When the policy's *next actions* (the
  first remaining node of every agent's stream) differ from what the plan being executed asks
  next, the plan is re-issued on ``plans/current`` (a new revision, ``reason`` "policy: ...", the
  running robot task adopted when the new plan starts with it); otherwise nothing changes. A
  re-issue is not a replan after a failure: it does not count toward ``max_replans``.
* **Engagement (9.7.1).** ``intentions/{human}`` (intention recognition, a feedback
  subscription) says the human's most likely intention; for each monitored human node the monitor
  reports (:func:`reasoning.mamdp.engagement.judge`) *working on it*, *completed*, *momentarily
  interrupted* (tolerated up to ``allowed_interruption`` s), *abandoned* (an error: replan without
  him) or *doing another task of the shared goal* (an error: replan). The verdict is the node's
  ``PlanNode.engagement`` on ``plans/current``.

The plan intentions of a plan are its MAMDP model instances: the ``HtnNode`` of each macro of the
plan's tree (named by the macro's real name, e.g.
``greg.assemble.bracket1.surface1-robot.assemble.bracket2.surface2``) and the top model; a human's
*task* is the innermost one over his current node. Intention recognition scores them in his graph
(``services/intention_recognition/plan_intentions.py``) and reports, on ``intentions/{human}``, their
posteriors, expected lengths and which are *completed* (his goal in the model reached, 9.7.1). The
monitor reads his intention with :func:`reasoning.mamdp.engagement.grouped_intention`: the plan
intentions together against each domain intention, then his part (his task, the models enclosing
it, those inside it, those over his later nodes) against the others (the robot's alone). A new
intention is his once it has stood out for the domain's shortest action (``MamdpRun._settle``); a
detected action of his plan node makes it his task again. Without plan intentions on the estimate
(recognition has no models yet) the estimate's own selection is read, and *completed* is every node
under the task succeeded. A human's action outside his part that changes nothing the plan names is
no deviation of a MAMDP plan (:meth:`MamdpRun.leaves_plan_alone`), and while he is momentarily
interrupted his node's inactivity clock stops.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from reasoning.mamdp.engagement import TASK, Verdict, grouped_intention, judge
from schemas.enums import Engagement, TaskState
from schemas.intentions import IntentionEstimate
from schemas.plans import HtnNode, SharedPlan

from .execution import PlanExecution

if TYPE_CHECKING:
    from .manager import GoalRun, Outputs, PlanManager

MAMDP = "mamdp"


def next_actions(plan_or_execution: SharedPlan | PlanExecution) -> tuple:
    """Per agent, what his stream asks next: (task, agents, parameters) of its first remaining node."""
    out = []
    if isinstance(plan_or_execution, PlanExecution):
        ex = plan_or_execution
        for agent in ex.streams:
            rem = ex.remaining(agent)
            n = rem[0].node if rem else None
            out.append((agent, None if n is None else (n.task, tuple(n.agents), tuple(sorted(n.parameters.items())))))
    else:
        for s in plan_or_execution.streams:
            n = s.nodes[0] if s.nodes else None
            out.append((s.agent, None if n is None else (n.task, tuple(n.agents), tuple(sorted(n.parameters.items())))))
    return tuple(sorted(out, key=lambda x: x[0]))


def at_step_boundary(ex: PlanExecution) -> bool:
    """Whether what succeeded is exactly whole policy steps (``PlanNode.step``): the state is then one the
    policy planned for. Between the shares of one joint step (the robot has moved, Greg not yet) the
    policy is not asked: the MAMDP's steps are synchronous (9.4.4), and asked there it would undo the
    share already done (seen: the robot moving to surface1 and back to the table, again and again).
    Nor while a robot task runs: the world may show its effect before the executor reports it."""
    steps: dict[int, list[bool]] = {}
    for r in ex.nodes.values():
        if r.node.step is None:
            return True
        if r.task_id is not None and not r.done:
            return False  # a robot task is under way: its effects may show before its status
        steps.setdefault(r.node.step, []).append(r.state is TaskState.SUCCEEDED)
    seen_partial = False
    for k in sorted(steps):
        done = steps[k]
        if all(done):
            if seen_partial:
                return False
            continue
        if any(done):
            return False
        seen_partial = True
    return True


def intention_tree(plan: SharedPlan) -> tuple[dict[str, list[str]], list[str]]:
    """Per node id, the plan intentions over it (innermost first); and every plan intention of the plan."""
    over: dict[str, list[str]] = {}
    names: list[str] = []

    def walk(n: HtnNode, path: list[str]) -> None:
        if n.node_id is not None and not n.children:
            over[n.node_id] = list(reversed(path))
            return
        names.append(n.name)
        for c in n.children:
            walk(c, path + [n.name])

    if plan.htn is not None:
        walk(plan.htn, [])
    return over, names


@dataclass
class HumanWatch:
    """What the monitor keeps per human."""

    estimate: IntentionEstimate | None = None
    likely: str | None = None
    """His last intention that stood out (``engagement.TASK`` for his task's plan intentions)."""
    candidate: str | None = None
    """An intention standing out since ``candidate_since``, not yet for long enough (``MamdpRun._settle``)."""
    candidate_since: float = 0.0
    interrupted_since: float | None = None
    verdict: Verdict | None = None


@dataclass
class MamdpRun:
    """The plan manager's MAMDP part (see the module docstring); one per :class:`PlanManager`."""

    pm: "PlanManager"
    watches: dict[str, HumanWatch] = field(default_factory=dict)
    requeries: int = 0
    """Policy queries made while executing."""
    reissues: int = 0
    """Plans re-issued because the policy's next actions changed."""
    _mark: tuple | None = None
    _excluded: set[str] = field(default_factory=set)

    @property
    def active(self) -> bool:
        return self.pm.planner_name == MAMDP

    # -- inputs ----------------------------------------------------------------------------------
    def on_intentions(self, estimate: IntentionEstimate) -> None:
        self.watches.setdefault(estimate.human, HumanWatch()).estimate = estimate

    def on_plan_action(self, human: str) -> None:
        """A detected action of his that is his plan node (6.6.1): he is working on his task, whatever
        intention stood out before (he is back from his drink)."""
        w = self.watches.get(human)
        if w is not None and self.active:
            w.likely, w.candidate = TASK, None

    def excluded(self) -> set[str]:
        """Humans left out of the next plans: they abandoned the task (9.7.1)."""
        return set(self._excluded)

    def reset(self) -> None:
        """A new goal: everyone takes part again."""
        self._excluded.clear()
        self._mark = None
        for w in self.watches.values():
            w.interrupted_since, w.verdict, w.likely, w.candidate = None, None, None, None

    def goal_holds(self, request, state) -> bool:
        """The goal's facts (``GoalSpec.facts``, parameters substituted) hold in ``state``: a MAMDP goal is
        its top model's goal states, which the domain's goal lists as facts (the HTN's goal check asks
        for a method the MAMDP domain does not have)."""
        spec = self.pm.domain.goals.get(request.name)
        if spec is None or not spec.facts:
            return False
        binding = {f"${k}": v for k, v in request.parameters.items()}
        for s_, p, v in spec.facts:
            s_, v = binding.get(str(s_), s_), binding.get(str(v), v)
            if str(state.get((str(s_), str(p)))).lower() != str(v).lower():
                return False
        return True

    def between_places(self, agents) -> list[str]:
        """Agents the robot's state puts at no location (``isAt none``: walking from one to another).

        The models know the agents only at their locations (9.6: the table and the surfaces), and
        their steps are synchronous (9.4.4): a plan is asked for once every agent stands somewhere
        (a replan after a deviation while the robot walks waits for its arrival)."""
        state = self.pm.view.robot_state()
        return [a for a in agents if str(state.get((a, "isAt"))).lower() == "none"]

    # -- re-querying the policy -----------------------------------------------------------------------
    def _state_mark(self, ex: PlanExecution) -> tuple:
        facts = tuple(sorted((s, p, str(v)) for (s, p), v in self.pm.view.robot_state().items()))
        ended = tuple(sorted(r.id for r in ex.nodes.values() if r.done))
        return (ex.plan.plan_id, facts, ended)

    def requery(self, g: "GoalRun", out: "Outputs") -> bool:
        """Ask the policy again if the state or the plan's progress changed; re-issue the plan when its
        next actions differ (True then: ``g`` is back in the planning phase with the policy's answer)."""
        ex = g.execution
        if ex is None or not self.active:
            return False
        mark = self._state_mark(ex)
        if mark == self._mark:
            return False
        self._mark = mark
        if not at_step_boundary(ex):
            return False
        self.requeries += 1
        answer = self.pm.planner(self.pm._request(g))
        if not isinstance(answer, SharedPlan) or not any(st.nodes for st in answer.streams):
            return False  # a dead end or an error shows when the streams fail; nothing to re-issue
        if next_actions(answer) == next_actions(ex):
            return False
        self.reissues += 1
        g.reason = f"policy: the next actions changed ({describe(next_actions(ex))} -> {describe(next_actions(answer))})"
        g.requeried = answer
        return True

    # -- engagement (9.7.1) ---------------------------------------------------------------------------
    def settle_time(self) -> float:
        """Seconds a new intention must stand out before the monitor takes it as his (see :meth:`_settle`):
        the duration of the domain's shortest action (a ``take``, 1 s, in the brackets domain)."""
        durations = [a.duration for a in self.pm.domain.actions.values() if a.duration]
        return min(durations) if durations else 0.0

    def _settle(self, w: HumanWatch, standing_out: str | None, now: float) -> None:
        """*Choice* (the thesis gives no rule): the intention that stands out becomes his once it has stood
        out, without a break, for :meth:`settle_time`. A change of intention shows in a new action, and
        an action lasts at least the domain's shortest duration; a posterior that flips for less than
        that is the recognition hesitating between two actions (walking back from the counter toward the
        table is also, for a moment, toward the shelf), not a new intention. Seen before this rule in
        ``tests/intentions/test_engagement_bus.py``: the manual stood out for 0.35 s while Greg walked
        back from his drink, and he was replanned out of the task."""
        if standing_out is None or standing_out == w.likely:
            w.candidate = None
            return
        if w.candidate != standing_out:
            w.candidate, w.candidate_since = standing_out, now
        if now - w.candidate_since >= self.settle_time() - 1e-9:
            w.likely, w.candidate = standing_out, None

    @staticmethod
    def leaves_plan_alone(ex: PlanExecution, action) -> bool:
        """A human's action outside his part that changes nothing the plan's remaining nodes name (he walks
        to the counter, takes the bottle, reads the manual): not a deviation of a MAMDP plan. Whether he
        left his task is the engagement monitor's call (9.7.1: interrupted, abandoned), and a state the
        policy can represent is the policy's (re-queried). An action on what a remaining node names
        (Greg cleans the robot's surface) stays a deviation (6.6.1)."""
        touched = {str(p.subject) for p in action.postconditions if p.subject != action.agent}
        named = {str(v) for a in ex.streams for r in ex.remaining(a) for v in r.node.parameters.values()}
        return not touched & named

    def monitor(self, g: "GoalRun", now: float) -> tuple[str, str] | None:
        """Set each monitored human node's engagement; an error as (human, why), else None."""
        ex = g.execution
        if ex is None or not self.active:
            return None
        s = self.pm.settings
        rec = self.pm.domain.recognition
        declared = {name: i.expected_length for name, i in self.pm.domain.intentions.items()}
        over, names = intention_tree(ex.plan)
        error: tuple[str, str] | None = None
        for run in ex.monitored():
            human = run.node.agents[0]
            w = self.watches.setdefault(human, HumanWatch())
            tasks = over.get(run.id) or names[:1]
            task = tasks[0] if tasks else ex.plan.plan_id
            est = w.estimate
            lengths = dict(declared)
            if est is not None and task in est.intentions:  # intention recognition scores the plan intentions
                completed = task in est.completed
                lengths.update(est.expected_lengths)
            else:
                completed = all(ex.nodes[n].state is TaskState.SUCCEEDED for n, ts in over.items() if task in ts)
            inner = {t for ts in over.values() if task in ts for t in ts[:ts.index(task)]}
            # his part: a plan intention enclosing his task or inside it, or over a later node of his, is his
            # task too; another task of the shared goal is one over none of his nodes (the robot's alone)
            his = {t for nid, ts in over.items() if nid in ex.nodes and human in ex.nodes[nid].node.agents for t in ts}
            mine = set(tasks) | inner | his
            if est is not None and any(n in est.intentions for n in names):
                # a plan intention the estimate has and this plan's tree has not (recognition read a revision
                # before or after this one) is not taken for another task
                mine |= {k for k in est.intentions if k not in self.pm.domain.intentions and k not in names}
                best, ok = grouped_intention(est.intentions, mine, set(names), rec.delta1, rec.delta2)
                self._settle(w, best if ok else None, now)
                # nothing stands out (4.2.4): his intention is the last one that did (at first, his task)
                likely = task if w.likely in (None, TASK) or w.likely in mine else w.likely
            else:  # no plan intention scored (intention recognition without the models): its own selection
                likely = est.most_likely_intention if est is not None and est.intention_selected else None
                if likely in mine:
                    likely = task
            short = likely is not None and likely not in names and (lengths.get(likely) or float("inf")) <= s.short_intention
            if short:
                if w.interrupted_since is None:
                    w.interrupted_since = now
            else:
                w.interrupted_since = None
            v = judge(likely, task=task, plan_intentions=set(names), lengths=lengths, short=s.short_intention,
                      completed=completed, interrupted_for=0.0 if w.interrupted_since is None else now - w.interrupted_since,
                      allowed=s.allowed_interruption)
            if run.engagement is not v.engagement:
                run.engagement = v.engagement
                self.pm._dirty = True
            w.verdict = v
            if v.error and error is None:
                error = (human, v.why)
                if v.engagement is Engagement.ABANDONED:
                    self._excluded.add(human)
        return error


def describe(nexts: tuple) -> str:
    parts = []
    for agent, n in nexts:
        parts.append(f"{agent}: {'nothing' if n is None else n[0] + '(' + ', '.join(v for _, v in n[2]) + ')'}")
    return "; ".join(parts)

