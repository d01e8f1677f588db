"""The state space of a model for a parameter instance: parameters, variables, values (9.3.1, 9.4.2).

A :class:`Space` is built from ``n`` *slots* (one single-agent model each, with its parameter
instance). With ``n == 1`` it is the model's own space, names as declared. With ``n >= 2`` it is
the MAMDP space of 9.4.2:

* parameters are renamed ``p + 'p' + i`` (``object`` of agent 2 -> ``objectp2``), and so are the
  parameter variables (``objectp2.isAt``) and the parameter *values* (``agent`` -> ``agentp1``);
* variables are the union of the agents' variables: the non-parameter ones with the same name are
  one variable (``glue.isAt``), the renamed parameter variables are distinct;
* a variable's values are the union of the agents' values, renamed.

Every value has a *real-space image*: the set of real values it stands for under the instance. A
parameter value stands for its instance; an abstract value (9.3.4) for the real values its
``abstract_values`` map sends to it, minus those another value of the variable claims (the
parameter has priority: with ``agent = greg``, ``greg`` is ``agent``, not ``other_agent``,
9.6.1.1); any other value for itself. A value whose image is empty is dropped: in
AssembleAllBrackets-AssembleAllBrackets ``other_agent`` disappears from ``bracketi_isAt`` because
both agents are parameters (the values 9.6.2.1 lists).

Conversions go through the real space: :meth:`Space.convert_par` (real state -> model state: the
value whose image holds the real value), :meth:`Space.convert_real` (model value -> image), and
:meth:`Space.single` (``single_i(s)``: a MAMDP state -> agent ``i``'s model state, the agent
value whose image contains the MAMDP value's image).

A state is *incongruent* (9.4.4) when two variables that stand for the same real variable have
values whose images do not meet (for non-abstract values: different values). :attr:`Space.compat`
holds, for every such pair, the table of compatible values.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from . import names as N
from .errors import ModelError
from .spec import ModelDecl, VariableDecl

RealVar = tuple[str, str]


@dataclass
class Slot:
    """One agent's model inside a (multi-agent) model, with its parameter instance."""

    model: ModelDecl
    instance: dict[str, str]
    index: int = 0
    """1-based agent index in a MAMDP; 0 in a single-agent model (no renaming)."""

    def param(self, p: str) -> str:
        return N.renamed(p, self.index) if self.index else p

    def var(self, v: str) -> str:
        s, a = N.split_variable(v)
        return f"{self.param(s)}.{a}" if s in self.model.parameters else v

    def value(self, x: str) -> str:
        return self.param(x) if x in self.model.parameters else x

    def action(self, name: str) -> str:
        """An action or name of this model in the MAMDP's parameter space (parameters renamed)."""
        return N.convert(name, {p: self.param(p) for p in self.model.parameters})

    def real(self, name: str) -> str:
        """``convertReal`` of a name of this model."""
        return N.convert_real(name, self.instance)

    @property
    def parametrized_name(self) -> str:
        return self.real(self.model.name)


@dataclass
class Variable:
    """A variable of a :class:`Space`: its name, the real variable it stands for, its values."""

    name: str
    real: RealVar
    values: list[str]
    images: list[frozenset[str]]
    abstract: bool
    index: dict[str, int] = field(default_factory=dict)

    def __post_init__(self) -> None:
        self.index = {v: i for i, v in enumerate(self.values)}
        self.by_real = {r: i for i, img in enumerate(self.images) for r in img}

    @property
    def domain(self) -> frozenset[str]:
        """Every real value this variable can represent."""
        return frozenset().union(*self.images)


def _images(decls: Sequence[tuple[Slot, VariableDecl]], param_values: Mapping[str, str],
            where: str) -> tuple[list[str], list[frozenset[str]], bool]:
    """Values (renamed, in order) and their real-space images for one (merged) variable."""
    values: list[str] = []
    raw: dict[str, set[str]] = {}
    abstract_vals: set[str] = set()
    for slot, decl in decls:
        targets = set(decl.abstract.values())
        for x in decl.values:
            v = slot.value(x)
            if v not in raw:
                values.append(v)
                raw[v] = set()
            if v in param_values:
                raw[v].add(param_values[v])
            elif x in targets:
                raw[v] |= {r for r, t in decl.abstract.items() if t == x}
                abstract_vals.add(v)
            else:
                raw[v].add(x)
    by_params = set().union(*(raw[v] for v in values if v in param_values)) if values else set()
    claimed = set(by_params)
    for v in values:
        if v not in abstract_vals and v not in param_values:
            claimed |= raw[v]
    images = []
    for v in values:
        if v in param_values:
            img = raw[v]
        elif v in abstract_vals:
            img = raw[v] - claimed
        else:
            img = raw[v] - by_params
        images.append(frozenset(img))
    seen: dict[str, str] = {}
    for v, img in zip(values, images):
        for r in img:
            if r in seen:
                raise ModelError(f"{where}: values '{seen[r]}' and '{v}' both stand for '{r}' "
                                 "(incompatible abstractions or two parameters with one value)")
            seen[r] = v
    keep = [i for i, img in enumerate(images) if img]
    return [values[i] for i in keep], [images[i] for i in keep], bool(abstract_vals)


def space_key(slots: Sequence[Slot]) -> tuple:
    """What a :class:`Space` is a function of: the models, their instances and indices."""
    return tuple((s.model.key, tuple(sorted(s.instance.items())), s.index) for s in slots)


class Space:
    """Variables, parameters and conversions of one model (``n = 1``) or MAMDP (``n >= 2``)."""

    def __init__(self, slots: Sequence[Slot], cache: dict | None = None):
        """``cache``: spaces by :func:`space_key`, shared with the hierarchy (for the agents' own spaces)."""
        self._cache = cache
        if not slots:
            raise ModelError("a model needs at least one agent model")
        if len(slots) > 1 and any(s.index != i + 1 for i, s in enumerate(slots)):
            raise ModelError("the agents of a MAMDP are indexed 1..n in order")
        self.slots = list(slots)
        self.n = len(slots)
        self._pname: str | None = None
        self._signature: tuple | None = None
        where = self.name
        self.parameters: dict[str, str] = {}
        for s in self.slots:
            missing = set(s.model.parameters) - set(s.instance)
            if missing:
                raise ModelError(f"{where}: parameter(s) {sorted(missing)} of {s.model.key} have no value")
            extra = set(s.instance) - set(s.model.parameters)
            if extra:
                raise ModelError(f"{where}: {sorted(extra)} are not parameters of {s.model.key}")
            seen: dict[str, str] = {}
            for p, v in s.instance.items():
                if v in seen:
                    raise ModelError(f"{where}: parameters '{seen[v]}' and '{p}' of {s.model.key} are both '{v}'")
                seen[v] = p
                self.parameters[s.param(p)] = v
        merged: dict[str, list[tuple[Slot, VariableDecl]]] = {}
        for s in self.slots:
            for vname, decl in s.model.variables.items():
                merged.setdefault(s.var(vname), []).append((s, decl))
        self.variables: list[Variable] = []
        for name, decls in merged.items():
            slot0, decl0 = decls[0]
            subj = decl0.subject
            real_subject = slot0.instance[subj] if subj in slot0.model.parameters else subj
            values, images, abstract = _images(decls, self.parameters, f"{where}: {name}")
            if not values:
                raise ModelError(f"{where}: variable {name} has no value left in the real space")
            self.variables.append(Variable(name, (real_subject, decl0.attribute), values, images, abstract))
        self.var_index = {v.name: i for i, v in enumerate(self.variables)}
        self.radix = np.array([len(v.values) for v in self.variables], dtype=np.int64)
        self.weights = np.concatenate(([1], np.cumprod(self.radix[::-1])[:-1]))[::-1].astype(np.int64) \
            if len(self.radix) else np.zeros(0, dtype=np.int64)
        self.size = int(np.prod(self.radix)) if len(self.radix) else 1
        self.by_real: dict[RealVar, list[int]] = {}
        for i, v in enumerate(self.variables):
            self.by_real.setdefault(v.real, []).append(i)
        self.compat: dict[tuple[int, int], np.ndarray] = {}
        for cols in self.by_real.values():
            for a in cols:
                for b in cols:
                    if a < b:
                        va, vb = self.variables[a], self.variables[b]
                        self.compat[(a, b)] = np.array([[bool(x & y) for y in vb.images] for x in va.images], dtype=bool)
        self._slot_spaces: list[Space | None] = [None] * self.n
        self._singles = [self._single_maps(i) for i in range(self.n)]
        self._compat_checks = [(k, m) for k, m in self.compat.items() if not m.all()]
        """What :meth:`congruent` checks: the pairs with incompatible values, the MAMDP columns
        with a value some agent's model cannot represent (the others always pass)."""
        self._single_checks = [(col, table >= 0) for i in range(self.n) if self.n > 1
                               for col, table in self._singles[i] if (table < 0).any()]
        self.table = {v.name: (i, v.values) for i, v in enumerate(self.variables)}

    # -- names ------------------------------------------------------------------------------------
    @property
    def name(self) -> str:
        """``name``: the agents' model names joined by ``-`` (9.4.1)."""
        return N.AGENT.join(s.model.name for s in self.slots)

    @property
    def parametrized_name(self) -> str:
        if self._pname is None:
            self._pname = N.AGENT.join(s.parametrized_name for s in self.slots)
        return self._pname

    def signature(self) -> tuple:
        """What the structure of the compiled model depends on in the instance (see hierarchy)."""
        if self._signature is None:
            self._signature = (
                tuple((v.name, tuple(v.values), tuple(len(i) for i in v.images)) for v in self.variables),
                tuple(sorted((k, m.tobytes()) for k, m in self.compat.items())))
        return self._signature

    # -- single_i ---------------------------------------------------------------------------------
    def _single_maps(self, i: int) -> list[tuple[int, np.ndarray]]:
        """For each variable of the agent's model: (MAMDP column, MAMDP value -> agent value or -1)."""
        if self.n == 1:
            return [(k, np.arange(len(v.values))) for k, v in enumerate(self.variables)]
        slot = self.slots[i]
        own = self.slot_space(i)
        maps = []
        for ov in own.variables:
            col = self.var_index[slot.var(ov.name)]
            mv = self.variables[col]
            table = np.full(len(mv.values), -1, dtype=np.int64)
            for j, img in enumerate(mv.images):
                hits = {ov.by_real[r] for r in img if r in ov.by_real}
                if len(hits) > 1:
                    raise ModelError(f"{self.name}: value '{mv.values[j]}' of {mv.name} is several values of "
                                     f"{slot.model.key}'s {ov.name}: {sorted(ov.values[h] for h in hits)}")
                if hits and all(r in ov.by_real for r in img):
                    table[j] = hits.pop()
            maps.append((col, table))
        return maps

    def single(self, i: int, states: np.ndarray) -> np.ndarray:
        """``single_i``: agent ``i``'s (0-based slot) model states, -1 where not representable."""
        maps = self._singles[i]
        out = np.empty((len(states), len(maps)), dtype=np.int64)
        for k, (col, table) in enumerate(maps):
            out[:, k] = table[states[:, col]]
        return out

    def slot_space(self, i: int) -> "Space":
        """Agent ``i``'s own model space (names as declared), for its conditions and ``single_i``."""
        if self.n == 1:
            return self
        if self._slot_spaces[i] is None:
            s = self.slots[i]
            own = [Slot(s.model, s.instance, 0)]
            if self._cache is None:
                self._slot_spaces[i] = Space(own)
            else:
                key = space_key(own)
                if key not in self._cache:
                    self._cache[key] = Space(own, self._cache)
                self._slot_spaces[i] = self._cache[key]
        return self._slot_spaces[i]

    # -- congruence --------------------------------------------------------------------------------
    def congruent(self, states: np.ndarray) -> np.ndarray:
        """Not incongruent (9.4.4) and representable in every agent's model."""
        ok = np.ones(len(states), dtype=bool)
        for (a, b), m in self._compat_checks:
            ok &= m[states[:, a], states[:, b]]
        for col, mask in self._single_checks:
            ok &= mask[states[:, col]]
        return ok

    # -- codes ---------------------------------------------------------------------------------------
    def encode(self, states: np.ndarray) -> np.ndarray:
        return states @ self.weights if len(self.weights) else np.zeros(len(states), dtype=np.int64)

    def decode(self, codes: np.ndarray) -> np.ndarray:
        codes = np.asarray(codes, dtype=np.int64)
        out = np.empty((len(codes), len(self.radix)), dtype=np.int64)
        for k in range(len(self.radix)):
            out[:, k] = (codes // self.weights[k]) % self.radix[k]
        return out

    def product(self) -> np.ndarray:
        """Every combination of values (the Cartesian product of the variables)."""
        return self.decode(np.arange(self.size, dtype=np.int64))

    # -- conversions with the real space -----------------------------------------------------------
    def convert_par(self, real_state: Mapping[RealVar, str]) -> np.ndarray:
        """A real state (``(subject, attribute) -> value``) in this model's parameter space."""
        row = np.empty(len(self.variables), dtype=np.int64)
        for k, v in enumerate(self.variables):
            if v.real not in real_state:
                raise ModelError(f"{self.parametrized_name}: the state has no value for {v.real[0]}.{v.real[1]} "
                                 f"(variable {v.name})")
            x = str(real_state[v.real])
            if x not in v.by_real:
                raise ModelError(f"{self.parametrized_name}: {v.real[0]}.{v.real[1]} = '{x}' is not a value of "
                                 f"{v.name} (values {v.values}, standing for {sorted(v.domain)})")
            row[k] = v.by_real[x]
        return row

    def convert_real(self, state: Sequence[int]) -> dict[RealVar, frozenset[str]]:
        """A model state in the real space: each real variable's possible values (one if exact)."""
        out: dict[RealVar, frozenset[str]] = {}
        for v, x in zip(self.variables, state):
            img = v.images[int(x)]
            out[v.real] = out[v.real] & img if v.real in out else img
        return out

    def describe(self, state: Sequence[int]) -> dict[str, str]:
        return {v.name: v.values[int(x)] for v, x in zip(self.variables, state)}

    def row(self, assignment: Mapping[str, str]) -> np.ndarray:
        """A state from ``{variable: value}`` in parameter space (every variable given)."""
        missing = [v.name for v in self.variables if v.name not in assignment]
        if missing:
            raise ModelError(f"{self.name}: no value for {missing}")
        out = np.empty(len(self.variables), dtype=np.int64)
        for k, v in enumerate(self.variables):
            x = assignment[v.name]
            if x not in v.index:
                raise ModelError(f"{self.name}: {v.name} has no value '{x}' (values {v.values})")
            out[k] = v.index[x]
        return out
