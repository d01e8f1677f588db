"""Vectorised value iteration over sparse tabular MDPs (thesis appendix A.1, A.2).

One solver for every fully observable tabular model of the reasoning core: the indefinite-horizon
cost MDPs of chapter 9 (goal states ``G``, costs > 0 outside ``G``, no discount: a *stochastic
shortest path* problem) and discounted reward MDPs (``discount < 1``, maximising).

A model is a :class:`SparseMDP`: its state-action pairs (``sa_state``, ``sa_action``, sorted by
state) and its transition rows (``row_sa``, ``row_next``, ``row_prob``, ``row_cost``): row ``k``
says that taking pair ``row_sa[k]`` leads to ``row_next[k]`` with probability ``row_prob[k]`` at
cost ``C(s, a, s') = row_cost[k]``. One sweep is three numpy calls: ``Q = bincount(row_sa,
p * (c + gamma V[next]))``, ``V = minimum.reduceat(Q)`` (or ``maximum``) over each state's pairs.

Stochastic shortest paths need every state's value to be finite: :func:`proper_states` computes
the states from which some policy reaches ``G`` with probability 1 (the standard fixed point
"keep the states that can reach G using only actions that never leave the set"). States outside it
get ``V = inf`` and the pairs that may reach them are not used, so value iteration from ``V = 0``
converges to the optimum. :func:`evaluate_policy` and :func:`absorption` solve the linear systems
of a fixed policy's Markov chain (the method of Hauskrecht et al. 1998 for macro actions, A.2).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla


class SolverError(ValueError):
    """A model that cannot be solved as asked (inconsistent arrays, no proper policy)."""


@dataclass
class SparseMDP:
    """A tabular MDP with sparse transitions; see the module docstring for the layout."""

    n_states: int
    sa_state: np.ndarray
    sa_action: np.ndarray
    row_sa: np.ndarray
    row_next: np.ndarray
    row_prob: np.ndarray
    row_cost: np.ndarray
    goal: np.ndarray

    def __post_init__(self) -> None:
        self.sa_state = np.asarray(self.sa_state, dtype=np.int64)
        self.sa_action = np.asarray(self.sa_action, dtype=np.int64)
        self.row_sa = np.asarray(self.row_sa, dtype=np.int64)
        self.row_next = np.asarray(self.row_next, dtype=np.int64)
        self.row_prob = np.asarray(self.row_prob, dtype=np.float64)
        self.row_cost = np.asarray(self.row_cost, dtype=np.float64)
        self.goal = np.asarray(self.goal, dtype=bool)
        m = len(self.sa_state)
        if len(self.sa_action) != m:
            raise SolverError("sa_state and sa_action differ in length")
        if m and np.any(np.diff(self.sa_state) < 0):
            raise SolverError("state-action pairs must be sorted by state")
        if not (len(self.row_sa) == len(self.row_next) == len(self.row_prob) == len(self.row_cost)):
            raise SolverError("transition row arrays differ in length")
        if self.goal.shape != (self.n_states,):
            raise SolverError(f"goal mask has shape {self.goal.shape}, expected ({self.n_states},)")
        if len(self.row_sa) and (self.row_sa.min() < 0 or self.row_sa.max() >= m):
            raise SolverError("a transition row names an unknown state-action pair")
        if len(self.row_next) and (self.row_next.min() < 0 or self.row_next.max() >= self.n_states):
            raise SolverError("a transition row leads to an unknown state")
        if np.any(self.row_prob < 0):
            raise SolverError("negative transition probability")
        totals = np.bincount(self.row_sa, weights=self.row_prob, minlength=m)
        bad = np.flatnonzero(np.abs(totals - 1.0) > 1e-9)
        if len(bad):
            k = bad[0]
            raise SolverError(
                f"the outcomes of pair {k} (state {self.sa_state[k]}, action {self.sa_action[k]}) "
                f"sum to {totals[k]:.6f}, not 1")

    @property
    def n_pairs(self) -> int:
        return len(self.sa_state)

    def pair_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """``start, count`` of each state's block of pairs (count 0 for a state with no pair)."""
        count = np.bincount(self.sa_state, minlength=self.n_states)
        start = np.concatenate(([0], np.cumsum(count)[:-1]))
        return start, count


@dataclass
class Solution:
    """Values, action values and greedy policy of a solved :class:`SparseMDP`."""

    value: np.ndarray
    q: np.ndarray = field(repr=False)
    policy: np.ndarray = field(repr=False)
    usable: np.ndarray = field(repr=False)
    sweeps: int = 0
    residual: float = 0.0

    def best_pair(self, state: int) -> int:
        """Index of the pair the policy takes in ``state`` (-1 in a goal or dead-end state)."""
        return int(self.policy[state])


def proper_states(mdp: SparseMDP) -> tuple[np.ndarray, np.ndarray]:
    """States from which some policy reaches ``G`` with probability 1, and the pairs it may use.

    Returns ``(proper, usable)``: boolean masks over states and over pairs. A pair is usable when
    its state is proper, not a goal, and all its outcomes are proper.
    """
    n, m = mdp.n_states, mdp.n_pairs
    proper = np.ones(n, dtype=bool)
    goal = mdp.goal
    pair_ok = np.ones(m, dtype=bool)
    while True:
        leaves = ~proper[mdp.row_next]
        bad_pairs = np.zeros(m, dtype=bool)
        if len(leaves):
            bad_pairs[mdp.row_sa[leaves]] = True
        pair_ok = ~bad_pairs & proper[mdp.sa_state] & ~goal[mdp.sa_state]
        # backward reachability of G through usable pairs
        reach = goal.copy()
        row_ok = pair_ok[mdp.row_sa] & (mdp.row_prob > 0)
        src = mdp.sa_state[mdp.row_sa[row_ok]]
        dst = mdp.row_next[row_ok]
        while True:
            new = np.zeros(n, dtype=bool)
            hit = reach[dst]
            new[src[hit]] = True
            new &= ~reach
            if not new.any():
                break
            reach |= new
        updated = proper & reach
        if np.array_equal(updated, proper):
            return proper, pair_ok
        proper = updated


def value_iteration(mdp: SparseMDP, *, discount: float = 1.0, maximise: bool = False,
                    tol: float = 1e-9, max_sweeps: int = 100_000) -> Solution:
    """Optimal values by synchronous (Jacobi) value iteration, vectorised.

    ``discount == 1`` and ``maximise=False`` is the stochastic shortest path setting of A.1: only
    :func:`proper_states` are solved, the others get ``inf``. Goal states are absorbing with value
    0 in every setting. Stops when the largest change of a sweep is below ``tol``.
    """
    if not 0 < discount <= 1:
        raise SolverError(f"discount must be in (0, 1], got {discount}")
    if discount == 1 and maximise:
        raise SolverError("an undiscounted maximisation has no finite value in general")
    n, m = mdp.n_states, mdp.n_pairs
    if discount == 1:
        proper, usable = proper_states(mdp)
    else:
        proper = np.ones(n, dtype=bool)
        usable = ~mdp.goal[mdp.sa_state]
    row_ok = usable[mdp.row_sa]
    r_sa, r_next = mdp.row_sa[row_ok], mdp.row_next[row_ok]
    r_pc = mdp.row_prob[row_ok] * mdp.row_cost[row_ok]
    r_p = mdp.row_prob[row_ok] * discount
    sa_states = mdp.sa_state[usable]
    if len(sa_states):
        owners, first = np.unique(sa_states, return_index=True)
    else:
        owners, first = np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64)
    usable_idx = np.flatnonzero(usable)
    reduce = np.maximum.reduceat if maximise else np.minimum.reduceat
    v = np.zeros(n)
    sweeps, residual = 0, 0.0
    for sweeps in range(1, max_sweeps + 1):
        q_all = np.bincount(r_sa, weights=r_pc + r_p * v[r_next], minlength=m)
        nv = np.zeros(n)
        if len(owners):
            nv[owners] = reduce(q_all[usable_idx], first)
        residual = float(np.max(np.abs(nv - v), initial=0.0))
        v = nv
        if residual < tol:
            break
    q = np.bincount(r_sa, weights=r_pc + r_p * v[r_next], minlength=m).astype(np.float64)
    q[~usable] = -np.inf if maximise else np.inf
    v = v.copy()
    if discount == 1:
        v[~proper] = np.inf
    policy = np.full(n, -1, dtype=np.int64)
    if len(owners):
        qs = q[usable_idx]
        arg = (np.maximum if maximise else np.minimum).reduceat(qs, first)
        # first pair of each state's block whose Q equals the block's best (ties: lowest action)
        block = np.repeat(np.arange(len(owners)), np.diff(np.append(first, len(qs))))
        is_best = np.isclose(qs, arg[block], rtol=0, atol=max(tol, 1e-12) * 10)
        cand = np.flatnonzero(is_best)
        _, pick = np.unique(block[cand], return_index=True)
        policy[owners] = usable_idx[cand[pick]]
    return Solution(value=v, q=q, policy=policy, usable=usable, sweeps=sweeps, residual=residual)


def policy_matrix(mdp: SparseMDP, policy: np.ndarray) -> sp.csr_matrix:
    """``P[s, s']`` of the Markov chain that follows ``policy`` (pairs; -1: no move, row empty)."""
    chosen = np.zeros(mdp.n_pairs, dtype=bool)
    chosen[policy[policy >= 0]] = True
    rows = chosen[mdp.row_sa]
    return sp.csr_matrix(
        (mdp.row_prob[rows], (mdp.sa_state[mdp.row_sa[rows]], mdp.row_next[rows])),
        shape=(mdp.n_states, mdp.n_states))


@dataclass
class TransientSystem:
    """The Markov chain of a fixed policy, split at the states where it acts (``idx``).

    Built once by :func:`transient_system` and shared by :func:`evaluate_policy` and
    :func:`absorption` of the same policy (a macro's cost and its exit distribution).
    """

    idx: np.ndarray
    pos: np.ndarray
    p: sp.csr_matrix
    p_t: sp.csr_matrix
    """The rows of ``p`` of the states in ``idx``."""
    ptt: sp.csr_matrix
    _a: sp.csc_matrix | None = field(default=None, repr=False)

    @property
    def a(self) -> sp.csc_matrix:
        """``I - P_TT`` (CSC, for the sparse LU)."""
        if self._a is None:
            self._a = (sp.identity(len(self.idx), format="csc") - self.ptt).tocsc()
        return self._a


def transient_system(mdp: SparseMDP, policy: np.ndarray) -> TransientSystem:
    moving = policy >= 0
    idx = np.flatnonzero(moving)
    pos = np.full(mdp.n_states, -1, dtype=np.int64)
    pos[idx] = np.arange(len(idx))
    p = policy_matrix(mdp, policy)
    p_t = p[idx]
    return TransientSystem(idx, pos, p, p_t, p_t[:, idx])


def evaluate_policy(mdp: SparseMDP, policy: np.ndarray, costs: np.ndarray | None = None, *,
                    system: TransientSystem | None = None) -> np.ndarray:
    """Expected accumulated cost of ``policy`` until a state where it takes no action.

    Solves ``(I - P_TT) v = c_T`` on the states where the policy acts (a sparse LU). ``costs``
    (per transition row, default ``row_cost``) lets the caller evaluate another cost of the same
    chain. The policy must reach a stopping state with probability 1 (a proper policy).
    ``system``: :func:`transient_system` of ``policy``, when the caller has it.
    """
    row_cost = mdp.row_cost if costs is None else np.asarray(costs, dtype=np.float64)
    system = transient_system(mdp, policy) if system is None else system
    idx, pos = system.idx, system.pos
    v = np.zeros(mdp.n_states)
    if not len(idx):
        return v
    chosen = np.zeros(mdp.n_pairs, dtype=bool)
    chosen[policy[policy >= 0]] = True
    rows = chosen[mdp.row_sa]
    c = np.bincount(pos[mdp.sa_state[mdp.row_sa[rows]]], weights=mdp.row_prob[rows] * row_cost[rows],
                    minlength=len(idx))
    try:
        v[idx] = spla.splu(system.a).solve(c)
    except RuntimeError as exc:
        raise SolverError(f"the policy does not terminate from every state it acts in ({exc})") from exc
    return v


def absorption(mdp: SparseMDP, policy: np.ndarray, tol: float = 1e-13, *,
               system: TransientSystem | None = None) -> sp.csr_matrix:
    """``B[s, g]``: probability that ``policy`` started in ``s`` stops in state ``g``.

    The absorption probabilities of the policy's Markov chain, ``B_T = (I - P_TT)^-1 P_TS``
    (Hauskrecht et al. 1998); rows of stopping states are the identity. A failed action that
    leaves the state unchanged is a self-loop: dividing each row by ``1 - P[s, s]`` removes it
    without changing where the chain ends, and the remaining chain of a planning policy is
    (almost) acyclic, so the sparse fixed point ``B = P_TS + P_TT B`` settles after as many
    rounds as the chain is deep. If it does not within ``n`` rounds, the system is solved by LU.
    """
    n = mdp.n_states
    system = transient_system(mdp, policy) if system is None else system
    idx = system.idx
    stop = np.flatnonzero(policy < 0)
    ident = sp.csr_matrix((np.ones(len(stop)), (stop, stop)), shape=(n, n))
    if not len(idx) or not len(stop):
        return ident
    p_ts = system.p_t[:, stop]
    ptt = system.ptt.tocoo()
    on_diag = ptt.row == ptt.col
    loop = np.zeros(len(idx))
    np.add.at(loop, ptt.row[on_diag], ptt.data[on_diag])
    if np.any(loop >= 1 - 1e-15):
        raise SolverError("the policy loops forever in a state it acts in")
    scale = 1.0 / (1.0 - loop)
    off = ~on_diag
    ptt = sp.csr_matrix((ptt.data[off] * scale[ptt.row[off]], (ptt.row[off], ptt.col[off])), shape=ptt.shape)
    pts = (sp.diags(scale) @ p_ts).tocsr()
    b = pts.copy()
    for _ in range(len(idx) + 1):
        nb = (pts + ptt @ b).tocsr()
        diff = abs(nb - b).max() if nb.nnz or b.nnz else 0.0
        b = nb
        if diff < tol:
            break
    else:
        try:
            x = spla.splu(system.a).solve(p_ts.toarray())
        except RuntimeError as exc:
            raise SolverError(f"the policy does not terminate from every state it acts in ({exc})") from exc
        x[np.abs(x) < 1e-15] = 0.0
        b = sp.csr_matrix(x)
    b = b.tocoo()
    b.data[b.data < 1e-15] = 0.0
    out = sp.csr_matrix((b.data, (idx[b.row], stop[b.col])), shape=(n, n))
    out.eliminate_zeros()
    return (out + ident).tocsr()
