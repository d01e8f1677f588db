"""Macro actions: outcome distribution and cost from the sub-model (thesis 9.3.2, A.2).

The method is the *macro-action model* of Hauskrecht et al. (1998), cited by 9.3.2 and A.2: with
the sub-model solved, its policy makes an absorbing Markov chain; a macro started in entry state
``e`` ends in goal state ``g`` with the absorption probability ``B[e, g]`` and costs the expected
cost accumulated until then, both found by solving the chain's linear systems
(:func:`reasoning.value_iteration.absorption`, :func:`~reasoning.value_iteration.evaluate_policy`).

What links the two models is the real space (9.3.1):

* **Entry.** The parent state stands for a set of real values of each real variable the sub-model
  reads (one value for an exact variable, several for an abstract one such as
  ``surface1.status = other_status``, all of the sub-model's values for a variable the parent does
  not have, such as ``glue.isAt`` in AssembleAllBrackets). The entry distribution is uniform over
  those real values (each real variable independently) mapped with ``convertPar`` into the
  sub-model. Entry states where the sub-model cannot run (outside its states, already a goal, or
  a dead end) are left out and the rest renormalised; with none left the macro is not applicable.
* **Exit.** Each sub-model goal state is mapped back with ``convertReal``: a parent variable takes
  the value compatible with the sub-model's; where several are (the sub-model is more abstract), it
  keeps its entry value if compatible, else the compatible values share the probability in
  proportion to the real values they stand for. Variables the sub-model does not have keep their
  value.
* **Cost.** The sub-model's expected cost from the entry, averaged over the entry distribution. For
  a sub-MAMDP it is the cost its agents' actions accumulate until its goal, without the goal
  estimate of 9.4.6 (the parent plans what is left), see ``docs/mamdp.md``.
"""

from __future__ import annotations

import itertools
from functools import lru_cache

import numpy as np

from .compiled import CompiledModel
from .errors import ModelError
from .space import Space


class OptionSets:
    """Lists of weighted options, flattened so that rows can be expanded without a Python loop."""

    def __init__(self, count: list[int], vals: list[tuple[int, ...]], w: list[float], width: int):
        """Set ``k`` holds ``count[k]`` options; ``vals`` and ``w`` are every set's options in turn."""
        self.count = np.array(count, dtype=np.int64)
        self.start = np.concatenate(([0], np.cumsum(self.count)[:-1])).astype(np.int64)
        self.vals = np.array(vals, dtype=np.int64).reshape(-1, width)
        self.w = np.array(w, dtype=float)
        self._digest: bytes | None = None

    @property
    def digest(self) -> bytes:
        """The content (counts, values, weights): equal digests expand every set alike."""
        if self._digest is None:
            self._digest = b"|".join((self.count.tobytes(), self.vals.tobytes(), np.asarray(self.vals.shape).tobytes(),
                                      self.w.tobytes()))
        return self._digest

    def expand(self, which: np.ndarray):
        """``(rep, vals, w)``: each row ``i`` repeated once per option of set ``which[i]``."""
        counts = self.count[which]
        rep = np.repeat(np.arange(len(which)), counts)
        first = np.repeat(self.start[which], counts)
        within = np.arange(len(rep)) - np.repeat(np.cumsum(counts) - counts, counts)
        k = first + within
        return rep, self.vals[k], self.w[k]


@lru_cache(maxsize=4096)
def _entry_table(parent_images: tuple, child_images: tuple) -> OptionSets:
    """Entry options of one real variable, for every combination of the parent's values on it.

    ``parent_images``: per parent variable on the real variable, its values' images;
    ``child_images``: the same for the child's variables. Set ``k`` of the result is the combination
    with mixed-radix code ``k``: the child value tuples and their probabilities (uniform over the
    real values the parent's values stand for).
    """
    dom = frozenset.intersection(*(frozenset().union(*imgs) for imgs in child_images))
    by_real = [{r: j for j, img in enumerate(imgs) for r in img} for imgs in child_images]
    count, vals, w = [], [], []
    for combo in itertools.product(*[range(len(imgs)) for imgs in parent_images]):
        real = set(dom)
        for imgs, v in zip(parent_images, combo):
            real &= imgs[v]
        tuples: dict[tuple, int] = {}
        for x in sorted(real):
            t = tuple(br[x] for br in by_real)
            tuples[t] = tuples.get(t, 0) + 1
        total = max(sum(tuples.values()), 1)
        count.append(len(tuples))
        vals.extend(tuples)
        w.extend(n / total for n in tuples.values())
    return OptionSets(count, vals, w, len(child_images))


def entry_plan(parent: Space, key_cols: list[int], child: Space) -> list[tuple]:
    """Per real variable of ``child``: (key positions of the parent's columns on it, their radix,
    the entry table, the child's columns). What :func:`entry_distribution` reads, resolved once."""
    key_pos = {c: k for k, c in enumerate(key_cols)}
    plan = []
    for r, ccols in child.by_real.items():
        pcols = parent.by_real.get(r, [])
        table = _entry_table(tuple(tuple(parent.variables[c].images) for c in pcols),
                             tuple(tuple(child.variables[c].images) for c in ccols))
        plan.append((tuple(key_pos[c] for c in pcols), tuple(len(parent.variables[c].values) for c in pcols),
                     table, tuple(ccols)))
    return plan


def entry_distribution(parent: Space, keys: np.ndarray, key_cols: list[int], child: Space, plan=None):
    """``(key index, child state rows, probability)`` of entering ``child`` from each parent key."""
    plan = entry_plan(parent, key_cols, child) if plan is None else plan
    k_idx = np.arange(len(keys))
    crows = np.full((len(keys), len(child.variables)), -1, dtype=np.int64)
    w = np.ones(len(keys))
    for kpos, radix, table, ccols in plan:
        combo = np.zeros(len(k_idx), dtype=np.int64)
        for kp, n in zip(kpos, radix):
            combo = combo * n + keys[k_idx, kp]
        rep, vals, ws = table.expand(combo)
        k_idx, crows, w = k_idx[rep], crows[rep], w[rep] * ws
        crows[:, list(ccols)] = vals
    return k_idx, crows, w


def exit_options(parent: Space, col: int, child: Space, ccols: list[int]) -> tuple[OptionSets, np.ndarray]:
    """Options of parent column ``col`` by (old value, child values on its real variable).

    Returns the option sets and the strides of the flat index ``old * s0 + c1 * s1 + ...``.
    """
    return _exit_table(tuple(parent.variables[col].images), tuple(tuple(child.variables[c].images) for c in ccols))


@lru_cache(maxsize=4096)
def _exit_table(p_images: tuple, c_images: tuple) -> tuple[OptionSets, np.ndarray]:
    shape = [len(p_images)] + [len(imgs) for imgs in c_images]
    count, vals, w = [], [], []
    for flat in itertools.product(*[range(n) for n in shape]):
        old, cvals = flat[0], flat[1:]
        real = frozenset.intersection(*(imgs[v] for imgs, v in zip(c_images, cvals)))
        comp = [(j, len(img & real)) for j, img in enumerate(p_images) if img & real]
        if not comp:
            opts = []
        elif any(j == old for j, _ in comp):
            opts = [(old, 1.0)]
        elif len(comp) == 1:
            opts = [(comp[0][0], 1.0)]
        else:
            tot = sum(n for _, n in comp)
            opts = [(j, n / tot) for j, n in comp]
        count.append(len(opts))
        vals.extend((j,) for j, _ in opts)
        w.extend(x for _, x in opts)
    strides = np.concatenate((np.cumprod(shape[::-1])[::-1][1:], [1])).astype(np.int64)
    return OptionSets(count, vals, w, 1), strides


FULL_SPAN = 4096
"""A macro whose parent keys number at most this many computes them all at its first use: one
numpy pass instead of one per layer of the parent's exploration (most keys are met anyway)."""


class KeyTable:
    """What a macro learnt, per key code: whether it can run, its cost, its outcome rows.

    Shared by every :class:`MacroModel` of one *structure* (:attr:`MacroModel.signature`): the
    same sub-model entered and left through the same tables at the same key positions gives the
    same outcomes for the same key values, whichever parameter instance the names carry.
    """

    def __init__(self, width: int):
        self.codes = np.zeros(0, dtype=np.int64)
        self.live = np.zeros(0, dtype=bool)
        self.cost = np.zeros(0)
        self.start = np.zeros(0, dtype=np.int64)
        self.count = np.zeros(0, dtype=np.int64)
        self.new = np.zeros((0, width), dtype=np.int64)
        self.p = np.zeros(0)
        self.full = False
        """Every key computed (codes are then positions)."""
        self.bad = None
        self.computed = 0
        """Calls of :meth:`MacroModel.key_outcomes` that filled this table."""


class MacroModel:
    """The transition and cost model of one macro action in one parent model.

    Outcomes depend only on the parent's *key*: its values on the real variables the sub-model has.
    They are computed once per key (:meth:`key_outcomes`) and kept in a :class:`KeyTable`, so that
    the breadth-first exploration of the parent asks only about keys it has not seen. With
    ``tables`` (a dict kept by the hierarchy), macro models of the same structure share one table;
    ``full_span`` is :data:`FULL_SPAN` (0: only the keys met, as they are met).
    """

    def __init__(self, parent: Space, child: Space, model: CompiledModel, *, incurred: bool = True,
                 tables: dict | None = None, full_span: int = FULL_SPAN):
        self.parent, self.child, self.model, self.incurred = parent, child, model, incurred
        self.full_span = full_span
        self.key_cols = list(dict.fromkeys(c for r in child.by_real for c in parent.by_real.get(r, [])))
        self.radix = np.array([len(parent.variables[c].values) for c in self.key_cols], dtype=np.int64)
        self._weights = np.concatenate((np.cumprod(self.radix[::-1])[::-1][1:], [1])).astype(np.int64) \
            if len(self.radix) else np.zeros(0, dtype=np.int64)
        """Mixed-radix weights of the key columns (the first the most significant)."""
        native = sorted(range(len(self.key_cols)), key=lambda k: self.key_cols[k])
        self._native = native if native != list(range(len(self.key_cols))) else None
        self.ecols = tuple(sorted(c for r, cs in child.by_real.items() if r in parent.by_real for c in cs))
        self._entry = entry_plan(parent, self.key_cols, child)
        epos = {c: k for k, c in enumerate(self.ecols)}
        self._exit = []
        for col in self.key_cols:
            ccols = child.by_real.get(parent.variables[col].real)
            if not ccols:
                self._exit.append(None)
                continue
            options, strides = exit_options(parent, col, child, ccols)
            self._exit.append((options, strides, tuple(epos[c] for c in ccols), parent.variables[col].name))
        self.signature = (
            id(model), incurred, self.ecols, tuple(self.radix.tolist()), len(child.variables),
            tuple((kpos, radix, table.digest, ccols) for kpos, radix, table, ccols in self._entry),
            tuple(None if e is None else (e[0].digest, e[1].tobytes(), e[2]) for e in self._exit))
        """Everything :meth:`key_outcomes` reads, as functions of the key values."""
        if tables is None:
            self.table = KeyTable(len(self.key_cols))
        else:
            self.table = tables.setdefault(self.signature, KeyTable(len(self.key_cols)))

    def codes(self, states: np.ndarray, rows: np.ndarray | None = None) -> np.ndarray:
        """The key code of each state (of ``states[rows]`` with ``rows``)."""
        keys = states[:, self.key_cols] if rows is None else states[np.ix_(rows, self.key_cols)]
        return keys @ self._weights

    def decode(self, codes: np.ndarray) -> np.ndarray:
        out = np.empty((len(codes), len(self.key_cols)), dtype=np.int64)
        rem = codes.copy()
        for k in range(len(self.key_cols) - 1, -1, -1):
            out[:, k] = rem % self.radix[k]
            rem //= self.radix[k]
        return out

    def key_outcomes(self, keys: np.ndarray, bad: np.ndarray | None = None):
        """``(live, cost, k, new, p)``: per key whether the macro can run and its expected cost;
        per outcome row its key, the key columns' new values and the probability.

        A goal state of the sub-model that the parent cannot represent is an error; with ``bad``
        (an int array per key) it is recorded there instead (``1 + `` the key column) and the
        key's rows through it are dropped, for keys the parent may never meet."""
        child, model = self.child, self.model
        empty = np.zeros(0, dtype=np.int64)
        k_idx, crows, w = entry_distribution(self.parent, keys, self.key_cols, child, self._entry)
        cidx = model.index(crows) if len(crows) else empty
        ok = (cidx >= 0) & (w > 0)
        ok[ok] &= ~model.goal[cidx[ok]] & np.isfinite(model.solution.value[cidx[ok]])
        k_idx, cidx, w = k_idx[ok], cidx[ok], w[ok]
        tot = np.bincount(k_idx, weights=w, minlength=len(keys))
        live = tot > 0
        if not live.any():
            return live, np.zeros(len(keys)), empty, np.zeros((0, len(self.key_cols)), dtype=np.int64), np.zeros(0)
        w = w / tot[k_idx]
        cost = np.bincount(k_idx, weights=w * model.macro_cost(self.incurred)[cidx], minlength=len(keys))
        class_rows, bx = model.exit_classes(self.ecols)
        # the rows cidx of B_X (as bx[cidx], without scipy's fancy-indexing overhead)
        lo = bx.indptr[cidx].astype(np.int64)
        cnt = bx.indptr[cidx + 1].astype(np.int64) - lo
        rep = np.repeat(np.arange(len(cidx)), cnt)
        at = np.repeat(lo - (np.cumsum(cnt) - cnt), cnt) + np.arange(len(rep))
        n_cls = max(len(class_rows), 1)
        upair, inv_p = np.unique(k_idx[rep] * n_cls + bx.indices[at].astype(np.int64), return_inverse=True)
        dp = np.bincount(inv_p.reshape(-1), weights=bx.data[at] * w[rep])
        dk, dcls = upair // n_cls, upair % n_cls
        keep = dp > 1e-12
        dk, dcls, dp = dk[keep], dcls[keep], dp[keep]
        dp = dp / np.bincount(dk, weights=dp, minlength=len(keys))[dk]   # noise of the linear solves
        newk = keys[dk].copy()
        gvals = class_rows[dcls]
        for kp, ex in enumerate(self._exit):
            if ex is None:
                continue
            options, strides, gpos, vname = ex
            flat = keys[dk, kp] * strides[0]
            for k, g in enumerate(gpos):
                flat = flat + gvals[:, g] * strides[k + 1]
            none = options.count[flat] == 0
            if none.any():
                if bad is None:
                    raise ModelError(f"{model.name}: a goal state of the sub-model has no value of {vname}")
                hit = dk[none]
                bad[hit[bad[hit] == 0]] = kp + 1
            rep, vals, ws = options.expand(flat)
            dk, dp, newk, gvals = dk[rep], dp[rep] * ws, newk[rep], gvals[rep]
            newk[:, kp] = vals[:, 0]
        code = np.zeros(len(dk), dtype=np.int64)
        for k in range(len(self.key_cols)):
            code = code * self.radix[k] + newk[:, k]
        span = int(np.prod(self.radix)) if len(self.radix) else 1
        _, first, inv_rows = np.unique(dk * span + code, return_index=True, return_inverse=True)
        return live, cost, dk[first], newk[first], np.bincount(inv_rows.reshape(-1), weights=dp)

    def _learn_all(self) -> None:
        """Every key at once (:data:`FULL_SPAN`): one computation for the whole exploration."""
        t = self.table
        span = int(np.prod(self.radix)) if len(self.radix) else 1
        bad = np.zeros(span, dtype=np.int64)
        live, cost, k, newvals, p = self.key_outcomes(self.decode(np.arange(span, dtype=np.int64)), bad)
        t.computed += 1
        order = np.argsort(k, kind="stable")
        t.new, t.p = newvals[order], p[order]
        k = k[order]
        t.start = np.searchsorted(k, np.arange(span), side="left")
        t.count = np.searchsorted(k, np.arange(span), side="right") - t.start
        t.codes, t.live, t.cost, t.bad, t.full = np.arange(span, dtype=np.int64), live, cost, bad, True

    def learn(self, codes) -> None:
        """Compute the outcomes of the key ``codes`` not known yet (every key at the first call when
        there are at most :attr:`full_span` of them)."""
        t = self.table
        if t.full:
            return
        if not len(t.codes) and (int(np.prod(self.radix)) if len(self.radix) else 1) <= self.full_span:
            self._learn_all()
            return
        new = np.setdiff1d(np.unique(np.asarray(codes, dtype=np.int64)), t.codes, assume_unique=True)
        if not len(new):
            return
        live, cost, k, newvals, p = self.key_outcomes(self.decode(new))
        t.computed += 1
        order = np.argsort(k, kind="stable")
        k, newvals, p = k[order], newvals[order], p[order]
        base = len(t.p)
        start = base + np.searchsorted(k, np.arange(len(new)), side="left")
        count = np.searchsorted(k, np.arange(len(new)), side="right") - (start - base)
        t.new = np.concatenate([t.new, newvals])
        t.p = np.concatenate([t.p, p])
        codes_all = np.concatenate([t.codes, new])
        order = np.argsort(codes_all, kind="stable")
        t.codes = codes_all[order]
        t.live = np.concatenate([t.live, live])[order]
        t.cost = np.concatenate([t.cost, cost])[order]
        t.start = np.concatenate([t.start, start])[order]
        t.count = np.concatenate([t.count, count])[order]


def batch_outcomes(states: np.ndarray, jobs: list[tuple["MacroModel", np.ndarray]]):
    """Outcomes of several macro actions of one parent, whose models share one :class:`KeyTable`.

    ``jobs``: ``(macro model, rows of states where the action may start)``. Returns
    ``(src, job, dst, prob, cost)``, one entry per outcome row: the row of ``states`` it starts
    from, the job it belongs to, the parent state it leads to, its probability and the macro's
    expected cost from ``src``. One pass of numpy calls for all the jobs (the parent's breadth-first
    exploration asks about every macro action of a layer); per job, rows are ordered by ``src``,
    then by the new state's values in the parent's column order, whichever jobs share the call.
    """
    mm0 = jobs[0][0]
    t = mm0.table
    rows = np.concatenate([idx for _, idx in jobs])
    lens = np.array([len(idx) for _, idx in jobs], dtype=np.int64)
    codes = np.concatenate([mm.codes(states, idx) for mm, idx in jobs])
    empty = np.zeros(0, dtype=np.int64)
    if not len(codes):
        return empty, empty, np.zeros((0, states.shape[1]), dtype=np.int64), np.zeros(0), np.zeros(0)
    mm0.learn(codes)
    kpos = codes if t.full else np.searchsorted(t.codes, codes)
    app = np.flatnonzero(t.live[kpos])
    kp = kpos[app]
    if t.bad is not None and len(kp):
        err = t.bad[kp]
        if err.any():
            j = int(np.searchsorted(np.cumsum(lens), app[np.flatnonzero(err)[0]], side="right"))
            mm = jobs[j][0]
            vname = mm._exit[int(err[err > 0][0]) - 1][3]
            raise ModelError(f"{mm.model.name}: a goal state of the sub-model has no value of {vname}")
    c_app = t.count[kp]
    src = np.repeat(app, c_app)
    offs = np.repeat(t.start[kp], c_app) + (np.arange(len(src)) - np.repeat(np.cumsum(c_app) - c_app, c_app))
    bounds = np.searchsorted(src, np.concatenate(([0], np.cumsum(lens))))
    if any(mm._native is not None for mm, _ in jobs) and len(offs):
        # the outcomes of a state in the order of the parent's columns (rows of one pair are then
        # summed in the same order whichever instance first filled the table)
        new = t.new[offs]
        native = np.zeros(len(offs), dtype=np.int64)
        for j, (mm, _) in enumerate(jobs):
            lo, hi = bounds[j], bounds[j + 1]
            for k in (mm._native or range(len(mm.key_cols))):
                native[lo:hi] = native[lo:hi] * mm.radix[k] + new[lo:hi, k]
        order = np.lexsort((native, src))
        src, offs = src[order], offs[order]
    dst = states[rows[src]]
    new = t.new[offs]
    for j, (mm, _) in enumerate(jobs):
        if mm.key_cols:
            lo, hi = bounds[j], bounds[j + 1]
            dst[lo:hi, mm.key_cols] = new[lo:hi]
    bad = ~mm0.parent.congruent(dst)
    job = np.repeat(np.arange(len(jobs)), np.diff(bounds))
    if bad.any():
        first = np.flatnonzero(bad)[0]
        raise ModelError(f"{jobs[job[first]][0].model.name}: leaving the macro gives an incongruent state "
                         f"{mm0.parent.describe(dst[first])}")
    return rows[src], job, dst, t.p[offs], t.cost[kpos[src]]
