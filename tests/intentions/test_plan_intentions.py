"""Plan intentions in the Intention Graph during a multi-agent MDP plan (thesis 9.7.1).

Greg's graph on the brackets domain of 9.6 while a MAMDP plan runs: each model instance of the plan
(the top model and the macros of its HTN tree) is an intention with the context *have a shared
plan* observed true, scored by formula 4.1 on the MAMDP's Q values; the domain's own intentions
(DrinkWater, ReadManual) stay beside them."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "mamdp"))

from _brackets import start_state  # noqa: E402
from _greg import GregRun  # noqa: E402

from reasoning.mamdp.engagement import HAVE_A_SHARED_PLAN  # noqa: E402
from reasoning.mamdp.plan import to_shared_plan  # noqa: E402
from schemas.enums import PlanState  # noqa: E402
from schemas.plans import HtnNode  # noqa: E402
from reasoning.mamdp.engagement import TASK, grouped_intention  # noqa: E402
from services.intention_recognition.entities import applicable  # noqa: E402
from services.intention_recognition.plan_intentions import (  # noqa: E402
    PlanModels, action_id, model_state, tree_names)
from sim.loader import load_domain  # noqa: E402

DOMAIN = load_domain("brackets")[0]
AGENTS = ["robot", "greg"]
TASKS = ["assemble_all_brackets"]
# sim/worlds/brackets.yaml: the glass and the bottle on the counter, the manual on the shelf
GLASS, BOTTLE = (6.65, 5.2, 0.96), (6.95, 5.2, 1.04)
BRACKET2 = (3.9, 3.15, 0.79)
BELIEF = {**start_state(), ("glass", "isAt"): "counter", ("bottle", "isAt"): "counter",
          ("glass", "capacity"): 0, ("bottle", "capacity"): 1, ("manual", "isAt"): "shelf"}


def mamdp_plan(planner, state=None, agents=AGENTS):
    state = dict(state or start_state())
    top = planner.solve(state, agents)
    steps = planner.horizon(state, agents, 12)
    plan = to_shared_plan(steps, plan_id="p1", agents=list(agents), top_name=top.parametrized_name, cost=1.0,
                          domain=DOMAIN)
    return plan.model_copy(update=dict(state=PlanState.EXECUTING, planner="mamdp"))


@pytest.fixture(scope="module")
def models():
    """The hierarchy built as the service builds it: in a background thread, at the first MAMDP plan
    (here one whose tree is only its root; the plan of the policy follows, made by the same models)."""
    m = PlanModels("brackets")
    root = HtnNode(name="robot.assembleallbrackets-greg.assembleallbrackets",
                   children=[HtnNode(name="take", node_id="n1")])
    from schemas.plans import PlanStream

    m.set_plan(type("P", (), {"htn": root, "streams": [PlanStream(agent=a) for a in AGENTS]})(), TASKS, BELIEF)
    assert m._thread is not None, "built in a background thread"
    assert m.wait(300)
    m.set_plan(mamdp_plan(m.planner), TASKS, BELIEF)
    return m


def greg(models, body=(4.0, 2.3)) -> GregRun:
    r = GregRun(dom=DOMAIN, world_name="brackets", intentions=None,
                beliefs={"greg": dict(BELIEF), "robot": dict(BELIEF)},
                objects={"glass": GLASS, "bottle": BOTTLE, "bracket2": BRACKET2}, body=body)
    r.rec.set_shared_plan(True)
    r.rec.set_plan_models(models)
    return r


# -- the pieces ---------------------------------------------------------------------------------------
def test_tree_names_are_the_model_instances_root_first_once_each():
    leaf = HtnNode(name="take", node_id="n1")
    tree = HtnNode(name="top", children=[
        HtnNode(name="m1", children=[HtnNode(name="m2", children=[leaf]), leaf]),
        HtnNode(name="m1", children=[leaf]), leaf])
    assert tree_names(tree) == [("top", None), ("m1", "top"), ("m2", "m1")]
    assert tree_names(None) == []


def test_a_share_is_the_grounded_action_of_the_domain():
    assert action_id("greg.clean.surface1") == "clean(greg,surface1)"
    assert action_id("greg.give.glue.robot") == "give(greg,glue,robot)"
    assert action_id("greg.take.bracket2") == "take(greg,bracket2)"


def test_the_belief_is_read_as_the_models_real_state():
    s = model_state({("work_surface1", "status"): "cleaned", ("glass", "capacity"): 1, ("x", "ok"): True},
                    {"work_surface1": "surface1"})
    assert s == {("surface1", "status"): "cleaned", ("glass", "capacity"): "1", ("x", "ok"): "true"}
    both = model_state({("work_surface1", "status"): "none", ("surface1", "status"): "glued"},
                       {"work_surface1": "surface1"})
    assert both == {("surface1", "status"): "glued"}, "a fact about the surface itself wins over its alias"


def test_shares_that_are_no_action_node_are_left_out():
    ids = ["move(greg,surface2)", "take(greg,glue)", "drink(greg,glass)"]
    d = PlanModels.on_actions({"greg.move.surface2": 0.3, "greg.take.glue": 0.1, "greg.wait": 0.6}, ids)
    assert d == pytest.approx({"move(greg,surface2)": 0.75, "take(greg,glue)": 0.25, "drink(greg,glass)": 0.0})
    assert PlanModels.on_actions({"greg.wait": 1.0, "greg.receive.glue.robot": 0.0}, ids) is None, \
        "waiting explains none of his actions"


@pytest.mark.slow
def test_the_plan_intentions_are_the_plans_model_instances(models):
    names = models.names
    assert names[0] == "robot.assembleallbrackets-greg.assembleallbrackets"
    assert "robot.assemble.bracket1.surface1-greg.assemble.bracket2.surface2" in names
    assert set(models.bounds(model_state(BELIEF, {}))) == set(names), "every instance is found from the tree"
    models.set_plan(None)
    assert models.names == [] and models.distributions(BELIEF, "greg", ["take(greg,glue)"]) == {}


@pytest.mark.slow
def test_expected_lengths_are_expected_costs_and_completed_is_a_goal_state(models):
    """9.7.1: a plan intention's expected length is its model's expectedCost from the state (seconds,
    the MAMDP's costs); it is completed when its model is in a goal state."""
    from reasoning.mamdp.engagement import expected_length

    models.set_plan(mamdp_plan(models.planner), TASKS, BELIEF)
    real = model_state(BELIEF, models.planner.library.aliases)
    lengths, done = models.progress(BELIEF, "greg")
    bounds = models.bounds(real)
    assert done == [] and set(lengths) <= set(bounds)
    for name, b in bounds.items():
        if _has(b, real):
            assert lengths[name] == pytest.approx(expected_length(b, real)) and lengths[name] > 0
        else:  # (the glue handover's model has no state with the glue on the table)
            assert name not in lengths
    assert len(lengths) >= 3
    top = models.names[0]
    assert all(lengths[top] >= x - 1e-9 for x in lengths.values()), "the whole task takes longest"
    # every bracket to its hand: the get macro (9.6.2.2) of the plan is at its goal
    get = next(n for n in models.names if "get.bracket" in n)
    held = {**BELIEF, **{(b, "isAt"): a for b, a in _holders(get).items()}}
    lengths2, done2 = models.progress(held, "greg")
    assert get in done2 and top not in done2
    assert lengths2[top] < lengths[top], "closer to the goal, a shorter expected length"


def _has(bound, real) -> bool:
    from reasoning.mamdp.errors import ModelError

    try:
        return bound.state_index(real) >= 0
    except ModelError:
        return False


def _holders(name: str) -> dict[str, str]:
    """``robot.get.bracket1-greg.get.bracket2`` -> {bracket1: robot, bracket2: greg}."""
    from reasoning.mamdp import names as N

    return {N.parts(seg)[2]: N.subject(seg) for seg in N.split_agents(name)}


# -- in the graph ------------------------------------------------------------------------------------
@pytest.fixture()
def running(models):
    models.set_plan(mamdp_plan(models.planner), TASKS, BELIEF)
    return models


@pytest.mark.slow
def test_plan_intentions_sit_beside_the_domain_intentions_with_their_context(running):
    r = greg(running)
    r.step()
    est = r.last().estimate
    assert set(est.intentions) == set(running.names) | {"drink_water", "read_manual"}
    assert est.contexts[HAVE_A_SHARED_PLAN] is True
    assert sum(est.intentions.values()) == pytest.approx(1.0)
    # every intention with its expected length (9.7.1): declared for the domain's, expectedCost for the plan's
    assert est.expected_lengths["drink_water"] == 20.0 and est.expected_lengths["read_manual"] == 900.0
    lengths, _ = running.progress(BELIEF, "greg")
    assert {k: v for k, v in est.expected_lengths.items() if k in running.names} == pytest.approx(lengths)
    assert running.names[0] in est.expected_lengths and len(lengths) >= 3
    r.rec.set_plan_models(None)
    r.step()
    assert set(r.last().estimate.intentions) == set(), "without the models: the actions-only graph (4.2.5)"


@pytest.mark.slow
def test_working_on_his_part_the_plan_explains_him(running):
    """Greg reaches for bracket2 at the table, his part of the plan: the plan intentions together are his
    most likely intention (their prior together is one intention's, plan_prior), and the take is detected."""
    r = greg(running)
    r.wait(0.5)
    r.reach(BRACKET2, stop=0.02)
    est = r.last().estimate
    plan_mass = sum(p for k, p in est.intentions.items() if k in running.names)
    others = [p for k, p in est.intentions.items() if k not in running.names]
    assert plan_mass > 0.4 and all(plan_mass > p + 0.1 for p in others), est.intentions
    assert grouped_intention(est.intentions, set(running.names), set(running.names), 0.4, 0.1) == (TASK, True)
    assert [d.action_id for d in r.detected][-1].endswith("take") and r.detected[-1].target == "bracket2"


@pytest.mark.slow
def test_a_drink_during_the_plan_is_the_most_likely_intention(running):
    """Greg walks to the counter, takes the bottle and fills the glass: DrinkWater (9.7.1). The models
    have no state with him at the counter: there the plan intentions explain only his ways back."""
    r = greg(running)
    r.walk_to(6.8, 4.8)
    r.wait(0.5)
    assert ("move", "counter") in [(d.action, d.target) for d in r.detected]
    state = r.rec.belief("greg", r.t)
    ids = [a.id for a in applicable(DOMAIN, r.rec.entities, "greg", state)]
    dists = running.distributions(state, "greg", ids)
    assert dists[running.names[0]] is not None, "the whole task: his way back to it"
    back = {f"move(greg,{x})" for x in ("table", "surface1", "surface2", "surface3")}
    for name, d in dists.items():  # (a model without the glue on the table, the handover's, has none)
        assert d is None or {a for a, p in d.items() if p > 0} <= back, name
    r.reach(BOTTLE)
    r.wait(0.3)
    r.retract()
    r.reach(GLASS)
    est = r.last().estimate
    assert est.most_likely_intention == "drink_water" and est.intention_selected
    assert est.intentions["drink_water"] > 0.9


# -- the service ------------------------------------------------------------------------------------
@pytest.mark.slow
def test_the_service_builds_plan_intentions_for_a_mamdp_plan(tmp_path, models):
    """plans/current from planner/mamdp with a stream of Greg's: his recogniser gets the models (built in
    the background); an HTN plan, or a plan without him (the robot alone, 9.7.1), does not."""
    from hri.bus import FakeBus
    from hri.settings import load
    from services.intention_recognition.adapter import IntentionRecognitionService

    scenario = tmp_path / "s.yaml"
    scenario.write_text("""name: s
domain: brackets
world: brackets
duration: 1
agents:
  robot: {id: robot, start: {position: [4.0, 2.2], yaw: 1.57}}
  humans:
    - {id: greg, start: {position: [4.0, 3.8], yaw: -1.57}}
""")
    svc = IntentionRecognitionService(load(scenario=str(scenario)))
    net = FakeBus("intention_recognition")
    svc.setup(net)
    pm = FakeBus("plan_management", network=net.network)
    rec = svc.recognizers["greg"]
    plan = mamdp_plan(models.planner)
    pm.publish("plans/current", plan.model_copy(update=dict(planner="htn")))
    assert svc.plan_models is None and rec.plan_models is None, "an HTN plan has no plan intentions"
    pm.publish("plans/current", plan)
    assert rec.in_plan and rec.plan_models is svc.plan_models is not None
    assert svc.plan_models.names == models.names
    assert svc.plan_models.wait(300), svc.plan_models.error
    alone = plan.model_copy(update=dict(streams=[s for s in plan.streams if s.agent == "robot"]))
    pm.publish("plans/current", alone)
    assert rec.plan_models is None and not rec.in_plan, "replanned without him: his graph is his own again"
    pm.publish("plans/current", plan.model_copy(update=dict(state=PlanState.SUCCEEDED)))
    assert rec.plan_models is None and svc.plan_models.names == []


@pytest.mark.slow
def test_the_robot_at_no_place_of_the_models_still_scores_his_part(running):
    """Greg at surface2 with the glue and bracket2, not having seen the robot arrive (his belief: the robot
    `isAt none`, which 9.6's models cannot represent). His part, clean(greg,surface2), must still be
    explained by the plan (the mean over the robot's places, PlanModels.placed), not by nothing."""
    state = {**BELIEF, ("greg", "isAt"): "surface2", ("glue", "isAt"): "greg", ("bracket2", "isAt"): "greg",
             ("bracket1", "isAt"): "robot", ("robot", "isAt"): "none"}
    real = model_state(state, running.planner.library.aliases)
    assert len(running.placed(real, "greg")) == 4, "the robot at each of the four locations"
    ids = [a.id for a in applicable(DOMAIN, greg(running).rec.entities, "greg", state)]
    assert "clean(greg,surface2)" in ids
    dists = running.distributions(state, "greg", ids)
    scored = {n: d for n, d in dists.items() if d is not None}
    assert scored, "no plan intention explains him while he does his part"
    assert max(d["clean(greg,surface2)"] for d in scored.values()) > 0.5
    lengths, _ = running.progress(state, "greg")
    assert running.names[0] in lengths and lengths[running.names[0]] > 0
