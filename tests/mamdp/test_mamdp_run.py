"""The plan manager running MAMDP plans (9.7) and monitoring engagement (9.7.1), ticked by hand.

The plan manager core with the real ``planner/mamdp`` (in-process) on the brackets domain of 9.6;
this test plays the task executor (robot tasks succeed one tick after their request, their effects
applied to the world), intention recognition (Greg's monitored node is detected one tick after it
is monitored) and situation assessment (world facts and belief models from the world)."""

from __future__ import annotations

import pytest

from reasoning.mamdp.engagement import expected_length, human_action_distribution, judge, plan_intentions
from schemas.actions import DetectedAction, Triple
from schemas.enums import Engagement, Modality, PlanState, TaskState
from schemas.domain import Intention
from schemas.facts import BeliefModel, Fact, FactFrame
from schemas.goals import GoalRequest
from schemas.intentions import IntentionEstimate
from schemas.tasks import TaskStatus
from services.plan_management.mamdp_run import intention_tree, next_actions
from services.plan_management.manager import PlanManager
from services.plan_management.planners import PlannerServer
from sim.loader import load_domain

from _brackets import effects, start_state

BASE, DOMAIN_PATH = load_domain("brackets")
DOMAIN = BASE.model_copy(update=dict(intentions={
    # the domain's own intentions with their expected lengths (9.7.1); the brackets domain has no
    # drink or read actions yet, so they are declared here for the monitor only
    "drink_water": Intention(goal=[["greg", "hasDrunk", True]], expected_length=20.0),
    "read_manual": Intention(goal=[["greg", "hasRead", True]], expected_length=900.0),
}))


@pytest.fixture(scope="module")
def server(full_planner):
    s = PlannerServer("mamdp")
    s.planners["mamdp"].interface._planners[("brackets", "assemble_all_brackets")] = full_planner
    return s


class Brackets:
    """The world as facts; the plan manager stepped with the other services played by hand."""

    def __init__(self, server, *, state=None, follow=True, settings=None, delay=0.5):
        self.state = dict(state or start_state())
        self.follow = follow
        self.delay = delay
        """Seconds from the moment Greg's node is monitored to his (detected) action."""
        sets = DOMAIN.plan_management.model_copy(update=dict(planner="mamdp", **(settings or {})))
        ents = {"robot": "robot", "greg": "human", "glue": "glue", "table": "location", "counter": "location"}
        ents.update({f"bracket{i}": "bracket" for i in (1, 2, 3)})
        ents.update({f"surface{i}": "location" for i in (1, 2, 3)})
        self.pm = PlanManager(DOMAIN, domain_ref=str(DOMAIN_PATH), entities=ents, robot="robot", humans=["greg"],
                              planner=lambda r: server.answer("mamdp", r), settings=sets,
                              modality=Modality.HUMAN_LEADER)
        self.t = 0.0
        self.plans = []
        self.pending_tasks = []
        self.n = 0
        self.stalled: set[str] = set()

    def facts(self, model="robot"):
        return [Fact(subject=s, predicate=p, value=v, model=model) for (s, p), v in sorted(self.state.items())]

    def apply(self, task, params):
        for s, p, v in effects(self.state, task, params):
            self.state[(s, p)] = v

    def tick(self):
        self.pm.on_facts(FactFrame(tick=int(self.t * 20), facts=self.facts("world")))
        self.pm.on_belief(BeliefModel(agent="robot", facts=self.facts()))
        self.pm.on_belief(BeliefModel(agent="greg", facts=self.facts("greg")))
        out = self.pm.step(self.t)
        self.plans += out.plans
        for req in self.pending_tasks:  # the executor: each task succeeds one tick after its request
            ps = effects(self.state, req.name, req.parameters)
            self.apply(req.name, req.parameters)
            self.pm.on_task_status(TaskStatus(task_id=req.task_id, name=req.name, state=TaskState.SUCCEEDED,
                                              postconditions=[Triple(subject=s, predicate=p, value=v) for s, p, v in ps]))
        self.pending_tasks = [t for t in out.tasks if not t.cancel]
        ex = self.pm.goal.execution if self.pm.goal is not None else None
        if self.follow and ex is not None:  # Greg does his monitored node; intention recognition detects it
            for run in ex.monitored():
                if run.node.agents != ["greg"] or run.started is None or self.t - run.started < self.delay - 1e-9 \
                        or run.id in self.stalled:
                    continue
                ps = effects(self.state, run.node.task, run.node.parameters)
                self.apply(run.node.task, run.node.parameters)
                self.n += 1
                self.pm.on_action(DetectedAction(action_id=f"greg-{self.n}", agent="greg", action=run.node.task,
                                                 parameters=dict(run.node.parameters),
                                                 postconditions=[Triple(subject=s, predicate=p, value=v)
                                                                 for s, p, v in ps]))
        self.t = round(self.t + 0.5, 6)
        return out

    def goal(self):
        self.pm.on_goal(GoalRequest(goal_id="g1", name="assemble_brackets", requester="tablet"))

    def run(self, ticks, until=None):
        for _ in range(ticks):
            out = self.tick()
            if any(g.state.value in ("achieved", "failed", "rejected") for g in out.goals):
                return out
            if until is not None and until(self):
                return out
        return None


def test_robot_and_greg_assemble_with_the_policy_requeried(server):
    """Both assemble the three brackets; the plan is re-issued when the policy's next actions change."""
    w = Brackets(server)
    w.goal()
    out = w.run(400)
    assert out is not None and [g.state for g in out.goals][-1].value == "achieved", w.plans[-1].reason
    assert all(w.state[(f"surface{i}", "status")] == "completed" for i in (1, 2, 3))
    assert w.pm.mamdp.requeries > 0 and w.pm.mamdp.reissues > 0
    reasons = [p.reason for p in w.plans if p.reason.startswith("policy:")]
    assert reasons, "no plan was re-issued by the policy"
    revisions = {p.revision for p in w.plans if p.state is PlanState.EXECUTING}
    assert len(revisions) > 1
    # both agents did part of the work: each has succeeded nodes in some plan
    done = {a for p in w.plans for s in p.streams for n in s.nodes if n.state is TaskState.SUCCEEDED for a in n.agents}
    assert done == {"robot", "greg"}
    # no replan after a failure: every new revision is a re-issue of the policy
    assert not any(p.state is PlanState.REPLANNING for p in w.plans)
    # a monitored node of Greg carries his engagement
    assert any(n.engagement is Engagement.WORKING for p in w.plans for s in p.streams for n in s.nodes
               if s.agent == "greg")


def succeeded(w, task, **params):
    return [n for p in w.plans for s in p.streams for n in s.nodes if n.task == task and n.state is TaskState.SUCCEEDED
            and all(n.parameters.get(k) == v for k, v in params.items())]


def test_the_glue_is_passed_when_the_policy_needs_it(server):
    """The Max and Bob example of 9.1: one glue, two agents; it is handed over, no deadlock."""
    w = Brackets(server)
    w.goal()
    out = w.run(400)
    assert out is not None and out.goals[-1].state.value == "achieved"
    assert succeeded(w, "give", object="glue")
    gluers = {n.parameters["agent"] for n in succeeded(w, "glue")}
    assert gluers == {"robot", "greg"}


@pytest.mark.parametrize("changes,delay", [
    ({}, 3.0),                                                        # Greg is slow
    ({"greg__isAt": "surface2", "glue__isAt": "greg"}, 0.5),          # he starts at the second surface with the glue
    ({"robot__isAt": "surface3", "bracket2__isAt": "robot"}, 1.5),    # the robot starts away, holding a bracket
    ({"surface1__status": "completed", "bracket1__isAt": "surface1"}, 1.0),  # one bracket already fixed
])
def test_variations_of_layout_and_timing(server, changes, delay):
    w = Brackets(server, state=start_state(**changes), delay=delay)
    w.goal()
    out = w.run(600)
    assert out is not None and out.goals[-1].state.value == "achieved", w.plans[-1].reason
    assert all(w.state[(f"surface{i}", "status")] == "completed" for i in (1, 2, 3))
    assert not any(p.state is PlanState.REPLANNING for p in w.plans)
    done = {a for p in w.plans for s in p.streams for n in s.nodes if n.state is TaskState.SUCCEEDED for a in n.agents}
    assert done == {"robot", "greg"}


def test_greg_on_a_surface_the_plan_gave_the_robot_is_a_deviation(server):
    """brackets_other_task's claim, ticked: Greg cleans the robot's surface; the robot replans (9.7.1)."""
    w = Brackets(server, follow=False)
    w.goal()
    w.run(10, until=lambda w: w.pm.goal.execution is not None and greg_node(w) is not None)
    plan = w.pm.goal.execution.plan
    robot_surfaces = {n.parameters.get("surface") for s in plan.streams if s.agent == "robot" for n in s.nodes
                      if n.task == "clean"}
    target = sorted(robot_surfaces - {None})[0]
    w.state[("greg", "isAt")] = target
    w.pm.on_action(DetectedAction(action_id="greg-x", agent="greg", action="clean",
                                  parameters={"agent": "greg", "surface": target},
                                  postconditions=[Triple(subject=target, predicate="status", value="cleaned")]))
    w.state[(target, "status")] = "cleaned"
    w.tick()
    rep = [p for p in w.plans if p.state is PlanState.REPLANNING]
    assert rep and "greg did clean" in rep[0].reason
    w.follow = True
    out = w.run(600)
    assert out is not None and out.goals[-1].state.value == "achieved"


def test_a_replan_waits_until_every_agent_stands_at_a_location(server):
    """A deviation while the robot walks between two places (``isAt none``, a state the models of 9.6 do
    not represent): the plan is asked once it has arrived, and the goal is not refused meanwhile."""
    w = Brackets(server, follow=False)
    w.goal()
    w.run(10, until=lambda w: w.pm.goal.execution is not None and greg_node(w) is not None)
    plan = w.pm.goal.execution.plan
    target = sorted({n.parameters.get("surface") for s in plan.streams if s.agent == "robot" for n in s.nodes
                     if n.task == "clean"} - {None})[0]
    w.state[("greg", "isAt")] = target   # Greg cleans the robot's surface: a deviation
    w.state[(target, "status")] = "cleaned"
    w.pm.on_action(DetectedAction(action_id="greg-x", agent="greg", action="clean",
                                  parameters={"agent": "greg", "surface": target},
                                  postconditions=[Triple(subject=target, predicate="status", value="cleaned")]))
    for _ in range(4):  # the robot is on its way
        w.state[("robot", "isAt")] = "none"
        out = w.tick()
        assert not out.goals or out.goals[-1].state.value not in ("rejected", "failed"), out.goals[-1].reason
    assert w.plans[-1].state is PlanState.REPLANNING and "greg did clean" in w.plans[-1].reason
    w.state[("robot", "isAt")] = "table"  # arrived
    w.tick()
    assert w.plans[-1].state is PlanState.EXECUTING and w.plans[-1].revision > 0
    w.follow = True
    out = w.run(600)
    assert out is not None and out.goals[-1].state.value == "achieved"


def test_a_reissue_changes_the_next_actions(server):
    """Each re-issued plan asks something else next than what was left of the plan before it."""
    w = Brackets(server)
    w.goal()
    w.run(60)
    executing = [p for p in w.plans if p.state is PlanState.EXECUTING]
    by_rev = {}
    for p in executing:
        by_rev[p.revision] = p
    revs = sorted(by_rev)
    assert len(revs) >= 2
    for a, b in zip(revs, revs[1:]):
        nxt = by_rev[b]
        assert nxt.reason.startswith("policy:") and "->" in nxt.reason
        assert nxt.previous_plan_id == by_rev[a].plan_id


def estimate(intention, selected=True):
    return IntentionEstimate(human="greg", belief_source="greg", intentions={intention: 0.9} if intention else {},
                             most_likely_intention=intention, intention_selected=selected)


def greg_node(w):
    ex = w.pm.goal.execution
    return next((r for r in ex.monitored() if r.node.agents == ["greg"]), None)


def test_a_short_interruption_is_tolerated(server):
    """drink_water (declared 20 s, short) while his node is monitored: interrupted, no replan (9.7.1)."""
    w = Brackets(server, follow=False)
    w.goal()
    w.run(10, until=lambda w: w.pm.goal.execution is not None and greg_node(w) is not None)
    run = greg_node(w)
    w.pm.on_intentions(estimate("drink_water"))
    w.tick()
    assert run.engagement is Engagement.INTERRUPTED
    assert w.plans[-1].state is PlanState.EXECUTING
    w.pm.on_intentions(estimate(None, selected=False))
    w.tick()
    assert greg_node(w).engagement is Engagement.WORKING


def test_a_long_interruption_past_the_allowed_time_is_an_abandonment(server):
    w = Brackets(server, follow=False, settings=dict(allowed_interruption=2.0, inactivity_timeout=100.0))
    w.goal()
    w.run(10, until=lambda w: w.pm.goal.execution is not None and greg_node(w) is not None)
    w.pm.on_intentions(estimate("drink_water"))
    w.run(3)
    assert not any(p.state is PlanState.REPLANNING for p in w.plans)
    w.run(4)
    rep = [p for p in w.plans if p.state is PlanState.REPLANNING]
    assert rep and "allowed" in rep[0].reason


def test_a_long_intention_is_an_abandonment_and_the_robot_goes_on_alone(server):
    """read_manual (declared long): abandoned, an error; the new plan has the robot alone (9.7.1)."""
    w = Brackets(server, follow=False)
    w.goal()
    w.run(10, until=lambda w: w.pm.goal.execution is not None and greg_node(w) is not None)
    w.pm.on_intentions(estimate("read_manual"))
    w.tick()
    rep = [p for p in w.plans if p.state is PlanState.REPLANNING]
    assert rep and "abandoned" in rep[0].reason and any(n.engagement is Engagement.ABANDONED
                                                        for s in rep[0].streams for n in s.nodes)
    w.follow = True
    out = w.run(600)
    assert out is not None and out.goals[-1].state.value == "achieved"
    last = [p for p in w.plans if p.state is PlanState.EXECUTING][-1]
    assert [s.agent for s in last.streams] == ["robot"]


def test_another_plan_intention_is_an_error(server):
    """Greg's most likely intention is another plan intention of the shared goal: replan (9.7.1)."""
    w = Brackets(server, follow=False)
    w.goal()
    w.run(10, until=lambda w: w.pm.goal.execution is not None and greg_node(w) is not None)
    ex = w.pm.goal.execution
    over, names = intention_tree(ex.plan)
    his = {t for nid, ts in over.items() if "greg" in ex.nodes[nid].node.agents for t in ts}
    other = next(n for n in names if n not in his)  # over none of his nodes: the robot's alone
    w.pm.on_intentions(estimate(other))
    w.tick()
    assert not any(p.state is PlanState.REPLANNING for p in w.plans), "not before it has stood out for 1 s"
    w.run(2)
    rep = [p for p in w.plans if p.state is PlanState.REPLANNING]
    assert rep and "another task of the shared goal" in rep[0].reason


def test_next_actions_compare_first_remaining_nodes(server):
    w = Brackets(server, follow=False)
    w.goal()
    w.run(1)
    ex = w.pm.goal.execution
    assert next_actions(ex) == next_actions(ex.plan)
    first = ex.remaining("robot")[0]
    ex.succeed(first.id, w.t)
    assert next_actions(ex) != next_actions(ex.plan)


# -- pure parts of reasoning.mamdp.engagement --------------------------------------------------------

def test_plan_intention_action_distribution_is_formula_4_1_projected(full_planner):
    """P(a_h | I): 4.1 over the joint actions (V/Q), summed over the robot's shares; the best share wins."""
    state = start_state()
    top = full_planner.solve(state, ["robot", "greg"])
    dist = human_action_distribution(top, state, "greg")
    assert dist is not None and abs(sum(dist.values()) - 1) < 1e-9
    assert all(k.startswith("greg.") for k in dist)
    i = top.state_index(state)
    v = float(top.model.value[i])
    # recompute by hand from the Q values
    from reasoning.mamdp import names as N
    import math
    w = {}
    for a, q in top.model.q_values(i).items():
        real = N.convert_real(top.model.actions[a].name, top.space.parameters)
        share = next(s for s in N.split_agents(real) if N.subject(s) == "greg")
        w[share] = w.get(share, 0.0) + (v / q if math.isfinite(q) and q > 0 else (1.0 if q <= 0 else 0.0))
    total = sum(w.values())
    assert all(abs(dist[k] - w[k] / total) < 1e-12 for k in w)
    assert human_action_distribution(top, state, "maya") is None
    assert expected_length(top, state) == pytest.approx(v)
    choice, stack = full_planner.choose(state, ["robot", "greg"])
    assert plan_intentions(stack)[0] == top.parametrized_name and len(plan_intentions(stack)) >= 2


@pytest.mark.parametrize("likely,lengths,interrupted,expected,error", [
    ("task", {}, 0.0, Engagement.WORKING, False),
    (None, {}, 0.0, Engagement.WORKING, False),
    ("drink_water", {"drink_water": 20.0}, 5.0, Engagement.INTERRUPTED, False),
    ("drink_water", {"drink_water": 20.0}, 95.0, Engagement.ABANDONED, True),
    ("read_manual", {"read_manual": 600.0}, 0.0, Engagement.ABANDONED, True),
    ("unknown_length", {"unknown_length": None}, 0.0, Engagement.ABANDONED, True),
    ("other", {}, 0.0, Engagement.OTHER_TASK, True),
])
def test_judge_the_five_cases(likely, lengths, interrupted, expected, error):
    v = judge(likely, task="task", plan_intentions={"task", "other"}, lengths=lengths, short=60.0, completed=False,
              interrupted_for=interrupted, allowed=90.0)
    assert (v.engagement, v.error) == (expected, error)
    assert judge(likely, task="task", plan_intentions={"task", "other"}, lengths=lengths, short=60.0, completed=True,
                 interrupted_for=interrupted, allowed=90.0).engagement is Engagement.COMPLETED


def test_plan_expectations_match_engagement(server):
    """A plan expectation's node pattern takes ``engagement`` (9.7.1)."""
    from hri.expectations import node_matches

    w = Brackets(server, follow=False)
    w.goal()
    w.run(10, until=lambda w: w.pm.goal.execution is not None and greg_node(w) is not None)
    w.pm.on_intentions(estimate("drink_water"))
    w.tick()
    node = next(n for s in w.plans[-1].streams for n in s.nodes if n.engagement is not None)
    assert node_matches(node, {"agents": ["greg"], "engagement": "momentarily_interrupted"})
    assert not node_matches(node, {"agents": ["greg"], "engagement": "working_on_it"})


def test_the_policy_is_asked_only_between_whole_steps(server):
    """at_step_boundary: whole steps succeeded and no robot task under way (9.4.4's synchronous steps)."""
    from services.plan_management.mamdp_run import at_step_boundary

    w = Brackets(server, follow=False)
    w.goal()
    w.run(1)
    ex = w.pm.goal.execution
    assert not at_step_boundary(ex)                   # the robot's first task is under way
    step0 = [r for r in ex.nodes.values() if r.node.step == 0]
    assert {tuple(r.node.agents) for r in step0} == {("robot",), ("greg",)}
    robot0 = next(r for r in step0 if r.node.agents == ["robot"])
    greg0 = next(r for r in step0 if r.node.agents == ["greg"])
    ex.succeed(robot0.id, w.t)
    assert not at_step_boundary(ex)                   # half of step 0: Greg's share is not done
    ex.succeed(greg0.id, w.t)
    assert at_step_boundary(ex)                       # step 0 whole, nothing of step 1 done


def test_a_requery_goes_on_with_the_running_macros(server, full_planner):
    """The interface keeps the stack of each step of its last answer: asked in the state before step k,
    it goes on with step k's macros instead of choosing again from the top model (A.2)."""
    from schemas.plans import PlanBudget, PlanRequest

    iface = server.planners["mamdp"].interface
    facts = [Fact(subject=s, predicate=p, value=v) for (s, p), v in start_state().items()]
    req = PlanRequest(request_id="s1", domain="brackets", goal="assemble_brackets", goal_id="gs", agents=["robot", "greg"],
                      world_facts=facts, budget=PlanBudget(max_seconds=4.9))
    first = server.answer("mamdp", req)
    run = iface._runs[("brackets", "gs", ("robot", "greg"))]
    assert len(run) == sum(1 for _ in {n.step for s in first.streams for n in s.nodes})
    before3, stack3 = run[3]
    assert stack3, "a macro runs at step 3"
    top = full_planner.solve(start_state(), ["robot", "greg"])
    assert iface._stack_for(("brackets", "gs", ("robot", "greg")), before3, top) is stack3
    assert iface._stack_for(("brackets", "other", ("robot", "greg")), before3, top) is None


# -- the monitor with intention recognition's plan intentions (9.7.1) --------------------------------

def plan_estimate(likely, names, *, completed=(), lengths=None, selected=True):
    """An estimate as intention recognition sends it during a MAMDP plan: the plan intentions scored."""
    ints = {n: 0.0 for n in names}
    ints[likely] = 0.9
    return IntentionEstimate(human="greg", belief_source="greg", intentions=ints, most_likely_intention=likely,
                             intention_selected=selected, completed=list(completed),
                             expected_lengths=dict(lengths or {}))


def test_completed_is_the_task_model_at_a_goal_state(server):
    """The estimate says the model of his task is in a goal state: completed, no error (9.7.1), though
    his node is not detected yet."""
    w = Brackets(server, follow=False)
    w.goal()
    w.run(10, until=lambda w: w.pm.goal.execution is not None and greg_node(w) is not None)
    over, names = intention_tree(w.pm.goal.execution.plan)
    task = over[greg_node(w).id][0]
    w.pm.on_intentions(plan_estimate(task, names))
    w.tick()
    assert greg_node(w).engagement is Engagement.WORKING
    w.pm.on_intentions(plan_estimate(task, names, completed=[task]))
    w.tick()
    assert greg_node(w).engagement is Engagement.COMPLETED
    assert not any(p.state is PlanState.REPLANNING for p in w.plans)


def test_a_plan_intention_inside_his_task_is_his_task(server):
    """Inner plan intentions of his task and enclosing ones count as his task; only one beside it is
    another task of the shared goal."""
    w = Brackets(server, follow=False)
    w.goal()
    w.run(10, until=lambda w: w.pm.goal.execution is not None and greg_node(w) is not None)
    over, names = intention_tree(w.pm.goal.execution.plan)
    mine = over[greg_node(w).id]
    w.pm.on_intentions(plan_estimate(names[0], names))   # the top model encloses every task
    w.tick()
    assert greg_node(w).engagement is Engagement.WORKING
    if len(mine) >= 2:
        inner = {t for ts in over.values() if mine[1] in ts for t in ts[:ts.index(mine[1])]}
        assert mine[0] in inner


def test_the_estimates_lengths_decide_short_or_long(server):
    """A domain intention's expected length as intention recognition reports it: a drink declared long
    there is an abandonment."""
    w = Brackets(server, follow=False)
    w.goal()
    w.run(10, until=lambda w: w.pm.goal.execution is not None and greg_node(w) is not None)
    over, names = intention_tree(w.pm.goal.execution.plan)
    w.pm.on_intentions(plan_estimate("drink_water", names, lengths={"drink_water": 600.0}))
    w.run(3)  # (it stands out for the domain's shortest action, 1 s, before it is his)
    rep = [p for p in w.plans if p.state is PlanState.REPLANNING]
    assert rep and "long (600 s > 60 s)" in rep[0].reason


def test_an_interruption_is_not_inactivity_and_its_actions_no_deviation(server):
    """While he is momentarily interrupted (under the allowed time) his node's inactivity clock stops,
    and what he does that the plan does not name (walk to the counter, take the bottle) is no deviation;
    back to work, the plan goes on without a replan."""
    w = Brackets(server, follow=False, settings=dict(inactivity_timeout=3.0, allowed_interruption=60.0))
    w.goal()
    w.run(10, until=lambda w: w.pm.goal.execution is not None and greg_node(w) is not None)
    over, names = intention_tree(w.pm.goal.execution.plan)
    w.pm.on_intentions(plan_estimate("drink_water", names))
    for what, params, post in [("move", {"agent": "greg", "location": "counter"}, ("greg", "isAt", "counter")),
                               ("take", {"agent": "greg", "object": "bottle"}, ("bottle", "isAt", "greg"))]:
        w.pm.on_action(DetectedAction(action_id=f"greg-{what}", agent="greg", action=what, parameters=params,
                                      postconditions=[Triple(subject=post[0], predicate=post[1], value=post[2])]))
        w.run(6)  # 3 s each: 6 s in all, twice the inactivity timeout
    assert greg_node(w).engagement is Engagement.INTERRUPTED
    assert not any(p.state is PlanState.REPLANNING for p in w.plans), [p.reason for p in w.plans]
    w.pm.on_intentions(plan_estimate(names[0], names))
    w.follow = True
    out = w.run(600)
    assert out is not None and out.goals[-1].state.value == "achieved"
    assert not any(p.state is PlanState.REPLANNING for p in w.plans)


def test_without_the_interruption_the_same_wait_is_inactivity(server):
    """The control of the test above: the same 6 s without an interruption fails his node (8.5)."""
    w = Brackets(server, follow=False, settings=dict(inactivity_timeout=3.0, allowed_interruption=60.0))
    w.goal()
    w.run(10, until=lambda w: w.pm.goal.execution is not None and greg_node(w) is not None)
    w.run(12)
    assert any(p.state is PlanState.REPLANNING and "within 3 s" in p.reason for p in w.plans)


def test_an_action_on_what_the_plan_names_stays_a_deviation(server):
    """Greg takes the glue the plan gives the robot: a deviation, as for an HTN plan (6.6.1)."""
    from services.plan_management.mamdp_run import MamdpRun

    w = Brackets(server, follow=False)
    w.goal()
    w.run(10, until=lambda w: w.pm.goal.execution is not None and greg_node(w) is not None)
    ex = w.pm.goal.execution
    named = {v for a in ex.streams for r in ex.remaining(a) for v in r.node.parameters.values()}
    obj = next(o for o in ("glue", "bracket1", "bracket2", "bracket3") if o in named)
    take = DetectedAction(action_id="x", agent="greg", action="take", parameters={"agent": "greg", "object": obj},
                          postconditions=[Triple(subject=obj, predicate="isAt", value="greg")])
    assert not MamdpRun.leaves_plan_alone(ex, take)
    walk = DetectedAction(action_id="y", agent="greg", action="move", parameters={"agent": "greg", "location": "counter"},
                          postconditions=[Triple(subject="greg", predicate="isAt", value="counter")])
    assert MamdpRun.leaves_plan_alone(ex, walk)
