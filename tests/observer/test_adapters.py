"""The adapters on a FakeBus: a full tick through both services, odd input, and the bench suite."""

from __future__ import annotations

import math

import pytest

from helpers import agent, ent
from hri.bus import FakeBus, FakeNetwork
from hri.service import TickGate
from hri.settings import load
from schemas.actions import DetectedAction
from schemas.enums import EntityKind
from schemas.perception import Clock, EntityFrame
from services.belief_management.adapter import BeliefManagementService
from services.situation_assessment.adapter import SituationAssessmentService


def _stack(tmp_path):
    net = FakeNetwork()
    settings = load(data_dir=tmp_path, scenario="sally_anne")
    sa, bm = SituationAssessmentService(settings), BeliefManagementService(settings)
    sa_bus, bm_bus = FakeBus("situation_assessment", network=net), FakeBus("belief_management", network=net)
    sa.setup(sa_bus)
    bm.setup(bm_bus)
    TickGate(sa_bus, "situation_assessment", sa.on_tick)
    TickGate(bm_bus, "belief_management", bm.on_tick)
    return net, sa, bm, FakeBus("sim", network=net)


def _sally_frame(tick, sally_xy=(2.2, 2.0)):
    from sim.loader import load_scenario

    w = load_scenario("sally_anne").world
    ents = agent("sally", sally_xy, 0.8) + agent("anne", (4.4, 3.8), math.pi) + \
        agent("robot", (3.0, 0.4), math.pi / 2, kind=EntityKind.ROBOT)
    table = next(f for f in w.furniture if f.id == "small_table")
    ents.append(ent("small_table", EntityKind.FURNITURE, (3.0, 3.0, table.shape.size[2] / 2)))
    ents.append(ent("ball", EntityKind.OBJECT, (3.0, 3.0, table.shape.size[2] + 0.06)))
    ents.append(ent("basket", EntityKind.OBJECT, (1.2, 1.2, 0.15)))
    ents.append(ent("box", EntityKind.OBJECT, (4.8, 1.2, 0.175), attributes={"isOpen": False}))
    return EntityFrame(tick=tick, entities=ents)


def test_one_tick_through_both_services(tmp_path):
    net, sa, bm, sim = _stack(tmp_path)
    sim.publish("perception/entities", _sally_frame(0), stamp=0.0)
    sim.publish("clock", Clock(tick=0, time=0.0, dt=0.05), stamp=0.0)
    facts = net.messages("world/facts")
    assert len(facts) == 1 and ("ball", "isOn") in {(f.subject, f.predicate) for f in facts[0].facts}
    beliefs = {m.agent: m for m in net.messages("beliefs/{agent}")}
    assert set(beliefs) == {"robot", "sally", "anne"}
    robot = {(f.subject, f.predicate): f.value for f in beliefs["robot"].facts}
    assert robot[("ball", "isOn")] == "small_table"
    assert {m.agent for m in net.messages("beliefs/{agent}/divergences")} == {"sally", "anne"}
    sa.terminate()
    bm.terminate()


def test_odd_input_does_not_stop_the_services(tmp_path):
    net, sa, bm, sim = _stack(tmp_path)
    odd = _sally_frame(0)
    odd.entities.append(ent("ghost.head", EntityKind.BODY_PART, (1.0, 1.0, 1.6), parent="ghost", part="head"))
    odd.entities.append(ent("mystery", EntityKind.OBJECT, (2.0, 2.0, 0.3)))
    sim.publish("perception/entities", odd, stamp=0.0)
    sim.publish("actions/ground_truth", DetectedAction(action_id="x", agent="nobody", action="teleport",
                                                       target="nowhere", ground_truth=True), stamp=0.0)
    sim.publish("clock", Clock(tick=0, time=0.0, dt=0.05), stamp=0.0)
    facts = net.messages("world/facts")
    assert facts and ("mystery", "isOn") in {(f.subject, f.predicate) for f in facts[0].facts}
    assert net.messages("beliefs/{agent}")
    assert "nobody" not in {m.agent for m in net.messages("beliefs/{agent}")}
    assert any("unknown agent 'nobody'" in d.reason for d in net.messages("diagnostics/{service}"))
    sim.publish_raw("hri/world/facts", b'{"not": "a frame"}')
    assert dict(bm.bus.stats.dropped) == {"hri/world/facts": 1}
    (diag,) = [d for d in net.messages("diagnostics/{service}") if d.key == "hri/world/facts"]
    assert diag.service == "belief_management" and "invalid FactFrame" in diag.reason
    assert diag.counts == {"dropped": 1, "dropped_total": 1, "invalid": 1}  # per key and reason (hri.bus.Rejection)
    sa.terminate()
    bm.terminate()


def test_bench_suite_reports_both_metrics_and_the_30hz_budget(monkeypatch):
    """The quick grid includes the target cell (50 entities, 5 humans), so the budget ratio exists;
    every timing has its pinned reference, and its growth over the smallest cell."""
    from hri.bench import observer

    monkeypatch.setattr(observer, "SIZES", (10, 50))
    monkeypatch.setattr(observer, "HUMANS", (1, 5))
    monkeypatch.setattr(observer, "BUS_TARGET", (50, 5))  # (200, 5) in the suite itself

    class Args:
        quick = True

    results = observer.run(Args())
    names = {r.metric for r in results}
    assert names == {"sa_tick_ms", "belief_update_ms", "observer_30hz_budget_ratio"}
    timings = [r for r in results if r.metric != "observer_30hz_budget_ratio"]
    assert {(r.params["entities"], r.params["humans"]) for r in timings} == {(10, 1), (10, 5), (50, 1), (50, 5)}
    for r in timings:
        assert r.value > 0 and r.params["domain"] == "household"
        pinned = observer.PINNED.values[(r.metric, r.params["entities"], r.params["humans"])]
        assert r.baseline == pinned and r.params["reference"]["machine"] == observer.PINNED.machine
    smallest = {r.metric: r.value for r in timings if (r.params["entities"], r.params["humans"]) == (10, 1)}
    for r in timings:
        assert r.params["growth"] == pytest.approx(r.value / smallest[r.metric], rel=1e-3)
    budgets = [r for r in results if r.metric == "observer_30hz_budget_ratio"]
    (budget,) = [r for r in budgets if r.params["bus"] != "included"]
    at = {r.metric: r.value for r in timings if (r.params["entities"], r.params["humans"]) == (50, 5)}
    assert budget.value == pytest.approx((at["sa_tick_ms"] + at["belief_update_ms"]) / (1000 / 30))
    assert budget.params["entities"] == 50 and budget.params["humans"] == 5
    # issue 19.4: the same chain with the FactFrame's encoding and one subscriber's decoding
    (with_bus,) = [r for r in budgets if r.params["bus"] == "included"]
    p = with_bus.params
    assert (p["entities"], p["humans"]) == (50, 5) and p["fact_frame_bytes"] > 1000
    assert p["encode_ms"] > 0 and p["decode_ms"] > 0 and p["sa_tick_ms"] > 0 and p["belief_update_ms"] > 0
    total = p["sa_tick_ms"] + p["encode_ms"] + p["decode_ms"] + p["belief_update_ms"]
    assert with_bus.value == pytest.approx(total / (1000 / 30), rel=1e-2)


def test_bench_observer_lets_a_broken_domain_fail(monkeypatch):
    from hri.bench import observer
    from sim.loader import ScenarioError

    def broken(name, relative_to=None):
        raise ScenarioError("household.yaml:3: intentions: broken")

    monkeypatch.setattr("sim.loader.load_domain", broken)

    class Args:
        quick = True

    with pytest.raises(ScenarioError, match="broken"):
        observer.run(Args())


def test_a_new_run_in_the_same_data_dir_starts_from_empty_models_and_keeps_the_old_file(tmp_path):
    from services.belief_management.database import FactDatabase

    net, sa, bm, sim = _stack(tmp_path)
    for k in range(3):
        sim.publish("perception/entities", _sally_frame(k), stamp=k * 0.05)
        sim.publish("clock", Clock(tick=k, time=k * 0.05, dt=0.05, run_id="run-1"), stamp=k * 0.05)
    assert bm.db.last_stamp() == 0.1 and bm.db.current("sally")
    assert bm.db.first_seen() == {"sally": 0.0, "anne": 0.0} and bm.db.start_stamp() == 0.0
    sa.terminate()
    bm.terminate()
    net, sa, bm, sim = _stack(tmp_path)  # restarted processes: the models are back
    assert bm.core.models["sally"]
    assert bm.core.first_seen == {"sally": 0.0, "anne": 0.0} and bm.core.start_stamp == 0.0 and bm.core.start
    frame = _sally_frame(0, sally_xy=(-5.0, 2.0))  # but a clock of another run: Sally is outside
    sim.publish("perception/entities", frame, stamp=0.0)
    sim.publish("clock", Clock(tick=0, time=0.0, dt=0.05, run_id="run-2"), stamp=0.0)
    assert bm.db.last_stamp() == 0.0 and bm.db.meta("run") == "run-2"
    assert bm.db.current("sally") == [] and bm.core.models["sally"] == {}
    assert bm.db.current("robot")
    assert bm.db.first_seen() == {"anne": 0.0} and bm.core.first_seen == {"anne": 0.0}  # Sally not seen yet
    sa.terminate()
    bm.terminate()
    kept = tmp_path / "beliefs-sally_anne.1.sqlite"  # the first run's Database, intact
    with FactDatabase(kept) as old:
        assert old.meta("run") == "run-1" and old.last_stamp() == 0.1 and old.current("sally")
        assert old.first_seen() == {"sally": 0.0, "anne": 0.0}


def test_a_clock_going_back_within_a_run_deletes_nothing_and_a_restart_continues(tmp_path):
    net, sa, bm, sim = _stack(tmp_path)
    for k in range(3):
        sim.publish("perception/entities", _sally_frame(k), stamp=k * 0.05)
        sim.publish("clock", Clock(tick=k, time=k * 0.05, dt=0.05, run_id="r"), stamp=k * 0.05)
    sally = bm.db.current("sally")
    assert sally and bm.db.tick() == 2
    sim.publish("perception/entities", _sally_frame(0, sally_xy=(-5.0, 2.0)), stamp=0.0)  # stale or forged
    sim.publish("clock", Clock(tick=0, time=0.0, dt=0.05, run_id="r"), stamp=0.0)
    assert bm.db.current("sally") == sally and bm.db.tick() == 2 and bm.db.last_stamp() == 0.1
    sa.terminate()
    bm.terminate()
    net, sa, bm, sim = _stack(tmp_path)  # a restart in the same run: tick 2 again is only published
    sim.publish("perception/entities", _sally_frame(2), stamp=0.1)
    sim.publish("clock", Clock(tick=2, time=0.1, dt=0.05, run_id="r", resync=True), stamp=0.1)
    assert bm.db.tick() == 2 and bm.db.current("sally") == sally
    assert [m.agent for m in net.messages("beliefs/{agent}")] == ["anne", "robot", "sally"]
    sim.publish("perception/entities", _sally_frame(3), stamp=0.15)
    sim.publish("clock", Clock(tick=3, time=0.15, dt=0.05, run_id="r"), stamp=0.15)
    assert bm.db.tick() == 3 and not (tmp_path / "beliefs-sally_anne.1.sqlite").exists()
    sa.terminate()
    bm.terminate()


def test_in_real_time_the_first_facts_after_their_tick_was_handled_are_observed_as_of_that_tick(tmp_path):
    """``hri up``: belief management can handle tick 0 (its deadline, the next clock) before the facts
    of tick 0 arrive; its models at t = 0 were then empty and "Sally starts with the robot's model"
    could not hold at start. The run's first facts are observed at once, as of the tick handled."""
    net = FakeNetwork()
    settings = load(data_dir=tmp_path, scenario="sally_anne")
    sa, bm = SituationAssessmentService(settings), BeliefManagementService(settings)
    sa_bus, bm_bus = FakeBus("situation_assessment", network=net), FakeBus("belief_management", network=net)
    sa.setup(sa_bus)
    bm.setup(bm_bus)
    sim = FakeBus("sim", network=net)

    def sally(stamp):
        return [m for m in net.messages("beliefs/{agent}") if m.agent == "sally" and m.header.stamp == stamp]

    c0 = Clock(tick=0, time=0.0, dt=0.05, mode="realtime", run_id="r")
    sim.publish("perception/entities", _sally_frame(0), stamp=0.0)
    bm.on_tick(c0)  # before situation assessment's facts of tick 0
    assert [m.facts for m in sally(0.0)] == [[]]
    sa.on_tick(c0)  # its facts arrive
    first = sally(0.0)[-1]
    assert ("ball", "isAt") in {(f.subject, f.predicate) for f in first.facts}
    n = len(net.messages("beliefs/{agent}"))
    c1 = Clock(tick=1, time=0.05, dt=0.05, mode="realtime", run_id="r")
    sim.publish("perception/entities", _sally_frame(1), stamp=0.05)
    bm.on_tick(c1)
    sa.on_tick(c1)  # later facts that come after their tick wait for the next tick, as before
    assert len(net.messages("beliefs/{agent}")) == n + 3
    sa.terminate()
    bm.terminate()
