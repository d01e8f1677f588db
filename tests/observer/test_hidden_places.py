"""Thesis 3.5, the ``valid`` predicate for location facts: a belief putting an object on a support
is contradicted only when the agent sees the spot where the object lay (keys scenario, 5.1.3: the
keys behind the box stay on the table for someone coming from the hallway)."""

from __future__ import annotations

import math

import pytest

from helpers import agent, domain, frame, world
from schemas.enums import EntityKind
from schemas.facts import UNKNOWN, Fact, FactFrame
from services.belief_management.beliefs import BeliefManager
from services.situation_assessment.assessment import SituationAssessment

@pytest.fixture
def sa():
    s = SituationAssessment(world(), domain())
    yield s
    s.close()


def _gone(oid):
    """The object carried out of the scene: far below the floor, held by nobody in view."""
    return {oid: (2.0, -40.0, -5.0)}


def test_spot_behind_an_occluder_is_hidden_and_a_spot_in_view_is_not(sa):
    """Max coming from -x sees the table; the book lay behind the occluder, the cup in front of it."""
    robot = agent("robot", (2.0, 4.5), -math.pi / 2, kind=EntityKind.ROBOT)
    sa.assess(frame(0, robot), 0.0)  # both objects seen lying on the table
    max_ = agent("max", (0.4, 3.0), 0.0)
    ff = sa.assess(frame(1, robot + max_, {**_gone("book"), **_gone("cup")}), 0.05)
    assert "table_1" in ff.perceived["max"] and "book" not in ff.perceived["max"]
    hidden = ff.hidden_places.get("max", {})
    assert "table_1" in hidden.get("book", []) and "table" in hidden.get("book", [])
    assert "table_1" not in hidden.get("cup", []) and "table" not in hidden.get("cup", [])


def _bm_after_divergence(hidden_places):
    bm = BeliefManager(domain=domain(), robot="robot", entities={"keys", "table", "box", "max", "robot"})
    bm.add_agent("max")
    seen = {"robot": ["robot", "keys", "table", "box"], "max": ["max", "keys", "table", "box"]}
    attrs = {a: {e: ["isAt", "isOn"] for e in s} for a, s in seen.items()}
    facts_on = [("keys", "isAt", "table")]
    def ff(tick, facts, perceived, attributes, hp=None):
        return FactFrame(tick=tick, facts=[Fact(subject=s, predicate=p, value=v) for s, p, v in facts],
                         perceived=perceived, perceived_attributes=attributes, hidden_places=hp or {})

    bm.observe(ff(0, facts_on, seen, attrs), 0.0)
    assert bm.models["max"][("keys", "isAt")].value == "table"
    # Max leaves; Bob carries the keys away; Max comes back and sees the table, not the keys.
    bm.observe(ff(1, [("keys", "isAt", "bob")], {"robot": ["robot", "table", "box"]},
                  {"robot": {"table": ["isAt"], "box": ["isAt"]}}), 1.0)
    back = {"robot": ["robot", "table", "box"], "max": ["max", "table", "box"]}
    bm.observe(ff(2, [("keys", "isAt", "bob")], back, {a: {e: ["isAt"] for e in s if e != a} for a, s in back.items()},
                  hidden_places), 2.0)
    return bm.models["max"][("keys", "isAt")].value


def test_keys_behind_the_box_stay_on_the_table_in_max_belief():
    assert _bm_after_divergence({"max": {"keys": ["table"]}}) == "table"


def test_empty_spot_in_view_makes_the_belief_unknown():
    assert _bm_after_divergence({}) == UNKNOWN
    assert _bm_after_divergence({"max": {"mug": ["table"]}}) == UNKNOWN


def test_end_to_end_with_geometry(sa):
    """Situation assessment's hidden places drive belief management's valid()."""
    robot = agent("robot", (2.0, 4.5), -math.pi / 2, kind=EntityKind.ROBOT)
    f0 = sa.assess(frame(0, robot), 0.0)
    ents = {"book", "cup", "occluder", "table_1", "table", "basket", "ball", "max", "robot"}
    bm = BeliefManager(domain=domain(), robot="robot", entities=ents | set(sa.scene.bodies))
    bm.observe(f0, 0.0, humans=["max"])
    # Max knew the scene (he saw it earlier).
    for (s, p), f in list(bm.models["robot"].items()):
        bm.set("max", s, p, f.value, 0.0)
    f1 = sa.assess(frame(1, robot, {**_gone("book"), **_gone("cup")}), 1.0)
    bm.observe(f1, 1.0, humans=["max"])
    f2 = sa.assess(frame(2, robot + agent("max", (0.4, 3.0), 0.0), {**_gone("book"), **_gone("cup")}), 2.0)
    bm.observe(f2, 2.0, humans=["max"])
    assert bm.models["robot"][("book", "isOn")].value != "table_1"
    assert bm.models["max"][("book", "isOn")].value == "table_1"
    assert bm.models["max"][("cup", "isOn")].value == UNKNOWN
