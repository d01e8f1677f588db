"""The planner interface of 6.2.2 on the multi-agent MDP: ``PlanRequest`` in, ``SharedPlan`` out (9.7).

:class:`MamdpInterface` is what ``planner/mamdp`` answers (served by plan management through its
registry of planners). For a request it

* finds the model file of the request's domain (``reasoning/mamdp/models/<domain name>.yaml``) and
  the top model: the ``task`` of the requested goal (the brackets domain's ``assemble_brackets``
  has task ``assemble_all_brackets``);
* reads the real state from the robot's world facts (``world_facts``, else the robot's belief
  model): ``(subject, predicate) -> value``, renaming the subjects the model file lists under
  ``aliases`` (the furniture ``work_surface1`` carries the status of the surface ``surface1``);
* solves (once per model file and agents; later requests reuse the hierarchy and extend the top
  model if the state is new to it) and answers the plan of ``horizon`` policy steps
  (:func:`reasoning.mamdp.plan.to_shared_plan`).

:meth:`MamdpInterface.prepare` builds the hierarchy of a domain's goals on a background thread
(plan management calls it at start, with the scenario's agents); a request of a goal whose
hierarchy is being built waits for it, so nothing is built twice.

Problems raise :class:`RequestError` with the :class:`~schemas.enums.PlanErrorKind` to answer.
The request's ``budget.max_seconds`` bounds the CPU time of a build; a build stopped by it keeps
the sub-models it finished, so the next request goes on from there.
"""

from __future__ import annotations

import logging
import threading
import time
from collections.abc import Mapping

from schemas.enums import PlanErrorKind
from schemas.plans import PlanRequest, SearchStats, SharedPlan

from . import spec
from .compiled import TimeCap
from .errors import ModelError
from .plan import to_shared_plan
from .policy import DEFAULT_HORIZON, MamdpPlanner

log = logging.getLogger("reasoning.mamdp")


class RequestError(ModelError):
    """A request the MAMDP cannot plan: ``kind`` says which :class:`PlanErrorKind`."""

    def __init__(self, kind: PlanErrorKind, text: str):
        super().__init__(text)
        self.kind = kind


def real_state(request: PlanRequest, aliases: Mapping[str, str] | None = None) -> dict[tuple[str, str], str]:
    """The real state of a request: its world facts (holding now) overridden by the robot's belief model
    (as the plan manager's robot state, 8.3: the effects of the tasks it just did are there before
    situation assessment sees them), subjects renamed by ``aliases``."""
    facts = list(request.world_facts) + list(request.beliefs.get(request.robot, []))
    state: dict[tuple[str, str], str] = {}
    aliased: dict[tuple[str, str], str] = {}
    for f in facts:
        if f.until is not None:
            continue
        value = str(f.value).lower() if isinstance(f.value, bool) else str(f.value)
        if aliases and f.subject in aliases:
            aliased[(aliases[f.subject], f.predicate)] = value
        else:
            state[(f.subject, f.predicate)] = value
    for k, v in aliased.items():
        state.setdefault(k, v)
    return state


class MamdpInterface:
    """``PlanRequest`` -> ``SharedPlan`` with the MAMDP planner of a domain's model file."""

    name = "mamdp"

    def __init__(self, horizon: int = DEFAULT_HORIZON):
        self.horizon = horizon
        self._planners: dict[tuple[str, str], MamdpPlanner] = {}
        self._lock = threading.Lock()
        self._runs: dict[tuple, list[tuple[dict, list]]] = {}
        """Per (domain, goal id, agents): the last answer's steps as (state before, stack before)."""
        self._ready: dict[tuple[str, str], threading.Event] = {}
        """Per (domain, top model) being prepared: set once its background build is over."""

    def prepare(self, domain, agents: list[str]) -> threading.Thread | None:
        """Build, on a daemon thread, the hierarchy of every goal of ``domain`` whose task is a model
        of its model file, for ``agents`` (those the file knows). Returns the thread (None: nothing
        to build). A build error is logged; the first request then builds what is missing itself."""
        try:
            library = spec.load(domain.name)
        except ModelError:
            return None
        agents = [a for a in agents if a in library.agents]
        tops = sorted({g.task for g in domain.goals.values() if g.task in library.models})
        if not agents or not tops:
            return None
        jobs = []
        with self._lock:
            for top in tops:
                if (domain.name, top) not in self._ready:
                    self._ready[(domain.name, top)] = threading.Event()
                    jobs.append(top)
        if not jobs:
            return None

        def build() -> None:
            for top in jobs:
                try:
                    self.planner(domain.name, top).prepare(agents)
                except Exception:   # the request builds it then, and answers the error if it is one
                    log.exception("preparing the MAMDP hierarchy of %s/%s failed", domain.name, top)
                finally:
                    self._ready[(domain.name, top)].set()

        thread = threading.Thread(target=build, name=f"mamdp-prepare-{domain.name}", daemon=True)
        thread.start()
        return thread

    def planner(self, domain_name: str, top: str) -> MamdpPlanner:
        key = (domain_name, top)
        with self._lock:
            if key not in self._planners:
                try:
                    library = spec.load(domain_name)
                except ModelError as exc:
                    raise RequestError(PlanErrorKind.BAD_REQUEST,
                                       f"domain '{domain_name}' has no multi-agent MDP models: {exc}") from None
                if top not in library.models:
                    raise RequestError(PlanErrorKind.UNKNOWN_GOAL,
                                       f"'{top}' is not a model of {library.source} (models: {sorted(library.models)})")
                self._planners[key] = MamdpPlanner(library, top)
            return self._planners[key]

    def _stack_for(self, key: tuple, state, top) -> list | None:
        """The running models' stack to go on with (hierarchical execution, A.2): the goal's last answer
        had a step whose state before it is ``state`` (on the variables its steps and the top model
        read): that step's stack. Otherwise none: the policy starts again from the top model."""
        run = self._runs.get(key)
        if not run:
            return None
        keys = {v.real for v in top.space.variables}
        for before, _ in run:
            keys |= set(before)
        changed = set()
        for (b1, _), (b2, _) in zip(run, run[1:]):
            changed |= {k for k in keys if b1.get(k) != b2.get(k)}
        keys = {v.real for v in top.space.variables} | changed
        for before, stack in reversed(run):
            if all(state.get(k) == before.get(k) for k in keys):
                return stack
        return None

    @staticmethod
    def _check_present(planner: MamdpPlanner, state, agents: list[str]) -> None:
        """An agent of the request away from the models' locations (Greg at the counter for his drink,
        9.7.1): the models have no state for that, and the policy is not asked (``bad_request``, with
        where he is). The plan manager keeps the plan it executes and asks again when he is back."""
        space = planner.hierarchy.space(planner.top_slots(agents))
        for v in space.variables:
            agent, attribute = v.real
            if agent in agents and attribute == "isAt" and (x := state.get(v.real)) is not None \
                    and str(x) not in v.by_real:
                raise RequestError(PlanErrorKind.BAD_REQUEST,
                                   f"{agent} is at {x}, away from the locations of the models "
                                   f"({', '.join(sorted(v.domain))}): the policy is not asked while "
                                   f"{agent} is away")

    def plan(self, request: PlanRequest, domain) -> SharedPlan:
        """Answer ``request`` on ``domain`` (a :class:`schemas.domain.Domain`); raises :class:`RequestError`."""
        t0 = time.perf_counter()
        goal = domain.goals.get(request.goal)
        if goal is None:
            raise RequestError(PlanErrorKind.UNKNOWN_GOAL,
                               f"unknown goal '{request.goal}' (goals of {domain.name}: {sorted(domain.goals)})")
        planner = self.planner(domain.name, goal.task)
        ready = self._ready.get((domain.name, goal.task))
        if ready is not None:
            ready.wait()        # its background build (prepare): built once, not twice at once
        library = planner.library
        unknown = [a for a in request.agents if a not in library.agents]
        if unknown:
            raise RequestError(PlanErrorKind.BAD_REQUEST,
                               f"agents {unknown} are not agents of {library.source} ({library.agents})")
        state = real_state(request, library.aliases)
        self._check_present(planner, state, list(request.agents))
        h = planner.hierarchy
        h.deadline = time.thread_time() + request.budget.max_seconds
        try:
            top = planner.solve(state, request.agents)
            run_key = (domain.name, request.goal_id, tuple(request.agents))
            stack = self._stack_for(run_key, state, top) if request.goal_id else None
            stacks: list = []
            steps = planner.horizon(state, request.agents, self.horizon, stack=stack, stacks=stacks)
            if request.goal_id:
                self._runs[run_key] = [(st.before, sk) for st, sk in zip(steps, stacks)]
        except TimeCap as exc:
            raise RequestError(PlanErrorKind.BUDGET, f"the multi-agent MDP is not solved within the budget "
                                                     f"({request.budget.max_seconds} s): {exc}") from None
        except ModelError as exc:
            text = str(exc)
            kind = PlanErrorKind.NO_PLAN if "dead end" in text else PlanErrorKind.BAD_REQUEST
            raise RequestError(kind, text) from None
        finally:
            h.deadline = None
        value = float(top.model.value[top.state_index(state)])
        if value == float("inf"):
            raise RequestError(PlanErrorKind.NO_PLAN, f"{top.parametrized_name}: the goal cannot be reached from "
                                                      "this state")
        elapsed = (time.perf_counter() - t0) * 1000.0
        return to_shared_plan(steps, plan_id=f"plan-{request.request_id}", agents=list(request.agents),
                              top_name=top.parametrized_name, cost=value, domain=domain,
                              goal_id=request.goal_id, modality=request.modality, request_id=request.request_id,
                              stats=SearchStats(elapsed_ms=round(elapsed, 3)),
                              reason="" if steps else "the goal holds")
