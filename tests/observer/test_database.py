"""The fact Database (thesis 2.3): intervals, past models, histories, restart, selector errors."""

from __future__ import annotations

import sqlite3

import pytest

from hri.bus import FakeBus
from schemas.facts import Fact
from services.belief_management.beliefs import BeliefManager
from services.belief_management.database import FactDatabase, SelectorError, parse_selector


def fact(s, p, v, model="sally", since=0.0):
    return Fact(subject=s, predicate=p, value=v, model=model, since=since)


def test_intervals_past_model_and_history(tmp_path):
    with FactDatabase(tmp_path / "f.sqlite") as db:
        db.apply([("sally", ("ball", "isIn"), fact("ball", "isIn", "basket"))], 0.0, present={"sally": True})
        db.apply([("sally", ("ball", "isIn"), fact("ball", "isIn", "box", since=5.0))], 5.0)
        db.apply([("sally", ("ball", "isIn"), None)], 9.0)
        assert db.current("sally") == []
        assert [f.value for f in db.at("sally", 2.0)] == ["basket"]
        assert [f.value for f in db.at("sally", 5.0)] == ["box"]
        assert db.at("sally", 9.5) == []
        hist = db.history("sally", "ball", "isIn")
        assert [(f.value, f.since, f.until) for f in hist] == [("basket", 0.0, 5.0), ("box", 5.0, 9.0)]
        assert db.agents() == ["sally"] and db.last_stamp() == 9.0
        assert sqlite3.connect(tmp_path / "f.sqlite").execute("PRAGMA journal_mode").fetchone()[0] == "wal"


def test_values_keep_their_type(tmp_path):
    with FactDatabase(tmp_path / "f.sqlite") as db:
        db.apply([("robot", ("box", "isOpen"), fact("box", "isOpen", False, "robot")),
                  ("robot", ("box", "capacity"), fact("box", "capacity", 1.0, "robot"))], 0.0)
        got = {f.predicate: f.value for f in db.current("robot")}
        assert got["isOpen"] is False and got["capacity"] == 1.0 and isinstance(got["capacity"], float)


def test_restart_reloads_models(tmp_path):
    path = tmp_path / "f.sqlite"
    bm = BeliefManager(robot="robot")
    bm.add_agent("sally")
    bm.set("sally", "ball", "isIn", "basket", 1.0)
    bm.set("robot", "ball", "isIn", "box", 2.0)
    with FactDatabase(path) as db:
        db.apply(bm.take_changes(), 2.0, present={"sally": False, "robot": True})
    with FactDatabase(path) as db:
        again = BeliefManager(robot="robot")
        again.restore(db.load(), db.presence())
    assert again.models["sally"][("ball", "isIn")].value == "basket"
    assert again.models["robot"][("ball", "isIn")].value == "box"
    assert again.present["sally"] is False and again.initialised


@pytest.mark.parametrize("key, params, kind", [
    ("hri/db/agents", {}, "agents"),
    ("hri/db/model/sally", {}, "model"),
    ("db/model/sally", {"at": "12.5"}, "model"),
    ("hri/db/history/sally/ball/isIn", {}, "history"),
])
def test_selector_grammar(key, params, kind):
    q = parse_selector(key, params)
    assert q.kind == kind
    if "at" in params:
        assert q.at == 12.5


@pytest.mark.parametrize("key, params, words", [
    ("hri/db/model", {}, "db/model/AGENT"),
    ("hri/db/model/sally/extra", {}, "db/model/AGENT"),
    ("hri/db/model/sally", {"at": "soon"}, "not a time"),
    ("hri/db/model/sally", {"at": "-1"}, ">= 0"),
    ("hri/db/model/sally", {"at": "nan"}, "finite"),
    ("hri/db/history/sally/ball", {}, "PREDICATE"),
    ("hri/db/**", {}, "wildcards"),
    ("hri/db/facts/sally", {}, "unknown query"),
    ("hri/db/agents", {"at": "1"}, "unknown parameter"),
])
def test_bad_selectors_say_what_is_wrong(key, params, words):
    with pytest.raises(SelectorError, match=words.replace("*", r"\*").replace("?", r"\?")):
        parse_selector(key, params)


def test_queryable_answers_errors_not_silence(tmp_path, monkeypatch):
    """Through the service adapter on a FakeBus: unknown agent and malformed selectors get error replies."""
    from hri.settings import load
    from services.belief_management.adapter import BeliefManagementService

    svc = BeliefManagementService(load(data_dir=tmp_path, scenario="sally_anne"))
    svc.setup(FakeBus("belief_management"))
    client = FakeBus("client", network=svc.bus.network)
    (r,) = client.get("db/agents")
    assert r.ok and "sally" not in r.message.agents  # nothing recorded yet
    (r,) = client.get("db/model/nobody")
    assert not r.ok and "unknown agent 'nobody'" in r.error
    (r,) = client.get("db/model/robot?at=yesterday")
    assert not r.ok and "not a time" in r.error
    (r,) = client.get("db/frobnicate")
    assert not r.ok and "unknown query" in r.error
    svc.terminate()


OLD_LAYOUT = """
CREATE TABLE facts (id INTEGER PRIMARY KEY, model TEXT NOT NULL, subject TEXT NOT NULL, predicate TEXT NOT NULL,
    value TEXT NOT NULL, observability TEXT NOT NULL, confidence REAL NOT NULL, since REAL NOT NULL, until REAL);
CREATE TABLE agents (agent TEXT PRIMARY KEY, present INTEGER NOT NULL DEFAULT 1);
CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
INSERT INTO facts (model, subject, predicate, value, observability, confidence, since, until) VALUES
    ('robot', 'cookie_box', 'capacity', '1', 'partially_observable', 1.0, 0.5, 4.0),
    ('robot', 'cookie_box', 'capacity', '0', 'partially_observable', 1.0, 4.0, NULL),
    ('max', 'cookie_box', 'isOn', '"dining_table"', 'fully_observable', 1.0, 1.5, NULL);
INSERT INTO agents VALUES ('robot', 1), ('max', 0), ('bob', 1);
INSERT INTO meta VALUES ('stamp', '6.0');
"""


def test_a_file_of_the_old_layout_is_migrated_keeping_every_row(tmp_path):
    from services.belief_management.database import SCHEMA_VERSION

    path = tmp_path / "old.sqlite"
    con = sqlite3.connect(path)
    con.executescript(OLD_LAYOUT)
    con.close()
    with FactDatabase(path) as db:
        assert db.conn.execute("PRAGMA user_version").fetchone()[0] == SCHEMA_VERSION == 3
        assert [(f.value, f.since, f.until) for f in db.history("robot", "cookie_box", "capacity")] == [
            (1, 0.5, 4.0), (0, 4.0, None)]
        assert db.presence() == {"robot": True, "max": False, "bob": True}
        assert db.first_seen() == {"robot": 0.5, "max": 1.5}  # bob had no facts: not initialised yet
        assert db.start_stamp() == 0.5 and db.last_stamp() == 6.0
        db.apply([], 7.0, first_seen={"bob": 7.0})
    with FactDatabase(path) as db:  # opening again changes nothing
        assert db.first_seen() == {"robot": 0.5, "max": 1.5, "bob": 7.0}


def test_a_new_file_has_the_current_layout_and_a_newer_one_is_refused(tmp_path):
    with FactDatabase(tmp_path / "new.sqlite") as db:
        assert db.conn.execute("PRAGMA user_version").fetchone()[0] == 3
        db.apply([], 0.0, present={"max": True}, first_seen={"max": 0.0}, meta={"start": "0.0"})
        assert db.first_seen() == {"max": 0.0} and db.start_stamp() == 0.0
    con = sqlite3.connect(tmp_path / "future.sqlite")
    con.execute("PRAGMA user_version = 9")
    con.close()
    with pytest.raises(SelectorError, match="layout version 9, newer"):
        FactDatabase(tmp_path / "future.sqlite")


def test_a_broken_file_is_kept_aside_named_and_replaced_by_an_empty_database(tmp_path, caplog):
    """Not SQLite, a damaged page, a fact row that is not JSON: each is kept as
    NAME.broken.N.sqlite (byte for byte), an ERROR names the file, the problem and where it went,
    and an empty Database works in its place (before, belief management refused to start)."""
    junk = tmp_path / "beliefs.sqlite"
    junk.write_bytes(b"this is not a database" * 100)
    with caplog.at_level("ERROR", logger="hri.persist"), FactDatabase(junk) as db:
        kept = tmp_path / "beliefs.broken.1.sqlite"
        assert kept.read_bytes() == b"this is not a database" * 100
        assert [k for k, _ in db.broken] == [kept] and "not a usable SQLite file" in db.broken[0][1]
        assert any(str(junk) in r.getMessage() and str(kept) in r.getMessage() for r in caplog.records)
        db.apply([("sally", ("ball", "isIn"), fact("ball", "isIn", "box"))], 1.0)
        assert [f.value for f in db.current("sally")] == ["box"]
        db.conn.execute("UPDATE facts SET value='{not json'")  # a row damaged on disk
        assert db.load() == {} and db.current("sally") == []
        assert db.broken[-1][0] == tmp_path / "beliefs.broken.2.sqlite" and "cannot be read" in db.broken[-1][1]
    with FactDatabase(tmp_path / "beliefs.broken.2.sqlite") as old:  # kept as it was
        assert old.conn.execute("SELECT value FROM facts").fetchall() == [("{not json",)]
    damaged = tmp_path / "damaged.sqlite"
    with FactDatabase(damaged) as db:
        db.apply([("sally", (f"o{i}", "isIn"), fact(f"o{i}", "isIn", "x" * 200)) for i in range(400)], 1.0)
        db.conn.execute("PRAGMA wal_checkpoint(TRUNCATE)")
    data = bytearray(damaged.read_bytes())
    assert len(data) > 8 * 4096
    data[3 * 4096:6 * 4096] = b"\xff" * (3 * 4096)  # pages of the table and its indexes overwritten
    damaged.write_bytes(bytes(data))
    with FactDatabase(damaged) as db:
        assert db.broken and db.broken[0][0] == tmp_path / "damaged.broken.1.sqlite"
        assert db.load() == {} and db.conn.execute("PRAGMA quick_check").fetchone()[0] == "ok"
