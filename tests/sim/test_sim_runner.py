"""The scenario runner and its expectation evaluators."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from hri.expectations import Outcome, Record, Run, evaluate
from schemas.actions import DetectedAction
from schemas.facts import BeliefModel, Fact
from schemas.intentions import IntentionEstimate
from schemas.scenario import Expectation
from schemas.speech import Utterance

ROOT = Path(__file__).resolve().parents[2]


def belief(agent, t, *facts):
    return Record("beliefs/{agent}", {"agent": agent}, t,
                  BeliefModel(agent=agent, facts=[Fact(subject=s, predicate=p, value=v, model=agent) for s, p, v in facts]))


RUN = Run(records=[
    belief("sally", 1.0, ("ball", "isIn", "basket")),
    belief("sally", 5.0, ("ball", "isIn", "box")),
    Record("intentions/{human}", {"human": "greg"}, 2.0,
           IntentionEstimate(human="greg", belief_source="human", intentions={"drink_water": 0.9, "reorder_table": 0.1})),
    Record("actions/detected", {}, 3.0, DetectedAction(action_id="a", agent="greg", action="take", target="bottle")),
    Record("speech", {}, 4.0, Utterance(text="The bottle is empty")),
], labels={"t_question": 2.5, "late": 4.5}, end=6.0)


def ev(**kw):
    return evaluate(Expectation(**kw), RUN)


def test_belief_at_label_end_and_time():
    assert ev(at="t_question", belief={"agent": "sally", "fact": ["ball", "isIn", "basket"]}).ok
    assert not ev(at="end", belief={"agent": "sally", "fact": ["ball", "isIn", "basket"]}).ok
    assert ev(at="end", belief={"agent": "sally", "fact": ["ball", "isIn", "basket"], "not": True}).ok
    assert ev(at=5.5, belief={"agent": "sally", "fact": ["ball", "isIn", "box"]}).ok
    r = ev(at=0.5, belief={"agent": "sally", "fact": ["ball", "isIn", "basket"]})
    assert r.outcome is Outcome.FAILED and "no beliefs" in r.detail


def test_within_after_label():
    assert ev(within=3.0, belief={"agent": "sally", "fact": ["ball", "isIn", "box"]}).outcome is Outcome.FAILED
    assert ev(within=3.0, after="t_question", belief={"agent": "sally", "fact": ["ball", "isIn", "box"]}).ok
    assert ev(within=1.0, action_detected={"agent": "greg", "action": "take", "target": "bottle"}).outcome is Outcome.FAILED
    assert ev(within=3.0, action_detected={"agent": "greg", "action": "take", "target": "bottle"}).ok
    assert not ev(within=3.0, action_detected={"agent": "greg", "action": "take", "target": "glass"}).ok


def test_intention_and_utterance():
    assert ev(at="end", intention={"human": "greg", "most_likely": "drink_water"}).ok
    assert ev(at="end", intention={"human": "greg", "min": {"drink_water": 0.9}}).ok
    assert not ev(at="end", intention={"human": "greg", "min": {"drink_water": 0.95}}).ok
    assert ev(at="end", utterance_contains="bottle is EMPTY").ok
    assert not ev(at="t_question", utterance_contains="empty").ok


def test_missing_layer_is_not_evaluable_and_says_who():
    r = ev(at="end", plan={"state": "executing"})
    assert r.outcome is Outcome.NOT_EVALUABLE and not r.ok
    assert "plans/current" in r.detail and "plan_management" in r.detail
    r = ev(at="end", warning={"human": "greg"})
    assert r.outcome is Outcome.NOT_EVALUABLE


def test_a_label_that_never_happened_fails():
    r = ev(at="nowhere", belief={"agent": "sally", "fact": ["ball", "isIn", "box"]})
    assert r.outcome is Outcome.FAILED and "never happened" in r.detail


@pytest.mark.slow
@pytest.mark.integration
@pytest.mark.timeout(300)
def test_cli_run_with_only_the_sim(tmp_path):
    text = (ROOT / "sim/scenarios/sally_anne.yaml").read_text()
    head = text[: text.index("expect:")]
    (tmp_path / "s.yaml").write_text(head + """expect:
  - within: 50.0
    action_detected: {agent: anne, action: put_in, target: box, ground_truth: true}
  - at: end
    robot: {holding: null, stopped: false}
  - at: t_question
    belief: {agent: sally, fact: [ball, isIn, basket]}
""")
    rep = tmp_path / "report.json"
    out = subprocess.run([sys.executable, "-m", "hri.cli", "scenario", "run", str(tmp_path / "s.yaml"), "--only", "",
                          "--report", str(rep)], cwd=ROOT, capture_output=True, text=True, timeout=280)
    lines = out.stdout.strip().splitlines()
    assert lines[-1] == "2 passed, 1 failed", out.stdout + out.stderr
    assert out.returncode == 1
    assert any(line.startswith("N/A  [2]") and "not evaluable yet" in line for line in lines)
    data = json.loads(rep.read_text())
    assert data["finished"] and data["passed"] == 2 and data["failed"] == 1
    assert data["ticks"] == data["messages"]["clock"] == data["messages"]["perception/entities"] == 1201
    assert data["labels"]["t_question"] > data["labels"]["sally_leaves"]
    assert any(a["action"] == "put_in" and a["target"] == "box" for a in data["actions"])


def test_cli_list_and_check():
    out = subprocess.run([sys.executable, "-m", "hri.cli", "scenario", "list"], cwd=ROOT, capture_output=True,
                         text=True, timeout=60)
    assert "sally_anne" in out.stdout
    out = subprocess.run([sys.executable, "-m", "hri.cli", "scenario", "check", "no_such"], cwd=ROOT,
                         capture_output=True, text=True, timeout=60)
    assert out.returncode == 2 and "no such scenario" in out.stderr
