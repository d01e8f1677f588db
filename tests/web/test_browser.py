"""The tablet and dashboard in a real headless Chromium, against the web service running as its
own process over a real Zenoh router. What the browser does must show up on the bus, and what
the bus says must show up in the browser. A screenshot of each page is saved under
artifacts/screenshots/."""

from __future__ import annotations

import math

import pytest

from schemas.actions import DetectedAction
from schemas.base import Pose, Quat, Vec3
from schemas.enums import EntityKind, GoalState, RobotCommandKind, UiCommandKind
from schemas.facts import BeliefModel, Divergence, Divergences, Fact, FactFrame
from schemas.goals import GoalStatus
from schemas.guide import GuideStatus
from schemas.intentions import IntentionEstimate
from schemas.perception import Clock, EntityFrame, EntityState
from schemas.speech import Utterance

from .conftest import GUIDE, eventually, http_json, screenshot, start_web

pytestmark = [pytest.mark.browser, pytest.mark.slow, pytest.mark.integration, pytest.mark.timeout(240)]


class Collect:
    """Every message of one key seen by a test bus."""

    def __init__(self, bus, template: str) -> None:
        self.items: list = []
        bus.subscribe(template, lambda m, w: self.items.append(m))

    def wait(self, pred=lambda m: True, timeout: float = 30.0, what: str = "message"):
        return eventually(lambda: next((m for m in list(self.items) if pred(m)), None), timeout, what=what)


def open_page(page, web, name: str, **query):
    page.goto(web.page_url(name, **query))
    page.wait_for_selector("body[data-ready='1']")
    web.wait_clients(1)


def test_tablet_sends_a_goal_that_appears_on_goals_requests(web, phone):
    goals = Collect(web.bus, "goals/requests")
    open_page(phone, web, "tablet")
    phone.tap("[data-goal='bring']")
    phone.select_option("select[data-param='object']", "ball")
    phone.select_option("select[data-param='location']", "box_corner")
    phone.tap("#send-goal")
    req = goals.wait(lambda m: m.name == "bring", what="the tablet's goal on goals/requests")
    assert req.parameters == {"object": "ball", "location": "box_corner"}
    assert req.requester == "tablet" and req.header.source == "web"
    phone.wait_for_selector(f"#goals-list li[data-goal-id='{req.goal_id}']")
    assert req.goal_id in phone.inner_text("#goal-feedback")
    web.bus.publish("goals/status", GoalStatus(goal_id=req.goal_id, name="bring", state=GoalState.EXECUTING))
    phone.wait_for_selector(f"#goals-list li[data-goal-id='{req.goal_id}'][data-state='executing']")
    screenshot(phone, "tablet")


def test_stop_reaches_robot_commands_at_once(web, phone):
    robot = Collect(web.bus, "robot/commands")
    ui = Collect(web.bus, "ui/commands")
    open_page(phone, web, "tablet")
    phone.tap("#stop")
    cmd = robot.wait(lambda m: m.kind is RobotCommandKind.STOP, what="stop on robot/commands")
    assert cmd.header.source == "web"
    ui.wait(lambda m: m.kind is UiCommandKind.STOP, what="stop on ui/commands")
    phone.tap("#pause")
    ui.wait(lambda m: m.kind is UiCommandKind.PAUSE, what="pause on ui/commands")
    phone.tap("#resume")
    ui.wait(lambda m: m.kind is UiCommandKind.RESUME, what="resume on ui/commands")
    assert [m.kind for m in robot.items] == [RobotCommandKind.STOP]


def test_tablet_answers_the_robots_question(web, phone):
    ui = Collect(web.bus, "ui/commands")
    open_page(phone, web, "tablet")
    q = Utterance(text="Do you need an explanation?", kind="question", question_id="explain-q1", addressee="sally")
    web.bus.publish("speech", q)
    phone.wait_for_selector(".question[data-question-id='explain-q1']")
    assert "Do you need an explanation?" in phone.inner_text("#questions")
    phone.tap(".question[data-question-id='explain-q1'] button[data-answer='no']")
    ans = ui.wait(lambda m: m.kind is UiCommandKind.ANSWER, what="the answer on ui/commands")
    assert (ans.question_id, ans.answer, ans.user) == ("explain-q1", "no", "sally")
    phone.wait_for_selector(".question[data-question-id='explain-q1']", state="detached")


def test_destination_picker_in_a_guide_world(router, bus_of, phone):
    web = start_web(router, bus_of, scenario=GUIDE)
    goals = Collect(web.bus, "goals/requests")
    open_page(phone, web, "tablet")
    labels = phone.locator("#destinations button").all_inner_texts()
    assert labels == ["Lounge 1", "Gate B18", "Coffee shop"]
    phone.tap("#destinations button[data-destination='gate_b18']")
    req = goals.wait(lambda m: m.name == "guide_to", what="guide_to on goals/requests")
    assert req.parameters == {"destination": "gate_b18"}
    web.bus.publish("guide/status", GuideStatus(goal_id=req.goal_id, destination="gate_b18", state="guiding",
                                                route=["n_entrance", "n_mid", "gate_b18"], remaining_m=7.0))
    phone.wait_for_function("document.getElementById('guide-status').textContent.includes('guiding')")
    assert "Guiding to gate_b18: guiding, 7 m to go" in phone.inner_text("#guide-status")
    screenshot(phone, "tablet-guide")


def _yaw(q: float) -> Quat:
    return Quat(z=math.sin(q / 2), w=math.cos(q / 2))


def _entity(id_, kind, x, y, yaw=0.0, **kw) -> EntityState:
    return EntityState(id=id_, kind=kind, pose=Pose(position=Vec3(x=x, y=y), orientation=_yaw(yaw)), **kw)


def test_dashboard_shows_map_beliefs_divergences_intentions_and_timeline(web, desktop):
    open_page(desktop, web, "dashboard")
    bus = web.bus
    frame = EntityFrame(tick=5, entities=[
        _entity("robot", EntityKind.ROBOT, 3.0, 0.4, math.pi / 2),
        _entity("sally", EntityKind.HUMAN, 1.8, 3.6, 0.0),
        _entity("sally.head", EntityKind.BODY_PART, 1.8, 3.6, -math.pi / 2, parent="sally", part="head"),
        _entity("anne", EntityKind.HUMAN, 4.4, 3.8, math.pi),
        _entity("ball", EntityKind.OBJECT, 4.8, 1.2),
    ])
    fact = lambda s, p, v, m="robot": Fact(subject=s, predicate=p, value=v, model=m)  # noqa: E731
    bus.publish("clock", Clock(tick=5, time=12.5, dt=0.05, mode="realtime"), stamp=12.5)
    bus.publish("perception/entities", frame, stamp=12.5)
    bus.publish("world/facts", FactFrame(tick=5, facts=[fact("ball", "isIn", "box"), fact("box", "isOpen", False)],
                                         perceived={"robot": ["ball", "box"]}), stamp=12.5)
    bus.publish("beliefs/{agent}", BeliefModel(agent="robot", facts=[fact("ball", "isIn", "box")]), stamp=12.5, agent="robot")
    bus.publish("beliefs/{agent}", BeliefModel(agent="sally", facts=[fact("ball", "isIn", "basket", "sally")]), stamp=12.5, agent="sally")
    bus.publish("beliefs/{agent}", BeliefModel(agent="anne", facts=[fact("ball", "isIn", "box", "anne")]), stamp=12.5, agent="anne")
    bus.publish("beliefs/{agent}/divergences", Divergences(agent="sally", items=[
        Divergence(subject="ball", predicate="isIn", agent_value="basket", reference_value="box")]), stamp=12.5, agent="sally")
    for t, p in ((10.0, 0.3), (11.0, 0.55), (12.5, 0.8)):
        bus.publish("intentions/{human}", IntentionEstimate(human="sally", belief_source="sally",
                    intentions={"take_ball": p, "leave": 1 - p}, most_likely_intention="take_ball"), stamp=t, human="sally")
    bus.publish("actions/ground_truth", DetectedAction(action_id="a1", agent="anne", action="put_in", target="box",
                                                       ground_truth=True), stamp=12.0)
    bus.publish("speech", Utterance(text="Sally, the ball is in the box.", addressee="sally", kind="warning"), stamp=12.5)

    cell = "td[data-agent='sally'][data-subject='ball'][data-predicate='isIn']"
    desktop.wait_for_selector(f"{cell}.divergent")
    assert desktop.inner_text(cell) == "basket"
    anne = desktop.locator("td[data-agent='anne'][data-subject='ball'][data-predicate='isIn']")
    assert anne.inner_text() == "box" and "divergent" not in (anne.get_attribute("class") or "")
    assert "basket" in desktop.inner_text("#divergences li[data-agent='sally']")
    desktop.wait_for_selector("#map g.human[data-id='sally']")
    heading = float(desktop.get_attribute("#map g.human[data-id='sally']", "data-heading"))
    assert heading == pytest.approx(-math.pi / 2, abs=1e-3)  # the head's yaw, not the body's
    for sel in ("#map g.robot[data-id='robot']", "#map g.human[data-id='anne']", "#map [data-id='ball']",
                "#map [data-id='small_table']", "#map .fov"):
        assert desktop.locator(sel).count() >= 1, sel
    desktop.wait_for_selector("#intentions svg[data-human='sally'] polyline[data-intention='take_ball']")
    points = desktop.get_attribute("#intentions polyline[data-intention='take_ball']", "points").split()
    assert len(points) == 3
    desktop.wait_for_selector("#timeline li[data-key='actions/ground_truth']")
    assert "anne put_in box" in desktop.inner_text("#timeline")
    assert "the ball is in the box" in desktop.inner_text("#timeline")
    assert "box" in desktop.inner_text("#facts")
    desktop.wait_for_selector("#health li[data-service='web'][data-alive='alive']")
    assert desktop.get_attribute("#health li[data-service='sim']", "data-alive") == "down"
    assert "12.50" in desktop.inner_text("#clock")
    screenshot(desktop, "dashboard")


def test_token_required_beyond_loopback_and_never_logged(router, bus_of, phone):
    token = "tablet-secret-7f3a9c2e51"
    web = start_web(router, bus_of, token=token,
                    env={"HRI_LOG_LEVEL": "debug", "HRI_WEB_HOST": "0.0.0.0", "HRI_ALLOW_REMOTE": "1"})
    status, body = http_json(f"{web.url}/api/stop", method="POST", body={})
    assert status == 401
    assert http_json(f"{web.url}/api/stop", method="POST", body={}, token="x" * len(token))[0] == 401
    robot = Collect(web.bus, "robot/commands")
    open_page(phone, web, "tablet")           # the page gets the token from #token=...
    phone.tap("#stop")
    robot.wait(lambda m: m.kind is RobotCommandKind.STOP, what="stop with a token")
    status, _ = http_json(f"{web.url}/api/state", token=token)
    assert status == 200
    web.proc.stop()
    log = web.proc.log_path.read_text(errors="replace")
    assert "GET /api/state" in log  # debug request logging is on ...
    assert token not in log         # ... and still never shows the token


def test_refuses_to_listen_beyond_loopback_without_token(router):
    proc = router.service("web", env={"HRI_WEB_HOST": "0.0.0.0", "HRI_ALLOW_REMOTE": "1", "HRI_WEB_PORT": "1"})
    code = proc.popen.wait(timeout=30)
    assert code != 0
    assert "HRI_WEB_TOKEN" in proc.output()
