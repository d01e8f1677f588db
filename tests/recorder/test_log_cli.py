"""``hri log info`` / ``hri log export`` as a user runs them (subprocesses, no bus needed)."""

from __future__ import annotations

import csv
import io
import json
import subprocess
import sys

from .test_selection_diff_replay import lockstep_recording


def hri(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "hri.cli", *args], capture_output=True, text=True, timeout=60)


def test_log_info_lists_channels_counts_schemas_and_damage(tmp_path):
    lockstep_recording(tmp_path / "r.mcap")
    res = hri("log", "info", str(tmp_path / "r.mcap"), "--json")
    assert res.returncode == 0, res.stderr
    doc = json.loads(res.stdout)
    chans = {c["key"]: c for c in doc["channels"]}
    assert doc["status"] == "complete" and doc["metadata"]["hri.recording"]["scenario"] == "unit"
    assert chans["hri/clock"]["count"] == 20 and chans["hri/clock"]["schema"] == "Clock"
    assert chans["hri/clock"]["last_stamp"] == 9.5
    data = (tmp_path / "r.mcap").read_bytes()
    (tmp_path / "cut.mcap").write_bytes(data[: len(data) - 200])
    res = hri("log", "info", str(tmp_path / "cut.mcap"))
    assert res.returncode == 0 and "status:    truncated" in res.stdout and "problem: byte" in res.stdout


def test_log_export_jsonl_and_csv_with_key_patterns_and_labels(tmp_path):
    lockstep_recording(tmp_path / "r.mcap")
    res = hri("log", "export", str(tmp_path / "r.mcap"), "--key", "perception/**", "--from", "mark_4")
    assert res.returncode == 0, res.stderr
    rows = [json.loads(line) for line in res.stdout.splitlines()]
    assert [r["message"]["label"] for r in rows] == ["mark_4", "mark_8", "mark_12", "mark_16"]
    out = tmp_path / "acks.csv"
    res = hri("log", "export", str(tmp_path / "r.mcap"), "--key", "sync/ack/*", "--format", "csv", "-o", str(out))
    assert res.returncode == 0 and "exported 20 messages" in res.stderr
    table = list(csv.DictReader(io.StringIO(out.read_text())))
    assert [int(r["tick"]) for r in table] == list(range(20)) and table[0]["service"] == "situation_assessment"


def test_unusable_inputs_are_named(tmp_path):
    res = hri("log", "info", str(tmp_path / "missing.mcap"))
    assert res.returncode == 2 and "no such recording" in res.stderr
    lockstep_recording(tmp_path / "r.mcap")
    res = hri("log", "export", str(tmp_path / "r.mcap"), "--to", "no_such_label")
    assert res.returncode == 2 and "'no_such_label' is neither a time" in res.stderr
    res = hri("replay", str(tmp_path / "r.mcap"), "--speed", "0")
    assert res.returncode == 2 and "--fast" in res.stderr


def test_relative_key_patterns_use_the_recordings_own_namespace(tmp_path):
    # A scenario run records under its own namespace (e.g. run123x0): patterns are relative to it,
    # which the reader must know before it reads any message.
    from hri.recording import Recording, RecordingWriter
    from schemas.perception import Clock

    path = tmp_path / "ns.mcap"
    with RecordingWriter(path, namespace="lab/run7", metadata={"scenario": "unit"}) as w:
        for t in range(5):
            payload = Clock(tick=t, time=t * 0.5, dt=0.5, scenario="unit").model_dump_json().encode()
            w.write("lab/run7/clock", payload, int(t * 5e8))
            w.write("lab/run7/speech", b'{"text": "hi"}', int(t * 5e8))
    assert Recording(path).start_metadata["namespace"] == "lab/run7"
    res = hri("log", "export", str(path), "--key", "clock")
    assert res.returncode == 0 and "exported 5 messages" in res.stderr, res.stderr
    assert {json.loads(line)["key"] for line in res.stdout.splitlines()} == {"lab/run7/clock"}
