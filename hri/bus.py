"""The typed bus every service uses: publish / subscribe / query over eclipse-zenoh 1.x.

* Payloads are JSON with the ``application/json`` encoding; every message gets its header here.
* Subscribers validate at the edge (architecture 3): a payload that is not JSON, does not parse as
  the key's model, carries a non-finite number, has no header or a header naming another schema
  or version than the key's model, or is larger than :data:`MAX_PAYLOAD` is dropped, counted per
  key and reason (:class:`Rejection`) and reported on ``{ns}/diagnostics/{service}``; the service
  keeps running.
* Each typed subscription is its own Zenoh subscriber, so the router sends a process only the keys
  it subscribes to. Their callbacks run directly on Zenoh's receive thread and only enqueue; one
  worker thread per bus validates and runs the handlers in arrival order, so a slow handler never
  blocks Zenoh and a service sees its inputs in a single order (docs/architecture.md, Threads).
* The worker queue is bounded (:data:`QUEUE_MAX_MESSAGES`, :data:`QUEUE_MAX_BYTES`); when full the
  newest sample is dropped and counted (:attr:`Rejection.OVERFLOW`).
* :class:`FakeBus` has the same interface, in memory and synchronous, for unit tests.
"""

from __future__ import annotations

import atexit
import ctypes
import itertools
import json
import logging
import math
import queue
import threading
import time
import weakref
from collections import Counter, defaultdict
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from enum import Enum
from typing import Any

from pydantic import ValidationError
from pydantic_core import to_json

from schemas import keys as K
from schemas.base import Message
from schemas.diagnostics import Diagnostic
from schemas.enums import Severity

log = logging.getLogger("hri.bus")

JSON = "application/json"

MAX_PAYLOAD = 8 * 1024 * 1024
"""Largest payload a subscriber accepts (bytes); a larger sample is refused before it is copied."""
TRANSPORT_MAX_MESSAGE = 2 * MAX_PAYLOAD
"""Zenoh's ``transport/link/rx/max_message_size`` (default 1 GiB): the transport itself refuses to
reassemble a message larger than this, so a huge payload cannot exhaust a process's memory."""
QUEUE_MAX_MESSAGES = 100_000
"""Bound of a bus's worker queue in messages (drop-newest beyond it)."""
QUEUE_MAX_BYTES = 256 * 1024 * 1024
"""Bound of a bus's worker queue in payload bytes (drop-newest beyond it)."""
DIAGNOSTIC_INTERVAL = 0.5
"""Seconds between two diagnostics about one key; rejections in between are summed into the next."""
MAX_TRACKED_KEYS = 1024
"""Distinct keys counted one by one; rejections on further keys are counted under :data:`OTHER_KEYS`."""
OTHER_KEYS = "(other keys)"
_INF = math.inf


class Rejection(str, Enum):
    """Why the bus dropped an input (the ``counts`` of a ``diagnostics/{service}`` message)."""

    OUTSIDE_KEY_SPACE = "outside_key_space"
    NOT_JSON = "not_json"
    INVALID = "invalid"
    NON_FINITE = "non_finite"
    NO_HEADER = "no_header"
    HEADER_MISMATCH = "header_mismatch"
    TOO_LARGE = "too_large"
    OVERFLOW = "overflow"
    QUERY_FAILED = "query_failed"


@dataclass(frozen=True, slots=True)
class Delivery:
    """Where a message came from: the concrete key, its template and placeholder values."""

    key: str
    template: str
    params: dict[str, str]


@dataclass
class QueryRequest:
    """A query handed to a queryable handler: the key asked, its selector parameters and the request
    payload the client sent, if any (a ``PlanRequest`` on ``planner/{name}``)."""

    key: str
    parameters: dict[str, str]
    selector: str
    payload: bytes | None = None


@dataclass
class QueryResult:
    """One reply: ``ok`` and a message, or an error text (sent with ``reply_err``)."""

    ok: bool
    key: str
    message: Message | None = None
    error: str | None = None
    raw: bytes = b""


class QueryError(Exception):
    """Raised by a queryable handler to answer with an error reply. ``message`` (a typed error, e.g.
    ``PlanError``) is sent as it is; without it the reply is the key's error model with the text."""

    def __init__(self, text: str, message: Message | None = None) -> None:
        super().__init__(text)
        self.message = message


Handler = Callable[[Message, Delivery], None]
RawHandler = Callable[[str, bytes, float], None]
QueryHandler = Callable[[QueryRequest], Message]


def _call(fn: Callable[..., None], args: tuple) -> None:
    fn(*args)


class Worker:
    """A single thread that runs queued callables in order, with a bounded queue.

    :meth:`offer` queues a sample's handling if the queue holds fewer than ``max_messages`` items
    and ``max_bytes`` payload bytes, else refuses it (drop-newest: what is queued keeps its order,
    and nothing later can overtake it). :meth:`submit` is for control items (liveliness changes,
    timers, ``Bus.submit``) and is never refused.
    """

    _STOP = object()

    def __init__(self, name: str, *, max_messages: int = QUEUE_MAX_MESSAGES, max_bytes: int = QUEUE_MAX_BYTES) -> None:
        self.max_messages = max_messages
        self.max_bytes = max_bytes
        self._q: queue.SimpleQueue = queue.SimpleQueue()
        self._lock = threading.Lock()
        self._in_items = 0  # written under _lock by producers
        self._in_bytes = 0
        self._out_items = 0  # written by the worker thread only
        self._out_bytes = 0
        self.refused = 0
        self._thread = threading.Thread(target=self._run, name=f"bus-worker-{name}", daemon=True)
        self._thread.start()

    @property
    def queued(self) -> tuple[int, int]:
        """Messages and payload bytes waiting (or running)."""
        return self._in_items - self._out_items, self._in_bytes - self._out_bytes

    def offer(self, fn: Callable[[Any, Any], None], a, b, nbytes: int) -> bool:
        """Queue ``fn(a, b)`` (a sample's handling, ``nbytes`` of payload) if the bounds allow."""
        with self._lock:
            if (self._in_items - self._out_items >= self.max_messages
                    or self._in_bytes - self._out_bytes + nbytes > self.max_bytes):
                self.refused += 1
                return False
            self._in_items += 1
            self._in_bytes += nbytes
            self._q.put((fn, a, b, nbytes))
        return True

    def submit(self, fn: Callable[..., None], *args) -> None:
        with self._lock:
            self._in_items += 1
            self._q.put((_call, fn, args, 0))

    def _run(self) -> None:
        import os

        out = os.environ.get("HRI_WORKER_PROFILE")
        if not out:
            return self._loop()
        import cProfile

        prof = cProfile.Profile(time.thread_time)
        try:
            prof.runcall(self._loop)
        finally:
            prof.dump_stats(os.path.join(out, f"{self._thread.name}.{os.getpid()}.prof"))

    def _loop(self) -> None:
        get = self._q.get
        stop = self._STOP
        while True:
            item = get()
            if item is stop:
                return
            fn, a, b, n = item
            try:
                fn(a, b)
            except Exception:  # a handler bug must not kill the worker
                log.exception("handler failed")
            self._out_bytes += n
            self._out_items += 1

    def wait_idle(self, timeout: float = 5.0) -> bool:
        """Wait until everything queued so far has run (polling; for tests and shutdown)."""
        target = self._in_items
        deadline = time.monotonic() + timeout
        while self._out_items < target:
            if time.monotonic() > deadline:
                return False
            time.sleep(0.001)
        return True

    def stop(self) -> None:
        self._q.put(self._STOP)
        if threading.current_thread() is not self._thread:
            self._thread.join(timeout=5)


@dataclass
class BusStats:
    """Counters of one bus. ``dropped`` counts per concrete key, ``rejected[key]`` per :class:`Rejection`."""

    received: Counter = field(default_factory=Counter)
    dropped: Counter = field(default_factory=Counter)
    rejected: defaultdict[str, Counter] = field(default_factory=lambda: defaultdict(Counter))
    published: Counter = field(default_factory=Counter)


class _Route:
    """How a concrete key is decoded: its model's JSON validator and expected header."""

    __slots__ = ("validate", "model", "schema", "version", "template", "where")

    def __init__(self, model: type[Message], where: Delivery) -> None:
        self.validate = model.__pydantic_validator__.validate_json
        self.model = model
        self.schema = model.schema_name()
        self.version = model.SCHEMA_VERSION
        self.template = where.template
        self.where = where


class _Plan:
    """What publishing on one concrete key needs, computed once: key, model, header prefix, seq."""

    __slots__ = ("key", "model", "prefix", "seq", "publisher")

    def __init__(self, key: str, model: type[Message], source: str) -> None:
        if next(iter(model.model_fields)) != "header":
            raise TypeError(f"{model.__name__}: 'header' must be the first field")
        self.key = key
        self.model = model
        self.prefix = b'{"header":{"schema":%s,"version":%d,"source":%s,"seq":' % (
            json.dumps(model.schema_name()).encode(), model.SCHEMA_VERSION, json.dumps(source).encode())
        self.seq = itertools.count()
        self.publisher = None


_NULL_HEADER = len(b'{"header":null')

CURRENT: Any = type("Current", (), {"__repr__": lambda self: "CURRENT"})()
"""``publish(..., source_tick=CURRENT)`` (the default): the bus's :attr:`BaseBus.source_tick`."""


def _stamp_json(stamp: float) -> bytes:
    """``stamp`` as pydantic writes it in JSON (``repr`` agrees whenever it has no exponent)."""
    s = repr(stamp)
    if "e" in s:
        return to_json(stamp)
    return s.encode()


def _check_stamp(stamp) -> float:
    stamp = float(stamp)
    if not 0.0 <= stamp < _INF:  # also refuses NaN
        raise ValueError(f"stamp must be a finite number >= 0, not {stamp!r}")
    return stamp


def _body(msg: Message) -> bytes:
    """The message's JSON after its header, starting with ``,`` or ``}``."""
    ser = type(msg).__pydantic_serializer__.to_json
    if msg.header is None:
        return ser(msg, by_alias=True)[_NULL_HEADER:]
    body = ser(msg, by_alias=True, exclude={"header"})
    return b"," + body[1:] if len(body) > 2 else b"}"


def _rejection_of(exc: ValidationError) -> Rejection:
    kind = exc.errors(include_url=False, include_context=False, include_input=False)[0]["type"]
    if kind == "json_invalid" or kind == "json_type":
        return Rejection.NOT_JSON
    if kind == "finite_number":
        return Rejection.NON_FINITE
    return Rejection.INVALID


class BaseBus:
    """What :class:`ZenohBus` and :class:`FakeBus` share: keys, headers, validation, diagnostics."""

    diagnostic_interval = 0.0
    max_payload = MAX_PAYLOAD

    def __init__(self, service: str, namespace: str = "hri") -> None:
        if not K.ID.match(service):
            raise ValueError(f"service name '{service}' must be lower snake case")
        self.service = service
        self.ns = namespace
        self.stats = BusStats()
        self.stamp = 0.0
        self.source_tick: int | None = None
        """The ``header.source_tick`` of what is published now: that of the input being handled, or
        what :meth:`set_source_tick` set (the lockstep gate before ``on_tick``, the clock source)."""
        self._seq: Counter = Counter()
        self._seq_lock = threading.Lock()
        self._routes: dict[str, _Route] = {}
        self._plans: dict[Any, _Plan] = {}
        self._diag_lock = threading.Lock()
        self._diag_last: dict[str, float] = {}
        self._diag_pending: dict[str, tuple[Rejection, str]] = {}

    def set_source_tick(self, tick: int | None) -> None:
        """Stamp what is published from now on with ``tick`` as its ``header.source_tick``."""
        self.source_tick = tick if tick is None or tick >= 0 else None

    # -- keys ---------------------------------------------------------------------------------
    def key(self, template: str, **params: str) -> str:
        return K.key(self.ns, template, **params)

    def _expr(self, template: str, params: dict[str, str]) -> str:
        spec = K.spec(template)
        filled = {p: params.get(p, "*") for p in spec.params}
        for name, value in params.items():
            if name not in spec.params:
                raise ValueError(f"key '{template}' has no placeholder {{{name}}}")
            if value != "*" and not K.ID.match(value):
                raise ValueError(f"'{value}' is not a valid id for {{{name}}}")
        return f"{self.ns}/{template.format(**filled)}"

    # -- encoding -----------------------------------------------------------------------------
    def _plan(self, template: str, params: dict[str, str]) -> _Plan:
        cache_key = (template, *params.items()) if params else template
        plan = self._plans.get(cache_key)
        if plan is None:
            spec = K.spec(template)
            plan = _Plan(K.key(self.ns, template, **params), spec.model, self.service)
            if len(self._plans) >= MAX_TRACKED_KEYS:
                self._plans.clear()
            self._plans[cache_key] = plan
        return plan

    def encode(self, template: str, msg: Message, stamp: float | None, params: dict[str, str],
               source_tick: Any = CURRENT) -> tuple[str, bytes]:
        plan = self._plan(template, params)
        return plan.key, self._encode(plan, template, msg, stamp, source_tick)

    def _encode(self, plan: _Plan, template: str, msg: Message, stamp: float | None, source_tick: Any = CURRENT) -> bytes:
        """The payload of ``msg`` on ``plan``'s key: header spliced in front of pydantic's JSON.

        One function on purpose (it runs for every publication): the stamp check, its JSON, the
        body after the header and the sequence number inline."""
        model = plan.model
        if type(msg) is not model and not isinstance(msg, model):
            raise TypeError(f"key '{template}' carries {model.__name__}, not {type(msg).__name__}")
        if stamp is None:
            stamp = self.stamp
        if type(stamp) is not float or not 0.0 <= stamp < _INF:
            stamp = _check_stamp(stamp)
        text = repr(stamp)
        stamp_json = to_json(stamp) if "e" in text else text.encode()
        if msg.header is None:  # b'{"header":null,...}': what follows the null header
            body = type(msg).__pydantic_serializer__.to_json(msg, by_alias=True)[_NULL_HEADER:]
        else:
            body = _body(msg)
        self.stats.published[template] += 1
        if source_tick is CURRENT:
            st = self.source_tick
        elif source_tick is None or (type(source_tick) is int and source_tick >= 0):
            st = source_tick
        else:
            raise ValueError(f"source_tick must be a tick (an int >= 0) or None, not {source_tick!r}")
        return b'%s%d,"stamp":%s,"source_tick":%s}%s' % (plan.prefix, next(plan.seq), stamp_json,
                                                          b"null" if st is None else b"%d" % st, body)

    # -- decoding -----------------------------------------------------------------------------
    def _route(self, key: str) -> _Route | None:
        route = self._routes.get(key)
        if route is None:
            found = K.match(self.ns, key)
            if found is None:
                return None
            spec, params = found
            route = _Route(spec.model, Delivery(key=key, template=spec.template, params=dict(params)))
            if len(self._routes) >= MAX_TRACKED_KEYS:
                self._routes.clear()
            self._routes[key] = route
        return route

    def decode(self, key: str, payload: bytes) -> tuple[Message, Delivery] | None:
        """Validate a payload against its key's model; on failure drop, count and report."""
        route = self._routes.get(key) or self._route(key)
        if route is None:
            self._reject(key, Rejection.OUTSIDE_KEY_SPACE, "key is outside the key space")
            return None
        try:
            msg = route.validate(payload)
        except ValidationError as exc:
            first = exc.errors(include_url=False)[0]
            loc = ".".join(str(p) for p in first["loc"]) or "payload"
            self._reject(key, _rejection_of(exc),
                         f"invalid {route.schema}: {loc}: {first['msg']} ({exc.error_count()} error(s))")
            return None
        h = msg.header
        if h is None:
            self._reject(key, Rejection.NO_HEADER, f"{route.schema} without header")
            return None
        if h.schema_name != route.schema or h.version != route.version:
            self._reject(key, Rejection.HEADER_MISMATCH,
                         f"header says {h.schema_name} v{h.version}, key carries {route.schema} v{route.version}")
            return None
        self.stats.received[route.template] += 1
        return msg, route.where

    # -- rejections and diagnostics -----------------------------------------------------------
    def _count(self, key: str, why: Rejection, reason: str) -> None:
        with self._diag_lock:
            if key not in self.stats.dropped and len(self.stats.dropped) >= MAX_TRACKED_KEYS:
                key = OTHER_KEYS
            self.stats.dropped[key] += 1
            self.stats.rejected[key][why] += 1
            self._diag_pending[key] = (why, reason)

    def _reject(self, key: str, why: Rejection, reason: str) -> None:
        """Count a dropped input and report it (now, or summed into the key's next diagnostic)."""
        self._count(key, why, reason)
        self._flush_diagnostics()

    def _flush_diagnostics(self, *, force: bool = False) -> None:
        """Publish one diagnostic per key with pending rejections whose interval has passed."""
        now = time.monotonic()
        due: list[tuple[str, Rejection, str, dict[str, int]]] = []
        wait = None
        with self._diag_lock:
            for key, (why, reason) in list(self._diag_pending.items()):
                left = self._diag_last.get(key, -_INF) + self.diagnostic_interval - now
                if left > 0 and not force:
                    wait = left if wait is None else min(wait, left)
                    continue
                del self._diag_pending[key]
                self._diag_last[key] = now
                counts = {"dropped": self.stats.dropped[key], "dropped_total": self.stats.dropped.total()}
                counts.update((w.value, n) for w, n in self.stats.rejected[key].items())
                due.append((key, why, reason, counts))
            if len(self._diag_last) > MAX_TRACKED_KEYS:
                self._diag_last.clear()
        for key, why, reason, counts in due:
            log.warning("%s dropped input on %s: %s (%s)", self.service, key, reason,
                        ", ".join(f"{k} {v}" for k, v in counts.items()))
            self.diagnose(reason, key=None if key == OTHER_KEYS else key, counts=counts)
        if wait is not None:
            self._flush_later(wait)

    def _flush_later(self, delay: float) -> None:
        """Call :meth:`_flush_diagnostics` again after ``delay`` s (the synchronous bus: never)."""

    def diagnose(self, reason: str, *, key: str | None = None, severity: Severity = Severity.WARNING,
                 counts: dict[str, int] | None = None) -> None:
        diag = Diagnostic(service=self.service, severity=severity, reason=reason, key=key, counts=counts or {})
        try:
            self.publish("diagnostics/{service}", diag, service=self.service)
        except Exception:
            log.exception("could not publish diagnostic")

    # -- interface ----------------------------------------------------------------------------
    def publish(self, template: str, msg: Message, *, stamp: float | None = None, source_tick: Any = CURRENT,
                **params: str) -> None:
        """Publish ``msg`` on ``template``'s key; ``stamp`` and ``source_tick`` default to those of
        the input being handled (:attr:`stamp`, :attr:`source_tick`)."""
        raise NotImplementedError

    def subscribe(self, template: str, handler: Handler, **params: str) -> Any:
        raise NotImplementedError

    def wait_idle(self, timeout: float = 5.0) -> bool:
        return True

    def quiesce(self, timeout: float = 2.0) -> bool:
        """Stop the input (no handler runs afterwards, once what is queued ran); see ZenohBus."""
        return self.wait_idle(timeout)

    def close(self) -> None:
        pass

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def encode_stamped(msg: Message, source: str, seq: int, stamp: float, source_tick: int | None = None) -> bytes:
    """JSON of ``msg`` with its header, without copying or re-validating the model.

    Equal to ``msg.stamped(source, seq, stamp, source_tick).to_json()`` (a unit test checks it).
    """
    if seq < 0:
        raise ValueError("seq must be >= 0")
    stamp = _check_stamp(stamp)
    prefix = _Plan("", type(msg), source).prefix
    st = b"null" if source_tick is None else b"%d" % source_tick
    return b"%s%d,\"stamp\":%s,\"source_tick\":%s}%s" % (prefix, seq, _stamp_json(stamp), st, _body(msg))


def zenoh_config(settings, mode: str = "client", *, service: str | None = None):
    """A ``zenoh.Config`` for ``mode`` with multicast scouting off, from :class:`hri.settings.Settings`.

    With ``HRI_ZENOH_ACL=1`` the router gets the access control of :mod:`hri.acl` and a client
    ``service`` that has a subject there gets its fixed Zenoh id."""
    import zenoh

    from . import acl

    conf = zenoh.Config()
    conf.insert_json5("mode", json.dumps(mode))
    conf.insert_json5("scouting/multicast/enabled", "false")
    # A subscriber whose Python callbacks wait for the GIL (a long tick) makes the router block on
    # its link; zenoh closes a link blocked for 5 s, and the service silently loses messages.
    # Lockstep prefers backpressure: wait up to a minute before giving up on a slow peer.
    conf.insert_json5("transport/link/tx/queue/congestion_control/block/wait_before_close", "60000000")
    # Shared memory is on by default for payloads over 3 KiB; loopback TCP is fast enough and one
    # transport keeps the ordering argument of the lockstep barrier simple (docs/architecture.md).
    conf.insert_json5("transport/shared_memory/enabled", "false")
    # The transport refuses to reassemble messages above this size (default 1 GiB).
    conf.insert_json5("transport/link/rx/max_message_size", str(TRANSPORT_MAX_MESSAGE))
    if mode == "router":
        conf.insert_json5("listen/endpoints", json.dumps(list(settings.listen)))
    else:
        conf.insert_json5("connect/endpoints", json.dumps(list(settings.connect)))
        conf.insert_json5("listen/endpoints", "[]")
    if acl.enabled():
        acl.configure(conf, settings.namespace, mode, service)
    return conf


_PINNED: set[int] = set()


def _pin_thread_state() -> None:
    """Keep this (Zenoh) thread's Python thread state for the life of the thread.

    A callback declared with ``indirect=False`` runs on Zenoh's own thread, and PyO3 takes the GIL
    there with ``PyGILState_Ensure`` / ``PyGILState_Release``: without another reference the
    thread state is created and destroyed around every sample (about 8 us, measured). One
    unmatched ``PyGILState_Ensure`` keeps it; later samples only take the GIL.
    """
    ident = threading.get_ident()
    if ident not in _PINNED:
        ctypes.pythonapi.PyGILState_Ensure()
        _PINNED.add(ident)


_OPEN: "weakref.WeakSet[ZenohBus]" = weakref.WeakSet()


@atexit.register
def _close_open_buses() -> None:
    """Undeclare the subscribers of buses still open at exit, before the interpreter goes away."""
    for bus in list(_OPEN):
        try:
            bus.close()
        except Exception:
            pass


class ZenohBus(BaseBus):
    """The typed bus over a zenoh session in client mode, connected to the router."""

    diagnostic_interval = DIAGNOSTIC_INTERVAL

    def __init__(self, service: str, settings, *, session=None, max_payload: int = MAX_PAYLOAD,
                 queue_messages: int = QUEUE_MAX_MESSAGES, queue_bytes: int = QUEUE_MAX_BYTES) -> None:
        import zenoh

        super().__init__(service, settings.namespace)
        self._z = zenoh
        self.settings = settings
        self.max_payload = max_payload
        self._own_session = session is None
        self.session = session if session is not None else zenoh.open(zenoh_config(settings, service=service))
        self.worker = Worker(service, max_messages=queue_messages, max_bytes=queue_bytes)
        self._pub_lock = threading.Lock()
        self._decls: list[Any] = []
        self._token = None
        self._timer: threading.Timer | None = None
        self._closed = False
        self._by_expr: dict[str, _Expr] = {}
        _OPEN.add(self)

    # -- publish ------------------------------------------------------------------------------
    def _declare_publisher(self, plan: _Plan):
        with self._pub_lock:
            if plan.publisher is None:
                plan.publisher = self.session.declare_publisher(
                    plan.key,
                    encoding=self._z.Encoding.APPLICATION_JSON,
                    congestion_control=self._z.CongestionControl.BLOCK,
                )
        return plan.publisher

    def publish(self, template: str, msg: Message, *, stamp: float | None = None, source_tick: Any = CURRENT,
                **params: str) -> None:
        plan = self._plans.get((template, *params.items()) if params else template) or self._plan(template, params)
        payload = self._encode(plan, template, msg, stamp, source_tick)
        (plan.publisher or self._declare_publisher(plan)).put(payload)

    def publish_raw(self, key: str, payload: bytes) -> None:
        """Publish bytes as they are (replay, fuzzing): no header is added, no validation."""
        plan = self._plans.get(("raw", key))
        if plan is None:
            plan = _Plan(key, Message, self.service)
            self._plans[("raw", key)] = plan
        (plan.publisher or self._declare_publisher(plan)).put(payload)

    # -- subscribe ----------------------------------------------------------------------------
    def _direct(self, fn: Callable[[Any], None]):
        """A Zenoh callback run on Zenoh's receive thread (no zenoh-python thread in between)."""
        pinned = _PINNED
        get_ident = threading.get_ident

        def callback(x) -> None:
            if get_ident() not in pinned:
                _pin_thread_state()
            fn(x)

        return self._z.handlers.Callback(callback, indirect=False)

    def _enqueuer(self, deliver: Callable[[str, bytes], None], expr: str):
        """The receive-thread side of a subscription: size check, copy, bounded enqueue.

        Declared with ``indirect=False``: runs on Zenoh's receive thread, in arrival order with
        every other callback of the session."""
        w = self.worker
        lock, put = w._lock, w._q.put
        limit = self.max_payload
        pinned = _PINNED
        get_ident = threading.get_ident
        fixed = expr if "*" not in expr else None  # a concrete key needs no conversion per sample

        def on_sample(sample) -> None:
            if get_ident() not in pinned:
                _pin_thread_state()
            payload = sample.payload
            n = len(payload)
            if n > limit:
                self._refuse(fixed or str(sample.key_expr), Rejection.TOO_LARGE,
                             f"payload of {n} bytes is over the limit of {limit}")
                return
            with lock:  # Worker.offer, inlined: this runs for every sample, holding the GIL
                if w._in_items - w._out_items < w.max_messages and w._in_bytes - w._out_bytes + n <= w.max_bytes:
                    w._in_items += 1
                    w._in_bytes += n
                    put((deliver, fixed or str(sample.key_expr), payload, n))  # copied on the worker
                    return
                w.refused += 1
            q_items, q_bytes = w.queued
            self._refuse(fixed or str(sample.key_expr), Rejection.OVERFLOW,
                         f"worker queue full ({q_items} messages, {q_bytes} bytes): newest dropped")

        return self._z.handlers.Callback(on_sample, indirect=False)

    def subscribe(self, template: str, handler: Handler, **params: str) -> "_Subscription":
        """Handle messages on ``template``'s keys, in the order this session received them.

        Each distinct key expression declares its own Zenoh subscriber (the router sends only
        what is subscribed); several handlers of one expression share it, and a message is
        validated once for all of them. Every callback of the session runs on Zenoh's receive
        thread of the one link to the router, in arrival order, and enqueues onto the single
        worker: handlers see the messages of all their subscriptions in arrival order, which the
        lockstep barrier needs (an upstream's ack is handled after the data it published before
        it; docs/architecture.md, Threads).
        """
        expr = self._expr(template, params)
        with self._pub_lock:
            entry = self._by_expr.get(expr)
            if entry is not None:
                entry.handlers = entry.handlers + (handler,)
                return _Subscription(self, expr, handler)
            entry = self._by_expr[expr] = _Expr((handler,))
        decode = self.decode

        def deliver(key: str, payload) -> None:
            decoded = decode(key, payload.to_bytes())
            if decoded is not None:
                msg, where = decoded
                hdr = msg.header
                self.stamp = hdr.stamp
                self.source_tick = hdr.source_tick
                handlers = entry.handlers
                if len(handlers) == 1:
                    handlers[0](msg, where)
                    return
                for h in handlers:
                    try:
                        h(msg, where)
                    except Exception:
                        log.exception("handler of %s failed", expr)

        entry.zenoh = self.session.declare_subscriber(expr, self._enqueuer(deliver, expr))
        return _Subscription(self, expr, handler)

    def _unsubscribe(self, expr: str, handler: Handler) -> None:
        with self._pub_lock:
            entry = self._by_expr.get(expr)
            if entry is None or handler not in entry.handlers:
                return
            entry.handlers = tuple(h for h in entry.handlers if h is not handler)
            if entry.handlers:
                return
            del self._by_expr[expr]
        entry.zenoh.undeclare()

    def _refuse(self, key: str, why: Rejection, reason: str) -> None:
        """A rejection on Zenoh's thread: count now, publish from the worker (never from Zenoh's
        thread, which must not block on a publication)."""
        self._count(key, why, reason)
        self._flush_later(0.0)

    def _flush_later(self, delay: float) -> None:
        with self._diag_lock:
            if self._timer is not None or self._closed:
                return
            self._timer = threading.Timer(delay, self._flush_from_timer)
            self._timer.daemon = True
            self._timer.start()

    def _flush_from_timer(self) -> None:
        # ``_timer`` stays set until the flush has run on the worker: at most one flush is ever
        # queued, however many rejections arrive while the worker is busy.
        if not self._closed:
            self.worker.submit(self._scheduled_flush)

    def _scheduled_flush(self) -> None:
        with self._diag_lock:
            self._timer = None
        self._flush_diagnostics()

    def subscribe_raw(self, expr: str, handler: RawHandler, *, in_worker: bool = False):
        """Every sample under ``expr`` as (key, bytes, receive time); for the recorder."""
        if in_worker:
            def on_sample(sample) -> None:
                self.worker.submit(handler, str(sample.key_expr), sample.payload.to_bytes(), time.time())

            callback = self._direct(on_sample)
        else:
            def callback(sample) -> None:
                handler(str(sample.key_expr), sample.payload.to_bytes(), time.time())

        sub = self.session.declare_subscriber(expr, callback)
        self._decls.append(sub)
        return sub

    # -- query --------------------------------------------------------------------------------
    def queryable(self, expr: str, handler: QueryHandler, *, worker: "Worker | None" = None):
        """Answer queries on ``{ns}/{expr}``; a :class:`QueryError` becomes an error reply.

        Answers run on the bus worker, in order with the message handlers, unless ``worker`` is given:
        a long answer (a planner's search) then runs on that thread and never delays the service's
        handlers or its lockstep acks."""
        full = f"{self.ns}/{expr}"

        def answer(query) -> None:
            key = str(query.key_expr)
            params = {k: v for k, v in dict(query.parameters).items()}
            selector = str(query.selector)
            payload = query.payload.to_bytes() if query.payload is not None else None
            try:
                msg = handler(QueryRequest(key=key, parameters=params, selector=selector, payload=payload))
                with self._seq_lock:
                    seq = self._seq[key]
                    self._seq[key] += 1
                body = msg.stamped(self.service, seq, self.stamp, self.source_tick).to_json()
                query.reply(key, body, encoding=self._z.Encoding.APPLICATION_JSON)
            except QueryError as exc:
                query.reply_err(self._error_reply(key, selector, str(exc), exc.message),
                                encoding=self._z.Encoding.APPLICATION_JSON)
            except Exception as exc:
                log.exception("queryable %s failed", full)
                self._reject(key, Rejection.QUERY_FAILED, f"query {selector!r} failed: {exc}")
                query.reply_err(self._error_reply(key, selector, f"internal error: {exc}", None),
                                encoding=self._z.Encoding.APPLICATION_JSON)
            finally:
                query.drop()

        run_on = worker or self.worker
        q = self.session.declare_queryable(full, self._direct(lambda query: run_on.submit(answer, query)))
        self._decls.append(q)
        return q

    def _error_reply(self, key: str, selector: str, text: str, message: Message | None) -> bytes:
        if message is None:
            model = K.query_error_model(self.ns, key)
            fields = {"error": text, **({"selector": selector} if "selector" in model.model_fields else {})}
            message = model(**fields)
        return message.stamped(self.service, 0, self.stamp, self.source_tick).to_json()

    def get(self, selector: str, *, payload: Message | bytes | None = None, timeout: float = 5.0) -> list[QueryResult]:
        """Query ``{ns}/{selector}``, with a request ``payload`` if given (a message is sent as JSON);
        each reply decoded to its queryable's model, errors to its error model (``DbError``, ``PlanError``)."""
        full = f"{self.ns}/{selector}"
        kw = {}
        if payload is not None:
            kw = {"payload": payload.to_json() if isinstance(payload, Message) else payload,
                  "encoding": self._z.Encoding.APPLICATION_JSON}
        results = []
        for reply in self.session.get(full, timeout=timeout, **kw):
            if reply.ok is not None:
                s = reply.ok
                key = str(s.key_expr)
                raw = s.payload.to_bytes()
                model = K.query_reply_model(self.ns, key) or K.model_for(self.ns, key)
                try:
                    msg = model.model_validate_json(raw) if model else None
                except ValidationError as exc:  # a reply that is not its queryable's model
                    results.append(QueryResult(ok=False, key=key, raw=raw,
                                               error=f"invalid reply: {exc.errors()[0]['msg']}"))
                    continue
                results.append(QueryResult(ok=True, key=key, message=msg, raw=raw))
            else:
                results.append(_decode_error(full, reply.err.payload.to_bytes(), self.ns))
        return results

    # -- liveliness ---------------------------------------------------------------------------
    def announce(self) -> None:
        """Declare the liveliness token ``{ns}/alive/{service}``."""
        if self._token is None:
            self._token = self.session.liveliness().declare_token(f"{self.ns}/alive/{self.service}")

    def alive_services(self, timeout: float = 2.0) -> set[str]:
        prefix = f"{self.ns}/alive/"
        found = set()
        for reply in self.session.liveliness().get(f"{prefix}*", timeout=timeout):
            if reply.ok is not None:
                found.add(str(reply.ok.key_expr)[len(prefix):])
        return found

    def watch_alive(self, on_change: Callable[[str, bool], None]):
        """Call ``on_change(service, alive)`` (in the worker) for current and future tokens."""
        prefix = f"{self.ns}/alive/"

        def on_sample(sample) -> None:
            name = str(sample.key_expr)[len(prefix):]
            alive = sample.kind == self._z.SampleKind.PUT
            self.worker.submit(on_change, name, alive)

        sub = self.session.liveliness().declare_subscriber(f"{prefix}*", self._direct(on_sample), history=True)
        self._decls.append(sub)
        return sub

    def submit(self, fn: Callable[..., None], *args) -> None:
        """Run ``fn(*args)`` on this bus's worker, in order with the message handlers."""
        self.worker.submit(fn, *args)

    def wait_idle(self, timeout: float = 5.0) -> bool:
        return self.worker.wait_idle(timeout)

    def quiesce(self, timeout: float = 2.0) -> bool:
        """Stop the input: undeclare every subscription and queryable, then wait at most
        ``timeout`` s for the handlers already queued to run. Publishing still works. The first
        step of a shutdown (:func:`hri.service.run`), so that no handler runs while the service
        releases its resources; returns False if the worker was still busy at the timeout."""
        with self._pub_lock:
            entries, self._by_expr = list(self._by_expr.values()), {}
            decls, self._decls = self._decls + [e.zenoh for e in entries if e.zenoh is not None], []
        for d in decls:
            try:
                d.undeclare()
            except Exception:
                pass
        return self.worker.wait_idle(timeout)

    def close(self) -> None:
        if self._closed:
            return
        self.quiesce(0.0)
        with self._diag_lock:
            self._closed = True
            timer, self._timer = self._timer, None
        if timer is not None:
            timer.cancel()
        self.worker.wait_idle(2.0)  # (at once after quiesce)
        try:
            self._flush_diagnostics(force=True)  # the exact counts of the last rejections
        except Exception:
            log.exception("could not publish the last diagnostics")
        if self._token is not None:
            try:
                self._token.undeclare()
            except Exception:
                pass
            self._token = None
        for plan in self._plans.values():
            if plan.publisher is not None:
                try:
                    plan.publisher.undeclare()
                except Exception:
                    pass
                plan.publisher = None
        self._plans.clear()
        self.worker.stop()
        _OPEN.discard(self)
        if self._own_session:
            self.session.close()


def _decode_error(full: str, raw: bytes, ns: str) -> QueryResult:
    """An error reply decoded to its queryable's error model (or the text when it is not one)."""
    key = full.partition("?")[0]
    try:
        err = K.query_error_model(ns, key).model_validate_json(raw)
        return QueryResult(ok=False, key=full, message=err, error=err.error, raw=raw)
    except ValidationError:
        return QueryResult(ok=False, key=full, error=raw.decode(errors="replace"), raw=raw)


class _Expr:
    """The handlers of one key expression of a :class:`ZenohBus`, sharing one Zenoh subscriber."""

    __slots__ = ("handlers", "zenoh")

    def __init__(self, handlers: tuple) -> None:
        self.handlers = handlers
        self.zenoh = None


@dataclass(eq=False)
class _Subscription:
    """One typed subscription (``undeclare()`` removes it)."""

    bus: "ZenohBus"
    expr: str
    handler: Handler

    def undeclare(self) -> None:
        self.bus._unsubscribe(self.expr, self.handler)


class FakeBus(BaseBus):
    """In-memory bus with the interface of :class:`ZenohBus`, for unit tests of pure logic.

    Delivery is synchronous and goes through the same JSON encoding and validation as the real
    bus. Several ``FakeBus`` objects built with the same ``network`` see each other's messages.
    Every published (key, message) is kept in :attr:`log`.
    """

    def __init__(self, service: str = "test", namespace: str = "hri", network: "FakeNetwork | None" = None) -> None:
        super().__init__(service, namespace)
        self.network = network or FakeNetwork(ns=namespace)
        self.network.buses.append(self)
        self._subs: list[tuple[str, Handler | RawHandler, bool]] = []
        self._queryables: list[tuple[str, QueryHandler]] = []
        self.alive = False

    @property
    def log(self) -> list[tuple[str, Message]]:
        return self.network.log

    def publish(self, template: str, msg: Message, *, stamp: float | None = None, source_tick: Any = CURRENT,
                **params: str) -> None:
        full, payload = self.encode(template, msg, stamp, params, source_tick)
        self.network.deliver(full, payload)

    def publish_raw(self, key: str, payload: bytes) -> None:
        self.network.deliver(key, payload)

    def subscribe(self, template: str, handler: Handler, **params: str):
        self._subs.append((self._expr(template, params), handler, False))

    def subscribe_raw(self, expr: str, handler: RawHandler, *, in_worker: bool = False):
        self._subs.append((expr, handler, True))

    def queryable(self, expr: str, handler: QueryHandler, *, worker: "Worker | None" = None):
        self._queryables.append((f"{self.ns}/{expr}", handler))

    def get(self, selector: str, *, payload: Message | bytes | None = None, timeout: float = 5.0) -> list[QueryResult]:
        full = f"{self.ns}/{selector}"
        key, _, params = full.partition("?")
        parameters = dict(p.split("=", 1) if "=" in p else (p, "") for p in params.split(";") if p) if params else {}
        body = payload.to_json() if isinstance(payload, Message) else payload
        results = []
        for bus in self.network.buses:
            for expr, handler in bus._queryables:
                if not keyexpr_intersects(expr, key):
                    continue
                try:
                    msg = handler(QueryRequest(key=key, parameters=parameters, selector=full, payload=body))
                    results.append(QueryResult(ok=True, key=key, message=msg))
                except QueryError as exc:
                    message = exc.message
                    results.append(QueryResult(ok=False, key=key, message=message, error=str(exc)))
        return results

    def announce(self) -> None:
        self.alive = True

    def alive_services(self, timeout: float = 0.0) -> set[str]:
        return {b.service for b in self.network.buses if b.alive}

    def submit(self, fn: Callable[..., None], *args) -> None:
        fn(*args)

    def _receive(self, key: str, payload: bytes) -> None:
        typed = []
        for expr, handler, raw in list(self._subs):
            if not keyexpr_intersects(expr, key):
                continue
            if raw:
                handler(key, payload, time.time())
            else:
                typed.append(handler)
        if not typed:
            return
        if len(payload) > self.max_payload:
            self._reject(key, Rejection.TOO_LARGE, f"payload of {len(payload)} bytes is over the limit of {self.max_payload}")
            return
        decoded = self.decode(key, payload)  # once for every subscription of this bus
        if decoded is not None:
            msg, where = decoded
            self.stamp = msg.header.stamp
            self.source_tick = msg.header.source_tick
            for handler in typed:
                handler(msg, where)


@dataclass
class FakeNetwork:
    """What several :class:`FakeBus` objects share: subscribers and the log of every message."""

    ns: str = "hri"
    buses: list[FakeBus] = field(default_factory=list)
    log: list[tuple[str, Message | None]] = field(default_factory=list)

    def deliver(self, key: str, payload: bytes) -> None:
        found = K.match(self.ns, key)
        msg = None
        if found is not None:
            try:
                msg = found[0].model.model_validate_json(payload)
            except ValidationError:
                msg = None
        self.log.append((key, msg))
        for bus in list(self.buses):
            bus._receive(key, payload)

    def messages(self, template: str) -> list[Message]:
        """Valid messages published so far on keys of ``template``."""
        rx = K.spec(template).regex()
        n = len(self.ns) + 1
        return [m for k, m in self.log if m is not None and k.startswith(self.ns + "/") and rx.match(k[n:])]


def keyexpr_intersects(expr: str, key: str) -> bool:
    """Whether the concrete ``key`` matches the key expression ``expr`` (``*`` and ``**``)."""
    e, k = expr.split("/"), key.split("/")

    def rec(i: int, j: int) -> bool:
        if i == len(e):
            return j == len(k)
        if e[i] == "**":
            return any(rec(i + 1, jj) for jj in range(j, len(k) + 1))
        if j == len(k):
            return False
        return (e[i] == "*" or e[i] == k[j]) and rec(i + 1, j + 1)

    return rec(0, 0)


@contextmanager
def open_bus(service: str, settings) -> Iterator[ZenohBus]:
    """``with open_bus("name", settings) as bus:`` — a ZenohBus closed on exit."""
    bus = ZenohBus(service, settings)
    try:
        yield bus
    finally:
        bus.close()
