"""The MAMDP hierarchy built in the background at plan management start (MamdpPlanner.prepare):
the first goal only explores the top model; one arriving before the build is over waits for it
(nothing built twice); the plan is the one a cold build answers."""

from __future__ import annotations

import threading

from reasoning.mamdp import policy
from reasoning.mamdp.hierarchy import Hierarchy
from schemas.plans import SharedPlan
from services.plan_management.mamdp_planner import MamdpPlanner
from services.plan_management.planners import PlannerServer

from test_planner_mamdp import request

AGENTS = ["robot", "greg"]
KEY = ("brackets", "assemble_all_brackets")


def nodes(plan: SharedPlan) -> list:
    return [(s.agent, [(n.task, dict(n.parameters)) for n in s.nodes]) for s in plan.streams]


def test_after_the_background_build_the_first_goal_only_explores_the_top_model():
    cold = MamdpPlanner()
    ref = cold.plan(request())
    cold_h = cold.interface._planners[KEY].hierarchy

    warm = MamdpPlanner()
    thread = warm.prepare("brackets", AGENTS)
    assert thread is not None
    thread.join()
    h = warm.interface._planners[KEY].hierarchy
    prepared = list(h.stats.built)
    assert len(prepared) > 10                       # the sub-MAMDPs and single-agent models
    plan = warm.plan(request())
    assert h.stats.built[len(prepared):] == ["robot.assembleallbrackets-greg.assembleallbrackets"]
    # the same models, values and plan as the cold build
    assert set(h.models) == set(cold_h.models)
    for key, model in h.models.items():
        assert (model.value == cold_h.models[key].value).all(), key
    assert plan.cost == ref.cost and nodes(plan) == nodes(ref)
    assert warm.prepare("brackets", AGENTS) is None   # prepared once


def test_a_goal_arriving_before_the_hierarchy_is_ready_waits_for_it(monkeypatch):
    gate, order = threading.Event(), []
    prepare, solve = Hierarchy.prepare, policy.MamdpPlanner.solve

    def held_prepare(self, slots):
        gate.wait()
        prepare(self, slots)
        order.append("prepared")

    def recorded_solve(self, state, agents):
        order.append("solve")
        return solve(self, state, agents)

    monkeypatch.setattr(Hierarchy, "prepare", held_prepare)
    monkeypatch.setattr(policy.MamdpPlanner, "solve", recorded_solve)
    planner = MamdpPlanner()
    building = planner.prepare("brackets", AGENTS)
    answers: list = []
    goal = threading.Thread(target=lambda: answers.append(planner.plan(request())))
    goal.start()
    goal.join(timeout=1.0)          # a request that did not wait would be solving by now
    gate.set()
    goal.join()
    building.join()
    assert order[0] == "prepared" and set(order[1:]) == {"solve"}, order
    assert isinstance(answers[0], SharedPlan), answers
    built = planner.interface._planners[KEY].hierarchy.stats.built
    assert len(built) == len(set(built)), "a model built twice"


def test_the_server_prepares_only_the_planner_asked_for():
    server = PlannerServer("htn,mamdp")
    server.prepare("htn", "brackets", AGENTS)          # the HTN planner has nothing to prepare
    assert not server.planners["mamdp"].interface._ready
    server.prepare("mamdp", "no_such_domain", AGENTS)   # an unknown domain: the first request says so
    assert not server.planners["mamdp"].interface._ready
