"""Motion facts of agents: ``isMoving`` with a hysteresis filter and ``isMovingToward`` (thesis 3.4).

``isMoving`` compares the displacement of the agent's body over a time window with two
thresholds: it switches on above ``on_speed`` and off only below ``off_speed``, so a value near one
threshold does not oscillate. ``isMovingToward`` holds for a target whose distance to the agent
decreased over the same window by more than ``toward_speed`` times the window.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field


@dataclass(frozen=True)
class MotionParams:
    window: float = 0.5
    on_speed: float = 0.2
    off_speed: float = 0.08
    toward_speed: float = 0.15


@dataclass
class Hysteresis:
    """A boolean that turns on above ``on`` and off below ``off`` (``off < on``)."""

    on: float
    off: float
    state: bool = False

    def __post_init__(self) -> None:
        if not self.off < self.on:
            raise ValueError(f"hysteresis needs off < on, got off={self.off}, on={self.on}")

    def update(self, x: float) -> bool:
        if self.state and x < self.off:
            self.state = False
        elif not self.state and x > self.on:
            self.state = True
        return self.state


@dataclass
class MotionTracker:
    """Keeps the recent body positions of one agent, stamped in simulation time."""

    params: MotionParams = field(default_factory=MotionParams)
    history: deque = field(default_factory=deque)
    moving: Hysteresis | None = None

    def __post_init__(self) -> None:
        if self.moving is None:
            self.moving = Hysteresis(self.params.on_speed, self.params.off_speed)

    def update(self, t: float, xy: tuple[float, float]) -> bool:
        """Add a sample; return the filtered ``isMoving``."""
        if self.history and t < self.history[-1][0]:
            self.history.clear()  # time went backwards: a new run
        elif self.history and t == self.history[-1][0]:
            self.history.pop()  # the same frame again (a restarted service re-assesses its last tick)
        self.history.append((t, xy))
        while len(self.history) > 2 and self.history[1][0] <= t - self.params.window:
            self.history.popleft()
        return self.moving.update(self.speed())

    def past(self) -> tuple[float, tuple[float, float]] | None:
        """The oldest sample of the window, if it spans some time."""
        if len(self.history) < 2 or self.history[-1][0] - self.history[0][0] <= 0:
            return None
        return self.history[0]

    def speed(self) -> float:
        old = self.past()
        if old is None:
            return 0.0
        t0, (x0, y0) = old
        t1, (x1, y1) = self.history[-1]
        return math.hypot(x1 - x0, y1 - y0) / (t1 - t0)

    def approach_rate(self, target_xy: tuple[float, float]) -> float:
        """How fast (m/s) the distance to ``target_xy`` decreased over the window."""
        old = self.past()
        if old is None:
            return 0.0
        t0, (x0, y0) = old
        t1, (x1, y1) = self.history[-1]
        d0 = math.hypot(target_xy[0] - x0, target_xy[1] - y0)
        d1 = math.hypot(target_xy[0] - x1, target_xy[1] - y1)
        return (d0 - d1) / (t1 - t0)

    def toward(self, target_xy: tuple[float, float]) -> bool:
        return bool(self.moving.state) and self.approach_rate(target_xy) > self.params.toward_speed

    # -- a restart (docs/reliability.md, State across restarts) ----------------------------------
    def state(self) -> dict:
        """The window's samples and the filter's state, JSON-able."""
        return {"history": [[t, [x, y]] for t, (x, y) in self.history], "moving": bool(self.moving.state)}

    @classmethod
    def restored(cls, doc: dict, params: MotionParams) -> "MotionTracker":
        tr = cls(params=params)
        tr.history.extend((float(t), (float(xy[0]), float(xy[1]))) for t, xy in doc["history"])
        tr.moving.state = bool(doc["moving"])
        return tr
