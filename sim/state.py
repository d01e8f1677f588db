"""The simulated world state: where every object is, what holds it, and spatial look-ups.

Objects rest on a surface or the floor, sit in a container, or are held by a hand; a held or
contained object follows its holder (a taken object follows the hand, thesis 5.2.2.1). The
look-ups give agents somewhere to stand (an approach point from which a target is within arm's
reach), free spots on surfaces, the named location of an entity (``isAt``) and its room.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from schemas.facts import Value
from schemas.world import World

from .agents import Agent, Human, Robot
from .geometry import Footprint, Vec2, Vec3, dist2, dist3, plan_path
from .scene import Scene, shape_extents

SPOT_CLEARANCE = 1.0
"""Metres between the spot a move to a location picks and another agent (standing or walking there):
two bodies (0.3 m each) and the safety distance of the robot's arm (0.3 m, 7.3) with a margin."""


class SimError(Exception):
    """A timeline step or robot command that cannot be done; the text says why."""


@dataclass
class ObjectState:
    id: str
    position: Vec3
    yaw: float = 0.0
    parent: str | None = None
    """Agent id (held), container id (inside) or support id (on); None: on the floor."""
    relation: str = "floor"
    """'held', 'in', 'on' or 'floor'."""
    offset: Vec3 = (0.0, 0.0, 0.0)
    attributes: dict[str, Value] = field(default_factory=dict)


def point_in_polygon(p: Vec2, poly: list[list[float]]) -> bool:
    inside = False
    n = len(poly)
    for i in range(n):
        (x1, y1), (x2, y2) = poly[i], poly[(i + 1) % n]
        if (y1 > p[1]) != (y2 > p[1]):
            xi = x1 + (p[1] - y1) * (x2 - x1) / (y2 - y1)
            if p[0] < xi:
                inside = not inside
    return inside


class WorldState:
    """Objects, furniture and agents of one simulation, on top of a pybullet :class:`Scene`."""

    def __init__(self, world: World, scene: Scene, humans: dict[str, Human], robot: Robot) -> None:
        self.world = world
        self.scene = scene
        self.humans = humans
        self.robot = robot
        self.agents: dict[str, Agent] = {robot.id: robot, **humans}
        self.furniture = {f.id: f for f in world.furniture}
        self.objects_spec = {o.id: o for o in world.objects}
        self.locations = {loc.id: loc for loc in world.locations}
        self.rooms = {r.id: r for r in world.rooms}
        self.open: dict[str, bool] = {}
        self.attributes: dict[str, dict[str, Value]] = {}
        for f in world.furniture:
            self.attributes[f.id] = dict(f.attributes)
            if f.container or f.shape.kind == "container":
                self.open[f.id] = f.open if f.openable else True
        self.objects: dict[str, ObjectState] = {}
        for o in world.objects:
            self.objects[o.id] = ObjectState(o.id, (0.0, 0.0, 0.0), o.yaw, attributes=dict(o.attributes))
            if o.container:
                self.open[o.id] = o.open if o.openable else True
        self._place_initial()

    def attribute_holder(self, entity: str) -> str | None:
        """The entity that carries ``entity``'s non-physical attributes, or None if none does.

        An object or a piece of furniture carries its own. A location standing for a piece of
        furniture (``Location.furniture``) is that furniture for its attributes: the brackets domain
        names a work surface by its location ``surface1``, whose furniture ``work_surface1`` has the
        ``status``."""
        if entity in self.objects or entity in self.attributes:
            return entity
        loc = self.locations.get(entity)
        if loc is not None and loc.furniture is not None and loc.furniture in self.attributes:
            return loc.furniture
        return None

    # -- initial placement ------------------------------------------------------------------
    def half_height(self, oid: str) -> float:
        return shape_extents(self.objects_spec[oid].shape)[2]

    def _place_initial(self) -> None:
        done: set[str] = set()

        def place(oid: str, stack: tuple[str, ...] = ()) -> None:
            if oid in done:
                return
            if oid in stack:
                raise SimError(f"object '{oid}' is placed on/in itself through {' -> '.join(stack)}")
            spec = self.objects_spec[oid]
            st = self.objects[oid]
            at = spec.at
            hz = self.half_height(oid)
            if at.position is not None:
                st.position = (at.position[0], at.position[1], at.position[2] + hz)
                st.relation, st.parent = "floor", None
            elif at.held_by is not None:
                if at.held_by not in self.agents:
                    raise SimError(f"object '{oid}' is held by unknown agent '{at.held_by}'")
                agent = self.agents[at.held_by]
                agent.holding = oid
                st.relation, st.parent = "held", agent.id
                st.offset = (0.0, 0.0, -0.02)
            else:
                ref = at.on or at.inside
                assert ref is not None
                if ref in self.objects:
                    place(ref, stack + (oid,))
                base = self.entity_center(ref)
                top_or_floor = self._inner_floor(ref) if at.inside else self._top(ref)
                st.position = (base[0] + at.offset[0], base[1] + at.offset[1], top_or_floor + hz)
                st.relation = "in" if at.inside else "on"
                st.parent = ref
                if ref in self.objects:
                    st.offset = tuple(a - b for a, b in zip(st.position, base))  # type: ignore[assignment]
            if st.relation != "held":
                # its body goes there now: what is placed on or in it reads its top / inner floor from the scene
                self.scene.set_pose(oid, st.position, st.yaw)
            done.add(oid)

        for oid in self.objects:
            place(oid)
        for oid, st in self.objects.items():
            if st.relation != "held":
                self.scene.set_pose(oid, st.position, st.yaw)
        for cid, is_open in self.open.items():
            self.scene.set_open(cid, is_open)

    # -- geometry look-ups ------------------------------------------------------------------
    def _top(self, eid: str) -> float:
        return self.scene.top(eid)

    def _inner_floor(self, eid: str) -> float:
        b = self.scene.bodies[eid]
        return self.scene.bottom(eid) + b.floor

    def entity_center(self, eid: str) -> Vec3:
        if eid in self.objects:
            return self.objects[eid].position
        if eid in self.furniture:
            return tuple(self.scene.bodies[eid].position)  # type: ignore[return-value]
        raise SimError(f"unknown entity '{eid}'")

    def point_of(self, eid: str) -> Vec3:
        """Where a hand or a gaze goes for ``eid``: object centre, furniture top, agent torso, part."""
        if "." in eid:
            agent_id, part = eid.split(".", 1)
            a = self.agents.get(agent_id)
            if a is None:
                raise SimError(f"unknown agent '{agent_id}' in '{eid}'")
            if part in ("head",):
                return a.head_position()
            if part in ("right_hand", "hand"):
                return a.hand
            return self.agent_point(a)
        if eid in self.agents:
            return self.agent_point(self.agents[eid])
        if eid in self.objects:
            st = self.objects[eid]
            return st.position
        if eid in self.furniture:
            b = self.scene.bodies[eid]
            return (b.position[0], b.position[1], self._top(eid))
        if eid in self.locations:
            loc = self.locations[eid]
            if loc.furniture and loc.furniture in self.furniture:
                return self.point_of(loc.furniture)
            return (loc.position[0], loc.position[1], 0.8)
        if eid in self.rooms:
            poly = self.rooms[eid].polygon
            return (sum(p[0] for p in poly) / len(poly), sum(p[1] for p in poly) / len(poly), 1.0)
        raise SimError(f"unknown entity '{eid}'")

    @staticmethod
    def agent_point(a: Agent) -> Vec3:
        if isinstance(a, Human):
            return a.torso()
        return (a.x, a.y, 0.8)

    def known(self, eid: str) -> bool:
        base = eid.split(".", 1)[0]
        return base in self.agents or base in self.objects or base in self.furniture or base in self.locations \
            or base in self.rooms

    def obstacles(self, exclude: set[str] = frozenset()) -> list[Footprint]:  # type: ignore[assignment]
        """Footprints agents walk around: furniture and objects standing on the floor."""
        obs = [self.scene.footprint(f) for f in self.furniture if f not in exclude]
        obs += [self.scene.footprint(o) for o, st in self.objects.items() if st.relation == "floor" and o not in exclude]
        return obs

    def support_footprint(self, eid: str) -> Footprint | None:
        """The footprint an agent must stand outside of to reach ``eid``."""
        if eid in self.furniture:
            return self.scene.footprint(eid)
        if eid in self.objects:
            st = self.objects[eid]
            if st.relation == "floor":
                return self.scene.footprint(eid)
            if st.relation in ("on", "in") and st.parent is not None:
                return self.support_footprint(st.parent)
        if eid in self.locations:
            loc = self.locations[eid]
            if loc.furniture and loc.furniture in self.furniture:
                return self.scene.footprint(loc.furniture)
        return None

    def approach(self, agent: Agent, target: str, *, reach: bool = True, inside: bool = False) -> tuple[Vec2, float]:
        """Where ``agent`` stands to act on ``target``, and the yaw that faces it.

        With ``inside`` (the robot's ``move`` to a location), a spot by the location's furniture
        is chosen inside the location, so that the move's effect (``isAt``) holds on arrival.

        With ``reach``, the spot leaves the target within arm's reach (measured from the
        shoulder at that spot); the closest such spot on the inflated footprint of the target's
        support is chosen. Agents and free points get a social stand-off instead.
        """
        margin = agent.radius + 0.08
        point = self.point_of(target)
        base = target.split(".", 1)[0]
        held = self.objects.get(base)
        if held is not None and held.relation == "held" and held.parent in self.agents and held.parent != agent.id:
            base = held.parent  # an object in someone's hand: go to that agent
        fp = None if base in self.agents else self.support_footprint(target)
        obstacles = [o for o in self.obstacles() if fp is None or o.id != fp.id]
        if fp is None:
            standoff = (0.55 if base != target.split(".", 1)[0] or "." in target else 0.8) if base in self.agents else 0.0
            if base in self.locations and not reach:
                goal = (point[0], point[1])
                for o in obstacles:
                    if o.inflate(margin).contains(goal):
                        goal = o.nearest_outside(agent.xy, margin)
            else:
                d = dist2(agent.xy, point)
                if d <= standoff + 1e-6:
                    goal = agent.xy
                else:
                    k = (d - standoff) / d
                    goal = (agent.xy[0] + (point[0] - agent.xy[0]) * k, agent.xy[1] + (point[1] - agent.xy[1]) * k)
            return goal, math.atan2(point[1] - goal[1], point[0] - goal[0]) if dist2(goal, point) > 1e-6 else agent.yaw
        horiz = agent.horizontal_reach(point[2]) - 0.05
        cands = [p for p in fp.boundary(margin, 0.05) if not any(o.inflate(margin).contains(p) for o in obstacles)]
        if reach:
            ok = [p for p in cands if dist2(self._shoulder_at(agent, p, point), point) <= horiz]
        elif inside and base in self.locations:
            # a move to a location ends inside it (its isAt), at the side of its furniture nearest the agent
            loc = self.locations[base]
            ok = [p for p in cands if dist2(p, loc.position) <= loc.radius - 0.1] or cands
            # not where another agent stands or is walking to (two agents meeting at the table for a
            # handover would stand in each other's way: the robot pauses for safety, 7.3)
            taken = [q for a in self.agents.values() if a is not agent
                     for q in (a.xy, getattr(a, "walking_to", None)) if q is not None]
            ok = [p for p in ok if all(dist2(p, q) >= SPOT_CLEARANCE for q in taken)] or ok
        else:
            ok = cands
        pool = ok or cands or [fp.nearest_outside(agent.xy, margin)]
        here_ok = reach and not fp.inflate(margin - 0.01).contains(agent.xy) and agent.can_reach(point, -0.05) \
            and not any(o.inflate(margin).contains(agent.xy) for o in obstacles)
        if here_ok:
            goal = agent.xy
        elif ok or not reach:
            goal = min(pool, key=lambda p: (dist2(p, agent.xy), p))
        else:
            goal = min(pool, key=lambda p: (dist2(p, point), p))
        return goal, math.atan2(point[1] - goal[1], point[0] - goal[0])

    @staticmethod
    def _shoulder_at(agent: Agent, p: Vec2, target: Vec3) -> Vec2:
        yaw = math.atan2(target[1] - p[1], target[0] - p[0])
        return (p[0] + math.sin(yaw) * 0.2, p[1] - math.cos(yaw) * 0.2)

    def path(self, agent: Agent, goal: Vec2) -> list[Vec2]:
        return plan_path(agent.xy, goal, self.obstacles(), agent.radius + 0.05)

    def location_of(self, p: Vec3 | Vec2) -> str | None:
        """The named location (``isAt``) a point lies in: the closest centre among those containing it."""
        inside = [(dist2(p, loc.position), loc.id) for loc in self.world.locations if dist2(p, loc.position) <= loc.radius]
        if inside:
            return min(inside)[1]
        near = [(dist2(p, loc.position) - loc.radius, loc.id) for loc in self.world.locations]
        return min(near)[1] if near else None

    def entity_location(self, eid: str) -> str | None:
        if eid in self.locations:
            return eid
        if eid in self.agents:
            return self.location_of(self.agents[eid].xy)
        return self.location_of(self.point_of(eid))

    def room_of(self, p: Vec2) -> str | None:
        for r in self.world.rooms:
            if point_in_polygon(p, r.polygon):
                return r.id
        return None

    def free_spot(self, support: str | None, near: Vec2, radius: float, exclude: str, around: Vec2 | None = None) -> Vec2:
        """A spot on ``support`` (a surface; None: the floor around ``around``) free of other objects."""
        others = [(st.position, self._radius(o)) for o, st in self.objects.items()
                  if o != exclude and st.relation != "held" and (support is None or st.parent == support)]
        if support is not None:
            fp = self.scene.footprint(support)
            inset = radius + 0.03
            cands = []
            nx, ny = max(1, int((fp.hx - inset) * 2 / 0.05)), max(1, int((fp.hy - inset) * 2 / 0.05))
            for i in range(nx + 1):
                for j in range(ny + 1):
                    lx = -fp.hx + inset + i * (2 * (fp.hx - inset)) / nx if fp.hx > inset else 0.0
                    ly = -fp.hy + inset + j * (2 * (fp.hy - inset)) / ny if fp.hy > inset else 0.0
                    cands.append(fp.to_world((lx, ly)))
        else:
            cx, cy = around or near
            cands = [(cx, cy)] + [(cx + r * math.cos(a * math.pi / 8), cy + r * math.sin(a * math.pi / 8))
                                  for r in (0.2, 0.4, 0.6) for a in range(16)]
            obs = self.obstacles()
            cands = [c for c in cands if not any(o.inflate(radius).contains(c) for o in obs)] or cands
        free = [c for c in cands if all(dist2(c, p) >= radius + r + 0.02 for p, r in others)]
        pool = free or cands
        return min(pool, key=lambda c: (dist2(c, near), c))

    def _radius(self, oid: str) -> float:
        hx, hy, _ = shape_extents(self.objects_spec[oid].shape)
        return math.hypot(hx, hy)

    # -- objects follow their holders -------------------------------------------------------
    def resolve(self) -> None:
        """Recompute positions of held and contained objects, holders first, and move bodies."""
        done: set[str] = set()

        def upd(oid: str, depth: int = 0) -> None:
            if oid in done or depth > 20:
                return
            st = self.objects[oid]
            if st.relation == "held" and st.parent in self.agents:
                h = self.agents[st.parent].hand
                st.position = (h[0] + st.offset[0], h[1] + st.offset[1], h[2] + st.offset[2])
            elif st.relation in ("in", "on") and st.parent in self.objects:
                upd(st.parent, depth + 1)
                p = self.objects[st.parent].position
                st.position = (p[0] + st.offset[0], p[1] + st.offset[1], p[2] + st.offset[2])
            done.add(oid)
            self.scene.set_pose(oid, st.position, st.yaw)

        for oid in self.objects:
            upd(oid)

    def held_by(self, agent_id: str) -> list[str]:
        """The objects ``agent_id`` holds, the one in his grip (``holding``, the last taken) first."""
        agent = self.agents.get(agent_id)
        held = [o for o, st in self.objects.items() if st.relation == "held" and st.parent == agent_id]
        if agent is not None and agent.holding in held:
            held.remove(agent.holding)
            held.insert(0, agent.holding)
        return held

    def holds(self, agent_id: str, oid: str | None) -> bool:
        st = self.objects.get(oid) if oid is not None else None
        return st is not None and st.relation == "held" and st.parent == agent_id

    def _let_go(self, oid: str) -> None:
        """``oid`` leaves its holder's hand: his grip goes to what else he carries (or nothing)."""
        st = self.objects[oid]
        if st.relation == "held" and st.parent in self.agents:
            holder = self.agents[st.parent]
            st.relation = "floor"  # out of the hand for held_by; the caller sets where it goes
            if holder.holding == oid:
                rest = self.held_by(holder.id)
                holder.holding = rest[0] if rest else None
            self._arrange(holder.id)

    def _arrange(self, agent_id: str) -> None:
        """The object in the grip at the hand, the others carried beside it (7 cm apart)."""
        for k, o in enumerate(self.held_by(agent_id)):
            self.objects[o].offset = (0.07 * k, 0.0, -0.02)

    def attach(self, oid: str, agent: Agent) -> None:
        """``oid`` goes into ``agent``'s hand. An agent may carry several objects (the brackets domain's
        glue and a bracket, 9.6): the last taken is in his grip (``holding``), the others below it."""
        st = self.objects[oid]
        self._let_go(oid)
        st.relation, st.parent = "held", agent.id
        agent.holding = oid
        self._arrange(agent.id)

    def put(self, oid: str, position: Vec3, relation: str, parent: str | None) -> None:
        """Put an object down at ``position`` (its centre), resting on/in ``parent`` (None: floor)."""
        st = self.objects[oid]
        self._let_go(oid)
        st.position = position
        st.relation, st.parent = relation, parent
        if parent in self.objects:
            pp = self.objects[parent].position
            st.offset = (position[0] - pp[0], position[1] - pp[1], position[2] - pp[2])
        else:
            st.offset = (0.0, 0.0, 0.0)

    def drop(self, oid: str) -> tuple[str, str | None]:
        """Let go of a held object: it lands on what is below it (ray cast in pybullet)."""
        st = self.objects[oid]
        hz = self.half_height(oid)
        x, y, z = st.position
        ignore = {oid} | {o for o, s in self.objects.items() if s.relation == "held"}
        ent, height = self.scene.support_below(x, y, z - hz - 1e-3, ignore)
        if ent is None:
            self.put(oid, (x, y, hz), "floor", None)
            return "floor", None
        relation = "in" if ent in self.open and self._inside_footprint(ent, (x, y)) else "on"
        self.put(oid, (x, y, height + hz), relation, ent)
        return relation, ent

    def _inside_footprint(self, ent: str, p: Vec2) -> bool:
        b = self.scene.bodies[ent]
        fp = Footprint(ent, b.position[0], b.position[1], b.inner[0], b.inner[1], b.yaw)
        return fp.contains(p)

    def inside_point(self, container: str, oid: str) -> Vec3:
        """Where an object lands inside a container: its floor, beside what is already there."""
        b = self.scene.bodies[container]
        c = self.entity_center(container)
        inside = [o for o, st in self.objects.items() if st.parent == container and st.relation == "in" and o != oid]
        k = len(inside)
        r = self._radius(oid)
        dx = ((k % 3) - 1) * min(b.inner[0] - r, 0.06) if k else 0.0
        dy = ((k // 3) % 3 - 1) * min(b.inner[1] - r, 0.06) if k else 0.0
        return (c[0] + dx, c[1] + dy, self._inner_floor(container) + self.half_height(oid))

    def holder_distance(self, agent: Agent, oid: str) -> float:
        return dist3(agent.hand, self.objects[oid].position)
