"""The simulator core: a scenario in pybullet, advanced one tick at a time, with no bus.

It stands in for the robot, the humans and perception (thesis 3.3, 5.2.2.1): every tick it
yields the poses of every entity and body part (an :class:`~schemas.perception.EntityFrame`),
the events of the tick (touch, speech, labels, contexts), the ground-truth actions the timeline
completed and the robot's state. Tick ``k`` is at time ``k * dt``; tick 0 is the initial scene.
Everything is a function of the scenario, the seed and the robot commands received, so the
same inputs give the same stream in any process.

Timeline steps that act as the rest of the system would (``goal``, ``task``, ``ui``) put their
request in the tick's :attr:`TickOutput.requests`; what ``wait_until`` steps wait on comes in
through :meth:`Simulator.hear` (robot utterances, task and goal status).
"""

from __future__ import annotations

import logging
import math
import random
from dataclasses import dataclass, field

from reasoning import logic
from schemas.actions import DetectedAction, Triple
from schemas.base import Message
from schemas.base import Pose, Quat
from schemas.base import Vec3 as V3
from schemas.enums import EntityKind, EventKind
from schemas.facts import Value
from schemas.perception import EntityFrame, EntityState, PerceptionEvent
from schemas.robot import RobotCommand, RobotState

from .agents import Human, Robot
from .geometry import quat_from_euler
from .loader import LoadedScenario
from .robot_control import RobotController
from .scene import Scene
from .state import SimError, WorldState
from .timeline import StepRun, Timeline

log = logging.getLogger("sim")

PHYSICAL = frozenset({"isAt", "isOn", "isIn", "isInRoom", "hasObject", "isOpen"})
"""Predicates the simulator realises by moving things; others set entity attributes."""
TOUCH_DISTANCE = 0.01


@dataclass
class TickOutput:
    """What one tick produced, in publication order (data first, the clock last)."""

    tick: int
    time: float
    finished: bool
    frame: EntityFrame
    events: list[PerceptionEvent] = field(default_factory=list)
    actions: list[DetectedAction] = field(default_factory=list)
    robot_states: list[RobotState] = field(default_factory=list)
    problems: list[str] = field(default_factory=list)
    requests: list[tuple[str, Message]] = field(default_factory=list)
    """(key template, message) the timeline's goal / task / ui steps publish this tick."""


@dataclass
class Heard:
    """The messages of the rest of the system a scripted human reacts to, stamped."""

    utterances: list[tuple[float, Message]] = field(default_factory=list)
    tasks: dict[str, tuple[float, Message]] = field(default_factory=dict)
    goals: dict[str, tuple[float, Message]] = field(default_factory=dict)
    plan: tuple[float, Message] | None = None
    """The latest ``plans/current`` (for ``follow_plan`` steps)."""

    def add(self, template: str, msg: Message, stamp: float) -> None:
        if template == "speech":
            self.utterances.append((stamp, msg))
        elif template == "tasks/status/{task}":
            self.tasks[msg.task_id] = (stamp, msg)  # type: ignore[attr-defined]
        elif template == "goals/status":
            self.goals[msg.goal_id] = (stamp, msg)  # type: ignore[attr-defined]
        elif template == "plans/current":
            self.plan = (stamp, msg)

    def last_question(self) -> str | None:
        """The id of the robot's latest question, if it asked one."""
        for _, u in reversed(self.utterances):
            if getattr(u, "question_id", None):
                return u.question_id  # type: ignore[attr-defined]
        return None



def constructed(cls, fields: dict):
    """``cls.model_construct(**fields)`` for ``fields`` that give every field of ``cls`` in order
    (no validation, as ``model_construct``), without its per-field loop over defaults and
    aliases: the perception frame builds five models per entity per tick (issue 19)."""
    m = cls.__new__(cls)
    _set = object.__setattr__
    _set(m, "__dict__", fields)
    _set(m, "__pydantic_fields_set__", set(fields))
    _set(m, "__pydantic_extra__", None)
    _set(m, "__pydantic_private__", None)
    return m

class Simulator:
    """One scenario, stepped by :meth:`step`; robot commands go in through :meth:`command`."""

    def __init__(self, loaded: LoadedScenario, *, seed: int | None = None, rate_hz: float | None = None,
                 pose_noise: float | None = None) -> None:
        self.loaded = loaded
        sc = loaded.scenario
        self.scenario = sc
        self.domain = loaded.domain
        self.seed = sc.seed if seed is None else seed
        self.dt = 1.0 / (rate_hz or sc.rate_hz)
        self.noise = sc.pose_noise if pose_noise is None else pose_noise
        self.rng = random.Random(self.seed)
        self.n_ticks = int(math.floor(sc.duration / self.dt + 1e-9)) + 1
        self.tick = 0
        self.time = 0.0
        self.scene = Scene(loaded.world)
        self.robot = Robot(sc.agents.robot)
        if sc.faults.arm_reach is not None:
            self.robot.reach = sc.faults.arm_reach  # the real arm; situation assessment believes agents.robot
        self.untracked = dict(sc.faults.untracked)
        self.heard: Heard = Heard()
        self.humans = {h.id: Human(h) for h in sc.agents.humans}
        for h in self.humans.values():
            if not h.present:
                h.x, h.y = self._outside_point(h)
        self._add_parts()
        try:
            self.state = WorldState(loaded.world, self.scene, self.humans, self.robot)
        except SimError as exc:
            raise ValueError(f"{loaded.path}: {exc}") from None
        self.controller = RobotController(self, self.robot)
        self.timeline = Timeline(self, sc.timeline)
        self._events: list[PerceptionEvent] = []
        self._actions: list[DetectedAction] = []
        self._problems: list[str] = []
        self._requests: list[tuple[str, Message]] = []
        self._touching: set[tuple[str, str]] = set()
        self._prev: dict[str, tuple[float, float, float]] = {}
        self._sync_parts()
        self.state.resolve()

    # -- construction -----------------------------------------------------------------------
    def _outside_point(self, h: Human) -> tuple[float, float]:
        rooms = self.loaded.world.rooms
        if not rooms:
            return (h.x - 50.0, h.y)
        room = rooms[0]
        poly = room.polygon
        cx, cy = sum(p[0] for p in poly) / len(poly), sum(p[1] for p in poly) / len(poly)
        door = room.door or poly[0]
        dx, dy = door[0] - cx, door[1] - cy
        n = math.hypot(dx, dy) or 1.0
        return (door[0] + dx / n * 1.5, door[1] + dy / n * 1.5)

    def _add_parts(self) -> None:
        for h in self.humans.values():
            self.scene.add_agent_part(f"{h.id}.body", "capsule", (0.2, max(0.2, h.height * 0.6)))
            self.scene.add_agent_part(f"{h.id}.head", "sphere", (0.1,))
            self.scene.add_agent_part(f"{h.id}.right_hand", "sphere", (0.045,))
        r = self.robot
        big = r.spec.model == "pr2_like"
        self.scene.add_agent_part(f"{r.id}.body", "box", (0.33, 0.33, 0.6) if big else (0.25, 0.25, 0.5))
        self.scene.add_agent_part(f"{r.id}.head", "sphere", (0.12,))
        self.scene.add_agent_part(f"{r.id}.hand", "box", (0.04, 0.05, 0.03))

    def _sync_parts(self) -> None:
        for h in self.humans.values():
            self.scene.set_pose(f"{h.id}.body", h.torso(), h.yaw)
            self.scene.set_pose(f"{h.id}.head", h.head_position(), quat=h.head_quat())
            self.scene.set_pose(f"{h.id}.right_hand", h.hand, h.yaw)
        r = self.robot
        big = r.spec.model == "pr2_like"
        self.scene.set_pose(f"{r.id}.body", (r.x, r.y, 0.6 if big else 0.5), r.yaw)
        self.scene.set_pose(f"{r.id}.head", r.head_position(), quat=r.head_quat())
        self.scene.set_pose(f"{r.id}.hand", r.hand, r.yaw)

    # -- inputs -----------------------------------------------------------------------------
    def command(self, cmd: RobotCommand) -> None:
        """Queue a robot command; it takes effect at the next tick (``stop`` before any other)."""
        self.controller.submit(cmd)

    def hear(self, template: str, msg: Message, stamp: float) -> None:
        """What a scripted human can react to (``wait_until``): ``speech``, ``tasks/status/{task}``,
        ``goals/status``. Call it before the next :meth:`step`.

        A robot task that succeeded has done, in the world, what its non-geometric postconditions say
        (the robot kneaded the dough, set the oven's timer): they become entity attributes, as for a
        human's timeline action (the motions realise the geometric ones)."""
        self.heard.add(template, msg, stamp)
        if template == "tasks/status/{task}" and getattr(msg, "state", None) is not None \
                and msg.state.value == "succeeded":  # type: ignore[attr-defined]
            for t in getattr(msg, "postconditions", ()):
                if t.predicate not in PHYSICAL and ":" not in t.predicate and \
                        self.state.attribute_holder(t.subject) is not None:
                    self._set_attribute(t.subject, t.predicate, t.value)

    def request(self, template: str, msg: Message) -> None:
        """A timeline step publishes ``msg`` on ``template`` this tick (goal, task and ui steps)."""
        self._requests.append((template, msg))

    # -- called by the timeline and the controller ------------------------------------------
    def problem(self, text: str) -> None:
        log.warning("%s", text)
        self._problems.append(text)

    def event(self, kind: str, **fields) -> None:
        self._events.append(PerceptionEvent(kind=EventKind(kind), **fields))

    def touch(self, agent: str, target: str) -> None:
        """A hand touched ``target`` (reported once per contact)."""
        key = (agent, target)
        if key not in self._touching:
            self._touching.add(key)
            self.event("touch", agent=agent, target=target)

    def tell_action(self, run: StepRun, action_name: str, t: float) -> None:
        """Publish a completed timeline action as ground truth, postconditions grounded (3.2.1)."""
        step = run.step
        action = self.domain.actions[action_name]
        agent = self.state.agents[step.agent]
        binding = self._binding(run, action_name, agent)
        target_name = action.target[1:]
        posts: list[Triple] = []
        try:
            ground = logic.postconditions(action, {f"${k}": v for k, v in binding.items()})
        except KeyError as exc:
            self.problem(f"timeline[{run.index}] ({step.agent} {step.do}): action '{action_name}' needs parameter "
                         f"{exc.args[0]}; give it with parameters: {{...}}")
            ground = []
        for s, p, v in ground:
            posts.append(Triple(subject=str(s), predicate=str(p), value=v))
            if p not in PHYSICAL and self.state.attribute_holder(str(s)) is not None:
                self._set_attribute(str(s), str(p), v)
        observers = self._observers(agent)
        self._actions.append(DetectedAction(
            action_id=f"gt-{run.index}", agent=agent.id, action=action_name, target=binding.get(target_name),
            parameters={k: str(v) for k, v in binding.items()}, postconditions=posts, confidence=1.0,
            ground_truth=True, started=run.started, ended=t, observers=observers,
        ))

    def _set_attribute(self, entity: str, predicate: str, value: Value) -> None:
        entity = self.state.attribute_holder(entity) or entity  # a location: its furniture's attribute
        if entity in self.state.objects:
            self.state.objects[entity].attributes[predicate] = value
        else:
            self.state.attributes.setdefault(entity, {})[predicate] = value

    def _binding(self, run: StepRun, action_name: str, agent) -> dict[str, str]:
        step = run.step
        action = self.domain.actions[action_name]
        b: dict[str, str] = {"agent": agent.id}
        b.update({k: v for k, v in run.binding.items() if v})
        b.update(step.parameters)
        target_name = action.target[1:]
        used = set(b.values())
        for name, typ in action.parameters.items():
            if name in b:
                continue
            if name == target_name and (step.target or step.object):
                b[name] = step.target or step.object  # type: ignore[assignment]
            elif typ == "location":
                loc = step.target if step.target in self.state.locations else self.state.location_of(agent.xy)
                if loc:
                    b[name] = loc
            elif typ == "room":
                room = self.state.room_of(agent.xy) or getattr(agent, "last_room", None)
                if room:
                    b[name] = room
            else:
                for cand in (step.object, agent.holding, step.target, run.binding.get("container")):
                    if cand and cand not in used:
                        b[name] = cand
                        break
            if name in b:
                used.add(b[name])
        # A variable the preconditions bind to where the actor stands ([$agent, isAt, $surface] of the
        # brackets domain's fix) is the place he is at: the postconditions name it.
        where: dict[str, str] = {}
        named = {action.target[1:]} | {t[1:] for post in action.postconditions for t in post
                                       if isinstance(t, str) and t.startswith("$")}
        for cond in action.preconditions:
            if isinstance(cond, list) and len(cond) == 3 and cond[1] == "isAt" and isinstance(cond[0], str) \
                    and b.get(cond[0].lstrip("$")) == agent.id and isinstance(cond[2], str) \
                    and cond[2].startswith("$") and cond[2][1:] not in b and cond[2][1:] in named:
                loc = self.state.location_of(agent.xy)
                if loc:
                    where[cond[2][1:]] = loc
        return {**{k: v for k, v in b.items() if k in action.parameters}, **where}

    def _observers(self, actor) -> list[str]:
        room = self.state.room_of(actor.xy) or getattr(actor, "last_room", None)
        out = []
        for a in [self.robot, *self.humans.values()]:
            if isinstance(a, Human) and not a.present:
                continue
            if a is actor or self.state.room_of(a.xy) == room:
                out.append(a.id)
        return sorted(out)

    # -- stepping ---------------------------------------------------------------------------
    @property
    def finished(self) -> bool:
        return self.tick >= self.n_ticks

    def step(self) -> TickOutput:
        """Produce tick ``self.tick`` (advancing time by ``dt`` after tick 0)."""
        k = self.tick
        self.time = k * self.dt
        self._events, self._actions, self._problems, self._requests = [], [], [], []
        robot_states: list[RobotState]
        if k > 0:
            if k < self.n_ticks:
                self.timeline.advance(self.time)
            robot_states = self.controller.step()
            for h in self.humans.values():
                look = None
                if h.look_target is not None and self.state.known(h.look_target):
                    look = self.state.point_of(h.look_target)
                h.update_head(look, self.dt)
                h.follow_rest()
            self.state.resolve()
            self._sync_parts()
            self._detect_touch()
        else:
            robot_states = [self.controller.state()]
        frame = self._frame(k)
        out = TickOutput(tick=k, time=self.time, finished=(k == self.n_ticks - 1), frame=frame, events=self._events,
                         actions=self._actions, robot_states=robot_states, problems=self._problems,
                         requests=self._requests)
        self.tick += 1
        return out

    def _detect_touch(self) -> None:
        """Touch events of the robot's gripper (pybullet contacts), once per contact."""
        rid = self.robot.id
        cands = list(self.state.objects) + list(self.state.furniture) + [f"{h}.body" for h in self.humans] \
            + [f"{h}.right_hand" for h in self.humans]
        now = set(self.scene.touching(f"{rid}.hand", cands, TOUCH_DISTANCE))
        for c in sorted(now):
            target = c.split(".", 1)[0]
            self.touch(rid, target)
        touched = {c.split(".", 1)[0] for c in now}
        self._touching = {(a, t) for a, t in self._touching if a != rid or t in touched}
        for h in self.humans.values():
            near = {t for a, t in self._touching if a == h.id}
            if near:
                still = set(self.scene.touching(f"{h.id}.right_hand", sorted(near), 0.05))
                self._touching = {(a, t) for a, t in self._touching if a != h.id or t in still}

    # -- perception -------------------------------------------------------------------------
    def _noisy(self, p) -> tuple[float, float, float]:
        if self.noise <= 0:
            return (float(p[0]), float(p[1]), float(p[2]))
        g = self.rng.gauss
        return (p[0] + g(0, self.noise), p[1] + g(0, self.noise), p[2] + g(0, self.noise))

    def _entry(self, eid: str, kind: EntityKind, p, yaw: float = 0.0, quat=None, **extra) -> EntityState:
        """One entry of the frame. Built with :func:`constructed`: every field is produced here."""
        prev = self._prev.get(eid)
        p = (float(p[0]), float(p[1]), float(p[2]))
        vel = (0.0, 0.0, 0.0) if prev is None or self.tick == 0 else tuple((a - b) / self.dt for a, b in zip(p, prev))
        self._prev[eid] = p
        x, y, z = self._noisy(p)
        q = quat or quat_from_euler(0.0, 0.0, yaw)
        pose_ = constructed(Pose, {"position": constructed(V3, {"x": x, "y": y, "z": z}),
                                   "orientation": constructed(Quat, {"x": q[0], "y": q[1], "z": q[2], "w": q[3]})})
        return constructed(EntityState, {
            "header": None, "id": eid, "kind": kind, "pose": pose_, "parent": extra.get("parent"),
            "part": extra.get("part"), "velocity": constructed(V3, {"x": vel[0], "y": vel[1], "z": vel[2]}),
            "attributes": extra.get("attributes", {}), "held_by": extra.get("held_by")})

    def _frame(self, k: int) -> EntityFrame:
        ents: list[EntityState] = []
        r = self.robot
        P = EntityKind.BODY_PART
        ents.append(self._entry(r.id, EntityKind.ROBOT, (r.x, r.y, 0.0), r.yaw, attributes={"present": True}))
        ents.append(self._entry(f"{r.id}.head", P, r.head_position(), quat=r.head_quat(), parent=r.id, part="head"))
        ents.append(self._entry(f"{r.id}.hand", P, r.hand, r.yaw, parent=r.id, part="hand"))
        for h in self.humans.values():
            if not h.tracked:
                continue  # out of the tracker (a vanish step); published again under h.track_id
            hid = h.track_id
            ents.append(self._entry(hid, EntityKind.HUMAN, (h.x, h.y, 0.0), h.yaw, attributes={"present": h.present}))
            ents.append(self._entry(f"{hid}.body", P, h.torso(), h.yaw, parent=hid, part="body"))
            ents.append(self._entry(f"{hid}.head", P, h.head_position(), quat=h.head_quat(), parent=hid, part="head"))
            ents.append(self._entry(f"{hid}.right_hand", P, h.hand, h.yaw, parent=hid, part="right_hand"))
        st = self.state
        for f in self.loaded.world.furniture:
            attrs = dict(st.attributes.get(f.id, {}))
            if f.id in st.open:
                attrs["isOpen"] = st.open[f.id]
            b = self.scene.bodies[f.id]
            ents.append(self._entry(f.id, EntityKind.FURNITURE, b.position, b.yaw, attributes=attrs))
        for o in self.loaded.world.objects:
            lost = self.untracked.get(o.id)
            if lost is not None and self.time + 1e-9 >= lost:
                continue  # faults.untracked: the perception no longer recognises it (7.2.1)
            s = st.objects[o.id]
            attrs = dict(s.attributes)
            if o.id in st.open:
                attrs["isOpen"] = st.open[o.id]
            held = s.parent if s.relation == "held" else None
            ents.append(self._entry(o.id, EntityKind.OBJECT, s.position, s.yaw, attributes=attrs, held_by=held))
        return EntityFrame.model_construct(header=None, tick=k, entities=ents)

    def run(self) -> list[TickOutput]:
        """Every tick of the scenario (no robot commands): for tests and benchmarks."""
        out = []
        while not self.finished:
            out.append(self.step())
        return out

    def close(self) -> None:
        self.scene.close()

    def __enter__(self) -> "Simulator":
        return self

    def __exit__(self, *exc) -> None:
        self.close()


__all__ = ["Simulator", "TickOutput"]
