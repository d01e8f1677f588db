"""The plan manager (thesis 6.5): from a goal to a shared plan, its streams, failures and replans.

"After receiving a goal from the Goal Management layer, the Plan Manager module sends a request to
the Task Planner to look for a suitable plan. After receiving a plan, this module will interact with
the Task Execution and Situation Assessment layers to execute it." (6.2.2)

:class:`PlanManager` is a pure core (no bus): handlers record what arrives (``on_goal``,
``on_task_status``, ``on_action``, ``on_belief``, ``on_facts``, ``on_ui``, ``on_goal_status``);
:meth:`PlanManager.step` decides, in arrival order, and returns the messages to publish. The bus
adapter calls ``step`` at every tick (lockstep: so that a plan is made on the belief models of the
tick, whatever the order in which the inputs of one tick arrived) and, in real time, also right
after a goal, a task status, a detected action or a tablet command (event-driven).

One goal is active at a time:

1. **From goal to plan.** A goal of ``goals/requests`` is planned at once (robot leader, human
   leader) or after a human's first detected action (equal partners, 6.3.3). The plan comes from
   the planner interface (``planner(PlanRequest)``, a ``SharedPlan`` or a ``PlanError``); with no
   plan the goal fails with the planner's reason on ``goals/status``. The plan is published on
   ``plans/current`` with every node's state, kept current.
2. **Streams** (:mod:`.execution`): robot and joint nodes are executed through ``tasks/requests``
   once their causal links hold; human nodes are monitored (:mod:`.monitoring`).
3. **Failures** — a robot task that fails, a human who does another action, a human who stays
   inactive past ``inactivity_timeout`` — lead to a replan (with the previous allocation, 10.5.2).
   A robot task still running at a replan continues when it is the first node of the new robot
   stream (8.2: the robot keeps taking TAPE1); otherwise it is cancelled (the executor retracts,
   keeping what it holds) and the replan waits for that safe point. ``max_inactive_replans`` same
   plans in a row with no progress fail the goal ("human inactive", 8.5).
4. **Success**: the goal is ``achieved`` when every node succeeded and the goal's facts hold in
   the robot's model (:func:`reasoning.htn.interface.goal_holds`), within ``achieve_grace``.
5. **Modalities** (:mod:`.modality`): what is said, warned and switched.
6. **Priority of the user** (6.3, 6.3.2): a goal from the tablet (or a human) while another goal is
   active abandons that goal's plan at a safe point and switches to human leader (unless the request
   names a modality); a goal of goal management (a help goal, 4.3.2) never interrupts a user's goal.
   Pause and resume freeze and release the monitoring timers without abandoning anything; stop and
   cancel abandon the plan.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from enum import Enum

from reasoning import logic
from reasoning.guide.goal import GUIDE_GOAL
from reasoning.htn.interface import goal_holds
from schemas.actions import DetectedAction
from schemas.domain import Domain, PlanManagementSettings
from schemas.enums import Engagement, GoalState, Modality, PlanErrorKind, PlanState, TaskState, UiCommandKind
from schemas.facts import BeliefModel, FactFrame
from schemas.goals import GoalRequest, GoalStatus
from schemas.intentions import IntentionEstimate
from schemas.plans import PlanBudget, PlanError, PlanNode, PlanRequest, SharedPlan
from schemas.speech import Utterance
from schemas.tasks import TaskRequest, TaskStatus
from schemas.ui import UiCommand

from .mamdp_run import MamdpRun
from .execution import DONE_STATES, NodeRun, PlanExecution, Procedure, plan_signature, remaining_signature, signature
from .modality import BEHAVIOURS, Behaviour, Presenter, respond
from .monitoring import Verdict, inactive, judge, matches, needed_by
from .worldview import OVERLAY_SECONDS, WorldView

Planner = Callable[[PlanRequest], "SharedPlan | PlanError"]
"""The planner interface (6.2.2): a request in, a plan or a typed error out."""

GOAL_MANAGEMENT = "goal_management"
SEEN_DONE_SECONDS = 5.0
"""How long a human node done by its seen effects absorbs the late detection of its action."""


class Phase(Enum):
    """Where the active goal is."""

    OBSERVING = "observing"
    """Equal partners: waiting for a human's first action before planning (6.3.3)."""
    PLANNING = "planning"
    """A plan (or a new plan) is to be asked for at this step."""
    SAFE_POINT = "safe_point"
    """A robot task is being cancelled; planning waits until it has ended (held objects kept)."""
    EXECUTING = "executing"
    """The streams are being executed and monitored (figure 6.4)."""
    COMPLETING = "completing"
    """Every node succeeded; waiting for the goal's facts to hold in the robot's model."""


class Cause(Enum):
    """Why a plan failed (6.5)."""

    TASK_FAILED = "task_failed"
    DEVIATION = "deviation"
    INACTIVE = "inactive"
    BROKEN_LINK = "broken_link"
    NOT_ACHIEVED = "not_achieved"


@dataclass
class Outputs:
    """What one step publishes, in this order."""

    plans: list[SharedPlan] = field(default_factory=list)
    tasks: list[TaskRequest] = field(default_factory=list)
    utterances: list[Utterance] = field(default_factory=list)
    goals: list[GoalStatus] = field(default_factory=list)
    problems: list[str] = field(default_factory=list)

    def __bool__(self) -> bool:
        return bool(self.plans or self.tasks or self.utterances or self.goals or self.problems)


@dataclass
class GoalRun:
    """The active goal and the state of its plan."""

    request: GoalRequest
    phase: Phase
    since: float
    execution: PlanExecution | None = None
    plans: int = 0
    """Plans made for this goal so far (the next plan's revision)."""
    cause: Cause | None = None
    reason: str = ""
    last_remaining: tuple | None = None
    same: int = 0
    """Replans in a row that found the same plan with no node done in between."""
    progress: bool = False
    inactive_nodes: list[NodeRun] = field(default_factory=list)
    asked: dict[str, int] = field(default_factory=dict)
    """Per human: inactivity replans in a row that asked the same of him, with nothing done by him since (8.5)."""
    last_human_remaining: dict[str, tuple] = field(default_factory=dict)
    waiting: str = ""
    told: set[tuple[str, str]] = field(default_factory=set)
    """(plan, node) a human was already asked for: no 'now ...' for them."""
    completing_since: float | None = None
    requeried: SharedPlan | None = None
    """MAMDP: the policy's answer whose next actions differ from the plan's, to be issued (9.7, mamdp_run)."""
    requeries: int = 0
    """MAMDP: plans re-issued because the policy's next actions changed (not replans after a failure)."""

    @property
    def id(self) -> str:
        return self.request.goal_id

    @property
    def user(self) -> bool:
        return self.request.requester != GOAL_MANAGEMENT


def slug(text: str) -> str:
    """A key-safe id (lower case, digits, '_' and '-')."""
    s = re.sub(r"[^a-z0-9_\-]+", "-", text.lower()).strip("-")
    return s or "x"


class PlanManager:
    """The plan manager core (see the module docstring)."""

    def __init__(self, domain: Domain, *, domain_ref: str, entities: Mapping[str, str], robot: str,
                 humans: list[str], planner: Planner, settings: PlanManagementSettings | None = None,
                 modality: Modality = Modality.ROBOT_LEADER, planner_name: str | None = None,
                 presenter: Presenter | None = None, seed: int = 0) -> None:
        self.domain = domain
        self.domain_ref = domain_ref
        self.robot = robot
        self.humans = list(humans)
        self.entities = dict(entities)
        self.planner = planner
        self.settings = settings or domain.plan_management
        self.planner_name = planner_name or self.settings.planner
        self.modality = modality
        self.presenter = presenter or Presenter(domain, robot=robot, entities=self.entities, seed=seed)
        self.view = WorldView(robot, self.humans, self.entities)
        self.goal: GoalRun | None = None
        self.orphan: NodeRun | None = None
        """A robot task still running after its plan was abandoned (a new plan may adopt it)."""
        self.cancelling: set[str] = set()
        self.paused = False
        self.now = 0.0
        self._last_step: float | None = None
        self._events: list[tuple[str, object]] = []
        self._requests = 0
        self._dirty = True
        self._last: SharedPlan | None = None
        self.modality_reason = "scenario"
        self.mamdp = MamdpRun(self)
        """Re-querying the MAMDP policy and monitoring engagement (9.7, 9.7.1) when the planner is ``mamdp``."""
        self.seen_done: list[tuple[PlanNode, float]] = []
        """Human nodes done because their effects were seen before the action was detected (6.6.1), with
        the time: the late detection of such an action is not a deviation."""

    # -- inputs (recorded; step() decides) -------------------------------------------------------
    def on_goal(self, req: GoalRequest) -> None:
        self._events.append(("goal", req))

    def on_goal_status(self, status: GoalStatus) -> None:
        self._events.append(("goal_status", status))

    def on_task_status(self, status: TaskStatus) -> None:
        self._events.append(("task", status))

    def on_action(self, action: DetectedAction) -> None:
        self._events.append(("action", action))

    def on_ui(self, cmd: UiCommand) -> None:
        self._events.append(("ui", cmd))

    def on_belief(self, model: BeliefModel) -> None:
        self.view.on_belief(model)

    def on_facts(self, frame: FactFrame) -> None:
        self.view.on_facts(frame)

    def on_intentions(self, estimate: IntentionEstimate) -> None:
        """``intentions/{human}`` (feedback): the human's most likely intention, for engagement (9.7.1)."""
        self.mamdp.on_intentions(estimate)

    @property
    def behaviour(self) -> Behaviour:
        return BEHAVIOURS[self.modality]

    # -- the step --------------------------------------------------------------------------------
    def step(self, now: float) -> Outputs:
        """Handle what arrived since the last step, in order, then the timers; return what to publish."""
        out = Outputs()
        if self._last_step is not None and now > self._last_step and self.goal and self.goal.execution:
            for run in self.goal.execution.monitored():
                # the tablet's pause, and a momentary interruption (9.7.1: tolerated up to the allowed time,
                # which the monitor checks), are not inactivity
                if self.paused or run.engagement is Engagement.INTERRUPTED:
                    run.paused_for += now - self._last_step
        self.now = max(self.now, now)
        self._last_step = now
        events, self._events = self._events, []
        for kind, msg in events:
            getattr(self, f"_handle_{kind}")(msg, out)
        self.view.expire(self.now)
        self._timers(out)
        self._advance(out)
        if self._dirty:
            out.plans.append(self.current_plan())
            self._dirty = False
        return out

    # -- goals -----------------------------------------------------------------------------------
    def _status(self, out: Outputs, req: GoalRequest, state: GoalState, reason: str = "") -> None:
        out.goals.append(GoalStatus(goal_id=req.goal_id, name=req.name, state=state, reason=reason))

    def _handle_goal(self, req: GoalRequest, out: Outputs) -> None:
        if req.name == GUIDE_GOAL:
            return  # the guide service answers guide_to (ch. 12-13): one goals/status per goal, not two
        if req.name not in self.domain.goals:
            known = ", ".join(sorted(self.domain.goals)) or "none"
            self._status(out, req, GoalState.REJECTED, f"unknown goal '{req.name}' in domain '{self.domain.name}'; "
                                                        f"known goals: {known}")
            return
        g = self.goal
        modality = req.modality
        if g is not None:
            if g.id == req.goal_id:
                out.problems.append(f"goal '{req.goal_id}' was requested again while active; the new request is ignored")
                return
            user = req.requester != GOAL_MANAGEMENT
            if not user and g.user:
                self._status(out, req, GoalState.REJECTED,
                             f"the robot is busy with goal '{g.id}' ({g.request.name}) of {g.request.requester}: "
                             "a user's goal has priority (6.3.2)")
                return
            self._abandon(g, GoalState.CANCELLED, f"superseded by goal '{req.goal_id}' ({req.name}) of {req.requester}",
                          out, successor=True)
            if modality is None and user:
                modality = Modality.HUMAN_LEADER
        if modality is not None and modality is not self.modality:
            self._set_modality(modality, f"goal {req.goal_id}", out)
        self._start(req, out)

    def _start(self, req: GoalRequest, out: Outputs) -> None:
        self.mamdp.reset()
        # A help goal (4.3.2) comes from what the robot inferred by observing the human: in equal
        # partners that observation is over, the robot plans at once.
        helping = req.requester == GOAL_MANAGEMENT and req.beneficiary is not None
        if self.behaviour.plans_at_once or helping:
            self.goal = GoalRun(req, Phase.PLANNING, self.now)
        else:
            self.goal = GoalRun(req, Phase.OBSERVING, self.now)
            self._status(out, req, GoalState.RECEIVED, "observing until a human's first action (equal partners, 6.3.3)")
        self._dirty = True

    def _end(self, g: GoalRun, state: GoalState, reason: str, out: Outputs, *, publish: bool = True) -> None:
        plan_state = {GoalState.ACHIEVED: PlanState.SUCCEEDED, GoalState.FAILED: PlanState.FAILED}.get(state,
                                                                                                        PlanState.ABANDONED)
        self._last = self._plan_message(g, plan_state, reason)
        if publish:
            self._status(out, g.request, state, reason)
        if state is GoalState.ACHIEVED and self.behaviour.presents:
            out.utterances += self.presenter.achieved(g.request.name, g.request.parameters, self._listener(g))
        elif state in (GoalState.FAILED, GoalState.REJECTED):
            out.utterances += self.presenter.failed(g.request.name, g.request.parameters, reason, self._listener(g))
        self.goal = None
        self._dirty = True

    def _abandon(self, g: GoalRun, state: GoalState, reason: str, out: Outputs, *, successor: bool = False,
                 publish: bool = True, cancel: bool = True) -> None:
        """Give the goal's plan up at a safe point: a running robot task is cancelled (or, with a
        ``successor`` goal, kept for the next plan to adopt when it is its first robot node)."""
        running = g.execution.running_robot_node() if g.execution else None
        if running is not None and cancel:
            if successor:
                self.orphan = running
            else:
                self._cancel(running, out)
        self._end(g, state, reason, out, publish=publish)

    def _cancel(self, run: NodeRun, out: Outputs) -> None:
        assert run.task_id is not None
        if run.task_id in self.cancelling:
            return
        self.cancelling.add(run.task_id)
        out.tasks.append(TaskRequest(task_id=run.task_id, name=run.node.task, agents=list(run.node.agents),
                                     parameters=dict(run.node.parameters), node_id=run.node.node_id, joint=run.node.joint,
                                     cancel=True))

    def _handle_goal_status(self, status: GoalStatus, out: Outputs) -> None:
        g = self.goal
        if g is not None and status.goal_id == g.id and status.state in (GoalState.CANCELLED, GoalState.FAILED):
            self._abandon(g, GoalState.CANCELLED, status.reason or "cancelled", out, publish=False)

    # -- tablet ----------------------------------------------------------------------------------
    def _handle_ui(self, cmd: UiCommand, out: Outputs) -> None:
        g = self.goal
        if cmd.kind is UiCommandKind.PAUSE:
            self.paused = True
        elif cmd.kind is UiCommandKind.RESUME:
            self.paused = False
        elif cmd.kind is UiCommandKind.STOP:
            self.orphan = None
            if g is not None:
                # the task executor cancels every task itself on stop (7.3)
                self._abandon(g, GoalState.CANCELLED, f"stopped from the tablet by {cmd.user or 'a user'}", out,
                              cancel=False)
        elif cmd.kind is UiCommandKind.CANCEL_GOAL:
            if g is not None and cmd.goal_id == g.id:
                self._abandon(g, GoalState.CANCELLED, f"cancelled from the tablet by {cmd.user or 'a user'}", out)
        elif cmd.kind is UiCommandKind.SET_MODALITY and cmd.modality is not None:
            self._set_modality(cmd.modality, f"tablet ({cmd.user or 'a user'})", out)

    def _set_modality(self, modality: Modality, why: str, out: Outputs) -> None:
        if modality is self.modality:
            return
        self.modality = modality
        self.modality_reason = why
        self._dirty = True
        g = self.goal
        if g is None:
            return
        if g.phase is Phase.OBSERVING and self.behaviour.plans_at_once:
            g.phase = Phase.PLANNING
        elif g.phase is Phase.EXECUTING and self.behaviour.presents and g.execution is not None:
            out.utterances += self.presenter.present(self._remaining_plan(g.execution), self._present_humans(), replan=True)

    # -- tasks -----------------------------------------------------------------------------------
    def _handle_task(self, status: TaskStatus, out: Outputs) -> None:
        done = status.state in DONE_STATES
        ours = status.task_id in self.cancelling
        if done and ours:
            self.cancelling.discard(status.task_id)
        if self.orphan is not None and self.orphan.task_id == status.task_id and done:
            self.orphan = None
        if status.state is TaskState.SUCCEEDED:
            self.view.add(status.postconditions, self.now)
        g = self.goal
        ex = g.execution if g is not None else None
        run = ex.by_task(status.task_id) if ex is not None else None
        if run is None or run.done or g is None or ex is None:
            return
        if status.state in (TaskState.PENDING, TaskState.RUNNING, TaskState.PAUSED):
            state = TaskState.PAUSED if status.state is TaskState.PAUSED else TaskState.RUNNING
            if run.state is not state:
                run.state = state
                self._dirty = True
            return
        self._dirty = True
        if status.state is TaskState.SUCCEEDED:
            ex.succeed(run.id, self.now)
            g.progress = True
            for a in run.node.agents:
                g.asked.pop(a, None)
        elif status.state is TaskState.FAILED:
            ex.fail(run.id, self.now, status.reason)
            if self.behaviour.reports_failures:
                out.utterances += self.presenter.could_not(run.node, status.reason, self._present_humans())
            self._replan(g, f"{self._call(run)} failed: {status.reason}", Cause.TASK_FAILED, out)
        elif status.state is TaskState.CANCELLED:
            ex.fail(run.id, self.now, status.reason, TaskState.CANCELLED)
            if not ours:
                self._replan(g, f"{self._call(run)} was cancelled: {status.reason}", Cause.TASK_FAILED, out)

    # -- actions (6.6.1) -------------------------------------------------------------------------
    def _handle_action(self, action: DetectedAction, out: Outputs) -> None:
        if action.ground_truth:
            return  # the plan manager monitors what intention recognition infers, never the simulator's truth
        self.view.add(action.postconditions, self.now)
        g = self.goal
        if g is None:
            return
        if g.phase is Phase.OBSERVING:
            if action.agent in self.humans:
                g.phase = Phase.PLANNING
                g.reason = f"{action.agent}'s first action: {action.action} {action.target or ''}".strip()
            return
        if g.phase is not Phase.EXECUTING or g.execution is None:
            return  # planning or at a safe point: the overlay carries the action into the next plan
        ex = g.execution
        self.seen_done = [(n, t) for n, t in self.seen_done if self.now - t <= SEEN_DONE_SECONDS]
        late = next((i for i, (n, _) in enumerate(self.seen_done) if matches(n, action)), None)
        if late is not None:
            del self.seen_done[late]  # its effects were seen first: the node is already done
            return
        j = judge(ex, action, self.domain, self.entities)
        if j.verdict is Verdict.DONE:
            assert j.node is not None
            ex.succeed(j.node.id, self.now)
            j.node.effects = [(p.subject, p.predicate, p.value) for p in action.postconditions]
            j.node.settle_by = self.now + OVERLAY_SECONDS
            g.progress = True
            g.asked.pop(action.agent, None)
            self._dirty = True
            self.mamdp.on_plan_action(action.agent)
            return
        if j.verdict is not Verdict.DEVIATION:
            return
        if self.mamdp.active and self.mamdp.leaves_plan_alone(ex, action):
            return  # 9.7.1: whether he left his task is the engagement monitor's call (a drink, a long intention)
        resp = respond(self.behaviour, j, needed_by(ex, self.robot, self.domain, self.entities))
        expected = f"; expected {self._call(j.node)}" if j.node is not None else ""
        reason = f"{action.agent} did {action.action}({', '.join(action.parameters.values())}){expected}"
        if resp.switch_to is not None:
            self._set_modality(resp.switch_to, f"{action.agent} acted on {', '.join(sorted(j.changed))}, "
                                               "which a robot node needed (8.2)", out)
            out.utterances += self.presenter.switched(action, resp.switch_to)
        elif resp.warn:
            out.utterances += self.presenter.warn(action.agent, j.node.node if j.node is not None else None)
        self._replan(g, reason, Cause.DEVIATION, out)

    # -- failures and replanning (6.5) -------------------------------------------------------------
    def _replan(self, g: GoalRun, reason: str, cause: Cause, out: Outputs) -> None:
        if g.phase in (Phase.PLANNING, Phase.SAFE_POINT):
            return
        ex = g.execution
        if ex is not None:
            g.last_remaining = remaining_signature(ex)
            g.last_human_remaining = {h: signature(ex.remaining(h)) for h in ex.streams if h != self.robot}
            out.plans.append(self._plan_message(g, PlanState.REPLANNING, reason))
        g.cause, g.reason, g.phase = cause, reason, Phase.PLANNING
        self._dirty = True

    def _timers(self, out: Outputs) -> None:
        g = self.goal
        if g is None:
            return
        s = self.settings
        if g.phase is Phase.OBSERVING and s.observe_timeout is not None and self.now - g.since > s.observe_timeout:
            g.phase, g.reason = Phase.PLANNING, f"no human action within {s.observe_timeout:g} s"
        if g.phase is Phase.EXECUTING and g.execution is not None and not self.paused:
            late = inactive(g.execution, self.now, s.inactivity_timeout)
            if late:
                for run in late:
                    g.execution.fail(run.id, self.now, f"{run.node.agents[0]} did not {self._call(run)} within "
                                                      f"{s.inactivity_timeout:g} s")
                g.inactive_nodes = late
                self._replan(g, "; ".join(r.reason for r in late), Cause.INACTIVE, out)

    def _advance(self, out: Outputs) -> None:
        g = self.goal
        if g is None:
            return
        if g.phase is Phase.SAFE_POINT and not self.cancelling:
            g.phase = Phase.PLANNING
        if g.phase is Phase.PLANNING and self.view.ready():
            self._plan(g, out)
            g = self.goal
            if g is None:
                return
        if g.phase is Phase.EXECUTING and self.mamdp.active:
            self._mamdp(g, out)
            g = self.goal
            if g is None:
                return
        if g.phase is Phase.EXECUTING:
            self._run_streams(g, out)
        if g.phase is Phase.COMPLETING:
            self._check_achieved(g, out)

    def _mamdp(self, g: GoalRun, out: Outputs) -> None:
        """MAMDP plans (mamdp_run): engagement errors replan; a changed next action re-issues the plan."""
        error = self.mamdp.monitor(g, self.now)
        if error is not None:
            self._replan(g, f"{error[0]}: {error[1]}", Cause.DEVIATION, out)
            return
        if self.mamdp.requery(g, out):
            g.phase, g.cause = Phase.PLANNING, None
            self._plan(g, out)

    def _request(self, g: GoalRun) -> PlanRequest:
        self._requests += 1
        agents = [self.robot] + [h for h in self.view.present_humans() if h not in self.mamdp.excluded()]
        previous = g.execution.plan.allocation if g.execution is not None else {}
        s = self.settings
        return PlanRequest(request_id=f"{slug(g.id)}-q{self._requests}", domain=self.domain_ref, goal=g.request.name,
                           parameters=dict(g.request.parameters), goal_id=g.id, agents=agents, robot=self.robot,
                           entities=self.entities, modality=self.modality, previous_allocation=previous,
                           beliefs=self.view.beliefs_for(agents), world_facts=self.view.world_facts(),
                           budget=PlanBudget(max_nodes=s.max_nodes, max_seconds=s.max_seconds))

    def _plan(self, g: GoalRun, out: Outputs) -> None:
        """Ask for a plan; start it, or fail the goal with the planner's reason (6.5)."""
        replan = g.plans > 0
        reissue, g.requeried = g.requeried, None
        if reissue is not None:
            g.requeries += 1
        if replan and g.plans - g.requeries > self.settings.max_replans:
            self._fail(g, f"gave up after {self.settings.max_replans} replans; last failure: {g.reason}", out)
            return
        if reissue is None and self.mamdp.active:
            moving = self.mamdp.between_places([self.robot, *self.view.present_humans()])
            if moving:  # asked again at the next step, once they arrived
                g.waiting = f"{', '.join(moving)} between two places: the policy is asked at a location"
                return
        answer = reissue if reissue is not None else self.planner(self._request(g))
        if isinstance(answer, PlanError):
            rejected = answer.kind in (PlanErrorKind.UNKNOWN_GOAL, PlanErrorKind.BAD_REQUEST)
            why = answer.error if answer.error.startswith("no plan") else f"no plan for {g.request.name}: {answer.error}"
            if replan:
                why = f"{why} (after: {g.reason})"
            running = self._running(g)
            if running is not None:
                self._cancel(running, out)
            self._end(g, GoalState.REJECTED if rejected else GoalState.FAILED, why, out)
            return
        running = self._running(g)
        first = next((n for s in answer.streams if s.agent == self.robot for n in s.nodes[:1]), None)
        adopt = running is not None and first is not None and (first.task, first.parameters) == \
            (running.node.task, running.node.parameters)
        if running is not None and not adopt and self._achieved(running):
            # its effect holds already (the robot holds the tape; only the retract is left): it ends by
            # itself, the new plan's robot nodes wait for it at the task executor (one body, 7.3)
            if g.execution is not None and g.execution.by_task(running.task_id or "") is running:
                self.orphan = running
            adopt = False
            running = None
        if running is not None and not adopt:
            self._cancel(running, out)
            g.phase = Phase.SAFE_POINT
            g.waiting = f"stopping {self._call(running)} at a safe point"
            if g.execution is not None:
                g.execution.fail(running.id, self.now, "cancelled at a safe point for a new plan", TaskState.CANCELLED)
            self.orphan = None
            self._dirty = True
            return
        g.waiting = ""
        k = self.settings.max_inactive_replans
        asked_again: list[str] = []
        if replan and g.cause is Cause.INACTIVE:
            for h in sorted({r.node.agents[0] for r in g.inactive_nodes}):
                mine = next((signature(st.nodes) for st in answer.streams if st.agent == h), ())
                if mine and mine == g.last_human_remaining.get(h):
                    g.asked[h] = g.asked.get(h, 0) + 1
                    asked_again.append(h)
                else:
                    g.asked.pop(h, None)
            gone = [h for h in asked_again if g.asked[h] >= k]
            if gone:
                self._fail(g, f"human inactive: {g.reason}; {g.asked[gone[0]]} replans found no other plan than "
                              f"asking {', '.join(gone)} again", out)
                return
        if replan and g.last_remaining is not None and plan_signature(answer) == g.last_remaining and not g.progress:
            g.same += 1
        elif replan:
            g.same = 0
        if replan and g.same >= self.settings.max_same_replans:
            self._fail(g, f"no progress: {g.same} replans in a row found the same plan; last failure: {g.reason}", out)
            return
        plan = answer.model_copy(update=dict(
            stats=answer.stats.model_copy(update=dict(first_plan_ms=None, best_plan_ms=None, proof_ms=None,
                                                      elapsed_ms=0.0)),
            plan_id=f"{slug(g.id)}-p{g.plans}", goal_id=g.id, modality=self.modality, state=PlanState.EXECUTING,
            beneficiary=g.request.beneficiary,
            revision=g.plans, previous_plan_id=g.execution.plan.plan_id if g.execution is not None else None,
            reason=g.reason if replan else ""))
        ex = PlanExecution(plan, robot=self.robot)
        if adopt and running is not None and first is not None:
            run = ex.start(first.node_id, running.started or self.now, running.task_id)
            run.state = running.state
            self.orphan = None
        g.execution, g.plans, g.progress, g.phase = ex, g.plans + 1, False, Phase.EXECUTING
        g.completing_since = None
        self._dirty = True
        if g.plans == 1:
            self._status(out, g.request, GoalState.EXECUTING, f"plan {plan.plan_id} ({len(ex.nodes)} nodes)")
        b = self.behaviour
        if asked_again and b.asks_inactive:
            for h in asked_again:
                nodes = []
                for r in ex.remaining(h):  # his part now: his own nodes up to the next joint one
                    if ex.procedure(r.node)[0] is not Procedure.MONITOR:
                        break
                    nodes.append(r)
                out.utterances += self.presenter.ask([r.node for r in nodes], h)
                g.told |= {(plan.plan_id, r.id) for r in nodes}
        elif b.presents and reissue is None:
            out.utterances += self.presenter.present(plan, self._present_humans(), replan=replan)

    def _achieved(self, run: NodeRun) -> bool:
        """Whether a task's postconditions already hold in the robot's state."""
        action = self.domain.actions.get(run.node.task)
        if action is None:
            return False
        state = self.view.robot_state()
        binding = {f"${k}": v for k, v in run.node.parameters.items()}
        try:
            posts = logic.postconditions(action, binding)
        except KeyError:
            return False
        return bool(posts) and all(state.get((str(s), str(p))) == v for s, p, v in posts)

    def _running(self, g: GoalRun) -> NodeRun | None:
        if g.execution is not None:
            run = g.execution.running_robot_node()
            if run is not None:
                return run
        return self.orphan

    def _fail(self, g: GoalRun, reason: str, out: Outputs) -> None:
        running = self._running(g)
        if running is not None:
            self._cancel(running, out)
        self._end(g, GoalState.FAILED, reason, out)

    # -- streams (figure 6.4) --------------------------------------------------------------------
    def _run_streams(self, g: GoalRun, out: Outputs) -> None:
        ex = g.execution
        assert ex is not None
        for run in ex.monitored():
            # Situation assessment may show a human action's effects before intention recognition
            # detects it (a walk to a location: the body is there, and he is no longer at the
            # place where the move was applicable). The monitored action is then performed.
            if run.started is not None and self._achieved(run):
                ex.succeed(run.id, self.now)
                run.reason = "its effects were seen"
                self.seen_done.append((run.node, self.now))
                g.progress = True
                g.asked.pop(run.node.agents[0], None)
                self._dirty = True
        for nid in list(ex.nodes):
            broken = ex.broken_link(nid)
            if broken is not None and not ex.nodes[nid].done:
                ex.fail(nid, self.now, f"its causal link from {broken} failed")
                self._replan(g, f"{self._call(ex.nodes[nid])}: its causal link from {broken} failed", Cause.BROKEN_LINK,
                             out)
                return
        unsettled = self._unsettled(ex)
        for ready in ex.advance():
            run = ex.nodes[ready.node_id]
            if ready.procedure is Procedure.EXECUTE and unsettled & set(run.node.parameters.values()):
                continue  # the task executor checks preconditions on the robot's model: let it hold what was seen
            self._dirty = True
            if ready.procedure is Procedure.EXECUTE:
                task_id = f"{ex.plan.plan_id}-{run.id}"
                ex.start(run.id, self.now, task_id)
                n = run.node
                out.tasks.append(TaskRequest(task_id=task_id, name=n.task, agents=list(n.agents),
                                             parameters=dict(n.parameters), plan_id=ex.plan.plan_id, node_id=n.node_id,
                                             joint=n.joint))
            else:
                ex.start(run.id, self.now)
                if self.behaviour.tells_turns and (ex.plan.plan_id, run.id) not in g.told:
                    out.utterances += self.presenter.your_turn(run.node, ready.agent)
        if ex.complete:
            g.phase = Phase.COMPLETING
            g.completing_since = self.now

    def _unsettled(self, ex: PlanExecution) -> set[str]:
        """Entities of human actions the plan manager saw that the robot's belief model does not hold yet.

        Intention recognition's detection reaches belief management as feedback, one tick later; the
        task executor checks a task's preconditions on that model (7.3). A robot node that names one
        of these entities is requested once the robot's model holds the effects (or after the
        overlay's time), so that it is not refused for a precondition the human has just made true."""
        model = self.view.beliefs.get(self.robot)
        held = {(f.subject, f.predicate): f.value for f in model.facts if f.until is None} if model is not None else {}
        waiting: set[str] = set()
        for run in ex.nodes.values():
            if not run.effects:
                continue
            if all(held.get((s, p)) == v for s, p, v in run.effects) or self.now >= run.settle_by:
                run.effects = []
            else:
                waiting |= {str(s) for s, _, _ in run.effects}
        return waiting

    def _check_achieved(self, g: GoalRun, out: Outputs) -> None:
        state = self.view.robot_state()
        holds = self.mamdp.goal_holds(g.request, state) if self.mamdp.active else \
            goal_holds(self.domain, g.request.name, g.request.parameters, state, self.entities)
        if holds:
            self._end(g, GoalState.ACHIEVED, f"plan {g.execution.plan.plan_id if g.execution else ''} completed and "
                                             "the goal's facts hold in the robot's model", out)
            return
        since = g.completing_since if g.completing_since is not None else self.now
        if self.now - since >= self.settings.achieve_grace:
            g.phase = Phase.EXECUTING  # _replan needs a plan being executed
            self._replan(g, f"the plan completed but {g.request.name} does not hold in the robot's model",
                         Cause.NOT_ACHIEVED, out)

    # -- messages --------------------------------------------------------------------------------
    def _call(self, run: NodeRun | None) -> str:
        if run is None:
            return "nothing"
        n = run.node
        return f"{n.task}({', '.join(n.parameters.values())})"

    def _present_humans(self) -> list[str]:
        return self.view.present_humans()

    def _listener(self, g: GoalRun) -> str | None:
        r = g.request
        if r.beneficiary:
            return r.beneficiary
        if r.requester in self.humans:
            return r.requester
        humans = self._present_humans()
        return humans[0] if humans else None

    def _remaining_plan(self, ex: PlanExecution) -> SharedPlan:
        keep = {r.id for r in ex.nodes.values() if r.state is not TaskState.SUCCEEDED}
        streams = [s.model_copy(update=dict(nodes=[n for n in s.nodes if n.node_id in keep])) for s in ex.plan.streams]
        return ex.plan.model_copy(update=dict(streams=streams))

    def _plan_message(self, g: GoalRun, state: PlanState, reason: str) -> SharedPlan:
        if g.execution is not None:
            msg = g.execution.message()
            return msg.model_copy(update=dict(state=state, reason=reason, modality=self.modality))
        return SharedPlan(plan_id=f"{slug(g.id)}-none", goal_id=g.id, modality=self.modality, state=state, reason=reason,
                          planner=self.planner_name, beneficiary=g.request.beneficiary)

    def current_plan(self) -> SharedPlan:
        """What ``plans/current`` says now: the active plan with its node states, the last plan that
        ended, or no plan; always with the current modality."""
        g = self.goal
        if g is not None:
            if g.execution is not None and g.phase in (Phase.EXECUTING, Phase.COMPLETING):
                return g.execution.message().model_copy(update=dict(modality=self.modality))
            if g.phase is Phase.OBSERVING:
                return self._plan_message(g, PlanState.NONE, "observing until a human's first action (6.3.3)") \
                    if g.execution is None else self._plan_message(g, PlanState.REPLANNING, g.reason)
            reason = "; ".join(x for x in (g.reason, g.waiting) if x)
            return self._plan_message(g, PlanState.REPLANNING if g.execution is not None else PlanState.NONE, reason)
        if self._last is not None:
            return self._last.model_copy(update=dict(modality=self.modality))
        return SharedPlan(plan_id="none", modality=self.modality, state=PlanState.NONE, reason="no goal",
                          planner=self.planner_name)
