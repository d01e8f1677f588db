"""Every service process stops promptly on SIGTERM, also at a busy moment (issue 18;
docs/reliability.md, Shutdown).

A real scenario run (real router, every service a process of its own, the recorder too): from tick
``LOAD_TICK`` a load publisher floods every service's data keys with fuzzed payloads (valid ones and
every malformed class, huge ones included), and at ``STOP_TICK`` - while the services handle the
tick and their worker queues are full - each barrier service and the recorder get SIGTERM at the
same moment; later the simulator does. Each must exit within :data:`LIMIT` seconds, with code 0:
not the forced exit of its own stop deadline (:data:`hri.service.EXIT_FORCED`), not a SIGKILL.
The runner restarts the participants; the rejoin protocol brings them back and the run goes on to
the sim's SIGTERM.

``LIMIT`` (:data:`hri.chaos.suite.STOP_LIMIT`): the scenario runner and the launcher give a
process 20 s before SIGKILL; a service must be well inside that however loaded the machine, and a
shutdown only has bounded steps left (2 s of input drain, closing files, the session): 5 s.
``hri chaos stop`` runs the same without the sim's stop and checks the scenario's expectations.
"""

from __future__ import annotations

import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from hri.chaos.faults import InputLoad, StopService
from hri.chaos.suite import STOP_LIMIT
from hri.scenario_runner import barrier_services, run_scenario
from hri.service import EXIT_FORCED

pytestmark = [pytest.mark.slow, pytest.mark.integration]

SCENARIO = "greg_changes_intention"
LOAD_TICK = 100
STOP_TICK = 110  # t = 5.5 s: Greg walks with the bottle, intention recognition is estimating
SIM_TICK = 200
LIMIT = STOP_LIMIT
ROOT = Path(__file__).resolve().parents[2]


def _verdict(f: StopService, logs: dict) -> str:
    return f"{f.name}: {f.result} (log {logs.get(f.name)})"


@pytest.mark.timeout(900)
def test_every_service_exits_within_seconds_of_sigterm_at_a_busy_moment(tmp_path):
    names = barrier_services() + ["recorder"]
    load = InputLoad(tick=LOAD_TICK, services=tuple(barrier_services()), rate=1500.0, seconds=15.0,
                     invalid_only=False)  # valid random examples too: the handlers work, not only the validation
    stops = [StopService(tick=STOP_TICK, name=n) for n in names]
    sim = StopService(tick=SIM_TICK, name="sim")
    report = run_scenario(SCENARIO, faults=[load, *stops, sim], log_dir=tmp_path / "logs",
                          record=tmp_path / "run.mcap", timeout=600)
    for f in [load, *stops, sim]:
        assert f.done(60), f"{f.label} did not finish"
    assert not load.result.get("error") and load.result["load_sent"] > 1000, load.result
    for f in [*stops, sim]:
        assert "error" not in f.result, _verdict(f, report.logs)
        assert not f.result.get("killed"), "did not exit at all: " + _verdict(f, report.logs)
        assert f.result["code"] != EXIT_FORCED, "its stop deadline forced the exit: " + _verdict(f, report.logs)
        assert f.result["code"] == 0, _verdict(f, report.logs)
        assert f.result["stop_s"] <= LIMIT, _verdict(f, report.logs)
    assert sim.result["tick"] >= SIM_TICK  # the run went on after the restarts (rejoin) up to the sim's stop
    for n in names:  # each stopped by its shutdown path, and restarted by the runner
        text = Path(report.logs[n]).read_text(errors="replace")
        assert f"{n} down (shutdown" in text, n
        assert report.restarts.get(n), (n, report.restarts)


def _serve(name: str, tmp_path: Path, env_extra: dict[str, str]) -> tuple[subprocess.Popen, Path]:
    import os

    from hri.router import free_port
    from hri.settings import load

    endpoint = f"tcp/127.0.0.1:{free_port()}"
    s = load(connect=[endpoint], listen=[endpoint], namespace="stop", data_dir=tmp_path / "var",
             scenario="greg_changes_intention", web_port=free_port())
    env = {**os.environ, **s.child_env(), "PYTHONUNBUFFERED": "1", **env_extra}
    router = subprocess.Popen([sys.executable, "-m", "hri.cli", "router"], env=env, cwd=ROOT,
                              stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT, start_new_session=True)
    from hri.router import wait_for_port

    assert wait_for_port(endpoint, timeout=15)
    log = tmp_path / f"{name}.log"
    p = subprocess.Popen([sys.executable, "-m", "hri.cli", "service", name], env=env, cwd=ROOT,
                         stdout=open(log, "wb"), stderr=subprocess.STDOUT, start_new_session=True)
    p.router = router  # type: ignore[attr-defined]
    p.settings = s  # type: ignore[attr-defined]
    return p, log


def _end(p: subprocess.Popen) -> None:
    for q in (p, p.router):  # type: ignore[attr-defined]
        if q.poll() is None:
            q.kill()
            q.wait(5)


@pytest.mark.timeout(120)
def test_a_service_stopped_while_starting_exits_at_once(tmp_path):
    """SIGTERM during start-up (intention recognition solves its human MDPs in setup): the start-up
    is interrupted, the shutdown path runs, the exit is prompt and clean."""
    p, log = _serve("intention_recognition", tmp_path, {})
    try:
        deadline = time.monotonic() + 60
        while "intention_recognition starting" not in log.read_text(errors="replace"):
            assert p.poll() is None and time.monotonic() < deadline, log.read_text()
            time.sleep(0.05)
        time.sleep(0.5)  # connecting, loading the domain, solving the human MDPs
        assert "intention_recognition up" not in log.read_text(errors="replace"), "started too fast to test"
        t0 = time.monotonic()
        p.send_signal(signal.SIGTERM)
        code = p.wait(timeout=30)
        took = time.monotonic() - t0
    finally:
        _end(p)
    text = log.read_text(errors="replace")
    assert code == 0, text
    assert took <= LIMIT, (took, text)
    assert "while starting: stopping" in text and "intention_recognition down (shutdown" in text, text


BLOCKING = """
import logging, sys, time
logging.basicConfig(level=logging.INFO, format="%(levelname)s %(name)s: %(message)s")
from hri.service import Service, run, exit_now
from hri.settings import load

class Stuck(Service):
    name = "stuck"

    def terminate(self):
        time.sleep(3600)

s = load(connect=[sys.argv[1]], namespace="stop")
exit_now(run(Stuck, s))
"""


@pytest.mark.timeout(120)
def test_the_stop_deadline_ends_a_shutdown_that_blocks(tmp_path):
    """The backstop can fail a service: a ``terminate()`` that never returns, a deadline of 1 s:
    the process ends by itself with EXIT_FORCED and the stack of every thread in its log."""
    import os

    from hri.router import free_port, wait_for_port

    endpoint = f"tcp/127.0.0.1:{free_port()}"
    env = {**os.environ, "PYTHONUNBUFFERED": "1", "HRI_STOP_DEADLINE": "1", "HRI_LISTEN": f'["{endpoint}"]',
           "HRI_CONNECT": f'["{endpoint}"]', "HRI_NAMESPACE": "stop"}
    router = subprocess.Popen([sys.executable, "-m", "hri.cli", "router"], env=env, cwd=ROOT,
                              stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT, start_new_session=True)
    log = tmp_path / "stuck.log"
    p = None
    try:
        assert wait_for_port(endpoint, timeout=15)
        p = subprocess.Popen([sys.executable, "-c", BLOCKING, endpoint], env=env, cwd=ROOT, stdout=open(log, "wb"),
                             stderr=subprocess.STDOUT, start_new_session=True)
        deadline = time.monotonic() + 60
        while "stuck up" not in log.read_text(errors="replace"):
            assert p.poll() is None and time.monotonic() < deadline, log.read_text()
            time.sleep(0.1)
        t0 = time.monotonic()
        p.send_signal(signal.SIGTERM)
        code = p.wait(timeout=30)
        took = time.monotonic() - t0
    finally:
        for q in (p, router):
            if q is not None and q.poll() is None:
                q.kill()
                q.wait(5)
    text = log.read_text(errors="replace")
    assert code == EXIT_FORCED, text
    assert 1.0 <= took <= LIMIT, took
    assert "forced exit" in text and "in terminate" in text, text


def _stuck_websocket(port: int):
    """A WebSocket client that completes the handshake and then never reads nor answers a close
    (a browser tab frozen in the background): uvicorn's graceful shutdown waits for it."""
    import base64
    import os
    import socket

    so = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    so.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)
    so.connect(("127.0.0.1", port))
    key = base64.b64encode(os.urandom(16)).decode()
    so.sendall(f"GET /ws HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
               f"Sec-WebSocket-Key: {key}\r\nSec-WebSocket-Version: 13\r\n\r\n".encode())
    return so


@pytest.mark.timeout(120)
def test_the_web_service_stops_within_its_deadline_with_a_browser_that_does_not_close(tmp_path):
    """The web service gave uvicorn 2 s for the connections to close, then joined its thread for up
    to 5 s: with a connected client that does not read while the bus streams to it (its close
    cannot even be sent), 2 s or more, so a stop deadline as short forced the exit (code 70). Its
    stop now takes a share of ``HRI_STOP_DEADLINE``: with a deadline of 2 s it exits with code 0."""
    import re
    import threading

    from hri.transport import connect
    from schemas import Clock, FactFrame
    from schemas.facts import Fact

    p, log = _serve("web", tmp_path, {"HRI_STOP_DEADLINE": "2"})
    clients = []
    bus = None
    streaming = threading.Event()

    def stream() -> None:  # what the dashboard shows: facts and clocks, 50 per second
        facts = [Fact(subject=f"o{i}", predicate="isOn", value="table", model="robot") for i in range(300)]
        t = 0
        while not streaming.is_set():
            bus.publish("world/facts", FactFrame(tick=t, facts=facts), stamp=t * 0.05)
            bus.publish("clock", Clock(tick=t, time=t * 0.05, dt=0.05), stamp=t * 0.05)
            t += 1
            streaming.wait(0.02)

    try:
        deadline = time.monotonic() + 60
        while "web up" not in log.read_text(errors="replace"):
            assert p.poll() is None and time.monotonic() < deadline, log.read_text()
            time.sleep(0.05)
        port = int(re.search(r"127\.0\.0\.1:(\d+)/tablet", log.read_text()).group(1))
        clients = [_stuck_websocket(port) for _ in range(3)]
        while log.read_text(errors="replace").count("connection open") < 3:
            assert p.poll() is None and time.monotonic() < deadline, log.read_text()
            time.sleep(0.05)
        bus = connect("sim", p.settings)
        threading.Thread(target=stream, daemon=True).start()
        time.sleep(3.0)  # the clients' buffers fill up
        p.send_signal(signal.SIGTERM)
        code = p.wait(timeout=30)
    finally:
        streaming.set()
        for c in clients:
            c.close()
        if bus is not None:
            bus.close()
        _end(p)
    text = log.read_text(errors="replace")
    assert code != EXIT_FORCED, "the stop deadline forced the exit: " + text[-2000:]
    assert code == 0 and "web down (shutdown" in text, text[-2000:]
