"""The plan-following human on the brackets domain of 9.6 (``sim/plan_follower.py``): he does his
nodes move, clean, glue and fix with the matching motions; the simulator sets the work surface's
``status`` through the location standing for its furniture, and fix leaves the bracket on it."""

from __future__ import annotations

import math

from schemas.enums import Modality, PlanState, TaskState
from schemas.plans import PlanNode, PlanStream, SharedPlan
from sim.core import Simulator
from sim.loader import load_scenario

SCENE = """
name: follower_brackets
domain: brackets
world: brackets
duration: 80
placements:
  glue: {{held_by: {human}}}
  {bracket}: {{held_by: {human}}}
agents:
  robot: {{id: robot, start: {{position: [3.3, 3.0], yaw: 0.0}}}}
  humans:
    - {{id: {human}, start: {{position: [4.7, 3.0], yaw: 3.1416}}}}
timeline:
  - {{agent: {human}, do: follow_plan, delay: 0.5, timeout: 30}}
"""


def plan(human: str, surface: str, bracket: str, succeeded: int = 0, tasks=None) -> SharedPlan:
    """His stream; the first ``succeeded`` nodes succeeded (as the plan manager shows them once inferred)."""
    tasks = tasks or [("move", {"location": surface}), ("clean", {"surface": surface}), ("glue", {"surface": surface}),
                      ("fix", {"bracket": bracket})]
    nodes = [PlanNode(node_id=f"n{i}", task=t, agents=[human], parameters={"agent": human, **p},
                      state=TaskState.SUCCEEDED if i < succeeded else TaskState.RUNNING)
             for i, (t, p) in enumerate(tasks)]
    return SharedPlan(plan_id="p", state=PlanState.EXECUTING, modality=Modality.HUMAN_LEADER,
                      streams=[PlanStream(agent=human, nodes=nodes), PlanStream(agent="robot", nodes=[])])


def run(tmp_path, human="greg", surface="surface1", bracket="bracket1", tasks=None, lag=1.0):
    """Steps the simulator; each node he did shows succeeded ``lag`` seconds later (the inference)."""
    p = tmp_path / "scene.yaml"
    p.write_text(SCENE.format(human=human, bracket=bracket))
    told = []
    n = len(tasks) if tasks else 4
    with Simulator(load_scenario(str(p))) as sim:
        sim.hear("plans/current", plan(human, surface, bracket, tasks=tasks), 0.0)
        st = sim.state
        loc = st.locations[surface]
        inside = None
        shown, due = 0, None
        for _ in range(int(90 / sim.dt)):
            out = sim.step()
            told += out.actions
            if len(told) > shown and due is None:
                due = sim.time + lag
            if due is not None and sim.time >= due:
                shown, due = shown + 1, None
                sim.hear("plans/current", plan(human, surface, bracket, succeeded=shown, tasks=tasks), sim.time)
            if len(told) == 1 and inside is None:  # his move ended: he is at the surface (its isAt)
                inside = math.dist(st.agents[human].xy, loc.position[:2]) <= loc.radius
            if len(told) == n:
                break
        furniture = loc.furniture
        return told, dict(
            inside=inside,
            status=st.attributes[furniture].get("status"),
            bracket=(st.objects[bracket].relation, st.objects[bracket].parent),
            glue=st.holds(human, "glue"), furniture=furniture)


def test_greg_moves_cleans_glues_and_fixes(tmp_path):
    told, end = run(tmp_path)
    assert [(a.action, a.agent) for a in told] == [("move", "greg"), ("clean", "greg"), ("glue", "greg"), ("fix", "greg")]
    assert end["inside"], "a move ends inside the location: its isAt holds"
    assert end["status"] == "completed"                      # on work_surface1, through the location surface1
    assert end["bracket"] == ("on", "work_surface1")         # fix placed the bracket on the surface
    assert end["glue"], "he keeps the glue (he carries both)"
    fix = told[-1]
    assert ("surface1", "status", "completed") in {(t.subject, t.predicate, t.value) for t in fix.postconditions}
    assert ("bracket1", "isAt", "surface1") in {(t.subject, t.predicate, t.value) for t in fix.postconditions}


def test_another_human_surface_and_bracket(tmp_path):
    told, end = run(tmp_path, human="max", surface="surface3", bracket="bracket2")
    assert [a.action for a in told] == ["move", "clean", "glue", "fix"]
    assert end["inside"] and end["status"] == "completed" and end["bracket"] == ("on", "work_surface3")


def test_the_same_action_later_in_his_stream_is_done_again(tmp_path):
    """move to surface1, back to the table, to surface1 again (after a handover in the MAMDP's plans):
    the second move is a new node; a node not yet shown succeeded is not done twice."""
    tasks = [("move", {"location": "surface1"}), ("move", {"location": "table"}), ("move", {"location": "surface1"})]
    told, end = run(tmp_path, tasks=tasks, lag=1.5)
    assert [(a.action, a.parameters.get("location")) for a in told] == \
        [("move", "surface1"), ("move", "table"), ("move", "surface1")]
    assert end["inside"]
