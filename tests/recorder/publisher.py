"""A stand-in service process for the recorder tests: publishes numbered messages at a fixed rate.

``python tests/recorder/publisher.py ENDPOINT NAME COUNT RATE [TEMPLATE]`` announces liveliness as
NAME, then publishes COUNT label events (or utterances) numbered from ``$START`` (default 0).
"""

import os
import sys
import time

from hri.bus import ZenohBus
from hri.settings import load
from schemas.enums import EventKind
from schemas.perception import PerceptionEvent
from schemas.speech import Utterance


def main(endpoint: str, name: str, count: int, rate: float, template: str = "perception/events") -> None:
    s = load(connect=[endpoint], listen=[endpoint])
    start = int(os.environ.get("START", "0"))
    with ZenohBus(name, s) as bus:
        bus.announce()
        time.sleep(float(os.environ.get("WARMUP", "0.5")))
        t0 = time.monotonic()
        for i in range(start, start + count):
            if template == "speech":
                bus.publish("speech", Utterance(text=f"{name} {i}"), stamp=i * 0.01)
            else:
                bus.publish("perception/events", PerceptionEvent(kind=EventKind.LABEL, label=f"{name}_{i}"),
                            stamp=i * 0.01)
            delay = t0 + (i - start + 1) / rate - time.monotonic()
            if delay > 0:
                time.sleep(delay)
        time.sleep(float(os.environ.get("LINGER", "0.5")))


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2], int(sys.argv[3]), float(sys.argv[4]), *sys.argv[5:])
