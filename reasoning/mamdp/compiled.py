"""A compiled model: reachable states, transitions, costs and its solution (9.3, 9.4.4-9.4.6, A.1).

* **States.** Start states ``S0`` are the congruent combinations of values where every agent's
  start condition holds (9.4.5: the AND of the ``S0_i``), or given start states. The state space is
  what the actions reach from them (``S0`` prunes unreachable states, A.1); goal states are not
  expanded.
* **Goal states.** ``G``: states where any agent's goal holds (9.4.5: the OR of the ``G_i``).
* **Costs.** A primitive action costs the largest of its agents' costs (9.4.6); a macro costs its
  sub-model's expected cost from the entry state (:mod:`reasoning.mamdp.macros`). In a MAMDP a
  transition into ``G`` costs instead ``sum_{i | single_i(s_a) not in G_i} expectedCost_i(single_i(s_a))``
  (9.4.6): what the agents that have not reached their goal still need, with minimal help.
* **Solving.** Vectorised value iteration (:func:`reasoning.value_iteration.value_iteration`), the
  indefinite-horizon cost setting of A.1 (no discount, ``G`` absorbing at cost 0).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp

from reasoning.value_iteration import (SparseMDP, Solution, absorption, evaluate_policy, transient_system,
                                       value_iteration)

from .actions import CAction, Kind, outcomes
from .errors import ModelError
from .space import Space

MacroExpander = Callable[["CompiledModel", list[int], np.ndarray, list[np.ndarray]],
                         tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]]
"""``(model, macro action indices, states, single_i of the states) -> (src, action, dst, prob, cost)``:
one row per outcome of every macro action from the layer ``states`` (``src`` a row of ``states``)."""
"""``(model, action index, states) -> (applicable, src, dst, prob, cost per applicable state)``."""
ExpectedCost = Callable[[int, np.ndarray], np.ndarray]
"""``(slot, single_i states) -> expectedCost_i`` (inf where agent i cannot reach its goal)."""


class TimeCap(ModelError):
    """A build stopped at its time cap (``Hierarchy(deadline=...)``, CPU seconds of the thread)."""


@dataclass
class Stats:
    states: int = 0
    pairs: int = 0
    rows: int = 0
    sweeps: int = 0
    explore_s: float = 0.0
    solve_s: float = 0.0


@dataclass
class CompiledModel:
    """States, transitions and solution of one model; shared by every instance with its name."""

    key: str
    space: Space
    actions: list[CAction]
    states: np.ndarray = field(repr=False, default=None)
    codes: np.ndarray = field(repr=False, default=None)
    goal: np.ndarray = field(repr=False, default=None)
    mdp: SparseMDP | None = field(repr=False, default=None)
    solution: Solution | None = field(repr=False, default=None)
    incurred: np.ndarray | None = field(repr=False, default=None)
    stats: Stats = field(default_factory=Stats)
    assisted: bool = False
    _absorption: object = field(repr=False, default=None)
    _transient: tuple | None = field(repr=False, default=None)
    _slot_goal: list = field(repr=False, default_factory=list)
    _exits: dict = field(repr=False, default_factory=dict)

    # -- lookups --------------------------------------------------------------------------------
    @property
    def name(self) -> str:
        return self.space.name

    @property
    def n_states(self) -> int:
        return len(self.codes)

    def index(self, rows: np.ndarray) -> np.ndarray:
        """Indices of states given as value rows (-1 for a state the model does not have)."""
        codes = self.space.encode(np.atleast_2d(rows))
        pos = np.searchsorted(self.codes, codes)
        pos = np.minimum(pos, len(self.codes) - 1)
        return np.where(self.codes[pos] == codes, pos, -1)

    def goal_of(self, rows: np.ndarray) -> np.ndarray:
        """``G`` (9.4.5): some agent's goal holds."""
        g = np.zeros(len(rows), dtype=bool)
        for i, test in enumerate(self._slot_goal):
            g |= test(self.single(i, rows))
        return g

    def single(self, i: int, rows: np.ndarray) -> np.ndarray:
        return self.space.single(i, rows) if self.space.n > 1 else rows

    @property
    def value(self) -> np.ndarray:
        return self.solution.value

    def policy_action(self, state: int) -> int:
        """The policy's action (index into :attr:`actions`) in state ``state``; -1 if none."""
        pair = int(self.solution.policy[state])
        return -1 if pair < 0 else int(self.mdp.sa_action[pair])

    def q_values(self, state: int) -> dict[int, float]:
        """``Q(s, a)`` of every applicable action (inf where it leads to a dead end)."""
        lo = np.searchsorted(self.mdp.sa_state, state, side="left")
        hi = np.searchsorted(self.mdp.sa_state, state, side="right")
        return {int(self.mdp.sa_action[k]): float(self.solution.q[k]) for k in range(lo, hi)}

    def absorption(self):
        """``B[s, g]``: where the policy started in ``s`` ends (Hauskrecht et al. 1998)."""
        if self._absorption is None:
            self._absorption = absorption(self.mdp, self.solution.policy, system=self._system())
        return self._absorption

    def _system(self):
        """The policy's :func:`~reasoning.value_iteration.transient_system` (one per solution)."""
        if self._transient is None or self._transient[0] is not self.solution:
            self._transient = (self.solution, transient_system(self.mdp, self.solution.policy))
        return self._transient[1]

    def exit_classes(self, cols: tuple[int, ...]):
        """Where the policy ends, seen only through columns ``cols``: ``(class rows, B_X)``.

        ``B_X[s, k]`` is the probability of ending in a state whose values on ``cols`` are class
        ``k`` (``B`` summed over the states a parent cannot tell apart). Cached per ``cols``.
        """
        hit = self._exits.get(cols)
        if hit is None:
            b = self.absorption()
            proj = self.states[:, list(cols)] if cols else np.zeros((self.n_states, 0), dtype=np.int64)
            radix = self.space.radix[list(cols)] if cols else np.zeros(0, dtype=np.int64)
            code = np.zeros(self.n_states, dtype=np.int64)
            for k in range(len(cols)):
                code = code * radix[k] + proj[:, k]
            ucode, first, cls = np.unique(code, return_index=True, return_inverse=True)
            x = sp.csr_matrix((np.ones(self.n_states), (np.arange(self.n_states), cls.reshape(-1))),
                              shape=(self.n_states, len(ucode)))
            hit = self._exits[cols] = (proj[first], (b @ x).tocsr())
        return hit

    def macro_cost(self, incurred: bool = True) -> np.ndarray:
        """Expected cost of running this model as a macro, per state (see :mod:`.macros`)."""
        return self.incurred if incurred and self.incurred is not None else self.solution.value

    # -- building ---------------------------------------------------------------------------------
    def start_states(self) -> np.ndarray:
        """``S0`` (9.4.5): congruent value combinations where every agent's start condition holds."""
        rows = self.space.product()
        ok = self.space.congruent(rows)
        rows = rows[ok]
        for i, slot in enumerate(self.space.slots):
            own = self.space.slot_space(i) if self.space.n > 1 else self.space
            test = slot.model.start.compile(own.table, f"{self.name}: start")
            rows = rows[test(self.single(i, rows))]
        return rows

    def compile_tests(self) -> None:
        self._slot_goal = []
        for i, slot in enumerate(self.space.slots):
            own = self.space.slot_space(i) if self.space.n > 1 else self.space
            self._slot_goal.append(slot.model.goal.compile(own.table, f"{self.name}: goal"))

    def explore(self, start: np.ndarray, expand_macro: MacroExpander | None,
                max_states: int = 5_000_000, deadline: float | None = None) -> None:
        """Breadth-first closure of ``start`` under every action; records the transition rows."""
        t0 = time.perf_counter()
        self.compile_tests()
        space = self.space
        start = np.atleast_2d(np.asarray(start, dtype=np.int64))
        bad = ~space.congruent(start)
        if bad.any():
            raise ModelError(f"{self.name}: start state {space.describe(start[np.flatnonzero(bad)[0]])} is incongruent")
        known = np.unique(space.encode(start))
        frontier = space.decode(known)
        rec_src, rec_act, rec_dst, rec_p, rec_c = [], [], [], [], []
        macro = [a for a, action in enumerate(self.actions) if action.is_macro]
        primitive = [a for a, action in enumerate(self.actions) if not action.is_macro]
        if macro and expand_macro is None:
            raise ModelError(f"{self.name}: macro {self.actions[macro[0]].name} without a hierarchy")
        while len(frontier):
            layer = len(rec_dst)
            expand = frontier[~self.goal_of(frontier)]
            if len(expand):
                singles = [self.single(i, expand) for i in range(space.n)]
                src_codes = space.encode(expand)
                for a_idx in primitive:
                    action = self.actions[a_idx]
                    app, src, dst, prob = outcomes(space, action, expand, singles)
                    if not len(src):
                        continue
                    rec_src.append(src_codes[src])
                    rec_act.append(np.full(len(src), a_idx, dtype=np.int64))
                    rec_dst.append(space.encode(dst))
                    rec_p.append(prob)
                    rec_c.append(np.full(len(src), action.cost))
                if macro:
                    src, act, dst, prob, cost = expand_macro(self, macro, expand, singles)
                    if len(src):
                        rec_src.append(src_codes[src])
                        rec_act.append(act)
                        rec_dst.append(space.encode(dst))
                        rec_p.append(prob)
                        rec_c.append(cost)
            new = np.unique(np.concatenate(rec_dst[layer:])) if len(rec_dst) > layer else np.zeros(0, np.int64)
            new = np.setdiff1d(new, known, assume_unique=True)
            if len(known) + len(new) > max_states:
                raise ModelError(f"{self.name}: more than {max_states} states")
            if deadline is not None and time.thread_time() > deadline:
                raise TimeCap(f"{self.name}: time cap reached while exploring ({len(known)} states so far)")
            known = np.union1d(known, new)
            frontier = space.decode(new)
        self.codes = known
        self.states = space.decode(known)
        self.goal = self.goal_of(self.states)
        cat = (lambda xs, dt: np.concatenate(xs).astype(dt) if xs else np.zeros(0, dtype=dt))
        self._rows = (cat(rec_src, np.int64), cat(rec_act, np.int64), cat(rec_dst, np.int64),
                      cat(rec_p, np.float64), cat(rec_c, np.float64))
        self.stats.states = len(known)
        self.stats.explore_s = time.perf_counter() - t0

    def build_mdp(self, expected_cost: ExpectedCost | None) -> None:
        """The sparse MDP of the explored rows, with the goal costs of 9.4.6 in a MAMDP."""
        src_c, act, dst_c, prob, cost = self._rows
        src = np.searchsorted(self.codes, src_c)
        dst = np.searchsorted(self.codes, dst_c)
        order = np.lexsort((act, src))
        src, act, dst, prob, cost = src[order], act[order], dst[order], prob[order], cost[order]
        pair_key = src * (len(self.actions) + 1) + act
        uniq, first, row_sa = np.unique(pair_key, return_index=True, return_inverse=True)
        sa_state, sa_action = src[first], act[first]
        step = cost.copy()
        if self.space.n > 1 and expected_cost is not None:
            into_goal = self.goal[dst]
            if into_goal.any():
                rows_g = np.flatnonzero(into_goal)
                s_rows = self.states[src[rows_g]]
                total = np.zeros(len(rows_g))
                for i in range(self.space.n):
                    si = self.single(i, s_rows)
                    at_goal = self._slot_goal[i](si)
                    ec = expected_cost(i, si)
                    total += np.where(at_goal, 0.0, ec)
                cost[rows_g] = total
        finite = np.isfinite(cost)
        if not finite.all():
            bad_pairs = np.unique(row_sa[~finite])
            keep_pair = np.ones(len(uniq), dtype=bool)
            keep_pair[bad_pairs] = False
            keep_rows = keep_pair[row_sa]
            remap = np.cumsum(keep_pair) - 1
            sa_state, sa_action = sa_state[keep_pair], sa_action[keep_pair]
            row_sa = remap[row_sa[keep_rows]]
            dst, prob, cost, step = dst[keep_rows], prob[keep_rows], cost[keep_rows], step[keep_rows]
        self._step_cost = step
        self.mdp = SparseMDP(n_states=len(self.codes), sa_state=sa_state, sa_action=sa_action, row_sa=row_sa,
                             row_next=dst, row_prob=prob, row_cost=cost, goal=self.goal)
        self.stats.pairs, self.stats.rows = self.mdp.n_pairs, len(row_sa)
        del self._rows

    def solve(self, tol: float = 1e-9, deadline: float | None = None) -> None:
        t0 = time.perf_counter()
        if deadline is not None and time.thread_time() > deadline:
            raise TimeCap(f"{self.name}: time cap reached before solving")
        self.solution = value_iteration(self.mdp, tol=tol)
        self.stats.sweeps = self.solution.sweeps
        if self.space.n > 1:
            policy = self.solution.policy
            self.incurred = evaluate_policy(self.mdp, policy, costs=self._step_cost, system=self._system())
            self.incurred[~np.isfinite(self.solution.value)] = np.inf
        self.stats.solve_s = time.perf_counter() - t0
