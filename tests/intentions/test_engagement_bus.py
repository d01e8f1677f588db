"""Task monitoring through the bus (9.7.1): intention recognition and plan management as services.

Both adapters run on one ``FakeBus`` network, with ``planner/mamdp`` served by plan management. The
test plays the simulator (Greg's body and hand, the objects), situation assessment and belief management (the world
facts, belief models, the detected actions applied) and the task executor (a robot task succeeds at the next tick, its effects
applied). Intention recognition reads the MAMDP plan on ``plans/current`` (a feedback), makes its
model instances plan intentions of Greg's graph and publishes ``intentions/greg``; plan management
reads that (a feedback) and sets Greg's node's ``engagement`` on ``plans/current``.
"""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "mamdp"))

from _brackets import effects, start_state  # noqa: E402
from _bus_run import BusGregRun  # noqa: E402

from hri.bus import FakeBus, FakeNetwork  # noqa: E402
from hri.settings import load  # noqa: E402
from schemas.actions import Triple  # noqa: E402
from schemas.enums import Engagement, PlanState, TaskState  # noqa: E402
from schemas.facts import Fact, FactFrame  # noqa: E402
from schemas.goals import GoalRequest  # noqa: E402
from schemas.tasks import TaskStatus  # noqa: E402
from sim.loader import load_domain  # noqa: E402

pytestmark = [pytest.mark.slow]

DOMAIN = load_domain("brackets")[0]
# sim/worlds/brackets.yaml: the glass and the bottle on the counter, the manual on the shelf
GLASS, BOTTLE, MANUAL = (6.65, 5.2, 0.96), (6.95, 5.2, 1.04), (4.0, 5.85, 1.23)
BRACKET2 = (3.9, 3.15, 0.79)
COUNTER, SHELF, TABLE = (6.8, 4.8), (4.0, 5.3), (4.0, 3.7)
BELIEF = {**start_state(), ("glass", "isAt"): "counter", ("bottle", "isAt"): "counter",
          ("glass", "capacity"): 0, ("bottle", "capacity"): 1, ("manual", "isAt"): "shelf"}

SCENARIO = """name: engagement_bus
domain: brackets
world: brackets
duration: 600
agents:
  robot: {id: robot, start: {position: [4.0, 2.2], yaw: 1.57}}
  humans:
    - {id: greg, start: {position: [4.0, 3.7], yaw: -1.57}}
"""


class Workshop:
    """The two services, the executor and Greg (``self.greg``, a :class:`BusGregRun`)."""

    def __init__(self, tmp_path):
        from services.intention_recognition.adapter import IntentionRecognitionService
        from services.plan_management.adapter import PlanManagementService

        path = tmp_path / "engagement_bus.yaml"
        path.write_text(SCENARIO)
        settings = load(scenario=str(path), planners="mamdp", time_mode="lockstep", data_dir=str(tmp_path))
        self.net = FakeNetwork()
        self.ir = IntentionRecognitionService(settings)
        self.ir.background_models = False  # (built in the handler of the first MAMDP plan: deterministic)
        self.ir.setup(FakeBus("intention_recognition", network=self.net))
        self.pm = PlanManagementService(settings)
        self.pm.setup(FakeBus("plan_management", network=self.net))
        self.bus = FakeBus("test", network=self.net)
        self.pending = []
        self.bus.subscribe("tasks/requests", lambda m, w: self.pending.append(m))
        self.greg = BusGregRun(self.bus, self.tick, dom=DOMAIN, world_name="brackets", intentions=None,
                               beliefs={"greg": dict(BELIEF), "robot": dict(BELIEF)},
                               objects={"glass": GLASS, "bottle": BOTTLE, "manual": MANUAL, "bracket2": BRACKET2},
                               body=TABLE)

    def tick(self, clock):
        world = [Fact(subject=s, predicate=p, value=v, model="world") for (s, p), v in self.greg.beliefs["robot"].items()]
        self.bus.publish("world/facts", FactFrame(tick=clock.tick, facts=world), stamp=clock.time)
        self.ir.on_tick(clock)
        self.pm.on_tick(clock)
        todo, self.pending = [r for r in self.pending if not r.cancel], []
        for req in todo:  # the executor: a robot task succeeds at the next tick
            state = self.greg.beliefs["robot"]
            ps = effects(state, req.name, req.parameters)
            for b in self.greg.beliefs.values():
                for s, p, v in ps:
                    b[(s, p)] = v
            self.bus.publish("tasks/status/{task}", TaskStatus(
                task_id=req.task_id, name=req.name, state=TaskState.SUCCEEDED,
                postconditions=[Triple(subject=s, predicate=p, value=v) for s, p, v in ps]), task=req.task_id)

    def plans(self):
        return self.net.messages("plans/current")

    def estimates(self):
        return self.net.messages("intentions/{human}")

    def greg_engagements(self):
        """Greg's node engagements on plans/current, in order, repeats dropped."""
        out = []
        for p in self.plans():
            for s in p.streams:
                for n in s.nodes:
                    if s.agent == "greg" and n.engagement is not None and (not out or out[-1] != n.engagement):
                        out.append(n.engagement)
        return out

    def start(self):
        self.bus.publish("goals/requests", GoalRequest(goal_id="g1", name="assemble_brackets", requester="tablet"))
        for _ in range(200):
            self.greg.step()
            if self.ir.plan_models is not None and self.ir.plan_models.ready and self.greg_engagements():
                return
        raise AssertionError(f"no MAMDP plan with Greg monitored: {[p.reason for p in self.plans()]}")


@pytest.fixture()
def workshop(tmp_path):
    return Workshop(tmp_path)


def test_a_drink_is_a_momentary_interruption_then_he_works_again(workshop):
    """Greg leaves his part for a drink at the counter: his most likely intention is DrinkWater (20 s,
    short), his node shows momentarily_interrupted, nothing is replanned (not his walk, nor what he does
    at the counter, nor the time away); back at the table he takes his bracket and his node shows
    working_on_it."""
    w, g = workshop, workshop.greg
    w.start()
    plan = w.plans()[-1]
    assert plan.planner == "mamdp" and plan.state is PlanState.EXECUTING
    assert w.greg_engagements() == [Engagement.WORKING]
    est = w.estimates()[-1]
    names = set(w.ir.plan_models.names)
    assert est.contexts.get("have_a_shared_plan") is True and names <= set(est.intentions)
    assert names & set(est.expected_lengths) and est.expected_lengths["drink_water"] == 20.0
    g.walk_to(*COUNTER)
    g.wait(0.5)
    g.reach(BOTTLE)
    g.wait(0.3)
    g.retract()
    g.reach(GLASS, stop=0.05)
    est = w.estimates()[-1]
    assert est.most_likely_intention == "drink_water" and est.intention_selected, est.intentions
    assert sum(est.intentions[n] for n in names) < 0.1, "at the counter his moves back are all the plan explains"
    assert w.greg_engagements()[-1] is Engagement.INTERRUPTED
    g.retract()
    g.wait(0.3)
    g.reach(GLASS, stop=0.05)  # he drinks
    while not any(d.action == "drink" for d in g.detected):
        g.step()
    assert w.greg_engagements()[-1] is Engagement.INTERRUPTED
    g.retract()
    g.walk_to(*TABLE)
    g.wait(0.5)
    g.reach(BRACKET2, stop=0.02)
    g.wait(0.5)
    assert [d.action for d in g.detected] == ["move", "take", "fill", "drink", "move", "take"]
    assert w.greg_engagements() == [Engagement.WORKING, Engagement.INTERRUPTED, Engagement.WORKING], \
        w.greg_engagements()
    assert not any(p.state is PlanState.REPLANNING for p in w.plans()), [p.reason for p in w.plans()]


def test_a_long_intention_is_abandoned_and_the_robot_replans_alone(workshop):
    """Greg goes to read the manual (900 s, long): abandoned, an error; the robot replans with itself as
    the only agent, and intention recognition drops Greg's plan intentions (9.7.1)."""
    w, g = workshop, workshop.greg
    w.start()
    g.walk_to(*SHELF)
    g.wait(0.5)
    g.reach(MANUAL, stop=0.05)
    g.wait(1.0)
    rep = [p for p in w.plans() if p.state is PlanState.REPLANNING]
    assert rep and "abandoned" in rep[0].reason, [(p.state, p.reason) for p in w.plans()]
    assert Engagement.ABANDONED in w.greg_engagements()
    after = [p for p in w.plans() if p.state is PlanState.EXECUTING and p.header.stamp >= rep[0].header.stamp]
    assert after and all([s.agent for s in p.streams if s.nodes] == ["robot"] for p in after)
    assert w.ir.recognizers["greg"].plan_models is None, "robot alone: his graph is his own again"
    for _ in range(400):
        if any(st.state.value == "achieved" for st in w.net.messages("goals/status")):
            break
        g.step()
    assert w.net.messages("goals/status")[-1].state.value == "achieved"
    assert all(w.greg.beliefs["robot"][(f"surface{i}", "status")] == "completed" for i in (1, 2, 3))
    assert "read_manual" in w.estimates()[-1].intentions
