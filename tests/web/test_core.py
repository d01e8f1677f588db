"""Pure cores of the web service, without a bus or a browser: context, commands, bridge, security."""

from __future__ import annotations

import json
import logging
from pathlib import Path

import pytest

from hri.bus import FakeBus
from schemas.enums import RobotCommandKind, UiCommandKind
from schemas.facts import BeliefModel, Divergence, Divergences, Fact
from schemas.intentions import IntentionEstimate
from schemas.speech import Utterance
from schemas.ui import UiCommand
from web.bridge import Bridge
from web.commands import Commander
from web.context import GoalError, load_context
from web.security import InsecureBinding, RedactFilter, bearer, check_binding, token_ok

GUIDE = str(Path(__file__).parent / "data" / "guide_lab.yaml")


@pytest.fixture(scope="module")
def sally():
    ctx = load_context("sally_anne")
    assert ctx.error is None, ctx.error
    return ctx


# -- context ------------------------------------------------------------------------------------
def test_goal_options_list_domain_goals_with_world_choices(sally):
    bring = {g["name"]: g for g in sally.goal_options()}["bring"]
    params = {p["name"]: p for p in bring["parameters"]}
    assert "ball" in params["object"]["choices"]
    assert "table" in params["location"]["choices"]
    assert "sally" not in params["object"]["choices"]


@pytest.mark.parametrize("name, params, loc, words", [
    ("fly", {}, ("body", "name"), "unknown goal 'fly'"),
    ("bring", {"object": "ball"}, ("body", "parameters", "location"), "needs parameter 'location'"),
    ("bring", {"object": "unicorn", "location": "table"}, ("body", "parameters", "object"), "'unicorn' is not a known item"),
    ("bring", {"object": "ball", "location": "table", "speed": "fast"}, ("body", "parameters", "speed"), "no parameter 'speed'"),
])
def test_goal_check_names_the_wrong_field(sally, name, params, loc, words):
    with pytest.raises(GoalError) as err:
        sally.check_goal(name, params)
    assert err.value.loc == loc
    assert words in str(err.value)


def test_goal_check_accepts_a_good_goal(sally):
    sally.check_goal("bring", {"object": "ball", "location": "table"})


def test_guide_world_lists_semantic_map_destinations():
    ctx = load_context(GUIDE)
    assert ctx.error is None, ctx.error
    assert [d["id"] for d in ctx.destinations()] == ["lounge_1", "gate_b18", "coffee_shop"]
    ctx.check_goal("guide_to", {"destination": "gate_b18"})
    with pytest.raises(GoalError, match="not a known destination"):
        ctx.check_goal("guide_to", {"destination": "mars"})


def test_broken_scenario_is_reported_not_raised(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: bad\ndomain: household\nworld: nowhere\nduration: -1\n")
    ctx = load_context(str(bad))
    assert ctx.error and "bad.yaml" in ctx.error
    assert ctx.goals() == {} and ctx.destinations() == []
    ctx.check_goal("anything", {})  # no domain: goal management decides


# -- commands -----------------------------------------------------------------------------------
def test_stop_reaches_robot_commands_before_ui_commands():
    bus = FakeBus("web")
    ui, robot = Commander(bus).stop(user="sally")
    keys = [k for k, _ in bus.log if not k.startswith("hri/diagnostics")]
    assert keys == ["hri/robot/commands", "hri/ui/commands"]
    sent = bus.network.messages("robot/commands")[0]
    assert sent.kind is RobotCommandKind.STOP and sent.command_id == robot.command_id
    assert bus.network.messages("ui/commands")[0].kind is UiCommandKind.STOP and ui.user == "sally"


def test_pause_and_answer_are_ui_commands_only():
    bus = FakeBus("web")
    c = Commander(bus)
    c.pause()
    c.answer("q1", "yes", user="anne")
    assert bus.network.messages("robot/commands") == []
    kinds = [m.kind for m in bus.network.messages("ui/commands")]
    assert kinds == [UiCommandKind.PAUSE, UiCommandKind.ANSWER]
    assert bus.network.messages("ui/commands")[1].question_id == "q1"


def test_goal_is_checked_then_published(sally):
    bus = FakeBus("web")
    c = Commander(bus, sally)
    req = c.goal("bring", {"object": "ball", "location": "table"})
    [sent] = bus.network.messages("goals/requests")
    assert sent.goal_id == req.goal_id and sent.parameters == {"object": "ball", "location": "table"}
    assert sent.requester == "tablet"
    with pytest.raises(GoalError):
        c.goal("bring", {"object": "ball"})
    assert len(bus.network.messages("goals/requests")) == 1
    assert c.goal("bring", {"object": "ball", "location": "box_corner"}).goal_id != req.goal_id
    with pytest.raises(GoalError, match="'box' is not a known item"):   # boxes are not carried
        c.goal("bring", {"object": "box", "location": "table"})


# -- bridge -------------------------------------------------------------------------------------
def _stamp(msg, t=1.0, seq=0):
    return msg.stamped("test", seq, t)


def test_bridge_folds_and_fans_out():
    b = Bridge()
    got: list[dict] = []
    b.connect(lambda text: got.append(json.loads(text)))
    assert got[0]["type"] == "snapshot" and got[0]["state"]["beliefs"] == {}
    sally = BeliefModel(agent="sally", facts=[Fact(subject="ball", predicate="isIn", value="basket", model="sally")])
    b.handle("beliefs/{agent}", {"agent": "sally"}, _stamp(sally))
    div = Divergences(agent="sally", items=[Divergence(subject="ball", predicate="isIn", agent_value="basket", reference_value="box")])
    b.handle("beliefs/{agent}/divergences", {"agent": "sally"}, _stamp(div))
    for i, p in enumerate((0.2, 0.7)):
        b.handle("intentions/{human}", {"human": "sally"},
                 _stamp(IntentionEstimate(human="sally", belief_source="sally", intentions={"take_ball": p}), t=float(i)))
    assert [m["key"] for m in got[1:]] == ["beliefs/{agent}", "beliefs/{agent}/divergences", "intentions/{human}", "intentions/{human}"]
    snap = b.snapshot()
    assert snap["beliefs"]["sally"]["facts"][0]["value"] == "basket"
    assert snap["divergences"]["sally"]["items"][0]["reference_value"] == "box"
    assert [h["p"]["take_ball"] for h in snap["intention_history"]["sally"]] == [0.2, 0.7]
    json.dumps(snap)


def test_questions_open_until_answered():
    b = Bridge()
    q = Utterance(text="Do you need an explanation?", kind="question", question_id="q7", addressee="sally")
    b.handle("speech", {}, _stamp(q))
    assert [x["question_id"] for x in b.snapshot()["questions"]] == ["q7"]
    b.handle("ui/commands", {}, _stamp(UiCommand(command_id="c1", kind="answer", question_id="q7", answer="no")))
    assert b.snapshot()["questions"] == []
    assert [e["key"] for e in b.snapshot()["timeline"]] == ["speech", "ui/commands"]


def test_a_failing_client_is_dropped_not_fatal():
    b = Bridge()
    good: list[str] = []

    def bad(text):
        if "msg" in text:
            raise RuntimeError("socket gone")

    b.connect(bad)
    b.connect(good.append)
    b.set_alive("sim", True)
    b.handle("speech", {}, _stamp(Utterance(text="hello")))
    assert b.clients == 1 and len(good) == 3


# -- security -----------------------------------------------------------------------------------
def test_binding_beyond_loopback_needs_a_long_token():
    check_binding("127.0.0.1", None)
    check_binding("::1", None)
    with pytest.raises(InsecureBinding, match="HRI_WEB_TOKEN"):
        check_binding("0.0.0.0", None)
    with pytest.raises(InsecureBinding):
        check_binding("192.168.1.5", "short")
    check_binding("0.0.0.0", "x" * 16)


def test_token_comparison_and_bearer_parsing():
    assert token_ok(None, None)
    assert not token_ok("s3cret-token-1234", None)
    assert not token_ok("s3cret-token-1234", "s3cret-token-1235")
    assert token_ok("s3cret-token-1234", "s3cret-token-1234")
    assert bearer("Bearer abc") == "abc" and bearer("Basic abc") is None and bearer(None) is None


def test_redact_filter_scrubs_the_token(caplog):
    lg = logging.getLogger("web.test_redact")
    f = RedactFilter("tok-ABCDEFGHIJKLMNOP")
    lg.addFilter(f)
    with caplog.at_level(logging.INFO, logger="web.test_redact"):
        lg.info("GET /ws?token=%s", "tok-ABCDEFGHIJKLMNOP")
    lg.removeFilter(f)
    assert "tok-ABCDEFGHIJKLMNOP" not in caplog.text and "token=***" in caplog.text


def test_updates_are_numbered_and_a_lagging_client_gets_a_snapshot():
    import asyncio

    from web.app import offer

    b = Bridge()
    q: asyncio.Queue[str] = asyncio.Queue(maxsize=3)
    b.connect(lambda text: offer(q, text, b.snapshot_text))
    for i in range(5):
        b.handle("speech", {}, _stamp(Utterance(text=f"u{i}"), seq=i))
    frames = [json.loads(q.get_nowait()) for _ in range(q.qsize())]
    assert [f["type"] for f in frames] == ["snapshot", "msg", "msg"]
    assert frames[0]["n"] == 3 and len(frames[0]["state"]["timeline"]) == 3
    assert [f["n"] for f in frames[1:]] == [4, 5]
    assert json.loads(b.snapshot_text())["n"] == 5
