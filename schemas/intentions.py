"""Intention and action posteriors, and divergent-belief warnings (thesis 4.2, 4.3)."""

from __future__ import annotations

from pydantic import Field

from .base import Message
from .facts import Divergence, Value


class IntentionEstimate(Message):
    """Posteriors of one human's Intention Graph (``intentions/{human}``)."""

    human: str
    belief_source: str = Field(description="Whose belief model the graph was built on.")
    contexts: dict[str, Value] = Field(default_factory=dict)
    intentions: dict[str, float] = Field(default_factory=dict)
    actions: dict[str, float] = Field(default_factory=dict)
    most_likely_intention: str | None = None
    most_likely_action: str | None = None
    intention_selected: bool = Field(default=False, description="Above threshold delta_1 (4.2.4).")
    action_selected: bool = Field(default=False, description="Above threshold delta_2 (4.2.4).")
    expected_lengths: dict[str, float] = Field(
        default_factory=dict,
        description="Each intention's expected length (s, 9.7.1): a plan intention's is expectedCost of its MAMDP "
                    "from the current state, a domain intention's is declared (Intention.expected_length); "
                    "absent when unknown.")
    completed: list[str] = Field(
        default_factory=list,
        description="Plan intentions whose MAMDP is in a goal state in the belief the graph was built on (9.7.1).")


class DivergentBeliefWarning(Message):
    """A divergence that affects what the human is about to do (4.3.1)."""

    human: str
    intention: str | None = None
    action: str | None = None
    target: str | None = None
    facts: list[Divergence] = Field(default_factory=list)
    found_by: str = Field(description="'target', 'horizon' or 'unknown' (possible problem).")
    text: str = ""
