"""Continuous intention and action inference for one monitored human (4.2.4, 4.2.5, 4.3.1, 4.5).

Each tick :meth:`HumanRecognizer.step`:

1. takes the human's belief model (or the robot's, ``belief_source='robot'``, test 3 of 4.4.4)
   with the postconditions of actions it detected but belief management has not applied yet;
2. lists the action nodes (the human's actions applicable in that belief) and ``P(a | I_i)`` from
   the cached human MDPs; rebuilds the Intention Graph only when these change, that is when an
   action was performed (4.2);
3. sets the evidence (contexts, observation classes from the poses) and infers the posteriors;
4. selects the most likely intention and action with the thresholds delta_1 / delta_2 (4.2.4);
5. detects a performed action when the selected action's geometry agrees: the hand within sigma of
   the target (``hand``), the body within the place (``body``), or the hand coming within sigma and
   then leaving (``approach_leave``);
6. looks for a divergent belief behind the selected action of the selected intention (4.3.1).

Inference never stops once an intention is selected, so a human who changes his mind is followed
(4.5). With ``use_intentions=False`` the graph has only actions and observations (4.2.5).

**Beliefs.** The human's belief is what belief management publishes on ``beliefs/{human}``, and
nothing else: how his model starts (5.2.2.1, the scenario's ``initial_beliefs``) is a rule of
belief management (3.5), so that every service sees the same belief of the same person. The only
addition is the short overlay of the postconditions of actions this recogniser detected and
belief management has not applied yet (``PENDING_SECONDS``).
"""

from __future__ import annotations

import logging
import math
from collections.abc import Mapping
from dataclasses import dataclass, field

from reasoning import logic
from reasoning.mamdp.engagement import HAVE_A_SHARED_PLAN
from schemas.actions import DetectedAction, Triple
from schemas.domain import Domain
from schemas.facts import Divergence
from schemas.intentions import DivergentBeliefWarning, IntentionEstimate

from .divergence import FoundBy, facts_signature, search, warning_text
from .entities import ApplicableCache, GroundedAction
from .graph import ActionNode, GraphError, IntentionGraph, contexts_of, intention_nodes
from .mdp import HumanMDP, MDPCache
from .observations import PART, PoseTracker, observation_kinds
from .plan_intentions import CONTEXT as PLAN_CONTEXT
from .plan_intentions import plan_node

log = logging.getLogger("intention_recognition")

PENDING_SECONDS = 3.0
"""How long a detected action's postconditions are re-applied over incoming belief models."""

ARM_SECONDS = 10.0
"""Approach-and-leave: how long the hand may stay at the target, the action kept even if the
belief model briefly stops allowing it (a hand occluding the glass it fills)."""

SELECTION_MEMORY = 1.0
"""Seconds the most likely action stays a candidate for detection after the IG last selected it:
the hand slows down at the target, which weakens the 'toward' evidence just when the geometry
agrees."""


def select(probs: Mapping[str, float], delta1: float, delta2: float) -> tuple[str | None, bool]:
    """The most likely node and whether it passes the rules of 4.2.4.

    ``P(n) > delta_1`` and ``P(n) > P(b) + delta_2`` for every brother ``b``.
    """
    if not probs:
        return None, False
    best = max(sorted(probs), key=lambda k: probs[k])
    p = probs[best]
    if p <= 0:
        return None, False
    ok = p > delta1 and all(p > q + delta2 for k, q in probs.items() if k != best)
    return best, ok


@dataclass
class Pending:
    postconditions: list[tuple]
    until: float


@dataclass
class StepResult:
    estimate: IntentionEstimate
    detected: list[DetectedAction] = field(default_factory=list)
    warning: DivergentBeliefWarning | None = None


def _lists(x):
    """Nested tuples as nested lists (JSON)."""
    return [_lists(v) for v in x] if isinstance(x, (tuple, list)) else x


def _tuples(x):
    """Nested lists as nested tuples (the graph key as computed)."""
    return tuple(_tuples(v) for v in x) if isinstance(x, list) else x


class HumanRecognizer:
    """The Intention Graph of one human over time, with action detection and divergence search."""

    def __init__(self, domain: Domain, entities: Mapping[str, list[str]], human: str, tracker: PoseTracker,
                 mdps: MDPCache | None = None, *, robot: str = "robot", belief_source: str = "human",
                 use_intentions: bool = True, location_radius: Mapping[str, float] | None = None,
                 intentions: list[str] | None = None) -> None:
        if belief_source not in ("human", "robot"):
            raise ValueError(f"belief_source must be 'human' or 'robot', got '{belief_source}'")
        self.domain = domain
        self.entities = {t: list(v) for t, v in entities.items()}
        self.human = human
        self.robot = robot
        self.tracker = tracker
        self.mdps = mdps or MDPCache()
        self._applicable = ApplicableCache(domain, self.entities, human)
        self._mdp_of: dict[str, HumanMDP] = {}
        self.belief_source = belief_source
        self.use_intentions = use_intentions and bool(domain.intentions)
        self.settings = domain.recognition
        self.location_radius = dict(location_radius or {})
        self.beliefs: dict[str, dict[tuple[str, str], object]] = {}
        self.present = True
        self.pending: list[Pending] = []
        self.ctx_nodes = contexts_of(domain)
        unknown = sorted(set(intentions or ()) - set(domain.intentions))
        if unknown:
            raise ValueError(f"unknown intention(s) {unknown}; the domain '{domain.name}' has {sorted(domain.intentions)}")
        self.int_nodes = [n for n in intention_nodes(domain) if intentions is None or n.name in intentions] \
            if self.use_intentions else []
        self.use_intentions = bool(self.int_nodes)
        self.with_intentions = self.use_intentions
        """Whether the graph has intention nodes outside a shared plan (the scenario's setting)."""
        self.in_plan = False
        self.plan_models = None
        """:class:`~.plan_intentions.PlanModels` while a multi-agent MDP plan with a stream for him runs
        (9.7.1): its model instances are plan intentions of his graph (:meth:`set_plan_models`)."""
        self.help: dict[tuple[str, str], object] = {}
        self.perception: dict[tuple[str, str], object] = {}
        self.uses_perception = any(
            isinstance(c, list) and ":" in str(c[1])
            for a in domain.actions.values() if "human" in a.agents for c in a.preconditions)
        """The domain's human actions name perception relations (``isReachableBy:$agent``, 8.3): the
        applicable actions are then found in his belief plus the pairwise facts of ``world/facts``."""
        self.graph: IntentionGraph | None = None
        self.graph_key: tuple | None = None
        self.graph_builds = 0
        self._key_json: tuple | None = None
        self.armed: dict[str, tuple[GroundedAction, float]] = {}
        self.blocked: dict[str, tuple[float, float, float]] = {}
        self.reaching: set[str] = set()
        """Blocked actions on a surface's top released with the arm at rest: they need a reach out."""
        self.selected_at: dict[str, float] = {}
        self.last_detected: tuple[str, float] | None = None
        self.warned: set[tuple] = set()
        self.counter = 0

    # -- restart (issue 18.2) -----------------------------------------------------------------
    def state(self) -> dict:
        """What this recognizer must keep across a restart, JSON-able: the action counter (ids
        such as ``greg-1-take`` are never reused), the warnings already given, what detection
        has armed, blocked and selected, the postconditions pending, and the graph's key (the
        graph itself is rebuilt from it). Beliefs are not kept: belief management re-publishes
        them every tick."""
        def action(g: GroundedAction) -> list:
            return [g.id, g.name, [list(b) for b in g.binding], g.target, [list(b) for b in g.bound]]

        warned = []
        for sig in self.warned:
            if len(sig) == 2:
                warned.append(["facts", sig[0], sorted(list(x) for x in sig[1])])
            else:
                warned.append(["other", sig[0], getattr(sig[1], "value", sig[1]), sig[2]])
        return {
            "counter": self.counter, "present": self.present, "in_plan": self.in_plan,
            "warned": sorted(warned, key=repr),
            "pending": [[[list(x) for x in p.postconditions], p.until] for p in self.pending],
            "graph_key": self._graph_key_json(),
            "armed": [[aid, action(g), t] for aid, (g, t) in self.armed.items()],
            "blocked": [[aid, list(p)] for aid, p in self.blocked.items()],
            "reaching": sorted(self.reaching),
            "selected_at": dict(self.selected_at),
            "last_detected": list(self.last_detected) if self.last_detected else None,
        }

    def _graph_key_json(self) -> list | None:
        """``graph_key`` as nested lists, converted once per key (the state is saved every tick)."""
        memo = self._key_json
        if memo is None or memo[0] is not self.graph_key:
            memo = self._key_json = (self.graph_key, _lists(self.graph_key))
        return memo[1]

    def restore(self, state: dict) -> None:
        def action(a: list) -> GroundedAction:
            gid, name, binding, target, *bound = a
            return GroundedAction(gid, name, tuple((k, v) for k, v in binding), target,
                                  tuple((k, v) for k, v in (bound[0] if bound else ())))

        self.counter = int(state.get("counter", 0))
        self.present = bool(state.get("present", True))
        self.set_shared_plan(bool(state.get("in_plan", False)))
        self.warned = set()
        for w in state.get("warned", []):
            if w[0] == "facts":
                self.warned.add((w[1], frozenset(tuple(x) for x in w[2])))
            else:
                self.warned.add((w[1], FoundBy(w[2]), w[3]))
        self.pending = [Pending([tuple(x) for x in posts], until) for posts, until in state.get("pending", [])]
        self.graph_key = _tuples(state.get("graph_key"))
        self.graph = None  # rebuilt at the next step, keeping ``blocked``
        self.armed = {aid: (action(a), t) for aid, a, t in state.get("armed", [])}
        self.blocked = {aid: tuple(p) for aid, p in state.get("blocked", [])}
        self.reaching = set(state.get("reaching", ()))
        self.selected_at = {k: float(v) for k, v in state.get("selected_at", {}).items()}
        last = state.get("last_detected")
        self.last_detected = (last[0], float(last[1])) if last else None

    # -- inputs -------------------------------------------------------------------------------
    def set_shared_plan(self, active: bool) -> None:
        """While the human is in a shared plan his Intention Graph has only his applicable actions and
        their observations (4.2.5, 6.6.1): the single-agent MDPs cannot represent a joint goal. The
        intentions come back when the plan ends."""
        self.in_plan = active
        self.use_intentions = self.with_intentions and not active

    def set_plan_models(self, models) -> None:
        """A multi-agent MDP plan runs with a stream for him (``None``: none). Its model instances become
        *plan intentions* of his graph beside the domain's own intentions, with the context *have a
        shared plan* observed true (9.7.1; :mod:`.plan_intentions`). This replaces the actions-only
        graph of :meth:`set_shared_plan` once the models are solved."""
        self.plan_models = models

    def _plan_intentions(self) -> list[str]:
        m = self.plan_models
        return list(m.names) if self.in_plan and m is not None and m.ready else []

    def _lengths(self, domain_ints, state) -> dict:
        """The estimate's expected lengths and completed plan intentions (9.7.1): the domain's declared
        lengths of the intentions in the graph; with ``state`` (a MAMDP plan runs), the plan
        intentions' ``expectedCost`` from it and those whose model is at a goal."""
        lengths = {n.name: self.domain.intentions[n.name].expected_length for n in domain_ints
                   if n.name in self.domain.intentions and self.domain.intentions[n.name].expected_length}
        if state is None:
            return dict(expected_lengths=lengths) if lengths else {}
        plan, done = self.plan_models.progress(state, self.human)
        return dict(expected_lengths={**lengths, **plan}, completed=done)

    def set_help(self, effects: Mapping[tuple[str, str], object]) -> None:
        """What the robot does for him (4.3.2): the effects of the robot's part of a help goal's plan.

        His intentions are inferred with single-agent MDPs (4.2.2), which know nothing of the robot:
        while the robot carries the glass toward the kitchen for him, ReorderTable would look out of
        his reach (the glass "is at the robot") and his intention would seem to change. The MDPs are
        therefore evaluated on his belief with the robot's part done (a part of *his* plan that the
        robot performs); his applicable actions stay those of his belief."""
        self.help = dict(effects)

    def set_perception(self, facts: Mapping[tuple[str, str], object]) -> None:
        """The pairwise perception facts of the world state (``tape1 isReachableBy:greg true``), which
        belong to no belief model (3.5); used when the domain's actions name them."""
        self.perception = dict(facts)

    def set_belief(self, agent: str, state: dict[tuple[str, str], object], *, present: bool = True) -> None:
        self.beliefs[agent] = dict(state)
        if agent == self.human:
            self.present = present

    def belief(self, agent: str, now: float) -> dict[tuple[str, str], object] | None:
        """An agent's belief with the pending postconditions of detected actions applied."""
        state = self.beliefs.get(agent)
        if state is None:
            return None
        state = dict(state)
        self.pending = [p for p in self.pending if p.until >= now]
        for p in self.pending:
            for s, pr, v in p.postconditions:
                state[(s, pr)] = v
        return state

    # -- one tick -----------------------------------------------------------------------------
    def step(self, now: float, contexts: Mapping[str, object]) -> StepResult | None:
        source = self.human if self.belief_source == "human" else self.robot
        state = self.belief(source, now)
        if state is None or not self.present:
            return None
        if self.uses_perception:
            state.update(self.perception)
        ctx = {k: v for k, v in contexts.items() if k in self.ctx_nodes}
        estimate = IntentionEstimate(human=self.human, belief_source=source, contexts=dict(ctx))
        acts = self._applicable(state)
        if not acts:
            return StepResult(estimate)
        dists = {}
        ids = [a.id for a in acts]
        plan_names = self._plan_intentions()
        # During a MAMDP plan (9.7.1) the domain's own intentions stay beside the plan intentions.
        domain_ints = self.int_nodes if (self.use_intentions or (plan_names and self.with_intentions)) else []
        if domain_ints:
            mdp_state = {**state, **self.help} if self.help else state
            for node in domain_ints:
                dists[node.name] = self._mdp(node.name).action_distribution(mdp_state, ids)
        int_nodes = list(domain_ints)
        ctx_nodes = self.ctx_nodes
        if plan_names:
            dists.update(self.plan_models.distributions(state, self.human, ids))
            int_nodes += [plan_node(n, len(plan_names)) for n in plan_names if n not in self.domain.intentions]
            ctx_nodes = {**self.ctx_nodes, HAVE_A_SHARED_PLAN: PLAN_CONTEXT}
            ctx[HAVE_A_SHARED_PLAN] = True
            estimate = estimate.model_copy(update=dict(contexts=dict(ctx)))
        key = (tuple(ids),
               tuple(sorted((k, None if d is None else tuple(round(x, 12) for x in d.values())) for k, d in dists.items())),
               self.use_intentions, tuple(plan_names))
        if key != self.graph_key or self.graph is None:
            nodes = [ActionNode(a.id, observation_kinds(self.domain.actions[a.name])) for a in acts]
            self.graph = IntentionGraph(ctx_nodes, int_nodes, nodes, dists,
                                        toward_table=self.settings.toward_table,
                                        distance_table=self.settings.distance_table)
            self.graph_builds += 1
            if key != self.graph_key:  # (a graph rebuilt after a restart keeps what was blocked)
                self.blocked = {a.id: self._part(a) for a in acts if self._within(a) and self._part(a) is not None}
            self.graph_key = key
        assert self.graph is not None
        obs: dict[tuple[str, str], object] = {}
        for a in acts:
            kind_of = self.domain.actions[a.name].observation
            for kind, value in self.tracker.observe(self.human, kind_of, a.target).items():
                obs[(a.id, kind)] = value
            if kind_of != "body":
                self.tracker.receding(self.human, kind_of, a.target)  # keeps the contact history
        try:
            post = self.graph.query(ctx, obs)
        except (GraphError, ValueError) as exc:
            log.warning("%s: pgmpy query failed (%s); using enumeration", self.human, exc)
            post = self.graph.enumerate(ctx, obs)
        s = self.settings
        best_i, ok_i = select(post.intentions, s.delta1, s.delta2)
        best_a, ok_a = select(post.actions, s.action_delta1 if s.action_delta1 is not None else s.delta1,
                              s.action_delta2 if s.action_delta2 is not None else s.delta2)
        estimate = estimate.model_copy(update=dict(
            intentions=post.intentions, actions=post.actions, most_likely_intention=best_i,
            most_likely_action=best_a, intention_selected=ok_i, action_selected=ok_a,
            **self._lengths(domain_ints, state if plan_names else None)))
        result = StepResult(estimate)
        by_id = {a.id: a for a in acts}
        detected = self._detect(by_id, best_a, ok_a, post.actions, now)
        if detected is not None:
            result.detected.append(detected)
        if ok_i and ok_a and best_i is not None and best_a is not None and detected is None \
                and best_i in self.domain.intentions:  # (a plan intention has no single-agent MDP to search)
            result.warning = self._divergence(best_i, by_id[best_a], now)
        return result

    # -- detection (4.2.4) --------------------------------------------------------------------
    def _mdp(self, intention: str) -> HumanMDP:
        """The MDP of ``intention`` for this human (looked up in the cache once)."""
        mdp = self._mdp_of.get(intention)
        if mdp is None:
            mdp = self._mdp_of[intention] = self.mdps.get(self.domain, intention, self.human, self.entities)
        return mdp

    def _part(self, g: GroundedAction):
        """Position of the body part the action's observations are about."""
        obs = self.domain.actions[g.name].observation
        return self.tracker.position(f"{self.human}.{PART[obs]}")

    def _within(self, g: GroundedAction) -> bool:
        """The human's body or hand is already at the action's target (see :meth:`_detect`)."""
        action = self.domain.actions[g.name]
        d = self.tracker.contact_distance(self.human, action.observation, g.target)
        if d is None:
            return False
        if action.observation == "body":
            return d <= max(self.settings.sigma_body, self._radius(g.target))
        return d <= self._sigma(g) + self.settings.leave_margin

    def _sigma(self, g: GroundedAction) -> float:
        """How close the hand must come to the target for the action's geometry to agree."""
        own = self.domain.actions[g.name].sigma
        return own if own is not None else self.settings.sigma

    def _detect(self, by_id: dict[str, GroundedAction], best: str | None, selected: bool,
                probs: Mapping[str, float], now: float) -> DetectedAction | None:
        """An action is performed when it is selected and its geometry agrees (4.2.4).

        The candidate is the most likely action, if the rules of 4.2.4 selected it during the
        last ``SELECTION_MEMORY`` seconds; a hand moving away from the target (retracting after a
        take, still over the table) does not perform it. An action that became possible while the
        hand (or body) was already at its target, like
        taking back the bottle one has just put down, needs a new approach: the hand must first
        get farther than ``sigma + leave_margin`` from the target.
        """
        s = self.settings
        # A hand at rest beside a work surface is within sigma of its top (the brackets domain's clean,
        # glue and fix, 9.6) and never leaves it: a blocked action on a surface's top is released when
        # the arm is back at rest, and is then performed only by a hand that reaches out onto the top.
        extended = self.tracker.extended(self.human)
        for aid in [a for a in self.blocked if a in by_id and by_id[a].target in self.tracker.tops]:
            if not extended:
                del self.blocked[aid]
                self.reaching.add(aid)
        self.reaching = {aid for aid in self.reaching if aid in by_id and self._within(by_id[aid])}  # else: as before
        self.blocked = {aid: p0 for aid, p0 in self.blocked.items() if aid in by_id and self._within(by_id[aid])}
        for aid, (g, started) in list(self.armed.items()):
            if now - started > ARM_SECONDS:
                del self.armed[aid]
                continue
            d = self.tracker.contact_distance(self.human, "approach_leave", g.target)
            if d is not None and d > self._sigma(g) + s.leave_margin:
                del self.armed[aid]
                return self._performed(g, started, now, probs.get(aid, 0.0))
        if best is not None and selected:
            self.selected_at[best] = now
        waits = self.blocked.keys() | (self.reaching if not extended else set())
        recent = [best] if best is not None and best not in waits and \
            now - self.selected_at.get(best, -math.inf) <= SELECTION_MEMORY else []
        recent += [aid for aid in self._at_hand(by_id, probs, best) if aid not in recent and aid not in waits]
        for aid in recent:
            g = by_id[aid]
            action = self.domain.actions[g.name]
            if s.surface_reach and not extended and action.observation != "body" and g.target in self.tracker.tops:
                continue  # a hand at rest beside the surface, not on it
            if self.last_detected and self.last_detected[0] == g.id and now - self.last_detected[1] < PENDING_SECONDS:
                continue
            d = self.tracker.contact_distance(self.human, action.observation, g.target)
            if d is None:
                continue
            receding = self.tracker.receding(self.human, action.observation, g.target)
            if action.observation == "body":
                if d <= max(s.sigma_body, self._radius(g.target)):
                    return self._performed(g, now, now, probs[aid])
            elif d <= self._sigma(g) and not receding:
                if action.observation == "approach_leave":
                    self.armed.setdefault(g.id, (g, now))
                else:
                    return self._performed(g, now, now, probs[aid])
        return None

    def _at_hand(self, by_id: dict[str, GroundedAction], probs: Mapping[str, float], best: str | None) -> list[str]:
        """The hand action selected among those whose geometry agrees (4.2.4 rules, conditioned).

        On a crowded table several actions are possible at once (open or take the cookie box,
        take the bottle next to it) and the hand dwells at its target only briefly, so the
        posterior over *all* actions rarely passes delta_1 / delta_2 while the hand is within
        sigma. Conditioning the action posterior on what the geometry shows (the hand is within
        sigma of the target, not receding) and applying the same thresholds selects among the
        actions that can be the one being performed. The action must be the IG's most likely one
        (a hand passing near an object on its way to another does not take it), unless the arm
        reached out and the hand stopped at the target (:meth:`PoseTracker.extended`,
        :meth:`PoseTracker.settled`): closing the cookie box helps no intention, so its prior is
        small next to taking the bottle beside it, but a hand that stops at the lid closes it.
        """
        s = self.settings
        cands: dict[str, float] = {}
        dist: dict[str, float] = {}
        for aid, g in by_id.items():
            d = self._hand_distance(g)
            if d is None or aid in self.blocked:
                continue
            obs = self.domain.actions[g.name].observation
            if d <= self._sigma(g) and not self.tracker.receding(self.human, obs, g.target):
                cands[aid], dist[aid] = probs.get(aid, 0.0), d
        if best not in cands:
            # The IG prefers an action elsewhere (the intentions' prior on a neighbouring object),
            # yet the arm reached out and the hand stopped at this object, nearer to it than to
            # the preferred action's target (or at that very target, with the hand where another
            # of its actions is done: at the lid, not in the box): what the hand does decides.
            # Surfaces do not count (a hand anywhere above the table is within sigma of its top).
            if not self.tracker.extended(self.human):
                return []
            far = self._hand_distance(by_id[best]) if best in by_id else None
            kept = {}
            for aid, p in cands.items():
                g = by_id[aid]
                if g.target in self.tracker.tops or \
                        not self.tracker.settled(self.human, self.domain.actions[g.name].observation, g.target):
                    continue
                if far is not None and dist[aid] >= far and by_id[best].target != g.target:
                    continue
                kept[aid] = p
            cands = kept
        total = sum(cands.values())
        if total <= 0:
            return []
        best, ok = select({k: v / total for k, v in cands.items()},
                          s.action_delta1 if s.action_delta1 is not None else s.delta1,
                          s.action_delta2 if s.action_delta2 is not None else s.delta2)
        return [best] if ok and best is not None else []

    def _hand_distance(self, g: GroundedAction) -> float | None:
        """Contact distance of the hand to a hand action's target (None for body actions)."""
        obs = self.domain.actions[g.name].observation
        return None if obs == "body" else self.tracker.contact_distance(self.human, obs, g.target)

    def _radius(self, target: str | None) -> float:
        return self.location_radius.get(target or "", 0.0)

    def _performed(self, g: GroundedAction, started: float, now: float, p: float) -> DetectedAction:
        action = self.domain.actions[g.name]
        posts = logic.postconditions(action, g.bind)
        self.pending.append(Pending([tuple(x) for x in posts], now + PENDING_SECONDS))
        self.last_detected = (g.id, now)
        self.armed.clear()
        self.reaching.discard(g.id)
        self.selected_at.clear()
        self.counter += 1
        return DetectedAction(
            action_id=f"{self.human}-{self.counter}-{g.name}", agent=self.human, action=g.name, target=g.target,
            parameters=g.parameters(), postconditions=[Triple(subject=str(a), predicate=str(b), value=c) for a, b, c in posts],
            confidence=max(0.0, min(1.0, p)), ground_truth=False, started=started, ended=now)

    # -- proactive behaviour (4.3.1) ----------------------------------------------------------
    def _divergence(self, intention: str, action: GroundedAction, now: float) -> DivergentBeliefWarning | None:
        human = self.belief(self.human, now)
        robot = self.belief(self.robot, now)
        if human is None or robot is None:
            return None
        mdp = self._mdp(intention)
        report = search(mdp, action, human, robot, horizon=self.settings.horizon)
        if report is None:
            return None
        sig = (intention, facts_signature(report)) if report.facts else (intention, FoundBy.UNKNOWN, action.id)
        if sig in self.warned:
            return None
        self.warned.add(sig)
        return DivergentBeliefWarning(
            human=self.human, intention=intention, action=action.id, target=action.target,
            facts=[Divergence(**f.model_dump()) for f in report.facts], found_by=report.found_by.value,
            text=warning_text(self.domain, report, intention))
