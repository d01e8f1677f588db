"""``planner/mamdp``: the multi-agent MDP planner of chapter 9 behind the planner interface (6.2.2).

A thin wrapper of :class:`reasoning.mamdp.interface.MamdpInterface`: it loads the request's domain
file (cached) and turns the interface's :class:`~reasoning.mamdp.interface.RequestError` into the
:class:`~schemas.plans.PlanError` that :class:`~services.plan_management.planners.PlannerServer`
sends back. :meth:`MamdpPlanner.prepare` starts building a domain's hierarchy in the background.
See ``docs/mamdp.md``.
"""

from __future__ import annotations

import threading
from collections.abc import Callable

from reasoning.mamdp.interface import MamdpInterface, RequestError
from schemas.enums import PlanErrorKind
from schemas.plans import PlanError, PlanRequest, SharedPlan


class MamdpPlanner:
    """``planner/mamdp``: plans of ``horizon`` MAMDP policy steps (9.7) on the request's domain."""

    name = "mamdp"

    def __init__(self, load_domain: Callable | None = None) -> None:
        if load_domain is None:
            from sim.loader import load_domain as load_domain
        self._load = load_domain
        self._domains: dict[str, object] = {}
        self._lock = threading.Lock()
        self.interface = MamdpInterface()

    def domain(self, name: str):
        with self._lock:
            if name not in self._domains:
                loaded = self._load(name)
                self._domains[name] = loaded[0] if isinstance(loaded, tuple) else loaded
            return self._domains[name]

    def prepare(self, domain: str, agents: list[str]):
        """Build the hierarchy of ``domain``'s goals for ``agents`` in the background (at plan
        management start, so the first goal does not pay the build; a goal arriving before it is
        ready waits for it). Returns the building thread, or None."""
        try:
            return self.interface.prepare(self.domain(domain), agents)
        except (FileNotFoundError, ValueError):
            return None          # the first request answers the error

    def plan(self, request: PlanRequest) -> SharedPlan:
        from .planners import PlannerError

        def error(kind: PlanErrorKind, text: str) -> PlannerError:
            return PlannerError(PlanError(request_id=request.request_id, planner=self.name, goal=request.goal,
                                          kind=kind, error=text))

        try:
            domain = self.domain(request.domain)
        except (FileNotFoundError, ValueError) as exc:
            raise error(PlanErrorKind.BAD_REQUEST, f"domain '{request.domain}': {exc}") from None
        try:
            return self.interface.plan(request, domain)
        except RequestError as exc:
            raise error(exc.kind, str(exc)) from None
