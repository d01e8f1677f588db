"""Shared helpers of the multi-agent MDP tests: the brackets start state (figure 9.1), small sets."""

from __future__ import annotations

SMALL_SETS = {"brackets": ["bracket1", "bracket2"], "surfaces": ["surface1", "surface2"],
              "locations": ["table", "surface1", "surface2"], "objects": ["bracket1", "bracket2", "glue"]}


def start_state(n_brackets: int = 3, **changes) -> dict:
    """Agents, brackets and glue at the table, every surface untouched (figure 9.1)."""
    s = {("robot", "isAt"): "table", ("greg", "isAt"): "table", ("glue", "isAt"): "table"}
    for i in range(1, n_brackets + 1):
        s[(f"bracket{i}", "isAt")] = "table"
        s[(f"surface{i}", "status")] = "none"
    for k, v in changes.items():
        subject, attribute = k.split("__")
        s[(subject, attribute)] = v
    return s


def effects(state: dict, task: str, p: dict) -> list[tuple[str, str, str]]:
    """The brackets domain's postconditions (sim/domains/brackets.yaml) of a plan node ``task(p)``,
    done in ``state`` (a fix leaves the bracket where its agent stands)."""
    a = p["agent"]
    if task == "move":
        return [(a, "isAt", p["location"])]
    if task == "take":
        return [(p["object"], "isAt", a)]
    if task in ("clean", "glue"):
        return [(p["surface"], "status", "cleaned" if task == "clean" else "glued")]
    if task == "fix":
        where = state[(a, "isAt")]
        return [(where, "status", "completed"), (p["bracket"], "isAt", where)]
    if task == "give":
        return [(p["object"], "isAt", p["receiver"])]
    raise AssertionError(task)
