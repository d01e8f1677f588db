"""Shared plans: streams, nodes, causal links and the HTN tree (thesis 6.2, 6.4, 6.5)."""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict, Field

from .base import Message
from .enums import Modality, PlanState, TaskState


class PlanNode(BaseModel):
    """A task assigned to one agent (or several, for a joint action) in a stream."""

    model_config = ConfigDict(extra="forbid")
    node_id: str
    task: str
    agents: list[str] = Field(min_length=1)
    parameters: dict[str, str] = Field(default_factory=dict)
    state: TaskState = TaskState.PENDING
    joint: bool = Field(default=False, description="A joint action, run by a collaborative planner (7.4).")


class PlanStream(BaseModel):
    """The sequence of nodes one agent executes."""

    model_config = ConfigDict(extra="forbid")
    agent: str
    nodes: list[PlanNode] = Field(default_factory=list)


class CausalLink(BaseModel):
    """``(t1, t2)``: t1 must complete before t2 starts; may name the shared resource."""

    model_config = ConfigDict(extra="forbid", frozen=True)
    before: str = Field(description="node_id of t1")
    after: str = Field(description="node_id of t2")
    resource: str | None = None


class HtnNode(BaseModel):
    """A node of the HTN decomposition: a method (with children) or an action (leaf, ``node_id``)."""

    model_config = ConfigDict(extra="forbid")
    name: str
    parameters: dict[str, str] = Field(default_factory=dict)
    agents: list[str] = Field(default_factory=list)
    node_id: str | None = Field(default=None, description="Stream node this leaf became.")
    children: list["HtnNode"] = Field(default_factory=list)


class SharedPlan(Message):
    """The current shared plan (``plans/current``)."""

    plan_id: str
    goal_id: str | None = None
    modality: Modality = Modality.ROBOT_LEADER
    state: PlanState = PlanState.NONE
    streams: list[PlanStream] = Field(default_factory=list)
    causal_links: list[CausalLink] = Field(default_factory=list)
    htn: HtnNode | None = None
    cost: float = 0.0
    reason: str = ""
