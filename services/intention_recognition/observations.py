"""Observation values of the IG from perception poses (4.2.3): distance classes and their variation.

For each action node the observations are about the action's *target*:

* ``body`` actions (moving to a place): ``body_distance`` (class of the body-to-target distance,
  with the domain's ``body_distance`` thresholds) and ``body_toward`` (the distance shrank by more
  than ``toward_epsilon`` over the last ``toward_window`` seconds);
* ``hand`` and ``approach_leave`` actions: ``hand_distance`` and ``hand_toward``, the same for the
  right hand with the ``hand_distance`` thresholds.

Observed distances are 3-D to objects and horizontal to places, furniture and for the body (the
distance "from the target" of 4.4.2, to its centre). Detecting that a hand action on a piece of
furniture (or a place standing for one, e.g. ``table``) was performed uses the distance to the
piece's top face instead (:meth:`PoseTracker.contact_distance`): a hand putting something down
anywhere on the table touches it. Time comes from the perception stamps, never the wall clock.
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Mapping

from schemas.domain import Action, Domain
from schemas.enums import EntityKind
from schemas.perception import EntityFrame

Point = tuple[float, float, float]

KINDS = {"body": ("body_distance", "body_toward"), "hand": ("hand_distance", "hand_toward"),
         "approach_leave": ("hand_distance", "hand_toward")}
PART = {"body": "body", "hand": "right_hand", "approach_leave": "right_hand"}


def observation_kinds(action: Action) -> tuple[str, ...]:
    return KINDS[action.observation]


class PoseTracker:
    """Latest poses of every entity and a short history of distances per (agent part, target)."""

    def __init__(self, domain: Domain, static: Mapping[str, Point] | None = None, flat: set[str] | None = None,
                 tops: Mapping[str, "Top"] | None = None) -> None:
        self.domain = domain
        self.tops = dict(tops or {})
        self.window = domain.recognition.toward_window
        self.eps = domain.recognition.toward_epsilon
        self.static = dict(static or {})
        self.flat = set(flat or ())
        self.poses: dict[str, Point] = {}
        self.time = 0.0
        self.history: dict[tuple[str, str], deque[tuple[float, float]]] = {}
        self.rest: dict[str, float] = {}

    def state(self) -> dict:
        """Poses and distance histories, JSON-able, for a restart (issue 18.2); a history's entries
        stay (time, distance) tuples, which JSON writes as the lists :meth:`restore` reads."""
        return {"time": self.time, "poses": {k: list(v) for k, v in self.poses.items()},
                "flat": sorted(self.flat), "rest": dict(self.rest),
                "history": [[a, b, list(h)] for (a, b), h in self.history.items()]}

    def restore(self, state: dict) -> None:
        self.time = float(state.get("time", 0.0))
        self.poses = {k: tuple(v) for k, v in state.get("poses", {}).items()}
        self.flat |= set(state.get("flat", ()))
        self.rest = {k: float(v) for k, v in state.get("rest", {}).items()}
        self.history = {(a, b): deque((float(t), float(d)) for t, d in h) for a, b, h in state.get("history", [])}

    def update(self, frame: EntityFrame, stamp: float) -> None:
        self.time = stamp
        for e in frame.entities:
            p = e.pose.position
            self.poses[e.id] = (p.x, p.y, p.z)
            if e.kind in (EntityKind.FURNITURE, EntityKind.LOCATION, EntityKind.AREA):
                self.flat.add(e.id)
        for human in {e.id.split(".", 1)[0] for e in frame.entities if e.id.endswith(".right_hand")}:
            ext = self.extension(human)
            if ext is not None and ext < self.rest.get(human, math.inf):
                self.rest[human] = ext

    def extension(self, human: str) -> float | None:
        """Horizontal distance from the human's body to his right hand (how far the arm reaches out)."""
        hand, body = self.poses.get(f"{human}.right_hand"), self.poses.get(f"{human}.body")
        if hand is None or body is None:
            return None
        return math.hypot(hand[0] - body[0], hand[1] - body[1])

    def extended(self, human: str) -> bool:
        """The arm reaches out: the hand is ``reach_extension`` farther from the body than at rest
        (the smallest extension seen for this human)."""
        ext = self.extension(human)
        return ext is not None and human in self.rest and ext > self.rest[human] + self.domain.recognition.reach_extension

    def settled(self, human: str, observation: str, target: str | None) -> bool:
        """The hand has stayed at the target: its contact distance changed by at most
        ``toward_epsilon`` over the last ``settle_window`` seconds (a hand passing by keeps moving)."""
        h = self.history.get((f"contact:{human}.{PART[observation]}", target or ""))
        span = self.domain.recognition.settle_window
        if not h or h[0][0] > self.time - span + 1e-9:
            return False
        now = h[-1][1]
        return all(abs(d - now) <= self.eps for t, d in h if t >= self.time - span - 1e-9)

    def position(self, entity: str) -> Point | None:
        return self.poses.get(entity) or self.static.get(entity)

    def distance(self, part_id: str, target: str) -> float | None:
        a, b = self.position(part_id), self.position(target)
        if a is None or b is None:
            return None
        if part_id.endswith(".body") or target in self.flat:
            return math.hypot(a[0] - b[0], a[1] - b[1])
        return math.dist(a, b)

    def _track(self, part_id: str, target: str, d: float) -> bool:
        """Record ``d`` and tell whether the distance shrank over the window."""
        h = self.history.setdefault((part_id, target), deque())
        if not h or h[-1][0] < self.time:
            h.append((self.time, d))
        while len(h) > 1 and h[1][0] <= self.time - self.window:
            h.popleft()
        return h[0][1] - d > self.eps

    def observe(self, human: str, observation: str, target: str | None) -> dict[str, object]:
        """Values of the observation nodes of one action (empty if the target cannot be located)."""
        if target is None:
            return {}
        part_id = f"{human}.{PART[observation]}"
        d = self.distance(part_id, target)
        if d is None:
            return {}
        th = self.domain.body_distance if observation == "body" else self.domain.hand_distance
        dist_kind, toward_kind = KINDS[observation]
        return {dist_kind: th.classify(d).value, toward_kind: self._track(part_id, target, d)}

    def raw_distance(self, human: str, observation: str, target: str | None) -> float | None:
        if target is None:
            return None
        return self.distance(f"{human}.{PART[observation]}", target)

    def contact_distance(self, human: str, observation: str, target: str | None) -> float | None:
        """Distance used to decide that an action was performed: to the top face for furniture."""
        if target is None:
            return None
        if observation != "body" and target in self.tops:
            hand = self.position(f"{human}.{PART[observation]}")
            return None if hand is None else self.tops[target].distance(hand)
        return self.raw_distance(human, observation, target)

    def receding(self, human: str, observation: str, target: str | None) -> bool:
        """Whether the contact distance grew by more than ``toward_epsilon`` over the window."""
        d = self.contact_distance(human, observation, target)
        if d is None or target is None:
            return False
        key = (f"contact:{human}.{PART[observation]}", target)
        h = self.history.setdefault(key, deque())
        if not h or h[-1][0] < self.time:
            h.append((self.time, d))
        while len(h) > 1 and h[1][0] <= self.time - self.window:
            h.popleft()
        return d - min(x for _, x in h) > self.eps


class Top:
    """The top face of a piece of furniture: a rectangle at height ``z`` (yaw around z)."""

    def __init__(self, cx: float, cy: float, hx: float, hy: float, yaw: float, z: float) -> None:
        self.cx, self.cy, self.hx, self.hy, self.yaw, self.z = cx, cy, hx, hy, yaw, z

    def distance(self, p: Point) -> float:
        c, s = math.cos(-self.yaw), math.sin(-self.yaw)
        dx, dy = p[0] - self.cx, p[1] - self.cy
        lx, ly = c * dx - s * dy, s * dx + c * dy
        ox, oy = max(0.0, abs(lx) - self.hx), max(0.0, abs(ly) - self.hy)
        return math.sqrt(ox * ox + oy * oy + (p[2] - self.z) ** 2)


def furniture_tops(world) -> dict[str, Top]:
    """Top faces of the world's furniture, also under the ids of the places that stand for them."""
    tops: dict[str, Top] = {}
    for f in world.furniture:
        if f.shape.size is not None:
            sx, sy, sz = f.shape.size
        elif f.shape.radius is not None:
            sx = sy = 2 * f.shape.radius
            sz = f.shape.height or 0.0
        else:
            continue
        tops[f.id] = Top(f.position[0], f.position[1], sx / 2, sy / 2, f.yaw, f.position[2] + sz)
    for loc in world.locations:
        if loc.furniture in tops:
            tops[loc.id] = tops[loc.furniture]
    return tops


def static_positions(world) -> tuple[dict[str, Point], set[str]]:
    """Positions of places and furniture of a world file, and the ids measured horizontally."""
    pos: dict[str, Point] = {}
    flat: set[str] = set()
    for loc in world.locations:
        pos[loc.id] = (loc.position[0], loc.position[1], 0.0)
        flat.add(loc.id)
    for f in world.furniture:
        pos[f.id] = tuple(f.position)  # type: ignore[assignment]
        flat.add(f.id)
    for a in world.areas:
        if a.center is not None:
            pos[a.id] = (a.center[0], a.center[1], 0.0)
            flat.add(a.id)
    for r in world.rooms:
        xs = [p[0] for p in r.polygon]
        ys = [p[1] for p in r.polygon]
        pos.setdefault(r.id, (sum(xs) / len(xs), sum(ys) / len(ys), 0.0))
        flat.add(r.id)
    return pos, flat
