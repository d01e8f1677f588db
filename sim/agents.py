"""Kinematic agents: humans with body, head and right hand, and the robot's base, head and arm.

Motions are generators advanced once per tick (``next()``), so a timeline step or a robot
command is a sequence of primitives that always takes simulated time: walking follows a path
with a trapezoidal speed profile, turning is rate-limited, hands follow minimum-jerk curves.
Human figures default to ordinary human speeds (walking ~1 m/s, turning 2 rad/s, hands below
1 m/s peak); the robot's come from its :class:`schemas.scenario.RobotSpec`.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import dataclass, field

from schemas.scenario import HumanSpec, RobotSpec

from .geometry import HandMotion, PathFollower, Vec2, Vec3, approach_angle, quat_from_euler, wrap, yaw_to

Motion = Iterator[None]

HUMAN_TURN_RATE = 2.0
"""rad/s of a human turning in place."""
HUMAN_HEAD_RATE = 3.0
"""rad/s of a human turning the head."""
HUMAN_HAND_SPEED = 0.9
"""Peak hand speed (m/s) of a reach."""
HUMAN_ACCEL = 0.8
"""Walking acceleration (m/s^2)."""
HEAD_LIMIT = 1.3
"""How far (rad) a head turns relative to the body before the body turns too."""


@dataclass
class Agent:
    """What humans and the robot share: a base pose, a head direction and one hand."""

    id: str
    x: float
    y: float
    yaw: float
    hand: Vec3 = (0.0, 0.0, 0.0)
    holding: str | None = None
    head_yaw: float = 0.0
    """Head direction relative to the body."""
    head_pitch: float = 0.0
    look_target: str | None = None
    speed_scale: float = 1.0
    hand_free: bool = True
    """True: the hand follows the body at its rest pose; False: it stays where a motion put it."""
    radius: float = 0.25
    prev: dict[str, Vec3] = field(default_factory=dict)

    # Overridden per kind ------------------------------------------------------------------
    walk_speed: float = 1.0
    accel: float = HUMAN_ACCEL
    turn_rate: float = HUMAN_TURN_RATE
    head_rate: float = HUMAN_HEAD_RATE
    hand_speed: float = HUMAN_HAND_SPEED
    reach: float = 0.75

    @property
    def xy(self) -> Vec2:
        return (self.x, self.y)

    def head_position(self) -> Vec3:
        raise NotImplementedError

    def shoulder(self) -> Vec3:
        raise NotImplementedError

    def hand_rest(self) -> Vec3:
        raise NotImplementedError

    def local(self, fwd: float, left: float, z: float) -> Vec3:
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        return (self.x + c * fwd - s * left, self.y + s * fwd + c * left, z)

    def horizontal_reach(self, z: float) -> float:
        """How far (m, horizontally from the shoulder) the hand reaches at height ``z``."""
        dz = z - self.shoulder()[2]
        return math.sqrt(max(0.0, self.reach ** 2 - dz ** 2))

    def can_reach(self, point: Vec3, slack: float = 0.02) -> bool:
        s = self.shoulder()
        return math.hypot(point[0] - s[0], point[1] - s[1]) <= self.horizontal_reach(point[2]) + slack \
            and self.horizontal_reach(point[2]) > 0

    def gaze_yaw(self) -> float:
        return wrap(self.yaw + self.head_yaw)

    def head_quat(self):
        return quat_from_euler(0.0, self.head_pitch, self.gaze_yaw())

    # Motions ------------------------------------------------------------------------------
    def walk(self, waypoints: list[Vec2], dt: float, v0: float = 0.0) -> Motion:
        """Follow ``waypoints``, turning toward the direction of travel at the turn rate.

        ``v0``: the speed the agent already has (a new goal while walking does not restart from
        rest). ``walk_speed`` is read every tick, so an absolute speed change applies mid-walk."""
        path = PathFollower(self.xy, waypoints, self.walk_speed, self.accel)
        path.v = max(0.0, v0)
        self.hand_free = True
        self.walking_to = tuple(waypoints[-1]) if waypoints else None  # where he will stand (WorldState.approach)
        while not path.done:
            first = path.points[min(len(path.points) - 1, 1)]
            heading = yaw_to(self.xy, first) if path.s == 0 else None
            if heading is not None and abs(wrap(heading - self.yaw)) > 1.2:
                path.v = 0.0
                self.yaw = approach_angle(self.yaw, heading, self.turn_rate * dt * self.speed_scale)
                yield
                continue
            path.speed = self.walk_speed
            (x, y), h = path.step(dt, self.speed_scale)
            self.x, self.y = x, y
            if not math.isnan(h):
                self.yaw = approach_angle(self.yaw, h, self.turn_rate * dt * self.speed_scale * 1.5)
            self.progress = path.progress
            yield

    def turn_to(self, yaw: float, dt: float) -> Motion:
        while abs(wrap(yaw - self.yaw)) > 1e-3:
            self.yaw = approach_angle(self.yaw, yaw, self.turn_rate * dt * self.speed_scale)
            yield

    def move_hand(self, goal: Vec3, dt: float, speed: float | None = None) -> Motion:
        motion = HandMotion(self.hand, goal, speed or self.hand_speed)
        self.hand_free = False
        while not motion.done:
            self.hand = motion.step(dt, self.speed_scale)
            self.progress = motion.progress
            yield

    def retract(self, dt: float) -> Motion:
        motion = HandMotion(self.hand, self.hand_rest(), self.hand_speed)
        self.hand_free = False
        while not motion.done:
            motion.goal = self.hand_rest()
            self.hand = motion.step(dt, self.speed_scale)
            self.progress = motion.progress
            yield
        self.hand_free = True

    def wait(self, seconds: float, dt: float) -> Motion:
        t = 0.0
        while t < seconds - 1e-9:
            t += dt
            yield

    # Per tick -----------------------------------------------------------------------------
    def update_head(self, target_point: Vec3 | None, dt: float) -> None:
        """Turn the head toward ``target_point`` (or forward) at the head rate, within its limit."""
        hp = self.head_position()
        if target_point is None:
            want_yaw, want_pitch = 0.0, 0.0
        else:
            want_yaw = max(-HEAD_LIMIT, min(HEAD_LIMIT, wrap(yaw_to(hp, target_point) - self.yaw)))
            horiz = math.hypot(target_point[0] - hp[0], target_point[1] - hp[1])
            want_pitch = -math.atan2(target_point[2] - hp[2], max(horiz, 1e-6))
        step = self.head_rate * dt
        self.head_yaw = approach_angle(self.head_yaw, want_yaw, step)
        self.head_pitch = approach_angle(self.head_pitch, want_pitch, step)

    def follow_rest(self) -> None:
        if self.hand_free:
            self.hand = self.hand_rest()


class Human(Agent):
    """A scripted human (thesis 3.3 tracked the head, shoulders and right arm)."""

    def __init__(self, spec: HumanSpec) -> None:
        super().__init__(spec.id, spec.start.position[0], spec.start.position[1], spec.start.yaw)
        self.spec = spec
        self.height = spec.height
        self.walk_speed = spec.speed
        self.reach = spec.reach
        self.present = spec.present
        self.progress = 0.0
        self.hand = self.hand_rest()
        self.track_id = spec.id
        """Id the tracker publishes him under (a ``vanish`` step changes it)."""
        self.tracked = True
        """False while he is out of the tracker (``vanish``)."""

    def head_position(self) -> Vec3:
        return self.local(0.05, 0.0, self.height - 0.1)

    def shoulder(self) -> Vec3:
        return self.local(0.0, -0.2, self.height * 0.82)

    def hand_rest(self) -> Vec3:
        return self.local(0.15 if self.holding else 0.05, -0.25, self.height * (0.55 if self.holding else 0.47))

    def torso(self) -> Vec3:
        return (self.x, self.y, self.height * 0.55)

    def horizontal_reach(self, z: float) -> float:
        """People bend and stretch: the arm's length counts horizontally from floor to above the head."""
        return self.reach if -0.2 <= z <= self.height + 0.35 else 0.0


class Robot(Agent):
    """A mobile base with one arm, a gripper and a pan head (kinematic control)."""

    def __init__(self, spec: RobotSpec) -> None:
        super().__init__(spec.id, spec.start.position[0], spec.start.position[1], spec.start.yaw)
        self.spec = spec
        self.walk_speed = spec.speed
        self.accel = 0.5
        self.turn_rate = 1.2
        self.head_rate = 1.5
        self.hand_speed = 0.5
        self.reach = spec.arm_reach
        self.radius = 0.38 if spec.model == "pr2_like" else 0.3
        self.progress = 0.0
        self.hand = self.hand_rest()
        self.head_target: str | None = None
        self.paused = False
        self.stopped = False

    def head_position(self) -> Vec3:
        return self.local(0.0, 0.0, self.spec.head_height)

    def shoulder(self) -> Vec3:
        return self.local(0.1, -0.15, 0.95 if self.spec.model == "pr2_like" else 0.85)

    def hand_rest(self) -> Vec3:
        return self.local(0.25, -0.15, 0.75)

    def update_head_target(self, point: Vec3 | None, dt: float) -> float:
        """Pan the head toward ``point`` (no body turn). Returns the remaining angle."""
        hp = self.head_position()
        if point is None:
            want_yaw, want_pitch = self.head_yaw, self.head_pitch
        else:
            want_yaw = wrap(yaw_to(hp, point) - self.yaw)
            horiz = math.hypot(point[0] - hp[0], point[1] - hp[1])
            want_pitch = -math.atan2(point[2] - hp[2], max(horiz, 1e-6))
        step = self.head_rate * dt * self.speed_scale
        self.head_yaw = approach_angle(self.head_yaw, want_yaw, step)
        self.head_pitch = approach_angle(self.head_pitch, want_pitch, step)
        return max(abs(wrap(want_yaw - self.head_yaw)), abs(wrap(want_pitch - self.head_pitch)))
