"""The Database of the supervision system (thesis 2.3): every fact of every belief model, with the
interval during which it held, in a SQLite file.

One row per ``(model, subject, predicate, value, since, until)``; ``until`` is NULL while the
fact holds. A change of value closes the open row at the change's stamp and opens a new one, so
the file answers the current model of an agent, its model at a past time, and the history of
one fact. WAL mode: readers never block the writer, and a killed process loses at most the
transaction of the tick it was in.

Selector grammar of the queryable ``{ns}/db/**`` (:func:`parse_selector`):

* ``db/agents`` — the agents that have a model;
* ``db/model/{agent}`` — the agent's current model; ``db/model/{agent}?at=T`` — its model at
  simulation time ``T`` (facts with ``since <= T`` and ``until`` NULL or ``> T``);
* ``db/history/{agent}/{subject}/{predicate}`` — every value the fact took, oldest first.

Table ``agents(agent, present, first_seen)``: whether the agent is in the scene, and for a human
the stamp at which belief management first perceived him and initialised his model (NULL: not
yet), so that a restarted service never initialises him again. ``meta`` keeps the last stamp
(``stamp``), the stamp of the first frame (``start``, whose robot model is the start model of
humans who enter later), the run the file belongs to (``run``, the clock's ``run_id``) and the
last tick applied (``tick``). Table ``inputs(kind, ident, payload, stamp, applied)`` holds the
detected actions and ended tasks belief management queued, as they arrived (``applied`` NULL
until the tick that applied them): a restarted service applies the queued ones and never applies
one twice (issue 18.2). The file's layout version is ``PRAGMA user_version``
(:data:`SCHEMA_VERSION`); older files are migrated on open, newer ones refused. A file that is
not SQLite, fails SQLite's integrity check or holds a fact row that cannot be read is kept aside
as ``NAME.broken.N.sqlite`` with an ERROR naming it, and an empty Database takes its place
(:meth:`FactDatabase._keep_broken`, like the state files of :mod:`hri.persist`).
"""

from __future__ import annotations

import json
import math
import sqlite3
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path

from schemas.enums import Observability
from schemas.facts import Fact

SCHEMA = """
CREATE TABLE IF NOT EXISTS facts (
    id INTEGER PRIMARY KEY,
    model TEXT NOT NULL,
    subject TEXT NOT NULL,
    predicate TEXT NOT NULL,
    value TEXT NOT NULL,
    observability TEXT NOT NULL,
    confidence REAL NOT NULL,
    since REAL NOT NULL,
    until REAL
);
CREATE INDEX IF NOT EXISTS facts_open ON facts (model, until);
CREATE INDEX IF NOT EXISTS facts_key ON facts (model, subject, predicate, since);
CREATE TABLE IF NOT EXISTS agents (agent TEXT PRIMARY KEY, present INTEGER NOT NULL DEFAULT 1, first_seen REAL);
CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS inputs (
    kind TEXT NOT NULL,
    ident TEXT NOT NULL,
    payload TEXT NOT NULL,
    stamp REAL NOT NULL,
    applied INTEGER,
    PRIMARY KEY (kind, ident)
);
"""

SCHEMA_VERSION = 3
"""Layout version of the file (``PRAGMA user_version``). 0: files written before versions were
kept (layout 1: ``agents`` without ``first_seen``, no ``start`` in ``meta``); 2: no ``inputs``
table; 3: the current one."""

Change = tuple[str, tuple[str, str], Fact | None]
"""``(agent, (subject, predicate), new fact or None when the fact was removed)``."""


class SelectorError(ValueError):
    """A query the Database cannot answer; the message says what is wrong."""


def parse_at(key: str, parameters: dict[str, str]) -> float | None:
    """The ``at=TIME`` parameter of a selector (seconds, finite, >= 0), or None when absent."""
    if "at" not in parameters:
        return None
    try:
        at = float(parameters["at"])
    except ValueError:
        raise SelectorError(f"'{key}': at={parameters['at']!r} is not a time in seconds") from None
    if not math.isfinite(at) or at < 0:
        raise SelectorError(f"'{key}': at={parameters['at']!r} must be a finite time >= 0")
    return at


@dataclass(frozen=True)
class Query:
    kind: str
    agent: str | None = None
    at: float | None = None
    subject: str | None = None
    predicate: str | None = None


def parse_selector(key: str, parameters: dict[str, str], ns: str = "hri") -> Query:
    """Parse a ``db/...`` key (with or without the namespace) and its parameters into a :class:`Query`."""
    rel = key
    if rel.startswith(ns + "/"):
        rel = rel[len(ns) + 1:]
    parts = rel.split("/")
    if not parts or parts[0] != "db":
        raise SelectorError(f"'{key}' is not a db selector (expected db/agents, db/model/AGENT or "
                            "db/history/AGENT/SUBJECT/PREDICATE)")
    if any(p in ("*", "**", "") or "*" in p for p in parts):
        raise SelectorError(f"'{key}': wildcards and empty segments are not answered; name one agent, "
                            "e.g. db/model/robot")
    unknown = set(parameters) - ({"at"} if len(parts) > 1 and parts[1] == "model" else set())
    if unknown:
        raise SelectorError(f"'{key}': unknown parameter(s) {', '.join(sorted(unknown))}"
                            + ("; only db/model/AGENT takes ?at=TIME" if unknown else ""))
    if parts[1:] == ["agents"]:
        return Query("agents")
    if len(parts) >= 2 and parts[1] == "model":
        if len(parts) != 3:
            raise SelectorError(f"'{key}': expected db/model/AGENT[?at=TIME]")
        return Query("model", agent=parts[2], at=parse_at(key, parameters))
    if len(parts) >= 2 and parts[1] == "history":
        if len(parts) != 5:
            raise SelectorError(f"'{key}': expected db/history/AGENT/SUBJECT/PREDICATE")
        return Query("history", agent=parts[2], subject=parts[3], predicate=parts[4])
    raise SelectorError(f"'{key}': unknown query '{parts[1] if len(parts) > 1 else ''}' "
                        "(expected agents, model or history)")


def _encode(v) -> str:
    return json.dumps(v)


def _row_fact(row) -> Fact:
    model, subject, predicate, value, obs, conf, since, until = row
    return Fact(subject=subject, predicate=predicate, value=json.loads(value), model=model,
                observability=Observability(obs), confidence=conf, since=since, until=until)


class FactDatabase:
    """The SQLite fact store. A context manager; one writer (the belief-management worker)."""

    COLUMNS = "model, subject, predicate, value, observability, confidence, since, until"

    def __init__(self, path: Path | str) -> None:
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self.broken: list[tuple[Path | None, str]] = []
        """Broken files kept aside so far (``NAME.broken.N.sqlite``) and what was wrong with each."""
        try:
            self._open()
        except sqlite3.DatabaseError as exc:
            self._keep_broken(f"not a usable SQLite file ({exc})")
            self._open()

    def _open(self) -> None:
        """Open (creating or migrating) the file; a file of a newer layout is refused
        (:class:`SelectorError`: it is not broken, a newer program wrote it), one SQLite cannot
        read or whose integrity check fails raises :class:`sqlite3.DatabaseError`."""
        self.conn = conn = sqlite3.connect(str(self.path), check_same_thread=False, isolation_level=None)
        try:
            conn.execute("PRAGMA journal_mode=WAL")
            conn.execute("PRAGMA synchronous=NORMAL")
            version = conn.execute("PRAGMA user_version").fetchone()[0]
            if version > SCHEMA_VERSION:
                raise SelectorError(f"fact database {self.path} has layout version {version}, newer than this "
                                    f"program's {SCHEMA_VERSION}; use a newer version or another data directory")
            problems = [r[0] for r in conn.execute("PRAGMA quick_check")]
            if problems != ["ok"]:
                raise sqlite3.DatabaseError(f"integrity check: {'; '.join(map(str, problems[:3]))}")
            conn.executescript(SCHEMA)
            if version < SCHEMA_VERSION:
                self._migrate(version)
        except BaseException:
            conn.close()
            raise

    def _keep_broken(self, why: str) -> Path | None:
        """A Database that cannot be read is bad input, not a reason to stop belief management or to
        delete it (:func:`hri.persist.keep_broken`): kept as ``NAME.broken.N.sqlite``, an ERROR
        names it, and an empty Database takes its place."""
        from hri.persist import keep_broken

        conn = getattr(self, "conn", None)
        if conn is not None:
            try:
                conn.close()
            except sqlite3.Error:
                pass
        kept = keep_broken(self.path, why, what="fact database")
        self.broken.append((kept, why))
        return kept

    def _migrate(self, version: int) -> None:
        """Bring a file of an older layout to :data:`SCHEMA_VERSION`, keeping every row.

        From layout 0/1: ``agents.first_seen`` is added; a human who already has facts was
        perceived before (models only grew by perception and by actions he took part in), so his
        earliest ``since`` becomes his ``first_seen``; the earliest stamp of the file becomes
        ``start``.
        """
        c = self.conn
        c.execute("BEGIN")
        try:
            if version >= 2:  # layout 2 -> 3: the inputs table (created by SCHEMA) is all that changed
                c.execute(f"PRAGMA user_version = {SCHEMA_VERSION}")
                c.execute("COMMIT")
                return
            cols = {r[1] for r in c.execute("PRAGMA table_info(agents)")}
            if "first_seen" not in cols:
                c.execute("ALTER TABLE agents ADD COLUMN first_seen REAL")
            c.execute("INSERT OR IGNORE INTO agents(agent, present) SELECT DISTINCT model, 1 FROM facts")
            c.execute("UPDATE agents SET first_seen = (SELECT MIN(since) FROM facts WHERE facts.model = agents.agent) "
                      "WHERE first_seen IS NULL")
            start = c.execute("SELECT MIN(since) FROM facts").fetchone()[0]
            if start is not None:
                c.execute("INSERT OR IGNORE INTO meta(key, value) VALUES ('start', ?)", (str(start),))
            c.execute(f"PRAGMA user_version = {SCHEMA_VERSION}")
            c.execute("COMMIT")
        except Exception:
            c.execute("ROLLBACK")
            raise

    def close(self) -> None:
        self.conn.close()

    def __enter__(self) -> "FactDatabase":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    # -- writing ------------------------------------------------------------------------------
    def apply(self, changes: Iterable[Change], t: float, present: dict[str, bool] | None = None,
              meta: dict[str, str] | None = None, first_seen: dict[str, float] | None = None,
              tick: int | None = None, applied: Iterable[tuple[str, str]] = ()) -> int:
        """Record one tick's changes at stamp ``t`` in a single transaction; returns rows written.

        ``first_seen``: humans whose model was initialised in this tick, with the stamp.
        ``tick``: the tick applied (``meta.tick``); ``applied``: the queued inputs (kind, ident)
        this tick applied."""
        changes = list(changes)
        n = 0
        c = self.conn
        c.execute("BEGIN")
        try:
            for agent, (s, p), fact in changes:
                c.execute("UPDATE facts SET until=? WHERE model=? AND subject=? AND predicate=? AND until IS NULL",
                          (t, agent, s, p))
                if fact is not None:
                    c.execute(f"INSERT INTO facts ({self.COLUMNS}) VALUES (?,?,?,?,?,?,?,NULL)",
                              (agent, s, p, _encode(fact.value), fact.observability.value, fact.confidence,
                               fact.since))
                n += 1
            for agent, here in (present or {}).items():
                c.execute("INSERT INTO agents(agent, present) VALUES (?,?) ON CONFLICT(agent) DO UPDATE SET present=?",
                          (agent, int(here), int(here)))
            for agent, stamp in (first_seen or {}).items():
                c.execute("INSERT INTO agents(agent, present, first_seen) VALUES (?,1,?) "
                          "ON CONFLICT(agent) DO UPDATE SET first_seen=?", (agent, stamp, stamp))
            extra = {"tick": str(tick)} if tick is not None else {}
            for k, v in {"stamp": str(t), **extra, **(meta or {})}.items():
                c.execute("INSERT INTO meta(key, value) VALUES (?,?) ON CONFLICT(key) DO UPDATE SET value=?", (k, v, v))
            for kind, ident in applied:
                c.execute("UPDATE inputs SET applied=? WHERE kind=? AND ident=?", (-1 if tick is None else tick, kind, ident))
            c.execute("COMMIT")
        except Exception:
            c.execute("ROLLBACK")
            raise
        return n

    def queue_input(self, kind: str, ident: str, payload: str, stamp: float) -> bool:
        """Keep a queued input (a detected action, an ended task) until a tick applies it; False
        when it is already known (queued or applied: a re-published copy)."""
        cur = self.conn.execute("INSERT OR IGNORE INTO inputs(kind, ident, payload, stamp) VALUES (?,?,?,?)",
                                (kind, ident, payload, stamp))
        return cur.rowcount == 1

    def queued_inputs(self) -> list[tuple[str, str, str]]:
        """Inputs queued and not applied yet, in arrival order: (kind, ident, payload)."""
        return list(self.conn.execute("SELECT kind, ident, payload FROM inputs WHERE applied IS NULL ORDER BY rowid"))

    def input_idents(self) -> set[tuple[str, str]]:
        """Every input ever queued in this file (applied or not)."""
        return set(self.conn.execute("SELECT kind, ident FROM inputs"))

    def tick(self) -> int | None:
        """The last tick applied (None: none yet)."""
        v = self.meta("tick")
        return int(v) if v is not None else None

    def set_meta(self, key: str, value: str) -> None:
        self.conn.execute("INSERT INTO meta(key, value) VALUES (?,?) ON CONFLICT(key) DO UPDATE SET value=?",
                          (key, value, value))

    def has_data(self) -> bool:
        return any(self.conn.execute("SELECT 1 FROM facts LIMIT 1")) or self.last_stamp() is not None

    # -- reading ------------------------------------------------------------------------------
    def meta(self, key: str) -> str | None:
        row = self.conn.execute("SELECT value FROM meta WHERE key=?", (key,)).fetchone()
        return row[0] if row else None

    def last_stamp(self) -> float | None:
        v = self.meta("stamp")
        return float(v) if v is not None else None

    def agents(self) -> list[str]:
        rows = self.conn.execute("SELECT agent FROM agents UNION SELECT DISTINCT model FROM facts").fetchall()
        return sorted({r[0] for r in rows})

    def presence(self) -> dict[str, bool]:
        return {a: bool(p) for a, p in self.conn.execute("SELECT agent, present FROM agents")}

    def first_seen(self) -> dict[str, float]:
        """Humans whose model was initialised, with the stamp of their first perception."""
        return {a: s for a, s in self.conn.execute("SELECT agent, first_seen FROM agents WHERE first_seen IS NOT NULL")}

    def start_stamp(self) -> float | None:
        """Stamp of the run's first frame (its robot model starts the humans who enter later)."""
        v = self.meta("start")
        return float(v) if v is not None else None

    def current(self, agent: str) -> list[Fact]:
        rows = self.conn.execute(
            f"SELECT {self.COLUMNS} FROM facts WHERE model=? AND until IS NULL ORDER BY subject, predicate", (agent,))
        return [_row_fact(r) for r in rows]

    def at(self, agent: str, t: float) -> list[Fact]:
        rows = self.conn.execute(
            f"SELECT {self.COLUMNS} FROM facts WHERE model=? AND since<=? AND (until IS NULL OR until>?) "
            "ORDER BY subject, predicate, since", (agent, t, t))
        latest: dict[tuple[str, str], Fact] = {}
        for r in rows:
            f = _row_fact(r)
            latest[f.key] = f
        return list(latest.values())

    def history(self, agent: str, subject: str, predicate: str) -> list[Fact]:
        rows = self.conn.execute(
            f"SELECT {self.COLUMNS} FROM facts WHERE model=? AND subject=? AND predicate=? ORDER BY since, id",
            (agent, subject, predicate))
        return [_row_fact(r) for r in rows]

    def load(self) -> dict[str, dict[tuple[str, str], Fact]]:
        """Every agent's current model, to continue after a restart. A row that cannot be read (a
        damaged file) keeps the file aside and gives an empty Database (:meth:`_keep_broken`): a
        restore is all or nothing."""
        try:
            models: dict[str, dict[tuple[str, str], Fact]] = {a: {} for a in self.agents()}
            rows = self.conn.execute(f"SELECT {self.COLUMNS} FROM facts WHERE until IS NULL")
            for r in rows:
                try:
                    f = _row_fact(r)
                except (TypeError, ValueError) as exc:
                    raise ValueError(f"fact {r[0]} {r[1]} {r[2]} = {r[3]!r} cannot be read ({exc})") from None
                models.setdefault(f.model, {})[f.key] = f
            return models
        except (sqlite3.DatabaseError, ValueError) as exc:
            self._keep_broken(str(exc))
            self._open()
            return {}
