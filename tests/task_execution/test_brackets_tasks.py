"""The brackets domain's robot actions (9.6) run by the task executor on the simulator, through
situation assessment: the commands the domain declares, a location standing for its furniture's
``status`` (the simulator sets it, situation assessment reports it under the location's id), ``fix``'s
surface bound by its preconditions, and an agent carrying the glue and a bracket at once."""

from __future__ import annotations

import textwrap

import pytest

from schemas.enums import TaskState
from schemas.tasks import TaskRequest
from services.task_execution.commands import check_preconditions, free_command_vars
from sim.loader import load_domain

from ._loop import Loop

pytestmark = pytest.mark.slow

TASKS = [("take", {"object": "glue"}), ("take", {"object": "bracket1"}), ("move", {"location": "surface1"}),
         ("clean", {"surface": "surface1"}), ("glue", {"surface": "surface1"}), ("fix", {"bracket": "bracket1"})]


def scenario(tmp_path, start=(4.0, 2.2), yaw=1.5708, tasks=TASKS) -> str:
    steps = "\n".join(f"  - {{do: task, id: t{i}, name: {n}, parameters: {dict(p)}}}" for i, (n, p) in enumerate(tasks))
    text = textwrap.dedent(f"""\
        name: brackets_robot_tasks
        domain: brackets
        world: brackets
        seed: 1
        duration: 60
        agents:
          robot: {{id: robot, start: {{position: [{start[0]}, {start[1]}], yaw: {yaw}}}}}
          humans:
            - {{id: greg, start: {{position: [6.5, 3.0], yaw: 3.1416}}}}
        timeline:
        """) + steps + "\n"
    path = tmp_path / "brackets_robot_tasks.yaml"
    path.write_text(text)
    return str(path)


def test_fix_binds_its_surface_from_the_preconditions():
    d, _ = load_domain("brackets")
    fix = d.actions["fix"]
    b = {"$agent": "robot", "$bracket": "bracket1"}
    assert free_command_vars(fix, b) == ["$surface"]
    state = {("robot", "isAt"): "surface2", ("surface2", "status"): "glued", ("bracket1", "isAt"): "robot"}
    why, bound = check_preconditions(fix, b, state)
    assert why is None and bound["$surface"] == "surface2"
    why, _ = check_preconditions(fix, b, {**state, ("surface2", "status"): "cleaned"})
    assert why is not None and "status" in why


@pytest.mark.parametrize("start,yaw", [((4.0, 2.2), 1.5708), ((3.0, 3.0), 0.0)])
def test_the_robot_assembles_a_bracket_on_a_surface(tmp_path, start, yaw):
    loop = Loop(scenario(tmp_path, start, yaw))
    try:
        last = f"t{len(TASKS) - 1}"
        loop.run(until=lambda lp: any(s.task_id == last and s.state in (TaskState.SUCCEEDED, TaskState.FAILED)
                                      for s in lp.statuses) or any(s.state is TaskState.FAILED for s in lp.statuses))
        loop.run(seconds=0.5)  # the simulator heard the success; situation assessment reports it next
        ends = {s.task_id: s for s in loop.statuses if s.state in (TaskState.SUCCEEDED, TaskState.FAILED)}
        assert [ends[f"t{i}"].state for i in range(len(TASKS))] == [TaskState.SUCCEEDED] * len(TASKS), \
            {k: (v.state, v.reason) for k, v in ends.items()}
        facts = {(f.subject, f.predicate): f.value for f in loop.facts.facts}
        assert facts[("work_surface1", "status")] == "completed"      # the simulator: the furniture carries it
        assert facts[("surface1", "status")] == "completed"           # situation assessment: under the location too
        assert facts[("surface2", "status")] == "none"
        assert facts[("bracket1", "isOn")] == "work_surface1"         # fix released the bracket, not the glue
        assert facts[("glue", "isAt")] == "robot"
        fix = ends[last]
        assert ("surface1", "status", "completed") in {(t.subject, t.predicate, t.value) for t in fix.postconditions}
    finally:
        loop.close()
