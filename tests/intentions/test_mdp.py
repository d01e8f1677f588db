"""Human MDPs (4.2.2, 4.4.3): relevance, a hand-solved case, the thesis's two models, caching."""

from __future__ import annotations

import numpy as np
import pytest

from schemas.domain import Domain
from services.intention_recognition.entities import ApplicableCache, EntityTable, applicable
from services.intention_recognition.mdp import HumanMDP, ImpossibleIntention, MDPCache, relevant_predicates

from _greg import HUMAN_BELIEF, ROBOT_BELIEF, domain, entities

LINE = Domain.model_validate({
    "name": "line",
    "types": {"agent": None, "human": "agent", "location": None},
    "actions": {
        "step": {
            "parameters": {"agent": "human", "to": "location"},
            "target": "$to", "observation": "body",
            "preconditions": [["$agent", "isAt", "$from"], ["$from", "next", "$to"]],
            "postconditions": [["$agent", "isAt", "$to"]],
        },
    },
    "intentions": {"reach_c": {"goal": [["$human", "isAt", "c"]]}},
    "recognition": {"discount": 0.5, "reward": 100.0},
})


def line_entities():
    t = EntityTable()
    for loc in "abc":
        t.add(LINE, loc, "location")
    t.add(LINE, "h", "human")
    return t.by_type


def line_state(at):
    return {("h", "isAt"): at, ("a", "next"): "b", ("b", "next"): "c", ("b", "prev"): "a", ("b", "next2"): "a"}


def test_relevance_is_the_goal_closed_under_preconditions():
    assert relevant_predicates(LINE, LINE.intentions["reach_c"]) == {"isAt", "next"}


def test_hand_solved_line():
    """a -> b -> c with a way back b -> a: Q(a, step b) = g R, Q(b, step c) = R, Q(b, step a) = g^2 R."""
    d = LINE.model_copy(deep=True)
    d.actions["back"] = d.actions["step"].model_copy(update={
        "preconditions": [["$agent", "isAt", "$from"], ["$to", "next", "$from"]]})
    mdp = HumanMDP(d, "reach_c", "h", line_entities())
    at_a, at_b = line_state("a"), line_state("b")
    assert mdp.q_value(at_a, "step(h,b)") == pytest.approx(50.0)
    assert mdp.q_value(at_b, "step(h,c)") == pytest.approx(100.0)
    assert mdp.q_value(at_b, "back(h,a)") == pytest.approx(25.0)
    assert mdp.q_value(at_b, "step(h,a)") == 0.0  # not applicable
    dist = mdp.action_distribution(at_b, ["step(h,c)", "back(h,a)"])
    assert dist == pytest.approx({"step(h,c)": 0.8, "back(h,a)": 0.2})
    assert mdp.value(line_state("c")) == 0.0  # goal states are absorbing


def test_bellman_equation_holds_after_value_iteration():
    mdp = HumanMDP(domain(), "reorder_table", "greg", entities())
    mdp.ensure(HUMAN_BELIEF)
    for i, edges in enumerate(mdp.edges):
        for e in edges:
            r = mdp.reward if mdp.goal[e.next] else 0.0
            assert mdp.q[mdp.action_ids[e.action.id], i] == pytest.approx(r + mdp.discount * mdp.v[e.next])
        if edges:
            assert mdp.v[i] == pytest.approx(max(mdp.q[mdp.action_ids[e.action.id], i] for e in edges))


def test_thesis_models_state_spaces():
    d = domain()
    assert relevant_predicates(d, d.intentions["drink_water"]) == {"isAt", "capacity", "hasObject", "hasDrunk"}
    assert relevant_predicates(d, d.intentions["reorder_table"]) == {"isAt", "hasObject"}
    rt = HumanMDP(d, "reorder_table", "greg", entities())
    assert "fill" not in rt.actions and "drink" not in rt.actions
    assert {"move", "take", "place"} <= set(rt.actions)


def test_moving_is_equally_likely_under_both_intentions_from_the_shelf():
    """Why 4.4.4 test 1 starts with a tie: one move more costs one step for both plans."""
    d, ents = domain(), entities()
    ids = [a.id for a in applicable(d, ents, "greg", HUMAN_BELIEF)]
    assert ids == ["move(greg,kitchen)", "move(greg,table)"]
    dw = HumanMDP(d, "drink_water", "greg", ents).action_distribution(HUMAN_BELIEF, ids)
    rt = HumanMDP(d, "reorder_table", "greg", ents).action_distribution(HUMAN_BELIEF, ids)
    assert dw == pytest.approx(rt)
    assert dw["move(greg,table)"] > dw["move(greg,kitchen)"]


def test_policies_are_the_thesis_plans():
    d, ents = domain(), entities()
    dw = HumanMDP(d, "drink_water", "greg", ents)
    assert [a.id for a in dw.rollout(HUMAN_BELIEF, 10)] == [
        "move(greg,table)", "take(greg,bottle,table)", "fill(greg,glass,bottle,table)", "drink(greg,glass,table)"]
    rt = HumanMDP(d, "reorder_table", "greg", ents)
    plan = [a.id for a in rt.rollout(HUMAN_BELIEF, 20)]
    assert len(plan) == 8 and plan[-1].startswith("place(") and plan[-1].endswith(",kitchen)")
    assert rt.value(HUMAN_BELIEF) == pytest.approx(rt.reward * rt.discount ** 7)


def test_drinking_is_impossible_in_the_robots_belief():
    d, ents = domain(), entities()
    dw = HumanMDP(d, "drink_water", "greg", ents)
    ids = [a.id for a in applicable(d, ents, "greg", ROBOT_BELIEF)]
    assert dw.action_distribution(ROBOT_BELIEF, ids) is None
    assert dw.value(ROBOT_BELIEF) == 0.0
    assert dw.value(HUMAN_BELIEF) > 0.0


def test_cache_reuses_solved_models_and_extends_on_new_states():
    d, ents = domain(), entities()
    cache = MDPCache()
    m = cache.get(d, "drink_water", "greg", ents)
    assert cache.get(d, "drink_water", "greg", ents) is m
    m.ensure(HUMAN_BELIEF)
    solves, n = m.solves, len(m.states)
    at_table = {**HUMAN_BELIEF, ("greg", "isAt"): "table"}
    m.ensure(at_table)  # reachable from the first belief: no new solve
    assert m.solves == solves
    m.ensure(ROBOT_BELIEF)  # another bottle: explored and solved again
    assert m.solves == solves + 1 and len(m.states) > n
    assert len(cache) == 1
    cache.get(d, "reorder_table", "greg", ents)
    assert len(cache) == 2


def test_vectorised_arrays_have_one_row_per_grounded_action():
    m = HumanMDP(domain(), "drink_water", "greg", entities())
    m.ensure(HUMAN_BELIEF)
    assert m.q.shape == (len(m.action_ids), len(m.states))
    assert np.all(m.q >= 0)


def test_unknown_intention_is_refused_with_its_name():
    with pytest.raises(ImpossibleIntention, match="unknown intention 'fly'"):
        HumanMDP(domain(), "fly", "greg", entities())


def test_state_space_is_bounded():
    m = HumanMDP(domain(), "reorder_table", "greg", entities(), max_states=10)
    m.ensure(HUMAN_BELIEF)
    assert m.truncated and len(m.states) == 10


def test_state_variables_are_the_thesis_ones():
    """4.4.3: DrinkWater's S is Greg's place, the glass's and bottle's places and capacities."""
    d, ents = domain(), entities()
    dw = HumanMDP(d, "drink_water", "greg", ents)
    assert {("greg", "isAt"), ("glass", "isAt"), ("bottle", "isAt"), ("glass", "capacity"),
            ("bottle", "capacity")} <= dw.keys
    assert not any(s == "robot" for s, _ in dw.keys)  # other agents are not part of Greg's MDP
    rt = HumanMDP(d, "reorder_table", "greg", ents)
    assert rt.keys == {("greg", "isAt"), ("glass", "isAt"), ("bottle", "isAt"), ("greg", "hasObject")}


def test_only_the_objects_an_intention_is_about_enter_its_mdp():
    from sim.loader import load_scenario

    loaded = load_scenario("cookie")
    ents = EntityTable.from_scenario(loaded).by_type
    eat = HumanMDP(loaded.domain, "eat_cookie", "max", ents)
    subjects = {s for s, _ in eat.keys}
    assert {"cookie_box", "cookies", "max"} <= subjects
    assert not subjects & {"bob", "robot", "mug", "book", "keys", "water_bottle"}


def test_fast_groundings_equal_hri_logic():
    """entities.bindings finds exactly the groundings of reasoning.logic.groundings."""
    from reasoning import logic
    from sim.loader import load_scenario
    from services.intention_recognition.entities import bindings

    cases = [(domain(), entities(), "greg", s) for s in (HUMAN_BELIEF, ROBOT_BELIEF,
                                                          {**HUMAN_BELIEF, ("greg", "isAt"): "table"})]
    loaded = load_scenario("cookie")
    state = {(o.id, "isAt"): "table" for o in loaded.world.objects}
    state.update({("max", "isAt"): "table", ("max", "hasObject"): "none", ("cookie_box", "isOpen"): True,
                  ("cookie_box", "capacity"): 1.0, ("max", "isInRoom"): "living_room"})
    cases.append((loaded.domain, EntityTable.from_scenario(loaded).by_type, "max", state))
    for d, ents, human, st in cases:
        for name, action in d.actions.items():
            actor = next((p for p, t in action.parameters.items() if human in ents.get(t, ())), None)
            if actor is None:
                continue
            want = {tuple(str(b[f"${p}"]) for p in action.parameters)
                    for b in logic.groundings(action, st, ents, fixed={actor: human})}
            got = {tuple(str(b[f"${p}"]) for p in action.parameters) for b in bindings(action, st, ents, {actor: human})}
            assert got == want, name


def test_applicable_cache_answers_as_applicable_and_ignores_other_predicates():
    """The recognizer's memo of the applicable actions (issue 19): the same answer as
    :func:`applicable` for every state, reused when only facts no precondition names changed."""
    d, ents = domain(), entities()
    cache = ApplicableCache(d, ents, "greg")
    assert cache.relevant is not None and "isAt" in cache.relevant and "weather" not in cache.relevant
    moved = {**HUMAN_BELIEF, ("greg", "isAt"): "table"}
    for state in (HUMAN_BELIEF, ROBOT_BELIEF, moved, HUMAN_BELIEF, moved):
        assert cache(state) == applicable(d, ents, "greg", state)
    assert cache.hits == 2
    other = {**moved, ("sky", "weather"): "rain"}
    assert cache(other) == applicable(d, ents, "greg", other) and cache.hits == 3
    assert cache(moved) is not cache(moved)  # a copy: the caller may change its list
