"""Every scenario file of sim/scenarios/ runs through the same machinery as `hri scenario run`.

One router serves every run (each run has its own namespace); the services are the real ones,
as separate processes in lockstep. A scenario passes only when every expectation holds, except
the expectations listed in KNOWN_FAILING: those are evaluated too and must still FAIL (strict),
so a fix shows up as a test failure asking to remove the entry, and a listed gap can never hide
a regression of the other expectations. `hri scenario run` itself knows nothing of this table and
exits non-zero for these scenarios.

Service problems fail a scenario too (`Report.problems`: error diagnostics, dropped acks, invalid
messages, ERROR lines in a service log, a service that did not exit through the runner's stop with
code 0), except those the scenario file lists in `allowed_problems` with a reason; an allowance
that no problem matched fails as stale, like a fixed KNOWN_FAILING entry.
"""

from __future__ import annotations

import pytest

from hri.router import free_port, wait_for_port
from hri.scenario_runner import run_scenario
from sim.loader import list_scenarios

pytestmark = [pytest.mark.slow, pytest.mark.integration]

KNOWN_FAILING: dict[str, dict[str, str]] = {
    # scenario -> {expectation name: why it fails today}; see the issue notes and docs/intentions.md.
    "brackets_interrupted": {
        name: "back from his drink, Greg's hand at rest between two strokes of his clean on surface2 lets "
              "ReadManual (one move, to the shelf) outweigh the plan intentions (4.1 on MAMDP costs spreads "
              "their weight): abandoned, the robot replans without him, and bracket2 in his hand is a dead "
              "end for it (docs/mamdp.md)"
        for name in ("the goal is achieved: all three brackets assembled (9.6)",
                     "a short interruption is tolerated: nothing was replanned (re-issues of the policy only)")},
}


@pytest.fixture(scope="module")
def shared_router(tmp_path_factory):
    import os
    import signal
    import subprocess
    import sys

    from hri.settings import load

    port = free_port()
    endpoint = f"tcp/127.0.0.1:{port}"
    s = load(connect=[endpoint], listen=[endpoint])
    log = open(tmp_path_factory.mktemp("router") / "router.log", "wb")
    p = subprocess.Popen([sys.executable, "-m", "hri.cli", "router"], env={**os.environ, **s.child_env()},
                         stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
    assert wait_for_port(endpoint, timeout=15)
    yield endpoint
    os.killpg(p.pid, signal.SIGTERM)
    p.wait(timeout=10)
    log.close()


@pytest.mark.timeout(900)
@pytest.mark.parametrize("name", list_scenarios())
def test_scenario(name, shared_router, tmp_path):
    report = run_scenario(name, router=shared_router, log_dir=tmp_path, report_path=tmp_path / "report.json",
                          timeout=840)
    lines = "\n".join(report.problem_lines()[:20] + report.lines())
    assert report.finished and not report.error, lines
    assert not report.unexpected_problems, f"service problems the scenario does not allow:\n{lines}"
    assert not report.unused_allowances, f"allowed_problems that did not occur, remove them: {report.unused_allowances}"
    known = KNOWN_FAILING.get(name, {})
    names = {r.name for r in report.results}
    assert set(known) <= names, f"KNOWN_FAILING names expectations that do not exist: {set(known) - names}"
    unexpected = [r.line() for r in report.results if not r.ok and r.name not in known]
    fixed = [r.name for r in report.results if r.ok and r.name in known]
    assert not unexpected, f"{report.summary()}\n{lines}"
    assert not fixed, f"now passing, remove from KNOWN_FAILING: {fixed}"
