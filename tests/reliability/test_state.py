"""State across a restart and across runs (issue 18.2, 18.3): each barrier service that keeps state
continues exactly where it stopped when restarted within a run, and a new run keeps the old
files aside instead of deleting them."""

from __future__ import annotations

import sqlite3
import sys
from pathlib import Path

import pytest

from hri.bus import FakeBus, FakeNetwork
from hri.persist import StateStore, rotate, state_path
from hri.service import TickGate
from hri.settings import load
from schemas import Clock
from schemas.actions import DetectedAction, Triple
from schemas.enums import TaskState
from schemas.intentions import DivergentBeliefWarning, IntentionEstimate
from schemas.tasks import TaskStatus

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "intentions"))

from _bus_run import BusGregRun, belief_msg, drive_to_glass  # noqa: E402


def test_rotate_keeps_the_file_and_its_companions_under_the_first_free_number(tmp_path):
    p = tmp_path / "x.sqlite"
    assert rotate(p) is None
    for n in (1, 2):
        s = StateStore(p)
        s.save({"a": n}, tick=n, run_id=f"r{n}")
        s.close()
        assert rotate(p) == tmp_path / f"x.{n}.sqlite"
    assert not p.exists()
    s = StateStore(tmp_path / "x.2.sqlite")
    assert s.load() == {"a": 2} and s.tick == 2 and s.run_id == "r2"


def test_a_state_store_rotates_on_a_new_run(tmp_path):
    s = StateStore(state_path(tmp_path, "goal_management", "sally anne"))
    assert s.path.name == "goal_management-sally_anne.sqlite" and s.empty()
    s.save({"rules": {"counter": 3}}, tick=7, run_id="a")
    kept = s.rotate()
    assert kept.name == "goal_management-sally_anne.1.sqlite" and s.empty() and s.run_id is None
    s.close()

def test_a_broken_state_file_is_kept_aside_and_named_and_the_service_starts_afresh(tmp_path, caplog):
    junk = tmp_path / "junk.sqlite"
    junk.write_bytes(b"not a database" * 200)
    with caplog.at_level("ERROR", logger="hri.persist"):
        s = StateStore(junk)
    kept = tmp_path / "junk.broken.1.sqlite"
    assert kept.read_bytes() == b"not a database" * 200  # nothing stored is lost
    assert s.broken == [(kept, s.broken[0][1])] and "not a usable SQLite file" in s.broken[0][1]
    assert any(str(junk) in r.getMessage() and str(kept) in r.getMessage() for r in caplog.records)
    assert s.empty()
    s.save({"a": 1}, tick=1, run_id="r")  # and it works
    assert s.load() == {"a": 1}
    s.conn.execute("UPDATE state SET value='{not json' WHERE name='a'")  # a damaged document
    assert s.load() == {} and s.empty()
    assert s.broken[-1][0] == tmp_path / "junk.broken.2.sqlite" and "document 'a' is not JSON" in s.broken[-1][1]
    s.close()
    old = StateStore(tmp_path / "junk.broken.2.sqlite")
    assert old.conn.execute("SELECT value FROM state WHERE name='a'").fetchone()[0] == "{not json"


# -- intention recognition ------------------------------------------------------------------------
def _ir_run(tmp_path, restart_at: int | None):
    """Greg's run through the real adapter; with ``restart_at`` the process is replaced by a new one
    at that tick, which gets the tick's inputs again (the resync) and continues from its file."""
    from services.intention_recognition.adapter import IntentionRecognitionService

    net = FakeNetwork()
    settings = load(scenario="greg_drink_water", data_dir=tmp_path)
    cur = {}

    def start():
        ir = IntentionRecognitionService(settings)
        bus = FakeBus("intention_recognition", network=net)
        ir.setup(bus)
        cur.update(ir=ir, bus=bus)

    start()
    count = [0]
    holder = {}

    def tick(c):
        c = c.model_copy(update={"run_id": "run-1"})
        if count[0] == restart_at:
            net.buses.remove(cur["bus"])  # killed: it never saw this tick
            start()
            r = holder["r"]
            r.bus.publish("perception/entities", r.frame(), stamp=r.t)  # the resync re-sends the tick's inputs
            for agent, state in r.beliefs.items():
                r.bus.publish("beliefs/{agent}", belief_msg(agent, state), stamp=r.t, agent=agent)
        cur["ir"].on_tick(c)
        count[0] += 1

    r = BusGregRun(FakeBus("test", network=net), tick)
    holder["r"] = r
    drive_to_glass(r)
    cur["ir"].terminate()
    outs = [(k, m.body()) for k, m in net.log if m is not None and m.header and m.header.source == "intention_recognition"
            and "diagnostics" not in k]
    return outs, count[0]


def test_a_restarted_intention_recognition_continues_exactly(tmp_path):
    clean, n = _ir_run(tmp_path / "a", None)
    detected = [b for k, b in clean if k.endswith("actions/detected")]
    assert [d["action_id"] for d in detected] == ["greg-1-move", "greg-2-take"]
    for at in (n // 3, n // 2):
        again, _ = _ir_run(tmp_path / f"b{at}", at)
        assert again == clean, f"restart at tick {at} changed the outputs"


def test_without_its_state_a_restarted_recognizer_would_reuse_ids(tmp_path):
    """The check above can fail: the same restart without the stored state gives other outputs."""
    from services.intention_recognition import adapter

    clean, n = _ir_run(tmp_path / "a", None)
    saved = adapter.IntentionRecognitionService.on_run
    adapter.IntentionRecognitionService.on_run = lambda self, clock: setattr(self, "run_id", clock.run_id)
    try:
        again, _ = _ir_run(tmp_path / "b", n // 2)
    finally:
        adapter.IntentionRecognitionService.on_run = saved
    assert again != clean
    ids = [b["action_id"] for k, b in again if k.endswith("actions/detected")]
    assert ids.count("greg-1-move") == 2 or ids != ["greg-1-move", "greg-2-take"]


# -- goal management ------------------------------------------------------------------------------
def _estimate(t: float, intention: str | None) -> IntentionEstimate:
    return IntentionEstimate(human="greg", belief_source="greg", intentions={"drink_water": 0.9},
                             most_likely_intention=intention, intention_selected=intention is not None)


def _gm_run(tmp_path, restart_at: int | None, ticks: int = 12):
    from services.goal_management.adapter import GoalManagementService

    net = FakeNetwork()
    settings = load(scenario="greg_drink_water", data_dir=tmp_path)
    ir = FakeBus("intention_recognition", network=net)
    cur = {}

    def start():
        gm = GoalManagementService(settings)
        bus = FakeBus("goal_management", network=net)
        gm.setup(bus)
        cur.update(gm=gm, bus=bus)

    start()
    warning = DivergentBeliefWarning(human="greg", intention="drink_water", action="take(greg,bottle)",
                                     text="the bottle is empty", found_by="target")
    for k in range(ticks):
        t = k * 0.05
        clock = Clock(tick=k, time=t, dt=0.05, participants=["intention_recognition", "goal_management"],
                      run_id="run-1")
        if k == restart_at:
            net.buses.remove(cur["bus"])
            start()
        cur["gm"].on_run(clock) if cur["gm"].run_id is None else None
        ir.publish("intentions/{human}", _estimate(t, "drink_water"), stamp=t, human="greg")
        if k in (2, 3, 9):
            ir.publish("intentions/{human}/warnings", warning, stamp=t, human="greg")
        if k == restart_at:  # the resync re-sends the estimate the killed process had already counted
            ir.publish("intentions/{human}", _estimate(t, "drink_water"), stamp=t, human="greg")
        cur["gm"].on_tick(clock)
    cur["gm"].terminate()
    return [(k, m.body()) for k, m in net.log if m is not None and m.header and m.header.source == "goal_management"]


def test_a_restarted_goal_management_says_once_and_asks_for_help_once(tmp_path):
    clean = _gm_run(tmp_path / "a", None)
    speech = [b for k, b in clean if k.endswith("/speech")]
    goals = [b for k, b in clean if k.endswith("goals/requests")]
    assert len(speech) == 1 and len(goals) == 1
    for at in (4, 9):
        assert _gm_run(tmp_path / f"b{at}", at) == clean, f"restart at tick {at}"


# -- belief management ----------------------------------------------------------------------------
def test_queued_inputs_survive_a_kill_and_are_applied_once(tmp_path):
    """An action detected after the tick's ack and before the next clock is in the Database when the
    process dies; the new process applies it, and a re-published copy is not applied twice."""
    from services.belief_management.adapter import BeliefManagementService

    settings = load(scenario="cookie", data_dir=tmp_path)  # detected actions, not ground truth
    net = FakeNetwork()
    src = FakeBus("intention_recognition", network=net)

    def start():
        bm = BeliefManagementService(settings)
        bus = FakeBus("belief_management", network=net)
        bm.setup(bus)
        return bm, bus

    bm, bus = start()
    c0 = Clock(tick=0, time=0.0, dt=0.05, run_id="r")
    bm.on_tick(c0)
    eat = DetectedAction(action_id="max-1-eat_cookie", agent="max", action="eat_cookie", target="cookie_box",
                         postconditions=[Triple(subject="max", predicate="hasEaten", value=True)])
    done = TaskStatus(task_id="t1", name="place", state=TaskState.SUCCEEDED, postconditions=[
        Triple(subject="cookie_box", predicate="isOn", value="dining_table")])
    src.publish("actions/detected", eat, stamp=0.0)
    FakeBus("task_execution", network=net).publish("tasks/status/{task}", done, stamp=0.0, task="t1")
    net.buses.remove(bus)  # killed before tick 1
    con = sqlite3.connect(tmp_path / "beliefs-cookie.sqlite")
    assert sorted(con.execute("SELECT kind, ident, applied FROM inputs")) == [
        ("action", "max-1-eat_cookie", None), ("task", "t1:succeeded", None)]
    con.close()
    bm2, bus2 = start()
    src.publish("actions/detected", eat, stamp=0.0)  # the resync's copy: already queued
    c1 = Clock(tick=1, time=0.05, dt=0.05, run_id="r")
    bm2.on_tick(c1)
    model = {(f.subject, f.predicate): f.value for f in bm2.db.current("max")}
    assert model[("max", "hasEaten")] is True
    assert len(bm2.db.history("max", "max", "hasEaten")) == 1
    assert bm2.db.queued_inputs() == [] and bm2.db.tick() == 1
    src.publish("actions/detected", eat, stamp=0.05)  # again later: known, never applied twice
    bm2.on_tick(Clock(tick=2, time=0.1, dt=0.05, run_id="r"))
    assert len(bm2.db.history("max", "max", "hasEaten")) == 1 and bm2.pending == []
    bm2.terminate()


# -- situation assessment -------------------------------------------------------------------------
def _sa_run(tmp_path, restart_at: int | None, *, after: bool = False, scenario: str = "greg_changes_intention",
            ticks: int = 230):
    """The simulator's frames of ``scenario`` through the real adapter, a clock per tick. With
    ``restart_at`` the process is replaced by a new one at that tick: one that never saw the tick
    (``after=False``), or one that had handled it and stored its state but died before its ack
    (``after=True``); either way the resync gives the new process the tick's frame and events again.
    Returns the facts published, one per tick (a re-published copy must equal the first)."""
    from services.situation_assessment.adapter import SituationAssessmentService
    from sim.core import Simulator
    from sim.loader import load_scenario

    net = FakeNetwork()
    settings = load(scenario=scenario, data_dir=tmp_path)
    sim = FakeBus("sim", network=net)
    cur = {}

    def start():
        sa = SituationAssessmentService(settings)
        bus = FakeBus("situation_assessment", network=net)
        sa.setup(bus)
        cur.update(sa=sa, bus=bus)

    def send(out):
        for e in out.events:
            sim.publish("perception/events", e, stamp=out.time)
        sim.publish("perception/entities", out.frame, stamp=out.time)

    start()
    with Simulator(load_scenario(scenario)) as world:
        while not world.finished and world.tick < ticks:
            out = world.step()
            clock = Clock(tick=out.tick, time=out.time, dt=0.05, run_id="run-1")
            send(out)
            if out.tick == restart_at:
                if after:
                    cur["sa"].on_tick(clock)  # handled and stored, then killed before its ack
                net.buses.remove(cur["bus"])
                cur["sa"].terminate()
                start()
                send(out)  # the resync
            cur["sa"].on_tick(clock)
    cur["sa"].terminate()
    facts: dict[int, dict] = {}
    for key, m in net.log:
        if m is None or not key.endswith("/world/facts"):
            continue
        body = m.body()
        assert facts.setdefault(body["tick"], body) == body, f"a copy of tick {body['tick']} differs"
    return facts


@pytest.mark.slow
def test_a_restarted_situation_assessment_continues_exactly(tmp_path):
    """The facts after a restart are those of the uninterrupted run: every ``since``, the motion
    filter (``isMoving`` with its hysteresis, ``isMovingToward``), the robot-relative trends and the
    places where objects last lay (hidden places) continue from the stored state."""
    clean = _sa_run(tmp_path / "a", None)
    assert len(clean) == 230
    moving = [t for t, b in clean.items() if any(f["subject"] == "greg" and f["predicate"] == "isMoving"
                                                   and f["value"] is True for f in b["facts"])]
    assert moving and min(moving) < 160 < max(moving)  # greg walks across the restarts
    for at, after in ((160, False), (161, True), (40, False)):
        again = _sa_run(tmp_path / f"b{at}", at, after=after)
        diff = [t for t in clean if clean[t] != again.get(t)]
        assert not diff, f"restart at tick {at} ({'after' if after else 'before'} it): ticks {diff[:5]}... differ"


@pytest.mark.slow
def test_without_its_state_a_restarted_situation_assessment_changes_its_facts(tmp_path):
    """The check above can fail: the same restart without the stored state gives other facts
    (every onset moves to the restart, and Greg, walking, is not moving for a few frames)."""
    from services.situation_assessment import adapter

    clean = _sa_run(tmp_path / "a", None, ticks=200)
    saved = adapter.SituationAssessmentService.on_run
    adapter.SituationAssessmentService.on_run = lambda self, clock: setattr(self, "run_id", clock.run_id)
    try:
        again = _sa_run(tmp_path / "b", 160, ticks=200)
    finally:
        adapter.SituationAssessmentService.on_run = saved
    assert [t for t in clean if clean[t] != again[t]] == list(range(160, 200))


def test_belief_management_starts_afresh_on_a_broken_database_and_says_so(tmp_path):
    """Before, a Database file that is not SQLite made belief management refuse to start (and the
    launcher restart it into the same refusal); now the file is kept aside and an ERROR on
    ``diagnostics/belief_management`` names it."""
    from services.belief_management.adapter import BeliefManagementService

    settings = load(scenario="cookie", data_dir=tmp_path)
    (tmp_path / "beliefs-cookie.sqlite").write_bytes(b"\x00garbage" * 500)
    net = FakeNetwork()
    bm = BeliefManagementService(settings)
    bm.setup(FakeBus("belief_management", network=net))
    bm.on_tick(Clock(tick=0, time=0.0, dt=0.05, run_id="r"))
    kept = tmp_path / "beliefs-cookie.broken.1.sqlite"
    assert kept.read_bytes() == b"\x00garbage" * 500 and bm.db.tick() == 0
    errors = [m.body()["reason"] for key, m in net.log
              if m is not None and key.endswith("/diagnostics/belief_management") and m.body()["severity"] == "error"]
    assert len(errors) == 1 and str(tmp_path / "beliefs-cookie.sqlite") in errors[0] and str(kept) in errors[0]
    bm.terminate()
