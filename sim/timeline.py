"""The scenario timeline: what each human does, turned into smooth motion and told events.

Steps of one human run in order; ``at`` delays a start. Steps without an agent (``label``,
``set_context``) happen once every step written before them has finished (and not before
``at``), so a label names the moment a sequence of activities is over. Manipulation steps walk
to a spot from which the target is within reach first. A step with ``action:`` (or the natural
domain action of take / place / put_in / open / close / leave / come_back) tells the action
as ground truth when it completes, its postconditions grounded with :mod:`reasoning.logic` (3.2.1).

Steps that act as the rest of the system would publish a request (``goal``: a ``GoalRequest`` as
the tablet sends it; ``task``: a ``TaskRequest`` as plan management sends it; ``ui``: a tablet
command); ``wait_until`` waits for a condition (:mod:`sim.conditions`), so that a scripted human
reacts to the robot. They may have an agent (then they run in that agent's order) or not.

Step kinds are dispatched to ``_do_KIND`` methods (``_do_walk_to``, ...): a new kind is a new
method (and an entry of ``schemas.scenario.StepKind``).
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import dataclass, field
from enum import Enum
from typing import TYPE_CHECKING

from schemas.enums import UiCommandKind
from schemas.goals import GoalRequest
from schemas.scenario import SYSTEM_STEPS, Step
from schemas.tasks import TaskRequest
from schemas.ui import UiCommand

from . import crowd, plan_follower
from .agents import Human
from .conditions import holds
from .geometry import dist2, dist3, yaw_to
from .state import SimError

if TYPE_CHECKING:
    from .core import Simulator

NATURAL_ACTION = {
    "take": "take", "place": "place", "put_in": "put_in", "open": "open", "close": "close",
    "leave": "leave", "come_back": "enter",
}
"""Domain action a step kind performs when the step names none."""
HANDOVER_DISTANCE = 1.25
"""Metres between the shoulders of a human and the robot in a handover: the two arms meet halfway
(0.62 m each, within both reaches) and the human's body stays clear of the robot's arm."""


class StepState(Enum):
    """Lifecycle of a timeline step."""

    PENDING = "pending"
    """Waiting for its agent's previous step, for ``at``, or (agentless) for every earlier step."""
    RUNNING = "running"
    """Its motion is being played."""
    DONE = "done"
    """Completed."""
    FAILED = "failed"
    """Could not be done; a problem was reported."""


@dataclass
class StepRun:
    index: int
    step: Step
    state: StepState = StepState.PENDING
    motion: Iterator[None] | None = None
    started: float | None = None
    ended: float | None = None
    binding: dict[str, str] = field(default_factory=dict)
    error: str = ""


class Timeline:
    """Plays the steps of a scenario on a :class:`~sim.core.Simulator`."""

    def __init__(self, sim: "Simulator", steps: list[Step]) -> None:
        self.sim = sim
        self.runs = [StepRun(i, s) for i, s in enumerate(steps)]
        self.by_agent: dict[str | None, list[StepRun]] = {}
        for r in self.runs:
            if r.step.do not in crowd.TRACKER_STEPS:
                self.by_agent.setdefault(r.step.agent, []).append(r)

    @property
    def finished(self) -> bool:
        return all(r.state in (StepState.DONE, StepState.FAILED) for r in self.runs)

    def advance(self, t: float) -> None:
        """Start what may start at time ``t`` and advance every running step by one tick."""
        for i, run in enumerate(self.runs):
            if run.state is not StepState.PENDING:
                continue
            if run.step.at is not None and t + 1e-9 < run.step.at:
                continue
            if run.step.do in crowd.TRACKER_STEPS:  # a tracker event runs beside the agent's steps
                self._start(run, t)
                continue
            if run.step.agent is None:
                if all(r.state in (StepState.DONE, StepState.FAILED) for r in self.runs[:i]):
                    self._start(run, t)
                continue
            queue = self.by_agent[run.step.agent]
            k = queue.index(run)
            if k == 0 or queue[k - 1].state in (StepState.DONE, StepState.FAILED):
                self._start(run, t)
        for run in self.runs:
            if run.state is StepState.RUNNING:
                self._tick(run, t)

    def _start(self, run: StepRun, t: float) -> None:
        run.state = StepState.RUNNING
        run.started = t
        try:
            run.motion = self._motion(run)
        except SimError as exc:
            self._fail(run, t, str(exc))
        except Exception as exc:
            self._fail(run, t, f"internal error: {type(exc).__name__}: {exc}")

    def _tick(self, run: StepRun, t: float) -> None:
        assert run.motion is not None
        try:
            next(run.motion)
        except StopIteration:
            run.state = StepState.DONE
            run.ended = t
            self._completed(run, t)
        except SimError as exc:
            self._fail(run, t, str(exc))
        except Exception as exc:  # a bug must fail the step, not the simulator
            self._fail(run, t, f"internal error: {type(exc).__name__}: {exc}")

    def _fail(self, run: StepRun, t: float, reason: str) -> None:
        run.state = StepState.FAILED
        run.ended = t
        run.error = reason
        who = f"{run.step.agent} " if run.step.agent else ""
        self.sim.problem(f"timeline[{run.index}] ({who}{run.step.do}) failed at t={t:.2f}s: {reason}")

    def _completed(self, run: StepRun, t: float) -> None:
        step = run.step
        action = step.action or NATURAL_ACTION.get(step.do)
        if action is None or step.agent is None or action not in self.sim.domain.actions:
            return
        self.sim.tell_action(run, action, t)

    # -- step kinds -------------------------------------------------------------------------
    def _motion(self, run: StepRun) -> Iterator[None]:
        step = run.step
        sim = self.sim
        if step.do == "label":
            sim.event("label", label=step.label)
            return iter(())
        if step.do == "set_context":
            for name, value in (step.context or {}).items():
                sim.event("context", name=name, value=value)
            return iter(())
        if step.do in SYSTEM_STEPS:
            getattr(self, f"_do_{step.do}")(run)
            return iter(())
        if step.do == "wait_until":
            return self._do_wait_until(run)
        assert step.agent is not None
        agent = sim.state.agents[step.agent]
        if isinstance(agent, Human) and not agent.present and step.do not in ("come_back", "wait", "label"):
            raise SimError(f"{agent.id} is outside the rooms; add a come_back step first")
        target = step.target or step.object
        for ref in (step.target, step.object):
            if ref is not None and not sim.state.known(ref):
                raise SimError(f"unknown entity '{ref}'")
        if step.do in crowd.CROWD_STEPS:
            return crowd.motion(self, run, agent)
        if step.do in plan_follower.PLAN_STEPS:
            return plan_follower.motion(self, run, agent)
        fn = getattr(self, f"_do_{step.do}")
        return fn(run, agent, target)

    def _walk_near(self, agent, target: str, *, reach: bool = True, inside: bool = False) -> Iterator[None]:
        dt = self.sim.dt
        goal, face = self.sim.state.approach(agent, target, reach=reach, inside=inside)
        if dist2(goal, agent.xy) > 0.02:
            agent.look_target = None
            yield from agent.walk(self.sim.state.path(agent, goal), dt)
        yield from agent.turn_to(face, dt)

    def _do_walk_to(self, run, agent, target) -> Iterator[None]:
        reach = target not in self.sim.state.locations
        yield from self._walk_near(agent, target, reach=reach)

    def _do_turn_to(self, run, agent, target) -> Iterator[None]:
        p = self.sim.state.point_of(target)
        yield from agent.turn_to(yaw_to(agent.xy, p), self.sim.dt)

    def _do_look_at(self, run, agent, target) -> Iterator[None]:
        dt = self.sim.dt
        p = self.sim.state.point_of(target)
        if abs(math.remainder(yaw_to(agent.xy, p) - agent.yaw, 2 * math.pi)) > 1.2:
            yield from agent.turn_to(yaw_to(agent.xy, p), dt)
        agent.look_target = target
        yield from agent.wait(run.step.duration if run.step.duration is not None else 0.6, dt)

    def _do_reach(self, run, agent, target) -> Iterator[None]:
        yield from self._walk_near(agent, target)
        p = self.sim.state.point_of(target)
        if not agent.can_reach(p, 0.1):  # a moving target (a robot's hand): walk up to where it is now
            yield from self._walk_near(agent, target)
            p = self.sim.state.point_of(target)
        if not agent.can_reach(p, 0.1):
            raise SimError(f"{target} is out of {agent.id}'s reach")
        agent.look_target = target
        yield from agent.move_hand(p, self.sim.dt)

    def _do_retract(self, run, agent, target) -> Iterator[None]:
        yield from agent.retract(self.sim.dt)

    def _do_take(self, run, agent, target) -> Iterator[None]:
        st = self.sim.state
        oid = run.step.object or run.step.target
        if oid not in st.objects:
            raise SimError(f"'{oid}' is not a movable object")
        obj = st.objects[oid]
        if obj.relation == "in" and obj.parent is not None and not st.open.get(obj.parent, True):
            raise SimError(f"{oid} is inside {obj.parent}, which is closed")
        run.binding["location"] = st.entity_location(oid) or ""
        if obj.relation == "in" and obj.parent:
            run.binding["container"] = obj.parent
        if obj.relation == "held" and obj.parent == self.sim.robot.id:
            yield from self._take_from_robot(run, agent, oid)
            return
        yield from self._walk_near(agent, oid)
        run.binding["location"] = st.location_of(agent.xy) or run.binding["location"]
        agent.look_target = oid
        yield from agent.move_hand(st.point_of(oid), self.sim.dt)
        if not agent.can_reach(st.point_of(oid), 0.1):
            raise SimError(f"{oid} is out of {agent.id}'s reach")
        holder = obj.parent if obj.relation == "held" else None
        if holder is not None:
            run.binding["giver"] = holder
        st.attach(oid, agent)
        self.sim.touch(agent.id, oid)
        yield from agent.retract(self.sim.dt)
        agent.look_target = None

    def _track_hand(self, agent, point) -> None:
        """One tick of the hand moving toward ``point`` (a moving target) at the hand's peak speed."""
        step = agent.hand_speed * self.sim.dt * agent.speed_scale
        d = dist3(agent.hand, point)
        agent.hand_free = False
        if d <= step:
            agent.hand = tuple(point)
        else:
            agent.hand = tuple(a + (b - a) * step / d for a, b in zip(agent.hand, point))

    def _take_from_robot(self, run, agent, oid: str) -> Iterator[None]:
        """A robot -> human handover from the human's side (7.5): walk until the object the robot
        holds out is within reach, put the hand on it and keep it there; the object passes only when
        the robot releases it while the hand touches it. Fails after ``duration`` (default 10 s)."""
        st, robot, dt = self.sim.state, self.sim.robot, self.sim.dt
        run.binding["giver"] = robot.id
        yield from self._walk_within(agent, robot.shoulder(), HANDOVER_DISTANCE)
        agent.look_target = oid
        limit = run.step.duration if run.step.duration is not None else 10.0
        waited = 0.0
        while True:
            obj = st.objects[oid]
            if not (obj.relation == "held" and obj.parent == robot.id):
                break
            p = st.point_of(oid)
            if agent.can_reach(p, 0.05):
                self._track_hand(agent, p)
            if waited >= limit - 1e-9:
                raise SimError(f"{robot.id} did not let go of {oid} within {limit:g} s")
            yield
            waited += dt
        obj = st.objects[oid]
        if obj.parent != agent.id:
            raise SimError(f"{oid} did not come to {agent.id}'s hand (it is {obj.relation} {obj.parent or 'the floor'})")
        self.sim.touch(agent.id, oid)
        yield from agent.retract(dt)
        agent.look_target = None

    def _walk_within(self, agent, point, distance: float) -> Iterator[None]:
        """Walk toward ``point`` (around furniture) until the agent's shoulder is about ``distance``
        metres from it, then face it."""
        dt = self.sim.dt
        d = dist2(agent.shoulder(), point)
        if abs(d - distance) > 0.1:
            c = dist2(agent.xy, point) or 1e-6
            k = (c - distance) / c
            goal = (agent.xy[0] + (point[0] - agent.xy[0]) * k, agent.xy[1] + (point[1] - agent.xy[1]) * k)
            agent.look_target = None
            yield from agent.walk(self.sim.state.path(agent, goal), dt)
        yield from agent.turn_to(yaw_to(agent.xy, point), dt)

    def _give_to_robot(self, run, agent) -> Iterator[None]:
        """A human -> robot handover (7.5): walk up to the robot, hold the object out between the two
        and keep it there; the object goes into the gripper when the robot grasps it. Fails after
        ``duration`` (default 15 s) or when the human holds nothing."""
        st, robot, dt = self.sim.state, self.sim.robot, self.sim.dt
        oid = agent.holding
        if oid is None:
            raise SimError(f"{agent.id} holds nothing to give")
        run.binding.update(object=oid, receiver=robot.id)
        yield from self._walk_within(agent, robot.shoulder(), HANDOVER_DISTANCE)
        s, r = agent.shoulder(), robot.shoulder()
        out = ((s[0] + r[0]) / 2, (s[1] + r[1]) / 2, 1.0)
        agent.look_target = robot.id
        yield from agent.move_hand(out, dt)
        limit = run.step.duration if run.step.duration is not None else 15.0
        waited = 0.0
        while st.objects[oid].parent == agent.id:
            if waited >= limit - 1e-9:
                raise SimError(f"{robot.id} did not take {oid} from {agent.id}'s hand within {limit:g} s")
            yield
            waited += dt
        if st.objects[oid].parent != robot.id:
            raise SimError(f"{oid} left {agent.id}'s hand but not into the gripper")
        yield from agent.retract(dt)
        agent.look_target = None

    def _do_place(self, run, agent, target) -> Iterator[None]:
        st = self.sim.state
        oid = run.step.object
        if oid is None:
            oid = agent.holding
        if oid is None or not st.holds(agent.id, oid):
            raise SimError(f"{agent.id} does not hold {oid or 'anything'}")
        where = run.step.target
        if where is None:
            raise SimError("place needs a target (a surface or a location)")
        support = where
        if where in st.locations:
            loc = st.locations[where]
            support = loc.furniture if loc.furniture in st.furniture else None
        if support is not None and support not in st.furniture and support not in st.objects:
            raise SimError(f"cannot place on '{support}'")
        yield from self._walk_near(agent, support or where, reach=support is not None)
        radius = st._radius(oid)
        hz = st.half_height(oid)
        if support is None:
            loc = st.locations[where]
            spot = st.free_spot(None, agent.xy, radius, oid, around=(loc.position[0], loc.position[1]))
            z, relation = hz, "floor"
        else:
            aim = tuple(run.step.spot) if run.step.spot is not None else agent.hand[:2]
            spot = st.free_spot(support, aim, radius, oid)
            z, relation = st._top(support) + hz, "on"
        goal = (spot[0], spot[1], z)
        if not agent.can_reach(goal, 0.15):
            raise SimError(f"the spot on {support or where} is out of {agent.id}'s reach")
        agent.look_target = support or where
        yield from agent.move_hand((goal[0], goal[1], goal[2] + 0.02), self.sim.dt)
        st.put(oid, goal, relation, support)
        run.binding.update(object=oid, location=st.location_of(goal) or where)
        yield from agent.retract(self.sim.dt)
        agent.look_target = None

    def _do_put_in(self, run, agent, target) -> Iterator[None]:
        st = self.sim.state
        oid = run.step.object or agent.holding
        container = run.step.target
        if container is None or container not in st.open:
            raise SimError(f"'{container}' is not a container")
        if oid is None or not st.holds(agent.id, oid):
            raise SimError(f"{agent.id} does not hold {oid or 'anything'}")
        yield from self._walk_near(agent, container)
        if not st.open[container]:
            raise SimError(f"{container} is closed")
        inside = st.inside_point(container, oid)
        above = (inside[0], inside[1], st._top(container) + st.half_height(oid) + 0.03)
        agent.look_target = container
        yield from agent.move_hand(above, self.sim.dt)
        yield from agent.move_hand((inside[0], inside[1], inside[2] + 0.02), self.sim.dt)
        st.put(oid, inside, "in", container)
        run.binding.update(object=oid, container=container, location=st.entity_location(container) or "")
        yield from agent.retract(self.sim.dt)
        agent.look_target = None

    def _open_close(self, run, agent, target, value: bool) -> Iterator[None]:
        st = self.sim.state
        if target not in st.open:
            raise SimError(f"'{target}' is not a container")
        spec = st.objects_spec.get(target) or st.furniture.get(target)
        if not getattr(spec, "openable", False):
            raise SimError(f"{target} cannot be opened or closed")
        yield from self._walk_near(agent, target)
        agent.look_target = target
        c = st.point_of(target)
        top = (c[0], c[1], st._top(target) + 0.02)
        yield from agent.move_hand(top, self.sim.dt)
        st.open[target] = value
        st.scene.set_open(target, value)
        self.sim.touch(agent.id, target)
        run.binding.update(container=target, location=st.entity_location(target) or "")
        yield from agent.retract(self.sim.dt)
        agent.look_target = None

    def _do_open(self, run, agent, target) -> Iterator[None]:
        return self._open_close(run, agent, target, True)

    def _do_close(self, run, agent, target) -> Iterator[None]:
        return self._open_close(run, agent, target, False)

    def _exit_points(self, agent) -> tuple[tuple[float, float], tuple[float, float], str | None]:
        """(door, outside point, room) for the room the agent is in or last was in."""
        st = self.sim.state
        room_id = st.room_of(agent.xy) or getattr(agent, "last_room", None)
        room = st.rooms.get(room_id) if room_id else (st.world.rooms[0] if st.world.rooms else None)
        if room is None:
            return agent.xy, (agent.xy[0] - 3.0, agent.xy[1]), None
        poly = room.polygon
        cx, cy = sum(p[0] for p in poly) / len(poly), sum(p[1] for p in poly) / len(poly)
        door = tuple(room.door) if room.door else min(((p[0], p[1]) for p in poly), key=lambda p: dist2(p, agent.xy))
        dx, dy = door[0] - cx, door[1] - cy
        n = math.hypot(dx, dy) or 1.0
        outside = (door[0] + dx / n * 1.5, door[1] + dy / n * 1.5)
        inside = (door[0] - dx / n * 0.6, door[1] - dy / n * 0.6)
        agent.door_inside = inside
        return inside, outside, room.id

    def _do_leave(self, run, agent, target) -> Iterator[None]:
        inside, outside, room = self._exit_points(agent)
        agent.last_room = room
        run.binding["room"] = room or ""
        agent.look_target = None
        yield from agent.walk(self.sim.state.path(agent, inside), self.sim.dt)
        yield from agent.walk([outside], self.sim.dt)
        agent.present = False

    def _do_come_back(self, run, agent, target) -> Iterator[None]:
        inside, outside, room = self._exit_points(agent)
        run.binding["room"] = room or ""
        agent.x, agent.y = outside
        agent.present = True
        yield from agent.walk([inside], self.sim.dt)
        if target is not None:
            yield from self._walk_near(agent, target, reach=target not in self.sim.state.locations)

    # -- steps that act as the rest of the system ----------------------------------------------
    def _do_goal(self, run: StepRun) -> None:
        """A goal as the tablet sends it (6.3.2)."""
        step = run.step
        self.sim.request("goals/requests", GoalRequest(
            goal_id=step.id or f"goal_{run.index}", name=step.name or "", parameters=dict(step.parameters),
            requester=step.agent or "tablet"))

    def _do_task(self, run: StepRun) -> None:
        """A task request as plan management sends it (7.3)."""
        step = run.step
        robot = self.sim.robot.id
        self.sim.request("tasks/requests", TaskRequest(
            task_id=step.id or f"task_{run.index}", name=step.name or "", agents=list(step.agents or [robot]),
            parameters=dict(step.parameters), joint=step.joint, cancel=step.cancel))

    def _do_ui(self, run: StepRun) -> None:
        """A tablet command: pause / resume / stop / answer (the last question heard by default)."""
        step = run.step
        kind = UiCommandKind(step.command)
        question = step.question_id
        if kind is UiCommandKind.ANSWER and question is None:
            question = self.sim.heard.last_question()
            if question is None:
                raise SimError("no question was asked yet to answer; give question_id")
        self.sim.request("ui/commands", UiCommand(
            command_id=f"ui_{run.index}", kind=kind, question_id=question, answer=step.answer,
            goal_id=step.id if kind is UiCommandKind.CANCEL_GOAL else None, user=step.agent))

    def _do_wait_until(self, run: StepRun) -> Iterator[None]:
        """Wait until the step's condition holds (checked every tick); fail after ``timeout`` seconds."""
        step = run.step
        assert step.until is not None and run.started is not None
        start = run.started
        waited = 0.0
        while True:
            ok, seen = holds(step.until, self.sim, start)
            if ok:
                return
            if step.timeout is not None and waited >= step.timeout - 1e-9:
                raise SimError(f"waited {step.timeout:g} s for {step.until.kind} {getattr(step.until, step.until.kind)}"
                               f" in vain: {seen}")
            yield
            waited += self.sim.dt

    def _do_say(self, run, agent, target) -> Iterator[None]:
        text = run.step.text or ""
        self.sim.event("speech", agent=agent.id, text=text, target=target)
        seconds = run.step.duration if run.step.duration is not None else max(1.0, 0.3 * len(text.split()))
        yield from agent.wait(seconds, self.sim.dt)

    def _do_wait(self, run, agent, target) -> Iterator[None]:
        yield from agent.wait(run.step.duration if run.step.duration is not None else 1.0, self.sim.dt)

    def _do_act(self, run, agent, target) -> Iterator[None]:
        """A domain action with a gesture: reach its target, then tell it (e.g. fill, drink, give)."""
        st = self.sim.state
        action = run.step.action
        if action is None:
            raise SimError("an 'act' step needs action: NAME")
        if action not in self.sim.domain.actions:
            raise SimError(f"unknown action '{action}'")
        if target is not None:
            if action == "give" and target == self.sim.robot.id:
                yield from self._give_to_robot(run, agent)
                return
            if action == "give" and target in st.humans:
                yield from self._walk_near(agent, target)
                receiver = st.humans[target]
                mid = tuple((a + b) / 2 for a, b in zip(agent.shoulder(), receiver.shoulder()))
                yield from agent.move_hand((mid[0], mid[1], 1.0), self.sim.dt)
                if agent.holding is None:
                    raise SimError(f"{agent.id} holds nothing to give")
                run.binding.update(object=agent.holding, receiver=target)
                receiver.hand = agent.hand
                st.attach(agent.holding, receiver)
                yield from agent.retract(self.sim.dt)
                return
            if action == "throw" and target in st.open:
                yield from self._do_put_in(run, agent, target)
                return
            yield from self._walk_near(agent, target)
            agent.look_target = target
            p = st.point_of(target)
            yield from agent.move_hand((p[0], p[1], p[2] + 0.05), self.sim.dt)
            self.sim.touch(agent.id, target)
            if action == "drink":
                yield from agent.move_hand(agent.head_position(), self.sim.dt)
            yield from agent.retract(self.sim.dt)
            agent.look_target = None
        else:
            yield from agent.wait(run.step.duration if run.step.duration is not None else 1.0, self.sim.dt)
