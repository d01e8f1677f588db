"""The task executor (thesis 7.3): task requests in, robot commands and task status out (pure, no bus).

A task is ``(name, preconditions, target, postconditions)``, an action of the domain. Its
execution follows 7.3:

1. **Check preconditions** against the robot's belief model (``beliefs/robot``); a task whose
   precondition does not hold fails, naming it and what the robot believes instead.
2. **Execute**: the robot commands the domain declares for the action (``commands:``), grounded
   with the task's parameters, one after the other; the head looks at the task's target
   meanwhile (the social cue of 7.3: ``look_at`` runs beside the arm). A ``joint`` command runs
   the collaborative planner of the joint action (7.4, :mod:`.handover`).
3. **Set postconditions**: a succeeded task carries its grounded postconditions in its status;
   belief management applies them to the robot's model as inferred facts (7.2.1).

Failures become facts: a failed command reports the facts its ``on_failure`` declares (e.g.
``[tape2, unreachableBy:robot, true]`` when a reach is out of reach, the location ``unknown``
when a grasp closes on nothing), with the entities whose motion makes them stale.

Safety (7.3): while a motion runs, the motion pauses when a human's body part is within
``execution.safety_distance`` of the robot's arm (the shoulder-hand segment) and resumes once
every part is clear again by 5 cm; a motion that takes the arm back toward the body (a retract,
a handover's wait pose) is not held, since it moves the arm away. The partner's hand in a joint action is exempt: the handover
is that contact; and while the arm is held by the safety rule, the collaborative planner keeps
running (it may ask, or choose to wait: the commands it sends run once the arm is released). A tablet ``pause`` is a second, independent reason: the robot resumes only when
both are released. ``cancel`` (a task request with ``cancel: true``) preempts the running motion
with a retract. A tablet ``stop`` sends the robot ``stop`` from the message handler, before the
next tick, and cancels every task; the robot stays stopped until ``resume``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

from reasoning import logic
from schemas.actions import Triple
from schemas.domain import Action, Domain
from schemas.enums import CommandState, EventKind, RobotCommandKind, TaskState, UiCommandKind
from schemas.facts import BeliefModel, FactFrame, Value
from schemas.perception import EntityFrame, PerceptionEvent
from schemas.robot import RobotCommand, RobotState
from schemas.speech import Utterance
from schemas.tasks import FailureFact, TaskRequest, TaskStatus
from schemas.ui import UiCommand
from schemas.world import World

from .commands import (GroundCommand, TaskError, binding_of, check_preconditions, free_command_vars,
                       ground_commands)
from .geometry import SceneView, clearance
from .handover import HUMAN_TO_ROBOT, ROBOT_TO_HUMAN, Handover, Planner, _pose

K = RobotCommandKind
MOTIONS = frozenset({K.MOVE_TO, K.REACH, K.GRASP, K.RELEASE, K.HANDOVER, K.RETRACT})
ACTIVE = (CommandState.ACCEPTED, CommandState.RUNNING, CommandState.PAUSED)
SAFETY_MARGIN = 0.05
"""Metres beyond ``safety_distance`` every human part must be before a safety pause is released."""

PlannerFactory = Callable[[str, str], Planner]
"""``(joint action, direction) -> planner``; raises ``LookupError`` when none is registered."""


@dataclass
class Outputs:
    """What the executor sends: robot commands, task status, utterances, and problems to report."""

    commands: list[RobotCommand] = field(default_factory=list)
    statuses: list[TaskStatus] = field(default_factory=list)
    utterances: list[Utterance] = field(default_factory=list)
    problems: list[str] = field(default_factory=list)

    def extend(self, other: "Outputs") -> None:
        self.commands += other.commands
        self.statuses += other.statuses
        self.utterances += other.utterances
        self.problems += other.problems


@dataclass
class TaskRun:
    """One task from its request to its end."""

    req: TaskRequest
    action: Action
    binding: dict[str, str]
    commands: list[GroundCommand]
    state: TaskState = TaskState.PENDING
    index: int = -1
    current: str | None = None
    current_kind: str | None = None
    reason: str = ""
    handover: Handover | None = None
    failure_facts: list[FailureFact] = field(default_factory=list)
    postconditions: list[Triple] = field(default_factory=list)
    target: str | None = None
    partner: str | None = None
    sent: dict[str, str] = field(default_factory=dict)
    """Last command id sent per command kind."""


class TaskExecutor:
    """See the module docstring. Feed it with the ``on_*`` methods; call :meth:`tick` once a tick."""

    def __init__(self, domain: Domain, world: World, robot: str = "robot", arm_reach: float = 0.85,
                 planners: PlannerFactory | None = None) -> None:
        self.domain = domain
        self.settings = domain.execution
        self.robot = robot
        self.arm_reach = arm_reach
        self.planners = planners
        self.scene = SceneView(world, robot)
        self.belief: dict[tuple[str, str], Value] = {}
        self.has_belief = False
        self.facts: dict[tuple[str, str], Value] = {}
        self.perceived: set[str] = set()
        self.robot_state: RobotState | None = None
        self.cmd_states: dict[str, tuple[CommandState, str, float]] = {}
        self.queue: list[TaskRun] = []
        self.active: TaskRun | None = None
        self.paused_by: set[str] = set()
        self.robot_paused = False
        self.stopped = False
        self.known_ids: set[str] = set()
        self._n = 0
        self.t = 0.0

    # -- inputs ----------------------------------------------------------------------------------
    def on_robot_state(self, st: RobotState) -> None:
        self.robot_state = st
        if st.command_id is not None and st.command_state is not None:
            self.cmd_states[st.command_id] = (st.command_state, st.reason, st.progress)
        if st.head_command_id is not None and st.head_command_state is not None:
            old = self.cmd_states.get(st.head_command_id)
            self.cmd_states[st.head_command_id] = (st.head_command_state, old[1] if old else "", 1.0)

    def on_entities(self, frame: EntityFrame) -> None:
        self.scene.update(frame)

    def on_facts(self, frame: FactFrame) -> None:
        self.facts = {(f.subject, f.predicate): f.value for f in frame.facts}
        self.perceived = set(frame.perceived.get(self.robot, []))

    def on_belief(self, model: BeliefModel) -> None:
        if model.agent == self.robot:
            self.belief = {(f.subject, f.predicate): f.value for f in model.facts if f.until is None}
            self.has_belief = True

    def on_event(self, event: PerceptionEvent) -> None:
        """A human's speech answers the robot's open question (7.5 engage)."""
        run = self.active
        if event.kind is EventKind.SPEECH and run is not None and run.handover is not None \
                and event.agent == run.handover.partner and event.text:
            run.handover.answer(None, event.text)

    def state(self) -> dict[tuple[str, str], Value]:
        """What preconditions are checked on: the robot's belief model, and the perception predicates
        of the world state that belief models do not keep (pairwise ``isReachableBy:robot``, 3.4)."""
        state = {k: v for k, v in self.facts.items() if ":" in k[1]}
        state.update(self.belief)
        return state

    def request(self, req: TaskRequest, t: float) -> Outputs:
        """A task request of plan management (``tasks/requests``)."""
        self.t = t
        out = Outputs()
        if req.cancel:
            return self._cancel(req, out)
        if req.task_id in self.known_ids:
            out.problems.append(f"task '{req.task_id}' was already requested; the new request is ignored")
            return out
        self.known_ids.add(req.task_id)
        try:
            run = self._prepare(req)
        except TaskError as exc:
            out.statuses.append(self._status_of(req, TaskState.FAILED, str(exc)))
            return out
        self.queue.append(run)
        out.statuses.append(self._status(run))
        return out

    def ui(self, cmd: UiCommand, t: float) -> Outputs:
        """A tablet command (``ui/commands``). ``stop`` acts at once: its robot command is in the
        returned outputs, to be sent before anything else."""
        self.t = t
        out = Outputs()
        if cmd.kind is UiCommandKind.STOP:
            out.commands.append(self._cmd(K.STOP, None))
            self.stopped = True
            for run in ([self.active] if self.active else []) + self.queue:
                self._end(run, TaskState.CANCELLED, "stopped from the tablet", out)
            self.active, self.queue = None, []
        elif cmd.kind is UiCommandKind.PAUSE:
            self.paused_by.add("tablet")
            self._sync_pause(out)
            if self.active is not None:
                out.statuses.append(self._status(self.active))
        elif cmd.kind is UiCommandKind.RESUME:
            self.paused_by.discard("tablet")
            if self.stopped:
                self.stopped = False
                self.robot_paused = bool(self.paused_by)
                out.commands.append(self._cmd(K.RESUME, None))
                if self.paused_by:
                    out.commands.append(self._cmd(K.PAUSE, None))
            else:
                self._sync_pause(out)
            if self.active is not None:
                out.statuses.append(self._status(self.active))
        elif cmd.kind is UiCommandKind.ANSWER:
            run = self.active
            if run is not None and run.handover is not None:
                run.handover.answer(cmd.question_id, cmd.answer or "")
        return out

    # -- preparation ---------------------------------------------------------------------------------
    def _prepare(self, req: TaskRequest) -> TaskRun:
        action = self.domain.actions.get(req.name)
        if action is None:
            raise TaskError(f"unknown task '{req.name}': not an action of domain '{self.domain.name}' "
                            f"(actions: {', '.join(sorted(self.domain.actions))})")
        if self.robot not in req.agents:
            raise TaskError(f"task '{req.task_id}' is not the robot's: agents {req.agents}")
        if not action.commands:
            raise TaskError(f"the robot cannot execute '{req.name}': domain '{self.domain.name}' declares no "
                            "commands for it")
        binding = binding_of(req, action, self.robot)
        for var, value in binding.items():
            if not (self.scene.known(value) or value == self.robot or value in self.scene.humans):
                raise TaskError(f"task '{req.task_id}': {var[1:]} '{value}' is not an entity of the world")
        free = free_command_vars(action, binding)
        if free:  # bound by the preconditions when the task starts (fix: the surface the robot is at)
            named = {v for cond in action.preconditions if isinstance(cond, (list, tuple))
                     for term in cond for v in logic.term_vars(term)}
            unbound = [v for v in free if v not in named]
            if unbound:
                raise TaskError(f"task '{req.name}': its commands name {', '.join(unbound)}, neither a parameter "
                                "nor a variable of its preconditions")
            commands = []
        else:
            commands = ground_commands(action.commands, binding)
        target = binding.get(action.target)
        run = TaskRun(req=req, action=action, binding=binding, commands=commands, target=target)
        if any(c.kind == "joint" for c in action.commands):
            giver, receiver = binding.get("$agent"), binding.get("$receiver")
            if self.robot == giver and receiver:
                run.partner = receiver
            elif self.robot == receiver and giver:
                run.partner = giver
            else:
                raise TaskError(f"joint action '{req.name}' needs the robot as $agent or $receiver")
            run.target = run.partner
        elif binding.get("$agent") != self.robot:
            raise TaskError(f"task '{req.task_id}': the robot is not the agent of '{req.name}' "
                            f"(agent {binding.get('$agent')})")
        return run

    def _cancel(self, req: TaskRequest, out: Outputs) -> Outputs:
        run = self.active if self.active is not None and self.active.req.task_id == req.task_id else None
        if run is not None:
            if run.current is not None and self.cmd_states.get(run.current, (None,))[0] in ACTIVE + (None,):
                out.commands.append(self._cmd(K.RETRACT, run.req.task_id))
            self._end(run, TaskState.CANCELLED, "cancelled on request", out)
            self.active = None
            return out
        for q in self.queue:
            if q.req.task_id == req.task_id:
                self.queue.remove(q)
                self._end(q, TaskState.CANCELLED, "cancelled on request", out)
                return out
        out.problems.append(f"cancel of task '{req.task_id}': no such task is pending or running")
        return out

    # -- the tick ----------------------------------------------------------------------------------
    def tick(self, t: float) -> Outputs:
        self.t = t
        out = Outputs()
        self._safety(out)
        if self.stopped:
            return out
        if self.active is None and self.queue:
            self._start(self.queue[0], out)
        run = self.active
        if run is not None:
            joint = run.commands[run.index].kind == "joint"
            if joint and self.paused_by <= {"safety"}:
                self._joint(run, out)  # the planner keeps watching the partner while the arm is held
            elif not self.paused_by:
                self._sequence(run, out)
        if self.active is not None:
            out.statuses.append(self._status(self.active))
        return out

    def _start(self, run: TaskRun, out: Outputs) -> None:
        if not self.has_belief:
            return  # the robot's model is not known yet: the task stays pending
        self.queue.pop(0)
        unobserved = {v for v in run.binding.values() if v not in self.perceived}
        why, bound = check_preconditions(run.action, run.binding, self.state(), unobserved)
        if why is not None:
            self._end(run, TaskState.FAILED, f"{run.req.name}: {why}", out)
            return
        if not run.commands:  # commands naming variables the preconditions bound
            run.binding = {**bound, **run.binding}
            run.commands = ground_commands(run.action.commands, run.binding)
        if run.target is None and run.partner is None:  # a target bound by the preconditions (fix: the surface)
            run.target = bound.get(run.action.target)
        self.active = run
        run.state = TaskState.RUNNING
        if run.target is not None and run.target != self.robot:
            look = self._cmd(K.LOOK_AT, run.req.task_id, target=run.target)
            run.sent[K.LOOK_AT.value] = look.command_id
            out.commands.append(look)
        run.index = 0
        if run.commands[0].kind != "joint":
            self._send(run, out)

    def _send(self, run: TaskRun, out: Outputs) -> None:
        """Send the task's current command (``run.index``)."""
        gc = run.commands[run.index]
        kind = K(gc.kind)
        kw: dict = {}
        if gc.target is not None:
            if kind is K.REACH:
                shoulder = self._shoulder()
                grasp = run.index + 1 < len(run.commands) and run.commands[run.index + 1].kind == "grasp"
                # above a container's mouth to put something in it; on the object itself to grasp it (a mould);
                # a held object is put down with its bottom above the surface
                held = self.robot_state.holding if self.robot_state is not None else None
                aim = self.scene.aim_point(gc.target, shoulder, held=held) if shoulder and not grasp \
                    else self.scene.position(gc.target)
                if aim is None:
                    self._fail_command(run, gc, f"the robot does not know where {gc.target} is", out)
                    return
                kw["pose"] = _pose(aim)
            else:
                kw["target"] = gc.target
        cmd = self._cmd(kind, run.req.task_id, **kw)
        run.current, run.current_kind = cmd.command_id, gc.kind
        run.sent[gc.kind] = cmd.command_id
        out.commands.append(cmd)

    def _sequence(self, run: TaskRun, out: Outputs) -> None:
        if run.current is None:
            return
        st = self.cmd_states.get(run.current)
        if st is None or st[0] in ACTIVE:
            return
        state, reason, _ = st
        gc = run.commands[run.index]
        if state is CommandState.SUCCEEDED:
            self._next(run, out)
        elif state is CommandState.FAILED:
            self._fail_command(run, gc, reason, out)
        elif state is CommandState.CANCELLED:
            self._end(run, TaskState.CANCELLED, f"{gc.kind} was cancelled ({reason})", out)
            self.active = None

    def _next(self, run: TaskRun, out: Outputs) -> None:
        run.index += 1
        run.current = None
        if run.index >= len(run.commands):
            posts = logic.postconditions(run.action, run.binding)
            run.postconditions = [Triple(subject=str(s), predicate=str(p), value=v) for s, p, v in posts]
            self._end(run, TaskState.SUCCEEDED, "", out)
            self.active = None
        elif run.commands[run.index].kind != "joint":
            self._send(run, out)

    def _fail_command(self, run: TaskRun, gc: GroundCommand, reason: str, out: Outputs) -> None:
        run.failure_facts = list(gc.failure_facts)
        self._end(run, TaskState.FAILED, f"{gc.kind} {gc.target or ''}".strip() + f" failed: {reason}", out)
        self.active = None

    def _joint(self, run: TaskRun, out: Outputs) -> None:
        if run.handover is None:
            look, _ = self._state_of(run, K.LOOK_AT.value)
            if look in ACTIVE or (look is None and K.LOOK_AT.value in run.sent):
                return  # the head first finds the partner: the planner starts from what the robot sees
            direction = ROBOT_TO_HUMAN if run.binding.get("$agent") == self.robot else HUMAN_TO_ROBOT
            try:
                if self.planners is None:
                    raise LookupError("no collaborative planners are configured")
                planner = self.planners(run.req.name, direction)
            except LookupError as exc:
                self._end(run, TaskState.FAILED, f"no collaborative planner for {run.req.name} ({direction}): {exc}", out)
                self.active = None
                return
            obj = run.binding.get("$object", "")
            run.handover = Handover(run.req.task_id, direction, run.partner or "", obj, planner, self.settings,
                                    robot=self.robot, arm_reach=self.arm_reach)
        h = run.handover
        facts = {p: str(v) for (s, p), v in self.facts.items() if s == h.partner}
        step = h.step(self.t, self.robot_state, self.scene, facts, lambda kind: self._state_of(run, kind))
        for kind, kw in step.commands:
            cmd = self._cmd(kind, run.req.task_id, **kw)
            run.sent[kind.value] = cmd.command_id
            if kind in MOTIONS:
                run.current, run.current_kind = cmd.command_id, kind.value
            out.commands.append(cmd)
        out.utterances += step.utterances
        if step.done is TaskState.SUCCEEDED:
            self._next(run, out)
        elif step.done is not None:
            self._end(run, step.done, step.reason, out)
            self.active = None

    def _state_of(self, run: TaskRun, kind: str) -> tuple[CommandState | None, str]:
        cid = run.sent.get(kind)
        st = self.cmd_states.get(cid) if cid else None
        return (st[0], st[1]) if st else (None, "")

    # -- safety --------------------------------------------------------------------------------------
    def _shoulder(self):
        st = self.robot_state
        if st is None or st.shoulder is None:
            return None
        p = st.shoulder.position
        return (p.x, p.y, p.z)

    def _moving(self) -> bool:
        run = self.active
        if run is None or run.current is None or run.current_kind not in {k.value for k in MOTIONS}:
            return False
        st = self.cmd_states.get(run.current)
        return st is None or st[0] in ACTIVE

    def closest_human(self) -> tuple[float, str]:
        """(clearance in metres, 'human.part') of the human part nearest the robot's arm."""
        st = self.robot_state
        shoulder = self._shoulder()
        if st is None or shoulder is None:
            return float("inf"), ""
        hand = (st.hand.position.x, st.hand.position.y, st.hand.position.z)
        partner = self.active.partner if self.active is not None else None
        best = (float("inf"), "")
        for h in self.scene.humans.values():
            if not h.present:
                continue
            d, part = clearance(shoulder, hand, h, skip_hand=h.id == partner)
            if d < best[0]:
                best = (d, f"{h.id}.{part}")
        return best

    def _withdrawing(self) -> bool:
        """The running motion takes the arm back toward the body (a retract, a handover's wait pose)."""
        run = self.active
        if run is None or run.current is None:
            return False
        if run.current_kind == K.RETRACT.value:
            return True
        return run.handover is not None and run.handover.pending == "wait_pose" and run.current_kind == K.REACH.value

    def _safety(self, out: Outputs) -> None:
        d, _ = self.closest_human()
        if "safety" not in self.paused_by:
            if self._moving() and not self._withdrawing() and d < self.settings.safety_distance:
                self.paused_by.add("safety")
        elif d > self.settings.safety_distance + SAFETY_MARGIN or self._withdrawing():
            self.paused_by.discard("safety")
        self._sync_pause(out)

    def _sync_pause(self, out: Outputs) -> None:
        want = bool(self.paused_by)
        if want != self.robot_paused and not self.stopped:
            out.commands.append(self._cmd(K.PAUSE if want else K.RESUME, self.active.req.task_id if self.active else None))
            self.robot_paused = want

    # -- status ----------------------------------------------------------------------------------------
    def _cmd(self, kind: RobotCommandKind, task_id: str | None, **kw) -> RobotCommand:
        self._n += 1
        cid = f"{task_id or 'executor'}.{self._n}"
        return RobotCommand(command_id=cid, kind=kind, task_id=task_id, **kw)

    def _end(self, run: TaskRun, state: TaskState, reason: str, out: Outputs) -> None:
        run.state, run.reason = state, reason
        out.statuses.append(self._status(run))

    def _progress(self, run: TaskRun) -> float:
        if run.state is TaskState.SUCCEEDED:
            return 1.0
        n = len(run.commands)
        if run.index < 0 or n == 0:
            return 0.0
        frac = 0.0
        if run.current is not None and run.current in self.cmd_states:
            frac = self.cmd_states[run.current][2]
        return max(0.0, min(1.0, (run.index + frac) / n))

    def _status(self, run: TaskRun) -> TaskStatus:
        state = run.state
        if state is TaskState.RUNNING and self.paused_by:
            state = TaskState.PAUSED
        h = run.handover
        return TaskStatus(
            task_id=run.req.task_id, name=run.req.name, state=state, progress=self._progress(run), reason=run.reason,
            postconditions=run.postconditions, failure_facts=run.failure_facts, agents=list(run.req.agents),
            parameters=dict(run.req.parameters), command=run.current_kind,
            paused_by=sorted(self.paused_by) if run.state is TaskState.RUNNING else [],
            sub_action=h.sub_action if h else None, commitment=dict(h.commitment) if h else {},
            observed=dict(h.observed) if h else {}, observation=dict(h.observation) if h else {},
            question_id=h.open_question if h else None,
        )

    def _status_of(self, req: TaskRequest, state: TaskState, reason: str) -> TaskStatus:
        return TaskStatus(task_id=req.task_id, name=req.name, state=state, reason=reason, agents=list(req.agents),
                          parameters=dict(req.parameters))
