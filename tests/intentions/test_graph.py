"""The Intention Graph (4.2): CPTs from tables 4.2-4.4 and formula 5.1, exclusivity, pgmpy vs enumeration."""

from __future__ import annotations

import random

import pytest

from schemas.domain import Domain, LikertCounts
from services.intention_recognition.graph import (
    ActionNode, GraphError, IntentionGraph, IntentionNode, contexts_of, intention_nodes, likert_probability)

from _greg import domain

MOVES = [ActionNode("move(greg,kitchen)", ("body_distance", "body_toward")),
         ActionNode("move(greg,table)", ("body_distance", "body_toward"))]
EQUAL = {"move(greg,kitchen)": 0.4, "move(greg,table)": 0.6}
APPROACH_TABLE = {("move(greg,table)", "body_distance"): "medium", ("move(greg,table)", "body_toward"): True,
                  ("move(greg,kitchen)", "body_distance"): "far", ("move(greg,kitchen)", "body_toward"): False}


def greg_graph(dist=None, actions=MOVES, intentions=("drink_water", "reorder_table")):
    d = domain()
    nodes = [n for n in intention_nodes(d) if n.name in intentions]
    dist = dist or {n: EQUAL for n in intentions}
    return IntentionGraph(contexts_of(d), nodes, actions, dist, toward_table=d.recognition.toward_table,
                          distance_table=d.recognition.distance_table)


def test_cpts_are_the_thesis_tables():
    g = greg_graph()
    m = g.model()
    dw = m.get_cpds("int:drink_water")
    assert dw.get_evidence() == ["ctx:hot_day"]
    # Table 4.2: P(I=1 | C=1) = 0.6, P(I=1 | C=0) = 0.4 (states ordered true, false for the context).
    assert dw.get_value(**{"int:drink_water": "true", "ctx:hot_day": "true"}) == pytest.approx(0.6)
    assert dw.get_value(**{"int:drink_water": "true", "ctx:hot_day": "false"}) == pytest.approx(0.4)
    toward = m.get_cpds("obs:move(greg,table):body_toward")
    assert toward.get_value(**{"obs:move(greg,table):body_toward": "true", "action": "move(greg,table)"}) == pytest.approx(0.8)
    assert toward.get_value(**{"obs:move(greg,table):body_toward": "true", "action": "move(greg,kitchen)"}) == pytest.approx(0.2)
    dist = m.get_cpds("obs:move(greg,table):body_distance")
    assert [dist.get_value(**{"obs:move(greg,table):body_distance": c, "action": "move(greg,table)"})
            for c in ("close", "medium", "far", "out_of_range")] == pytest.approx([0.39, 0.25, 0.2, 0.16])
    assert [dist.get_value(**{"obs:move(greg,table):body_distance": c, "action": "move(greg,kitchen)"})
            for c in ("close", "medium", "far", "out_of_range")] == pytest.approx([0.16, 0.2, 0.25, 0.39])
    act = m.get_cpds("action")
    assert act.get_evidence() == ["intention"]
    assert act.get_value(action="move(greg,table)", intention="drink_water") == pytest.approx(0.6)
    assert m.check_model()


def test_the_chain_is_an_exclusive_or_over_twenty_intentions_with_small_tables():
    """'which:k' counts the true intentions; 'one_intention' accepts exactly one achievable one."""
    d = domain()
    acts = [ActionNode(f"a{i}", ("hand_distance", "hand_toward")) for i in range(5)]
    ints = [IntentionNode(f"i{k}", ("hot_day",), {("true",): 0.2 + 0.03 * k, ("false",): 0.5}) for k in range(20)]
    dist = {f"i{k}": None if k == 3 else {a.id: (1 + (a.id == f"a{k % 5}")) / 6 for a in acts} for k in range(20)}
    g = IntentionGraph(contexts_of(d), ints, acts, dist, toward_table=d.recognition.toward_table,
                       distance_table=d.recognition.distance_table)
    m = g.model()
    assert max(c.values.size for c in m.get_cpds()) <= 2 * 22 * 22   # no table of 2^20 columns
    chain = m.get_cpds("which:2")
    assert chain.get_value(**{"which:2": "i1", "which:1": "(none)", "int:i1": "true"}) == 1.0
    assert chain.get_value(**{"which:2": "(several)", "which:1": "i0", "int:i1": "true"}) == 1.0
    obs = {(a.id, "hand_distance"): "medium" for a in acts} | {("a2", "hand_distance"): "close"}
    post = g.query({"hot_day": True}, obs)
    assert post.intentions["i3"] == 0.0                              # unachievable
    # P(I_i) proportional to p_i * prod_{j != i}(1 - p_j) * sum_a P(a | I_i) P(obs | a)
    p = [0.2 + 0.03 * k for k in range(20)]
    lik = {a.id: 1.0 for a in acts}
    for a in acts:
        for b in acts:
            lik[a.id] *= (0.39 if b.id == "a2" else 0.25) if a.id == b.id else (0.16 if b.id == "a2" else 0.2)
    w = []
    for k in range(20):
        if k == 3:
            w.append(0.0)
            continue
        others = 1.0
        for j in range(20):
            if j != k:
                others *= 1 - p[j]
        w.append(p[k] * others * sum(dist[f"i{k}"][a] * lik[a] for a in lik))
    assert [post.intentions[f"i{k}"] for k in range(20)] == pytest.approx([x / sum(w) for x in w], abs=1e-12)


def test_likert_formula_5_1():
    assert likert_probability([0, 0, 5, 5, 5]) == pytest.approx((5 * 0.5 + 5 * 0.7 + 5 * 0.9) / 15)
    assert likert_probability(LikertCounts(counts=[15, 0, 0, 0, 0])) == pytest.approx(0.1)
    with pytest.raises(GraphError, match="at least one answer"):
        likert_probability([0, 0, 0, 0, 0])


def test_tables_can_be_learnt_from_likert_counts():
    d = Domain.model_validate({
        "name": "q", "contexts": {"hot_day": {}},
        "intentions": {"drink": {"goal": [["$human", "hasDrunk", True]], "contexts": ["hot_day"],
                                 "likert": {"hot_day=true": {"counts": [0, 0, 1, 4, 10]}}}},
    })
    (node,) = intention_nodes(d)
    assert node.table[("true",)] == pytest.approx((0.5 + 4 * 0.7 + 10 * 0.9) / 15)
    assert node.table[("false",)] == 0.5  # not given: the context does not move the intention


def test_exclusive_or_node_gives_the_thesis_069_with_context():
    """HotDay=true, AlreadyDrank=false: 0.6*0.6 / (0.6*0.6 + 0.4*0.4) = 0.69 (4.4.4 test 2), not 0.6."""
    g = greg_graph()
    post = g.query({"hot_day": True, "already_drank": False}, APPROACH_TABLE)
    assert post.intentions["drink_water"] == pytest.approx(0.36 / 0.52)
    assert sum(post.intentions.values()) == pytest.approx(1.0)
    assert sum(post.actions.values()) == pytest.approx(1.0)
    no_ctx = g.query({}, APPROACH_TABLE)
    assert no_ctx.intentions["drink_water"] == pytest.approx(0.5)
    assert post.actions["move(greg,table)"] > 0.9


def test_unachievable_intention_has_zero_probability():
    g = greg_graph({"drink_water": None, "reorder_table": EQUAL})
    post = g.query({"hot_day": True}, APPROACH_TABLE)
    assert post.intentions == pytest.approx({"drink_water": 0.0, "reorder_table": 1.0})
    assert g.enumerate({"hot_day": True}, APPROACH_TABLE).intentions == pytest.approx(post.intentions)


def test_no_achievable_intention_gives_zeros_and_actions_from_geometry():
    """5.3: no strategy, probability zero; the actions are still inferred (4.2.5)."""
    g = greg_graph({"drink_water": None, "reorder_table": None})
    post = g.query({"hot_day": True, "already_drank": False}, APPROACH_TABLE)
    assert post.intentions == {"drink_water": 0.0, "reorder_table": 0.0}
    assert post.actions["move(greg,table)"] > 0.9
    assert g.enumerate({}, APPROACH_TABLE).actions == pytest.approx(post.actions)


def test_compiled_pgmpy_and_enumeration_agree_on_random_evidence():
    d = domain()
    rng = random.Random(7)
    names = ["drink_water", "reorder_table", "eat_cookie", "read_book"]
    actions = [ActionNode(f"a{i}", ("hand_distance", "hand_toward")) for i in range(4)] + MOVES
    for _ in range(12):
        dist = {}
        for n in names:
            w = [rng.random() for _ in actions]
            dist[n] = None if rng.random() < 0.2 else {a.id: x / sum(w) for a, x in zip(actions, w)}
        g = greg_graph(dist, actions, names)
        ctx = {c: rng.choice([True, False]) for c in ("hot_day", "break_time", "time_to_leave") if rng.random() < 0.5}
        obs = {}
        for a in actions:
            for kind in a.observations:
                if rng.random() < 0.8:
                    obs[(a.id, kind)] = rng.choice(["close", "medium", "far", "out_of_range"]) if kind.endswith(
                        "distance") else rng.choice([True, False])
        p, v, e = g.query(ctx, obs), g.query_pgmpy(ctx, obs), g.enumerate(ctx, obs)
        for other in (v, e):
            assert p.intentions == pytest.approx(other.intentions, abs=1e-9)
            assert p.actions == pytest.approx(other.actions, abs=1e-9)


def test_graph_without_intentions_uses_observations_only():
    """4.2.5: only actions and observations."""
    d = domain()
    g = IntentionGraph(contexts_of(d), [], MOVES, {}, toward_table=d.recognition.toward_table,
                       distance_table=d.recognition.distance_table)
    post = g.query({}, APPROACH_TABLE)
    assert post.intentions == {}
    lt = 0.25 * 0.8 * 0.25 * 0.8    # table: medium & toward under move(table); kitchen: far & not toward as 0-row
    lk = 0.2 * 0.2 * 0.2 * 0.2      # the same observations under move(kitchen)
    assert post.actions["move(greg,table)"] == pytest.approx(lt / (lt + lk))
    assert g.enumerate({}, APPROACH_TABLE).actions == pytest.approx(post.actions)


def test_bad_tables_and_evidence_are_named():
    bad = {"name": "q", "contexts": {"hot_day": {}},
           "intentions": {"drink": {"goal": [["$human", "hasDrunk", True]], "contexts": ["hot_day"],
                                    "table": {"cold_day=true": 0.3}}}}
    with pytest.raises(GraphError, match="cold_day"):
        intention_nodes(Domain.model_validate(bad))
    bad["intentions"]["drink"]["table"] = {"hot_day=maybe": 0.3}
    with pytest.raises(GraphError, match="no value 'maybe'"):
        intention_nodes(Domain.model_validate(bad))
    g = greg_graph()
    with pytest.raises(GraphError, match="observation body_distance of move\\(greg,table\\) has no value 'near'"):
        g.query({}, {("move(greg,table)", "body_distance"): "near"})
    with pytest.raises(GraphError, match="at least one action"):
        greg_graph(actions=[])
