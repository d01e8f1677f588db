"""Plane geometry of the simulator: footprints, collision-free paths and smooth motion profiles.

Humans and the robot move kinematically (thesis 5.2.2.1 streamed trajectories of body and hand
coordinates); this module gives them paths around furniture (a visibility graph over the
corners of inflated footprints) and human-like velocity profiles (trapezoidal speed for walking,
minimum-jerk for hands).
"""

from __future__ import annotations

import heapq
import math
from dataclasses import dataclass

Vec2 = tuple[float, float]
Vec3 = tuple[float, float, float]


def dist2(a, b) -> float:
    return math.hypot(a[0] - b[0], a[1] - b[1])


def dist3(a, b) -> float:
    return math.sqrt((a[0] - b[0]) ** 2 + (a[1] - b[1]) ** 2 + (a[2] - b[2]) ** 2)


def lerp3(a, b, s: float) -> Vec3:
    return (a[0] + (b[0] - a[0]) * s, a[1] + (b[1] - a[1]) * s, a[2] + (b[2] - a[2]) * s)


def wrap(angle: float) -> float:
    """Angle in (-pi, pi]."""
    a = math.fmod(angle + math.pi, 2 * math.pi)
    if a <= 0:
        a += 2 * math.pi
    return a - math.pi


def yaw_to(a, b) -> float:
    return math.atan2(b[1] - a[1], b[0] - a[0])


def approach_angle(current: float, target: float, max_step: float) -> float:
    d = wrap(target - current)
    if abs(d) <= max_step:
        return wrap(target)
    return wrap(current + math.copysign(max_step, d))


def quat_from_euler(roll: float, pitch: float, yaw: float) -> tuple[float, float, float, float]:
    """Quaternion (x, y, z, w) of intrinsic z-y-x rotations (yaw, then pitch, then roll)."""
    cr, sr = math.cos(roll / 2), math.sin(roll / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    return (sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy, cr * cp * cy + sr * sp * sy)


def min_jerk(s: float) -> float:
    """Minimum-jerk position profile on [0, 1] (Flash and Hogan): smooth start and stop."""
    s = min(1.0, max(0.0, s))
    return s * s * s * (10 - 15 * s + 6 * s * s)


@dataclass(frozen=True)
class Footprint:
    """An oriented rectangle on the floor: centre, half extents, yaw."""

    id: str
    cx: float
    cy: float
    hx: float
    hy: float
    yaw: float = 0.0

    def to_local(self, p) -> Vec2:
        c, s = math.cos(-self.yaw), math.sin(-self.yaw)
        dx, dy = p[0] - self.cx, p[1] - self.cy
        return (c * dx - s * dy, s * dx + c * dy)

    def to_world(self, p) -> Vec2:
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        return (self.cx + c * p[0] - s * p[1], self.cy + s * p[0] + c * p[1])

    def inflate(self, m: float) -> "Footprint":
        return Footprint(self.id, self.cx, self.cy, self.hx + m, self.hy + m, self.yaw)

    def contains(self, p, eps: float = 1e-9) -> bool:
        lx, ly = self.to_local(p)
        return abs(lx) < self.hx - eps and abs(ly) < self.hy - eps

    def corners(self) -> list[Vec2]:
        return [self.to_world((sx * self.hx, sy * self.hy)) for sx, sy in ((1, 1), (-1, 1), (-1, -1), (1, -1))]

    def distance(self, p) -> float:
        """Distance from ``p`` to the rectangle (0 inside)."""
        lx, ly = self.to_local(p)
        dx, dy = max(abs(lx) - self.hx, 0.0), max(abs(ly) - self.hy, 0.0)
        return math.hypot(dx, dy)

    def nearest_outside(self, p, margin: float = 0.0) -> Vec2:
        """Nearest point to ``p`` on the boundary of this rectangle inflated by ``margin``."""
        hx, hy = self.hx + margin, self.hy + margin
        lx, ly = self.to_local(p)
        if abs(lx) <= hx and abs(ly) <= hy:
            if hx - abs(lx) < hy - abs(ly):
                lx = math.copysign(hx, lx if lx != 0 else 1.0)
            else:
                ly = math.copysign(hy, ly if ly != 0 else 1.0)
        else:
            lx, ly = max(-hx, min(hx, lx)), max(-hy, min(hy, ly))
        return self.to_world((lx, ly))

    def boundary(self, margin: float, step: float = 0.1) -> list[Vec2]:
        """Points every ``step`` metres along the boundary inflated by ``margin``."""
        hx, hy = self.hx + margin, self.hy + margin
        pts = []
        for sx, sy, ex, ey in ((-hx, -hy, hx, -hy), (hx, -hy, hx, hy), (hx, hy, -hx, hy), (-hx, hy, -hx, -hy)):
            n = max(1, int(math.hypot(ex - sx, ey - sy) / step))
            for i in range(n):
                t = i / n
                pts.append(self.to_world((sx + (ex - sx) * t, sy + (ey - sy) * t)))
        return pts

    def blocks(self, a, b) -> bool:
        """Whether segment a-b passes through the interior of the rectangle."""
        la, lb = self.to_local(a), self.to_local(b)
        t0, t1 = 0.0, 1.0
        d = (lb[0] - la[0], lb[1] - la[1])
        for axis, h in ((0, self.hx - 1e-6), (1, self.hy - 1e-6)):
            if abs(d[axis]) < 1e-12:
                if abs(la[axis]) >= h:
                    return False
                continue
            ta = (-h - la[axis]) / d[axis]
            tb = (h - la[axis]) / d[axis]
            if ta > tb:
                ta, tb = tb, ta
            t0, t1 = max(t0, ta), min(t1, tb)
            if t0 >= t1:
                return False
        return t1 - t0 > 1e-9


def plan_path(start: Vec2, goal: Vec2, obstacles: list[Footprint], margin: float) -> list[Vec2]:
    """Shortest path from ``start`` to ``goal`` around inflated ``obstacles`` (visibility graph).

    Obstacles containing the start or the goal are ignored, so an agent standing against a
    table can still leave it. Returns the waypoints after ``start``, ending with ``goal``.
    """
    inflated = [o.inflate(margin) for o in obstacles]
    active = [o for o in inflated if not o.contains(start) and not o.contains(goal)]

    def free(a, b) -> bool:
        return not any(o.blocks(a, b) for o in active)

    if free(start, goal):
        return [goal]
    nodes: list[Vec2] = [start, goal]
    for o in active:
        for c in o.inflate(0.02).corners():
            if not any(x.contains(c) for x in active):
                nodes.append(c)
    best = {0: 0.0}
    prev: dict[int, int] = {}
    heap = [(0.0, 0)]
    done = set()
    while heap:
        d, i = heapq.heappop(heap)
        if i in done:
            continue
        done.add(i)
        if i == 1:
            break
        for j in range(len(nodes)):
            if j in done or j == i:
                continue
            if not free(nodes[i], nodes[j]):
                continue
            nd = d + dist2(nodes[i], nodes[j])
            if nd < best.get(j, math.inf):
                best[j] = nd
                prev[j] = i
                heapq.heappush(heap, (nd, j))
    if 1 not in prev:
        return [goal]  # no free path: walk straight (the timeline will still finish)
    path = [1]
    while path[-1] != 0:
        path.append(prev[path[-1]])
    return [nodes[i] for i in reversed(path[:-1])]


class PathFollower:
    """Moves along a polyline with a trapezoidal speed profile (accelerate, cruise, decelerate)."""

    def __init__(self, start: Vec2, waypoints: list[Vec2], speed: float, accel: float) -> None:
        self.points = [start] + list(waypoints)
        self.lengths = [dist2(a, b) for a, b in zip(self.points, self.points[1:])]
        self.total = sum(self.lengths)
        self.speed = speed
        self.accel = accel
        self.s = 0.0
        self.v = 0.0

    @property
    def done(self) -> bool:
        return self.s >= self.total - 1e-9

    @property
    def progress(self) -> float:
        return 1.0 if self.total <= 1e-9 else min(1.0, self.s / self.total)

    def step(self, dt: float, speed_scale: float = 1.0) -> tuple[Vec2, float]:
        """Advance by ``dt``; returns the new position and the heading of the current segment."""
        vmax = self.speed * speed_scale
        remaining = self.total - self.s
        v_stop = math.sqrt(max(0.0, 2 * self.accel * remaining))
        target_v = min(vmax, v_stop)
        if self.v < target_v:
            self.v = min(target_v, self.v + self.accel * dt)
        else:
            self.v = max(target_v, self.v - self.accel * dt)
        if remaining > 0 and self.v < 0.05 * max(vmax, 1e-6):
            self.v = min(remaining / dt, 0.05 * max(vmax, 1e-6))
        self.s = min(self.total, self.s + self.v * dt)
        return self.position()

    def position(self) -> tuple[Vec2, float]:
        s = self.s
        n = len(self.lengths)
        for k in range(n):
            a, b, ln = self.points[k], self.points[k + 1], self.lengths[k]
            if s <= ln or k == n - 1:
                t = 0.0 if ln <= 1e-12 else min(1.0, s / ln)
                heading = yaw_to(a, b) if ln > 1e-9 else math.nan
                return (a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t), heading
            s -= ln
        return self.points[-1], math.nan


class HandMotion:
    """A minimum-jerk hand (or object) trajectory between two 3-D points."""

    def __init__(self, start: Vec3, goal: Vec3, speed: float, min_duration: float = 0.4) -> None:
        self.start = start
        self.goal = goal
        self.duration = max(min_duration, dist3(start, goal) / max(speed, 1e-6) * 1.875)
        self.t = 0.0

    @property
    def done(self) -> bool:
        return self.t >= self.duration - 1e-9

    @property
    def progress(self) -> float:
        return min(1.0, self.t / self.duration)

    def step(self, dt: float, speed_scale: float = 1.0) -> Vec3:
        self.t = min(self.duration, self.t + dt * speed_scale)
        return lerp3(self.start, self.goal, min_jerk(self.t / self.duration))
