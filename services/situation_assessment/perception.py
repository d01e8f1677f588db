"""Which attributes an agent can perceive (thesis 3.2.1): fully and partially observable ones.

A fully observable attribute is perceived by an agent who sees the entity. A partially
observable attribute carries a rule from the domain:

* ``container_open`` — the contents of a container (and the ``isIn`` of what it holds) are seen
  only when the container is visible and open, or not opaque;
* ``touch`` — perceived only when the agent's hand touches the entity (or holds it);
* ``never`` — not perceivable; ``visible`` — like a fully observable attribute.
"""

from __future__ import annotations

from schemas.domain import Attribute, Domain
from schemas.enums import Observability

PERCEPTION_PREDICATES = frozenset({
    "isVisibleBy", "isReachableBy", "isNextTo", "isMoving", "isMovingToward", "isOrientedToward", "pose",
    "distance", "handDistance", "isLookingAt",
})
"""Predicates situation assessment computes about agents' perception and motion. They are the
robot's view of the present moment and are not part of the belief models of the agents (3.5)."""

DEFAULT_BELIEF_PREDICATES = ("isAt", "isOn", "isIn", "isInRoom", "isOpen", "hasObject", "capacity", "contents",
                             "temperature")

CONTAINER_ATTRS = ("contents", "capacity")


def base_predicate(predicate: str) -> str:
    """``isVisibleBy:greg`` -> ``isVisibleBy``: pairwise predicates name the related entity after ':'."""
    return predicate.split(":", 1)[0]


def attribute(domain: Domain | None, predicate: str) -> Attribute:
    base = base_predicate(predicate)
    if domain is not None and base in domain.attributes:
        return domain.attributes[base]
    if base in ("contents", "capacity", "isIn") and (domain is None or not domain.attributes):
        from schemas.domain import ObservabilityRule

        return Attribute(observability=Observability.PARTIALLY, rule=ObservabilityRule(kind="container_open"))
    if base == "temperature" and (domain is None or not domain.attributes):
        from schemas.domain import ObservabilityRule

        return Attribute(observability=Observability.PARTIALLY, rule=ObservabilityRule(kind="touch"))
    return Attribute()


def belief_predicates(domain: Domain | None) -> tuple[str, ...]:
    """Attributes kept in belief models: the domain's attributes minus the perception predicates."""
    if domain is None or not domain.attributes:
        return DEFAULT_BELIEF_PREDICATES
    return tuple(a for a in domain.attributes if a not in PERCEPTION_PREDICATES)


def is_belief_predicate(predicate: str, beliefs: frozenset[str] | set[str]) -> bool:
    return ":" not in predicate and predicate in beliefs


def perceivable(attr: Attribute, *, entity_visible: bool, container: str | None, container_visible: bool,
                container_see_through: bool, touching: bool, is_container: bool) -> bool:
    """Whether an agent perceives ``attr`` of an entity, by the rules of 3.2.1.

    ``container`` is the container holding the entity (or the entity itself when ``is_container``
    and the attribute is about its contents); ``container_see_through`` means open or not opaque.
    """
    if attr.observability is Observability.FULLY or attr.rule is None or attr.rule.kind == "visible":
        return entity_visible
    kind = attr.rule.kind
    if kind == "never":
        return False
    if kind == "touch":
        return touching
    if kind == "container_open":
        if is_container:
            return entity_visible and container_see_through
        if container is None:
            return entity_visible
        return container_visible and container_see_through and entity_visible
    return False
