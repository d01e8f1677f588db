"""``hri bench guide``: the laboratory protocol of table 13.1 and the cost of one guide decision.

**Table 13.1.** The five laboratory scenarios (``guide_adapting_slow``, ``guide_adapting_fast``,
``guide_no_adaptation``, ``guide_proactive_slow``, ``guide_proactive_fast``: one follower, the lab
path with a turn, no pedestrians) run through the real pipeline (:func:`hri.scenario_runner.run_scenario`:
a router, every service as its own process, lockstep) with a recording. From the recording's
``perception/entities`` (the tracker's poses and velocities) each test gives, after a warm-up of
20 s (our choice, not the thesis's) and up to the guide's arrival:

* ``mu_distance`` / ``var_distance``: mean and variance of the robot-follower distance (m, m²);
* ``mu_speed_difference`` / ``var_speed_difference``: the same for robot speed minus human speed.

"Δ" of table 13.1 is read as the variance (13.1: "lower values for the variance"). ``params.test``
names the scenario and ``baseline`` is the thesis's figure, so ``ratio`` compares with the thesis.
The issue's targets come as two more metrics per adapting test: ``var_distance_vs_no_adaptation``
(its var_distance over the no-adaptation test's; target at most 0.65, the baseline; the thesis has
0.62 and 0.28) and ``var_speed_difference_vs_no_adaptation`` (target below 1, the baseline).

**Decision time.** ``guide_decision_ms``: one decision of the guide (the group's g / f / o and best
follower, the observations and the two models: belief updates and policy look-ups), as
:meth:`reasoning.guide.task.GuideTask.tick` runs it on a decision tick, in process on the frames of
the adapting-slow scenario (the simulator and situation assessment run too, untimed). The median of
the thread's CPU time; baseline: the issue's target, 1 ms.
"""

from __future__ import annotations

import math
import statistics
import tempfile
import time
from pathlib import Path

from ._common import Result, median, percentile

WARM_UP = 20.0
"""Seconds of each run left out before measuring (ours: the robot starts at rest and at 1 m/s)."""
THESIS = {
    # test: (mu distance, mu speed difference, delta distance, delta speed difference), table 13.1
    "guide_adapting_slow": (2.82, -0.03, 0.64, 0.02),
    "guide_adapting_fast": (1.38, 0.00, 0.29, 0.01),
    "guide_no_adaptation": (3.08, -0.09, 1.04, 0.07),
    "guide_proactive_slow": (1.45, -0.06, 0.04, 0.10),
    "guide_proactive_fast": (2.66, -0.11, 0.63, 0.01),
}
ADAPTING = ("guide_adapting_slow", "guide_adapting_fast")
QUICK = ("guide_adapting_slow", "guide_no_adaptation")
CLOCK = time.thread_time
DECISION_TARGET_MS = 1.0


def add_arguments(p) -> None:
    p.add_argument("--tests", help="comma-separated subset of the table 13.1 scenarios")


def series(recording: Path, robot: str = "robot") -> tuple[list[tuple[float, float, float]], float | None]:
    """(t, distance, robot speed - human speed) per frame, and the guide's arrival time (None if never)."""
    from ..recording.reader import Recording

    rows: list[tuple[float, float, float]] = []
    arrived = None
    for m in Recording(recording).messages():
        if m.key.endswith("/guide/status"):
            if arrived is None and (m.json or {}).get("state") == "arrived":
                arrived = m.stamp
            continue
        if not m.key.endswith("/perception/entities"):
            continue
        ents = {e["id"]: e for e in (m.json or {}).get("entities", [])}
        r = ents.get(robot)
        humans = [e for e in ents.values() if e.get("kind") == "human" and e.get("attributes", {}).get("present", True)]
        if r is None or len(humans) != 1:
            continue
        h = humans[0]
        rp, hp = r["pose"]["position"], h["pose"]["position"]
        d = math.hypot(rp["x"] - hp["x"], rp["y"] - hp["y"])
        vr = math.hypot(r["velocity"]["x"], r["velocity"]["y"])
        vh = math.hypot(h["velocity"]["x"], h["velocity"]["y"])
        rows.append((m.stamp, d, vr - vh))
    return rows, arrived


def table_row(rows, arrived: float | None, warm_up: float = WARM_UP) -> dict:
    end = arrived if arrived is not None else (rows[-1][0] if rows else 0.0)
    window = [(d, s) for t, d, s in rows if warm_up - 1e-9 <= t <= end + 1e-9]
    if len(window) < 2:
        raise RuntimeError(f"fewer than two frames between {warm_up} s and {end:.1f} s")
    ds, ss = [w[0] for w in window], [w[1] for w in window]
    return {"mu_distance": statistics.fmean(ds), "var_distance": statistics.pvariance(ds),
            "mu_speed_difference": statistics.fmean(ss), "var_speed_difference": statistics.pvariance(ss),
            "frames": len(window), "window_s": [warm_up, round(end, 2)], "arrived": arrived}


def run_tests(names: list[str], out_dir: Path) -> dict[str, dict]:
    """Run the scenarios through the real pipeline, one shared router, and measure each."""
    import os

    from ..router import free_port, wait_for_port
    from ..scenario_runner import run_scenario
    from ..settings import load
    from ._common import Processes

    port = free_port()
    endpoint = f"tcp/127.0.0.1:{port}"
    s = load(connect=[endpoint], listen=[endpoint])
    rows: dict[str, dict] = {}
    with open(out_dir / "router.log", "wb") as log, Processes(stderr=log) as procs:
        procs.spawn(["router"], {**os.environ, **s.child_env()})
        if not wait_for_port(endpoint, timeout=15):
            raise RuntimeError("the router did not start")
        for name in names:
            rec = out_dir / f"{name}.mcap"
            report = run_scenario(name, router=endpoint, record=rec, log_dir=out_dir / name, timeout=900)
            if not report.finished or report.error:
                raise RuntimeError(f"{name} did not run to the end: {report.error or 'unfinished'}")
            data, arrived = series(rec)
            row = table_row(data, arrived)
            row["expectations"] = report.summary()
            rows[name] = row
    return rows


def decision_times(name: str = "guide_adapting_slow", limit: int | None = None) -> dict:
    """CPU time of each decision tick of a guide task, in process (see the module docstring)."""
    from reasoning.guide.goal import parse_goal
    from reasoning.guide.models import load_planners
    from reasoning.guide.people import view
    from reasoning.guide.semantic_map import SemanticGraph
    from reasoning.guide.task import GuideTask, MoveTo
    from schemas.base import Pose, Quat, Vec3
    from schemas.enums import RobotCommandKind
    from schemas.robot import RobotCommand
    from schemas.world import AreaType
    from services.situation_assessment.adapter import agent_models
    from services.situation_assessment.assessment import SituationAssessment
    from sim.core import Simulator
    from sim.loader import load_scenario

    ls = load_scenario(name)
    goal_step = next(s for s in ls.scenario.timeline if s.do == "goal")
    graph = SemanticGraph(ls.world.semantic_map)
    goal = parse_goal(goal_step.parameters, graph)
    planners = load_planners()
    robot_area = next((a.id for a in ls.world.areas if a.type is AreaType.ROBOT), None)
    times: list[float] = []
    task = None
    n = 0
    with Simulator(ls) as sim:
        sa = SituationAssessment(ls.world, ls.domain, agent_models(ls.scenario), robot_id=ls.scenario.agents.robot.id)
        try:
            while not sim.finished:
                out = sim.step()
                facts = sa.assess(out.frame, out.time)
                robot, people = view(out.frame, facts.facts, ls.scenario.agents.robot.id, robot_area)
                if task is None:
                    if out.time + 1e-9 < (goal_step.at or 0.0):
                        continue
                    task = GuideTask(goal_id="bench", destination=goal.destination, graph=graph,
                                     window=graph.map.window, areas=ls.world.areas, planners=planners,
                                     adapt_speed=goal.adapt_speed, group=goal.group)
                    o = task.start(out.time, robot, people)
                else:
                    due = task.last_decision is None or out.time - task.last_decision >= task.params.decision_period - 1e-9
                    t0 = CLOCK()
                    o = task.tick(out.time, robot, people)
                    dt = CLOCK() - t0
                    if due and task.decision is not None:
                        times.append(dt * 1e3)
                for c in o.commands:
                    n += 1
                    if isinstance(c, MoveTo):
                        q = Quat(z=math.sin(c.yaw / 2), w=math.cos(c.yaw / 2))
                        sim.command(RobotCommand(command_id=f"b{n}", kind=RobotCommandKind.MOVE_TO,
                                                 pose=Pose(position=Vec3(x=c.point[0], y=c.point[1]), orientation=q)))
                    else:
                        sim.command(RobotCommand(command_id=f"b{n}", kind=RobotCommandKind.SET_SPEED, speed_mps=c.mps))
                if o.finished is not None or (limit is not None and len(times) >= limit):
                    break
        finally:
            sa.close()
    return {"median": median(times), "p99": percentile(times, 0.99), "min": min(times), "n": len(times)}


def run(args) -> list[Result]:
    names = list(QUICK if getattr(args, "quick", False) else THESIS)
    if getattr(args, "tests", None):
        names = [x.strip() for x in args.tests.split(",") if x.strip()]
        unknown = [x for x in names if x not in THESIS]
        if unknown:
            raise SystemExit(f"hri bench guide: unknown test(s) {', '.join(unknown)}; known: {', '.join(THESIS)}")
    results: list[Result] = []
    with tempfile.TemporaryDirectory(prefix="hri-bench-guide-") as tmp:
        rows = run_tests(names, Path(tmp))
    for name in names:
        row = rows[name]
        thesis = THESIS[name]
        common = {"test": name, "warm_up_s": WARM_UP, "window_s": row["window_s"], "frames": row["frames"],
                  "arrived_s": row["arrived"], "expectations": row["expectations"],
                  "baseline_is": "table 13.1 of the thesis"}
        for metric, unit, ref in (("mu_distance", "m", thesis[0]), ("var_distance", "m^2", thesis[2]),
                                  ("mu_speed_difference", "m/s", thesis[1]),
                                  ("var_speed_difference", "m^2/s^2", thesis[3])):
            results.append(Result(metric, row[metric], unit, baseline=ref, params=dict(common)))
    if "guide_no_adaptation" in rows:
        ref = rows["guide_no_adaptation"]
        for name in ADAPTING:
            if name not in rows:
                continue
            row = rows[name]
            thesis_ratio = THESIS[name][2] / THESIS["guide_no_adaptation"][2]
            results.append(Result("var_distance_vs_no_adaptation", row["var_distance"] / ref["var_distance"], "ratio",
                                  baseline=0.65, params={"test": name, "target": "at most 0.65 (the baseline)",
                                                         "thesis": round(thesis_ratio, 3)}))
            results.append(Result("var_speed_difference_vs_no_adaptation",
                                  row["var_speed_difference"] / ref["var_speed_difference"], "ratio", baseline=1.0,
                                  params={"test": name, "target": "below 1 (the baseline)",
                                          "thesis": round(THESIS[name][3] / THESIS["guide_no_adaptation"][3], 3)}))
    dec = decision_times(limit=20 if getattr(args, "quick", False) else None)
    results.append(Result("guide_decision_ms", dec["median"], "ms", baseline=DECISION_TARGET_MS,
                          params={**{k: (round(v, 4) if isinstance(v, float) else v) for k, v in dec.items()},
                                  "baseline_is": "the issue's target (1 ms)", "clock": "thread CPU time",
                                  "scenario": "guide_adapting_slow"}))
    return results
