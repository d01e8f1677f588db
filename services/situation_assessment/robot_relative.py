"""Observations of each human relative to the robot, for the collaborative planners (7.4, 7.5).

The handover planner of 7.5 observes the human's distance to the robot (``S_o``) and three
observations (``O``); situation assessment computes them for every human, as facts of
``world/facts`` whose names are the variables of 7.5:

| fact | values | how |
| --- | --- | --- |
| ``humanDistance`` | close / far / out_of_range | the gap (xy) between the human's torso and the robot's (the cylinders of the geometry scene), classed with ``domain.body_distance`` into close / medium / far / out_of_range (3.4), then mapped to the three classes of 7.5 by ``domain.execution.human_distance`` (close -> close, medium and far -> far); a human the robot does not see is out_of_range |
| ``humanArm`` | approaching / retracting / still / unknown | the distance of the human's right hand to the robot's hand over the motion window (0.5 s): shrinking faster than ``arm_speed`` is approaching, growing faster is retracting |
| ``humanOrientation`` | toward_robot / other / unknown | the human's gaze (head) within ``orientation_angle`` of the direction to the robot's head |
| ``humanDistanceVariation`` | decreasing / increasing / still / unknown | the body distance to the robot over the same window, ``body_speed`` m/s either way |

When the human is out_of_range, every observation is ``unknown`` (7.5: "the robot does not know
his location"). The thresholds are first-principles figures, not from the thesis: a hand that
moves 5 cm toward the robot's hand in half a second (0.1 m/s, a tenth of a reach's peak speed)
is moving on purpose; a body that gets 5 cm closer in half a second too (0.1 m/s, a tenth of a
walk); a gaze within 0.6 rad (35 degrees) keeps the robot in the central field of view.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field

from schemas.domain import Domain
from schemas.facts import Value

Vec = tuple[float, float, float]
UNKNOWN = "unknown"


@dataclass(frozen=True)
class RobotRelativeParams:
    window: float = 0.5
    arm_speed: float = 0.1
    body_speed: float = 0.1
    orientation_angle: float = 0.6


@dataclass
class HumanView:
    """What this module needs of a human at one tick."""

    id: str
    body: Vec
    eye: Vec
    gaze: Vec
    hand: Vec | None
    present: bool
    seen_by_robot: bool


@dataclass
class _History:
    samples: deque = field(default_factory=deque)

    def add(self, t: float, hand_d: float | None, body_d: float, window: float) -> None:
        if self.samples and t < self.samples[-1][0]:
            self.samples.clear()
        elif self.samples and t == self.samples[-1][0]:
            self.samples.pop()  # the same frame again (a restarted service re-assesses its last tick)
        self.samples.append((t, hand_d, body_d))
        while len(self.samples) > 2 and self.samples[1][0] <= t - window:
            self.samples.popleft()

    def rate(self, index: int) -> float | None:
        """d(distance)/dt over the window for sample field ``index`` (1: hand, 2: body)."""
        if len(self.samples) < 2:
            return None
        t0, t1 = self.samples[0][0], self.samples[-1][0]
        a, b = self.samples[0][index], self.samples[-1][index]
        if t1 - t0 <= 0 or a is None or b is None:
            return None
        return (b - a) / (t1 - t0)


def _trend(rate: float | None, threshold: float, down: str, up: str) -> str:
    if rate is None:
        return "still"
    if rate < -threshold:
        return down
    if rate > threshold:
        return up
    return "still"


class RobotRelative:
    """Keeps a short history per human and gives the four facts of 7.5 each tick (pure, no bus)."""

    def __init__(self, domain: Domain, params: RobotRelativeParams | None = None, robot_radius: float = 0.28,
                 human_radius: float = 0.18) -> None:
        self.domain = domain
        self.gap = robot_radius + human_radius
        self.params = params or RobotRelativeParams()
        self.history: dict[str, _History] = {}

    def state(self) -> dict:
        """Each human's window of (time, hand distance, body distance), JSON-able."""
        return {hid: [list(s) for s in h.samples] for hid, h in self.history.items()}

    def restore(self, doc: dict) -> None:
        self.history = {hid: _History(deque((float(t), None if hd is None else float(hd), float(bd))
                                            for t, hd, bd in samples)) for hid, samples in doc.items()}

    def facts(self, t: float, humans: list[HumanView], robot_base: Vec, robot_head: Vec,
              robot_hand: Vec) -> dict[tuple[str, str], Value]:
        out: dict[tuple[str, str], Value] = {}
        p = self.params
        for h in humans:
            body_d = max(0.0, math.hypot(h.body[0] - robot_base[0], h.body[1] - robot_base[1]) - self.gap)
            hand_d = math.dist(h.hand, robot_hand) if h.hand is not None else None
            hist = self.history.setdefault(h.id, _History())
            visible = h.present and h.seen_by_robot
            if visible:
                hist.add(t, hand_d, body_d, p.window)
            else:
                hist.samples.clear()
            cls = self.domain.body_distance.classify(body_d)
            distance = self.domain.execution.human_distance[cls] if visible else "out_of_range"
            out[(h.id, "humanDistance")] = distance
            if distance == "out_of_range":
                for name in ("humanArm", "humanOrientation", "humanDistanceVariation"):
                    out[(h.id, name)] = UNKNOWN
                continue
            out[(h.id, "humanArm")] = _trend(hist.rate(1), p.arm_speed, "approaching", "retracting") \
                if hand_d is not None else UNKNOWN
            out[(h.id, "humanDistanceVariation")] = _trend(hist.rate(2), p.body_speed, "decreasing", "increasing")
            to_robot = (robot_head[0] - h.eye[0], robot_head[1] - h.eye[1])
            n = math.hypot(*to_robot) or 1.0
            g = math.hypot(h.gaze[0], h.gaze[1]) or 1.0
            cos = (to_robot[0] * h.gaze[0] + to_robot[1] * h.gaze[1]) / (n * g)
            angle = math.acos(max(-1.0, min(1.0, cos)))
            out[(h.id, "humanOrientation")] = "toward_robot" if angle <= p.orientation_angle else "other"
        return out
