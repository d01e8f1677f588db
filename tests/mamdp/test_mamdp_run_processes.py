"""The plan manager running a MAMDP plan as a process over a real Zenoh router (9.7, 9.7.1).

Run with two layouts and response delays. A router and ``hri service plan_management`` (serving ``planner/mamdp`` in-process, real time) run as
separate processes. This process plays the rest of the brackets workshop: the clock, situation
assessment and belief management (the facts of the world), the task executor (a robot task succeeds
0.3 s after its request, its effects applied), intention recognition (Greg's monitored node is
detected 0.3 s after it is monitored, and his intention estimate on ``intentions/greg``). The claim:
the robot and Greg assemble the three brackets with the policy re-queried on the bus (more than
one revision, each re-issue's reason "policy: ..."), and a short drink of water shows on Greg's node
as ``momentarily_interrupted`` on ``plans/current`` without a replan.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

import pytest

from hri.router import free_port, wait_for_port, wait_until
from hri.settings import load

from _brackets import effects

pytestmark = [pytest.mark.slow, pytest.mark.integration]

SCENARIO = """name: brackets_process_test
domain: brackets
world: brackets
duration: 3600
agents:
  robot: {id: robot, start: {position: [4.0, 2.0], yaw: 1.5708}}
  humans:
    - {id: greg, start: {position: [4.0, 4.0], yaw: -1.5708}}
"""


@pytest.mark.parametrize("changes,delay", [
    ({}, 0.3),
    ({("greg", "isAt"): "surface2", ("glue", "isAt"): "greg", ("robot", "isAt"): "surface3"}, 0.8),  # other layout, slower
])
def test_the_policy_is_requeried_over_the_bus(changes, delay):
    from hri.bus import ZenohBus
    from schemas.actions import DetectedAction, Triple
    from schemas.enums import GoalState, PlanState, TaskState
    from schemas.facts import BeliefModel, Fact, FactFrame
    from schemas.goals import GoalRequest
    from schemas.intentions import IntentionEstimate
    from schemas.perception import Clock
    from schemas.tasks import TaskStatus

    port = free_port()
    endpoint = f"tcp/127.0.0.1:{port}"
    tmp = Path(tempfile.mkdtemp(prefix="hri-mamdp-run-"))
    (tmp / "brackets_process_test.yaml").write_text(SCENARIO)
    settings = load(connect=[endpoint], listen=[endpoint], namespace=f"mamdp_run_{port}",
                    scenario=str(tmp / "brackets_process_test.yaml"), time_mode="realtime", data_dir=tmp,
                    planners="htn,mamdp")
    env = {**os.environ, **settings.child_env()}
    procs = []

    def spawn(argv):
        p = subprocess.Popen([sys.executable, "-m", "hri.cli", *argv], env=env, stdout=subprocess.DEVNULL,
                             stderr=subprocess.DEVNULL, stdin=subprocess.DEVNULL, start_new_session=True)
        procs.append(p)

    state = {("robot", "isAt"): "table", ("greg", "isAt"): "table", ("glue", "isAt"): "table"}
    for i in (1, 2, 3):
        state[(f"bracket{i}", "isAt")] = "table"
        state[(f"surface{i}", "status")] = "none"
    state.update(changes)
    lock = threading.Lock()
    plans, goals, tasks = [], [], []
    stop = threading.Event()
    try:
        spawn(["router"])
        assert wait_for_port(endpoint, timeout=15), "router did not start"
        spawn(["service", "plan_management"])
        bus = ZenohBus("test", settings)
        try:
            assert wait_until(lambda: "plan_management" in bus.alive_services(timeout=0.5), 120, 0.2)
            bus.subscribe("plans/current", lambda m, w: (lock.acquire(), plans.append((time.monotonic(), m)),
                                                         lock.release()))
            bus.subscribe("goals/status", lambda m, w: goals.append(m))
            bus.subscribe("tasks/requests", lambda m, w: tasks.append((time.monotonic(), m)))
            t = [0.0]

            def facts(model):
                with lock:
                    return [Fact(subject=s, predicate=p, value=v, model=model) for (s, p), v in sorted(state.items())]

            def world():
                k = 0
                while not stop.is_set():
                    t[0] = round(k * 0.05, 6)
                    bus.publish("clock", Clock(tick=k, time=t[0], dt=0.05, mode="realtime"), stamp=t[0])
                    if k % 4 == 0:
                        bus.publish("world/facts", FactFrame(tick=k, facts=facts("world")), stamp=t[0])
                        for agent in ("robot", "greg"):
                            bus.publish("beliefs/{agent}", BeliefModel(agent=agent, facts=facts(agent)), stamp=t[0],
                                        agent=agent)
                    k += 1
                    time.sleep(0.05)

            clock = threading.Thread(target=world, daemon=True)
            clock.start()
            time.sleep(1.0)
            bus.publish("goals/requests", GoalRequest(goal_id="b1", name="assemble_brackets", requester="tablet"),
                        stamp=t[0])
            done_tasks, done_nodes, n = set(), set(), 0
            drink_sent = drink_off = None
            deadline = time.monotonic() + 240
            while time.monotonic() < deadline and not any(g.state in (GoalState.ACHIEVED, GoalState.FAILED,
                                                                       GoalState.REJECTED) for g in goals):
                now = time.monotonic()
                for at, req in list(tasks):      # the task executor
                    if req.cancel or req.task_id in done_tasks or now - at < delay:
                        continue
                    done_tasks.add(req.task_id)
                    with lock:
                        ps = effects(state, req.name, req.parameters)
                        for s, p, v in ps:
                            state[(s, p)] = v
                    bus.publish("tasks/status/{task}", TaskStatus(
                        task_id=req.task_id, name=req.name, state=TaskState.SUCCEEDED,
                        postconditions=[Triple(subject=s, predicate=p, value=v) for s, p, v in ps]),
                        stamp=t[0], task=req.task_id)
                with lock:
                    last = plans[-1][1] if plans else None
                if last is not None and last.state is PlanState.EXECUTING:   # intention recognition
                    for st in last.streams:
                        for node in st.nodes:
                            if node.agents != ["greg"] or node.state is not TaskState.RUNNING \
                                    or (last.plan_id, node.node_id) in done_nodes:
                                continue
                            if drink_sent is None:           # a short drink while his first node is monitored
                                drink_sent = now
                                bus.publish("intentions/{human}", IntentionEstimate(
                                    human="greg", belief_source="greg", intentions={"drink_water": 0.9},
                                    most_likely_intention="drink_water", intention_selected=True),
                                    stamp=t[0], human="greg")
                                continue
                            if drink_off is None:
                                if now - drink_sent < 1.5:
                                    continue
                                drink_off = now
                                bus.publish("intentions/{human}", IntentionEstimate(
                                    human="greg", belief_source="greg"), stamp=t[0], human="greg")
                            if node.started is None or t[0] - node.started < delay:
                                continue
                            done_nodes.add((last.plan_id, node.node_id))
                            with lock:
                                ps = effects(state, node.task, node.parameters)
                                for s, p, v in ps:
                                    state[(s, p)] = v
                            n += 1
                            bus.publish("actions/detected", DetectedAction(
                                action_id=f"greg-{n}", agent="greg", action=node.task,
                                parameters=dict(node.parameters),
                                postconditions=[Triple(subject=s, predicate=p, value=v) for s, p, v in ps]),
                                stamp=t[0])
                time.sleep(0.05)
            stop.set()
            clock.join(2)
        finally:
            bus.close()
    finally:
        stop.set()
        for p in reversed(procs):
            if p.poll() is None:
                os.killpg(p.pid, signal.SIGINT)
                try:
                    p.wait(timeout=15)
                except subprocess.TimeoutExpired:
                    os.killpg(p.pid, signal.SIGKILL)
                    p.wait(timeout=5)
    states = [g.state for g in goals]
    assert GoalState.ACHIEVED in states, (states, [g.reason for g in goals], plans[-1][1].reason if plans else None)
    assert all(state[(f"surface{i}", "status")] == "completed" for i in (1, 2, 3))
    msgs = [m for _, m in plans]
    executing = [m for m in msgs if m.state is PlanState.EXECUTING]
    assert len({m.revision for m in executing}) > 1
    assert all(m.reason.startswith("policy:") for m in executing if m.revision > 0), \
        [r for r in sorted({(m.revision, m.reason) for m in executing}) if r[0] > 0 and not r[1].startswith("policy:")]
    assert not any(m.state is PlanState.REPLANNING for m in msgs)
    engaged = {n.engagement.value for m in msgs for s in m.streams for n in s.nodes if n.engagement is not None}
    assert "momentarily_interrupted" in engaged and "working_on_it" in engaged
