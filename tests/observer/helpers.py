"""Hand-built worlds and perception frames for the observer tests (no simulator needed)."""

from __future__ import annotations

import math

from schemas.base import Pose, Quat, Vec3
from schemas.domain import Domain
from schemas.enums import EntityKind
from schemas.perception import EntityFrame, EntityState
from schemas.world import World

TABLE_TOP = 0.75

WORLD = {
    "name": "test_house",
    "rooms": [
        {"id": "living", "polygon": [[0, 0], [6, 0], [6, 6], [0, 6]]},
        {"id": "kitchen", "polygon": [[6, 0], [10, 0], [10, 6], [6, 6]]},
    ],
    "locations": [
        {"id": "table", "position": [2.0, 3.0], "radius": 1.2, "furniture": "table_1"},
        {"id": "kitchen_shelf", "position": [8.5, 3.0], "radius": 1.0, "furniture": "shelf"},
        {"id": "door", "position": [5.5, 1.0], "radius": 0.5},
    ],
    "furniture": [
        {"id": "table_1", "type": "table", "shape": {"kind": "box", "size": [1.2, 0.8, TABLE_TOP]},
         "position": [2.0, 3.0, 0.0], "surface": True},
        {"id": "shelf", "type": "shelf", "shape": {"kind": "box", "size": [0.4, 1.0, 1.0]},
         "position": [8.5, 3.0, 0.0], "surface": True},
        {"id": "screen", "type": "screen", "shape": {"kind": "box", "size": [0.1, 1.0, 0.6]},
         "position": [0.2, 5.0, 1.2]},
    ],
    "objects": [
        {"id": "cup", "type": "mug", "shape": {"kind": "cylinder", "radius": 0.04, "height": 0.1},
         "at": {"on": "table_1", "offset": [-0.3, 0.0]}},
        {"id": "occluder", "type": "box", "shape": {"kind": "box", "size": [0.1, 0.6, 0.4]},
         "at": {"on": "table_1", "offset": [0.2, 0.0]}},
        {"id": "book", "type": "book", "shape": {"kind": "box", "size": [0.15, 0.2, 0.05]},
         "at": {"on": "table_1", "offset": [0.4, 0.0]}},
        {"id": "basket", "type": "basket", "shape": {"kind": "container", "size": [0.3, 0.3, 0.2]},
         "at": {"on": "table_1", "offset": [-0.4, 0.25]}, "container": True, "openable": True, "open": False},
        {"id": "ball", "type": "ball", "shape": {"kind": "sphere", "radius": 0.04},
         "at": {"in": "basket"}},
    ],
    "areas": [
        {"id": "screen_area", "kind": "polygon", "polygon": [[0, 3.5], [2, 3.5], [2, 6], [0, 6]], "target": "screen"},
        {"id": "robot_area", "kind": "polygon", "attached_to": "robot",
         "polygon": [[-0.3, -0.4], [-0.3, 0.4], [-1.5, 1.0], [-1.5, -1.0]]},
    ],
}


def world(**changes) -> World:
    data = {**WORLD, **changes}
    return World.model_validate(data)


def domain() -> Domain:
    from sim.loader import DOMAINS_DIR  # the shipped household domain
    import yaml

    return Domain.model_validate(yaml.safe_load((DOMAINS_DIR / "household.yaml").read_text()))


def q_yaw(yaw: float, pitch: float = 0.0) -> Quat:
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    return Quat(x=-sy * sp, y=cy * sp, z=sy * cp, w=cy * cp)


def ent(eid: str, kind: EntityKind, xyz, yaw: float = 0.0, **kw) -> EntityState:
    return EntityState(id=eid, kind=kind, pose=Pose(position=Vec3(x=xyz[0], y=xyz[1], z=xyz[2]), orientation=q_yaw(yaw)),
                       **kw)


def on_table(dx: float, dy: float, half_h: float) -> tuple[float, float, float]:
    return (2.0 + dx, 3.0 + dy, TABLE_TOP + half_h)


DEFAULT_OBJECTS = {
    "cup": on_table(-0.3, 0.0, 0.05),
    "occluder": on_table(0.2, 0.0, 0.2),
    "book": on_table(0.4, 0.0, 0.025),
    "basket": on_table(-0.4, 0.25, 0.1),
    "ball": on_table(-0.4, 0.25, 0.05),
}
KINDS = {"cup": EntityKind.OBJECT, "occluder": EntityKind.OBJECT, "book": EntityKind.OBJECT,
         "basket": EntityKind.OBJECT, "ball": EntityKind.OBJECT}


def agent(aid: str, xy, yaw: float, *, kind: EntityKind = EntityKind.HUMAN, height: float = 1.75,
          hand=None, head_pitch: float = -0.3, **attrs) -> list[EntityState]:
    x, y = xy
    head_z = height - 0.1 if kind is EntityKind.HUMAN else 1.35
    hand = hand or (x + 0.15 * math.cos(yaw), y + 0.15 * math.sin(yaw), 0.9 if kind is EntityKind.HUMAN else 0.8)
    hand_part = "right_hand" if kind is EntityKind.HUMAN else "hand"
    return [
        ent(aid, kind, (x, y, 0.0), yaw, attributes=attrs),
        ent(f"{aid}.body", EntityKind.BODY_PART, (x, y, 0.9), yaw, parent=aid, part="body"),
        EntityState(id=f"{aid}.head", kind=EntityKind.BODY_PART, parent=aid, part="head",
                    pose=Pose(position=Vec3(x=x, y=y, z=head_z), orientation=q_yaw(yaw, -head_pitch))),
        ent(f"{aid}.{hand_part}", EntityKind.BODY_PART, hand, yaw, parent=aid, part=hand_part),
    ]


def frame(tick: int, agents: list[EntityState], objects: dict | None = None, *, held: dict | None = None,
          attributes: dict | None = None) -> EntityFrame:
    objs = {**DEFAULT_OBJECTS, **(objects or {})}
    held = held or {}
    attributes = attributes or {}
    ents = list(agents)
    for oid, xyz in objs.items():
        ents.append(ent(oid, KINDS.get(oid, EntityKind.OBJECT), xyz, held_by=held.get(oid),
                        attributes=attributes.get(oid, {"isOpen": False} if oid == "basket" else {})))
    fr = EntityFrame(tick=tick, entities=ents)
    return fr
