"""The pybullet scene: furniture, objects, containers with lids, and the agents' body parts.

Everything is kinematic (bodies of mass 0 moved with ``resetBasePositionAndOrientation``); the
physics engine is used for geometry: contact queries for touch events (``getClosestPoints``) and
ray casts to find what supports a released object. pybullet runs in DIRECT mode (headless), one
physics client per :class:`Scene`, so several simulators can live in one process.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import pybullet as pb

from schemas.world import Furniture, Shape, World, WorldObject

from .geometry import Footprint, quat_from_euler

STATIC_GROUP = 1
"""Collision group of furniture and objects: what rays for supports hit."""
AGENT_GROUP = 2
"""Collision group of body parts and robot links: touched, but never a support."""


@dataclass
class Body:
    """One pybullet body standing for an entity (or a body part)."""

    id: str
    uid: int
    half_height: float
    hx: float
    hy: float
    kind: str = "object"
    container: bool = False
    floor: float = 0.0
    """Container: height of the inner floor above the base."""
    inner: tuple[float, float] = (0.0, 0.0)
    lid: int | None = None
    radius: float | None = None
    yaw: float = 0.0
    position: tuple[float, float, float] = (0.0, 0.0, 0.0)
    is_open: bool | None = None
    """Containers: whether the lid is open (None until set)."""


def shape_extents(shape: Shape) -> tuple[float, float, float]:
    """Half extents (x, y, z) of the bounding box of a shape."""
    if shape.kind in ("box", "container"):
        assert shape.size is not None
        return shape.size[0] / 2, shape.size[1] / 2, shape.size[2] / 2
    if shape.kind == "sphere":
        assert shape.radius is not None
        return shape.radius, shape.radius, shape.radius
    assert shape.radius is not None and shape.height is not None
    return shape.radius, shape.radius, shape.height / 2


class Scene:
    """A headless pybullet world built from a :class:`schemas.world.World`."""

    def __init__(self, world: World) -> None:
        self.world = world
        self.client = pb.connect(pb.DIRECT)
        self.bodies: dict[str, Body] = {}
        self.by_uid: dict[int, str] = {}
        pb.setGravity(0, 0, 0, physicsClientId=self.client)
        floor = pb.createCollisionShape(pb.GEOM_PLANE, physicsClientId=self.client)
        self.floor_uid = pb.createMultiBody(0, floor, physicsClientId=self.client)
        pb.setCollisionFilterGroupMask(self.floor_uid, -1, STATIC_GROUP, 0xFF, physicsClientId=self.client)
        for f in world.furniture:
            self._add_static(f)
        for o in world.objects:
            self._add_object(o)

    # -- building ---------------------------------------------------------------------------
    def _collision(self, shape: Shape) -> int:
        hx, hy, hz = shape_extents(shape)
        c = self.client
        if shape.kind == "sphere":
            return pb.createCollisionShape(pb.GEOM_SPHERE, radius=shape.radius, physicsClientId=c)
        if shape.kind == "cylinder":
            return pb.createCollisionShape(pb.GEOM_CYLINDER, radius=shape.radius, height=shape.height, physicsClientId=c)
        if shape.kind == "box":
            return pb.createCollisionShape(pb.GEOM_BOX, halfExtents=[hx, hy, hz], physicsClientId=c)
        w = shape.wall
        boxes = [
            ([hx, hy, w / 2], [0, 0, -hz + w / 2]),
            ([w / 2, hy, hz], [hx - w / 2, 0, 0]),
            ([w / 2, hy, hz], [-hx + w / 2, 0, 0]),
            ([hx, w / 2, hz], [0, hy - w / 2, 0]),
            ([hx, w / 2, hz], [0, -hy + w / 2, 0]),
        ]
        return pb.createCollisionShapeArray(
            [pb.GEOM_BOX] * len(boxes), halfExtents=[b[0] for b in boxes],
            collisionFramePositions=[b[1] for b in boxes], physicsClientId=c)

    def _register(self, body: Body, group: int = STATIC_GROUP) -> Body:
        self.bodies[body.id] = body
        self.by_uid[body.uid] = body.id
        pb.setCollisionFilterGroupMask(body.uid, -1, group, 0xFF, physicsClientId=self.client)
        return body

    def _add_static(self, f: Furniture) -> None:
        hx, hy, hz = shape_extents(f.shape)
        uid = pb.createMultiBody(0, self._collision(f.shape), basePosition=[f.position[0], f.position[1], f.position[2] + hz],
                                 baseOrientation=quat_from_euler(0, 0, f.yaw), physicsClientId=self.client)
        body = Body(f.id, uid, hz, hx, hy, kind="furniture", container=f.container or f.shape.kind == "container",
                    floor=f.shape.wall if f.shape.kind == "container" else 2 * hz,
                    inner=(hx - f.shape.wall, hy - f.shape.wall) if f.shape.kind == "container" else (hx, hy),
                    radius=f.shape.radius, yaw=f.yaw, position=(f.position[0], f.position[1], f.position[2] + hz))
        self._register(body)
        if body.container and f.openable:
            self._add_lid(body, f.shape, f.open)

    def _add_object(self, o: WorldObject) -> None:
        hx, hy, hz = shape_extents(o.shape)
        uid = pb.createMultiBody(0, self._collision(o.shape), basePosition=[0, 0, -10], physicsClientId=self.client)
        kind_container = o.container and o.shape.kind == "container"
        body = Body(o.id, uid, hz, hx, hy, kind="object", container=o.container,
                    floor=o.shape.wall if kind_container else 2 * hz,
                    inner=(hx - o.shape.wall, hy - o.shape.wall) if kind_container else (hx * 0.7, hy * 0.7),
                    radius=o.shape.radius, yaw=o.yaw)
        self._register(body)
        if kind_container and o.openable:
            self._add_lid(body, o.shape, o.open)

    def _add_lid(self, body: Body, shape: Shape, is_open: bool) -> None:
        hx, hy, _ = shape_extents(shape)
        lid = pb.createCollisionShape(pb.GEOM_BOX, halfExtents=[hx, hy, shape.wall / 2], physicsClientId=self.client)
        body.lid = pb.createMultiBody(0, lid, basePosition=[0, 0, -10], physicsClientId=self.client)
        self.by_uid[body.lid] = body.id
        pb.setCollisionFilterGroupMask(body.lid, -1, STATIC_GROUP, 0xFF, physicsClientId=self.client)
        self.set_open(body.id, is_open)

    def add_agent_part(self, part_id: str, kind: str, size: tuple[float, ...]) -> Body:
        """A body part: ``sphere`` (radius,), ``capsule`` (radius, height) or ``box`` (hx, hy, hz)."""
        c = self.client
        if kind == "sphere":
            col = pb.createCollisionShape(pb.GEOM_SPHERE, radius=size[0], physicsClientId=c)
            hx = hy = hz = size[0]
        elif kind == "capsule":
            col = pb.createCollisionShape(pb.GEOM_CAPSULE, radius=size[0], height=size[1], physicsClientId=c)
            hx = hy = size[0]
            hz = size[1] / 2 + size[0]
        else:
            col = pb.createCollisionShape(pb.GEOM_BOX, halfExtents=list(size), physicsClientId=c)
            hx, hy, hz = size
        uid = pb.createMultiBody(0, col, basePosition=[0, 0, -10], physicsClientId=c)
        return self._register(Body(part_id, uid, hz, hx, hy, kind="part"), group=AGENT_GROUP)

    # -- state ------------------------------------------------------------------------------
    def set_pose(self, entity: str, position, yaw: float = 0.0, quat=None) -> None:
        b = self.bodies[entity]
        b.position = tuple(position)
        b.yaw = yaw
        pb.resetBasePositionAndOrientation(b.uid, list(position), list(quat or quat_from_euler(0, 0, yaw)),
                                           physicsClientId=self.client)
        if b.lid is not None:
            self._place_lid(b)

    def set_open(self, entity: str, is_open: bool) -> None:
        b = self.bodies[entity]
        was, b.is_open = b.is_open, is_open
        if b.lid is not None and was != is_open:
            self._place_lid(b)

    def is_open(self, entity: str) -> bool:
        return self.bodies[entity].is_open is not False

    def _place_lid(self, b: Body) -> None:
        x, y, z = b.position
        if b.is_open is not False:
            c, s = math.cos(b.yaw), math.sin(b.yaw)
            off = b.hy + 0.01
            pos = [x - s * off, y + c * off, z + b.half_height + b.hy]
            quat = quat_from_euler(math.pi / 2, 0, b.yaw)
        else:
            pos, quat = [x, y, z + b.half_height + 0.005], quat_from_euler(0, 0, b.yaw)
        pb.resetBasePositionAndOrientation(b.lid, pos, list(quat), physicsClientId=self.client)

    def footprint(self, entity: str) -> Footprint:
        b = self.bodies[entity]
        return Footprint(entity, b.position[0], b.position[1], b.hx, b.hy, b.yaw)

    def top(self, entity: str) -> float:
        b = self.bodies[entity]
        return b.position[2] + b.half_height

    def bottom(self, entity: str) -> float:
        b = self.bodies[entity]
        return b.position[2] - b.half_height

    # -- queries ----------------------------------------------------------------------------
    def touching(self, part: str, candidates: list[str], distance: float = 0.01) -> list[str]:
        """Entities among ``candidates`` whose geometry is within ``distance`` of ``part``."""
        a = self.bodies[part].uid
        out = []
        for cid in candidates:
            b = self.bodies.get(cid)
            if b is None or b.uid == a:
                continue
            pts = pb.getClosestPoints(a, b.uid, distance, physicsClientId=self.client)
            if not pts and b.lid is not None:
                pts = pb.getClosestPoints(a, b.lid, distance, physicsClientId=self.client)
            if pts:
                out.append(cid)
        return out

    def support_below(self, x: float, y: float, z: float, ignore: set[str]) -> tuple[str | None, float]:
        """What a point would rest on when dropped: (entity id or None for the floor, height)."""
        start, end = [x, y, z], [x, y, -0.5]
        for _ in range(8):
            hit = pb.rayTestBatch([start], [end], collisionFilterMask=STATIC_GROUP, physicsClientId=self.client)[0]
            uid, frac, pos = hit[0], hit[2], hit[3]
            if uid < 0:
                return None, 0.0
            if uid == self.floor_uid:
                return None, 0.0
            ent = self.by_uid.get(uid)
            if ent is None or ent in ignore:
                start = [x, y, pos[2] - 1e-3]
                continue
            return ent, pos[2]
        return None, 0.0

    def close(self) -> None:
        try:
            pb.disconnect(physicsClientId=self.client)
        except pb.error:
            pass
