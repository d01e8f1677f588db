"""``hri bench intentions``: Intention Graph build and update time, human MDP solve time (4.2).

Metrics, each the median over repetitions of the measuring thread's CPU time (``time.thread_time``):

* ``ig_build_ms``: one :class:`~services.intention_recognition.graph.IntentionGraph` built from
  synthetic nodes and its pgmpy network built and checked (``.model()``), for N intentions (2, 5,
  10, 20) x A grounded actions (2, 10, 50). Three boolean contexts; each intention has one or two
  of them as parents with a random table; actions alternate hand observations
  (``hand_distance``, ``hand_toward``) and body ones; ``P(a | I)`` is a Dirichlet draw per
  intention (seeded); the toward and distance tables are the thesis defaults of
  :class:`~schemas.domain.RecognitionSettings`. This is a *growth* metric: the only in-process
  comparison is the same code at the smallest size, ``params.growth`` (value over the N=2, A=2
  cell of the same run), which a uniform slowdown leaves unchanged. The baseline is therefore a
  fixed reference, the figure of that cell pinned in :data:`PINNED` with its machine, so
  ``ratio`` shows a slowdown (on another machine it also shows the machines' difference).
* ``ig_update_ms``: one recogniser tick on an already built graph: new evidence (a random valid
  value for every observation node, each context observed with probability 1/2) and
  ``graph.query(...)``. The baseline is pgmpy's ``VariableElimination`` engine kept per graph
  (``graph.query_pgmpy``, built once before timing) on the same evidence; ``ratio`` is ours over
  the baseline (below 1 is better). The engine rebuilt for every query, as a naive use of pgmpy
  would, is extra information: ``params.rebuilt_engine_ms`` (first :data:`REBUILT_TICKS` ticks).
  Every tick the posteriors are compared with the kept engine's (and the rebuilt engine's on its
  ticks): ``ig_update_max_abs_diff`` is the largest absolute difference over the grid and the
  cookie IG in units of the tolerance 1e-9 (below 1 they agree; the raw difference is
  ``params.max_abs_diff``).
  ``ig_update_ms`` with params ``{"scenario": "cookie"}`` is the user-study IG of the cookie
  scenario (5.1.2): Max at the table, the IG built as ``HumanRecognizer.step`` builds it (action
  nodes applicable in his belief model, ``P(a | I)`` from the cached human MDPs of the scenario's
  intentions). The target is an update under 5 ms: ``ig_update_target_ratio`` is that time over
  5 ms (below 1 meets it).
* ``mdp_solve_ms``: :meth:`HumanMDP.solve` (vectorised value iteration) on an explored state space
  as the state variables grow: a synthetic domain of k switches (goal: all on; each switch can be
  turned on and off, so 2^k reachable states), k = 2, 4, ..., 12, and the household domain's
  ``drink_water`` for Greg (4.4) with 0 and 1 extra glass and bottle on the table. ``params`` give
  the state variables, states and actions (and ``explore_ms``, the breadth-first exploration that
  precedes the first solve). A growth metric like ``ig_build_ms``: the baseline is the figure
  pinned in :data:`PINNED` for that case; ``params.growth`` is over the smallest case *of the
  same domain* (k=2 switches, or the household with no extra objects).
* Household sizes (issue 19.5): ``mdp_states`` and ``mdp_solve_ms`` of Greg's ``drink_water``
  with :data:`HOUSEHOLD_EXTRA` (0, 1, 5) extra glasses and bottles, for the exact model
  (``params.model = "exact"``, explored up to :data:`EXACT_BUDGET` states; a space that passes it
  is ``truncated``: its states are a lower bound and it has no exact solve, ``mdp_solve_ms`` NaN)
  and for its abstraction (``"abstracted"``, :class:`~services.intention_recognition.abstraction.AbstractHumanMDP`
  at the domain's width: ``mdp_states`` the states of its generic models, ``mdp_solve_ms`` the value
  iteration of all of them). ``params.first_answer_ms`` is ``V(s0)`` from a fresh model
  (exploration and solves), ``params.value`` that value (the two models agree where both fit).
  The exact cases are the ``mdp_solve_ms`` growth cells above (``params.domain = "household"``).
  Baselines: an abstracted figure is over the exact one of the same household (none for the
  solve when the exact space passes the budget); the exact ``mdp_states`` over the smallest household.

While the graph has one boolean node per intention and an exclusive-or node over all of them, its
pgmpy tables grow as 2^N: cells with N above :data:`MAX_EXPONENTIAL_N` are then skipped (said on
stderr and in the ``structure`` param).
"""

from __future__ import annotations

import itertools
import math
import sys
import time
import warnings

import numpy as np

from ._common import Pinned, Result, growth_result, median

INTENTIONS = (2, 5, 10, 20)
ACTIONS = (2, 10, 50)
QUICK_INTENTIONS = (2, 3)
QUICK_ACTIONS = (2, 4)
SWITCHES = (2, 4, 6, 8, 10, 12)
QUICK_SWITCHES = (2, 3)
HOUSEHOLD_EXTRA = (0, 1, 5)
EXACT_BUDGET = 10_000
"""States the bench lets the exact household model explore: with one extra glass and bottle it has
6 831; with five, millions (it stops here, ``truncated``)."""
CONTEXTS = 3
TARGET_MS = 5.0
TOLERANCE = 1e-9
MAX_EXPONENTIAL_N = 10
REBUILT_TICKS = 3
CLOCK = time.thread_time
"""CPU time of the measuring thread: the cost on one core, not disturbed by other processes on a
loaded machine."""


def _pgmpy_ve():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", FutureWarning)
        from pgmpy.inference import VariableElimination
    return VariableElimination


# -- synthetic graphs ---------------------------------------------------------------------------
def synthetic_nodes(n_intentions: int, n_actions: int, seed: int = 0):
    """Contexts, intention nodes, action nodes and ``P(a | I)`` of a random IG (seeded)."""
    from services.intention_recognition.graph import BOOL_STATES, ActionNode, ContextNode, IntentionNode

    rng = np.random.default_rng([seed, n_intentions, n_actions])
    contexts = {}
    for k in range(CONTEXTS):
        p = float(rng.uniform(0.2, 0.8))
        contexts[f"c{k}"] = ContextNode(f"c{k}", BOOL_STATES, (1 - p, p))
    names = list(contexts)
    intentions = []
    for i in range(n_intentions):
        parents = tuple(sorted(rng.choice(names, size=int(rng.integers(1, 3)), replace=False).tolist()))
        table = {combo: float(rng.uniform(0.1, 0.9))
                 for combo in itertools.product(*(contexts[p].states for p in parents))}
        intentions.append(IntentionNode(f"i{i}", parents, table))
    actions = [ActionNode(f"a{j}", ("hand_distance", "hand_toward") if j % 2 == 0 else ("body_distance", "body_toward"))
               for j in range(n_actions)]
    dists = {}
    for node in intentions:
        w = rng.dirichlet(np.ones(n_actions))
        dists[node.name] = {a.id: float(x) for a, x in zip(actions, w)}
    return contexts, intentions, actions, dists


def build_graph(contexts, intentions, actions, dists):
    from schemas.domain import RecognitionSettings
    from services.intention_recognition.graph import IntentionGraph

    s = RecognitionSettings()
    return IntentionGraph(contexts, intentions, actions, dists, toward_table=s.toward_table,
                          distance_table=s.distance_table)


def random_evidence(graph, rng: np.random.Generator):
    """One tick's evidence: every observation node a random valid value, contexts half observed."""
    from services.intention_recognition.graph import obs_states

    ctx = {name: str(rng.choice(node.states)) for name, node in graph.contexts.items() if rng.random() < 0.5}
    obs = {(a.id, kind): str(rng.choice(obs_states(kind))) for a in graph.actions for kind in a.observations}
    return ctx, obs


def structure(graph) -> str:
    """``'xor'`` while one exclusive-or node has every intention as a parent (a table of 2^N columns)."""
    model = graph.model()
    if "one_intention" in model.nodes() and len(graph.intentions) > 1:
        parents = len(model.get_cpds("one_intention").variables) - 1
        if parents == len(graph.intentions):
            return "xor"
    return "categorical"


PINNED = Pinned(
    machine="2-vCPU Intel Xeon VM (x86_64, Linux 6.18, Python 3.11.7), thread CPU time",
    measured="2026-12-15, load average 7-10 (machine shared with other sessions): full run, and --quick for "
             "the quick-only cells",
    values={
        ("ig_build_ms", 2, 2): 0.979, ("ig_build_ms", 2, 10): 2.19, ("ig_build_ms", 2, 50): 11.5,
        ("ig_build_ms", 5, 2): 1.55, ("ig_build_ms", 5, 10): 2.59, ("ig_build_ms", 5, 50): 11.4,
        ("ig_build_ms", 10, 2): 2.39, ("ig_build_ms", 10, 10): 3.70, ("ig_build_ms", 10, 50): 12.4,
        ("ig_build_ms", 20, 2): 4.98, ("ig_build_ms", 20, 10): 6.51, ("ig_build_ms", 20, 50): 16.9,
        ("ig_build_ms", 2, 4): 1.77, ("ig_build_ms", 3, 2): 1.11, ("ig_build_ms", 3, 4): 1.53,
        ("mdp_solve_ms", "switches", 2): 0.0253, ("mdp_solve_ms", "switches", 3): 0.0495,
        ("mdp_solve_ms", "switches", 4): 0.0572, ("mdp_solve_ms", "switches", 6): 0.197,
        ("mdp_solve_ms", "switches", 8): 0.868, ("mdp_solve_ms", "switches", 10): 5.55,
        ("mdp_solve_ms", "switches", 12): 40.2,
        ("mdp_solve_ms", "household", 0): 0.178,
    },
)
"""Fixed references of the growth metrics, keyed ``("ig_build_ms", N, A)``,
``("mdp_solve_ms", "switches", k)`` and ``("mdp_solve_ms", "household", extra)``: medians of
one full run (and one ``--quick`` run for the quick cells) of this suite. (The pinned household
figure with one extra glass and bottle, 25.0 ms, was the solve of a space cut at the 4000-state
budget; that case is now the whole exact space, with no pinned figure yet.)"""


# -- the baseline and the comparison ------------------------------------------------------------
def query_variables(graph) -> list[str]:
    """What ``graph.query`` reports: the intention nodes (``int:NAME``, else one categorical
    ``intention`` node) and the action node."""
    nodes = set(graph.model().nodes())
    ints = sorted(n for n in nodes if str(n).startswith("int:"))
    if not ints and "intention" in nodes:
        ints = ["intention"]
    return ints + ["action"]


def rebuilt_query(graph, ctx, obs):
    """pgmpy's plain variable elimination, the engine rebuilt for this one query (extra information)."""
    ve = _pgmpy_ve()(graph.model())
    ev = graph._evidence(ctx, obs)
    return ve.query(query_variables(graph), evidence=ev, joint=False, show_progress=False)


def max_abs_diff(post, factors) -> float:
    """Largest difference between a :class:`Posterior` and the baseline's marginals."""
    diff = 0.0
    seen_int, seen_act = set(), set()
    for var, f in factors.items():
        states = f.state_names[var]
        values = np.asarray(f.values, dtype=float)
        if var == "action":
            for s, v in zip(states, values):
                if s not in post.actions:
                    return math.inf
                diff = max(diff, abs(post.actions[s] - v))
                seen_act.add(s)
        elif str(var).startswith("int:"):
            name = var[4:]
            if name not in post.intentions:
                return math.inf
            diff = max(diff, abs(post.intentions[name] - values[states.index("true")]))
            seen_int.add(name)
        else:  # one categorical intention node: its states are the intentions
            for s, v in zip(states, values):
                name = s[4:] if str(s).startswith("int:") else s
                if name in post.intentions:
                    diff = max(diff, abs(post.intentions[name] - v))
                    seen_int.add(name)
                elif v > 1e-12:
                    return math.inf  # probability on a state the posterior does not report
    if seen_int != set(post.intentions) or seen_act != set(post.actions):
        return math.inf
    return diff


def posterior_diff(post, other) -> float:
    """Largest difference between two :class:`Posterior` s (inf when they name different nodes)."""
    if set(post.intentions) != set(other.intentions) or set(post.actions) != set(other.actions):
        return math.inf
    diffs = [abs(post.intentions[k] - other.intentions[k]) for k in post.intentions]
    diffs += [abs(post.actions[k] - other.actions[k]) for k in post.actions]
    return max(diffs, default=0.0)


# -- timing -------------------------------------------------------------------------------------
def _repeat(fn, reps: int, budget_s: float, least: int = 3) -> list[float]:
    """ms of ``fn()`` per call: ``reps`` calls, fewer (at least ``least``) past ``budget_s`` of CPU."""
    out, spent = [], 0.0
    for _ in range(reps):
        t0 = CLOCK()
        fn()
        dt = CLOCK() - t0
        out.append(dt * 1000)
        spent += dt
        if len(out) >= least and spent > budget_s:
            break
    return out


def measure_build(n: int, a: int, reps: int, budget_s: float) -> tuple[float, int]:
    nodes = synthetic_nodes(n, a)
    times = _repeat(lambda: build_graph(*nodes).model(), reps, budget_s)
    return median(times), len(times)


def measure_update(graph, ticks: int, budget_s: float, seed: int = 0, rebuilt_ticks: int = REBUILT_TICKS) -> dict:
    """Median ms of ``graph.query`` per tick and of the kept pgmpy engine (``graph.query_pgmpy``) on
    the same evidence, the rebuilt engine on the first ``rebuilt_ticks`` ticks, and the largest
    difference between the posteriors."""
    rng = np.random.default_rng(seed)
    first = random_evidence(graph, rng)
    graph.query(*first)  # the first query of a new graph compiles its tables
    graph.query_pgmpy(*first)  # and builds pgmpy's engine, kept for the graph's life
    ours, base, rebuilt, diff, spent = [], [], [], 0.0, 0.0
    for k in range(ticks):
        ctx, obs = random_evidence(graph, rng)
        t0 = CLOCK()
        post = graph.query(ctx, obs)
        t1 = CLOCK()
        kept = graph.query_pgmpy(ctx, obs)
        t2 = CLOCK()
        ours.append((t1 - t0) * 1000)
        base.append((t2 - t1) * 1000)
        diff = max(diff, posterior_diff(post, kept))
        spent += t2 - t0
        if k < rebuilt_ticks:
            t3 = CLOCK()
            factors = rebuilt_query(graph, ctx, obs)
            rebuilt.append((CLOCK() - t3) * 1000)
            diff = max(diff, max_abs_diff(post, factors))
        if k >= 2 and spent > budget_s:
            break
    return {"ours": median(ours), "baseline": median(base), "rebuilt": median(rebuilt), "rebuilt_n": len(rebuilt),
            "diff": diff, "n": len(ours)}


# -- the cookie scenario ------------------------------------------------------------------------
def cookie_graph():
    """Max's IG at the table of the cookie scenario, built as ``HumanRecognizer.step`` builds it."""
    from sim.loader import load_scenario
    from services.intention_recognition.entities import EntityTable, applicable
    from services.intention_recognition.graph import ActionNode, IntentionGraph, contexts_of, intention_nodes
    from services.intention_recognition.mdp import MDPCache
    from services.intention_recognition.observations import observation_kinds

    loaded = load_scenario("cookie")
    domain, sc = loaded.domain, loaded.scenario
    entities = EntityTable.from_scenario(loaded).by_type
    human = "max"
    state = {(human, "isAt"): "table", (human, "hasObject"): "none", (human, "isInRoom"): "living_room",
             ("cookie_box", "isAt"): "table", ("cookie_box", "isOpen"): False, ("cookie_box", "capacity"): 1.0,
             ("water_bottle", "isAt"): "table", ("water_bottle", "capacity"): 1.0,
             ("mug", "isAt"): "table", ("mug", "capacity"): 0.0, ("cookies", "isAt"): "kitchen",
             ("bob", "isAt"): "sofa", ("bob", "hasObject"): "none",
             ("robot", "isAt"): "sofa", ("robot", "hasObject"): "none"}
    mdps = MDPCache()
    wanted = sc.intentions
    int_nodes = [n for n in intention_nodes(domain) if wanted is None or n.name in wanted]
    acts = applicable(domain, entities, human, state)
    ids = [a.id for a in acts]
    dists = {n.name: mdps.get(domain, n.name, human, entities).action_distribution(state, ids) for n in int_nodes}
    nodes = [ActionNode(a.id, observation_kinds(domain.actions[a.name])) for a in acts]
    s = domain.recognition
    graph = IntentionGraph(contexts_of(domain), int_nodes, nodes, dists, toward_table=s.toward_table,
                           distance_table=s.distance_table)
    return graph, {"scenario": "cookie", "human": human, "intentions": len(int_nodes), "actions": len(nodes),
                   "achievable": sum(d is not None for d in dists.values())}


# -- MDPs ---------------------------------------------------------------------------------------
def switches_domain(k: int):
    """k switches, each turned on and off by the human; the intention: every switch on."""
    from schemas.domain import Domain

    return Domain.model_validate({
        "name": f"switches_{k}",
        "types": {"agent": None, "human": "agent", "switch": None},
        "actions": {
            "turn_on": {"parameters": {"agent": "human", "switch": "switch"}, "target": "$switch",
                        "observation": "hand", "preconditions": [["$switch", "isOn", False]],
                        "postconditions": [["$switch", "isOn", True]]},
            "turn_off": {"parameters": {"agent": "human", "switch": "switch"}, "target": "$switch",
                         "observation": "hand", "preconditions": [["$switch", "isOn", True]],
                         "postconditions": [["$switch", "isOn", False]]},
        },
        "intentions": {"all_on": {"goal": [[f"s{j}", "isOn", True] for j in range(k)]}},
    })


def _solve_case(mdp, state, reps: int, budget_s: float) -> tuple[float, dict]:
    t0 = CLOCK()
    mdp.ensure(state)  # explores the reachable states and solves once
    explore_ms = (CLOCK() - t0) * 1000
    times = _repeat(mdp.solve, reps, budget_s)
    return median(times), {"state_variables": len(mdp.keys), "states": len(mdp.states),
                           "actions": len(mdp.action_ids), "truncated": mdp.truncated,
                           "explore_ms": round(explore_ms, 3), "n": len(times)}


def measure_switches(k: int, reps: int, budget_s: float) -> tuple[float, dict]:
    from services.intention_recognition.mdp import HumanMDP

    d = switches_domain(k)
    entities = {"agent": ["h"], "human": ["h"], "switch": [f"s{j}" for j in range(k)]}
    mdp = HumanMDP(d, "all_on", "h", entities)
    ms, params = _solve_case(mdp, {(f"s{j}", "isOn"): False for j in range(k)}, reps, budget_s)
    return ms, {"domain": "switches", **params}


def household_mdp(extra: int, max_states: int | None = None):
    """Greg's DrinkWater (4.4) with ``extra`` more glasses and bottles on the table: the MDP and its
    start state (tests/intentions/test_abstraction.py checks the abstraction on the same problem)."""
    from sim.loader import load_scenario
    from services.intention_recognition.entities import EntityTable
    from services.intention_recognition.mdp import HumanMDP

    loaded = load_scenario("greg_drink_water")
    entities = {t: list(v) for t, v in EntityTable.from_scenario(loaded).by_type.items()}
    human = "greg"
    state = {(human, "isAt"): "shelf", (human, "hasObject"): "none", ("glass", "isAt"): "table",
             ("bottle", "isAt"): "table", ("glass", "capacity"): 0.0, ("bottle", "capacity"): 1.0,
             ("robot", "isAt"): "kitchen", ("robot", "hasObject"): "none"}
    for j in range(extra):
        for base, cap in (("glass", 0.0), ("bottle", 1.0)):
            oid = f"{base}_{j}"
            for ids in entities.values():
                if base in ids:
                    ids.append(oid)
            state[(oid, "isAt")] = "table"
            state[(oid, "capacity")] = cap
    return HumanMDP(loaded.domain, "drink_water", human, entities, max_states=max_states), state


def measure_household(extra: int, reps: int, budget_s: float) -> tuple[float, dict]:
    """Greg's DrinkWater (4.4) with ``extra`` more glasses and bottles on the table, the exact model
    explored up to :data:`EXACT_BUDGET` states (NaN: the space passes it, no exact solve)."""
    mdp, state = household_mdp(extra, max_states=EXACT_BUDGET)
    t0 = CLOCK()
    i = mdp.ensure(state)
    first_ms = (CLOCK() - t0) * 1000
    info = {"domain": "household", "intention": "drink_water", "extra_glasses_bottles": extra, "model": "exact",
            "budget": EXACT_BUDGET, "state_variables": len(mdp.keys), "states": len(mdp.states),
            "actions": len(mdp.action_ids), "truncated": mdp.truncated, "explore_ms": round(first_ms, 3),
            "first_answer_ms": round(first_ms, 3)}
    if mdp.truncated:
        return math.nan, {**info, "lower_bound": True, "n": 0}
    times = _repeat(mdp.solve, reps, budget_s)
    return median(times), {**info, "value": float(mdp.v[i]), "n": len(times)}


def measure_abstracted(extra: int, reps: int, budget_s: float) -> tuple[float, dict]:
    """The same problem answered by its abstraction (parameters 9.3.1, abstract values 9.3.4)."""
    from services.intention_recognition.abstraction import AbstractHumanMDP

    firsts = []
    for _ in range(3):
        mdp, state = household_mdp(extra)
        t0 = CLOCK()
        ab = AbstractHumanMDP(mdp, mdp.abstraction_width)
        value = ab.value(mdp.project(state))
        firsts.append((CLOCK() - t0) * 1000)
    models = list(ab.models.values())
    times = _repeat(lambda: [m.solve() for m in models], reps, budget_s)
    d = ab.describe()
    return median(times), {"domain": "household", "intention": "drink_water", "extra_glasses_bottles": extra,
                           "model": "abstracted", "states": ab.n_states, "models": d["models"], "width": d["width"],
                           "candidates": d["candidates"], "truncated": d["truncated"], "value": value,
                           "first_answer_ms": round(median(firsts), 3), "n": len(times)}


# -- the suite ----------------------------------------------------------------------------------
def run(args) -> list[Result]:
    """The full grid, or with ``args.quick`` (``hri bench --quick``) a tiny one and fewer repetitions."""
    quick = bool(getattr(args, "quick", False))
    ns = QUICK_INTENTIONS if quick else INTENTIONS
    as_ = QUICK_ACTIONS if quick else ACTIONS
    build_reps, build_budget = (3, 0.3) if quick else (7, 3.0)
    ticks, update_budget = (5, 0.5) if quick else (30, 4.0)
    results: list[Result] = []

    probe = build_graph(*synthetic_nodes(3, 2))
    kind = structure(probe)
    cells = [(n, a) for n in ns for a in as_ if kind != "xor" or n <= MAX_EXPONENTIAL_N]
    skipped = [(n, a) for n in ns for a in as_ if (n, a) not in cells]
    if skipped:
        print(f"hri bench intentions: skipped {skipped}: the graph's exclusive-or node has 2^N parent "
              f"configurations (N > {MAX_EXPONENTIAL_N})", file=sys.stderr)

    build_base, base_reps = measure_build(ns[0], as_[0], build_reps, build_budget)
    worst = 0.0
    for n, a in cells:
        first = (n, a) == (ns[0], as_[0])
        ms, reps = (build_base, base_reps) if first else measure_build(n, a, build_reps, build_budget)
        params = {"intentions": n, "actions": a, "contexts": CONTEXTS, "n": reps, "clock": "thread_cpu",
                  "structure": kind}
        results.append(growth_result("ig_build_ms", ms, "ms", smallest=build_base,
                                     smallest_is=f"{ns[0]} intentions x {as_[0]} actions", pinned=PINNED,
                                     key=("ig_build_ms", n, a), params=params))
        graph = build_graph(*synthetic_nodes(n, a))
        u = measure_update(graph, ticks, update_budget, seed=n * 100 + a)
        worst = max(worst, u["diff"])
        results.append(Result("ig_update_ms", u["ours"], "ms", baseline=u["baseline"],
                              params={**params, "n": u["n"], **_update_params(u)}))
    graph, params = cookie_graph()
    u = measure_update(graph, ticks * 2, update_budget)
    worst = max(worst, u["diff"])
    params = {**params, "n": u["n"], "clock": "thread_cpu", "structure": structure(graph), **_update_params(u)}
    results.append(Result("ig_update_ms", u["ours"], "ms", baseline=u["baseline"], params=params))
    results.append(Result("ig_update_target_ratio", u["ours"] / TARGET_MS, "ratio", baseline=1.0,
                          params={"scenario": "cookie", "target_ms": TARGET_MS}))
    results.append(Result("ig_update_max_abs_diff", worst / TOLERANCE, "1e-9", baseline=1.0,
                          params={"max_abs_diff": worst, "tolerance": TOLERANCE, "cells": len(cells) + 1,
                                  "cookie": u["diff"]}))
    if worst >= TOLERANCE:
        print(f"hri bench intentions: posteriors differ from the baseline by {worst}", file=sys.stderr)

    mdp_reps, mdp_budget = (3, 0.3) if quick else (9, 2.0)
    ks = QUICK_SWITCHES if quick else SWITCHES
    solve_base = None
    for k in ks:
        ms, params = measure_switches(k, mdp_reps, mdp_budget)
        solve_base = ms if solve_base is None else solve_base
        results.append(growth_result("mdp_solve_ms", ms, "ms", smallest=solve_base, smallest_is=f"{ks[0]} switches",
                                     pinned=PINNED, key=("mdp_solve_ms", "switches", k),
                                     params={**params, "clock": "thread_cpu"}))
    house_base = states_base = None
    extras = HOUSEHOLD_EXTRA[:1] if quick else HOUSEHOLD_EXTRA
    states_vs = f"the exact model with {extras[0]} extra glass and bottle"
    exact: dict[int, tuple[float, dict]] = {}
    for extra in extras:
        ms, params = measure_household(extra, mdp_reps, mdp_budget)
        house_base = ms if house_base is None else house_base
        results.append(growth_result("mdp_solve_ms", ms, "ms", smallest=house_base,
                                     smallest_is=f"household drink_water with {extras[0]} extra glass and bottle",
                                     pinned=PINNED, key=("mdp_solve_ms", "household", extra),
                                     params={**params, "clock": "thread_cpu"}))
        exact[extra] = (ms, params)
        states_base = params["states"] if states_base is None else states_base
        results.append(Result("mdp_states", params["states"], "states", baseline=states_base,
                              params={**params, "clock": "thread_cpu", "baseline_is": states_vs}))
    for extra in extras:
        ms, params = measure_abstracted(extra, mdp_reps, mdp_budget)
        ex_ms, ex = exact[extra]
        params = {**params, "clock": "thread_cpu", "baseline_is": "the exact model of the same household"
                  + (" (its states a lower bound; no exact solve)" if ex["truncated"] else "")}
        results.append(Result("mdp_solve_ms", ms, "ms", baseline=None if math.isnan(ex_ms) else ex_ms, params=params))
        results.append(Result("mdp_states", params["states"], "states", baseline=ex["states"], params=params))
    return results


def _update_params(u: dict) -> dict:
    return {"baseline": "pgmpy VariableElimination kept per graph (graph.query_pgmpy)",
            "rebuilt_engine_ms": round(u["rebuilt"], 4), "rebuilt_engine_n": u["rebuilt_n"],
            "rebuilt_engine_ratio": round(u["ours"] / u["rebuilt"], 6) if u["rebuilt"] else None,
            "max_abs_diff": u["diff"]}
