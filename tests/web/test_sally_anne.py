"""The dashboard on the real pipeline: sim -> situation assessment -> belief management -> web.

The Sally-Anne test (thesis 3.1, 3.5): while Sally is away Anne moves the ball from the basket to
the box; Sally's model keeps the ball in the basket. The dashboard must show that divergent
belief, highlighted, next to the robot's model, with the humans on the live map."""

from __future__ import annotations

import pytest

from .conftest import screenshot, start_web

pytestmark = [pytest.mark.browser, pytest.mark.slow, pytest.mark.integration, pytest.mark.timeout(300)]

OBSERVERS = ("situation_assessment", "belief_management")


def test_dashboard_shows_sallys_divergent_belief(router, bus_of, desktop):
    web = start_web(router, bus_of, scenario="sally_anne")
    desktop.goto(web.page_url("dashboard"))
    desktop.wait_for_selector("body[data-ready='1']")
    web.wait_clients(1)
    env = {"HRI_SCENARIO": "sally_anne", "HRI_TIME_MODE": "lockstep", "HRI_PARTICIPANTS": ",".join(OBSERVERS)}
    for name in OBSERVERS:
        router.service(name, env=env)
    router.wait_alive(web.bus, set(OBSERVERS), timeout=60)
    sim = router.service("sim", env=env)

    sally = "td[data-agent='sally'][data-subject='ball'][data-predicate='isIn']"
    robot = "td[data-agent='robot'][data-subject='ball'][data-predicate='isIn']"
    divergence = "#divergences li[data-agent='sally'][data-subject='ball'][data-predicate='isIn']"
    desktop.wait_for_selector(f"{divergence}[data-value='basket'][data-reference='box']", timeout=120_000)
    screenshot(desktop, "dashboard-sally_anne")
    assert desktop.get_attribute(sally, "data-value") == "basket"
    assert "divergent" in desktop.get_attribute(sally, "class")
    assert desktop.get_attribute(robot, "data-value") == "box"
    assert "divergent" not in (desktop.get_attribute(robot, "class") or "")
    assert "ball isIn = basket (robot: box)" in desktop.inner_text("#divergences")
    for who in ("sally", "anne"):
        assert desktop.locator(f"#map g.human[data-id='{who}']").count() == 1, who
    assert desktop.locator("#map g.robot[data-id='robot']").count() == 1
    assert desktop.locator("#map [data-id='ball']").count() >= 1
    assert "anne put_in" in desktop.inner_text("#timeline")
    for name in (*OBSERVERS, "web"):
        desktop.wait_for_selector(f"#health li[data-service='{name}'][data-alive='alive']")
    assert sim.popen.wait(timeout=60) == 0
