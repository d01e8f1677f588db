"""A simulated human who follows the shared plan (thesis 6.5): the ``follow_plan`` timeline step.

The step reads the latest ``plans/current`` the simulator heard and does, one after the other, the
nodes of the human's own stream as their causal links come to hold, so that a coworker run does not
depend on tuned timings:

* a node of his whose state is ``running`` is one the plan manager monitors: its causal links
  held. He waits ``delay`` seconds (default 0.5), checks it is still his next node (a replan may
  have changed the plan), and does it with the matching motion: ``take`` (a take), ``throw`` (an
  ``act throw`` into the bin), ``place``, a ``give`` to the robot (he holds it out until the
  gripper takes it) or to another human; an action observed on the body (``move``) is a walk to
  its target, ending inside the location (the move's ``isAt``, as the robot's move does); one
  that puts an object he holds at his place (the brackets domain's ``fix``) is a ``place`` of it
  there; any other action of the domain is an ``act`` at its target (``clean``,
  ``glue``: the hand on the surface he stands at);
* a joint node in which the robot gives him an object starts when the task executor runs it
  (``running``): he takes the object from the robot's hand (7.5);
* ``nodes: N`` stops after N nodes: "he stops doing his part" (8.5);
* a node he did is not done again while the plan still shows it as his next one (intention
  recognition has not inferred it yet); once the plan moves on, the same action later in his
  stream is a new node (the brackets domain's second ``move`` to his surface, after a handover);
* the step ends when the plan has ended (succeeded, failed, abandoned): a replan may give him more
  to do while it runs; it fails after ``timeout`` seconds in a row with nothing to do.

Each node he does is told as ground truth when it completes (``actions/ground_truth``); the
plan manager never sees it: it monitors what intention recognition infers (6.6.1).
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import TYPE_CHECKING

from schemas.enums import PlanState, TaskState
from schemas.plans import PlanNode, SharedPlan
from schemas.scenario import Step

from .state import SimError

if TYPE_CHECKING:
    from .timeline import StepRun, Timeline

PLAN_STEPS = frozenset({"follow_plan"})
DEFAULT_DELAY = 0.5
"""Seconds a follower waits once a node of his may start (a person does not react at once)."""
ENDED = (PlanState.SUCCEEDED, PlanState.FAILED, PlanState.ABANDONED)


def _key(node: PlanNode) -> tuple:
    return (node.task, tuple(sorted(node.parameters.items())))


def next_node(plan: SharedPlan, human: str, robot: str, done: set[tuple]) -> PlanNode | None:
    """His node to do now: the first of his stream not yet succeeded, if it may start (``running``)."""
    stream = next((s for s in plan.streams if s.agent == human), None)
    if stream is None:
        return None
    for n in stream.nodes:
        if n.state is TaskState.SUCCEEDED or _key(n) in done:
            continue
        if n.state not in (TaskState.RUNNING, TaskState.PAUSED):
            return None
        if robot in n.agents and not (n.joint and n.task == "give"):
            return None  # the robot executes it; a joint node other than a handover needs nothing of him
        return n
    return None


def _first_remaining(plan: SharedPlan, human: str) -> PlanNode | None:
    """The first node of his stream that has not succeeded."""
    stream = next((s for s in plan.streams if s.agent == human), None)
    return next((n for n in stream.nodes if n.state is not TaskState.SUCCEEDED), None) if stream else None


def _puts_down(action, p: dict, state, human: str) -> str | None:
    """The object he holds that ``action`` puts at a place (``[$bracket, isAt, $surface]`` of the
    brackets domain's fix), or None."""
    if action is None or state is None:
        return None
    for post in action.postconditions:
        s, pred, v = post
        if pred == "isAt" and isinstance(s, str) and s.startswith("$") and isinstance(v, str) and v.startswith("$") \
                and v[1:] not in p and state.holds(human, p.get(s[1:])):
            return p.get(s[1:])
    return None


def substep(node: PlanNode, human: str, robot: str, domain, state=None) -> tuple[Step, str]:
    """The timeline step that does ``node`` as ``human``, and the target it acts on.

    ``state`` (the simulator's :class:`~sim.state.WorldState`), when given, tells where he stands:
    an action whose target the preconditions bind to his place (fix: the surface he is at) acts on
    it, and one that puts an object he holds there is a ``place`` of it."""
    p = node.parameters
    action = domain.actions.get(node.task)
    if node.task == "give":
        giver, receiver, obj = p.get("agent"), p.get("receiver"), p.get("object")
        if receiver == human and giver is not None:
            return Step(do="take", agent=human, object=obj, action="give", parameters=dict(p)), obj or ""
        return Step(do="act", agent=human, action="give", target=receiver, object=obj, parameters=dict(p)), receiver or ""
    if node.task == "take":
        return Step(do="take", agent=human, object=p.get("object"), action="take", parameters=dict(p)), p.get("object", "")
    if node.task == "put_in" and action is not None:  # into a container: the object goes in (the cooking domain)
        container = p.get(action.target[1:])
        return Step(do="put_in", agent=human, object=p.get("object"), target=container, action="put_in",
                    parameters=dict(p)), container or ""
    if node.task == "place":
        return Step(do="place", agent=human, object=p.get("object"), target=p.get("surface"), action="place",
                    parameters=dict(p)), p.get("surface", "")
    target = None
    if action is not None and action.target.startswith("$"):
        target = p.get(action.target[1:])
        if target is None and state is not None and human in state.agents:
            target = state.location_of(state.agents[human].xy)  # bound by [$agent, isAt, $surface]
    if action is not None and action.observation == "body" and target is not None:
        return Step(do="walk_to", agent=human, action=node.task, target=target, parameters=dict(p)), target
    put = _puts_down(action, p, state, human)
    if put is not None and target is not None:
        return Step(do="place", agent=human, object=put, target=target, action=node.task, parameters=dict(p)), target
    return Step(do="act", agent=human, action=node.task, target=target, object=p.get("object"),
                parameters=dict(p)), target or ""


def motion(timeline: "Timeline", run: "StepRun", agent) -> Iterator[None]:
    """The ``follow_plan`` step of ``agent`` (see the module docstring)."""
    from .timeline import StepRun

    sim = timeline.sim
    step = run.step
    dt = sim.dt
    delay = step.delay if step.delay is not None else DEFAULT_DELAY
    limit = step.nodes
    robot = sim.robot.id
    done: set[tuple] = set()
    count = 0
    idle = 0.0
    seen_active = False
    while limit is None or count < limit:
        heard = sim.heard.plan
        plan = heard[1] if heard is not None else None
        if plan is not None and plan.state in ENDED and seen_active:
            return
        if plan is not None and plan.state in (PlanState.EXECUTING, PlanState.REPLANNING):
            seen_active = True
        if plan is not None:  # a node he did counts as done until the plan shows it succeeded (or moves on)
            first = _first_remaining(plan, agent.id)
            done = {k for k in done if first is not None and _key(first) == k}
        node = next_node(plan, agent.id, robot, done) if plan is not None and plan.state is PlanState.EXECUTING else None
        if node is None:
            if step.timeout is not None and idle >= step.timeout - 1e-9:
                raise SimError(f"the plan gave {agent.id} nothing to do for {step.timeout:g} s")
            yield
            idle += dt
            continue
        waited = 0.0
        while waited < delay - 1e-9:
            yield
            waited += dt
        heard = sim.heard.plan
        again = next_node(heard[1], agent.id, robot, done) if heard is not None else None
        if again is None or _key(again) != _key(node):
            continue  # the plan changed meanwhile
        sub, target = substep(node, agent.id, robot, sim.domain, sim.state)
        sub_run = StepRun(index=f"{run.index}.{count + 1}", step=sub)  # type: ignore[arg-type]
        sub_run.started = sim.time
        kind = sub.do
        if kind == "walk_to" and target in sim.state.locations:
            # a move's effect is his isAt: like the robot's move, it ends inside the location
            yield from timeline._walk_near(agent, target, reach=False, inside=True)
        else:
            yield from getattr(timeline, f"_do_{kind}")(sub_run, agent, target or None)
        sim.tell_action(sub_run, node.task, sim.time)
        done.add(_key(node))
        count += 1
        idle = 0.0
