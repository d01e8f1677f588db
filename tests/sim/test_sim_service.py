"""The `sim` service as a separate process over a real router: lockstep barrier, commands, determinism."""

from __future__ import annotations

import hashlib
import json
import threading
import time

import pytest

from schemas.enums import CommandState, RobotCommandKind
from schemas.robot import RobotCommand
from schemas.sync import SyncAck

pytestmark = [pytest.mark.slow, pytest.mark.integration, pytest.mark.timeout(240)]

SHORT = """
name: short
domain: household
world: sally_anne
duration: {duration}
seed: 7
pose_noise: 0.01
agents:
  robot: {{start: {{position: [3.0, 0.4], yaw: 1.5708}}}}
  humans: [{{id: sally, start: {{position: [2.2, 2.0]}}}}]
timeline:
  - {{agent: sally, do: take, object: ball}}
  - {{do: label, label: has_ball}}
"""


def scenario(tmp_path, duration=4.0):
    p = tmp_path / f"short{duration}.yaml"
    p.write_text(SHORT.format(duration=duration))
    return str(p)


class Probe:
    """A test participant: records messages, acks ticks on demand."""

    def __init__(self, bus, auto_ack=True):
        self.bus = bus
        self.auto_ack = auto_ack
        self.clocks = []
        self.arrivals: list[float] = []  # wall time (monotonic) each clock arrived
        self.frames = []
        self.states = []
        self.events = []
        self.done = threading.Event()
        self.hold: int | None = None
        bus.subscribe("clock", self._clock)
        bus.subscribe("perception/entities", lambda m, _: self.frames.append(m))
        bus.subscribe("robot/state", lambda m, _: self.states.append(m))
        bus.subscribe("perception/events", lambda m, _: self.events.append(m))
        bus.announce()

    def _clock(self, c, _):
        self.arrivals.append(time.monotonic())
        self.clocks.append(c)
        if c.finished:
            self.done.set()
        if self.auto_ack and (self.hold is None or c.tick < self.hold):
            self.ack(c.tick)

    def ack(self, tick):
        self.bus.publish("sync/ack/{service}", SyncAck(service=self.bus.service, tick=tick), service=self.bus.service)


def lockstep_env(path, participants="probe"):
    return {"HRI_SCENARIO": path, "HRI_TIME_MODE": "lockstep", "HRI_PARTICIPANTS": participants}


def test_lockstep_waits_for_every_participant(router, bus_of, tmp_path):
    probe = Probe(bus_of("probe"))
    probe.hold = 5
    proc = router.service("sim", env=lockstep_env(scenario(tmp_path, duration=8.0)))
    deadline = time.monotonic() + 60
    while not any(c.tick == 5 for c in probe.clocks) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert any(c.tick == 5 for c in probe.clocks), proc.output()
    time.sleep(1.0)
    assert max(c.tick for c in probe.clocks) == 5, "the sim went on without the ack of tick 5"
    assert probe.clocks[-1].participants == ["probe"] and probe.clocks[-1].mode == "lockstep"
    probe.hold = None
    probe.ack(5)
    assert probe.done.wait(60), proc.output()
    assert proc.popen.wait(timeout=20) == 0, proc.output()
    ticks = [c.tick for c in probe.clocks]
    assert ticks == list(range(len(ticks))) and probe.clocks[-1].finished
    assert len(probe.frames) == len(ticks)
    assert any(e.label == "has_ball" for e in probe.events)


def stream_digest(frames):
    h = hashlib.sha256()
    for f in frames:
        h.update(json.dumps(f.body(), sort_keys=True).encode())
    return h.hexdigest()


def test_two_runs_give_the_same_perception_stream(router, bus_of, tmp_path):
    path = scenario(tmp_path, duration=3.0)
    digests = []
    for i in range(2):
        probe = Probe(bus_of(f"probe{i}"))
        proc = router.service("sim", env=lockstep_env(path, f"probe{i}"))
        assert probe.done.wait(60), proc.output()
        proc.popen.wait(timeout=20)
        probe.bus.wait_idle(5)
        assert len(probe.frames) == 61
        digests.append(stream_digest(probe.frames))
    assert digests[0] == digests[1]


def test_robot_commands_over_the_bus(router, bus_of, tmp_path):
    probe = Probe(bus_of("probe"))
    proc = router.service("sim", env=lockstep_env(scenario(tmp_path, duration=12.0)))
    deadline = time.monotonic() + 30
    while not probe.clocks and time.monotonic() < deadline:
        time.sleep(0.05)
    cmd = probe.bus
    cmd.publish("robot/commands", RobotCommand(command_id="far", kind=RobotCommandKind.REACH, target="box"))
    cmd.publish("robot/commands", RobotCommand(command_id="go", kind=RobotCommandKind.MOVE_TO, target="box_corner"))
    assert probe.done.wait(90), proc.output()
    probe.bus.wait_idle(5)
    by_id = {}
    for s in probe.states:
        by_id.setdefault(s.command_id, []).append(s)
    assert by_id["far"][-1].command_state is CommandState.FAILED and "out of reach" in by_id["far"][-1].reason
    states = [s.command_state for s in by_id["go"]]
    assert CommandState.RUNNING in states and states[-1] is CommandState.SUCCEEDED
    assert len(probe.states) >= len(probe.clocks)


def test_a_broken_scenario_stops_the_service_with_a_clear_error(router, tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(SHORT.format(duration=2).replace("seed: 7", "seed: seven"))
    proc = router.service("sim", env=lockstep_env(str(bad)))
    assert proc.popen.wait(timeout=60) != 0
    out = proc.output()
    assert f"{bad}:" in out and "seed" in out


def test_realtime_mode_paces_and_keeps_ticking_after_the_end(router, bus_of, tmp_path):
    probe = Probe(bus_of("probe"), auto_ack=False)
    proc = router.service("sim", env={"HRI_SCENARIO": scenario(tmp_path, duration=0.5), "HRI_TIME_MODE": "realtime"})
    assert probe.done.wait(60), proc.output()
    deadline = time.monotonic() + 20
    while max(c.tick for c in probe.clocks) < 60 and time.monotonic() < deadline:
        time.sleep(0.05)
    assert max(c.tick for c in probe.clocks) >= 60
    assert proc.popen.poll() is None
    assert all(c.mode == "realtime" and c.participants == [] for c in probe.clocks)
    assert sum(c.finished for c in probe.clocks) == 1
    # the pacing, measured: clocks arrive at the scenario's 20 Hz (dt 0.05 s) of wall time, +-30 %
    assert all(c.dt == pytest.approx(0.05) for c in probe.clocks)
    first, last = probe.clocks[0], probe.clocks[-1]
    rate = (last.tick - first.tick) / (probe.arrivals[-1] - probe.arrivals[0])
    assert 20 * 0.7 <= rate <= 20 * 1.3, f"{rate:.1f} Hz over {last.tick - first.tick} ticks"
    assert (last.time - first.time) / (probe.arrivals[-1] - probe.arrivals[0]) == pytest.approx(1.0, rel=0.3)


def test_realtime_tick_0_waits_for_the_acks_of_the_participants_alive(router, bus_of, tmp_path):
    """Real time starts once tick 0 is acked by the participants alive then: under ``hri up`` belief
    management's first tick could come before situation assessment's facts of tick 0 (the state at
    t = 0 was empty). Later ticks are paced by the wall clock and wait for nobody."""
    probe = Probe(bus_of("probe"), auto_ack=False)
    proc = router.service("sim", env={"HRI_SCENARIO": scenario(tmp_path, duration=0.5), "HRI_TIME_MODE": "realtime",
                                      "HRI_PARTICIPANTS": "probe", "HRI_SIM_WAIT_FOR": "probe"})
    deadline = time.monotonic() + 60
    while not probe.clocks:
        assert time.monotonic() < deadline and proc.popen.poll() is None, proc.output()
        time.sleep(0.02)
    time.sleep(1.0)  # 20 ticks of real time: none comes before the ack of tick 0
    assert [c.tick for c in probe.clocks] == [0], proc.output()
    probe.ack(0)
    while max(c.tick for c in probe.clocks) < 20:  # and then nobody is waited for
        assert time.monotonic() < deadline, proc.output()
        time.sleep(0.02)
    assert "tick 0 acked by 1 participant(s)" in proc.output()
