"""Robot guide messages (thesis ch. 12): routes on the semantic map and guiding status."""

from __future__ import annotations

from typing import Literal

from pydantic import Field

from .base import Message


class GuideStatus(Message):
    """Progress of a guide task (``guide/status``)."""

    goal_id: str
    destination: str
    route: list[str] = Field(default_factory=list, description="Semantic-map nodes from start to destination.")
    remaining_m: float = Field(default=0.0, ge=0.0)
    follower: str | None = Field(default=None, description="Human chosen by best_follower (12.4).")
    follower_distance_m: float | None = None
    state: Literal["idle", "planning", "guiding", "waiting", "arrived", "failed", "rejected"] = "idle"
    reason: str = ""
