"""Activity areas (thesis 12.3): circles or polygons, fixed or attached to an entity.

An area attached to an entity moves with it: its circle centre or polygon points are given in
the entity's frame (x forward, y left) and follow the entity's position and heading. An agent is
*in* an area when its body is inside; it is *looking at* the area's target when it is in the area
and oriented toward the target within ``looking_angle`` (the information-screen area of figure
12.2). The robot area of figure 12.3 is a trapezoid attached to the robot.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from schemas.world import Area

XY = tuple[float, float]


def point_in_polygon(p: XY, poly: Sequence[XY]) -> bool:
    """Even-odd rule; points on an edge count as inside."""
    x, y = p
    inside = False
    n = len(poly)
    for i in range(n):
        x1, y1 = poly[i]
        x2, y2 = poly[(i + 1) % n]
        if _on_segment(p, (x1, y1), (x2, y2)):
            return True
        if (y1 > y) != (y2 > y):
            xc = x1 + (y - y1) * (x2 - x1) / (y2 - y1)
            if x < xc:
                inside = not inside
    return inside


def _on_segment(p: XY, a: XY, b: XY, eps: float = 1e-9) -> bool:
    cross = (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0])
    if abs(cross) > eps:
        return False
    return min(a[0], b[0]) - eps <= p[0] <= max(a[0], b[0]) + eps and min(a[1], b[1]) - eps <= p[1] <= max(a[1], b[1]) + eps


def angle_between(heading: float, origin: XY, target: XY) -> float:
    """Absolute angle (rad) between a heading and the direction from ``origin`` to ``target``."""
    d = math.atan2(target[1] - origin[1], target[0] - origin[0]) - heading
    return abs(math.atan2(math.sin(d), math.cos(d)))


class PlacedArea:
    """An area's geometry in the world frame at one instant."""

    def __init__(self, area: Area, anchor: tuple[float, float, float] | None = None) -> None:
        """``anchor`` is ``(x, y, yaw)`` of the entity the area is attached to, if any."""
        self.area = area
        if area.attached_to is not None and anchor is None:
            raise ValueError(f"area '{area.id}' is attached to '{area.attached_to}', whose pose is unknown")
        ax, ay, ayaw = anchor if anchor is not None else (0.0, 0.0, 0.0)
        c, s = math.cos(ayaw), math.sin(ayaw)

        def tf(p: Sequence[float]) -> XY:
            return (ax + c * p[0] - s * p[1], ay + s * p[0] + c * p[1])

        if area.kind == "circle":
            self.center = tf(area.center or (0.0, 0.0))
            self.radius = float(area.radius)  # type: ignore[arg-type]
            self.polygon: list[XY] = []
        else:
            self.polygon = [tf(p) for p in area.polygon]  # type: ignore[union-attr]
            self.center = (sum(p[0] for p in self.polygon) / len(self.polygon),
                           sum(p[1] for p in self.polygon) / len(self.polygon))
            self.radius = 0.0

    def contains(self, p: XY) -> bool:
        if self.area.kind == "circle":
            return math.hypot(p[0] - self.center[0], p[1] - self.center[1]) <= self.radius
        return point_in_polygon(p, self.polygon)

    def looking_at(self, p: XY, heading: float, target: XY | None) -> bool:
        """In the area and oriented toward its target (or the area's centre if it has none)."""
        if not self.contains(p):
            return False
        goal = target if target is not None else self.center
        return angle_between(heading, p, goal) <= self.area.looking_angle
