"""The hierarchy of models and MAMDPs: sub-models of macros, reuse by name, conflicts (9.4.3, 9.5).

:class:`Hierarchy` compiles models on demand and keeps them by *name*:

* A single-agent model is generic: one compiled model per declared model serves every parameter
  instance (its parametrized name only changes the conversions).
* For a MAMDP action with a macro share, the sub-MAMDP is built from the agents' models where each
  agent ``i`` gets ``sub_i(a_i)`` if ``a_i`` is a macro and its own model ``m_i`` otherwise (9.4.3);
  an agent whose share is ``wait`` gets the idle model (it waits through the macro; see
  ``docs/mamdp.md``). A joint action's sub-model is its special model (the handover, 9.6.2.3).
* Its name (9.5) keeps each agent model's name part generic unless
  :meth:`Hierarchy.parameters_in_common`; a MAMDP already built with that name is reused. Generic
  sub-MAMDPs serve every instance whose agents share no parameter; specialised ones are built when
  they do (``agent.assemble.bracket.surface1-agent.assemble.bracket.surface1``).
* A MAMDP whose agents' goals conflict is rejected (9.4.5), operationally: **no congruent state
  satisfies every agent's goal together**, each agent's goal taken among the goal states its own
  model reaches from its start states. The action that would need it is left out of ``A``.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from . import names as N
from .actions import CAction, Kind, build_actions
from .compiled import CompiledModel
from .errors import ModelError
from .macros import FULL_SPAN, MacroModel, batch_outcomes
from .space import Slot, Space, space_key
from .spec import IDLE_KEY, Library, idle_model


class ConflictError(ModelError):
    """A MAMDP whose agents' goals cannot hold together (9.4.5)."""


@dataclass
class Bound:
    """A compiled model bound to one parameter instance (its own :class:`Space`)."""

    space: Space
    model: CompiledModel

    @property
    def parametrized_name(self) -> str:
        return self.space.parametrized_name

    def state_index(self, real_state) -> int:
        """Index of a real state in the model (-1 if the model does not have it)."""
        return int(self.model.index(self.space.convert_par(real_state))[0])


@dataclass
class HierarchyStats:
    built: list[str] = field(default_factory=list)
    reused: int = 0
    reused_structure: int = 0
    rejected: dict[str, str] = field(default_factory=dict)
    seconds: float = 0.0


class Hierarchy:
    """Compiles and solves models and MAMDPs on demand, reusing them by name (9.5).

    ``joint``: how joint actions are modelled (``"macro"``: the handover model; ``"primitive"``:
    one give-receive step, for a flat model). ``incurred_macro_cost``: a sub-MAMDP macro costs
    what its agents' actions accumulate (True, default) or its value with the goal estimate of 9.4.6.
    ``goal_costs``: the goal transitions of a MAMDP cost ``expectedCost`` (9.4.6; False: their step
    cost, as in one flat joint MDP). ``check_conflicts``: reject conflicting MAMDPs (9.4.5).
    ``batched`` (default): the macro actions of a layer are answered together, macro models of one
    structure share their key table and a small one is computed whole at its first use (see
    :mod:`.macros`); False is the unbatched path (one call per action, each macro model its own
    table, only the keys met), which gives the same models, values and policies.
    """

    def __init__(self, library: Library, *, joint: str = "macro", incurred_macro_cost: bool = True,
                 goal_costs: bool = True, check_conflicts: bool = True, tol: float = 1e-9,
                 deadline: float | None = None, reuse_structure: bool = True, batched: bool = True):
        self.library = library
        self.batched = batched
        self.reuse_structure = reuse_structure
        self._by_structure: dict[tuple, CompiledModel] = {}
        self.deadline = deadline
        self.goal_costs = goal_costs
        self.check_conflicts = check_conflicts
        self.joint = joint
        self.incurred = incurred_macro_cost
        self.tol = tol
        self.models: dict[tuple, CompiledModel] = {}
        self.signatures: dict[tuple, tuple] = {}
        self.stats = HierarchyStats()
        self._building: set[tuple] = set()
        self._subs: dict[tuple[str, int], Bound | None] = {}
        self._assist_costs: dict[str, float] | None = None
        self._spaces: dict[tuple, Space] = {}
        self._macro_models: dict[tuple, MacroModel] = {}
        self._key_tables: dict[tuple, object] = {}
        """Macro outcomes by structure (:attr:`MacroModel.signature`), shared across instances."""
        self._conflicts: dict[tuple, bool] = {}
        """Whether a MAMDP's goals conflict, by what the check reads (its structure and single_i)."""
        self._names: dict[tuple, str] = {}

    # -- naming (9.5) ---------------------------------------------------------------------------------
    @staticmethod
    def parameters_in_common(slots: list[Slot], i: int, part: str) -> bool:
        """``parametersInCommon(name_part)`` of 9.5, for agent model ``i``'s name part ``part``.

        True when ``part`` is a parameter of model ``i`` whose value another agent's model ``j``
        also has as a parameter value or as a variable's subject, or (our addition, see
        ``docs/mamdp.md``) as a value of a variable that stands for the same real variable as one
        of model ``i``'s variables taking the parameter as a value (then the parameter's priority
        changes what the shared real variable's values stand for).
        """
        si = slots[i]
        if part not in si.model.parameters:
            return False
        value = si.instance[part]
        mine = {}
        for v in si.model.variables.values():
            if part in v.values:
                subj = si.instance.get(v.subject, v.subject)
                mine.setdefault((subj, v.attribute), True)
        for j, sj in enumerate(slots):
            if j == i:
                continue
            if value in sj.instance.values():
                return True
            for v in sj.model.variables.values():
                if v.subject not in sj.model.parameters and v.subject == value:
                    return True
                real = (sj.instance.get(v.subject, v.subject), v.attribute)
                if real in mine and value in v.values:
                    return True
        return False

    def mamdp_name(self, slots: list[Slot]) -> str:
        """The *name* of a MAMDP built from ``slots`` (9.5)."""
        if len(slots) == 1:
            return slots[0].model.name
        key = space_key(slots)
        if key not in self._names:
            self._names[key] = self._mamdp_name(slots)
        return self._names[key]

    def _mamdp_name(self, slots: list[Slot]) -> str:
        segs = []
        for i, s in enumerate(slots):
            ps = [s.instance[p] if self.parameters_in_common(slots, i, p) else p for p in N.parts(s.model.name)]
            segs.append(N.PART.join(ps))
        return N.AGENT.join(segs)

    def space(self, slots: list[Slot]) -> Space:
        """The :class:`Space` of ``slots`` (cached: one per models and instance)."""
        key = space_key(slots)
        sp = self._spaces.get(key)
        if sp is None:
            sp = self._spaces[key] = Space(slots, self._spaces)
        return sp

    # -- building --------------------------------------------------------------------------------------
    def bind(self, slots: list[Slot], *, assisted: bool = False, start: np.ndarray | None = None) -> Bound:
        """The compiled model of ``slots`` (built and solved if new), bound to their instance.

        ``start``: start states (value rows) instead of ``S0``, for a top-level model solved from
        the current state only; such a model is not cached.
        """
        space = self.space(slots)
        name = self.mamdp_name(slots)
        keys = tuple(s.model.key for s in slots)
        key = (name, keys, assisted)
        if start is None and key in self.models:
            if self.signatures[key] != space.signature():
                raise ModelError(f"MAMDP name {name} reused for {space.parametrized_name}, whose structure differs "
                                 "from the model built under that name (9.5 naming)")
            self.stats.reused += 1
            return Bound(space, self.models[key])
        if start is None and self.reuse_structure and len(slots) > 1:
            skey = (keys, assisted, space.signature())
            if skey in self._by_structure:
                model = self._by_structure[skey]
                self.models[key] = model
                self.signatures[key] = space.signature()
                self.stats.reused_structure += 1
                return Bound(space, model)
        if key in self._building:
            raise ModelError(f"{space.parametrized_name}: the hierarchy has a cycle through {name}")
        if len(slots) > 1 and self.check_conflicts:
            self.check_conflict(space)
        t0 = time.perf_counter()
        self._building.add(key)
        try:
            model = self._compile(space, name, assisted, start)
        finally:
            self._building.discard(key)
        if start is None:
            self.models[key] = model
            self.signatures[key] = space.signature()
            if len(slots) > 1:
                self._by_structure.setdefault((keys, assisted, space.signature()), model)
        self.stats.built.append(space.parametrized_name if start is not None else name)
        self.stats.seconds += time.perf_counter() - t0
        return Bound(space, model)

    def _unexplored(self, space: Space, name: str, assisted: bool) -> CompiledModel:
        costs = self.assist_costs() if assisted else None
        actions = build_actions(space, self.library, joint=self.joint if space.n > 1 else "none",
                                assisted=assisted, assist_costs=costs)
        return CompiledModel(key=name, space=space, actions=actions, assisted=assisted)

    def prepare(self, slots: list[Slot]) -> None:
        """Build what exploring the model of ``slots`` from any state needs before it explores: the
        sub-models of its macros (9.4.3) and their macro tables small enough to be computed whole
        (:data:`~.macros.FULL_SPAN`), the single-agent models of its conflict check and
        ``expectedCost``. ``bind(slots, start=...)`` then only explores and solves the model itself.
        The same models are built, with the same values, as by that ``bind`` alone."""
        space = self.space(slots)
        if len(slots) > 1 and self.check_conflicts:
            self.check_conflict(space)
        model = self._unexplored(space, self.mamdp_name(slots), False)
        if len(slots) > 1 and self.goal_costs:
            self._expected_cost_fn(space)
        for a_idx, action in enumerate(model.actions):
            if action.is_macro:
                mm = self.macro_model(model, a_idx)
                if mm is not None:
                    mm.learn([])

    def _compile(self, space: Space, name: str, assisted: bool, start) -> CompiledModel:
        model = self._unexplored(space, name, assisted)
        model.compile_tests()
        rows = model.start_states() if start is None else start
        if not len(rows):
            raise ModelError(f"{space.parametrized_name}: no start state (S0 is empty)")
        model.explore(rows, self._expand_macros, deadline=self.deadline)
        expected = self._expected_cost_fn(space) if space.n > 1 and self.goal_costs else None
        model.build_mdp(expected)
        model.solve(self.tol, deadline=self.deadline)
        return model

    def single(self, model_key: str, instance: dict[str, str], *, assisted: bool = False) -> Bound:
        """A single-agent model for an instance."""
        model = idle_model() if model_key == IDLE_KEY else self.library.model(model_key)
        return self.bind([Slot(model, dict(instance), 0)], assisted=assisted)

    def assist_costs(self) -> dict[str, float]:
        """Expected cost of each joint action's model from a uniform start (for assisted models)."""
        if self._assist_costs is None:
            costs: dict[str, float] = {}
            agents = self.library.agents
            for jd in self.library.joint.values():
                m = self.library.model(jd.model)
                inst = {jd.giver: agents[0], jd.receiver: agents[1] if len(agents) > 1 else agents[0] + "_",
                        jd.object: "_object"}
                for p in m.parameters:
                    inst.setdefault(p, f"_{p}")
                b = self.bind([Slot(m, inst, 0)])
                start = b.model.index(b.model.start_states())
                v = b.model.value[start[start >= 0]]
                v = v[np.isfinite(v)]
                if len(v):
                    costs[jd.key] = float(v.mean())
            self._assist_costs = costs          # only once complete (a build may stop at its deadline)
        return self._assist_costs

    # -- conflicts (9.4.5) -----------------------------------------------------------------------------
    def check_conflict(self, space: Space) -> None:
        """Raise :class:`ConflictError` when no congruent state satisfies every agent's goal."""
        with_goal = [i for i, s in enumerate(space.slots) if s.model.key != IDLE_KEY]
        if len(with_goal) < 2:
            return
        # what the check reads: the agents' generic models, the space's structure, single_i
        key = (tuple(s.model.key for s in space.slots), space.signature(),
               tuple(tuple((col, t.tobytes()) for col, t in space._singles[i]) for i in range(space.n)))
        conflicting = self._conflicts.get(key)
        if conflicting is None:
            conflicting = self._conflicts[key] = self._no_joint_goal(space, with_goal)
        if conflicting:
            reason = (f"{space.parametrized_name}: no congruent state satisfies every agent's goal "
                      "(conflicting goals, 9.4.5)")
            self.stats.rejected[space.parametrized_name] = reason
            raise ConflictError(reason)

    def _no_joint_goal(self, space: Space, with_goal: list[int]) -> bool:
        if space.size > 20_000_000:
            raise ModelError(f"{space.parametrized_name}: too large to check for conflicting goals")
        rows = space.product()
        rows = rows[space.congruent(rows)]
        for i in with_goal:
            slot = space.slots[i]
            b = self.single(slot.model.key, slot.instance, assisted=True)
            reach = b.model.states[b.model.goal]
            si = space.single(i, rows)
            own_codes = b.model.space.encode(si)
            rows = rows[np.isin(own_codes, b.model.space.encode(reach))]
            if not len(rows):
                break
        return not len(rows)

    # -- expectedCost (9.4.6) ----------------------------------------------------------------------------
    def _expected_cost_fn(self, space: Space):
        bounds = []
        for s in space.slots:
            bounds.append(None if s.model.key == IDLE_KEY else self.single(s.model.key, s.instance, assisted=True))

        def expected(i: int, rows: np.ndarray) -> np.ndarray:
            b = bounds[i]
            if b is None:
                return np.zeros(len(rows))
            idx = b.model.index(rows)
            out = np.full(len(rows), np.inf)
            out[idx >= 0] = b.model.value[idx[idx >= 0]]
            return out

        return expected

    # -- macros ------------------------------------------------------------------------------------------
    def sub_slots(self, parent: Space, action: CAction) -> list[Slot]:
        """The agents' models of the sub-model of ``action`` (9.4.3; wait: the idle model)."""
        if action.kind is Kind.JOINT:
            jd, roles = action.joint, action.joint_roles
            m = self.library.model(jd.model)
            inst = {jd.giver: roles["giver_real"], jd.receiver: roles["receiver_real"], jd.object: roles["object_real"]}
            return [Slot(m, inst, 0)]
        if parent.n == 1:
            slot = parent.slots[0]
            comp = action.components[0]
            sub = self.library.model(comp.decl.macro)
            real = slot.real(comp.decl.name)
            return [Slot(sub, N.assign_parameters_from_action_name(sub.name, sub.parameters, real), 0)]
        out = []
        for j, (slot, comp) in enumerate(zip(parent.slots, action.components)):
            if comp.is_wait:
                agent = slot.instance[N.subject(slot.model.name)]
                out.append(Slot(idle_model(), {"agent": agent}, j + 1))
            elif comp.is_macro:
                sub = self.library.model(comp.decl.macro)
                real = slot.real(comp.decl.name)
                out.append(Slot(sub, N.assign_parameters_from_action_name(sub.name, sub.parameters, real), j + 1))
            else:
                out.append(Slot(slot.model, dict(slot.instance), j + 1))
        return out

    def sub_model(self, model: CompiledModel, a_idx: int, parent: Space | None = None) -> Bound | None:
        """The sub-model of macro action ``a_idx`` (None when it is rejected as conflicting)."""
        parent = parent or model.space
        key = (parent.parametrized_name, model.key, model.assisted, a_idx)
        if key in self._subs:
            return self._subs[key]
        action = model.actions[a_idx]
        try:
            bound = self.bind(self.sub_slots(parent, action), assisted=model.assisted and parent.n == 1)
        except ConflictError:
            bound = None
        self._subs[key] = bound
        return bound

    def macro_model(self, model: CompiledModel, a_idx: int) -> MacroModel | None:
        """The transition model of macro action ``a_idx`` of ``model`` (None: rejected)."""
        bound = self.sub_model(model, a_idx)
        if bound is None:
            return None
        # actions with the same sub-model (agentp1.get.glue-agentp2.clean... and -agentp2.move...)
        # share one transition model: they differ only in where they may start. It is kept by the
        # parent's name, so a top model explored again from a new state reuses what it learnt.
        key = (model.space.parametrized_name, model.key, model.assisted, bound.parametrized_name, id(bound.model))
        if key not in self._macro_models:
            self._macro_models[key] = MacroModel(
                model.space, bound.space, bound.model, incurred=self.incurred,
                tables=self._key_tables if self.reuse_structure and self.batched else None,
                full_span=FULL_SPAN if self.batched else 0)
        return self._macro_models[key]

    def _expand_macros(self, model: CompiledModel, a_idxs: list[int], states: np.ndarray,
                       singles: list[np.ndarray]):
        """The outcomes of macro actions ``a_idxs`` from a layer of ``model``'s exploration.

        Batched (default): the actions whose macro models share a :class:`~.macros.KeyTable` are
        answered in one :func:`~.macros.batch_outcomes` call; otherwise one call per action.
        """
        groups: dict = {}
        for a_idx in a_idxs:
            mm = self.macro_model(model, a_idx)
            if mm is None:
                continue
            ok = None
            for slot_i, test in model.actions[a_idx].pre_tests:
                hit = test(singles[slot_i])
                ok = hit if ok is None else ok & hit
            idx = np.arange(len(states)) if ok is None else np.flatnonzero(ok)
            if len(idx):
                groups.setdefault(id(mm.table) if self.batched else a_idx, []).append((a_idx, mm, idx))
        parts = []
        for jobs in groups.values():
            src, job, dst, prob, cost = batch_outcomes(states, [(mm, idx) for _, mm, idx in jobs])
            if len(src):
                parts.append((src, np.array([a for a, _, _ in jobs], dtype=np.int64)[job], dst, prob, cost))
        if not parts:
            empty = np.zeros(0, dtype=np.int64)
            return empty, empty, np.zeros((0, states.shape[1]), dtype=np.int64), np.zeros(0), np.zeros(0)
        return tuple(np.concatenate(xs) for xs in zip(*parts))
