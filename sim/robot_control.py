"""The robot's primitive commands (``robot/commands``) and their progress (``robot/state``).

One motion command (base and arm) runs at a time; a new motion command preempts the running
one (which is reported ``cancelled``). ``look_at`` moves the head, which runs beside the base and
arm (the task executor looks at a task's target while the arm moves, 7.3): it preempts only an
earlier ``look_at``. ``pause`` suspends the motion where it is and ``resume`` continues it;
``stop`` has priority over everything: it cancels the running command and every queued one at
once, and the robot refuses motion commands until ``resume``. ``set_speed`` scales every speed,
or with ``speed_mps`` sets the base speed in m/s (the guide's speeds, 12.5.3). A new ``move_to``
while the base moves starts from its current speed.
Each command reports ``accepted`` / ``running`` / ``succeeded`` or ``failed`` with a reason
(for example out of reach), and a progress in [0, 1].

Handover mechanics (7.5): a ``release`` passes the held object to a human only when that
human's hand touches it (pybullet contact); otherwise it drops onto what is below. A ``grasp``
closes on an object within 10 cm of the gripper, also one a human holds out (a human -> robot
handover). ``robot/state`` lists in ``touching`` what touches the gripper or the object it holds:
the pressure the gripper senses.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import dataclass
from typing import TYPE_CHECKING

from schemas.base import Pose, Quat, Vec3
from schemas.enums import CommandState, RobotCommandKind
from schemas.robot import RobotCommand, RobotState

from .agents import Robot
from .geometry import dist2, dist3, quat_from_euler, wrap
from .state import SimError

if TYPE_CHECKING:
    from .core import Simulator

K = RobotCommandKind
INSTANT = {K.PAUSE, K.RESUME, K.STOP, K.SET_SPEED}
GRASP_DISTANCE = 0.10
"""Metres between the gripper and an object's centre for a grasp to close on it."""
CONTACT_DISTANCE = 0.02
"""Metres between two pybullet bodies that count as touching (hand on an object, on the gripper)."""


@dataclass
class Running:
    cmd: RobotCommand
    motion: Iterator[None]
    state: CommandState = CommandState.RUNNING
    progress: float = 0.0
    reason: str = ""
    start: float = 0.0
    """look_at: the head's angle to its target when the command started."""


def yaw_of(q: Quat) -> float:
    return math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z))


def pose(p, yaw: float = 0.0, quat=None) -> Pose:
    q = quat or quat_from_euler(0, 0, yaw)
    return Pose(position=Vec3(x=p[0], y=p[1], z=p[2]), orientation=Quat(x=q[0], y=q[1], z=q[2], w=q[3]))


class RobotController:
    """Runs robot commands on the kinematic :class:`~sim.agents.Robot` of a simulator."""

    def __init__(self, sim: "Simulator", robot: Robot) -> None:
        self.sim = sim
        self.robot = robot
        self.queue: list[RobotCommand] = []
        self.current: Running | None = None
        self.last: Running | None = None
        self.head: Running | None = None
        self.head_point = None
        self.reports: list[RobotState] = []
        self.grasp_fails = set(sim.scenario.faults.grasp_fails)
        self.velocity = 0.0
        """Measured base speed (m/s) over the last tick."""

    def submit(self, cmd: RobotCommand) -> None:
        self.queue.append(cmd)

    # -- per tick ---------------------------------------------------------------------------
    def step(self) -> list[RobotState]:
        """Apply queued commands (stop first), advance the running one; return state reports."""
        self.reports = []
        queued, self.queue = self.queue, []
        stops = [c for c in queued if c.kind is K.STOP]
        for c in stops:
            self._stop(c)
        for c in queued:
            if c.kind is not K.STOP:
                self._accept(c)
        r = self.robot
        before = r.xy
        if self.current is not None and not r.paused:
            try:
                next(self.current.motion)
                self.current.progress = max(self.current.progress, min(1.0, getattr(r, "progress", 0.0)))
            except StopIteration:
                self._finish(CommandState.SUCCEEDED, "")
            except SimError as exc:
                self._finish(CommandState.FAILED, str(exc))
            except Exception as exc:  # a bug must fail the command, not the simulator
                self._finish(CommandState.FAILED, f"internal error: {type(exc).__name__}: {exc}")
        self._head()
        r.follow_rest()
        self.velocity = dist2(before, r.xy) / self.sim.dt
        self.reports.append(self.state())
        return self.reports

    def _report(self, cmd: RobotCommand, st: CommandState, reason: str = "", progress: float = 0.0) -> None:
        self.reports.append(self.state(cmd=cmd, command_state=st, reason=reason, progress=progress))

    def _finish(self, st: CommandState, reason: str) -> None:
        assert self.current is not None
        cur = self.current
        cur.state, cur.reason = st, reason
        if st is CommandState.SUCCEEDED:
            cur.progress = 1.0
        self.last, self.current = cur, None

    def _head(self) -> None:
        """Turn the head toward its target (it tracks a moving one); a running look_at succeeds when aligned."""
        r = self.robot
        point = self.head_point
        if r.head_target is not None and self.sim.state.known(r.head_target):
            point = self.sim.state.point_of(r.head_target)
        if point is None or r.paused:
            return
        left = r.update_head_target(point, self.sim.dt)
        h = self.head
        if h is not None and h.state is CommandState.RUNNING:
            h.progress = max(h.progress, min(1.0, 1 - left / max(h.start, 1e-6)))
            if left < 0.02:
                h.state, h.progress = CommandState.SUCCEEDED, 1.0
                self._report(h.cmd, CommandState.SUCCEEDED, "", 1.0)

    def _look_at(self, c: RobotCommand) -> None:
        r = self.robot
        if r.stopped:
            self._report(c, CommandState.FAILED, "the robot is stopped; send resume first")
            return
        try:
            point = self._target_point(c)
        except SimError as exc:
            self._report(c, CommandState.FAILED, str(exc))
            return
        if self.head is not None and self.head.state is CommandState.RUNNING:
            self.head.state = CommandState.CANCELLED
            self._report(self.head.cmd, CommandState.CANCELLED, f"preempted by {c.command_id}", self.head.progress)
        r.head_target = c.target
        self.head_point = None if c.target else point
        self.head = Running(c, iter(()), start=r.update_head_target(point, 0.0))
        self._report(c, CommandState.ACCEPTED)

    def touching(self) -> list[str]:
        """Agents whose hand touches the gripper or the object it holds: the pressure a gripper senses
        when a human grabs what it holds, or puts something in it (7.5). A body brushing past is not."""
        r = self.robot
        scene = self.sim.scene
        parts = [f"{h.id}.right_hand" for h in self.sim.humans.values() if h.present]
        found = set(scene.touching(f"{r.id}.hand", parts, CONTACT_DISTANCE))
        if r.holding is not None and r.holding in scene.bodies:
            found |= set(scene.touching(r.holding, parts, CONTACT_DISTANCE))
        return sorted({p.split(".", 1)[0] for p in found})

    def _stop(self, c: RobotCommand) -> None:
        if self.head is not None and self.head.state is CommandState.RUNNING:
            self.head.state = CommandState.CANCELLED
            self._report(self.head.cmd, CommandState.CANCELLED, f"stopped by {c.command_id}", self.head.progress)
        if self.current is not None:
            cur = self.current
            self._finish(CommandState.CANCELLED, f"stopped by {c.command_id}")
            self._report(cur.cmd, CommandState.CANCELLED, cur.reason, cur.progress)
        self.robot.stopped = True
        self.robot.paused = False
        self.last = Running(c, iter(()), CommandState.SUCCEEDED, 1.0)
        self._report(c, CommandState.SUCCEEDED, "", 1.0)

    def _accept(self, c: RobotCommand) -> None:
        r = self.robot
        if c.kind is K.PAUSE:
            r.paused = True
            self._report(c, CommandState.SUCCEEDED, "", 1.0)
            return
        if c.kind is K.RESUME:
            r.paused = False
            r.stopped = False
            self._report(c, CommandState.SUCCEEDED, "", 1.0)
            return
        if c.kind is K.SET_SPEED:
            if c.speed is not None and c.speed_mps is not None:
                self._report(c, CommandState.FAILED, "set_speed takes speed (a scale) or speed_mps (m/s), not both")
                return
            if c.speed is None and c.speed_mps is None:
                self._report(c, CommandState.FAILED, "set_speed needs speed (0 < speed <= 2) or speed_mps (m/s)")
                return
            if c.speed_mps is not None:
                r.walk_speed = c.speed_mps
            else:
                r.speed_scale = c.speed
            self._report(c, CommandState.SUCCEEDED, "", 1.0)
            return
        if c.kind is K.LOOK_AT:
            self._look_at(c)
            return
        if r.stopped:
            self._report(c, CommandState.FAILED, "the robot is stopped; send resume first")
            return
        try:
            motion = self._motion(c)
        except SimError as exc:
            self._report(c, CommandState.FAILED, str(exc))
            return
        except Exception as exc:
            self._report(c, CommandState.FAILED, f"internal error: {type(exc).__name__}: {exc}")
            return
        if self.current is not None:
            cur = self.current
            self._finish(CommandState.CANCELLED, f"preempted by {c.command_id}")
            self._report(cur.cmd, CommandState.CANCELLED, cur.reason, cur.progress)
        r.progress = 0.0
        self.current = Running(c, motion)
        self._report(c, CommandState.ACCEPTED)

    def state(self, *, cmd: RobotCommand | None = None, command_state: CommandState | None = None,
              reason: str = "", progress: float | None = None) -> RobotState:
        r = self.robot
        run = self.current or self.last
        if cmd is None and run is not None:
            cmd, command_state, reason, progress = run.cmd, run.state, run.reason, run.progress
        if command_state is CommandState.RUNNING and r.paused:
            command_state = CommandState.PAUSED
        head = self.head
        return RobotState(
            base=pose((r.x, r.y, 0.0), r.yaw), hand=pose(r.hand, r.yaw),
            head_target=r.head_target, holding=r.holding,
            command_id=cmd.command_id if cmd else None, command_kind=cmd.kind if cmd else None,
            command_state=command_state, progress=float(min(1.0, max(0.0, progress or 0.0))), reason=reason,
            paused=r.paused, stopped=r.stopped, speed=r.speed_scale,
            shoulder=pose(r.shoulder(), r.yaw), touching=self.touching(),
            head_command_id=head.cmd.command_id if head else None, head_command_state=head.state if head else None,
            speed_mps=round(r.walk_speed * r.speed_scale, 4), velocity_mps=round(self.velocity, 4),
        )

    # -- motions ----------------------------------------------------------------------------
    def _target_point(self, c: RobotCommand):
        st = self.sim.state
        if c.target is not None:
            if not st.known(c.target):
                raise SimError(f"unknown target '{c.target}'")
            return st.point_of(c.target)
        if c.pose is not None:
            p = c.pose.position
            return (p.x, p.y, p.z)
        raise SimError(f"{c.kind.value} needs a target or a pose")

    def _motion(self, c: RobotCommand) -> Iterator[None]:
        r = self.robot
        st = self.sim.state
        dt = self.sim.dt
        if c.kind is K.MOVE_TO:
            if c.target is not None:
                if not st.known(c.target):
                    raise SimError(f"unknown target '{c.target}'")
                goal, face = st.approach(r, c.target, reach=c.target not in st.locations, inside=c.target in st.locations)
            elif c.pose is not None:
                goal, face = (c.pose.position.x, c.pose.position.y), yaw_of(c.pose.orientation)
            else:
                raise SimError("move_to needs a target or a pose")
            return self._move(goal, face)
        if c.kind is K.REACH:
            point = self._target_point(c)
            d = dist3(r.shoulder(), point)
            if d > r.reach + 0.02:
                raise SimError(f"out of reach: {c.target or 'the pose'} is {d:.2f} m from the shoulder, reach {r.reach:.2f} m")
            return self._hand(point)
        if c.kind is K.GRASP:
            return self._grasp(c)
        if c.kind is K.RELEASE:
            if r.holding is None:
                raise SimError("the gripper holds nothing")
            if c.target is not None and not st.holds(r.id, c.target):
                raise SimError(f"the gripper does not hold {c.target}")
            return self._release(c.target)
        if c.kind is K.HANDOVER:
            if c.target is not None:
                if c.target not in st.agents:
                    raise SimError(f"handover target '{c.target}' is not an agent")
                other = st.agents[c.target]
                s = r.shoulder()
                o = other.shoulder()
                d = dist2(s, o)
                k = min(0.5, (r.reach * 0.85) / max(d, 1e-6))
                point = (s[0] + (o[0] - s[0]) * k, s[1] + (o[1] - s[1]) * k, 1.0)
            else:
                point = r.local(0.6, -0.1, 1.0)
            return self._hand(point)
        if c.kind is K.RETRACT:
            return self._retract()
        raise SimError(f"unsupported command {c.kind.value}")

    def _move(self, goal, face: float) -> Iterator[None]:
        r = self.robot
        path = self.sim.state.path(r, goal)
        total_turn = abs(wrap(face - r.yaw)) + 1e-6
        yield from r.walk(path, self.sim.dt, v0=self.velocity)
        r.progress = 0.95
        start = abs(wrap(face - r.yaw))
        for _ in r.turn_to(face, self.sim.dt):
            r.progress = 0.95 + 0.05 * (1 - abs(wrap(face - r.yaw)) / max(start, total_turn))
            yield

    def _hand(self, point) -> Iterator[None]:
        yield from self.robot.move_hand(point, self.sim.dt)

    def _retract(self) -> Iterator[None]:
        yield from self.robot.retract(self.sim.dt)

    def _grasp(self, c: RobotCommand) -> Iterator[None]:
        r = self.robot
        st = self.sim.state
        if c.target is not None and st.holds(r.id, c.target):
            raise SimError(f"the gripper already holds {c.target}")
        if c.target is not None:
            if c.target not in st.objects:
                raise SimError(f"'{c.target}' is not a movable object")
            cand = c.target
        else:
            near = sorted((st.holder_distance(r, o), o) for o in st.objects if not st.holds(r.id, o))
            cand = near[0][1] if near else None
        if cand is None or st.holder_distance(r, cand) > GRASP_DISTANCE:
            d = st.holder_distance(r, cand) if cand else float("inf")
            raise SimError(f"nothing to grasp: {cand or 'no object'} is {d:.2f} m from the gripper (max {GRASP_DISTANCE:.2f} m); reach it first")
        obj = st.objects[cand]
        if obj.relation == "in" and obj.parent and not st.open.get(obj.parent, True):
            raise SimError(f"{cand} is inside {obj.parent}, which is closed")
        yield from r.wait(0.5, self.sim.dt)
        if cand in self.grasp_fails:
            raise SimError(f"nothing to grasp: the gripper closed on nothing ({cand} slipped)")
        st.attach(cand, r)
        r.hand_free = False

    def _release(self, target: str | None = None) -> Iterator[None]:
        """Let go of ``target`` (default: the object in the grip); it passes to a human whose hand
        touches it, else it lands on what is below."""
        r = self.robot
        st = self.sim.state
        yield from r.wait(0.3, self.sim.dt)
        oid = target or r.holding
        assert oid is not None
        scene = self.sim.scene
        for h in st.humans.values():
            if h.present and scene.touching(f"{h.id}.right_hand", [oid], CONTACT_DISTANCE):
                st.attach(oid, h)
                return
        st.drop(oid)
