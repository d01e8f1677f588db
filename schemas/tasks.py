"""Task requests and task status (thesis 6.5, 7.3)."""

from __future__ import annotations

from pydantic import Field

from .actions import Triple
from .base import Message
from .enums import TaskState


class TaskRequest(Message):
    """A robot task (or joint action) sent by plan management (``tasks/requests``)."""

    task_id: str = Field(min_length=1)
    name: str = Field(min_length=1)
    agents: list[str] = Field(default_factory=lambda: ["robot"])
    parameters: dict[str, str] = Field(default_factory=dict)
    plan_id: str | None = None
    node_id: str | None = None
    joint: bool = False
    cancel: bool = Field(default=False, description="Cancel a running task of that id.")


class TaskStatus(Message):
    """Progress of a task (``tasks/status/{id}``)."""

    task_id: str
    name: str
    state: TaskState
    progress: float = Field(default=0.0, ge=0.0, le=1.0)
    reason: str = ""
    postconditions: list[Triple] = Field(default_factory=list)
