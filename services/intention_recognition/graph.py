"""The Intention Graph of one human (4.2): a pgmpy ``DiscreteBayesianNetwork``.

Layers (4.2): context nodes -> intention nodes -> action node -> observation nodes.

**One intention and one action at a time (4.2).** The thesis's simplification is part of the model:

* Intentions are boolean nodes ``int:NAME``, each with its contexts as parents (table 4.2 or
  formula 5.1). Which of them is true is counted by a chain of categorical nodes ``which:1`` ...
  ``which:N-1``, ``intention`` (states: none yet, one of the first k intentions, several), each
  with parents the previous one and the next intention (deterministic tables). A node
  ``one_intention``, child of ``intention`` and observed ``true``, has ``P(true | exactly I_i) = 1``
  (0 for none, several, or an intention whose MDP finds no way to its goal). This is exactly an
  exclusive-or node over every intention, with tables of size O(N^2) per link instead of one table
  of 2^N columns, so 20 intentions are as easy as 2.
* *Effect on the numbers:* the posterior of ``I_i`` is proportional to
  ``p_i * prod_{j != i} (1 - p_j)`` times the likelihood of the observations, i.e. to the *odds*
  ``p_i / (1 - p_i)``: with table 4.2, HotDay = true and AlreadyDrank = false this gives
  DrinkWater 0.36 / (0.36 + 0.16) = 0.69 (the thesis's 0.69 in 4.4.4, test 2), where a single
  categorical intention weighted by ``p_i`` would give 0.6. An unachievable intention has posterior
  exactly zero (the behaviour discussed in 5.3). If no intention is achievable every intention
  gets 0 and the actions are inferred from the observations alone, as with no intentions (4.2.5).
* Actions are one categorical node ``action``, child of ``intention``, whose states are the grounded
  actions applicable in the belief model; ``P(action = a | intention = I_i) =
  Q_i(s, a) / sum_b Q_i(s, b)`` (formula 4.1), uniform for none / several (ruled out by
  ``one_intention``). Sums over actions are 1 by construction, so the per-action "true"
  probabilities the thesis shows are the categorical posterior.
* Each action has its own observation nodes (4.2.3), children of ``action``: a node uses the
  "action = 1" row of its table (4.3 or 4.4) when ``action`` is that action, the "action = 0" row
  otherwise.

With no intentions (4.2.5) the action node has a uniform prior and only observations count.

Inference is exact. :meth:`IntentionGraph.query` (per tick) is variable elimination in the
layers' order over the CPDs read from the pgmpy model; :meth:`IntentionGraph.query_pgmpy` is
pgmpy's ``VariableElimination`` and :meth:`IntentionGraph.enumerate` sums the joint by brute force.
The tests check the three agree on random graphs; ``hri bench intentions`` times them.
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
NONE, MANY = "(none)", "(several)"
"""States of the intention chain besides the intentions' names: no intention true, more than one."""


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
        self._compiled: _Compiled | None = None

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

    @property
    def which_nodes(self) -> list[str]:
        """The chain counting the true intentions; the last one is the intention (see the module doc)."""
        n = len(self.intentions)
        return [f"which:{k + 1}" for k in range(n - 1)] + (["intention"] if n else [])

    def _which_states(self, k: int) -> list[str]:
        """States of the k-th chain node (0-based): no intention yet, which one of the first k+1, several."""
        return [NONE, *(i.name for i in self.intentions[:k + 1]), MANY]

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
        which = self.which_nodes
        for k, (node, inode) in enumerate(zip(which, inames)):
            states = self._which_states(k)
            name = self.intentions[k].name
            if k == 0:
                # which:1 is the first intention if it is true, else none
                values = [[1.0, 0.0], [0.0, 1.0], [0.0, 0.0]]
                cpds.append(TabularCPD(node, 3, values, evidence=[inode], evidence_card=[2],
                                       state_names={node: states, inode: list(BOOL_STATES)}))
                edges.append((inode, node))
                continue
            prev, prev_states = which[k - 1], self._which_states(k - 1)
            cols = []
            for ps in prev_states:          # parent order: previous chain node, then I_k (last fastest)
                for truth in BOOL_STATES:
                    nxt = ps if truth == "false" else (name if ps == NONE else MANY)
                    cols.append([1.0 if s == nxt else 0.0 for s in states])
            cpds.append(TabularCPD(node, len(states), np.array(cols).T.tolist(), evidence=[prev, inode],
                                   evidence_card=[len(prev_states), 2],
                                   state_names={node: states, prev: prev_states, inode: list(BOOL_STATES)}))
            edges += [(prev, node), (inode, node)]
        n_act = len(self.actions)
        if inames:
            last = self._which_states(len(inames) - 1)
            ok = [1.0 if s in self.achievable and self.achievable[s] else 0.0 for s in last]
            cpds.append(TabularCPD("one_intention", 2, [[1 - x for x in ok], ok], evidence=["intention"],
                                   evidence_card=[len(last)],
                                   state_names={"one_intention": list(BOOL_STATES), "intention": last}))
            edges += [("intention", "one_intention"), ("intention", "action")]
            columns = [self.p_action[s] if s in self.p_action else np.full(n_act, 1.0 / n_act) for s in last]
            cpds.append(TabularCPD("action", n_act, np.stack(columns, axis=1).tolist(), evidence=["intention"],
                                   evidence_card=[len(last)],
                                   state_names={"action": list(self.action_ids), "intention": last}))
        else:
            cpds.append(TabularCPD("action", n_act, [[1.0 / n_act] for _ in range(n_act)],
                                   state_names={"action": list(self.action_ids)}))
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
        for n in [f"ctx:{c}" for c in self.contexts] + inames + which + ["action"]:
            model.add_node(n)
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
        """Exact posteriors, per tick: variable elimination on the network's own tables, compiled.

        The elimination order is fixed by the layers (observations, action, intentions, contexts),
        so each tick is a few numpy products over the CPDs read from the pgmpy model once per
        graph; :meth:`query_pgmpy` runs pgmpy's generic ``VariableElimination`` on the same model
        and gives the same numbers (the tests check it on random graphs).
        """
        if self.fallback is not None:
            post = self.fallback.query(contexts, observations)
            post.intentions = {i.name: 0.0 for i in self.intentions}
            return post
        if self._compiled is None:
            self._compiled = _Compiled(self, self.model())
        return self._compiled.query(self._evidence(contexts, observations))

    def query_pgmpy(self, contexts: Mapping[str, object], observations: Mapping[tuple[str, str], object]) -> Posterior:
        """Exact posteriors with pgmpy's variable elimination (engine kept per graph)."""
        if self.fallback is not None:
            post = self.fallback.query_pgmpy(contexts, observations)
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


def _table(cpd, var: str, states: Sequence[str], parent: str, parent_states: Sequence[str]) -> np.ndarray:
    """A one-parent CPD as an array (var states x parent states) in the given state orders."""
    names = cpd.state_names
    values = cpd.get_values()
    rows = [names[var].index(s) for s in states]
    cols = [names[parent].index(s) for s in parent_states]
    return values[np.ix_(rows, cols)]


class _Compiled:
    """Variable elimination specialised to the IG's layers, over the CPDs of one pgmpy model.

    Built once per graph: the context prior and, for every assignment of the contexts, the weight
    of "exactly intention i" (``p_i * prod_{j != i} (1 - p_j)``, zero for an unachievable one, as
    the chain and ``one_intention`` give it); ``P(action | intention)``; each observation node's
    rows. Per query: the observation likelihood of every action, the context weights allowed by
    the evidence, then ``P(I, a)`` and its two marginals.
    """

    def __init__(self, graph: IntentionGraph, model) -> None:
        self.intention_names = [i.name for i in graph.intentions]
        self.action_ids = list(graph.action_ids)
        self.ctx = list(graph.contexts.values())
        combos = list(itertools.product(*(c.states for c in self.ctx)))
        self.combos = combos
        self.columns = [np.array([combo[k] for combo in combos], dtype=object) for k in range(len(self.ctx))]
        self.prior = np.array([np.prod([c.prior[c.states.index(s)] for c, s in zip(self.ctx, combo)]) if combo else 1.0
                               for combo in combos])
        n, a = len(graph.intentions), len(graph.action_ids)
        if n:
            p_true = np.empty((n, len(combos)))
            for k, i in enumerate(graph.intentions):
                cpd = model.get_cpds(f"int:{i.name}")
                for col, combo in enumerate(combos):
                    assign = {f"ctx:{c.name}": s for c, s in zip(self.ctx, combo) if c.name in i.parents}
                    p_true[k, col] = cpd.get_value(**{f"int:{i.name}": "true", **assign})
            ok = model.get_cpds("one_intention")
            last = graph._which_states(n - 1)
            achievable = np.array([ok.get_value(one_intention="true", intention=i.name) for i in graph.intentions])
            others = np.array([np.prod(np.delete(1.0 - p_true, k, axis=0), axis=0) for k in range(n)])
            self.weight = p_true * others * achievable[:, None]          # (intentions, context combos)
            act = _table(model.get_cpds("action"), "action", self.action_ids, "intention", last)
            self.p_action = act[:, 1:n + 1].T                               # (intentions, actions)
        else:
            self.weight = np.zeros((0, len(combos)))
            self.p_action = model.get_cpds("action").get_values().reshape(1, -1)
        self.rows: dict[str, dict[str, np.ndarray]] = {}
        for b in graph.actions:
            for kind in b.observations:
                node = obs_node(b.id, kind)
                values = _table(model.get_cpds(node), node, list(obs_states(kind)), "action", self.action_ids)
                self.rows[node] = {st: values[k] for k, st in enumerate(obs_states(kind))}
        self.n_actions = a

    def query(self, ev: Mapping[str, str]) -> Posterior:
        lik = np.ones(self.n_actions)
        for node, rows in self.rows.items():
            if node in ev:
                lik = lik * rows[ev[node]]
        post = Posterior()
        if not self.intention_names:
            w = self.p_action[0] * lik
            z = w.sum()
            if z <= 0:
                raise GraphError("the evidence has zero probability for every action")
            post.actions = {x: float(v / z) for x, v in zip(self.action_ids, w)}
            return post
        mask = self.prior.copy()
        for k, c in enumerate(self.ctx):
            s = ev.get(f"ctx:{c.name}")
            if s is not None:
                mask = mask * (self.columns[k] == s)
        p_int = self.weight @ mask                                  # P(exactly I_i, context evidence)
        joint = p_int[:, None] * self.p_action * lik[None, :]       # P(I_i, a, evidence)
        z = joint.sum()
        if z <= 0:
            raise GraphError("the evidence has zero probability under every intention")
        post.intentions = {n: float(v / z) for n, v in zip(self.intention_names, joint.sum(axis=1))}
        post.actions = {x: float(v / z) for x, v in zip(self.action_ids, joint.sum(axis=0))}
        return post
