"""`hri bench intentions --quick` end to end through the CLI: every metric, finite, against a fair
baseline (the kept pgmpy engine for updates, pinned figures for the growth metrics), and the IG
update agreeing with pgmpy's variable elimination (speed is measured, not tested)."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from hri.bench import intentions as bench

ROOT = Path(__file__).resolve().parents[2]
METRICS = {"ig_build_ms", "ig_update_ms", "ig_update_target_ratio", "ig_update_max_abs_diff", "mdp_solve_ms",
           "mdp_states"}


def test_quick_run_through_the_cli_reports_every_metric(tmp_path):
    out = tmp_path / "bench.json"
    proc = subprocess.run([sys.executable, "-m", "hri.cli", "bench", "intentions", "--quick", "--output", str(out)],
                          cwd=ROOT, capture_output=True, text=True, timeout=280)
    assert proc.returncode == 0, proc.stderr
    doc = json.loads(proc.stdout)
    assert doc == json.loads(out.read_text())
    assert doc["suite"] == "intentions"
    results = doc["results"]
    assert {r["metric"] for r in results} == METRICS
    for r in results:
        assert math.isfinite(r["value"]) and r["value"] >= 0, r
        assert r["baseline"] is not None and r["baseline"] > 0 and math.isfinite(r["ratio"]), r

    grid = [r for r in results if r["metric"] == "ig_update_ms" and "scenario" not in r["params"]]
    cells = {(r["params"]["intentions"], r["params"]["actions"]) for r in grid}
    assert cells == {(n, a) for n in bench.QUICK_INTENTIONS for a in bench.QUICK_ACTIONS}
    builds = {(r["params"]["intentions"], r["params"]["actions"]): r for r in results if r["metric"] == "ig_build_ms"}
    assert set(builds) == cells
    smallest = builds[(min(bench.QUICK_INTENTIONS), min(bench.QUICK_ACTIONS))]
    assert smallest["params"]["n"] >= 3 and smallest["params"]["growth"] == pytest.approx(1.0)
    for (n, a), r in builds.items():  # growth is named as such; the ratio is against a fixed figure
        assert r["baseline"] == pytest.approx(bench.PINNED.values[("ig_build_ms", n, a)], rel=1e-6)
        assert r["params"]["reference"] == {"kind": "pinned", "value": bench.PINNED.values[("ig_build_ms", n, a)],
                                            "machine": bench.PINNED.machine, "measured": bench.PINNED.measured}
        assert r["params"]["growth"] == pytest.approx(r["value"] / smallest["value"], rel=1e-2, abs=1e-3)
    for r in grid + [r for r in results if r["metric"] == "ig_update_ms" and r["params"].get("scenario") == "cookie"]:
        assert r["params"]["max_abs_diff"] < 1e-9 and r["params"]["n"] >= 3
        assert r["params"]["baseline"] == "pgmpy VariableElimination kept per graph (graph.query_pgmpy)"
        assert r["params"]["rebuilt_engine_n"] == min(bench.REBUILT_TICKS, r["params"]["n"])
        assert r["params"]["rebuilt_engine_ms"] > 0
    (cookie,) = [r for r in results if r["metric"] == "ig_update_ms" and r["params"].get("scenario") == "cookie"]
    assert cookie["params"]["intentions"] == 4 and cookie["params"]["actions"] > 2
    (target,) = [r for r in results if r["metric"] == "ig_update_target_ratio"]
    assert target["value"] == pytest.approx(cookie["value"] / 5.0, rel=1e-3, abs=1e-4)
    (diff,) = [r for r in results if r["metric"] == "ig_update_max_abs_diff"]
    assert diff["params"]["max_abs_diff"] < 1e-9 and diff["value"] < 1.0

    solves = [r for r in results if r["metric"] == "mdp_solve_ms"]
    switches = sorted((r for r in solves if r["params"]["domain"] == "switches"),
                      key=lambda r: r["params"]["state_variables"])
    assert [r["params"]["state_variables"] for r in switches] == list(bench.QUICK_SWITCHES)
    assert [r["params"]["states"] for r in switches] == [2 ** k for k in bench.QUICK_SWITCHES]
    assert switches[0]["params"]["growth"] == pytest.approx(1.0)
    for r in switches:
        k = r["params"]["state_variables"]
        assert r["baseline"] == pytest.approx(bench.PINNED.values[("mdp_solve_ms", "switches", k)], rel=1e-6)
    # the household MDP has its own growth base and reference, not the two-switch domain's
    (house,) = [r for r in solves if r["params"]["domain"] == "household" and r["params"]["model"] == "exact"]
    assert house["params"]["states"] > 10 and house["params"]["growth"] == pytest.approx(1.0)
    assert house["params"]["growth_vs"].startswith("household")
    assert house["baseline"] == pytest.approx(bench.PINNED.values[("mdp_solve_ms", "household", 0)], rel=1e-6)
    # the abstraction of the same household: the same value, its own states and solve time
    (abst,) = [r for r in solves if r["params"]["domain"] == "household" and r["params"]["model"] == "abstracted"]
    assert abst["params"]["value"] == pytest.approx(house["params"]["value"], abs=1e-9) and abst["params"]["value"] > 0
    assert abst["value"] > 0 and abst["params"]["first_answer_ms"] > 0 and abst["params"]["models"] >= 1
    states = {r["params"]["model"]: r["value"] for r in results if r["metric"] == "mdp_states"}
    assert states == {"exact": house["params"]["states"], "abstracted": abst["params"]["states"]}


def test_an_exact_household_past_the_budget_is_reported_truncated(monkeypatch):
    """A space that passes the bench's budget has a lower bound of states and no exact solve."""
    monkeypatch.setattr(bench, "EXACT_BUDGET", 300)
    ms, params = bench.measure_household(1, reps=3, budget_s=0.1)
    assert math.isnan(ms) and params["truncated"] and params["lower_bound"]
    assert params["states"] >= 300 and params["model"] == "exact"


def test_the_comparison_catches_a_wrong_posterior():
    """The agreement check is not vacuous: a perturbed posterior or a missing action is caught."""
    graph = bench.build_graph(*bench.synthetic_nodes(3, 4))
    rng = np.random.default_rng(1)
    ctx, obs = bench.random_evidence(graph, rng)
    assert set(obs) == {(a.id, k) for a in graph.actions for k in a.observations}
    post = graph.query(ctx, obs)
    factors = bench.rebuilt_query(graph, ctx, obs)
    kept = graph.query_pgmpy(ctx, obs)
    assert bench.max_abs_diff(post, factors) < 1e-9 and bench.posterior_diff(post, kept) < 1e-9
    post.intentions["i0"] += 1e-6
    assert bench.max_abs_diff(post, factors) == pytest.approx(1e-6, rel=1e-3)
    assert bench.posterior_diff(post, kept) == pytest.approx(1e-6, rel=1e-3)
    del post.actions["a1"]
    assert bench.max_abs_diff(post, factors) == math.inf and bench.posterior_diff(post, kept) == math.inf


def test_switches_mdp_has_every_subset_of_switches_as_a_state():
    ms, params = bench.measure_switches(3, reps=3, budget_s=0.1)
    assert params["state_variables"] == 3 and params["states"] == 8 and params["actions"] == 6
    assert not params["truncated"] and ms > 0
