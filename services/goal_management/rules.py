"""Goal rules of the robot observer (2.3): proactive utterances and help goals (4.3.1, 4.3.2).

* A divergent-belief warning becomes one ``warning`` utterance addressed to the human, the same
  text being said at most once per human (the robot warns when the divergence matters, 4.3.1,
  not at every tick).
* An intention selected by the thresholds of 4.2.4 for ``help_after`` consecutive estimates
  becomes a help goal (4.3.2): a :class:`GoalRequest` from ``goal_management`` whose beneficiary is
  the human, named by the intention's ``help_goal`` (default: the intention's name).
* When the selected intention changes (4.5) the previous help goal is cancelled and the new one
  requested; a goal cancelled from the tablet, or ended (achieved, failed, rejected), is not
  requested again until the intention changes.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from schemas.base import Message
from schemas.domain import Domain
from schemas.enums import GoalState, UiCommandKind
from schemas.goals import GoalRequest, GoalStatus
from schemas.intentions import DivergentBeliefWarning, IntentionEstimate
from schemas.speech import Utterance
from schemas.ui import UiCommand


@dataclass
class HelpState:
    """What goal management knows of one human: the selected intention and its help goal."""

    intention: str | None = None
    streak: int = 0
    goal_id: str | None = None
    suppressed: str | None = None


@dataclass
class GoalManager:
    """The goal rules; each ``on_*`` returns the messages to publish."""

    domain: Domain
    said: set[tuple[str, str]] = field(default_factory=set)
    humans: dict[str, HelpState] = field(default_factory=dict)
    goals: dict[str, GoalStatus] = field(default_factory=dict)
    counter: int = 0

    def state(self) -> dict:
        """What goal management keeps across a restart, JSON-able (issue 18.2): what it said
        ("said once"), each human's selected intention, streak and help goal, the goals it knows
        and its goal counter (ids are never reused)."""
        return {"said": sorted([h, t] for h, t in self.said),
                "humans": {h: [st.intention, st.streak, st.goal_id, st.suppressed] for h, st in self.humans.items()},
                "goals": {g: st.model_dump(mode="json", exclude={"header"}) for g, st in self.goals.items()},
                "counter": self.counter}

    def restore(self, state: dict) -> None:
        self.said = {(h, t) for h, t in state.get("said", [])}
        self.humans = {h: HelpState(*v) for h, v in state.get("humans", {}).items()}
        self.goals = {g: GoalStatus.model_validate(v) for g, v in state.get("goals", {}).items()}
        self.counter = int(state.get("counter", 0))

    def on_warning(self, w: DivergentBeliefWarning) -> list[Utterance]:
        text = w.text.strip() or "there might be a problem with what you are doing"
        key = (w.human, text)
        if key in self.said:
            return []
        self.said.add(key)
        return [Utterance(text=f"{w.human.capitalize()}, {text}", addressee=w.human, kind="warning")]

    def on_estimate(self, e: IntentionEstimate) -> list[Message]:
        st = self.humans.setdefault(e.human, HelpState())
        current = e.most_likely_intention if e.intention_selected else None
        if current is not None and current not in self.domain.intentions:
            current = None  # a plan intention (9.7.1, a MAMDP model instance) is the shared plan itself: no help goal
        out: list[Message] = []
        if current != st.intention:
            if st.goal_id is not None and current is not None:
                out.append(self._status(st.goal_id, GoalState.CANCELLED,
                                        f"{e.human}'s intention changed from {st.intention} to {current} (4.5)"))
                st.goal_id = None
            if current is not None:
                st.intention, st.streak = current, 0
                st.suppressed = None if st.suppressed != current else st.suppressed
        if current is None:
            return out
        st.streak += 1
        if st.goal_id is None and st.suppressed != current and st.streak >= self.domain.recognition.help_after:
            out.append(self._request(e.human, current))
            st.goal_id = out[-1].goal_id
        return out

    def _request(self, human: str, intention: str) -> GoalRequest:
        spec = self.domain.intentions.get(intention)
        name = (spec.help_goal if spec and spec.help_goal else intention)
        params = {k: (human if v == "$human" else v) for k, v in (spec.help_parameters if spec else {}).items()}
        self.counter += 1
        gid = f"help-{human}-{intention}-{self.counter}".replace("_", "-")
        self.goals[gid] = GoalStatus(goal_id=gid, name=name, state=GoalState.RECEIVED, reason=f"help {human} ({intention})")
        return GoalRequest(goal_id=gid, name=name, parameters=params, requester="goal_management",
                           beneficiary=human, priority=10)

    def _status(self, gid: str, state: GoalState, reason: str) -> GoalStatus:
        old = self.goals.get(gid)
        st = GoalStatus(goal_id=gid, name=old.name if old else gid, state=state, reason=reason)
        self.goals[gid] = st
        return st

    def on_ui(self, cmd: UiCommand) -> list[Message]:
        if cmd.kind is not UiCommandKind.CANCEL_GOAL or cmd.goal_id not in self.goals:
            return []
        for st in self.humans.values():
            if st.goal_id == cmd.goal_id:
                st.suppressed, st.goal_id = st.intention, None
        return [self._status(cmd.goal_id, GoalState.CANCELLED, f"cancelled from the tablet by {cmd.user or 'a user'}")]

    def on_status(self, status: GoalStatus) -> None:
        if status.goal_id in self.goals:
            self.goals[status.goal_id] = status
            if status.state in (GoalState.ACHIEVED, GoalState.FAILED, GoalState.REJECTED, GoalState.CANCELLED):
                for st in self.humans.values():
                    if st.goal_id == status.goal_id:
                        # ended: nothing to cancel when his intention changes; not asked again for it
                        st.goal_id, st.suppressed = None, st.intention
