"""The Intention Graph of one human (4.2): a pgmpy ``DiscreteBayesianNetwork``.

Layers (4.2): context nodes -> intention nodes -> action node -> observation nodes.

**One intention and one action at a time (4.2).** The thesis's simplification is part of the model:

* Intentions are boolean nodes, each with its contexts as parents (table 4.2 or formula 5.1), plus
  an exclusive-or node ``one_intention`` whose parents are every intention node and which is
  observed ``true``: it has ``P(true | exactly I_i true) = 1`` and 0 for every other combination.
  The posterior of ``I_i`` is then proportional to ``p_i * prod_{j != i} (1 - p_j)`` times the
  likelihood of the observations, i.e. to the *odds* ``p_i / (1 - p_i)``: with table 4.2, HotDay =
  true and AlreadyDrank = false this gives DrinkWater 0.36 / (0.36 + 0.16) = 0.69 (the thesis's
  0.69 in 4.4.4, test 2), where a single categorical intention weighted by ``p_i`` would give 0.6.
  An intention whose MDP finds no way to its goal in the belief state gets ``P(true | only I_i) =
  0`` in the exclusive-or node, so its posterior is exactly zero (the behaviour discussed in 5.3).
  If no intention is achievable every intention gets 0 and the actions are inferred from the
  observations alone, as with no intentions (4.2.5).
* Actions are one categorical node ``action`` whose states are the grounded actions applicable in
  the belief model; ``P(action = a | only I_i true) = Q_i(s, a) / sum_b Q_i(s, b)`` (formula 4.1),
  uniform for the combinations the exclusive-or node rules out. Sums over actions are 1 by
  construction, so the per-action "true" probabilities the thesis shows are the categorical
  posterior.
* Each action has its own observation nodes (4.2.3), children of ``action``: a node uses the
  "action = 1" row of its table (4.3 or 4.4) when ``action`` is that action, the "action = 0" row
  otherwise.

With no intentions (4.2.5) the action node has a uniform prior and only observations count.
Inference is exact (pgmpy ``VariableElimination``); :meth:`IntentionGraph.enumerate` computes the
same posterior by enumeration, which the tests check against pgmpy and the service uses per tick.
"""

from __future__ import annotations

import itertools
import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from schemas.domain import Domain, LikertCounts
from schemas.enums import DistanceClass

DISTANCE_STATES = tuple(d.value for d in DistanceClass)
BOOL_STATES = ("false", "true")


class GraphError(ValueError):
    """A context table or an evidence value the graph cannot use."""


def state_name(value: object) -> str:
    """How a context or observation value is spelt as a node state (booleans lower case)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float) and value.is_integer():
        return str(int(value))
    return str(value)


def likert_probability(counts: LikertCounts | Sequence[int]) -> float:
    """Formula 5.1: ``sum_k n_k v_k / n_users`` with level values evenly spread (5 levels: 0.1 ... 0.9)."""
    n = list(counts.counts if isinstance(counts, LikertCounts) else counts)
    total = sum(n)
    if total <= 0:
        raise GraphError("Likert counts need at least one answer")
    levels = len(n)
    values = [(2 * k + 1) / (2 * levels) for k in range(levels)]
    return sum(c * v for c, v in zip(n, values)) / total


def parse_assignment(key: str) -> dict[str, str]:
    """``'hot_day=true,break_time=false'`` -> ``{'hot_day': 'true', 'break_time': 'false'}``."""
    out = {}
    for part in filter(None, (p.strip() for p in key.split(","))):
        if "=" not in part:
            raise GraphError(f"table key '{key}': '{part}' is not 'context=value'")
        name, value = (x.strip() for x in part.split("=", 1))
        out[name] = value.lower() if value.lower() in ("true", "false") else value
    return out


@dataclass(frozen=True)
class ContextNode:
    name: str
    states: tuple[str, ...]
    prior: tuple[float, ...]


@dataclass(frozen=True)
class IntentionNode:
    """An intention with its parents and ``P(I = true | parents)`` per parent assignment."""

    name: str
    parents: tuple[str, ...]
    table: Mapping[tuple[str, ...], float]


@dataclass(frozen=True)
class ActionNode:
    """A grounded action with the kinds of observation attached to it."""

    id: str
    observations: tuple[str, ...]


@dataclass
class Posterior:
    intentions: dict[str, float] = field(default_factory=dict)
    actions: dict[str, float] = field(default_factory=dict)


def contexts_of(domain: Domain) -> dict[str, ContextNode]:
    out = {}
    for name, c in domain.contexts.items():
        states = tuple(state_name(v) for v in c.values)
        prior = tuple(c.prior) if c.prior else tuple(1.0 / len(states) for _ in states)
        if len(prior) != len(states) or abs(sum(prior) - 1) > 1e-6:
            raise GraphError(f"context '{name}': prior must have one probability per value and sum to 1")
        out[name] = ContextNode(name, states, prior)
    return out


def intention_nodes(domain: Domain) -> list[IntentionNode]:
    """Context-to-intention tables: given directly, or learnt from Likert counts (formula 5.1).

    A parent assignment the file does not list gets 0.5 (the context does not move the intention).
    """
    ctx = contexts_of(domain)
    nodes = []
    for name, spec in domain.intentions.items():
        parents = tuple(spec.contexts)
        given: dict[tuple[str, ...], float] = {}
        sources = [(k, v) for k, v in (spec.table or {}).items()]
        sources += [(k, likert_probability(v)) for k, v in (spec.likert or {}).items()]
        for key, p in sources:
            a = parse_assignment(key)
            unknown = set(a) - set(parents)
            if unknown:
                raise GraphError(f"intention '{name}': table key '{key}' names context(s) {sorted(unknown)} "
                                 f"that are not among its contexts {list(parents)}")
            if set(a) != set(parents):
                raise GraphError(f"intention '{name}': table key '{key}' must assign every context of {list(parents)}")
            for c, v in a.items():
                if v not in ctx[c].states:
                    raise GraphError(f"intention '{name}': context '{c}' has no value '{v}' (values {list(ctx[c].states)})")
            if not 0.0 <= p <= 1.0:
                raise GraphError(f"intention '{name}': probability {p} for '{key}' is not in [0, 1]")
            given[tuple(a[c] for c in parents)] = float(p)
        table = {combo: given.get(combo, 0.5) for combo in itertools.product(*(ctx[c].states for c in parents))}
        nodes.append(IntentionNode(name, parents, table))
    return nodes


def obs_node(action_id: str, kind: str) -> str:
    return f"obs:{action_id}:{kind}"


def obs_states(kind: str) -> tuple[str, ...]:
    return DISTANCE_STATES if kind.endswith("distance") else BOOL_STATES


class IntentionGraph:
    """The IG of one human for one belief state: build once (per performed action), query per tick."""

    def __init__(self, contexts: Mapping[str, ContextNode], intentions: Sequence[IntentionNode],
                 actions: Sequence[ActionNode], action_given_intention: Mapping[str, Mapping[str, float] | None],
                 *, toward_table: Sequence[Sequence[float]], distance_table: Sequence[Sequence[float]]) -> None:
        if not actions:
            raise GraphError("an Intention Graph needs at least one action node")
        self.intentions = list(intentions)
        used = {p for i in self.intentions for p in i.parents}
        self.contexts = {n: c for n, c in contexts.items() if n in used}
        self.actions = list(actions)
        self.action_ids = [a.id for a in self.actions]
        self.achievable = {i.name: action_given_intention.get(i.name) is not None for i in self.intentions}
        self.fallback: IntentionGraph | None = None
        if self.intentions and not any(self.achievable.values()):
            self.fallback = IntentionGraph(contexts, [], actions, {}, toward_table=toward_table,
                                           distance_table=distance_table)
        self.p_action: dict[str, np.ndarray] = {}
        uniform = np.full(len(self.actions), 1.0 / len(self.actions))
        for i in self.intentions:
            dist = action_given_intention.get(i.name)
            self.p_action[i.name] = (uniform if dist is None
                                     else np.array([dist.get(a, 0.0) for a in self.action_ids], dtype=float))
        self.tables = {"toward": np.asarray(toward_table, dtype=float), "distance": np.asarray(distance_table, dtype=float)}
        self._model = None
        self._engine = None

    # -- pgmpy --------------------------------------------------------------------------------
    def model(self):
        """The pgmpy network (built lazily: pgmpy is slow to import and to build)."""
        if self.fallback is not None:
            return self.fallback.model()
        if self._model is None:
            self._model = self._build()
        return self._model

    def _table_for(self, kind: str) -> np.ndarray:
        return self.tables["distance" if kind.endswith("distance") else "toward"]

    def _build(self):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", FutureWarning)
            from pgmpy.factors.discrete import TabularCPD
            from pgmpy.models import DiscreteBayesianNetwork
        edges, cpds = [], []
        for c in self.contexts.values():
            cpds.append(TabularCPD(f"ctx:{c.name}", len(c.states), [[p] for p in c.prior],
                                   state_names={f"ctx:{c.name}": list(c.states)}))
        inames = [f"int:{i.name}" for i in self.intentions]
        for i, node in zip(self.intentions, inames):
            parents = [f"ctx:{p}" for p in i.parents]
            edges += [(p, node) for p in parents]
            combos = list(itertools.product(*(self.contexts[p].states for p in i.parents)))
            true = [i.table[c] for c in combos] or [0.5]
            values = [[1 - t for t in true], true]
            sn = {node: list(BOOL_STATES), **{f"ctx:{p}": list(self.contexts[p].states) for p in i.parents}}
            cpds.append(TabularCPD(node, 2, values, evidence=parents or None,
                                   evidence_card=[len(self.contexts[p].states) for p in i.parents] or None,
                                   state_names=sn))
        configs = list(itertools.product((0, 1), repeat=len(inames)))
        if inames:
            edges += [(n, "one_intention") for n in inames]
            ok = [1.0 if sum(c) == 1 and self.achievable[self.intentions[c.index(1)].name] else 0.0 for c in configs]
            cpds.append(TabularCPD("one_intention", 2, [[1 - x for x in ok], ok], evidence=inames,
                                   evidence_card=[2] * len(inames),
                                   state_names={"one_intention": list(BOOL_STATES), **{n: list(BOOL_STATES) for n in inames}}))
            edges += [(n, "action") for n in inames]
        n_act = len(self.actions)
        columns = []
        for c in configs if inames else [()]:
            if inames and sum(c) == 1:
                columns.append(self.p_action[self.intentions[c.index(1)].name])
            else:
                columns.append(np.full(n_act, 1.0 / n_act))
        values = np.stack(columns, axis=1)
        cpds.append(TabularCPD("action", n_act, values.tolist(), evidence=inames or None,
                               evidence_card=[2] * len(inames) or None,
                               state_names={"action": list(self.action_ids), **{n: list(BOOL_STATES) for n in inames}}))
        for a in self.actions:
            for kind in a.observations:
                node = obs_node(a.id, kind)
                table = self._table_for(kind)
                cols = [table[1] if other == a.id else table[0] for other in self.action_ids]
                edges.append(("action", node))
                cpds.append(TabularCPD(node, len(obs_states(kind)), np.stack(cols, axis=1).tolist(),
                                       evidence=["action"], evidence_card=[n_act],
                                       state_names={node: list(obs_states(kind)), "action": list(self.action_ids)}))
        model = DiscreteBayesianNetwork(edges)
        for c in self.contexts.values():
            model.add_node(f"ctx:{c.name}")
        for n in inames:
            model.add_node(n)
        model.add_node("action")
        model.add_cpds(*cpds)
        model.check_model()
        return model

    def _evidence(self, contexts: Mapping[str, object], observations: Mapping[tuple[str, str], object]) -> dict[str, str]:
        ev: dict[str, str] = {}
        for name, value in contexts.items():
            if name in self.contexts:
                s = state_name(value)
                if s not in self.contexts[name].states:
                    raise GraphError(f"context '{name}' has no value '{s}'")
                ev[f"ctx:{name}"] = s
        known = {(a.id, k) for a in self.actions for k in a.observations}
        for (aid, kind), value in observations.items():
            if (aid, kind) not in known:
                continue
            s = state_name(value)
            if s not in obs_states(kind):
                raise GraphError(f"observation {kind} of {aid} has no value '{s}'")
            ev[obs_node(aid, kind)] = s
        if self.intentions:
            ev["one_intention"] = "true"
        return ev

    def query(self, contexts: Mapping[str, object], observations: Mapping[tuple[str, str], object]) -> Posterior:
        """Exact posteriors with pgmpy's variable elimination."""
        if self.fallback is not None:
            post = self.fallback.query(contexts, observations)
            post.intentions = {i.name: 0.0 for i in self.intentions}
            return post
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", FutureWarning)
            from pgmpy.inference import VariableElimination
        if self._engine is None:
            self._engine = VariableElimination(self.model())
        ev = self._evidence(contexts, observations)
        names = [f"int:{i.name}" for i in self.intentions] + ["action"]
        res = self._engine.query(names, evidence=ev, joint=False, show_progress=False)
        post = Posterior()
        for i in self.intentions:
            f = res[f"int:{i.name}"]
            post.intentions[i.name] = float(f.get_value(**{f"int:{i.name}": "true"}))
        fa = res["action"]
        for a in self.action_ids:
            post.actions[a] = float(fa.get_value(action=a))
        return post

    # -- enumeration --------------------------------------------------------------------------
    def enumerate(self, contexts: Mapping[str, object], observations: Mapping[tuple[str, str], object]) -> Posterior:
        """The same posterior as :meth:`query`, by summing the joint over every hidden combination.

        Thanks to the exclusive-or node only "exactly one intention" worlds have weight, so the sum
        runs over (context values) x (which intention) x (action): small for the graphs of ch. 4-5.
        """
        if self.fallback is not None:
            post = self.fallback.enumerate(contexts, observations)
            post.intentions = {i.name: 0.0 for i in self.intentions}
            return post
        ev = self._evidence(contexts, observations)
        observed = [(b.id, kind, obs_states(kind).index(ev[obs_node(b.id, kind)]))
                    for b in self.actions for kind in b.observations if obs_node(b.id, kind) in ev]
        lik = np.array([np.prod([self._table_for(kind)[1 if bid == a else 0][col] for bid, kind, col in observed])
                        for a in self.action_ids])
        post = Posterior()
        if not self.intentions:
            w = lik / lik.sum()
            post.actions = {a: float(x) for a, x in zip(self.action_ids, w)}
            return post
        ctx_names = list(self.contexts)
        choices = [[ev[f"ctx:{c}"]] if f"ctx:{c}" in ev else list(self.contexts[c].states) for c in ctx_names]
        w_int = np.zeros(len(self.intentions))
        w_act = np.zeros(len(self.actions))
        for combo in itertools.product(*choices):
            assign = dict(zip(ctx_names, combo))
            pc = 1.0
            for c, s in assign.items():
                if f"ctx:{c}" not in ev:
                    node = self.contexts[c]
                    pc *= node.prior[node.states.index(s)]
            p_true = [i.table[tuple(assign[p] for p in i.parents)] if i.parents else i.table.get((), 0.5)
                      for i in self.intentions]
            for k, i in enumerate(self.intentions):
                if not self.achievable[i.name]:
                    continue
                prior = pc * p_true[k] * np.prod([1 - p for j, p in enumerate(p_true) if j != k])
                joint = prior * self.p_action[i.name] * lik
                w_int[k] += joint.sum()
                w_act += joint
        z = w_int.sum()
        if z <= 0:
            raise GraphError("the evidence has zero probability under every intention")
        post.intentions = {i.name: float(w / z) for i, w in zip(self.intentions, w_int)}
        post.actions = {a: float(w / z) for a, w in zip(self.action_ids, w_act)}
        return post
