"""Unit tests of the HTN planner core (6.4): links, social rules, errors, determinism, budget."""

from __future__ import annotations

import random

import pytest
from _coworker import DOMAIN, MODEL, entities, problem, world_facts
from _duster import problem as duster_problem

from reasoning.htn import Budget, NoPlan, PlanningModel, Problem, ProblemError, solve
from reasoning.htn.interface import goal_holds, plan
from reasoning.htn.problem import make_states
from schemas.enums import Modality
from schemas.plans import PlanBudget, PlanRequest

ALL = {"tape1", "tape2", "tape3", "bin"}
NO_RULES = {"effort": 0, "effort_balance": 0, "needless_handover": 0, "idle": 0, "makespan": 0, "stability": 0}


def agents_of(result, tape):
    return {a for s in result.steps if dict(s.binding).get("object") == tape for a in s.agents}


# -- causal links -------------------------------------------------------------------------------
def test_causal_link_across_streams_for_the_shared_duster_figure_6_1():
    r = solve(duster_problem())
    assert [str(s) for s in r.steps] == ["place(robot, book, table)", "dust(greg, duster, desk)",
                                        "place(greg, duster, desk)", "take(robot, duster, desk)",
                                        "dust(robot, duster, shelf)"]
    # Place(Human Duster Desk) -> Take(Robot Duster); nothing links the book to Greg's stream.
    assert r.links == [("n3", "n4", "duster")]
    start = {s.node_id: s.start for s in r.steps}
    assert start["n1"] == 0.0 and start["n2"] == 0.0, "independent actions of the two agents run in parallel"
    assert start["n4"] >= [s.end for s in r.steps if s.node_id == "n3"][0]


def test_links_are_not_a_chain_of_every_node():
    r = solve(problem({"tape1": "work_table", "tape2": "work_table"}, {"robot": ALL, "greg": ALL},
                      weights={"effort": 0, "makespan": 1}))
    assert {frozenset(agents_of(r, "tape1")), frozenset(agents_of(r, "tape2"))} == {frozenset({"robot"}), frozenset({"greg"})}
    assert r.links == [], "two tapes thrown by two agents share nothing"
    assert r.makespan == 2.0


# -- social rules: each weight changes the plan -----------------------------------------------------
def test_effort_rule_minimises_the_humans_effort():
    setting = ({"tape1": "work_table", "tape2": "work_table"}, {"robot": ALL, "greg": ALL})
    low = solve(problem(*setting, weights={**NO_RULES, "makespan": 1.0}))
    high = solve(problem(*setting, weights={**NO_RULES, "makespan": 1.0, "effort": 2.0}))
    assert low.stream("greg"), "without the effort rule the work is shared for a short makespan"
    assert not high.stream("greg"), "weighing the human's effort gives the robot everything it can do"


def test_effort_rule_balance_shares_the_work():
    """The coworker domain's effort_balance rule (off by default): a user who prefers to share the work."""
    setting = ({"tape1": "work_table", "tape2": "work_table"}, {"robot": ALL, "greg": ALL})
    off = solve(problem(*setting, weights=NO_RULES))
    on = solve(problem(*setting, weights={**NO_RULES, "effort_balance": 1.0}))
    assert not off.stream("greg")
    assert agents_of(on, "tape1") != agents_of(on, "tape2"), "balanced: one tape each"


def test_undesired_sequence_rule_avoids_a_needless_handover():
    d = DOMAIN.model_copy(deep=True)
    d.actions["give"].cost = 0.5
    setting = ({"tape1": "work_table"}, {"robot": {"tape1"}, "greg": {"tape1", "bin"}})
    off = solve(problem(*setting, domain=d, weights={**NO_RULES, "effort": 2.0}))
    on = solve(problem(*setting, domain=d, weights={**NO_RULES, "effort": 2.0, "needless_handover": 3.0}))
    assert [s.action for s in off.steps] == ["take", "give", "throw"]
    assert off.steps[0].agents == ("robot",)
    assert [str(s) for s in on.steps] == ["take(greg, tape1, work_table)", "throw(greg, tape1, bin, bin_area)"]
    assert on.breakdown["needless_handover"] == 0.0


def test_idle_rule_keeps_the_human_busy_instead_of_waiting():
    # tape1: only the robot reaches it; tape2 and the bin: only Greg. Greg waits for the robot's give
    # unless he first deals with tape2.
    setting = ({"tape1": "work_table", "tape2": "work_table"}, {"robot": {"tape1"}, "greg": {"tape2", "bin"}})
    off = solve(problem(*setting, weights=NO_RULES))
    on = solve(problem(*setting, weights={**NO_RULES, "idle": 1.0}))
    assert off.stream("greg")[0].action == "give", "without the rule Greg first waits for the tape"
    assert on.stream("greg")[0].action == "take" and dict(on.stream("greg")[0].binding)["object"] == "tape2"
    assert on.breakdown["idle"] == 0.0


def test_makespan_rule_makes_agents_work_in_parallel():
    setting = ({"tape1": "work_table", "tape2": "work_table"}, {"robot": ALL, "greg": ALL})
    off = solve(problem(*setting, weights=NO_RULES))
    on = solve(problem(*setting, weights={**NO_RULES, "makespan": 1.0}))
    assert off.makespan == 4.0
    assert on.makespan == 2.0


def test_stability_rule_keeps_the_previous_allocation_10_5_2():
    setting = ({"tape1": "work_table"}, {"robot": ALL, "greg": ALL})
    fresh = solve(problem(*setting))
    assert agents_of(fresh, "tape1") == {"robot"}
    previous = {"throw_tape(tape1)": ["greg"]}
    kept = solve(problem(*setting, previous=previous))
    assert agents_of(kept, "tape1") == {"greg"}
    dropped = solve(problem(*setting, previous=previous, weights={"stability": 0.0}))
    assert agents_of(dropped, "tape1") == {"robot"}
    # ... but the allocation changes when keeping it is impossible.
    forced = solve(problem({"tape1": "work_table"}, {"robot": ALL, "greg": set()}, previous=previous))
    assert agents_of(forced, "tape1") == {"robot"} and forced.breakdown["stability"] == 4.0


def test_plan_reports_its_allocation():
    r = solve(problem({"tape1": "work_table"}, {"robot": ALL, "greg": ALL}))
    assert r.allocation(MODEL) == {"throw_tape(tape1)": ["robot"]}


# -- errors -------------------------------------------------------------------------------------------
def test_an_unreachable_tape_gives_a_named_error():
    with pytest.raises(NoPlan) as e:
        solve(problem({"tape1": "work_table"}, {"robot": {"bin"}, "greg": {"bin"}}))
    text = str(e.value)
    assert "tape1" in text and "isReachableBy" in text
    assert any("isReachableBy" in m for m in e.value.missing)


def test_a_missing_agent_capability_gives_a_named_error():
    d = DOMAIN.model_copy(deep=True)
    d.actions["throw"].agents = ["human"]
    facts = world_facts({"tape1": "work_table"}, {"robot": ALL}, agents=("robot",))
    world, _ = make_states(facts, {}, "robot")
    p = Problem(PlanningModel(d), "clean", ("work_table",), ("robot",), entities(["tape1"], humans=()), world)
    with pytest.raises(NoPlan) as e:
        solve(p)
    assert "only agents of type human may throw" in str(e.value)


def test_bad_requests_name_the_problem():
    req = dict(request_id="r1", domain="coworker", goal="clean", parameters={"surface": "work_table"},
               agents=["robot", "greg"], entities=entities(["tape1"]),
               world_facts=world_facts({"tape1": "work_table"}, {"robot": ALL, "greg": ALL}))
    assert plan(MODEL, PlanRequest(**req)).streams
    with pytest.raises(ProblemError, match="unknown goal 'fly'"):
        plan(MODEL, PlanRequest(**{**req, "goal": "fly"}))
    with pytest.raises(ProblemError, match="not a surface"):
        plan(MODEL, PlanRequest(**{**req, "parameters": {"surface": "tape1"}}))
    with pytest.raises(ProblemError, match="needs parameter"):
        plan(MODEL, PlanRequest(**{**req, "parameters": {}}))
    with pytest.raises(ProblemError, match="without a type"):
        plan(MODEL, PlanRequest(**{**req, "agents": ["robot", "anne"]}))


# -- determinism and budget ------------------------------------------------------------------------------
def test_same_input_same_plan_whatever_the_fact_order():
    on = {"tape1": "work_table", "tape2": "work_table", "tape3": "work_shelf"}
    reach = {"robot": {"tape1", "tape3", "bin"}, "greg": {"tape2", "tape3", "bin"}}
    facts = world_facts(on, reach)
    req = dict(request_id="r", domain="coworker", goal="clean", parameters={"surface": "work_table"},
               agents=["robot", "greg"], entities=entities(list(on)), modality=Modality.EQUAL_PARTNERS)
    first = plan(MODEL, PlanRequest(**req, world_facts=facts))
    for seed in range(3):
        shuffled = list(facts)
        random.Random(seed).shuffle(shuffled)
        again = plan(MODEL, PlanRequest(**req, world_facts=shuffled))
        assert again.body()["streams"] == first.body()["streams"]
        assert again.causal_links == first.causal_links and again.cost == first.cost
    assert first.modality is Modality.EQUAL_PARTNERS and first.optimal


def test_node_budget_bounds_the_search_deterministically():
    on = {f"tape{i}": "work_table" for i in range(1, 7)}
    reach = {"robot": set(on) | {"bin"}, "greg": set(on) | {"bin"}}
    small = [solve(problem(on, reach, budget=Budget(max_nodes=60, max_seconds=4.0))) for _ in range(2)]
    assert [str(r) for r in small] == [str(small[0])] * 2
    assert not small[0].optimal and small[0].stats.stopped_by == "nodes"
    assert len([s for s in small[0].steps if s.action == "throw"]) == 6


def test_budget_must_stay_below_the_query_timeout():
    with pytest.raises(ValueError):
        PlanBudget(max_seconds=10.0)


def test_goal_facts():
    ents = entities(["tape1"])
    before, _ = make_states(world_facts({"tape1": "work_table"}, {}), {}, "robot")
    assert not goal_holds(DOMAIN, "clean", {"surface": "work_table"}, before, ents)
    assert goal_holds(DOMAIN, "clean", {"surface": "work_shelf"}, before, ents)
    held, _ = make_states(world_facts({}, {}, held={"greg": "tape1"}), {}, "robot")
    assert not goal_holds(DOMAIN, "clean", {"surface": "work_table"}, held, ents), "a held tape is not thrown yet"
    r = solve(problem({"tape1": "work_table"}, {"robot": ALL, "greg": ALL}))
    after = dict(before)
    for s in r.steps:
        for f in MODEL.actions[s.action].posts:
            k = f({f"${n}": v for n, v in s.binding})
            after[k[:2]] = k[2]
    assert goal_holds(DOMAIN, "clean", {"surface": "work_table"}, after, ents)


def test_duplicate_detection_keeps_the_optimum():
    """Skipping nodes equivalent to cheaper ones (orderings of independent tasks) never changes the optimal cost."""
    from reasoning.htn.search import Search

    rng = random.Random(7)
    checked = 0
    for _ in range(12):
        tapes = [f"tape{i}" for i in range(1, 5)]
        on = {t: rng.choice(["work_table", "work_table", "work_shelf"]) for t in tapes}
        reach = {a: {e for e in tapes + ["bin"] if rng.random() < 0.6} for a in ("robot", "greg")}
        # max_nodes alone bounds the search (deterministic); the wall-clock safety net is lifted so
        # that a loaded machine cannot stop the search without duplicate detection early.
        budget = Budget(max_seconds=120.0)
        p = problem(on, reach, budget=budget)
        try:
            with_dups = Search(p).run()
        except NoPlan:
            continue
        s = Search(problem(on, reach, budget=budget))
        s.duplicates_exact = False
        without = s.run()
        assert with_dups.optimal and without.optimal
        assert with_dups.cost == pytest.approx(without.cost)
        assert with_dups.stats.nodes <= without.stats.nodes
        checked += 1
    assert checked >= 6


def test_orderings_of_one_agents_tapes_are_explored_once():
    on = {f"tape{i}": "work_table" for i in range(1, 7)}
    r = solve(problem(on, {"robot": set(on) | {"bin"}}, humans=()))
    assert r.optimal and r.stats.duplicates > 0
    assert len(r.steps) == 12
