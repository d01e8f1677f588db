"""The cases of ``hri chaos`` and how each is judged (issue 18.4, 18.5, 18.8; docs/reliability.md).

A case runs a scenario with every service while faults are injected at given ticks, then reports:

* the scenario's expectations (passed / total) and the run's problems other than the injected
  fault's own (a killed process's exit is expected; anything else fails the case);
* **what was lost**, compared with a clean run of the same scenario (the baseline, run first):
  per key, the messages of the baseline missing from the faulty run and the messages it has that
  the baseline has not, by body and stamp, duplicates of a re-publication counted once. In
  lockstep a rejoin that loses nothing gives 0 / 0: the outputs are those of a run without fault;
* the messages lost on the wire after routes converged (``seq`` gaps, :mod:`hri.loss`) per
  source and key, and those re-published by the rejoin;
* the fault's own figures (reconnect times, session lost or not, recorder gap).
"""

from __future__ import annotations

import json
import signal
import time
from collections import Counter
from dataclasses import asdict, dataclass, field
from pathlib import Path

from .. import dataflow
from .faults import InputLoad, KillService, LinkFault, RecorderLoad, RestartRouter, StopService

STOP_LIMIT = 5.0
"""Seconds a process may take to exit after SIGTERM, busy or not (docs/reliability.md, Shutdown):
well inside the runner's and the launcher's 20 s grace, and a shutdown has only bounded steps."""

KILL_PROBLEM = r"^\[{name}\] exited with code -9 \(SIGKILL\) during the run at tick \d+; restarted \(1\)$"


@dataclass
class CaseResult:
    case: str
    mode: str
    scenario: str
    fault: str
    finished: bool = False
    passed: int = 0
    total: int = 0
    failed_expectations: list[str] = field(default_factory=list)
    problems: list[str] = field(default_factory=list)
    """Problems of the run other than the fault's expected ones."""
    expected_problems: list[str] = field(default_factory=list)
    lost_vs_baseline: dict = field(default_factory=dict)
    wire_loss: dict = field(default_factory=dict)
    republished: int = 0
    figures: dict = field(default_factory=dict)
    wall_time: float = 0.0
    error: str = ""

    @property
    def ok(self) -> bool:
        stops = self.figures.get("stop_s", {})
        stopped = not self.figures.get("stop_bad_exit") and all(v is not None and v <= STOP_LIMIT for v in stops.values())
        return self.finished and not self.error and not self.problems and self.passed == self.total and stopped

    def as_dict(self) -> dict:
        return {**asdict(self), "ok": self.ok}

    def happened(self) -> str:
        return "; ".join(f"{k}: {v}" for k, v in self.figures.items() if k in _SHOWN) or "-"

    def lost(self) -> str:
        d = self.lost_vs_baseline
        if not d:
            return "not compared"
        if not d.get("missing") and not d.get("extra"):
            return "nothing (outputs equal the clean run's)"
        keys = ", ".join(f"{k} -{v['missing']}/+{v['extra']}" for k, v in sorted(d["keys"].items())[:4])
        return f"{d['missing']} missing, {d['extra']} different ({keys})"


_SHOWN = ("rejoins", "reconnect_max_s", "new_subscriber_receives_s", "db_answers", "db_empty_answers",
          "session_lost", "back_after_link_s", "recorder_gap_s", "recorder_missing", "files", "check", "check_before_kill",
          "restarts", "stop_s", "stop_bad_exit")


def _bodies(records, since: float | None = None) -> dict[str, Counter]:
    out: dict[str, Counter] = {}
    for r in records:
        if r.template in ("diagnostics/{service}", "sync/ack/{service}", "clock", "guide/status"):
            continue
        if since is not None and r.stamp > since:
            continue
        key = r.template.format(**r.params) if r.params else r.template
        body = json.dumps(r.message.body(), sort_keys=True)
        out.setdefault(key, Counter())[(round(r.stamp, 6), body)] += 1
    return out


def compare(baseline, records, until: float | None = None) -> dict:
    """Messages of the baseline missing from ``records`` and extra ones, per key (bodies and stamps)."""
    a, b = _bodies(baseline, until), _bodies(records, until)
    keys = {}
    missing = extra = 0
    for k in sorted(set(a) | set(b)):
        m = sum((a.get(k, Counter()) - b.get(k, Counter())).values())
        e = sum((b.get(k, Counter()) - a.get(k, Counter())).values())
        if m or e:
            keys[k] = {"missing": m, "extra": e, "baseline": sum(a.get(k, Counter()).values())}
        missing += m
        extra += e
    return {"missing": missing, "extra": extra, "keys": keys, "compared": sum(sum(c.values()) for c in a.values())}


@dataclass
class Case:
    """One chaos case: what to run and which faults at which ticks."""

    name: str
    mode: str = "lockstep"  # or "up"
    faults: list = field(default_factory=list)
    allowed: list[str] = field(default_factory=list)
    """Regular expressions of problems the fault itself causes."""
    run_kw: dict = field(default_factory=dict)
    compare: bool = True
    proxy: object = None
    record: bool = False
    check: bool = False
    """Also run ``hri replay --check`` on the recording (whole, and up to the fault)."""


def barrier() -> list[str]:
    return [s.name for s in dataflow.SERVICES if s.barrier]


def build(name: str, tick: int) -> Case:
    """The case called ``name`` with its fault at ``tick`` (see :data:`CASES`)."""
    import re as _re

    parts = name.split(":")
    mode = "up" if parts[0] == "up" else "lockstep"
    if mode == "up":
        parts = parts[1:]
    kind = parts[0]
    if kind == "baseline":  # no fault (under hri up: what real time alone gives on this machine)
        return Case(name, mode, [], compare=mode == "lockstep")
    if kind == "kill":
        svc = parts[1]
        return Case(name, mode, [KillService(tick=tick, name=svc)],
                    allowed=[KILL_PROBLEM.format(name=_re.escape(svc)), rf"\[up\] {svc} exited with code -9"],
                    check=mode == "lockstep" and svc == "belief_management", record=mode == "lockstep" and svc == "belief_management")
    if kind == "router":
        return Case(name, mode, [RestartRouter(tick=tick, down=1.0)], allowed=[r"\[up\] router exited with code -9"])
    if kind in ("stall", "cut"):
        seconds = {"short": 3.0, "long": 15.0}[parts[1]]
        through = ("belief_management",)
        return Case(name, mode, [LinkFault(tick=tick, mode=kind, seconds=seconds, through=through)],
                    run_kw={"through": through})
    if kind == "recorder":
        load = RecorderLoad(tick=tick, rate=2000.0, seconds=8.0)
        kill = KillService(tick=tick + 20, name="recorder")
        return Case(name, mode, [load, kill], allowed=[KILL_PROBLEM.format(name="recorder"), r"\[up\] recorder exited with code -9"],
                    record=True, compare=False)
    if kind == "stop":  # SIGTERM at a busy moment: every barrier service and the recorder, under input load
        names = barrier() + ["recorder"]
        load = InputLoad(tick=max(0, tick - 10), services=tuple(barrier()), rate=1500.0, seconds=15.0)
        stop_re = "|".join(_re.escape(n) for n in names)
        return Case(name, mode, [load] + [StopService(tick=tick, name=n) for n in names],
                    allowed=[rf"^\[({stop_re})\] exited with code 0 during the run at tick \d+; restarted \(1\)$",
                             r"^\d+ invalid message\(s\) on the bus: "],  # (the load's own, seen by the runner)
                    record=True, compare=False)
    if kind == "two-hosts":
        half = barrier()[1::2]
        return Case(name, mode, [], run_kw={"routers": 2, "placement": {s: 1 for s in half}}, record=True, check=True)
    raise ValueError(f"unknown chaos case '{name}'; known: {', '.join(CASES)}")


CASES = (
    [f"kill:{s}" for s in barrier()]
    + ["router", "stall:short", "stall:long", "cut:short", "cut:long", "recorder", "stop", "two-hosts"]
    + ["up:baseline"]
    + [f"up:kill:{s}" for s in ("situation_assessment", "belief_management", "intention_recognition", "goal_management")]
    + ["up:router", "up:recorder"]
)
"""Every case ``hri chaos`` runs by default (``hri chaos --list``)."""

CI_CASES = ("kill:belief_management", "kill:situation_assessment", "router", "stall:long")
"""The few cases the slow pytest suite runs (tests/reliability/test_chaos.py)."""


def _recorder_gap(path: Path, load: RecorderLoad, kill: KillService) -> dict:
    """What a recorder killed under load lost: messages of the load missing from the files, and
    the longest stretch of wall time without any of them recorded."""
    from ..recording.reader import Recording

    files = sorted(path.parent.glob(f"{path.stem}*{path.suffix}"))
    seqs: dict[int, int] = {}
    for f in files:
        try:
            rec = Recording(f)
        except Exception:
            continue
        for m in rec.messages():
            if not m.key.endswith("/" + load.key):
                continue
            h = m.header
            if h.get("source") == load.result.get("source"):
                seqs.setdefault(int(h.get("seq", -1)), m.log_time)
    sent = int(load.result.get("sent", 0))
    got = sorted(t for s, t in seqs.items() if 0 <= s < sent)
    gaps = [(b - a) / 1e9 for a, b in zip(got, got[1:])]
    return {"files": [f.name for f in files], "recorder_sent": sent, "recorder_recorded": len(got),
            "recorder_missing": sent - len(got), "recorder_gap_s": round(max(gaps), 3) if gaps else None,
            "recorder_rate": load.result.get("rate")}


def run_case(case: Case, scenario: str, out_dir: Path, baseline=None, say=print) -> CaseResult:
    """Run one case and judge it (see the module docstring)."""
    from ..scenario_runner import run_scenario

    out_dir.mkdir(parents=True, exist_ok=True)
    res = CaseResult(case.name, case.mode, scenario, ", ".join(
        f"{f.label} at tick {f.tick}" for f in case.faults) or "none")
    t0 = time.monotonic()
    record = out_dir / "run.mcap" if case.record else None
    proxy = None
    try:
        if case.mode == "up":
            from .up import run_up

            report, _live = run_up(scenario, faults=case.faults, log_dir=out_dir / "logs", record=record)
        else:
            kw = dict(case.run_kw)
            through = kw.pop("through", ())
            if through:
                proxy = _ProxyLater()
                kw["connect"] = {n: proxy for n in through}
                for f in case.faults:
                    if isinstance(f, LinkFault):
                        f.proxy = proxy
            report = run_scenario(scenario, faults=case.faults, log_dir=out_dir / "logs", record=record,
                                  report_path=out_dir / "report.json", **kw)
        for f in case.faults:
            f.done(120)
    finally:
        if proxy is not None:
            proxy.close()
    res.finished = report.finished
    res.error = report.error
    res.passed = report.passed
    res.total = len(report.results)
    res.failed_expectations = [r.line() for r in report.results if not r.ok]
    import re

    for p in report.problems:
        (res.expected_problems if any(re.search(a, p) for a in case.allowed) else res.problems).append(p)
    res.wire_loss = {"lost": report.loss.get("lost", 0), "by_source": {
        s: d["lost"] for s, d in report.loss.get("by_source", {}).items() if d["lost"]},
        "streams": report.loss.get("lossy_streams", [])[:10], "received": report.loss.get("received", 0)}
    res.republished = sum(report.duplicates.values())
    rejoins = [e for e in report.events if e.get("what") == "restarted"]
    if report.restarts:
        res.figures["restarts"] = {n: len(v) for n, v in report.restarts.items()}
    sim_log = Path(report.logs.get("sim", "")) if report.logs.get("sim") else None
    if sim_log and sim_log.exists():
        lines = [ln.split("sim: ", 1)[-1] for ln in sim_log.read_text(errors="replace").splitlines()
                 if "paused until back" in ln or "re-sent (resync)" in ln]
        if lines:
            res.figures["rejoins"] = lines[:6]
    del rejoins
    for f in case.faults:
        if f.result.get("error"):  # a fault that could not be injected: the case did not test what it says
            res.problems.append(f"fault '{f.label}' failed: {f.result['error']}")
        if isinstance(f, StopService):  # one figure per process: seconds from SIGTERM to exit, exit code
            res.figures.setdefault("stop_s", {})[f.name] = f.result.get("stop_s")
            if f.result.get("code") != 0:
                res.figures.setdefault("stop_bad_exit", {})[f.name] = f.result.get("code")
            continue
        res.figures.update({k: v for k, v in f.result.items() if k not in ("start", "source")})
    kill = next((f for f in case.faults if isinstance(f, KillService)), None)
    load = next((f for f in case.faults if isinstance(f, RecorderLoad)), None)
    if load is not None and kill is not None and record is not None:
        res.figures.update(_recorder_gap(record, load, kill))
    if case.compare and baseline is not None and case.mode == "lockstep":
        res.lost_vs_baseline = compare(baseline.records, report.records)
    if case.check and record is not None and record.exists():
        res.figures.update(_check(record, report, out_dir, say))
    res.wall_time = round(time.monotonic() - t0, 1)
    return res


class _ProxyLater:
    """A proxy whose target is known only once the runner has chosen its router's port: the
    runner asks for ``connect[name]`` as a string after starting the routers."""

    def __init__(self) -> None:
        self.proxy = None

    def bind(self, target: str):
        from .proxy import Proxy

        if self.proxy is None:
            host, port = target.split("/", 1)[1].rsplit(":", 1)
            self.proxy = Proxy((host, int(port)))
        return self.proxy.endpoint

    def stall(self, seconds: float) -> None:
        self.proxy.stall(seconds)

    def cut(self, seconds: float) -> None:
        self.proxy.cut(seconds)

    def close(self) -> None:
        if self.proxy is not None:
            self.proxy.close()


def _check(record: Path, report, out_dir: Path, say) -> dict:
    """``hri replay --check`` of the run: whole, and (after a fault) up to the tick before it."""
    from ..recording.check import run_check
    from ..recording.selection import Window

    out = {}
    fault_t = None
    for e in report.events:
        if e.get("what") in ("signal", "router killed", "link stall", "link cut") and e.get("tick") is not None:
            fault_t = e["tick"] * 0.05
            break
    quiet = lambda _msg: None  # noqa: E731

    def verdict(r) -> str:
        c = r.comparison
        same = sum(k.same for k in c.keys.values())
        if c.ok:
            return f"identical ({same} messages)"
        first = c.first
        return (f"different: {len(c.differences)} of {sum(k.recorded for k in c.keys.values())} messages, first "
                f"{first.key.split('/', 1)[-1]} at t={first.stamp:.2f}s")

    r = run_check(record, ack_timeout=120.0, log_dir=out_dir / "check", say=quiet)
    out["check"] = verdict(r)
    if fault_t is not None:
        end = max(0.0, fault_t - 0.05)
        r2 = run_check(record, ack_timeout=120.0, log_dir=out_dir / "check-before", say=quiet, window=Window(None, end))
        out["check_before_kill"] = verdict(r2) + f" (compared up to t={end:.2f}s)"
    return out


def render(results: list[CaseResult]) -> str:
    """The reliability table (markdown): fault, what happened, what was lost."""
    rows = ["| case | fault | expectations | what happened | what was lost | wire loss (seq gaps) |",
            "| --- | --- | --- | --- | --- | --- |"]
    for r in results:
        exp = f"{r.passed}/{r.total}" + ("" if r.ok else " FAIL" + (f": {r.error}" if r.error else "")
                                         + (f" ({len(r.problems)} problem(s))" if r.problems else ""))
        wl = r.wire_loss.get("lost", 0)
        wire = f"{wl} ({', '.join(f'{s} {n}' for s, n in r.wire_loss.get('by_source', {}).items())})" if wl else "0"
        if r.republished:
            wire += f"; {r.republished} re-published"
        rows.append(f"| {r.case} | {r.fault} | {exp} | {r.happened()} | {r.lost()} | {wire} |")
    return "\n".join(rows)


__all__ = ["CASES", "CI_CASES", "Case", "CaseResult", "build", "compare", "render", "run_case"]
