"""The same-tick pipeline in real time (issue 19.2): a service handles tick t once its live upstream
services acked t, at the deadline, or when the next clock overtakes it; ``header.source_tick`` says
which perception each output was computed from. Synchronous fake bus; the deadline is expired by
hand (the timer thread is the real bus's)."""

from __future__ import annotations

import pytest

import hri.service as service_mod
from hri.bus import FakeBus, FakeNetwork
from hri.service import LIVE_SECONDS, TickGate
from schemas import BeliefModel, Clock, FactFrame, SyncAck

SA, BM, IR = "situation_assessment", "belief_management", "intention_recognition"


def clock(t: int, mode: str = "realtime") -> Clock:
    return Clock(tick=t, time=t * 0.05, dt=0.05, mode=mode, participants=[SA, BM, IR] if mode == "lockstep" else [])


class Pipeline:
    """sim -> situation_assessment -> belief_management -> intention_recognition on one fake network;
    the gates of BM and IR are real, SA is driven by the test."""

    def __init__(self, gate: str = "upstream") -> None:
        self.net = FakeNetwork()
        self.sim, self.sa = FakeBus("sim", network=self.net), FakeBus(SA, network=self.net)
        self.bm, self.ir = FakeBus(BM, network=self.net), FakeBus(IR, network=self.net)
        self.facts_seen: list[int] = []  # tick of the facts BM had when it handled each tick
        self.fired: dict[str, list[int]] = {BM: [], IR: []}
        self.last_facts = -1
        self.bm.subscribe("world/facts", lambda m, _: setattr(self, "last_facts", m.tick))
        self.bm_gate = TickGate(self.bm, BM, self.on_bm, realtime_gate=gate)
        self.ir_gate = TickGate(self.ir, IR, lambda c: self.fired[IR].append(c.tick), realtime_gate=gate)

    def on_bm(self, c: Clock) -> None:
        self.fired[BM].append(c.tick)
        self.facts_seen.append(self.last_facts)
        self.bm.publish("beliefs/{agent}", _belief(), stamp=c.time, agent="sally")

    def sa_tick(self, t: int, mode: str = "realtime") -> None:
        """What situation assessment does on tick t: its facts (with the tick's source tick), then its ack."""
        self.sa.set_source_tick(t)
        self.sa.publish("world/facts", FactFrame(tick=t, facts=[]), stamp=t * 0.05)
        self.sa.publish("sync/ack/{service}", SyncAck(service=SA, tick=t), stamp=t * 0.05, service=SA)

    def beliefs(self) -> list[tuple[float, int | None]]:
        return [(m.header.stamp, m.header.source_tick) for m in self.net.messages("beliefs/{agent}")]


def _belief() -> BeliefModel:
    return BeliefModel(agent="sally", facts=[])


def test_belief_management_waits_for_the_facts_of_the_tick():
    p = Pipeline()
    p.sa_tick(0)  # situation assessment is live: it acked a tick
    for t in range(1, 4):
        p.sim.publish("clock", clock(t), source_tick=t)
        assert p.fired[BM] == list(range(1, t))  # not on the clock: SA has not acked t yet
        p.sa_tick(t)
        assert p.fired[BM] == list(range(1, t + 1))
    assert p.facts_seen == [1, 2, 3]  # the facts of the tick, not of the tick before
    assert [st for _, st in p.beliefs()] == [1, 2, 3]
    assert p.bm_gate.late == 0
    # intention recognition waited for both of its live upstream services
    assert p.fired[IR] == [1, 2, 3]


def test_clock_gating_the_old_way_shows_the_lag_in_the_source_tick():
    """realtime_gate='clock' (the baseline): BM handles t on the clock with the facts of t-1, stamps t, and
    the source tick tells; and it carries over: IR's tick 3 uses BM's outputs of tick 3, which came from the
    perception of tick 2."""
    p = Pipeline(gate="clock")
    p.sa_tick(0)
    for t in range(1, 4):
        p.sim.publish("clock", clock(t), source_tick=t)
        p.sa_tick(t)
    assert p.facts_seen == [0, 1, 2]
    assert p.beliefs() == [(0.05, 0), (0.1, 1), (0.15000000000000002, 2)]
    ir_acks = [(m.tick, m.header.source_tick) for m in p.net.messages("sync/ack/{service}") if m.service == IR]
    assert ir_acks[-1] == (3, 2)


def test_deadline_handles_the_tick_without_a_late_upstream_and_says_so():
    p = Pipeline()
    p.sa_tick(0)
    p.sim.publish("clock", clock(1), source_tick=1)
    assert p.fired[BM] == []
    p.bm_gate.expire(0)  # an old deadline does nothing
    assert p.fired[BM] == []
    p.bm_gate.expire(1)
    assert p.fired[BM] == [1] and p.bm_gate.late == 1
    assert p.beliefs() == [(0.05, 0)]  # stamped 1, computed from the perception of tick 0
    p.sa_tick(1)  # the late ack arrives after the tick was handled: nothing fires twice
    assert p.fired[BM] == [1]


def test_an_upstream_that_stopped_acking_is_not_waited_for(monkeypatch):
    now = [100.0]
    monkeypatch.setattr(service_mod.time, "monotonic", lambda: now[0])
    p = Pipeline()
    p.sim.publish("clock", clock(1), source_tick=1)
    assert p.fired[BM] == [1]  # SA never acked: not waited for
    p.sa_tick(1)
    p.sim.publish("clock", clock(2), source_tick=2)
    assert p.fired[BM] == [1]  # SA is live now
    p.sa_tick(2)
    now[0] += LIVE_SECONDS + 0.1  # SA goes silent
    p.sim.publish("clock", clock(3), source_tick=3)
    assert p.fired[BM] == [1, 2, 3]
    assert p.beliefs()[-1][1] == 3  # the perception of tick 3 only reached BM directly


def test_lockstep_is_unchanged_and_every_output_carries_the_tick():
    p = Pipeline()
    p.sim.publish("clock", clock(5, "lockstep"), source_tick=5)
    assert p.fired[BM] == []
    p.sa_tick(5)
    assert p.fired[BM] == [5] and p.fired[IR] == [5]
    assert p.beliefs() == [(0.25, 5)]
    assert {m.service: m.header.source_tick for m in p.net.messages("sync/ack/{service}")} == {SA: 5, BM: 5, IR: 5}


def test_a_gate_subscribes_only_to_the_acks_of_its_upstream_services():
    net = FakeNetwork()
    guide = FakeBus("guide", network=net)
    TickGate(guide, "guide", lambda c: None)
    acks = sorted(expr for expr, _, _ in guide._subs if "/sync/ack/" in expr)
    assert acks == ["hri/sync/ack/goal_management", "hri/sync/ack/situation_assessment"]
    sa = FakeBus(SA, network=net)
    TickGate(sa, SA, lambda c: None)
    assert not [expr for expr, _, _ in sa._subs if "/sync/ack/" in expr]  # no upstream service at all
    other = FakeBus("tool", network=net)
    TickGate(other, "tool", lambda c: None)  # not a service of the dataflow: every ack
    assert [expr for expr, _, _ in other._subs if "/sync/ack/" in expr] == ["hri/sync/ack/*"]


def test_source_tick_follows_the_input_being_handled_and_can_be_given():
    net = FakeNetwork()
    a, b = FakeBus("sim", network=net), FakeBus(BM, network=net)
    b.subscribe("world/facts", lambda m, _: b.publish("beliefs/{agent}", _belief(), agent="sally"))
    a.publish("world/facts", FactFrame(tick=7, facts=[]), stamp=0.35, source_tick=7)
    (m,) = net.messages("beliefs/{agent}")
    assert (m.header.stamp, m.header.source_tick) == (0.35, 7)
    a.publish("world/facts", FactFrame(tick=8, facts=[]), stamp=0.4, source_tick=None)
    assert net.messages("beliefs/{agent}")[-1].header.source_tick is None
    for bad in (-1, 1.5, "3", True):
        with pytest.raises(ValueError):
            a.publish("world/facts", FactFrame(tick=8, facts=[]), source_tick=bad)


def test_at_the_first_tick_an_alive_upstream_that_has_not_acked_yet_is_waited_for(monkeypatch):
    """Under ``hri up`` nobody has acked before tick 0: belief management handled tick 0 on its clock,
    without the facts of tick 0, and "Greg starts with the robot's model" (at start) failed. An
    upstream whose liveliness token is seen is waited for until its first ack, or one deadline."""
    now = [100.0]
    monkeypatch.setattr(service_mod.time, "monotonic", lambda: now[0])
    p = Pipeline()
    p.bm_gate._on_alive(SA, True)  # (the real bus's liveliness subscriber)
    p.bm_gate._on_alive("sim", True)  # not an upstream of BM: ignored
    p.sim.publish("clock", clock(0), source_tick=0)
    assert p.fired[BM] == []  # waits for SA's first ack
    p.sa_tick(0)
    assert p.fired[BM] == [0] and p.facts_seen == [0] and p.beliefs() == [(0.0, 0)]
    # a started upstream that never acks costs one deadline, not one per tick
    q = Pipeline()
    q.bm_gate._on_alive(SA, True)
    q.sim.publish("clock", clock(0), source_tick=0)
    assert q.fired[BM] == []
    q.bm_gate.expire(0)
    q.sim.publish("clock", clock(1), source_tick=1)
    assert q.fired[BM] == [0, 1]
    # and one whose token went is not waited for
    r = Pipeline()
    r.bm_gate._on_alive(SA, True)
    r.bm_gate._on_alive(SA, False)
    r.sim.publish("clock", clock(0), source_tick=0)
    assert r.fired[BM] == [0]
