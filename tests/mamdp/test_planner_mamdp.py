"""planner/mamdp: the MAMDP behind the planner interface (6.2.2, 9.7), in-process and on a FakeBus."""

from __future__ import annotations

import pytest

from hri.bus import FakeBus, FakeNetwork
from schemas.enums import PlanErrorKind
from schemas.facts import Fact
from schemas.plans import PlanBudget, PlanError, PlanRequest, SharedPlan
from services.plan_management.planners import REGISTRY, PlannerServer


def facts(**changes):
    state = {("robot", "isAt"): "table", ("greg", "isAt"): "table", ("glue", "isAt"): "table"}
    for i in (1, 2, 3):
        state[(f"bracket{i}", "isAt")] = "table"
        state[(f"work_surface{i}", "status")] = "none"          # the world's furniture (aliases)
    state.update({tuple(k.split("__")): v for k, v in changes.items()})
    return [Fact(subject=s, predicate=p, value=v) for (s, p), v in state.items()]


def request(**kw):
    base = dict(request_id="m1", domain="brackets", goal="assemble_brackets", agents=["robot", "greg"],
                world_facts=facts(), budget=PlanBudget(max_seconds=4.9))
    base.update(kw)
    return PlanRequest(**base)


@pytest.fixture(scope="module")
def server(full_planner):
    s = PlannerServer("mamdp")
    # the brackets hierarchy the other tests solved (the same model file): built once per session
    s.planners["mamdp"].interface._planners[("brackets", "assemble_all_brackets")] = full_planner
    return s


def test_mamdp_is_in_the_registry():
    assert "mamdp" in REGISTRY


def test_a_plan_from_the_start(server):
    plan = server.answer("mamdp", request())
    assert isinstance(plan, SharedPlan), plan
    assert plan.planner == "mamdp" and plan.request_id == "m1" and plan.plan_id == "plan-m1"
    assert [s.agent for s in plan.streams] == ["robot", "greg"]
    assert all(s.nodes for s in plan.streams)
    tasks = {n.task for s in plan.streams for n in s.nodes}
    assert {"take", "move", "clean"} <= tasks
    assert plan.cost > 0 and plan.makespan > 0 and plan.htn.name.startswith("robot.assembleallbrackets-greg")


def test_the_plan_follows_the_state(server):
    """Greg already holds the glue at the second surface: the plan starts from there."""
    plan = server.answer("mamdp", request(request_id="m2", world_facts=facts(glue__isAt="greg",
                                                                                greg__isAt="surface2")))
    assert isinstance(plan, SharedPlan), plan
    greg = next(s for s in plan.streams if s.agent == "greg")
    assert not any(n.task == "take" and n.parameters.get("object") == "glue" for n in greg.nodes)


def test_a_single_agent_plan(server):
    plan = server.answer("mamdp", request(request_id="m3", agents=["robot"]))
    assert isinstance(plan, SharedPlan), plan
    assert [s.agent for s in plan.streams] == ["robot"]
    assert all(n.agents == ["robot"] for n in plan.streams[0].nodes)


def test_the_goal_holds(server):
    done = facts(work_surface1__status="completed", work_surface2__status="completed",
                 work_surface3__status="completed", bracket1__isAt="surface1", bracket2__isAt="surface2",
                 bracket3__isAt="surface3")
    plan = server.answer("mamdp", request(request_id="m4", world_facts=done))
    assert isinstance(plan, SharedPlan) and not any(s.nodes for s in plan.streams) and plan.reason


@pytest.mark.parametrize("change, kind, text", [
    ({"goal": "fly"}, PlanErrorKind.UNKNOWN_GOAL, "unknown goal"),
    ({"domain": "coworker", "goal": "clean"}, PlanErrorKind.BAD_REQUEST, "no multi-agent MDP models"),
    ({"agents": ["robot", "max"]}, PlanErrorKind.BAD_REQUEST, "max"),
    ({"world_facts": facts(greg__isAt="the_moon")}, PlanErrorKind.BAD_REQUEST, "the_moon"),
    ({"world_facts": facts(greg__isAt="counter")}, PlanErrorKind.BAD_REQUEST,
     "greg is at counter, away from the locations of the models"),
    ({"domain": "nowhere"}, PlanErrorKind.BAD_REQUEST, "nowhere"),
])
def test_bad_requests_are_plan_errors(server, change, kind, text):
    out = server.answer("mamdp", request(request_id="bad", **change))
    assert isinstance(out, PlanError) and out.kind is kind and text in out.error, out
    assert out.planner == "mamdp"


def test_over_the_bus(server):
    net = FakeNetwork()
    bus = FakeBus("plan_management", network=net)
    server = PlannerServer(planners=server.planners)
    server.serve(bus)
    try:
        client = FakeBus("client", network=net)
        (r,) = client.get("planner/mamdp", payload=request(request_id="bus1", agents=["greg", "robot"]))
        assert r.ok and isinstance(r.message, SharedPlan) and [s.agent for s in r.message.streams] == ["greg", "robot"]
    finally:
        server.close()


def test_the_budget_bounds_a_build_and_the_next_request_goes_on():
    server = PlannerServer("mamdp")
    out = server.answer("mamdp", request(request_id="b1", budget=PlanBudget(max_seconds=0.001)))
    assert isinstance(out, PlanError) and out.kind is PlanErrorKind.BUDGET, out
    planner = server.planners["mamdp"].interface.planner("brackets", "assemble_all_brackets")
    kept = len(planner.hierarchy.models)
    out = server.answer("mamdp", request(request_id="b2"))
    assert isinstance(out, SharedPlan), out
    assert len(planner.hierarchy.models) >= kept
