"""Greg's scene of thesis 4.4 (or another world's) as a stream of poses and belief models, for the pure cores.

Like the thesis's own runs (4.4.4, 5.2.2.1) the humans' body and hand coordinates are streamed
along trajectories; a stand-in for belief management applies the postconditions of the actions
the recognizer detects to every model, as 3.5 does for agents who see the action.
"""

from __future__ import annotations

import math

from sim.loader import load_domain, load_world

from schemas.base import Pose, Vec3
from schemas.enums import EntityKind
from schemas.perception import EntityFrame, EntityState
from services.intention_recognition.entities import EntityTable
from services.intention_recognition.mdp import MDPCache
from services.intention_recognition.observations import PoseTracker, furniture_tops, static_positions
from services.intention_recognition.recognizer import HumanRecognizer

DT = 0.05
GLASS = (0.8, -0.1, 0.81)
BOTTLE = (1.2, -0.1, 0.89)

HUMAN_BELIEF = {
    ("greg", "isAt"): "shelf", ("greg", "hasObject"): "none",
    ("glass", "isAt"): "table", ("bottle", "isAt"): "table",
    ("glass", "capacity"): 0.0, ("bottle", "capacity"): 1.0,
    ("robot", "isAt"): "kitchen", ("robot", "hasObject"): "none",
}
ROBOT_BELIEF = {**HUMAN_BELIEF, ("bottle", "capacity"): 0.0}


def domain():
    return load_domain("household")[0]


def world(name="greg"):
    return load_world(name)[0]


def entities(dom=None, humans=("greg",), world_name="greg"):
    dom = dom or domain()
    w = world(world_name)
    t = EntityTable()
    for loc in w.locations:
        t.add(dom, loc.id, "location")
    for room in w.rooms:
        t.add(dom, room.id, "room")
    for f in w.furniture:
        t.add(dom, f.id, f.type)
    for o in w.objects:
        t.add(dom, o.id, o.type)
    t.add(dom, "robot", "robot")
    for h in humans:
        t.add(dom, h, "human")
    return t.by_type


class GregRun:
    """Streams Greg's body, hand and the objects; drives one recognizer; applies detections."""

    def __init__(self, *, belief_source="human", contexts=None, dom=None, use_intentions=True,
                 intentions=("drink_water", "reorder_table"), world_name="greg", human="greg",
                 beliefs=None, objects=None, body=(-2.0, 1.6)):
        self.dom = dom or domain()
        self.human = human
        w = world(world_name)
        pos, flat = static_positions(w)
        self.tracker = PoseTracker(self.dom, pos, flat, furniture_tops(w))
        self.rec = HumanRecognizer(self.dom, entities(self.dom, (human,), world_name), human, self.tracker, MDPCache(),
                                   belief_source=belief_source, use_intentions=use_intentions,
                                   location_radius={loc.id: loc.radius for loc in w.locations},
                                   intentions=list(intentions) if intentions is not None else None)
        self.beliefs = {k: dict(v) for k, v in (beliefs or {"greg": HUMAN_BELIEF, "robot": ROBOT_BELIEF}).items()}
        self.contexts = dict(contexts or {})
        self.t = 0.0
        self.tick = 0
        self.body = body
        self.hand = (body[0] + 0.2, body[1], 1.0)
        self.objects = dict(objects or {"glass": GLASS, "bottle": BOTTLE})
        self.holding = None
        self.results = []
        self.detected = []
        self.warnings = []

    def frame(self) -> EntityFrame:
        h = self.human
        ents = [
            EntityState(id=h, kind=EntityKind.HUMAN, pose=Pose(position=Vec3(x=self.body[0], y=self.body[1]))),
            EntityState(id=f"{h}.body", kind=EntityKind.BODY_PART, parent=h, part="body",
                        pose=Pose(position=Vec3(x=self.body[0], y=self.body[1], z=1.0))),
            EntityState(id=f"{h}.right_hand", kind=EntityKind.BODY_PART, parent=h, part="right_hand",
                        pose=Pose(position=Vec3(x=self.hand[0], y=self.hand[1], z=self.hand[2]))),
        ]
        for oid, (x, y, z) in self.objects.items():
            ents.append(EntityState(id=oid, kind=EntityKind.OBJECT, pose=Pose(position=Vec3(x=x, y=y, z=z)),
                                    held_by=h if self.holding == oid else None))
        return EntityFrame(tick=self.tick, entities=ents)

    def step(self):
        self.tracker.update(self.frame(), self.t)
        for agent, state in self.beliefs.items():
            self.rec.set_belief(agent, state)
        res = self.rec.step(self.t, self.contexts)
        self.results.append((self.t, res))
        if res is not None:
            for d in res.detected:
                self.detected.append(d)
                for tr in d.postconditions:
                    for state in self.beliefs.values():
                        state[(tr.subject, tr.predicate)] = tr.value
                if d.action == "take":
                    self.holding = d.target
            if res.warning is not None:
                self.warnings.append(res.warning)
        self.t = round(self.t + DT, 6)
        self.tick += 1
        return res

    def _carry(self):
        if self.holding:
            self.objects[self.holding] = self.hand

    def walk_to(self, x, y, speed=1.0):
        while True:
            dx, dy = x - self.body[0], y - self.body[1]
            d = math.hypot(dx, dy)
            if d < 1e-6:
                return
            s = min(d, speed * DT)
            self.body = (self.body[0] + dx / d * s, self.body[1] + dy / d * s)
            self.hand = (self.body[0] + 0.2, self.body[1], 1.0)
            self._carry()
            self.step()

    def walk_until(self, x, y, predicate, speed=1.0):
        """Walk toward (x, y) until ``predicate(result)`` holds; returns that result (or None)."""
        while math.hypot(x - self.body[0], y - self.body[1]) > 1e-6:
            dx, dy = x - self.body[0], y - self.body[1]
            d = math.hypot(dx, dy)
            s = min(d, speed * DT)
            self.body = (self.body[0] + dx / d * s, self.body[1] + dy / d * s)
            self.hand = (self.body[0] + 0.2, self.body[1], 1.0)
            self._carry()
            res = self.step()
            if res is not None and predicate(res):
                return res
        return None

    def reach(self, target, speed=0.5, stop=0.0):
        """Move the hand toward ``target`` (a point) until within ``stop`` metres."""
        while True:
            d = math.dist(self.hand, target)
            if d <= stop + 1e-6:
                return
            s = min(d - stop, speed * DT)
            self.hand = tuple(h + (t - h) / d * s for h, t in zip(self.hand, target))
            self._carry()
            self.step()

    def retract(self, speed=0.5):
        self.reach((self.body[0] + 0.2, self.body[1], 1.0), speed)

    def wait(self, seconds):
        for _ in range(int(round(seconds / DT))):
            self.step()

    def last(self):
        return next(r for _, r in reversed(self.results) if r is not None)
