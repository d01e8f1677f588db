"""Intention recognition on the brackets domain of 9.6: clean, glue and fix are hand actions on a work
surface, found from the domain like any other (no action named in the code). ``fix`` has no surface
parameter: the surface is the place the human stands at, bound by its preconditions, and its
target and postconditions name it."""

from __future__ import annotations

from _greg import GregRun

from services.intention_recognition.entities import applicable
from sim.loader import load_domain

TOP1 = (1.2, 1.2, 0.92)   # the top of work_surface1 (sim/worlds/brackets.yaml), where the hand wipes, glues, fixes
TOP2 = (1.2, 4.8, 0.92)
BELIEF = {
    ("greg", "isAt"): "surface1", ("robot", "isAt"): "table", ("glue", "isAt"): "greg",
    ("bracket1", "isAt"): "greg", ("bracket2", "isAt"): "table", ("bracket3", "isAt"): "table",
    ("surface1", "status"): "none", ("surface2", "status"): "none", ("surface3", "status"): "none",
}


def run(belief=None, body=(1.2, 1.75)) -> GregRun:
    b = dict(belief or BELIEF)
    r = GregRun(dom=load_domain("brackets")[0], world_name="brackets", intentions=(),
                beliefs={"greg": dict(b), "robot": dict(b)}, objects={}, body=body)
    r.rec.set_shared_plan(True)
    return r


def ids(state) -> set[str]:
    r = run()
    return {g.id for g in applicable(r.dom, r.rec.entities, "greg", state)}


def test_fix_binds_the_surface_he_stands_at():
    r = run()
    state = {**BELIEF, ("surface1", "status"): "glued"}
    fix = [g for g in applicable(r.dom, r.rec.entities, "greg", state) if g.name == "fix"]
    assert [g.id for g in fix] == ["fix(greg,bracket1)"]
    assert fix[0].target == "surface1" and fix[0].parameters() == {"agent": "greg", "bracket": "bracket1"}
    assert fix[0].bind["$surface"] == "surface1"
    assert "fix(greg,bracket1)" not in ids({**state, ("greg", "isAt"): "table"}), "not glued there"
    assert "clean(greg,surface1)" in ids(BELIEF) and "glue(greg,surface1)" not in ids(BELIEF)


def test_clean_glue_and_fix_are_detected_from_the_hand_on_the_surface():
    r = run()
    r.wait(0.5)
    for _ in range(3):  # clean, then glue, then fix: each a reach of the surface's top and a retract
        r.reach(TOP1, stop=0.03)
        r.wait(0.3)
        r.retract()
        r.wait(0.5)
    got = [(d.action, d.target) for d in r.detected]
    assert got == [("clean", "surface1"), ("glue", "surface1"), ("fix", "surface1")], got
    fix = r.detected[2]
    assert fix.parameters == {"agent": "greg", "bracket": "bracket1"} and not fix.ground_truth
    assert {(t.subject, t.predicate, t.value) for t in fix.postconditions} == {
        ("surface1", "status", "completed"), ("bracket1", "isAt", "surface1")}


def test_a_hand_on_another_surface_is_not_an_action_there():
    """At surface2 he has no surface1 action; at surface1 a hand that stays at rest does nothing."""
    r = run()
    r.wait(2.0)
    assert r.detected == []
    r2 = run({**BELIEF, ("greg", "isAt"): "surface2"}, body=(1.2, 4.25))
    r2.wait(0.5)
    r2.reach(TOP2, stop=0.03)
    r2.wait(0.3)
    assert [(d.action, d.target) for d in r2.detected] == [("clean", "surface2")]


def test_a_resting_hand_over_the_edge_of_the_surface_does_nothing():
    """Standing close, his hand at rest is over the surface's edge, within sigma of its top: the
    brackets domain's ``recognition.surface_reach``: only the arm reaching out onto the top cleans."""
    r = run(body=(0.5, 1.9))
    r.walk_to(0.5, 1.2, speed=0.8)   # the hand at rest ends 11 cm from the top's edge
    r.wait(2.0)
    assert r.tracker.contact_distance("greg", "hand", "surface1") < r.dom.recognition.sigma
    assert r.detected == []
    r.reach(TOP1, stop=0.03)
    r.wait(0.3)
    assert [(d.action, d.target) for d in r.detected] == [("clean", "surface1")]
