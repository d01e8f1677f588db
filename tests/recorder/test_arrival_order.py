"""The ordering a replay relies on: one session's messages reach a bus's handlers in publish order.

zenoh-python alone does not keep that order between two subscribers of one session (a small
message overtakes a larger one published before it); the bus dispatches all typed
subscriptions from one Zenoh subscriber to keep it. Without that, lockstep acks could overtake
the data they vouch for, and ``hri replay --check`` found services publishing different outputs.
"""

from __future__ import annotations

import subprocess
import sys
import time

import pytest

from ._drive import wait_until

pytestmark = [pytest.mark.integration, pytest.mark.slow, pytest.mark.timeout(120)]

PUBLISHER = r"""
import sys, time
from hri.settings import load
from hri.bus import ZenohBus
from schemas.facts import Fact, FactFrame
from schemas.speech import Utterance
s = load(connect=[sys.argv[1]], listen=[sys.argv[1]])
facts = [Fact(subject=f"object_{i:03d}", predicate="isOn", value="table", model="robot", since=0.0) for i in range(120)]
with ZenohBus("sim", s) as bus:
    time.sleep(1.0)
    for i in range(300):
        bus.publish("world/facts", FactFrame(tick=i, facts=facts), stamp=i * 0.05)
        bus.publish("speech", Utterance(text=f"after {i}"), stamp=i * 0.05)
        time.sleep(0.003)
    time.sleep(1.0)
"""


def test_a_small_message_never_overtakes_a_large_one_published_before_it(router, bus_of):
    bus = bus_of("listener")
    order: list[tuple[str, int]] = []
    bus.subscribe("world/facts", lambda m, w: order.append(("facts", m.tick)))
    bus.subscribe("speech", lambda m, w: order.append(("speech", int(m.text.split()[1]))))
    time.sleep(0.5)
    proc = subprocess.run([sys.executable, "-c", PUBLISHER, router.endpoint], capture_output=True, timeout=90)
    assert proc.returncode == 0, proc.stderr.decode()
    assert wait_until(lambda: len(order) == 600, timeout=20), len(order)
    assert order == [x for i in range(300) for x in (("facts", i), ("speech", i))]
