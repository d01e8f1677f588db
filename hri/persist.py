"""State a service keeps across a restart, in SQLite like the fact Database (issue 18.2, 18.3).

* :func:`rotate` moves a data file aside as ``NAME.N.EXT`` (first free N, with its ``-wal`` and
  ``-shm`` companions), the way the recorder keeps ``NAME.N.mcap``: a new run never deletes what
  an earlier one stored.
* :func:`keep_broken` moves a file that cannot be read aside as ``NAME.broken.N.EXT`` (the state
  stores here and the fact Database of belief management), with an ERROR naming it.
* :class:`StateStore` is one SQLite file per service and scenario holding JSON documents (one
  row per name), the run id they belong to and the last tick they describe, written in one
  transaction per tick (WAL mode, ``synchronous=NORMAL``: a killed process loses at most the
  tick it was in). A service restores from it at start when the first clock names the same run,
  and rotates it when the clock names another run.

Which service keeps what is in docs/reliability.md (State across restarts).
"""

from __future__ import annotations

import json
import logging
import re
import sqlite3
from collections.abc import Callable
from pathlib import Path
from typing import Any

log = logging.getLogger("hri.persist")


def rotate(path: Path | str, tag: str = "") -> Path | None:
    """Rename ``path`` to ``stem.N.suffix`` (first free N; ``stem.TAG.N.suffix`` with ``tag``) with
    its SQLite companions; returns the new name, or None when there was nothing to keep."""
    path = Path(path)
    if not path.exists():
        for extra in ("-wal", "-shm"):
            Path(str(path) + extra).unlink(missing_ok=True)
        return None
    n = 1
    while True:
        kept = path.with_name(f"{path.stem}.{tag + '.' if tag else ''}{n}{path.suffix}")
        if not kept.exists():
            break
        n += 1
    path.rename(kept)
    for extra in ("-wal", "-shm"):
        side = Path(str(path) + extra)
        if side.exists():
            side.rename(Path(str(kept) + extra))
    return kept


def keep_broken(path: Path | str, why: str, what: str = "state file") -> Path | None:
    """A broken data file is bad input, not a reason to stop a service or to delete it: move it
    aside as ``NAME.broken.N.EXT`` (with its ``-wal`` / ``-shm``), say so (ERROR, naming the file,
    the problem and where it was kept) and return the new name; the caller starts afresh."""
    kept = rotate(path, tag="broken")
    log.error("%s %s: %s; kept as %s, starting afresh", what, path, why, kept)
    return kept


def state_path(data_dir: Path | str, service: str, scenario: str) -> Path:
    """``{data_dir}/{service}-{scenario}.sqlite``, the scenario name made file-safe."""
    safe = re.sub(r"[^a-zA-Z0-9_\-]", "_", scenario)
    return Path(data_dir) / f"{service}-{safe}.sqlite"


class StateStore:
    """JSON documents of one service, with the run id and tick they belong to (see module docs)."""

    SCHEMA = """
    CREATE TABLE IF NOT EXISTS state (name TEXT PRIMARY KEY, value TEXT NOT NULL);
    CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
    """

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
        conn = sqlite3.connect(str(self.path), check_same_thread=False, isolation_level=None)
        try:
            conn.execute("PRAGMA journal_mode=WAL")
            conn.execute("PRAGMA synchronous=NORMAL")
            conn.executescript(self.SCHEMA)
            conn.execute("SELECT count(*) FROM state").fetchone()
        except sqlite3.DatabaseError:
            conn.close()
            raise
        self.conn = conn

    def _keep_broken(self, why: str) -> Path | None:
        """A broken state file is bad input, not a reason to stop the service or to delete it:
        keep it aside as ``NAME.broken.N.sqlite``, say so (ERROR, naming the file and the problem)
        and start afresh, as in a new run."""
        conn = getattr(self, "conn", None)
        if conn is not None:
            conn.close()
            self.conn = None
        kept = keep_broken(self.path, why)
        self.broken.append((kept, why))
        return kept

    # -- reading ------------------------------------------------------------------------------
    def meta(self, key: str) -> str | None:
        row = self.conn.execute("SELECT value FROM meta WHERE key=?", (key,)).fetchone()
        return row[0] if row else None

    @property
    def run_id(self) -> str | None:
        return self.meta("run")

    @property
    def tick(self) -> int | None:
        v = self.meta("tick")
        return int(v) if v is not None else None

    def load(self) -> dict[str, Any]:
        """Every document. One that is not JSON (a damaged file) keeps the file aside and gives
        an empty state (see :meth:`_keep_broken`): a restore is all or nothing."""
        try:
            rows = list(self.conn.execute("SELECT name, value FROM state"))
            out = {}
            for name, value in rows:
                try:
                    out[name] = json.loads(value)
                except (TypeError, ValueError) as exc:
                    raise ValueError(f"document '{name}' is not JSON ({exc})") from None
            return out
        except (sqlite3.DatabaseError, ValueError) as exc:
            self._keep_broken(str(exc))
            self._open()
            return {}

    def empty(self) -> bool:
        return self.conn.execute("SELECT 1 FROM state LIMIT 1").fetchone() is None

    # -- writing ------------------------------------------------------------------------------
    def save(self, docs: dict[str, Any], *, tick: int | None = None, run_id: str | None = None,
             also: Callable[[sqlite3.Connection], None] | None = None) -> None:
        """Write ``docs`` (JSON-able) and the tick / run they describe in one transaction; ``also``
        writes a service's own tables in the same transaction."""
        rows = [(k, json.dumps(v, separators=(",", ":"))) for k, v in docs.items()]
        meta = [(k, v) for k, v in (("tick", None if tick is None else str(tick)), ("run", run_id)) if v is not None]
        c = self.conn
        c.execute("BEGIN")
        try:
            c.executemany("INSERT INTO state(name, value) VALUES (?,?) ON CONFLICT(name) DO UPDATE SET value=excluded.value",
                          rows)
            c.executemany("INSERT INTO meta(key, value) VALUES (?,?) ON CONFLICT(key) DO UPDATE SET value=excluded.value",
                          meta)
            if also is not None:
                also(c)
            c.execute("COMMIT")
        except Exception:
            c.execute("ROLLBACK")
            raise

    def rotate(self) -> Path | None:
        """Keep the file as ``NAME.N.sqlite`` and start an empty one (a new run)."""
        self.conn.close()
        kept = rotate(self.path)
        if kept is not None:
            log.info("kept the state of the previous run as %s", kept)
        self._open()
        return kept

    def close(self) -> None:
        self.conn.close()


__all__ = ["StateStore", "keep_broken", "rotate", "state_path"]
