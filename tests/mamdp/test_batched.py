"""The batched macro path (one call per key table and layer, shared key tables, small tables whole)
gives the same hierarchy, bit for bit, as the unbatched one (one call per macro action, a table per
macro model, only the keys met), which is how the hierarchy was built before (issue 15.7)."""

from __future__ import annotations

import numpy as np
import pytest

from reasoning.mamdp.hierarchy import Hierarchy
from reasoning.mamdp.policy import MamdpPlanner

from _brackets import start_state

AGENTS = ["robot", "greg"]


def solved(library, n: int, batched: bool) -> MamdpPlanner:
    planner = MamdpPlanner(library, "assemble_all_brackets", hierarchy=Hierarchy(library, batched=batched))
    planner.solve(start_state(n), AGENTS)
    return planner


def assert_identical(a: MamdpPlanner, b: MamdpPlanner) -> None:
    ha, hb = a.hierarchy, b.hierarchy
    assert set(ha.models) == set(hb.models)
    assert ha.stats.rejected == hb.stats.rejected
    pairs = [(ha.models[k], hb.models[k], k) for k in ha.models]
    pairs += [(a._tops[tuple(AGENTS)].model, b._tops[tuple(AGENTS)].model, "top")]
    for ma, mb, key in pairs:
        assert np.array_equal(ma.states, mb.states), key
        assert np.array_equal(ma.mdp.row_next, mb.mdp.row_next) and np.array_equal(ma.mdp.row_prob, mb.mdp.row_prob), key
        assert np.array_equal(ma.mdp.row_cost, mb.mdp.row_cost), key
        assert np.array_equal(ma.value, mb.value), key          # exactly, not approximately
        assert np.array_equal(ma.solution.q, mb.solution.q), key
        assert np.array_equal(ma.solution.policy, mb.solution.policy), key
        if ma.incurred is not None:
            assert np.array_equal(ma.incurred, mb.incurred), key


def test_batched_and_unbatched_hierarchies_are_identical(small_lib):
    batched, unbatched = solved(small_lib, 2, True), solved(small_lib, 2, False)
    assert_identical(batched, unbatched)
    # the batched path did share tables: fewer tables than macro models
    tables = {id(mm.table) for mm in batched.hierarchy._macro_models.values()}
    assert len(tables) < len(batched.hierarchy._macro_models)
    assert all(mm.table.computed <= 1 for mm in batched.hierarchy._macro_models.values() if mm.table.full)


@pytest.mark.slow  # the full brackets hierarchy twice, the unbatched one about 1.5 s
def test_batched_and_unbatched_full_hierarchies_are_identical(lib):
    assert_identical(solved(lib, 3, True), solved(lib, 3, False))
