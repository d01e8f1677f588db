"""The robot's geometric model of the scene: a pybullet DIRECT client built from the World
(thesis 3.4, "Geometrical Reasoning").

Furniture and objects become static collision bodies with their world shapes (boxes, cylinders,
spheres, and containers as a floor plus four walls, with a separate lid while closed). Agents are
upright cylinders so that people and the robot occlude too. Every perception frame moves the
bodies to their perceived poses; visibility and reachability are then answered by batched ray
tests (``rayTestBatch``) against this geometry.

Pose convention: an entity's perceived pose is the centre of its shape (pybullet's base frame);
the World gives furniture by the centre of its bottom face, converted here once.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import pybullet as pb

from schemas.world import Furniture, Shape, World, WorldObject

Vec = tuple[float, float, float]

LID_THICKNESS = 0.02
AGENT_RADIUS = {"human": 0.18, "robot": 0.28}


def yaw_of(q: tuple[float, float, float, float]) -> float:
    """Heading (rotation around z) of a quaternion (x, y, z, w)."""
    x, y, z, w = q
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def forward_of(q: tuple[float, float, float, float]) -> Vec:
    """The unit x axis of the frame ``q``: where a head or body looks."""
    x, y, z, w = q
    return (1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y))


def quat_yaw(yaw: float) -> tuple[float, float, float, float]:
    return (0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2))


def half_extents(shape: Shape) -> Vec:
    if shape.kind in ("box", "container"):
        sx, sy, sz = shape.size  # type: ignore[misc]
        return (sx / 2, sy / 2, sz / 2)
    if shape.kind == "cylinder":
        return (shape.radius, shape.radius, shape.height / 2)  # type: ignore[operator]
    r = shape.radius or 0.05
    return (r, r, r)


@dataclass
class Body:
    """A collision body of the geometric model and what situation assessment knows of it."""

    id: str
    uid: int
    half: Vec
    kind: str
    container: bool = False
    openable: bool = False
    opaque: bool = True
    surface: bool = False
    is_open: bool = True
    lid: int | None = None
    position: Vec = (0.0, 0.0, 0.0)
    yaw: float = 0.0
    movable: bool = True
    extra: dict = field(default_factory=dict)

    def local(self, p: Vec) -> Vec:
        """``p`` in this body's frame (yaw only; bodies stay upright)."""
        dx, dy, dz = p[0] - self.position[0], p[1] - self.position[1], p[2] - self.position[2]
        c, s = math.cos(-self.yaw), math.sin(-self.yaw)
        return (c * dx - s * dy, s * dx + c * dy, dz)

    def world(self, p: Vec) -> Vec:
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        return (self.position[0] + c * p[0] - s * p[1], self.position[1] + s * p[0] + c * p[1], self.position[2] + p[2])

    @property
    def top(self) -> float:
        return self.position[2] + self.half[2]

    @property
    def bottom(self) -> float:
        return self.position[2] - self.half[2]

    def closest_point(self, p: Vec) -> Vec:
        """The point of this body's oriented bounding box nearest to ``p``."""
        lx, ly, lz = self.local(p)
        hx, hy, hz = self.half
        return self.world((min(max(lx, -hx), hx), min(max(ly, -hy), hy), min(max(lz, -hz), hz)))

    def contains_xy(self, p: Vec, margin: float = 0.0) -> bool:
        lx, ly, _ = self.local(p)
        return abs(lx) <= self.half[0] + margin and abs(ly) <= self.half[1] + margin

    def inside(self, p: Vec, wall: float = 0.0) -> bool:
        lx, ly, lz = self.local(p)
        hx, hy, hz = self.half
        return abs(lx) <= hx - wall and abs(ly) <= hy - wall and -hz <= lz <= hz + 0.02


def _trig(b: Body) -> tuple[float, float, float, float]:
    """``cos(-yaw), sin(-yaw), cos(yaw), sin(yaw)`` of a body with :mod:`math`, as
    :meth:`Body.local` and :meth:`Body.world` compute them, cached while the yaw stays."""
    t = b.extra.get("trig")
    if t is None or t[0] != b.yaw:
        t = (b.yaw, math.cos(-b.yaw), math.sin(-b.yaw), math.cos(b.yaw), math.sin(b.yaw))
        b.extra["trig"] = t
    return t[1:]


def near_distances(bodies: list[Body], p: Vec) -> np.ndarray:
    """Distance from ``p`` to each body's nearest point (:meth:`Body.closest_point`), vectorised
    with the same operations in the same order; callers that compare with a threshold recheck the
    few values near it with the scalar method, so that a last-bit difference of the square cannot
    change a decision."""
    if not bodies:
        return np.zeros(0)
    pos = np.array([b.position for b in bodies], dtype=float)
    half = np.array([b.half for b in bodies], dtype=float)
    trig = np.array([_trig(b) for b in bodies], dtype=float)
    cn, sn, cp, sp = trig[:, 0], trig[:, 1], trig[:, 2], trig[:, 3]
    dx, dy, dz = p[0] - pos[:, 0], p[1] - pos[:, 1], p[2] - pos[:, 2]
    lx = np.minimum(np.maximum(cn * dx - sn * dy, -half[:, 0]), half[:, 0])
    ly = np.minimum(np.maximum(sn * dx + cn * dy, -half[:, 1]), half[:, 1])
    lz = np.minimum(np.maximum(dz, -half[:, 2]), half[:, 2])
    wx, wy, wz = pos[:, 0] + cp * lx - sp * ly, pos[:, 1] + sp * lx + cp * ly, pos[:, 2] + lz
    ex, ey, ez = wx - p[0], wy - p[1], wz - p[2]
    return np.sqrt(ex * ex + ey * ey + ez * ez)


class GeometryScene:
    """A pybullet DIRECT world of the scene, updated from perception frames.

    Use as a context manager (or call :meth:`close`) to disconnect the physics client.
    """

    def __init__(self, world: World | None = None) -> None:
        self.client = pb.connect(pb.DIRECT)
        self.bodies: dict[str, Body] = {}
        self.by_uid: dict[int, str] = {}
        self._shape_cache: dict[tuple, int] = {}
        self.epoch = 0
        self.moved: set[str] = set()
        """Bodies moved (or opened, closed) since the caller last emptied it: what a restart must restore."""
        if world is not None:
            for f in world.furniture:
                self.add_furniture(f)
            for o in world.objects:
                self.add_object(o)

    # -- building ---------------------------------------------------------------------------
    def _shape(self, kind: str, half: Vec, wall: float = 0.02) -> int:
        key = (kind, tuple(round(h, 4) for h in half), round(wall, 4))
        if key in self._shape_cache:
            return self._shape_cache[key]
        c = self.client
        if kind == "container":
            hx, hy, hz = half
            w = wall / 2
            halves = [[hx, hy, w], [w, hy, hz], [w, hy, hz], [hx, w, hz], [hx, w, hz]]
            frames = [[0, 0, -hz + w], [hx - w, 0, 0], [-hx + w, 0, 0], [0, hy - w, 0], [0, -hy + w, 0]]
            sid = pb.createCollisionShapeArray([pb.GEOM_BOX] * 5, halfExtents=halves,
                                               collisionFramePositions=frames, physicsClientId=c)
        elif kind == "cylinder":
            sid = pb.createCollisionShape(pb.GEOM_CYLINDER, radius=half[0], height=2 * half[2], physicsClientId=c)
        elif kind == "sphere":
            sid = pb.createCollisionShape(pb.GEOM_SPHERE, radius=half[0], physicsClientId=c)
        else:
            sid = pb.createCollisionShape(pb.GEOM_BOX, halfExtents=list(half), physicsClientId=c)
        self._shape_cache[key] = sid
        return sid

    def _add(self, body_id: str, kind: str, shape_kind: str, half: Vec, position: Vec, yaw: float, *,
             wall: float = 0.02, **flags) -> Body:
        if body_id in self.bodies:
            raise ValueError(f"entity '{body_id}' is already in the geometric model")
        uid = pb.createMultiBody(0, self._shape(shape_kind, half, wall), basePosition=list(position),
                                 baseOrientation=quat_yaw(yaw), physicsClientId=self.client)
        body = Body(id=body_id, uid=uid, half=half, kind=kind, position=position, yaw=yaw, **flags)
        self.bodies[body_id] = body
        self.by_uid[uid] = body_id
        if body.container and body.openable:
            lid_half = (half[0], half[1], LID_THICKNESS / 2)
            body.lid = pb.createMultiBody(0, self._shape("box", lid_half), basePosition=[0, 0, -100],
                                          physicsClientId=self.client)
            self.by_uid[body.lid] = body_id
            self.set_open(body_id, body.is_open)
        return body

    def add_furniture(self, f: Furniture) -> Body:
        half = half_extents(f.shape)
        centre = (f.position[0], f.position[1], f.position[2] + half[2])
        return self._add(f.id, "furniture", f.shape.kind, half, centre, f.yaw, wall=f.shape.wall,
                         container=f.container or f.shape.kind == "container", openable=f.openable,
                         opaque=f.opaque, surface=f.surface, is_open=f.open, movable=False)

    def add_object(self, o: WorldObject, position: Vec = (0.0, 0.0, -50.0)) -> Body:
        half = half_extents(o.shape)
        return self._add(o.id, "object", o.shape.kind, half, position, o.yaw, wall=o.shape.wall,
                         container=o.container or o.shape.kind == "container", openable=o.openable,
                         opaque=o.opaque, is_open=o.open)

    def add_generic(self, entity_id: str, kind: str, position: Vec, half: Vec = (0.05, 0.05, 0.05)) -> Body:
        """An entity the World does not describe (seen only in perception): a small box."""
        return self._add(entity_id, kind, "box", half, position, 0.0)

    def add_agent(self, agent_id: str, kind: str, height: float) -> Body:
        """An agent's torso as an upright cylinder from the floor to below the head."""
        r = AGENT_RADIUS.get(kind, 0.2)
        top = max(0.4, height - 0.45) if kind == "human" else max(0.4, height - 0.35)
        return self._add(agent_id, kind, "cylinder", (r, r, top / 2), (0.0, 0.0, -50.0), 0.0)

    # -- updating ---------------------------------------------------------------------------
    def move(self, body_id: str, position: Vec, yaw: float, exact: bool = False) -> bool:
        """Move a body to a perceived pose; True if it changed (bumps :attr:`epoch`). A move by less
        than 0.1 mm (and 1e-4 rad) leaves the body where it was, unless ``exact``."""
        b = self.bodies[body_id]
        if not exact and (abs(b.position[0] - position[0]) < 1e-4 and abs(b.position[1] - position[1]) < 1e-4
                and abs(b.position[2] - position[2]) < 1e-4 and abs(b.yaw - yaw) < 1e-4):
            return False
        b.position, b.yaw = position, yaw
        pb.resetBasePositionAndOrientation(b.uid, list(position), quat_yaw(yaw), physicsClientId=self.client)
        if b.lid is not None and not b.is_open:
            self._place_lid(b)
        self.epoch += 1
        self.moved.add(body_id)
        return True

    def set_open(self, body_id: str, is_open: bool) -> None:
        b = self.bodies[body_id]
        b.is_open = is_open
        self.moved.add(body_id)
        if b.lid is None:
            return
        if is_open:
            pb.resetBasePositionAndOrientation(b.lid, [0, 0, -100], [0, 0, 0, 1], physicsClientId=self.client)
        else:
            self._place_lid(b)
        self.epoch += 1

    def _place_lid(self, b: Body) -> None:
        pos = b.world((0.0, 0.0, b.half[2] + LID_THICKNESS / 2))
        pb.resetBasePositionAndOrientation(b.lid, list(pos), quat_yaw(b.yaw), physicsClientId=self.client)

    # -- queries ----------------------------------------------------------------------------
    def cast(self, starts: list[Vec], ends: list[Vec]) -> list[str | None]:
        """Entity id of the first hit of each ray (``None`` for no hit), in batches."""
        out: list[str | None] = []
        step = 16000
        for i in range(0, len(starts), step):
            res = pb.rayTestBatch(starts[i:i + step], ends[i:i + step], physicsClientId=self.client)
            out.extend(self.by_uid.get(r[0]) if r[0] >= 0 else None for r in res)
        return out

    def close(self) -> None:
        if self.client is not None and self.client >= 0:
            try:
                pb.disconnect(physicsClientId=self.client)
            except pb.error:
                pass
            self.client = -1

    def __enter__(self) -> "GeometryScene":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def __del__(self) -> None:
        try:
            self.close()
        except Exception:
            pass
