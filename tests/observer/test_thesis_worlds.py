"""Situation assessment on the simulator's own worlds and perception frames (sim.core, no processes)."""

from __future__ import annotations

import math

import pytest

from helpers import agent
from schemas.enums import EntityKind
from schemas.perception import EntityFrame
from services.situation_assessment.adapter import agent_models
from services.situation_assessment.assessment import SituationAssessment


def _scene(name):
    from sim.core import Simulator
    from sim.loader import load_scenario

    ls = load_scenario(name)
    with Simulator(ls) as sim:
        frame = sim.step().frame
    things = [e for e in frame.entities if e.kind in (EntityKind.OBJECT, EntityKind.FURNITURE)]
    return ls, frame, things


@pytest.fixture(scope="module")
def household():
    return _scene("keys")  # the household world of 5.1.3 (the cookie scenario has its own, 5.1.2)


def test_keys_scenario_box_hides_book_and_keys_from_someone_approaching(household):
    """5.1.3: the box on the table hides the book and the keys from people coming from the hallway,
    while they stay visible from the sofa."""
    ls, _, things = household
    sa = SituationAssessment(ls.world, ls.domain, agent_models(ls.scenario))
    try:
        approaching = agent("max", (1.2, 2.5), 0.0)
        on_sofa = agent("bob", (3.5, 4.7), -math.pi / 2)
        ff = sa.assess(EntityFrame(tick=0, entities=things + approaching + on_sofa), 0.0)
        assert "box" in ff.perceived["max"] and "dining_table" in ff.perceived["max"]
        assert "book" not in ff.perceived["max"] and "keys" not in ff.perceived["max"]
        assert "book" in ff.perceived["bob"] and "keys" in ff.perceived["bob"]
    finally:
        sa.close()


def test_sim_frame_gives_the_world_placements(household):
    ls, frame, _ = household
    sa = SituationAssessment(ls.world, ls.domain, agent_models(ls.scenario))
    try:
        f = {(x.subject, x.predicate): x.value for x in sa.assess(frame, 0.0).facts}
    finally:
        sa.close()
    assert f[("cookie_box", "isOn")] == "dining_table" and f[("cookie_box", "isAt")] == "table"
    assert f[("cookies", "isOn")] == "kitchen_shelf" and f[("cookies", "isAt")] == "kitchen"
    assert f[("cookie_box", "isOpen")] is False and f[("cookie_box", "capacity")] == 1.0
    assert f[("max", "isInRoom")] == "living_room" and f[("max", "hasObject")] == "none"
    assert f.get(("cookie_box", "isNextTo:water_bottle")) is True and ("book", "isNextTo:water_bottle") not in f


def test_sally_anne_basket_seen_but_not_inside_from_the_table():
    """Sally, back at the table, sees her (open, opaque) basket but not what is inside it."""
    ls, frame, things = _scene("sally_anne")
    sa = SituationAssessment(ls.world, ls.domain, agent_models(ls.scenario))
    try:
        sally = agent("sally", (2.4, 2.4), math.atan2(1.2 - 2.4, 1.2 - 2.4), head_pitch=-0.4)
        ff = sa.assess(EntityFrame(tick=0, entities=things + sally), 0.0)
        assert "basket" in ff.perceived["sally"]
        assert "contents" not in ff.perceived_attributes["sally"]["basket"]
        close = agent("sally", (1.5, 1.5), math.atan2(-0.3, -0.3), head_pitch=-0.9)
        ff = sa.assess(EntityFrame(tick=1, entities=things + close), 0.05)
        assert "contents" in ff.perceived_attributes["sally"]["basket"]  # looking into it from above
    finally:
        sa.close()
