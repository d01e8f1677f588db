"""The task planners plan management loads, and how they are served on ``planner/{name}`` (6.2.2).

The thesis keeps the task planner an external module behind an interface: "different planners can
interface with our plan management algorithm, if they respect our interface". Here a planner is
any object with a ``name`` and ``plan(PlanRequest) -> SharedPlan`` that raises :class:`PlannerError`
(carrying a :class:`~schemas.plans.PlanError`) when it has no plan. :data:`REGISTRY` maps names to
factories; ``HRI_PLANNERS`` (settings ``planners``, default ``htn``) says which ones a process
serves. Plan management serves them itself, and any other process can serve ``planner/NAME`` with
:class:`PlannerServer` the same way.

* ``htn`` — :class:`HtnPlanner`, the HATP-like planner of :mod:`reasoning.htn` (6.4);
* ``mamdp`` — the multi-agent MDP planner of chapter 9 registers itself here (issue 15).

Each served planner answers on its own worker thread (``Bus.queryable(..., worker=...)``), never on
the bus worker: a search (bounded by ``PlanRequest.budget``, below the query timeout) does not delay
the service's handlers or its lockstep acks, and plan management may query ``planner/NAME`` from its
own handlers without deadlocking on itself. In-process, :meth:`PlannerServer.answer` calls the
planner directly.
"""

from __future__ import annotations

import logging
import threading
from collections.abc import Callable
from pathlib import Path
from typing import Protocol

from pydantic import ValidationError

from hri.bus import QueryError, QueryRequest, Worker
from reasoning.htn import DomainError, NoPlan, PlanningModel, ProblemError
from reasoning.htn import interface as htn
from schemas.enums import PlanErrorKind
from schemas.plans import PlanError, PlanRequest, SearchStats, SharedPlan

log = logging.getLogger("plan_management.planners")


class PlannerError(Exception):
    """A planner's answer that is not a plan: the :class:`PlanError` to send back."""

    def __init__(self, error: PlanError) -> None:
        super().__init__(error.error)
        self.error = error


class Planner(Protocol):
    name: str

    def plan(self, request: PlanRequest) -> SharedPlan: ...


def _stats(s) -> SearchStats:
    return SearchStats(nodes=s.nodes, pruned=s.pruned, duplicates=s.duplicates, plans=s.plans, first_plan_ms=s.first_plan_ms,
                       best_plan_ms=s.best_plan_ms, elapsed_ms=s.elapsed_ms, stopped_by=s.stopped_by)


class HtnPlanner:
    """``planner/htn``: the human-aware HTN planner on the request's domain file (cached per domain)."""

    name = "htn"

    def __init__(self, load_domain: Callable | None = None) -> None:
        if load_domain is None:
            from sim.loader import load_domain as load_domain
        self._load = load_domain
        self._models: dict[str, PlanningModel] = {}
        self._lock = threading.Lock()

    def model(self, domain: str) -> PlanningModel:
        with self._lock:
            if domain not in self._models:
                loaded = self._load(domain)
                d = loaded[0] if isinstance(loaded, tuple) else loaded
                self._models[domain] = PlanningModel(d)
            return self._models[domain]

    def plan(self, request: PlanRequest) -> SharedPlan:
        def error(kind: PlanErrorKind, text: str, **kw) -> PlannerError:
            return PlannerError(PlanError(request_id=request.request_id, planner=self.name, goal=request.goal,
                                          kind=kind, error=text, **kw))

        try:
            model = self.model(request.domain)
        except (DomainError, FileNotFoundError, ValueError) as exc:
            raise error(PlanErrorKind.BAD_REQUEST, f"domain '{request.domain}': {exc}") from None
        try:
            return htn.plan(model, request)
        except ProblemError as exc:
            text = str(exc)
            kind = PlanErrorKind.UNKNOWN_GOAL if text.startswith(("unknown goal", "goal ")) else PlanErrorKind.BAD_REQUEST
            raise error(kind, text) from None
        except NoPlan as exc:
            kind = PlanErrorKind.BUDGET if exc.stats.stopped_by else PlanErrorKind.NO_PLAN
            raise error(kind, str(exc), missing=exc.missing, stats=_stats(exc.stats)) from None


def _mamdp() -> Planner:
    from .mamdp_planner import MamdpPlanner

    return MamdpPlanner()


REGISTRY: dict[str, Callable[[], Planner]] = {"htn": HtnPlanner, "mamdp": _mamdp}
"""Planner name -> factory. A planner module adds itself with :func:`register`."""


def register(name: str, factory: Callable[[], Planner]) -> None:
    REGISTRY[name] = factory


def configured(names: str | list[str]) -> list[str]:
    """Planner names of a setting like ``"htn,mamdp"``, each checked against the registry."""
    out = [n.strip() for n in (names.split(",") if isinstance(names, str) else names) if n.strip()]
    unknown = [n for n in out if n not in REGISTRY]
    if unknown:
        raise ValueError(f"unknown planner(s) {', '.join(unknown)}; known: {', '.join(sorted(REGISTRY))}")
    return out


class PlannerServer:
    """The planners of one process, answering ``planner/{name}`` queries and in-process calls."""

    def __init__(self, names: str | list[str] = "htn", planners: dict[str, Planner] | None = None) -> None:
        self.planners: dict[str, Planner] = dict(planners) if planners is not None else {
            n: REGISTRY[n]() for n in configured(names)}
        self._worker: Worker | None = None
        self.answered = 0

    def add(self, name: str) -> None:
        """Serve the registered planner ``name`` too (the one a domain's ``plan_management.planner``
        declares), unless it is served already or unknown (then queried on ``planner/{name}``)."""
        if name not in self.planners and name in REGISTRY:
            self.planners[name] = REGISTRY[name]()

    def serve(self, bus) -> None:
        """Declare ``planner/{name}`` for every planner, answered on one planner thread."""
        self._worker = Worker(f"{bus.service}-planner")
        for name in self.planners:
            bus.queryable(f"planner/{name}", self.handle, worker=self._worker)

    def prepare(self, name: str, domain: str, agents: list[str]) -> None:
        """Let planner ``name`` start building what its first request on ``domain`` needs, in the
        background, if it can (``prepare(domain, agents)``: the MAMDP's hierarchy)."""
        prepare = getattr(self.planners.get(name), "prepare", None)
        if prepare is not None:
            try:
                prepare(domain, agents)
            except Exception:
                log.exception("planner %s could not prepare %s", name, domain)

    def close(self) -> None:
        if self._worker is not None:
            self._worker.stop()
            self._worker = None

    def answer(self, name: str, request: PlanRequest) -> SharedPlan | PlanError:
        """A plan, or the error a client of ``planner/{name}`` would receive."""
        planner = self.planners.get(name)
        if planner is None:
            return PlanError(request_id=request.request_id, planner=name, goal=request.goal,
                             kind=PlanErrorKind.UNKNOWN_PLANNER,
                             error=f"no planner '{name}' here; served: {', '.join(self.planners) or 'none'}")
        try:
            return planner.plan(request)
        except PlannerError as exc:
            return exc.error
        except Exception as exc:  # a planner bug answers with an error, the service goes on
            log.exception("planner %s failed on %s", name, request.request_id)
            return PlanError(request_id=request.request_id, planner=name, goal=request.goal,
                             kind=PlanErrorKind.INTERNAL, error=f"planner '{name}' failed: {exc}")

    def handle(self, q: QueryRequest) -> SharedPlan:
        """Queryable handler: the payload must be a ``PlanRequest``; errors become ``PlanError`` replies."""
        name = Path(q.key).name
        if not q.payload:
            raise QueryError("no PlanRequest", PlanError(planner=name, kind=PlanErrorKind.BAD_REQUEST,
                                                          error="a planner query carries a PlanRequest as its payload"))
        try:
            request = PlanRequest.model_validate_json(q.payload)
        except ValidationError as exc:
            first = exc.errors()[0]
            where = ".".join(str(p) for p in first["loc"]) or "payload"
            text = f"invalid PlanRequest: {where}: {first['msg']} ({exc.error_count()} error(s))"
            raise QueryError(text, PlanError(planner=name, kind=PlanErrorKind.BAD_REQUEST, error=text)) from None
        out = self.answer(name, request)
        self.answered += 1
        if isinstance(out, PlanError):
            raise QueryError(out.error, out)
        return out
