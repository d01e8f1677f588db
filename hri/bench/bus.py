"""``hri bench bus``: the typed bus against raw zenoh-python, in the same run.

Both sides of each measurement are separate processes, as services are: a publisher (or echo)
process started with the ``spawn`` method, and the measuring process, both connected to a router
running in this process.

* Throughput: the publisher sends N messages as fast as it can (congestion control BLOCK); the
  rate is counted at the subscriber, from the first to the last message. The typed path includes
  JSON encoding with the header, validation against the key's model and the hand-off to the
  worker thread; the raw path is ``Publisher.put`` of the same bytes and a callback that reads them.
* Latency: ping-pong through an echo process; one hop is half a round trip;
  ``typed_latency_added_us_median`` is the typed median hop minus the raw one.
"""

from __future__ import annotations

import multiprocessing as mp
import threading
import time

from schemas import Fact, FactFrame, Utterance

from ..router import free_port
from ..settings import load
from ._common import Result, median, percentile

SIZES = (64, 1024, 65536)


def make_message(kind: str, size: int):
    """A message whose JSON (with header) is about ``size`` bytes (never below the header)."""
    if kind == "utterance":
        base = len(Utterance(text="x").stamped("bench", 0, 0.0).to_json())
        return Utterance(text="x" * max(1, size - base + 1))
    one = Fact(subject="object_000", predicate="isOn", value="table_00", since=1.0)
    n = max(1, size // (len(one.model_dump_json()) + 1))
    return FactFrame(tick=1, facts=[Fact(subject=f"object_{i:03d}", predicate="isOn", value="table_00", since=1.0)
                                    for i in range(n)])


TEMPLATE = {"utterance": "speech", "fact_frame": "world/facts"}


def _publisher(endpoint: str, typed: bool, kind: str, size: int, n: int, ready, go) -> None:
    import zenoh

    from ..bus import ZenohBus, zenoh_config

    settings = load(connect=[endpoint], listen=[endpoint], namespace="bench")
    msg = make_message(kind, size)
    template = TEMPLATE[kind]
    if typed:
        with ZenohBus("bench_pub", settings) as bus:
            bus.publish(template, msg, stamp=0.0)  # declare the publisher before timing
            ready.set()
            go.wait(30)
            for _ in range(n):
                bus.publish(template, msg, stamp=1.0)
            time.sleep(1.0)
        return
    payload = msg.stamped("bench_pub", 0, 1.0).to_json()
    with zenoh.open(zenoh_config(settings)) as s:
        pub = s.declare_publisher(f"bench/{template}", encoding=zenoh.Encoding.APPLICATION_JSON,
                                  congestion_control=zenoh.CongestionControl.BLOCK)
        ready.set()
        go.wait(30)
        for _ in range(n):
            pub.put(payload)
        time.sleep(1.0)


def _echo(endpoint: str, typed: bool, ready) -> None:
    import zenoh

    from schemas import Diagnostic

    from ..bus import ZenohBus, zenoh_config

    settings = load(connect=[endpoint], listen=[endpoint], namespace="bench")
    stop = threading.Event()
    if typed:
        with ZenohBus("bench_echo", settings) as bus:
            bus.subscribe("speech", lambda m, w: bus.publish("diagnostics/{service}",
                                                             Diagnostic(service="bench_echo", reason=m.text),
                                                             service="bench_echo"))
            bus.subscribe("robot/state", lambda m, w: stop.set())
            ready.set()
            stop.wait(120)
        return
    with zenoh.open(zenoh_config(settings)) as s:
        pong = s.declare_publisher("bench/pong", encoding=zenoh.Encoding.APPLICATION_JSON)
        s.declare_subscriber("bench/ping", lambda smp: pong.put(smp.payload.to_bytes()))
        s.declare_subscriber("bench/stop", lambda smp: stop.set())
        ready.set()
        stop.wait(120)


def _throughput(ctx, settings, endpoint: str, typed: bool, kind: str, size: int, n: int) -> float:
    import zenoh

    from ..bus import ZenohBus, zenoh_config

    count = [0]
    first = [0.0]
    last = [0.0]
    done = threading.Event()

    def tick() -> None:
        now = time.perf_counter()
        if count[0] == 0:
            first[0] = now
        count[0] += 1
        last[0] = now
        if count[0] >= n:
            done.set()

    ready, go = ctx.Event(), ctx.Event()
    proc = ctx.Process(target=_publisher, args=(endpoint, typed, kind, size, n, ready, go), daemon=True)
    template = TEMPLATE[kind]
    if typed:
        holder = ZenohBus("bench_sub", settings)
        holder.subscribe(template, lambda m, w: tick())
    else:
        holder = zenoh.open(zenoh_config(settings))
        holder.declare_subscriber(f"bench/{template}", lambda s: (s.payload.to_bytes(), tick()))
    try:
        proc.start()
        ready.wait(60)
        time.sleep(0.3)
        count[0] = 0
        go.set()
        done.wait(120)
    finally:
        proc.join(30)
        holder.close()
    span = last[0] - first[0]
    return (count[0] - 1) / span if span > 0 and count[0] > 1 else 0.0


def _latency(ctx, settings, endpoint: str, typed: bool, msg, m: int) -> list[float]:
    import zenoh

    from schemas import RobotState, Pose

    from ..bus import ZenohBus, zenoh_config

    got = threading.Event()
    ready = ctx.Event()
    proc = ctx.Process(target=_echo, args=(endpoint, typed, ready), daemon=True)
    proc.start()
    ready.wait(60)
    hops: list[float] = []
    if typed:
        bus = ZenohBus("bench_ping", settings)
        bus.subscribe("diagnostics/{service}", lambda mm, w: got.set(), service="bench_echo")
        send = lambda: bus.publish("speech", msg, stamp=1.0)  # noqa: E731
        finish = lambda: bus.publish("robot/state", RobotState(base=Pose(), hand=Pose()))  # noqa: E731
        closer = bus.close
    else:
        s = zenoh.open(zenoh_config(settings))
        s.declare_subscriber("bench/pong", lambda smp: (smp.payload.to_bytes(), got.set()))
        ping = s.declare_publisher("bench/ping", encoding=zenoh.Encoding.APPLICATION_JSON)
        payload = msg.stamped("bench_ping", 0, 1.0).to_json()
        send = lambda: ping.put(payload)  # noqa: E731
        finish = lambda: s.put("bench/stop", b"{}")  # noqa: E731
        closer = s.close
    try:
        time.sleep(0.5)
        for i in range(m + 20):
            got.clear()
            t0 = time.perf_counter()
            send()
            if got.wait(2) and i >= 20:  # the first round trips warm up routes
                hops.append((time.perf_counter() - t0) / 2)
        finish()
    finally:
        proc.join(10)
        if proc.is_alive():
            proc.terminate()
        closer()
    return hops


def run(args) -> list[Result]:
    quick = getattr(args, "quick", False)
    ctx = mp.get_context("spawn")
    port = free_port()
    endpoint = f"tcp/127.0.0.1:{port}"
    settings = load(connect=[endpoint], listen=[endpoint], namespace="bench")
    from ..router import main as router_main

    stop, ready = threading.Event(), threading.Event()
    router = threading.Thread(target=router_main, args=(settings,), kwargs={"stop": stop, "ready": ready}, daemon=True)
    router.start()
    ready.wait(10)
    results: list[Result] = []
    try:
        for size in SIZES:
            n = (1000 if quick else 20000) if size < 65536 else (100 if quick else 2000)
            kinds = ("utterance",) if size == 64 else ("utterance", "fact_frame")
            for kind in kinds:
                msg = make_message(kind, size)
                actual = len(msg.stamped("bench", 0, 1.0).to_json())
                raw = _throughput(ctx, settings, endpoint, False, kind, size, n)
                typed = _throughput(ctx, settings, endpoint, True, kind, size, n)
                p = {"size_bytes": actual, "nominal_size": size, "payload": kind, "messages": n,
                     "typed_msgs_per_s": round(typed, 1), "raw_msgs_per_s": round(raw, 1)}
                results.append(Result("typed_throughput_ratio", typed / raw if raw else 0.0, "ratio", 1.0, p))
            msg = make_message("utterance", size)
            m = 100 if quick else 1000
            raw_l = _latency(ctx, settings, endpoint, False, msg, m)
            typed_l = _latency(ctx, settings, endpoint, True, msg, m)
            pl = {"size_bytes": len(msg.stamped("bench", 0, 1.0).to_json()), "nominal_size": size,
                  "payload": "utterance", "samples": len(typed_l),
                  "typed_median_us": round(median(typed_l) * 1e6, 1), "raw_median_us": round(median(raw_l) * 1e6, 1),
                  "typed_p99_us": round(percentile(typed_l, 0.99) * 1e6, 1),
                  "raw_p99_us": round(percentile(raw_l, 0.99) * 1e6, 1)}
            results.append(Result("typed_latency_added_us_median", (median(typed_l) - median(raw_l)) * 1e6, "us",
                                  0.0, pl))
    finally:
        stop.set()
        router.join(5)
    return results
