"""Facts, fact frames, belief models and divergences (thesis 3.2, 3.5)."""

from __future__ import annotations

import operator
from functools import partial

from pydantic import BaseModel, ConfigDict, Field

from .base import Message
from .enums import Observability

Value = bool | float | str
"""A fact value. Strings are entity ids or symbols; ``"unknown"`` is always legal."""

UNKNOWN = "unknown"


# ``exclude_if`` tests, called for every fact serialized: C callables (``partial`` of an
# ``operator`` function) cost a quarter less than Python functions (issue 19).
_is_robot = partial(operator.eq, "robot")
_is_fully = partial(operator.is_, Observability.FULLY)
_is_one = partial(operator.eq, 1.0)
_is_none = partial(operator.is_, None)


class Fact(BaseModel):
    """A fact ``(subject, predicate, value)`` of one model with its observability and interval.

    ``model``, ``observability``, ``confidence`` and ``until`` are left out of the JSON when they
    have their default (a fact of the robot's model, fully observable, certain, still holding):
    the receiver fills them in, so the decoded fact is the same, and a 200-entity ``FactFrame`` is
    half as long to encode and a third faster to decode at each subscriber (issue 19).
    """

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    subject: str = Field(min_length=1)
    predicate: str = Field(min_length=1)
    value: Value
    model: str = Field(default="robot", min_length=1, description="Agent whose model the fact belongs to.",
                       exclude_if=_is_robot)
    observability: Observability = Field(default=Observability.FULLY, exclude_if=_is_fully)
    confidence: float = Field(default=1.0, ge=0.0, le=1.0, exclude_if=_is_one)
    since: float = Field(default=0.0, ge=0.0, description="Simulation time the fact started to hold.")
    until: float | None = Field(default=None, description="Time it stopped holding; None while it holds.",
                                exclude_if=_is_none)

    @property
    def key(self) -> tuple[str, str]:
        return (self.subject, self.predicate)

    @property
    def triple(self) -> tuple[str, str, Value]:
        return (self.subject, self.predicate, self.value)


class FactFrame(Message):
    """The robot's world state at one tick (``world/facts``), plus per-agent perception."""

    tick: int = Field(ge=0)
    facts: list[Fact]
    perceived: dict[str, list[str]] = Field(
        default_factory=dict, description="Per agent: entity ids the agent currently perceives."
    )
    perceived_attributes: dict[str, dict[str, list[str]]] = Field(
        default_factory=dict, description="Per agent, per entity: attributes the agent can perceive now."
    )
    hidden_places: dict[str, dict[str, list[str]]] = Field(
        default_factory=dict,
        description="Per agent, per object the agent does not see: the places (support or location ids) "
        "where the object last lay whose spot the agent does not see now (occluded or out of view), "
        "so that a belief putting the object there is not contradicted (3.5 valid).",
    )


class BeliefModel(Message):
    """One agent's model of the world, as the robot estimates it (``beliefs/{agent}``)."""

    agent: str
    facts: list[Fact]
    present: bool = Field(default=True, description="Whether the agent is in the scene.")


class Divergence(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    subject: str
    predicate: str
    agent_value: Value | None = Field(description="None when the agent's model lacks the fact.")
    reference_value: Value | None = Field(description="Value in the reference (robot's) model.")


class Divergences(Message):
    """Facts where ``agent``'s model differs from ``reference`` (``beliefs/{agent}/divergences``)."""

    agent: str
    reference: str = "robot"
    items: list[Divergence]
