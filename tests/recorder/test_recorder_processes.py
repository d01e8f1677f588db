"""The recorder service, ``hri record`` / ``hri up --record`` and ``hri replay`` over a real router."""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from hri.recording import Recording

from ._drive import wait_until

pytestmark = [pytest.mark.integration, pytest.mark.slow, pytest.mark.timeout(120)]

PUBLISHER = str(Path(__file__).with_name("publisher.py"))


def publisher(router, name: str, count: int, rate: float, *extra: str, env: dict | None = None):
    return subprocess.Popen([sys.executable, PUBLISHER, router.endpoint, name, str(count), str(rate), *extra],
                            env={**router.env, **(env or {})}, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)


def labels(rec: Recording, prefix: str) -> list[str]:
    out = []
    for m in rec.messages():
        if m.key == "hri/perception/events" and m.json["label"].startswith(prefix):
            out.append(m.json["label"])
    return out


def alive_events(rec: Recording, service: str) -> list[bool]:
    return [m.json["alive"] for m in rec.messages() if m.key == f"hri/alive/{service}"]


def test_recorder_records_every_key_and_closes_the_file_on_sigint(router, bus_of, tmp_path):
    out = tmp_path / "run.mcap"
    rec_proc = router.service("recorder", "--output", str(out))
    probe = bus_of("probe")
    router.wait_alive(probe, {"recorder"})
    a = publisher(router, "pub_a", 300, 500)
    b = publisher(router, "pub_b", 100, 200, "speech")
    assert a.wait(60) == 0 and b.wait(60) == 0
    time.sleep(0.3)
    assert rec_proc.stop(signal.SIGINT) == 0
    rec = Recording(out)
    assert rec.status == "complete", rec.problems()
    assert labels(rec, "pub_a_") == [f"pub_a_{i}" for i in range(300)]
    speech = [m for m in rec.messages() if m.key == "hri/speech"]
    assert [m.json["text"] for m in speech] == [f"pub_b {i}" for i in range(100)]
    assert [m.stamp for m in speech] == pytest.approx([i * 0.01 for i in range(100)])
    assert {m.schema_name for m in speech} == {"Utterance"}
    assert alive_events(rec, "pub_a") == [True, False]
    end = rec.metadata["hri.recording.end"]
    assert end["dropped"] == "0" and int(end["recorded"]) >= 400


def test_sigkill_loses_at_most_the_unfinished_chunk(router, bus_of, tmp_path):
    """Loss bound: messages received more than HRI_RECORD_FLUSH seconds before the kill are on disk."""
    out = tmp_path / "killed.mcap"
    rec_proc = router.service("recorder", "--output", str(out), env={"HRI_RECORD_FLUSH": "0.3"})
    probe = bus_of("probe")
    router.wait_alive(probe, {"recorder"})
    first = publisher(router, "early", 400, 1000, env={"LINGER": "0"})
    assert first.wait(60) == 0
    time.sleep(1.0)  # > flush interval: the chunk holding 'early' is finished
    late = publisher(router, "late", 50, 1000, env={"LINGER": "0", "WARMUP": "0.3"})
    assert late.wait(60) == 0
    rec_proc.stop(signal.SIGKILL)
    rec = Recording(out)
    assert rec.status == "truncated"
    assert "not closed" in rec.problems()[0]
    assert labels(rec, "early_") == [f"early_{i}" for i in range(400)]
    assert labels(rec, "late_") == [f"late_{i}" for i in range(len(labels(rec, "late_")))]


def test_recording_stays_complete_for_the_others_while_a_service_restarts(router, bus_of, tmp_path):
    out = tmp_path / "restart.mcap"
    rec_proc = router.service("recorder", "--output", str(out))
    probe = bus_of("probe")
    router.wait_alive(probe, {"recorder"})
    heard = []
    probe.subscribe("speech", lambda m, w: heard.append(m.text))
    steady = publisher(router, "steady", 400, 100)
    flaky = publisher(router, "flaky", 1000, 100, "speech")
    assert wait_until(lambda: len(heard) >= 20, timeout=60)
    flaky.kill()
    flaky.wait()
    time.sleep(0.5)
    again = publisher(router, "flaky", 50, 100, "speech", env={"START": "5000"})
    assert again.wait(60) == 0 and steady.wait(60) == 0
    time.sleep(0.3)
    assert rec_proc.stop(signal.SIGINT) == 0
    rec = Recording(out)
    assert rec.status == "complete"
    assert labels(rec, "steady_") == [f"steady_{i}" for i in range(400)]
    texts = [m.json["text"] for m in rec.messages() if m.key == "hri/speech"]
    assert texts[-50:] == [f"flaky {i}" for i in range(5000, 5050)]
    assert 0 < len(texts) - 50 < 1000
    assert alive_events(rec, "flaky") == [True, False, True, False]


def test_hri_record_runs_for_a_duration(router, bus_of, tmp_path):
    """`hri record --duration` stops by itself, the file complete. The recorder is waited for by its
    liveliness, not a sleep (a loaded machine took more than 1.5 s to start it and the first messages
    were lost), and the duration leaves room for the publisher's own start under load."""
    out = tmp_path / "cli.mcap"
    proc = router.spawn("record", str(out), "--duration", "20", name="record")
    router.wait_alive(bus_of("probe"), {"recorder"})
    pub = publisher(router, "cli_pub", 100, 200)
    assert pub.wait(60) == 0
    assert proc.popen.poll() is None, "stopped before its duration"
    proc.popen.wait(timeout=60)
    assert proc.popen.returncode == 0, proc.output()
    rec = Recording(out)
    assert rec.status == "complete" and labels(rec, "cli_pub_") == [f"cli_pub_{i}" for i in range(100)]


def test_hri_up_record_starts_the_recorder(router, tmp_path):
    """`hri up --record FILE` (its own router on another port): the file holds the services' liveliness."""
    from hri.router import free_port

    port = free_port()
    out = tmp_path / "up.mcap"
    up = router.spawn("up", "--only", "situation_assessment", "--record", str(out),
                      "--connect", f"tcp/127.0.0.1:{port}", name="up")
    from hri.bus import ZenohBus
    from hri.settings import load

    s = load(connect=[f"tcp/127.0.0.1:{port}"], listen=[f"tcp/127.0.0.1:{port}"])
    assert wait_until(lambda: out.exists(), timeout=60), up.output()
    with ZenohBus("probe", s) as probe:
        assert wait_until(lambda: {"recorder", "situation_assessment"} <= probe.alive_services(timeout=0.5),
                          timeout=90), up.output()
    time.sleep(1.5)
    up.stop(signal.SIGINT, timeout=30)
    rec = Recording(out)
    assert rec.status == "complete", (rec.problems(), up.output())
    assert alive_events(rec, "situation_assessment")[:1] == [True]


def test_replay_publishes_only_the_chosen_keys_in_order(router, bus_of, tmp_path):
    from hri.recording import RecordingWriter
    from hri.bus import FakeBus
    from schemas.enums import EventKind
    from schemas.perception import Clock, PerceptionEvent

    fake = FakeBus("sim")
    got = []
    fake.subscribe_raw("hri/**", lambda k, p, t: got.append((k, p)))
    for i in range(60):
        fake.publish("perception/events", PerceptionEvent(kind=EventKind.LABEL, label=f"r_{i}"), stamp=i * 0.1)
        fake.publish("clock", Clock(tick=i, time=i * 0.1, dt=0.1, mode="realtime"), stamp=i * 0.1)
    path = tmp_path / "in.mcap"
    with RecordingWriter(path) as w:
        for n, (k, p) in enumerate(got):
            w.write(k, p, 1_000_000_000 + n * 10_000_000)
    sub = bus_of("listener")
    seen = []
    sub.subscribe_raw("hri/**", lambda k, p, t: seen.append((k, p)))
    time.sleep(0.5)
    proc = router.spawn("replay", str(path), "--speed", "4", "--only", "perception/**", "--to", "r_49", name="replay")
    assert proc.popen.wait(timeout=60) == 0, proc.output()
    assert "replayed 50 messages" in proc.output()
    assert wait_until(lambda: len(seen) >= 50)
    time.sleep(0.3)
    assert [json.loads(p)["label"] for k, p in seen] == [f"r_{i}" for i in range(50)]
    assert [p for k, p in seen] == [p for k, p in got if k == "hri/perception/events"][:50]
