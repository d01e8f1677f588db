"""Situation assessment: entity poses in, symbolic facts of the robot's model out (thesis 3.4, 12.3).

:class:`SituationAssessment` turns each :class:`~schemas.perception.EntityFrame` into a
:class:`~schemas.facts.FactFrame`. Facts are ``(subject, predicate, value)``:

* single-valued thesis facts: ``isOn``, ``isIn``, ``isAt``, ``isInRoom``, ``isNextTo`` (nearest
  neighbour on the same surface), ``hasObject``, ``isMoving``, ``isMovingToward`` and
  ``isOrientedToward`` (best match), ``pose``; ``"none"`` when the relation holds for nothing;
* pairwise facts, whose predicate names the related entity after a colon and which are emitted
  only while true: ``cup isVisibleBy:greg true``, ``cup isReachableBy:robot true``,
  ``greg isMovingToward:table true``, ``greg isOrientedToward:robot true``, ``greg isIn:screen_area
  true``, ``greg isLookingAt:screen true``, ``table isNextTo:...``;
* distance classes of each human to each target, always emitted: ``greg distance:table close`` (body)
  and ``greg handDistance:glass medium`` (right hand), thresholds from the domain; the hand's distance
  to every other agent's hand too, ``greg handDistance:robot close`` (a give to the robot, 6.2.1);
* the non-geometric attributes the simulator perceives (``isOpen``, ``capacity``, ...); those the
  world file gives a piece of furniture also under the id of a location standing for it
  (``surface1 status cleaned`` for ``work_surface1``'s, the brackets domain).

Visibility, seeing inside containers and reachability are ray casts against the pybullet model
(:mod:`.perspective`, :mod:`.geometry`); reachability replaces the inverse kinematics of the
thesis (deviation documented in ``docs/observer.md``). Agents outside every room have left the
scene and perceive nothing.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from schemas.domain import Domain
from schemas.enums import DistanceClass, EntityKind, Observability
from schemas.facts import Fact, FactFrame, Value
from schemas.perception import EntityFrame, EntityState
from schemas.world import World

from .areas import PlacedArea, angle_between, point_in_polygon
from .geometry import AGENT_RADIUS, Body, GeometryScene, Vec, forward_of, near_distances, yaw_of
from .motion import MotionParams, MotionTracker
from .perception import CONTAINER_ATTRS, attribute, base_predicate, belief_predicates, perceivable
from .perspective import NEAR_MARGIN, PerspectiveTaking, _dist
from .placement import _best_holder, _local
from .robot_relative import HumanView, RobotRelative

NONE = "none"
HAND_PARTS = ("right_hand", "hand", "gripper", "left_hand")


@dataclass(frozen=True)
class AgentModel:
    """What situation assessment needs of an agent: its reach and field of view."""

    id: str
    kind: str = "human"
    reach: float = 0.75
    fov: float = 2.1
    height: float = 1.75
    vertical_fov: float = 2.0


@dataclass(frozen=True)
class Params:
    min_visible_fraction: float = 0.4
    view_range: float = 12.0
    next_to: float = 0.45
    oriented_angle: float = 0.35
    on_tolerance: float = 0.05
    touch_distance: float = 0.08
    handover_extension: float = 0.4
    motion: MotionParams = field(default_factory=MotionParams)


@dataclass
class AgentState:
    """An agent at one tick, from its body parts."""

    model: AgentModel
    body: Vec
    yaw: float
    eye: Vec
    gaze: Vec
    hand: Vec | None
    present: bool
    room: str | None


def _pos(e: EntityState) -> Vec:
    p = e.pose.position
    return (p.x, p.y, p.z)


def _quat(e: EntityState) -> tuple[float, float, float, float]:
    q = e.pose.orientation
    return (q.x, q.y, q.z, q.w)


class SituationAssessment(PerspectiveTaking):
    """The geometric-reasoning core. Pure: no bus; one call of :meth:`assess` per perception frame."""

    def __init__(self, world: World, domain: Domain | None = None, agents: list[AgentModel] | None = None,
                 params: Params | None = None, robot_id: str = "robot") -> None:
        self.world = world
        self.domain = domain or Domain(name="default")
        self.params = params or Params()
        self.robot_id = robot_id
        self.agents: dict[str, AgentModel] = {a.id: a for a in (agents or [])}
        self.scene = GeometryScene(world)
        self.locations = {loc.id: loc for loc in world.locations}
        self.location_of_furniture = {loc.furniture: loc.id for loc in world.locations if loc.furniture}
        furniture = {f.id: f for f in world.furniture}
        # A location standing for a piece of furniture names it for the attributes the world gives that
        # furniture: the brackets domain's [surface1, status, cleaned] is work_surface1's status.
        self.location_attributes: dict[str, tuple[str, tuple[str, ...]]] = {
            loc.id: (loc.furniture, tuple(sorted(furniture[loc.furniture].attributes)))
            for loc in world.locations
            if loc.furniture in furniture and furniture[loc.furniture].attributes and loc.id != loc.furniture}
        self.rooms = [(r.id, [tuple(p) for p in r.polygon]) for r in world.rooms]
        self.trackers: dict[str, MotionTracker] = {}
        self._lost: set[str] = set()
        self.robot_relative = RobotRelative(self.domain, robot_radius=AGENT_RADIUS["robot"],
                                            human_radius=AGENT_RADIUS["human"])
        self.beliefs = frozenset(belief_predicates(self.domain))
        self._since: dict[tuple[str, str], Fact] = {}
        self.since_changes: tuple[list[Fact], list[tuple[str, str]]] = ([], [])
        """Facts of the last frame whose value (and ``since``) changed, and keys no longer emitted."""
        self._held: dict[str, str] = {}
        self._see_inside: dict[str, set[str]] = {}
        self._loc_rooms: dict[str, str | None] = {}
        self._touches: set[tuple[str, str]] = set()
        self._rest: dict[tuple[str, str], Vec] = {}
        self._attr_cache: dict = {}
        self._perceived_cache: dict[tuple, list[str]] = {}
        self._spot_rooms: dict[tuple, str | None] = {}
        self._belief_order = sorted(self.beliefs)
        self._obs_cache: dict[str, Observability] = {}
        self._observability = {a: attr.observability for a, attr in self.domain.attributes.items()}
        for a in self.agents.values():
            self.scene.add_agent(a.id, a.kind, a.height)

    def close(self) -> None:
        self.scene.close()

    # -- helpers ------------------------------------------------------------------------------
    def room_of(self, p: Vec) -> str | None:
        for rid, poly in self.rooms:
            if point_in_polygon((p[0], p[1]), poly):
                return rid
        return None

    def _room_of_body(self, b: Body) -> str | None:
        """Room of a body, cached while it does not move."""
        key = (b.position[0], b.position[1])
        cached = b.extra.get("room")
        if cached is not None and cached[0] == key:
            return cached[1]
        r = self.room_of(b.position)
        b.extra["room"] = (key, r)
        return r

    def _room_of_location(self, lid: str) -> str | None:
        if lid not in self._loc_rooms:
            loc = self.locations[lid]
            self._loc_rooms[lid] = self.room_of((loc.position[0], loc.position[1], 0.0))
        return self._loc_rooms[lid]

    def _agent_model(self, entity: EntityState) -> AgentModel:
        if entity.id not in self.agents:
            kind = "robot" if entity.kind is EntityKind.ROBOT else "human"
            model = AgentModel(id=entity.id, kind=kind, reach=0.85 if kind == "robot" else 0.75,
                               fov=2.0 if kind == "robot" else 2.1, height=1.35 if kind == "robot" else 1.75)
            self.agents[entity.id] = model
            self.scene.add_agent(model.id, model.kind, model.height)
        return self.agents[entity.id]

    def _update_scene(self, frame: EntityFrame) -> tuple[dict[str, AgentState], dict[str, EntityState]]:
        parts: dict[str, dict[str, EntityState]] = {}
        agent_entities: dict[str, EntityState] = {}
        things: dict[str, EntityState] = {}
        for e in frame.entities:
            if e.kind is EntityKind.BODY_PART:
                if e.parent:
                    parts.setdefault(e.parent, {})[e.part or e.id.rsplit(".", 1)[-1]] = e
            elif e.kind in (EntityKind.HUMAN, EntityKind.ROBOT):
                agent_entities[e.id] = e
            elif e.kind in (EntityKind.OBJECT, EntityKind.FURNITURE):
                things[e.id] = e
        for agent_id in parts:
            if agent_id not in agent_entities:
                kind = EntityKind.ROBOT if agent_id == self.robot_id else EntityKind.HUMAN
                src = parts[agent_id].get("body") or next(iter(parts[agent_id].values()))
                agent_entities[agent_id] = EntityState(id=agent_id, kind=kind, pose=src.pose)
        self._held = {}
        for tid, e in things.items():
            if tid not in self.scene.bodies:
                self.scene.add_generic(tid, e.kind.value, _pos(e))
            self.scene.move(tid, _pos(e), yaw_of(_quat(e)))
            if "isOpen" in e.attributes and isinstance(e.attributes["isOpen"], bool):
                b = self.scene.bodies[tid]
                if b.is_open != e.attributes["isOpen"]:
                    self.scene.set_open(tid, e.attributes["isOpen"])
            if e.held_by:
                self._held[tid] = e.held_by
        self._track_lost(things)
        agents: dict[str, AgentState] = {}
        for aid, e in agent_entities.items():
            model = self._agent_model(e)
            p = parts.get(aid, {})
            body_e = p.get("body", e)
            body = _pos(body_e)
            yaw = yaw_of(_quat(body_e))
            head_e = p.get("head")
            if head_e is not None:
                eye, gaze = _pos(head_e), forward_of(_quat(head_e))
            else:
                eye, gaze = (body[0], body[1], model.height - 0.1), forward_of(_quat(body_e))
            hand_e = next((p[h] for h in HAND_PARTS if h in p), None)
            room = self.room_of(body)
            present = e.attributes.get("present", True) is not False and (not self.rooms or room is not None)
            torso = self.scene.bodies[aid]
            self.scene.move(aid, (body[0], body[1], torso.half[2] if present else -50.0), yaw)
            agents[aid] = AgentState(model=model, body=body, yaw=yaw, eye=eye, gaze=gaze,
                                     hand=_pos(hand_e) if hand_e else None, present=present, room=room)
        return agents, things

    def _track_lost(self, things: dict[str, EntityState]) -> None:
        """Objects the perception stopped reporting (7.2.1: it does not recognise them) are *lost*:
        no fact about them and nobody perceives them, so belief models keep what they held; their
        bodies leave the scene (they occlude nothing) until a frame reports them again."""
        if not any(e.kind is EntityKind.OBJECT for e in things.values()):
            return  # a frame without objects says nothing about them
        for bid, b in self.scene.bodies.items():
            if b.kind == "object" and bid not in things and bid not in self._lost:
                self._lost.add(bid)
                self.scene.move(bid, (b.position[0], b.position[1], -50.0), b.yaw)
        self._lost -= set(things)

    # -- the tick -----------------------------------------------------------------------------
    def assess(self, frame: EntityFrame, stamp: float | None = None,
               touches: set[tuple[str, str]] | frozenset = frozenset()) -> FactFrame:
        """Facts and per-agent perception of one frame (stamp: the frame's simulation time).
        ``touches``: ``(agent, entity)`` touch events of this tick, for the ``touch`` rule."""
        t = stamp if stamp is not None else (frame.header.stamp if frame.header else 0.0)
        self._touches = set(touches)
        agents, things = self._update_scene(frame)
        raw: dict[tuple[str, str], Value] = {}
        objects = [b for b in self.scene.bodies.values() if b.kind in ("object", "furniture") and b.id not in self._lost]
        self._placement_facts(objects, agents, raw)
        self._agent_facts(agents, objects, t, raw)
        visible = self._visibility(agents, objects)
        reachable = self._reachability(agents, objects)
        self._robot_relative_facts(agents, visible, t, raw)
        for aid, seen in visible.items():
            for eid in sorted(seen):  # sorted: set order varies between processes (hash seed)
                if eid != aid and eid not in self.locations and not eid.startswith("room:"):
                    raw[(eid, f"isVisibleBy:{aid}")] = True
        for aid, ents in reachable.items():
            for eid in sorted(ents):
                raw[(eid, f"isReachableBy:{aid}")] = True
        self._distance_facts(agents, objects, raw)
        self._hand_to_agent_facts(agents, raw)
        self._area_facts(agents, raw)
        for tid, e in things.items():
            for k, v in e.attributes.items():
                if k != "present":
                    raw[(tid, k)] = v
        for lid, (fid, keys) in self.location_attributes.items():
            for k in keys:
                if (fid, k) in raw:
                    raw[(lid, k)] = raw[(fid, k)]
        self._see_inside = self._inside_views(agents, visible, raw)
        perceived, perceived_attrs = self._perception(agents, visible, raw)
        self._remember_rest(objects, raw)
        hidden = self._hidden_places(agents, visible)
        return FactFrame(tick=frame.tick, facts=self._facts(raw, t), perceived=perceived,
                         perceived_attributes=perceived_attrs, hidden_places=hidden)

    def _facts(self, raw: dict[tuple[str, str], Value], t: float) -> list[Fact]:
        """The frame's facts in ``raw``'s order. A fact whose value (and value type) holds from the
        last frame is the last frame's object, ``since`` kept; only the changed ones are built (about
        15 of 4 800 per tick at 200 entities and 5 humans, issue 19), so the loop does one lookup
        per key and reuses ``raw``'s key tuples."""
        prev = self._since
        get = prev.get
        new_since: dict[tuple[str, str], Fact] = {}
        changed: list[Fact] = []
        since = max(t, 0.0)
        for key, v in raw.items():
            f = get(key)
            if f is None or (fv := f.value) != v or type(fv) is not type(v):
                p = key[1]
                obs = self._obs_cache.get(p)
                if obs is None:
                    obs = self._obs_cache[p] = self._observability.get(base_predicate(p), Observability.FULLY)
                f = Fact(subject=key[0], predicate=p, value=v, model="robot", observability=obs, since=since)
                changed.append(f)
            new_since[key] = f
        self.since_changes = (changed, [k for k in prev.keys() - new_since.keys()])
        self._since = new_since
        return list(new_since.values())

    # -- a restart (docs/reliability.md, State across restarts) ------------------------------------
    def state(self) -> dict:
        """What the next frames' facts depend on besides those frames, JSON-able, apart from the
        facts' onsets and the bodies' poses (:meth:`since_facts`, :meth:`poses` and their changes):
        each agent's motion window and filter, the robot-relative windows, where objects last lay
        free, and the lost objects. Everything else is computed from each frame alone."""
        return {"motion": {aid: tr.state() for aid, tr in self.trackers.items()},
                "relative": self.robot_relative.state(),
                "rest": [[oid, place, list(pos)] for (oid, place), pos in sorted(self._rest.items())],
                "lost": sorted(self._lost)}

    def since_facts(self) -> list[Fact]:
        """The last frame's facts, whose ``since`` the next frames keep while the value holds."""
        return list(self._since.values())

    def poses(self, ids=None) -> dict[str, list]:
        """``id -> [kind, x, y, z, yaw, is_open]`` of the geometric model's bodies (all, or ``ids``).
        A body keeps its pose when a frame moves it by less than 0.1 mm, so the model's poses are
        state, not a copy of the last frame."""
        bodies = self.scene.bodies
        out = {}
        for bid in (bodies if ids is None else ids):
            b = bodies.get(bid)
            if b is not None:
                out[bid] = [b.kind, *b.position, b.yaw, bool(b.is_open)]
        return out

    def restore(self, state: dict, facts: list[Fact], poses: dict[str, list]) -> None:
        """Continue from :meth:`state`, :meth:`since_facts` and :meth:`poses` of an earlier process
        (same run): the next frames give the facts the earlier process would have given."""
        self.trackers = {aid: MotionTracker.restored(doc, self.params.motion) for aid, doc in state.get("motion", {}).items()}
        self.robot_relative.restore(state.get("relative", {}))
        self._rest = {(oid, place): (float(p[0]), float(p[1]), float(p[2])) for oid, place, p in state.get("rest", [])}
        for bid, (kind, x, y, z, yaw, is_open) in poses.items():
            b = self.scene.bodies.get(bid)
            if b is None:
                if kind not in ("object", "furniture"):
                    continue  # an agent the world does not name: added again by the frame that shows it
                b = self.scene.add_generic(bid, kind, (float(x), float(y), float(z)))
            if b.is_open != bool(is_open):
                self.scene.set_open(bid, bool(is_open))
            self.scene.move(bid, (float(x), float(y), float(z)), float(yaw), exact=True)
        self._lost = set(state.get("lost", []))
        self._since = {f.key: f for f in facts}
        self.scene.moved.clear()

    # -- placement: isOn, isIn, isAt, isNextTo, hasObject ----------------------------------------
    @staticmethod
    def _in_container_mask(o: dict, c: dict) -> np.ndarray:
        """(objects x containers): the object's centre is inside the container's box, its bottom
        not below the container's floor, and the container is clearly bigger than the object."""
        lx, ly, dz = _local(o["pos"], c)
        return ((np.abs(lx) <= c["half"][None, :, 0]) & (np.abs(ly) <= c["half"][None, :, 1])
                & (dz >= -c["half"][None, :, 2]) & (dz <= c["half"][None, :, 2] + 0.02)
                & (o["bottom"][:, None] >= c["bottom"][None, :] - 0.02)
                & (c["area"][None, :] > 0.5 * o["area"][:, None]) & o["other"](c))

    def _on_surface_mask(self, o: dict, s: dict) -> np.ndarray:
        """(objects x surfaces): the object's bottom within ``on_tolerance`` of the surface's top and
        its centre over the surface's footprint (2 cm margin)."""
        tol = self.params.on_tolerance
        lx, ly, _ = _local(o["pos"], s)
        gap = o["bottom"][:, None] - s["top"][None, :]
        return ((np.abs(lx) <= s["half"][None, :, 0] + 0.02) & (np.abs(ly) <= s["half"][None, :, 1] + 0.02)
                & (np.abs(gap) <= tol) & o["other"](s))

    def _location_at(self, p: Vec) -> str:
        best, bd = NONE, math.inf
        for loc in self.locations.values():
            d = math.hypot(p[0] - loc.position[0], p[1] - loc.position[1])
            if d <= loc.radius and d < bd:
                best, bd = loc.id, d
        return best

    def _placement_facts(self, objects: list[Body], agents: dict[str, AgentState],
                         raw: dict[tuple[str, str], Value]) -> None:
        containers = [b for b in objects if b.container]
        surfaces = [b for b in objects if b.surface]
        on: dict[str, str] = {}
        inside: dict[str, str] = {}
        movable = [b for b in objects if b.kind == "object"]
        free = [b for b in movable if not self._held.get(b.id)]
        cont = _best_holder(free, containers, self._in_container_mask)
        supp = _best_holder(free, surfaces, self._on_surface_mask, by_gap=True)
        for b in movable:
            if self._held.get(b.id):
                raw[(b.id, "isOn")] = NONE
                raw[(b.id, "isIn")] = NONE
        for i, b in enumerate(free):
            c = cont[i]
            if c is not None:
                inside[b.id] = c.id
                raw[(b.id, "isIn")] = c.id
                raw[(b.id, "isOn")] = NONE
                continue
            raw[(b.id, "isIn")] = NONE
            sup = supp[i]
            raw[(b.id, "isOn")] = sup.id if sup else NONE
            if sup:
                on[b.id] = sup.id
        cache: dict[str, str] = {}

        def loc_of(eid: str, depth: int = 0) -> str:
            if eid in cache:
                return cache[eid]
            b = self.scene.bodies[eid]
            if eid in self._held:
                r = self._held[eid]
            elif eid in inside and depth < 5:
                r = loc_of(inside[eid], depth + 1)
            elif eid in on and on[eid] in self.location_of_furniture:
                r = self.location_of_furniture[on[eid]]
            elif eid in self.location_of_furniture:
                r = self.location_of_furniture[eid]
            else:
                r = self._location_at(b.position)
            cache[eid] = r
            return r

        for b in objects:
            raw[(b.id, "isAt")] = loc_of(b.id)
            if b.kind == "object":
                holder = self.scene.bodies.get(self._held.get(b.id, ""))
                room = self._room_of_body(holder if holder is not None else b)
                raw[(b.id, "isInRoom")] = room or NONE
        by_surface: dict[str, list[str]] = {}
        for oid, sid in on.items():
            by_surface.setdefault(sid, []).append(oid)
        for sid, ids in by_surface.items():
            for a in ids:
                pa = self.scene.bodies[a].position
                best, bd = NONE, math.inf
                for o in ids:
                    if o == a:
                        continue
                    po = self.scene.bodies[o].position
                    d = math.hypot(pa[0] - po[0], pa[1] - po[1])
                    if d <= self.params.next_to:
                        raw[(a, f"isNextTo:{o}")] = True
                        if d < bd:
                            best, bd = o, d
                raw[(a, "isNextTo")] = best
        holding: dict[str, str] = {}
        for oid, aid in self._held.items():
            holding.setdefault(aid, oid)
        for aid in agents:
            raw[(aid, "hasObject")] = holding.get(aid, NONE)

    # -- agents: isAt, isInRoom, isMoving, isMovingToward, isOrientedToward, pose ----------------
    def _agent_facts(self, agents: dict[str, AgentState], objects: list[Body], t: float,
                     raw: dict[tuple[str, str], Value]) -> None:
        """Vectorised over targets (issue 19): numpy finds the targets near a threshold, and each of
        those is decided with the scalar formulas (:meth:`MotionTracker.approach_rate`,
        :func:`angle_between`), so the facts are those of the per-target loop."""
        targets: list[tuple[str, tuple[float, float]]] = [(b.id, (b.position[0], b.position[1])) for b in objects]
        targets += [(lid, (loc.position[0], loc.position[1])) for lid, loc in self.locations.items()]
        targets += [(aid, (a.body[0], a.body[1])) for aid, a in agents.items() if a.present]
        xy = np.array([p for _, p in targets], dtype=float).reshape(-1, 2)
        toward_speed = self.params.motion.toward_speed
        view, oriented = self.params.view_range, self.params.oriented_angle
        for aid, a in agents.items():
            raw[(aid, "isAt")] = self._location_at(a.body) if a.present else NONE
            raw[(aid, "isInRoom")] = a.room or NONE
            tracker = self.trackers.get(aid)
            if tracker is None:
                tracker = self.trackers[aid] = MotionTracker(params=self.params.motion)
            moving = tracker.update(t, (a.body[0], a.body[1]))
            raw[(aid, "isMoving")] = moving
            best_toward, best_rate = NONE, 0.0
            best_orient, best_angle = NONE, math.inf
            if a.present and len(targets):
                toward: set[int] = set()
                old = tracker.past() if moving else None
                if old is not None:
                    t0, (x0, y0) = old
                    t1, (x1, y1) = tracker.history[-1]
                    rate = (np.hypot(xy[:, 0] - x0, xy[:, 1] - y0) - np.hypot(xy[:, 0] - x1, xy[:, 1] - y1)) / (t1 - t0)
                    toward = set(np.flatnonzero(rate > toward_speed - NEAR_MARGIN).tolist())
                dx, dy = xy[:, 0] - a.body[0], xy[:, 1] - a.body[1]
                dist = np.hypot(dx, dy)
                ang = np.arctan2(dy, dx) - a.yaw
                ang = np.abs(np.arctan2(np.sin(ang), np.cos(ang)))
                orient = set(np.flatnonzero((dist >= 0.05 - NEAR_MARGIN) & (dist <= view + NEAR_MARGIN)
                                            & (ang <= oriented + 1e-6)).tolist())
                for i in sorted(toward | orient):
                    tid, p = targets[i]
                    if tid == aid:
                        continue
                    if i in toward:
                        r = tracker.approach_rate(p)
                        if r > toward_speed:
                            raw[(aid, f"isMovingToward:{tid}")] = True
                            if r > best_rate:
                                best_toward, best_rate = tid, r
                    if i in orient:
                        d = math.hypot(p[0] - a.body[0], p[1] - a.body[1])
                        if d < 0.05 or d > view:
                            continue
                        g = angle_between(a.yaw, (a.body[0], a.body[1]), p)
                        if g <= oriented:
                            raw[(aid, f"isOrientedToward:{tid}")] = True
                            if g < best_angle:
                                best_orient, best_angle = tid, g
            raw[(aid, "isMovingToward")] = best_toward
            raw[(aid, "isOrientedToward")] = best_orient
            raw[(aid, "pose")] = self._pose(a)

    def _robot_relative_facts(self, agents: dict[str, AgentState], visible: dict[str, set[str]], t: float,
                              raw: dict[tuple[str, str], Value]) -> None:
        """humanDistance, humanArm, humanOrientation, humanDistanceVariation of 7.5 (:mod:`.robot_relative`)."""
        robot = agents.get(self.robot_id)
        if robot is None or robot.hand is None:
            return
        seen = visible.get(self.robot_id, set())
        views = [HumanView(aid, a.body, a.eye, a.gaze, a.hand, a.present, aid in seen)
                 for aid, a in agents.items() if a.model.kind == "human"]
        raw.update(self.robot_relative.facts(t, views, robot.body, robot.eye, robot.hand))

    def _pose(self, a: AgentState) -> str:
        """``handover`` when the hand is extended forward at chest height, else ``rest``."""
        if a.hand is None:
            return "rest"
        dx, dy = a.hand[0] - a.body[0], a.hand[1] - a.body[1]
        forward = dx * math.cos(a.yaw) + dy * math.sin(a.yaw)
        chest = 0.45 * a.model.height <= a.hand[2] <= 0.9 * a.model.height
        return "handover" if forward >= self.params.handover_extension and chest else "rest"

    # -- distances and areas ---------------------------------------------------------------------
    def _distance_facts(self, agents: dict[str, AgentState], objects: list[Body],
                        raw: dict[tuple[str, str], Value]) -> None:
        """Distance classes of each human's body (xy, to the nearest point of the target's box) and
        right hand (3D) to every object and piece of furniture, and body to every location."""
        body_th, hand_th = self.domain.body_distance, self.domain.hand_distance
        if objects:
            centre = np.array([b.position for b in objects], dtype=float)
            half = np.array([b.half for b in objects], dtype=float)
            yaw = np.array([b.yaw for b in objects], dtype=float)
            c, s_ = np.cos(-yaw), np.sin(-yaw)
            rooms = [self._room_of_body(b) for b in objects]

        def dists(q: Vec, planar: bool) -> np.ndarray:
            d = np.asarray(q, dtype=float) - centre
            lx, ly = c * d[:, 0] - s_ * d[:, 1], s_ * d[:, 0] + c * d[:, 1]
            ex = np.abs(lx) - half[:, 0]
            ey = np.abs(ly) - half[:, 1]
            out = np.maximum(ex, 0) ** 2 + np.maximum(ey, 0) ** 2
            if not planar:
                out += np.maximum(np.abs(d[:, 2]) - half[:, 2], 0) ** 2
            return np.sqrt(out)

        labels = [cls.value for cls in DistanceClass]
        far = DistanceClass.OUT_OF_RANGE.value

        def classes(d: np.ndarray, th) -> list[str]:
            idx = np.searchsorted(np.array([th.close, th.medium, th.far]), d, side="left")
            return [labels[i] for i in idx]

        for aid, a in agents.items():
            if a.model.kind != "human":
                continue
            if objects:
                body = classes(dists(a.body, True), body_th)
                hand = classes(dists(a.hand, False), hand_th) if a.hand is not None else None
                for i, b in enumerate(objects):
                    other_room = self.rooms and b.id not in self._held and rooms[i] not in (None, a.room)
                    if not a.present or other_room:
                        raw[(aid, f"distance:{b.id}")] = far
                        raw[(aid, f"handDistance:{b.id}")] = far
                        continue
                    raw[(aid, f"distance:{b.id}")] = body[i]
                    if hand is not None:
                        raw[(aid, f"handDistance:{b.id}")] = hand[i]
            for lid, loc in self.locations.items():
                d = math.hypot(loc.position[0] - a.body[0], loc.position[1] - a.body[1])
                same = not self.rooms or self._room_of_location(lid) in (None, a.room)
                cls = body_th.classify(d) if a.present and same else DistanceClass.OUT_OF_RANGE
                raw[(aid, f"distance:{lid}")] = cls.value

    def _hand_to_agent_facts(self, agents: dict[str, AgentState], raw: dict[tuple[str, str], Value]) -> None:
        """``greg handDistance:robot close``: each human's right hand (3D) to every other agent's hand, or its
        body at hand height when it has no hand, with the hand thresholds. A human giving to the robot
        reaches for its gripper: intention recognition needs this distance to detect the give (6.2.1)."""
        th = self.domain.hand_distance
        far = DistanceClass.OUT_OF_RANGE.value
        for aid, a in agents.items():
            if a.model.kind != "human":
                continue
            for oid, o in agents.items():
                if oid == aid:
                    continue
                if a.hand is None or not a.present or not o.present or (self.rooms and a.room != o.room):
                    raw[(aid, f"handDistance:{oid}")] = far
                    continue
                target = o.hand if o.hand is not None else (o.body[0], o.body[1], a.hand[2])
                raw[(aid, f"handDistance:{oid}")] = th.classify(math.dist(a.hand, target)).value

    def _area_facts(self, agents: dict[str, AgentState], raw: dict[tuple[str, str], Value]) -> None:
        for area in self.world.areas:
            anchor = None
            if area.attached_to is not None:
                if area.attached_to in agents:
                    a = agents[area.attached_to]
                    anchor = (a.body[0], a.body[1], a.yaw)
                elif area.attached_to in self.scene.bodies:
                    b = self.scene.bodies[area.attached_to]
                    anchor = (b.position[0], b.position[1], b.yaw)
                else:
                    continue
            placed = PlacedArea(area, anchor)
            target = None
            if area.target is not None:
                if area.target in agents:
                    target = (agents[area.target].body[0], agents[area.target].body[1])
                elif area.target in self.scene.bodies:
                    p = self.scene.bodies[area.target].position
                    target = (p[0], p[1])
                elif area.target in self.locations:
                    target = tuple(self.locations[area.target].position)
            for aid, a in agents.items():
                if aid == area.attached_to or not a.present:
                    continue
                xy = (a.body[0], a.body[1])
                if placed.contains(xy):
                    raw[(aid, f"isIn:{area.id}")] = True
                    if area.target is not None and placed.looking_at(xy, a.yaw, target):
                        raw[(aid, f"isLookingAt:{area.target}")] = True

    # -- per-agent perception ----------------------------------------------------------------------
    def _perceived_preds(self, is_container: bool, inside_self: bool, has_container: bool, container_seen: bool,
                         container_inside: bool, touching: bool) -> list[str]:
        """The belief attributes an agent perceives of one seen entity by the rules of 3.2.1, for one
        combination of what decides them (cached: a few combinations cover every entity)."""
        key = (is_container, inside_self, has_container, container_seen, container_inside, touching)
        out = self._perceived_cache.get(key)
        if out is None:
            out = []
            for pred in self._belief_order:
                attr = self._attr_cache.get(pred)
                if attr is None:
                    attr = self._attr_cache[pred] = attribute(self.domain, pred)
                is_cont = is_container and pred in CONTAINER_ATTRS
                see_through = inside_self if is_cont else container_inside
                if perceivable(attr, entity_visible=True, container=None if is_cont or not has_container else "c",
                               container_visible=container_seen, container_see_through=see_through,
                               touching=touching, is_container=is_cont):
                    out.append(pred)
            if is_container and inside_self and "contents" not in out:
                out.append("contents")
            self._perceived_cache[key] = out
        return list(out)

    def _perception(self, agents: dict[str, AgentState], visible: dict[str, set[str]],
                    raw: dict[tuple[str, str], Value]) -> tuple[dict[str, list[str]], dict[str, dict[str, list[str]]]]:
        perceived: dict[str, list[str]] = {}
        attrs: dict[str, dict[str, list[str]]] = {}
        bodies = self.scene.bodies
        for aid, seen in visible.items():
            a = agents[aid]
            inside = self._see_inside.get(aid, set())
            perceived[aid] = sorted(seen)
            mine: dict[str, list[str]] = {}
            entities = [eid for eid in seen if eid not in self.locations and eid != a.room]
            near: set[str] = set()
            if a.hand is not None:
                with_body = [bodies[eid] for eid in entities if eid in bodies]
                close = near_distances(with_body, a.hand) <= self.params.touch_distance + NEAR_MARGIN
                near = {with_body[i].id for i in np.flatnonzero(close).tolist()}
            for eid in entities:
                b = bodies.get(eid)
                cont = raw.get((eid, "isIn"))
                cbody = bodies.get(cont) if isinstance(cont, str) and cont != NONE else None
                touching = self._held.get(eid) == aid or (aid, eid) in self._touches or (
                    eid in near and _dist(b.closest_point(a.hand), a.hand) <= self.params.touch_distance)
                mine[eid] = self._perceived_preds(
                    b is not None and b.container, eid in inside, cbody is not None,
                    cbody is not None and cbody.id in seen, cbody is not None and cbody.id in inside, touching)
            attrs[aid] = mine
        return perceived, attrs
