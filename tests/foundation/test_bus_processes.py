"""The typed bus between separate processes through a real router on a free loopback port."""

from __future__ import annotations

from hri.router import wait_until  # noqa: F401 (also used by importers of this module)
import subprocess
import sys
import threading
import time

import pytest

from schemas import BeliefModel, Diagnostic, Fact

pytestmark = [pytest.mark.integration, pytest.mark.slow]

PUBLISHER = r"""
import sys, time
from hri.settings import load
from hri.bus import ZenohBus
from schemas import BeliefModel, Fact
s = load(connect=[sys.argv[1]], listen=[sys.argv[1]])
with ZenohBus("publisher", s) as bus:
    bus.announce()
    time.sleep(1.0)
    for i in range(5):
        bus.publish("beliefs/{agent}", BeliefModel(agent="sally", facts=[
            Fact(subject="ball", predicate="isIn", value="basket", model="sally", since=float(i))]),
            stamp=float(i), agent="sally")
    time.sleep(1.0)
"""


def test_typed_round_trip_between_two_processes(router, bus_of):
    sub = bus_of("subscriber")
    got: list[BeliefModel] = []
    sub.subscribe("beliefs/{agent}", lambda m, w: got.append(m), agent="sally")
    proc = subprocess.run([sys.executable, "-c", PUBLISHER, router.endpoint], capture_output=True, timeout=60)
    assert proc.returncode == 0, proc.stderr.decode()
    assert wait_until(lambda: len(got) == 5)
    assert [m.header.seq for m in got] == [0, 1, 2, 3, 4]
    assert all(m.header.source == "publisher" and m.header.schema_name == "BeliefModel" for m in got)
    assert got[-1].facts[0] == Fact(subject="ball", predicate="isIn", value="basket", model="sally", since=4.0)


def test_invalid_payload_gives_a_diagnostic_and_the_service_keeps_running(router, bus_of):
    svc = router.service("goal_management")
    probe = bus_of("probe")
    router.wait_alive(probe, {"goal_management"})
    diags: list[Diagnostic] = []
    probe.subscribe("diagnostics/{service}", lambda m, w: diags.append(m), service="goal_management")
    time.sleep(0.5)
    probe.publish_raw("hri/intentions/greg", b'{"header": {"schema": "x"}, "human": 3}')
    probe.publish_raw("hri/intentions/greg", b"\xff\xfe garbage")
    assert wait_until(lambda: len(diags) >= 2), svc.output()
    assert "IntentionEstimate" in diags[0].reason and diags[0].key == "hri/intentions/greg"
    assert diags[1].counts["dropped"] == 2
    assert svc.popen.poll() is None, "the service died on bad input"
    assert "goal_management" in probe.alive_services()


def test_queryable_answers_and_errors_cross_processes(router, bus_of):
    from hri.bus import QueryError
    from schemas import DbReply

    server, client = bus_of("server"), bus_of("client")

    def handle(req):
        if req.parameters.get("agent") == "nobody":
            raise QueryError("unknown agent 'nobody'")
        return DbReply(query="agents", agents=["robot", "sally"])

    server.queryable("db/**", handle)
    time.sleep(0.5)
    ok = client.get("db/agents")
    assert ok and ok[0].ok and ok[0].message.agents == ["robot", "sally"]
    err = client.get("db/agents?agent=nobody")
    assert err and not err[0].ok and "unknown agent 'nobody'" in err[0].error


def test_slow_handler_does_not_block_zenoh(router, bus_of):
    """Messages keep arriving (queued) while a handler sleeps; none is lost."""
    pub, sub = bus_of("pub"), bus_of("sub")
    seen = []
    release = threading.Event()

    def slow(m, w):
        if not seen:
            release.wait(5)
        seen.append(m.header.seq)

    sub.subscribe("speech", slow)
    time.sleep(0.5)
    from schemas import Utterance

    for i in range(200):
        pub.publish("speech", Utterance(text=f"hello {i}"))
    time.sleep(0.5)
    release.set()
    assert wait_until(lambda: len(seen) == 200)
    assert seen == list(range(200))
