"""Plan intentions scored on the human's primitive actions (9.7.1, formula 4.1, macros expanded, A.2)."""

from __future__ import annotations

import math

import pytest

from reasoning.mamdp import names as N
from reasoning.mamdp.engagement import human_action_distribution, human_primitive_distribution

from _brackets import start_state

AGENTS = ["robot", "greg"]


def _sub(planner, bound, name):
    for a, action in enumerate(bound.model.actions):
        if action.is_macro and N.convert_real(action.name, bound.space.parameters) == name:
            return planner.hierarchy.sub_model(bound.model, a, bound.space)
    raise AssertionError(f"{name} is not a macro of {bound.parametrized_name}")


def _by_hand(h, bound, state, human):
    """4.1 recomputed: V/Q per applicable action; a primitive's weight to his share (his wait if he has
    none), a macro's shared by its sub-model's own (expanded) distribution."""
    i = bound.state_index(state)
    v = float(bound.model.value[i])
    want: dict[str, float] = {}
    for a, q in bound.model.q_values(i).items():
        if not math.isfinite(q):
            continue
        w = 1.0 if q <= 0 else v / q
        action = bound.model.actions[a]
        if action.is_macro:
            sub = h.sub_model(bound.model, a, bound.space)
            d = None if sub is None else human_primitive_distribution(h, sub, state, human)
            for k, p in (d or {}).items():
                want[k] = want.get(k, 0.0) + w * p
        else:
            real = N.convert_real(action.name, bound.space.parameters)
            share = next((s for s in N.split_agents(real) if N.subject(s) == human), f"{human}.wait")
            want[share] = want.get(share, 0.0) + w
    total = sum(want.values())
    return {k: x / total for k, x in want.items()}


def test_primitive_actions_score_as_formula_4_1_on_his_share(full_planner):
    """GetObject-GetObject (9.6.2.2): his share of each joint action, 4.1's weights; his part of the
    policy (take bracket2) is the most likely."""
    state = start_state()
    h = full_planner.hierarchy
    top = full_planner.solve(state, AGENTS)
    assemble = _sub(full_planner, top, "robot.assemble.bracket1.surface1-greg.assemble.bracket2.surface2")
    get = _sub(full_planner, assemble, "robot.get.bracket1-greg.get.bracket2")
    got = human_primitive_distribution(h, get, state, "greg")
    want = _by_hand(h, get, state, "greg")
    assert got is not None and got.keys() == want.keys()
    assert all(got[k] == pytest.approx(want[k]) for k in want)
    assert max(got, key=got.get) == "greg.take.bracket2", "his part of the policy is the most likely"
    flat = human_action_distribution(get, state, "greg")
    for k, p in flat.items():  # a primitive share keeps 4.1's weight relative to the other primitives
        if N.verb(k) == "take":
            assert got[k] / got["greg.take.bracket2"] == pytest.approx(p / flat["greg.take.bracket2"])


def test_macros_are_expanded_into_the_human_primitive_actions(full_planner):
    """The top model's actions are all macros; its plan intention scores only primitive shares of his,
    a macro's weight shared as its sub-model shares it."""
    state = start_state()
    h = full_planner.hierarchy
    top = full_planner.solve(state, AGENTS)
    assert all(a.is_macro for a in top.model.actions)
    dist = human_primitive_distribution(h, top, state, "greg")
    assert dist is not None and sum(dist.values()) == pytest.approx(1.0)
    verbs = {N.verb(k) for k in dist}
    assert all(k.startswith("greg.") for k in dist)
    assert verbs <= {"move", "take", "clean", "glue", "fix", "give", "receive", N.WAIT}
    want = _by_hand(h, top, state, "greg")
    assert dist.keys() == want.keys()
    assert all(dist[k] == pytest.approx(want[k]) for k in want)


def test_no_distribution_where_the_models_have_no_state(full_planner):
    """Greg at the counter (away from the four locations of 9.6) or someone not in the model: None."""
    state = start_state()
    h = full_planner.hierarchy
    top = full_planner.solve(state, AGENTS)
    away = {**state, ("greg", "isAt"): "counter"}
    assert human_primitive_distribution(h, top, away, "greg") is None
    assert human_primitive_distribution(h, top, state, "maya") is None
    done = start_state(surface1__status="completed", surface2__status="completed", surface3__status="completed")
    assert human_primitive_distribution(h, top, done, "greg") is None, "at its goal the model predicts nothing"


def test_his_own_goal_in_a_joint_model(full_planner):
    """G is any agent's goal (9.4.5): the robot holding bracket1 puts GetObject-GetObject at a goal state,
    but Greg's own goal there (his bracket in his hand) holds only once he has taken it."""
    from reasoning.mamdp.engagement import human_goal_reached

    state = start_state()
    top = full_planner.solve(state, AGENTS)
    assemble = _sub(full_planner, top, "robot.assemble.bracket1.surface1-greg.assemble.bracket2.surface2")
    get = _sub(full_planner, assemble, "robot.get.bracket1-greg.get.bracket2")
    robot_done = {**state, ("bracket1", "isAt"): "robot"}
    i = get.state_index(robot_done)
    assert get.model.goal[i], "the joint model is at a goal state (OR)"
    assert human_goal_reached(get, robot_done, "robot") is True
    assert human_goal_reached(get, robot_done, "greg") is False
    both = {**robot_done, ("bracket2", "isAt"): "greg"}
    assert human_goal_reached(get, both, "greg") is True
    assert human_goal_reached(get, state, "greg") is False
    assert human_goal_reached(get, state, "maya") is None
    assert human_goal_reached(get, {**state, ("greg", "isAt"): "counter"}, "greg") is None


@pytest.mark.parametrize("intentions,expected", [
    # the plan intentions together (0.7) stand out against a domain intention; his own task's share wins
    ({"top": 0.3, "mine": 0.3, "other": 0.1, "drink": 0.3}, ("(his task)", True)),
    ({"top": 0.2, "mine": 0.2, "drink": 0.6}, ("drink", False)),  # 0.6 < 0.4 + delta2: nothing stands out
    ({"top": 0.4, "mine": 0.4, "other": 0.05, "drink": 0.15}, ("(his task)", True)),
    # no single plan intention beats the drink (0.3), but together they do: not an interruption
    ({"top": 0.25, "mine": 0.25, "other": 0.2, "drink": 0.3}, ("(his task)", False)),
    ({"top": 0.05, "mine": 0.05, "other": 0.05, "drink": 0.85}, ("drink", True)),
    # another task of the shared goal: the plan stands out, and within it the others
    ({"top": 0.05, "mine": 0.05, "other": 0.85, "drink": 0.05}, ("other", True)),
    ({"drink": 0.0}, (None, False)),
])
def test_grouped_intention_applies_4_2_4_to_the_plan_then_to_his_task(intentions, expected):
    from reasoning.mamdp.engagement import TASK, grouped_intention

    got = grouped_intention(intentions, {"top", "mine"}, {"top", "mine", "other"}, 0.5, 0.25)
    assert got == (TASK if expected[0] == "(his task)" else expected[0], expected[1])
