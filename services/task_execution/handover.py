"""A joint action run with a collaborative planner (7.4): the handover of 7.5, both directions.

Each tick the executor gives the planner the observed variables ``S_o`` and the observations
``O`` of 7.5 and carries out the high-level action it returns, adapted to the situation:

* ``continue`` — while ``task_advancement`` is not ``touching``, extend the arm toward the human
  and re-aim it when he moves more than ``follow_distance`` (7.1: "change this position if the
  human is moving"); for a human -> robot handover, reach for the object once it is within the
  arm's reach. When ``touching``: release the object (robot -> human) or grasp it (human -> robot).
  The timer stops.
* ``wait`` — retract the hand to an intermediate pose and start the timer (``handover_timer``
  seconds; ``timer`` is ``expired`` after it).
* ``engage`` — ask the human whether he still wants the handover, a question with an id that the
  tablet (``ui`` answer) or the human's speech (``yes`` / ``no``) answers; the timer restarts. A
  ``no`` abandons; ``max_questions`` unanswered questions abandon too.
* ``abandon`` — succeeded when ``task_advancement`` is ``completed``; otherwise failed, with the
  reason (the belief over the commitment, or the human out of range).

``task_advancement``: ``not_started`` until the arm first extends, then ``started``;
``touching`` while the gripper (or the object it holds) senses the human (``RobotState.touching``);
``completed`` when the object is in the receiver's hand. ``human_distance`` and the observations
are the facts situation assessment computes relative to the robot
(:mod:`services.situation_assessment.robot_relative`).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Protocol

from schemas.base import Pose, Quat, Vec3
from schemas.domain import ExecutionSettings
from schemas.enums import CommandState, RobotCommandKind, TaskState
from schemas.robot import RobotState
from schemas.speech import Utterance

from .geometry import SceneView

K = RobotCommandKind
OBSERVED = ("task_advancement", "timer", "human_distance")
OBSERVATIONS = ("human_arm", "human_orientation", "human_distance_variation")
FACT_OF = {"human_distance": "humanDistance", "human_arm": "humanArm", "human_orientation": "humanOrientation",
           "human_distance_variation": "humanDistanceVariation"}
"""The world/facts predicate situation assessment gives each variable of 7.5 in."""
DEFAULTS = {"human_distance": "out_of_range", "human_arm": "unknown", "human_orientation": "unknown",
            "human_distance_variation": "unknown"}
ROBOT_TO_HUMAN = "robot_to_human"
HUMAN_TO_ROBOT = "human_to_robot"
YES = ("yes", "sure", "ok", "okay", "yeah")
NO = ("no", "nope", "not")


class Planner(Protocol):
    """What the executor needs of a collaborative planner (``reasoning.momdp.CollaborativePlanner``):
    ``reset`` starts the joint action and returns the first decision, ``update`` takes one step."""

    def reset(self, observed: dict[str, str], belief: Any = None) -> Any: ...

    def update(self, observed: dict[str, str], observation: dict[str, str]) -> Any: ...


def decision_parts(decision: Any) -> tuple[str, dict[str, float], float | None]:
    """(action, belief over human_commitment, value) of a planner's decision; for a macro action,
    the primitive one (``sub_action``)."""
    action = getattr(decision, "sub_action", None) or getattr(decision, "action", None)
    if action is None and isinstance(decision, dict):
        action = decision.get("action")
    marginals = getattr(decision, "marginals", None) or {}
    belief = marginals.get("human_commitment") or getattr(decision, "belief", None)
    if belief is None and isinstance(decision, dict):
        belief = decision.get("belief")
    value = getattr(decision, "value", None)
    if value is None and isinstance(decision, dict):
        value = decision.get("value")
    if isinstance(belief, dict) and "human_commitment" in belief and isinstance(belief["human_commitment"], dict):
        belief = belief["human_commitment"]
    return str(getattr(action, "value", action)), {str(k): float(v) for k, v in dict(belief or {}).items()}, \
        (float(value) if value is not None else None)


def answer_meaning(text: str) -> bool | None:
    """True for a yes, False for a no, None when the text is neither."""
    words = [w.strip(".,!?;:") for w in text.lower().split()]
    if any(w in NO for w in words):
        return False
    if any(w in YES for w in words):
        return True
    return None


@dataclass
class Step:
    """What one tick of the joint action produced."""

    commands: list[tuple[RobotCommandKind, dict]] = field(default_factory=list)
    utterances: list[Utterance] = field(default_factory=list)
    done: TaskState | None = None
    reason: str = ""


class Handover:
    """One handover between the robot and ``partner`` of ``obj`` (see module docstring)."""

    def __init__(self, task_id: str, direction: str, partner: str, obj: str, planner: Planner,
                 settings: ExecutionSettings, robot: str = "robot", arm_reach: float = 0.85) -> None:
        self.task_id = task_id
        self.direction = direction
        self.partner = partner
        self.obj = obj
        self.planner = planner
        self.settings = settings
        self.robot = robot
        self.arm_reach = arm_reach
        self.started = False
        self.timer_start: float | None = None
        self.questions = 0
        self.open_question: str | None = None
        self.answered: bool | None = None
        self.last_extend: tuple[str, tuple[float, float, float]] | None = None
        self.pending: str | None = None
        """The command kind this behaviour waits on ('release', 'grasp', 'wait_pose'), if any."""
        self.sub_action: str | None = None
        self.commitment: dict[str, float] = {}
        self.value: float | None = None
        self.observed: dict[str, str] = {}
        self.observation: dict[str, str] = {}
        self.reset_done = False
        self.ended_ok = False

    # -- variables of 7.5 ----------------------------------------------------------------------
    def advancement(self, state: RobotState | None, scene: SceneView) -> str:
        if self.direction == ROBOT_TO_HUMAN:
            done = scene.held_by.get(self.obj) == self.partner and (state is None or state.holding != self.obj)
        else:
            done = state is not None and state.holding == self.obj
        if done:
            return "completed"
        if state is not None and self.partner in state.touching:
            return "touching"
        return "started" if self.started else "not_started"

    def timer(self, t: float) -> str:
        if self.timer_start is not None and t - self.timer_start >= self.settings.handover_timer - 1e-9:
            return "expired"
        return "not_expired"

    def variables(self, t: float, state: RobotState | None, scene: SceneView, facts: dict[str, str]) \
            -> tuple[dict[str, str], dict[str, str]]:
        observed = {"task_advancement": self.advancement(state, scene), "timer": self.timer(t),
                    "human_distance": facts.get(FACT_OF["human_distance"], DEFAULTS["human_distance"])}
        if observed["human_distance"] == "out_of_range":
            observation = {k: "unknown" for k in OBSERVATIONS}
        else:
            observation = {k: facts.get(FACT_OF[k], DEFAULTS[k]) for k in OBSERVATIONS}
        return observed, observation

    # -- answers -----------------------------------------------------------------------------------
    def answer(self, question_id: str | None, text: str) -> None:
        """An answer from the tablet (question_id given) or the partner's speech (None)."""
        if self.open_question is None or (question_id is not None and question_id != self.open_question):
            return
        meaning = answer_meaning(text)
        if meaning is not None:
            self.answered = meaning
            self.open_question = None

    # -- the tick ----------------------------------------------------------------------------------
    def step(self, t: float, state: RobotState | None, scene: SceneView, facts: dict[str, str],
             command_state: Callable[[str], tuple[CommandState | None, str]]) -> Step:
        out = Step()
        observed, observation = self.variables(t, state, scene, facts)
        try:
            if not self.reset_done:
                decision = self.planner.reset(observed)
                self.reset_done = True
            else:
                decision = self.planner.update(observed, observation)
        except ValueError as exc:
            out.commands.append((K.RETRACT, {}))
            out.done, out.reason = TaskState.FAILED, f"the collaborative planner refused the step: {exc}"
            return out
        action, belief, value = decision_parts(decision)
        self.sub_action, self.commitment, self.value = action, belief, value
        self.observed, self.observation = observed, observation
        if self.answered is False:
            return self._abandon(out, observed, f"{self.partner} answered that he no longer wants the handover")
        if self.pending in ("release", "grasp"):
            st, why = command_state(self.pending)
            if st in (CommandState.ACCEPTED, CommandState.RUNNING, CommandState.PAUSED, None):
                if action == "continue" and observed["task_advancement"] in ("touching", "completed"):
                    return out  # a release / grasp under way: let it finish
            else:
                self.last_extend = None if st is CommandState.FAILED else self.last_extend
            self.pending = None  # done, failed, or preempted by what the planner now chooses
        if action == "continue":
            self.timer_start = None
            self.answered = None
            self._continue(out, observed["task_advancement"], state, scene)
        elif action == "wait":
            if self.timer_start is None:
                self.timer_start = t
            if self.pending != "wait_pose":
                out.commands.append((K.REACH, {"pose": self._intermediate(state)}))
                self.pending = "wait_pose"
                self.last_extend = None
        elif action == "engage":
            if self.open_question is not None and self.questions >= self.settings.max_questions:
                return self._abandon(out, observed, f"{self.partner} did not answer {self.questions} question(s)")
            self.questions += 1
            self.open_question = f"{self.task_id}_q{self.questions}"
            what = (f"Do you still want to take the {self.obj}?" if self.direction == ROBOT_TO_HUMAN
                    else f"Do you still want to give me the {self.obj}?")
            out.utterances.append(Utterance(text=what, addressee=self.partner, kind="question",
                                            question_id=self.open_question, options=["yes", "no"]))
            self.timer_start = t
        elif action == "abandon":
            return self._abandon(out, observed, "")
        else:
            out.done, out.reason = TaskState.FAILED, f"the collaborative planner chose '{action}', not an action of 7.4"
        return out

    def _continue(self, out: Step, advancement: str, state: RobotState | None, scene: SceneView) -> None:
        if advancement == "completed":
            return
        if self.pending == "wait_pose":
            self.pending = None
        if advancement == "touching":
            if self.direction == ROBOT_TO_HUMAN and state is not None and state.holding == self.obj:
                out.commands.append((K.RELEASE, {"target": self.obj}))
                self.pending = "release"
            elif self.direction == HUMAN_TO_ROBOT and (state is None or state.holding != self.obj):
                out.commands.append((K.GRASP, {"target": self.obj}))
                self.pending = "grasp"
            return
        aim = self._aim(state, scene)
        if aim is None:
            return
        kind, where = aim
        if self.last_extend is None or self.last_extend[0] != kind or \
                math.dist(self.last_extend[1], where) > self.settings.follow_distance:
            if kind == "handover":
                out.commands.append((K.HANDOVER, {"target": self.partner}))
            else:
                out.commands.append((K.REACH, {"pose": _pose(where)}))
            self.last_extend = (kind, where)
            self.started = True

    def _aim(self, state: RobotState | None, scene: SceneView) -> tuple[str, tuple[float, float, float]] | None:
        """('reach', object) when a human holds the object out within the arm's reach, else
        ('handover', the partner's position) to extend the arm toward him."""
        if self.direction == HUMAN_TO_ROBOT and state is not None and state.shoulder is not None:
            p = scene.positions.get(self.obj)
            s = state.shoulder.position
            if p is not None and scene.held_by.get(self.obj) == self.partner and \
                    math.dist(p, (s.x, s.y, s.z)) <= self.arm_reach:
                return "reach", p
        human = scene.humans.get(self.partner)
        where = (human.body if human is not None and human.body is not None else scene.positions.get(self.partner))
        return ("handover", where) if where is not None else None

    def _intermediate(self, state: RobotState | None) -> Pose:
        """Halfway between the hand's rest pose and an extended arm, in front of the robot."""
        if state is None:
            return Pose()
        b = state.base
        yaw = math.atan2(2 * (b.orientation.w * b.orientation.z + b.orientation.x * b.orientation.y),
                         1 - 2 * (b.orientation.y ** 2 + b.orientation.z ** 2))
        fwd, left, z = 0.38, -0.15, 0.9
        x = b.position.x + math.cos(yaw) * fwd - math.sin(yaw) * left
        y = b.position.y + math.sin(yaw) * fwd + math.cos(yaw) * left
        return _pose((x, y, z))

    def _abandon(self, out: Step, observed: dict[str, str], why: str) -> Step:
        out.commands.append((K.RETRACT, {}))
        if observed["task_advancement"] == "completed":
            out.done, out.reason = TaskState.SUCCEEDED, ""
            self.ended_ok = True
            return out
        if not why:
            if observed["human_distance"] == "out_of_range":
                why = f"{self.partner} is out of range"
            else:
                p = self.commitment.get("not_interested")
                why = f"{self.partner} is not interested any more" + (f" (P(not_interested) = {p:.2f})" if p is not None else "")
        out.done, out.reason = TaskState.FAILED, f"handover abandoned: {why}"
        return out


def _pose(p) -> Pose:
    return Pose(position=Vec3(x=float(p[0]), y=float(p[1]), z=float(p[2])), orientation=Quat())
