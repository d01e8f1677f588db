"""Plan intentions in the Intention Graph while a multi-agent MDP plan runs (thesis 9.7.1).

"While performing a shared plan, we create ... a new intention for each MAMDP model in the domain.
We associate to these intentions the linked MAMDP and the context node *have a shared plan*, which
is treated as evidence with a true value. We call these intentions *plan intentions*." (9.7.1)

:class:`PlanModels` is intention recognition's copy of the domain's MAMDP hierarchy
(``reasoning/mamdp/models/<domain>.yaml``), the one ``planner/mamdp`` builds behind plan
management:

* **Where the models come from.** *Choice:* intention recognition builds the same hierarchy
  itself, from the same model file with the same code (:class:`reasoning.mamdp.policy.MamdpPlanner`),
  in a background thread started by the first MAMDP plan on ``plans/current``. Value iteration is
  deterministic, so its ``Q`` values are the planner's. The alternative, a queryable of the planner
  answering distributions, would put a bus round trip and plan management's CPU into every tick of
  recognition, and would not be there when that service restarts. The cost is one more solve of the
  hierarchy (about 1 s of CPU, docs/mamdp.md) per intention recognition process. Until it is solved
  (:attr:`PlanModels.ready`) the human's graph during the plan is the actions-only graph of
  docs/plan_management.md, as before.
* **Which model instances run.** The plan's HTN tree on ``plans/current`` (``SharedPlan.htn``): its
  root is the top model, and each ``HtnNode`` with children is a macro that ran in the horizon,
  named by its parametrised name (9.5). These are the plan intentions, one per name, so they are
  the names plan management's monitor compares with (``services/plan_management/mamdp_run.py``).
  A macro's model is found by walking the tree from the top model. The macro whose real name is
  the child's name is taken among the parent model's actions. Its sub-model is the one the
  hierarchy keeps under that name.
* **Scoring.** :func:`reasoning.mamdp.engagement.human_primitive_distribution`: formula 4.1 with the
  MAMDP's ``Q`` values, the human's share, marginalised over the other agents', macros expanded
  into their sub-models so that the scores are over his primitive actions (the Intention Graph's
  action nodes). A share ``greg.clean.surface1`` is the grounded action ``clean(greg,surface1)``
  (the domain's actions have the MAMDP's primitive names, with the agent first). Waiting,
  receiving (the other agent's give) and actions not applicable in his belief are none of his
  action nodes: their weight is left out and the rest renormalised. A plan intention that puts no
  weight on any of his action nodes (he is to wait while the robot fetches a bracket) explains no
  action of his: ``None``, posterior 0, as for an intention whose MDP finds no way to its goal
  (4.2). The top model, whose instance is always a plan intention, still explains his waiting
  there (it weighs his other actions too), and the monitor counts an enclosing plan intention of
  his task as his task.
* **A state the models cannot represent** (Greg at the counter, away from the four locations of
  9.6). *Beyond the thesis:* a plan intention then explains his way back into the task: his move to
  a location of the models, the one of least ``Q = c(move) + V(s_l)`` (``s_l``: the state with him at
  ``l``; ties share). Formula 4.1's ``V / Q`` over those moves would be nearly uniform (they differ
  by a few seconds against a task of tens), so the plan would explain a walk toward any surface as
  well as toward the table, and a domain intention whose next move is that walk (the manual) would
  outweigh it on every step of his way back (seen in ``tests/intentions/test_engagement_bus.py``).
  His expected length there is that least ``Q``; nothing is *completed* while he is away. A model
  with no state for any of his places (the glue handover with the glue on the table) has none.
* **Prior** (:func:`plan_prior`): the plan intentions together have the odds of one intention.
* **Expected lengths and completion** (:meth:`PlanModels.progress`): ``expectedCost`` of each plan
  intention's model from the state, and the plan intentions whose model has *his* goal reached
  (:func:`~reasoning.mamdp.engagement.human_goal_reached`); the recogniser puts them on the
  estimate (``IntentionEstimate.expected_lengths``, ``completed``) with the domain intentions'
  declared lengths.
"""

from __future__ import annotations

import logging
import math
import threading
from collections.abc import Mapping, Sequence

from reasoning.mamdp import names as N
from reasoning.mamdp.engagement import (HAVE_A_SHARED_PLAN, expected_length, human_goal_reached,
                                        human_primitive_distribution)
from reasoning.mamdp.errors import ModelError

from .graph import ContextNode, IntentionNode

log = logging.getLogger("intention_recognition")

def plan_prior(n: int) -> float:
    """``P(I = true | have a shared plan = true)`` of each of the ``n`` plan intentions (0 when false).

    The thesis gives no figure. The plan intentions are one engagement (his part of the shared plan)
    at the levels of the MAMDP hierarchy: how many model instances the plan has must not make him more
    likely to be working on it. With the graph's exclusive intentions (the posterior of an intention
    is proportional to its odds ``p / (1 - p)``, docs/intentions.md) each plan intention gets odds
    ``1 / n``: together they have odds 1, those of an intention at 0.5, the graph's rule for a
    context that does not move the intention (graph.py): the context decides whether plan
    intentions exist, not which of them the human follows, nor whether he follows the plan rather
    than a domain intention."""
    return 1.0 / (n + 1) if n > 0 else 0.0


CONTEXT = ContextNode(HAVE_A_SHARED_PLAN, ("false", "true"), (0.5, 0.5))
"""The context node of every plan intention, observed true while the plan runs (9.7.1)."""


def plan_node(name: str, n: int) -> IntentionNode:
    """The Intention Graph node of one of ``n`` plan intentions: its only parent is *have a shared plan*."""
    return IntentionNode(name, (HAVE_A_SHARED_PLAN,), {("false",): 0.0, ("true",): plan_prior(n)})


def tree_names(htn) -> list[tuple[str, str | None]]:
    """``(name, parent name)`` of each plan intention of an HTN tree, root first, one per name."""
    out: list[tuple[str, str | None]] = []
    seen: set[str] = set()

    def walk(n, parent: str | None) -> None:
        if not n.children:
            return
        if n.name not in seen:
            seen.add(n.name)
            out.append((n.name, parent))
        for c in n.children:
            walk(c, n.name)

    if htn is not None:
        walk(htn, None)
    return out


def _mean(dists: Sequence[Mapping[str, float] | None]) -> dict[str, float] | None:
    """The mean of the distributions that exist (None if none does), renormalised."""
    got = [d for d in dists if d is not None]
    if not got:
        return None
    out: dict[str, float] = {}
    for d in got:
        for a, p in d.items():
            out[a] = out.get(a, 0.0) + p / len(got)
    total = sum(out.values())
    return {a: p / total for a, p in out.items()} if total > 0 else None


def model_state(state: Mapping[tuple[str, str], object], aliases: Mapping[str, str]) -> dict[tuple[str, str], str]:
    """A belief state as the MAMDP's real state: values as strings (booleans lower case), subjects
    renamed by the model file's ``aliases`` (``reasoning.mamdp.interface.real_state``)."""
    out: dict[tuple[str, str], str] = {}
    aliased: dict[tuple[str, str], str] = {}
    for (s, p), v in state.items():
        value = str(v).lower() if isinstance(v, bool) else str(v)
        if s in aliases:
            aliased[(aliases[s], p)] = value
        else:
            out[(s, p)] = value
    for k, v in aliased.items():
        out.setdefault(k, v)
    return out


def action_id(share: str) -> str:
    """The grounded action of one agent's MAMDP share: ``greg.clean.surface1`` -> ``clean(greg,surface1)``."""
    parts = N.parts(share)
    return f"{parts[1]}({','.join([parts[0], *parts[2:]])})"


class PlanModels:
    """The domain's MAMDP hierarchy in intention recognition (see the module docstring)."""

    def __init__(self, domain_name: str, *, background: bool = True) -> None:
        self.domain_name = domain_name
        self.background = background
        self.planner = None
        self.error: str | None = None
        self._thread: threading.Thread | None = None
        self._ready = threading.Event()
        self._tasks: list[str] = []
        self._agents: tuple[str, ...] = ()
        self._tree: list[tuple[str, str | None]] = []
        self._memo: dict = {}

    @property
    def ready(self) -> bool:
        return self._ready.is_set() and self.planner is not None

    @property
    def names(self) -> list[str]:
        """The plan intentions of the current plan (empty without a MAMDP plan)."""
        return [n for n, _ in self._tree]

    # -- the plan ---------------------------------------------------------------------------------
    def set_plan(self, plan, tasks: Sequence[str] = (), state: Mapping | None = None) -> None:
        """The plan on ``plans/current`` (None: no MAMDP plan runs). ``tasks``: the domain goals' tasks;
        the top model is the one whose name the plan's root has (``robot.assembleallbrackets-greg...``
        is ``assemble_all_brackets``). ``state``: the state to explore the top model from when the
        hierarchy is first built (in the background)."""
        if plan is None or plan.htn is None:
            self._tree, self._agents = [], ()
            return
        self._tree = tree_names(plan.htn)
        self._agents = tuple(s.agent for s in plan.streams)
        self._memo.clear()
        if self._thread is None and not self._ready.is_set():
            self._tasks = list(tasks)
            if self.background:
                self._thread = threading.Thread(target=self._build, args=(dict(state or {}),),
                                                name="plan-intentions", daemon=True)
                self._thread.start()
            else:
                self._build(dict(state or {}))

    def _build(self, state: Mapping) -> None:
        from reasoning.mamdp import spec
        from reasoning.mamdp.policy import MamdpPlanner

        try:
            library = spec.load(self.domain_name)
            planner = MamdpPlanner(library, self._top_of(library))
            real = model_state(state, library.aliases)
            if real and self._agents:
                try:
                    planner.solve(real, list(self._agents))
                except ModelError as exc:  # a state the models do not have: solved at the first query
                    log.info("plan intentions: not solved from the plan's state (%s)", exc)
            self.planner = planner
        except (ModelError, OSError, KeyError) as exc:
            self.error = str(exc)
            log.warning("plan intentions: no multi-agent MDP models for '%s': %s", self.domain_name, exc)
        finally:
            self._ready.set()

    def _top_of(self, library) -> str:
        """The domain goal task whose model the plan's root instantiates (the root's verb parts)."""
        root = self._tree[0][0] if self._tree else ""
        want = N.parts(N.split_agents(root)[0])[1:] if root else []
        tasks = [t for t in getattr(self, "_tasks", []) if t in library.models]
        for t in tasks:
            if N.parts(N.split_agents(library.models[t].name)[0])[1:] == want:
                return t
        if not tasks:
            raise ModelError(f"no goal task of the domain is a model of {library.source}")
        return tasks[0]

    def wait(self, timeout: float | None = None) -> bool:
        """Wait for the background build (tests); True once the models are there."""
        self._ready.wait(timeout)
        return self.ready

    # -- scores -------------------------------------------------------------------------------------
    def bounds(self, real: Mapping) -> dict[str, object]:
        """The model instance (a :class:`~reasoning.mamdp.hierarchy.Bound`) of each plan intention that
        can be found in ``real`` (the top model explored from it)."""
        if not self.ready or not self._tree:
            return {}
        planner = self.planner
        try:
            top = planner.solve(real, list(self._agents))
        except ModelError:
            return {}
        out: dict[str, object] = {self._tree[0][0]: top}
        for name, parent in self._tree[1:]:
            pb = out.get(parent)
            if pb is None:
                continue
            for a, action in enumerate(pb.model.actions):
                if action.is_macro and N.convert_real(action.name, pb.space.parameters) == name:
                    sub = planner.hierarchy.sub_model(pb.model, a, pb.space)
                    if sub is not None:
                        out[name] = sub
                    break
        return out

    def distributions(self, state: Mapping, human: str, ids: Sequence[str]) -> dict[str, dict[str, float] | None]:
        """``P(a | I)`` over the action nodes ``ids`` for every plan intention of the plan (None: the model
        cannot score this state). Empty while the models are not solved or no MAMDP plan runs.

        Where ``human``'s belief puts another agent of the plan at no place of the models (he last saw
        the robot walking, and has not seen it arrive; or it is walking now), the answer is the mean
        over that agent's places (:meth:`placed`)."""
        if not self.ready or not self._tree:
            return {}
        real = model_state(state, self.planner.library.aliases)
        key = (tuple(sorted(real.items())), human, tuple(ids), tuple(self.names))
        if key in self._memo:
            return self._memo[key]
        variants = self.placed(real, human)
        if len(variants) == 1:
            out = self._distributions(variants[0], human, ids)
        else:
            outs = [self._distributions(v, human, ids) for v in variants]
            out = {n: _mean([o[n] for o in outs]) for n in self.names}
        if len(self._memo) > 256:
            self._memo.clear()
        self._memo[key] = out
        return out

    def placed(self, real: Mapping, human: str) -> list[dict]:
        """``real`` with every *other* agent of the plan at a place of the models.

        *Beyond the thesis* (9.6's models have an agent at one of four locations, nothing in between):
        an agent whose place in ``human``'s belief is none of the models' values, because he did not see
        it arrive or it is on its way, is at each of the models' locations with equal probability, a
        uniform belief over what the models can represent; the plan intentions' scores are then the
        mean over those states (the robot's place changes little of what *his* part is). ``[real]``
        when every other agent is at a location of the models."""
        out = [dict(real)]
        for agent in self._agents:
            if agent == human:
                continue
            var = self._place_variable(agent)
            place = real.get((agent, "isAt"))
            if var is None or place is None or str(place) in var.by_real:
                continue
            out = [{**st, (agent, "isAt"): loc} for st in out for loc in sorted(var.domain)]
        return out

    def _distributions(self, real: Mapping, human: str, ids: Sequence[str]) -> dict[str, dict[str, float] | None]:
        out: dict[str, dict[str, float] | None] = {n: None for n in self.names}
        back = self.ways_back(real, human)
        if back is not None:  # away from the models' locations: his way back into the task (module docstring)
            for name, q in back.items():
                best = min(q.values(), default=float("inf"))
                d = {f"{human}.move.{loc}": 1.0 for loc, c in q.items() if c <= best + 1e-9} if math.isfinite(best) else None
                out[name] = None if d is None else self.on_actions(d, ids)
            return out
        bounds = self.bounds(real)
        memo: dict = {}
        for name, bound in bounds.items():
            try:
                d = human_primitive_distribution(self.planner.hierarchy, bound, real, human, memo)
            except ModelError:
                d = None
            out[name] = None if d is None else self.on_actions(d, ids)
        return out

    def ways_back(self, real: Mapping, human: str) -> dict[str, dict[str, float]] | None:
        """While ``human`` is away from the models' locations (his ``isAt`` is none of the top model's
        values): per plan intention, the cost ``Q`` of each move back to one of them, ``c(move) + V(s_l)``
        with ``s_l`` the state with him at ``l`` (finite ones only). None when he is not away."""
        var = self._place_variable(human)
        place = real.get((human, "isAt"))
        if var is None or place is None or str(place) in var.by_real:
            return None
        move = self.planner.library.primitives.get("move")
        step = move.cost if move is not None else 0.0
        entries = {loc: {**real, (human, "isAt"): loc} for loc in sorted(var.domain)}
        bounds = next((b for b in (self.bounds(st) for st in entries.values()) if b), {})
        out: dict[str, dict[str, float]] = {}
        for name, bound in bounds.items():
            q: dict[str, float] = {}
            for loc, st in entries.items():
                try:
                    i = bound.state_index(st)
                except ModelError:
                    continue
                v = float(bound.model.value[i]) if i >= 0 else float("inf")
                if math.isfinite(v):
                    q[loc] = step + v
            out[name] = q
        return out

    def _place_variable(self, human: str):
        """The top model's variable of ``human``'s place (its values: the models' locations)."""
        key = ("place", human, self._agents)
        if key not in self._memo:
            space = self.planner.hierarchy.space(self.planner.top_slots(list(self._agents)))
            self._memo[key] = next((v for v in space.variables if v.real == (human, "isAt")), None)
        return self._memo[key]

    def progress(self, state: Mapping, human: str) -> tuple[dict[str, float], list[str]]:
        """Each plan intention's expected length (``expectedCost`` of its model from ``state``, seconds,
        9.7.1) and the plan intentions whose model is in a goal state there for ``human`` (*completed*,
        9.7.1: his own goal in the model, :func:`~reasoning.mamdp.engagement.human_goal_reached`). A
        model without the state (Greg at the counter) has neither. Empty without solved models."""
        if not self.ready or not self._tree:
            return {}, []
        real = model_state(state, self.planner.library.aliases)
        key = ("progress", tuple(sorted(real.items())), tuple(self.names), human)
        if key in self._memo:
            return self._memo[key]
        variants = self.placed(real, human)
        if len(variants) > 1:  # another agent at no place of the models: the mean over its places (placed)
            got = [self._progress(v, human) for v in variants]
            lengths = {n: sum(g[0][n] for g in got) / len(got) for n in self.names if all(n in g[0] for g in got)}
            done = [n for n in self.names if all(n in g[1] for g in got)]
        else:
            lengths, done = self._progress(real, human)
        self._memo[key] = (lengths, done)
        return lengths, done

    def _progress(self, real: Mapping, human: str) -> tuple[dict[str, float], list[str]]:
        lengths: dict[str, float] = {}
        done: list[str] = []
        back = self.ways_back(real, human)
        if back is not None:  # away: the way back, then the task (none is completed there)
            lengths = {n: min(q.values()) for n, q in back.items() if q}
            return lengths, done
        for name, bound in self.bounds(real).items():
            try:
                i = bound.state_index(real)
            except ModelError:
                continue
            if i < 0:
                continue
            if human_goal_reached(bound, real, human):
                done.append(name)
            length = expected_length(bound, real)
            if math.isfinite(length):
                lengths[name] = length
        return lengths, done

    @staticmethod
    def on_actions(dist: Mapping[str, float], ids: Sequence[str]) -> dict[str, float] | None:
        """A distribution over shares as one over the action nodes (see the module docstring)."""
        by_id: dict[str, float] = {}
        for share, p in dist.items():
            aid = action_id(share)
            if aid in ids:
                by_id[aid] = by_id.get(aid, 0.0) + p
        total = sum(by_id.values())
        if total <= 0:
            return None
        return {a: by_id.get(a, 0.0) / total for a in ids}
