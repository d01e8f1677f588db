"""The observer services as separate processes over a real Zenoh router (the `router` fixture)."""

from __future__ import annotations

import signal
import time

import pytest

from hri.router import wait_until
from schemas.actions import DetectedAction, Triple
from schemas.facts import Fact, FactFrame
from schemas.perception import Clock

pytestmark = [pytest.mark.slow, pytest.mark.integration, pytest.mark.timeout(120)]


def _frame(tick, ball_in, sally_sees):
    facts = [Fact(subject="ball", predicate="isIn", value=ball_in, observability="partially_observable"),
             Fact(subject="box", predicate="isOpen", value=False)]
    perceived = {"robot": ["robot", "ball", "box", "basket"], "anne": ["anne", "ball", "box", "basket"]}
    attrs = {"robot": {"ball": ["isIn"], "box": ["isOpen"]}, "anne": {"ball": ["isIn"], "box": ["isOpen"]}}
    if sally_sees:
        perceived["sally"] = ["sally", "ball", "box", "basket"]
        attrs["sally"] = {"ball": ["isIn"], "box": ["isOpen"]}
    return FactFrame(tick=tick, facts=facts, perceived=perceived, perceived_attributes=attrs)


def _tick(bus, tick, t, frame, action=None, acks=None):
    """One lockstep tick as the simulator does it: data, then the clock, then wait for the ack."""
    bus.publish("world/facts", frame, stamp=t)
    if action is not None:
        bus.publish("actions/ground_truth", action, stamp=t)
    bus.publish("clock", Clock(tick=tick, time=t, dt=0.05, participants=[]), stamp=t)
    if acks is not None:
        _until(lambda: acks and max(acks) >= tick)


def _warm_up(bus, seen):
    """Send the clock of tick 0 until the service answers: the routes to it are then in place."""
    deadline = time.monotonic() + 15
    while not seen and time.monotonic() < deadline:
        bus.publish("world/facts", FactFrame(tick=0, facts=[]), stamp=0.0)
        bus.publish("actions/ground_truth", DetectedAction(action_id="noop", agent="robot", action="noop"), stamp=0.0)
        bus.publish("clock", Clock(tick=0, time=0.0, dt=0.05, participants=[]), stamp=0.0)
        time.sleep(0.2)
    assert seen, "the service never answered the clock"


def _get(bus, selector, timeout=5.0):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        res = bus.get(selector, timeout=2.0)
        if res:
            return res
        time.sleep(0.2)
    raise AssertionError(f"no reply to {selector}")


def _until(pred, timeout=10.0, msg=lambda: ""):
    v = wait_until(pred, timeout, interval=0.1)
    if not v:
        raise AssertionError(f"condition not met in time {msg()}")
    return v


def test_belief_management_database_survives_kill_9(router, bus_of):
    env = {"HRI_SCENARIO": "sally_anne"}
    bm = router.service("belief_management", env=env)
    bus = bus_of("test")
    beliefs: dict[str, list] = {}
    divs: list = []
    bus.subscribe("beliefs/{agent}", lambda m, w: beliefs.setdefault(m.agent, []).append(m))
    bus.subscribe("beliefs/{agent}/divergences", lambda m, w: divs.append(m))
    router.wait_alive(bus, {"belief_management"})
    put = DetectedAction(action_id="a1", agent="anne", action="put_in", target="ball", ground_truth=True,
                         postconditions=[Triple(subject="ball", predicate="isIn", value="box")])
    acks: list[int] = []
    bus.subscribe("sync/ack/{service}", lambda m, w: acks.append(m.tick) if m.service == "belief_management" else None)
    _warm_up(bus, beliefs)
    _tick(bus, 1, 0.5, _frame(1, "basket", True), acks=acks)
    _tick(bus, 2, 1.0, _frame(2, "basket", False), acks=acks)
    _tick(bus, 3, 2.0, _frame(3, "box", False), action=put, acks=acks)
    _until(lambda: any(d.agent == "sally" and any(i.subject == "ball" for i in d.items) for d in divs), msg=lambda: divs[-4:])
    (r,) = _get(bus, "db/model/sally")
    assert r.ok and {(f.subject, f.predicate): f.value for f in r.message.facts}[("ball", "isIn")] == "basket"
    (r,) = _get(bus, "db/model/robot")
    assert {(f.subject, f.predicate): f.value for f in r.message.facts}[("ball", "isIn")] == "box"
    (r,) = _get(bus, "db/model/robot?at=1.5")
    assert {(f.subject, f.predicate): f.value for f in r.message.facts}[("ball", "isIn")] == "basket"
    (r,) = _get(bus, "db/history/robot/ball/isIn")
    assert [f.value for f in r.message.facts] == ["basket", "box"]
    (r,) = _get(bus, "db/model/nobody")
    assert not r.ok and "unknown agent" in r.error
    (r,) = _get(bus, "db/model/sally?at=later")
    assert not r.ok and "not a time" in r.error

    bm.stop(signal.SIGKILL)
    bm2 = router.service("belief_management", env=env)
    _until(lambda: "belief_management" in bus.alive_services(timeout=0.5), timeout=20)
    (r,) = _get(bus, "db/model/sally")
    assert {(f.subject, f.predicate): f.value for f in r.message.facts}[("ball", "isIn")] == "basket"
    # the models continue: sally comes back and sees the ball (the box is open now)
    acks.clear()
    _tick(bus, 4, 3.0, _frame(4, "box", True), acks=acks)
    _until(lambda: bus.get("db/model/sally", timeout=2.0) and {
        (f.subject, f.predicate): f.value for f in bus.get("db/model/sally", timeout=2.0)[0].message.facts
    }.get(("ball", "isIn")) == "box")
    (r,) = _get(bus, "db/history/sally/ball/isIn")
    assert [f.value for f in r.message.facts] == ["basket", "box"]
    bm2.stop()


def test_situation_assessment_publishes_facts(router, bus_of):
    from sim.loader import load_scenario

    from schemas.base import Pose, Vec3
    from schemas.enums import EntityKind
    from schemas.perception import EntityFrame, EntityState

    ls = load_scenario("sally_anne")
    sa = router.service("situation_assessment", env={"HRI_SCENARIO": "sally_anne"})
    bus = bus_of("test")
    frames: list[FactFrame] = []
    bus.subscribe("world/facts", lambda m, w: frames.append(m))
    router.wait_alive(bus, {"situation_assessment"})
    table = next(f for f in ls.world.furniture if f.id == "small_table")
    top = table.position[2] + table.shape.size[2]
    ents = [EntityState(id="ball", kind=EntityKind.OBJECT,
                        pose=Pose(position=Vec3(x=table.position[0], y=table.position[1], z=top + 0.06)))]
    tick = 0
    deadline = time.monotonic() + 15
    while not frames and time.monotonic() < deadline:
        bus.publish("perception/entities", EntityFrame(tick=tick, entities=ents), stamp=tick * 0.05)
        bus.publish("clock", Clock(tick=tick, time=tick * 0.05, dt=0.05, participants=[]), stamp=tick * 0.05)
        tick += 1
        time.sleep(0.2)
    assert frames
    got = {(f.subject, f.predicate): f.value for f in frames[0].facts}
    assert got[("ball", "isOn")] == "small_table" and got[("ball", "isAt")] == "table"
    sa.stop()
