"""SQLite on disk (WAL): the journal of every serial line, and the missions downloaded with LISTENING.

Used from the event loop and from FastAPI's threadpool (the sync routes in api/missions.py) alike:
one write connection, so every write holds one lock (an SQLite transaction is per connection, and two
threads interleaving BEGINs fail with "cannot start a transaction within a transaction"); reads run on
a connection of their thread's own without that lock (WAL), so a watcher's long read never makes the
event loop wait to journal a line. Journal
lines are buffered and committed in small batches (a
few per second) so a burst of serial lines never waits on the disk; ``flush()`` runs on shutdown.
The records of a download in progress are the exception: each is committed as it arrives (the "held"
download), so a station killed mid-download resumes from them.

Over 400 lines: one schema and the one connection that writes it; the journal, missions, held
download and verdicts are transactions over the same tables (a split would share the lock anyway).
"""

from __future__ import annotations

import hashlib
import json
import math
import sqlite3
import threading
import time
from collections.abc import Callable
from functools import wraps
from pathlib import Path
from typing import Any, TypeVar

from . import record_shape
from .db_file import open_db
from .protocol import current_phase, finite_or_none
from .utc import record_utc_ms

F = TypeVar("F")


def _locked(method: Callable[..., F]) -> Callable[..., F]:
    @wraps(method)
    def run(self: Store, *args: Any, **kwargs: Any) -> F:
        with self._lock:
            return method(self, *args, **kwargs)

    return run


def _reading(method: Callable[..., F]) -> Callable[..., F]:
    """A read: journal lines still buffered are committed first (briefly under the lock), then the
    query runs on this thread's own read connection without the lock (WAL: readers never wait for the
    writer), so a watcher's long read never holds up the event loop's journal and held records."""

    @wraps(method)
    def run(self: Store, *args: Any, **kwargs: Any) -> F:
        if self._pending:
            self.flush()
        return method(self, *args, **kwargs)

    return run


SCHEMA = """
CREATE TABLE IF NOT EXISTS journal (
  id INTEGER PRIMARY KEY,
  ts REAL NOT NULL,            -- unix seconds when the line was received or written
  direction TEXT NOT NULL CHECK (direction IN ('rx', 'tx')),
  text TEXT NOT NULL,
  note TEXT                    -- why the station rejected the line (a NaN, a value out of range), if it did
);
CREATE TABLE IF NOT EXISTS missions (
  id INTEGER PRIMARY KEY,
  started_at REAL NOT NULL,    -- LISTENING accepted (first packet)
  stored_at REAL NOT NULL,
  complete INTEGER NOT NULL,   -- 1 when STOP_DATA closed the download
  record_count INTEGER NOT NULL,
  byte_count INTEGER NOT NULL,
  company_number TEXT,
  predescent_json TEXT,        -- the pre-descent record from the replay (the flash log's first row)
  predescent_live_json TEXT,   -- the pre-descent packet as sent live at GO, if the station saw it
  predescent_live_at REAL,     -- station clock (UTC) when that live packet arrived
  content_sha256 TEXT NOT NULL,
  port TEXT,
  simulated INTEGER            -- 1: flown by the embedded float-sim (a rehearsal); NULL: not recorded
);
CREATE TABLE IF NOT EXISTS records (
  mission_id INTEGER NOT NULL REFERENCES missions(id),
  seq INTEGER NOT NULL,        -- order of arrival in the download
  received_at REAL NOT NULL,
  raw TEXT NOT NULL,           -- the JSON line exactly as received
  PRIMARY KEY (mission_id, seq)
);
CREATE INDEX IF NOT EXISTS missions_sha ON missions(content_sha256);
CREATE INDEX IF NOT EXISTS journal_ts ON journal(ts);  -- a replay reads its session by time
-- The download in progress, written record by record as the replay arrives, so that a station killed
-- mid-download (kill -9, power cut) resumes from what it already held. At most one; it becomes a
-- mission (moved in one transaction) when STOP_DATA completes it.
CREATE TABLE IF NOT EXISTS held_download (
  id INTEGER PRIMARY KEY CHECK (id = 1),
  started_at REAL NOT NULL     -- the first LISTENING of this download
);
-- The MATE verdict of each mission, computed once when the mission is stored (verdicts.py) and again
-- only when the judge changes (another ``judge`` key: other rules or another mate.py). A database from
-- before this table gets it filled lazily, mission by mission, as verdicts are asked for.
CREATE TABLE IF NOT EXISTS verdicts (
  mission_id INTEGER PRIMARY KEY REFERENCES missions(id),
  judge TEXT NOT NULL,         -- which rules and which mate.py computed it
  pass INTEGER NOT NULL,
  verdict_json TEXT NOT NULL
);
CREATE TABLE IF NOT EXISTS held_records (
  pos INTEGER PRIMARY KEY,     -- order of arrival
  received_at REAL NOT NULL,
  raw TEXT NOT NULL
);
-- POWER_TEST runs (power.py): DOC-004's figures as the float reported them.
CREATE TABLE IF NOT EXISTS power_runs (
  id INTEGER PRIMARY KEY,
  started_at REAL NOT NULL,
  ended_at REAL NOT NULL,
  result TEXT NOT NULL,        -- done | aborted
  cause TEXT,                  -- why it was aborted
  config_hash TEXT,            -- the float profile it flew (STATUS CFG), if known
  setup TEXT NOT NULL,         -- JSON: wait_s, stroke_u, speed_hz, u
  modes TEXT NOT NULL          -- JSON: mode -> mean_a, peak_a, mean_v, min_v, samples, dur_s
);
"""


class Store:
    def __init__(self, path: Path) -> None:
        self.path = path
        self._lock = threading.RLock()
        self._db = open_db(path, SCHEMA, fast_writes=True, timeout_s=5.0)
        columns = {r["name"] for r in self._db.execute("PRAGMA table_info(journal)")}
        if "note" not in columns:  # a database from before notes
            self._db.execute("ALTER TABLE journal ADD COLUMN note TEXT")
        if "simulated" not in {r["name"] for r in self._db.execute("PRAGMA table_info(missions)")}:
            self._db.execute("ALTER TABLE missions ADD COLUMN simulated INTEGER")  # from before kinds
        self._pending: list[tuple[float, str, str, str | None]] = []
        self._readers = threading.local()  # one read connection per thread (_reading)

    def _rdb(self) -> sqlite3.Connection:
        db = getattr(self._readers, "db", None)
        if db is None:
            db = sqlite3.connect(self.path, isolation_level=None, check_same_thread=True)
            db.row_factory = sqlite3.Row
            self._readers.db = db
        return db

    @_locked
    def close(self) -> None:
        self.flush()
        self._db.close()

    # ---- journal ----------------------------------------------------------------------------------

    @_locked
    def journal(self, ts: float, direction: str, text: str, note: str | None = None) -> None:
        self._pending.append((ts, direction, text, note))

    @_locked
    def flush(self) -> None:
        if not self._pending:
            return
        rows, self._pending = self._pending, []
        try:
            with self._tx():
                self._db.executemany(
                    "INSERT INTO journal (ts, direction, text, note) VALUES (?, ?, ?, ?)", rows
                )
        except BaseException:
            self._pending[:0] = rows  # not written: kept, in order, for the next flush
            raise

    @_reading
    def journal_lines(self, after_id: int = 0, limit: int = 200) -> list[dict[str, Any]]:
        self.flush()
        cur = self._rdb().execute(
            "SELECT id, ts, direction, text, note FROM journal WHERE id > ? ORDER BY id LIMIT ?",
            (after_id, limit),
        )
        out = []
        for r in cur:
            row = dict(r)
            if row["note"] is None:
                del row["note"]
            out.append(row)
        return out

    @_reading
    def journal_tail(self, limit: int, chatter: tuple[str, ...], status_mark: str) -> list[dict[str, Any]]:
        """The last ``limit`` lines that are not chatter (the texts given, STATUS polls and ESPB's
        STATUS replies, which contain ``status_mark``), oldest first: the event log so far."""
        self.flush()
        marks = ",".join("?" * len(chatter))
        cur = self._rdb().execute(
            "SELECT id, ts, direction, text FROM journal WHERE text NOT IN (" + marks + ")"
            " AND NOT (direction = 'tx' AND text = 'STATUS') AND instr(text, ?) = 0"
            " ORDER BY id DESC LIMIT ?",
            (*chatter, status_mark, limit),
        )
        return [dict(r) for r in reversed(cur.fetchall())]

    @_reading
    def journal_span(self, start: float, end: float, limit: int) -> list[dict[str, Any]]:
        """The lines journaled between two times (a replay's session), oldest first."""
        self.flush()
        cur = self._rdb().execute(
            "SELECT id, ts, direction, text FROM journal WHERE ts >= ? AND ts <= ? ORDER BY id LIMIT ?",
            (start, end, limit),
        )
        return [dict(r) for r in cur]

    @_reading
    def journal_span_key(self, start: float, end: float) -> tuple[int, int]:
        """(lines, last id) of a span, cheaply: what a cached replay of it is keyed on."""
        self.flush()
        row = (
            self._rdb()
            .execute(
                # On the ts index alone (ORDER BY id made SQLite walk the whole journal by id).
                "SELECT count(*), coalesce(max(id), 0) FROM journal WHERE ts >= ? AND ts <= ?",
                (start, end),
            )
            .fetchone()
        )
        return int(row[0]), int(row[1])

    @_reading
    def last_sent(self, text: str, before: float) -> float | None:
        """When the station last wrote exactly this line before a time (the GO of a mission)."""
        self.flush()
        row = (
            self._rdb()
            .execute(
                "SELECT MAX(ts) FROM journal WHERE direction = 'tx' AND text = ? AND ts <= ?", (text, before)
            )
            .fetchone()
        )
        return None if row is None or row[0] is None else float(row[0])

    # ---- missions ---------------------------------------------------------------------------------

    @_locked
    def add_mission(
        self,
        *,
        started_at: float,
        complete: bool,
        records: list[tuple[float, str]],
        predescent: str | None,
        predescent_live: str | None,
        predescent_live_at: float | None,
        port: str | None,
        release_held: bool = False,
        simulated: bool | None = None,
    ) -> tuple[int, bool]:
        """Store one download; returns (mission id, duplicate). A download identical to an already
        stored one (same records, equally complete) is not stored twice. ``release_held`` drops the
        held download in the same transaction (its records are now the mission's)."""
        sha = hashlib.sha256("\n".join(raw for _, raw in records).encode()).hexdigest()
        row = self._db.execute(
            "SELECT id FROM missions WHERE content_sha256 = ? AND complete = ?", (sha, int(complete))
        ).fetchone()
        if row is not None:
            if release_held:
                self.release_held()
            return int(row["id"]), True
        company = None
        for _, raw in records:
            company = _company(raw)
            if company:
                break
        with self._tx():
            if release_held:
                self._release_held()
            cur = self._db.execute(
                "INSERT INTO missions (started_at, stored_at, complete, record_count, byte_count,"
                " company_number, predescent_json, predescent_live_json, predescent_live_at, content_sha256,"
                " port, simulated)"
                " VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
                (
                    started_at,
                    time.time(),
                    int(complete),
                    len(records),
                    sum(len(raw) + 1 for _, raw in records),
                    company,
                    predescent,
                    predescent_live,
                    predescent_live_at,
                    sha,
                    port,
                    None if simulated is None else int(simulated),
                ),
            )
            mission_id = int(cur.lastrowid or 0)
            self._db.executemany(
                "INSERT INTO records (mission_id, seq, received_at, raw) VALUES (?, ?, ?, ?)",
                [(mission_id, i, ts, raw) for i, (ts, raw) in enumerate(records)],
            )
        return mission_id, False

    # ---- the download in progress -----------------------------------------------------------------

    @_locked
    def hold_begin(self, started_at: float) -> None:
        """A new download starts: no record held yet (the caller stored any older held ones)."""
        with self._tx():
            self._release_held()
            self._db.execute("INSERT INTO held_download (id, started_at) VALUES (1, ?)", (started_at,))

    @_locked
    def hold_record(self, received_at: float, raw: str) -> None:
        """One replayed record, committed at once with the journal lines before it: it survives the
        station being killed (WAL: a committed transaction outlives the process)."""
        rows, self._pending = self._pending, []
        try:
            with self._tx():
                self._db.executemany(
                    "INSERT INTO journal (ts, direction, text, note) VALUES (?, ?, ?, ?)", rows
                )
                self._db.execute(
                    "INSERT INTO held_records (received_at, raw) VALUES (?, ?)", (received_at, raw)
                )
        except BaseException:
            self._pending[:0] = rows
            raise

    @_locked
    def held(self) -> tuple[float, list[tuple[float, str]]] | None:
        """The download a killed or stopped station left unfinished: (started_at, records)."""
        row = self._db.execute("SELECT started_at FROM held_download WHERE id = 1").fetchone()
        if row is None:
            return None
        cur = self._db.execute("SELECT received_at, raw FROM held_records ORDER BY pos")
        return float(row["started_at"]), [(float(r["received_at"]), str(r["raw"])) for r in cur]

    @_locked
    def held_summary(self) -> dict[str, Any] | None:
        """The held download in brief: records, highest record seq and when it started (None: none)."""
        row = self._db.execute("SELECT started_at FROM held_download WHERE id = 1").fetchone()
        if row is None:
            return None
        count, last_seq = self._db.execute(
            "SELECT count(*), max(CASE WHEN json_valid(raw) AND json_type(raw, '$.seq') = 'integer'"
            " THEN json_extract(raw, '$.seq') END) FROM held_records"
        ).fetchone()
        if not count:
            return None
        return {"records": int(count), "last_seq": last_seq, "started_at": float(row["started_at"])}

    @_locked
    def release_held(self) -> None:
        with self._tx():
            self._release_held()

    def _release_held(self) -> None:
        self._db.execute("DELETE FROM held_records")
        self._db.execute("DELETE FROM held_download")

    # ---- verdicts ---------------------------------------------------------------------------------

    @_reading
    def verdict(self, mission_id: int, judge: str) -> dict[str, Any] | None:
        """The stored verdict of a mission if ``judge`` computed it (None: not stored, or stale)."""
        row = (
            self._rdb()
            .execute(
                "SELECT verdict_json FROM verdicts WHERE mission_id = ? AND judge = ?", (mission_id, judge)
            )
            .fetchone()
        )
        if row is None:
            return None
        try:  # a damaged verdict is computed again, never raised
            verdict = json.loads(row[0])
        except (ValueError, RecursionError, TypeError):
            return None
        ok = isinstance(verdict, dict) and isinstance(verdict.get("pass"), bool)
        return dict(verdict) if ok else None

    @_reading
    def verdict_passes(self, judge: str) -> dict[int, bool]:
        """Pass/fail of every mission whose verdict ``judge`` computed and stored."""
        cur = self._rdb().execute("SELECT mission_id, pass FROM verdicts WHERE judge = ?", (judge,))
        return {int(r[0]): bool(r[1]) for r in cur}

    @_locked
    def save_verdict(self, mission_id: int, judge: str, verdict: dict[str, Any]) -> None:
        with self._tx():
            self._db.execute(
                "INSERT OR REPLACE INTO verdicts (mission_id, judge, pass, verdict_json) VALUES (?, ?, ?, ?)",
                (mission_id, judge, int(bool(verdict["pass"])), json.dumps(finite_or_none(verdict))),
            )

    @_reading
    def missions(self) -> list[dict[str, Any]]:
        cur = self._rdb().execute(f"SELECT *, {_HIL} FROM missions ORDER BY id")
        return [_mission_row(r) for r in cur]

    @_reading
    def mission(self, mission_id: int) -> dict[str, Any] | None:
        row = self._rdb().execute(f"SELECT *, {_HIL} FROM missions WHERE id = ?", (mission_id,)).fetchone()
        return None if row is None else _mission_row(row)

    @_reading
    def records(self, mission_id: int) -> list[dict[str, Any]]:
        return _records(self._rdb(), mission_id)

    # ---- power runs (power.py) ------------------------------------------------------------------

    @_locked
    def add_power_run(
        self,
        *,
        started_at: float,
        ended_at: float,
        result: str,
        cause: str | None,
        config_hash: str | None,
        setup: str,
        modes: str,
    ) -> int:
        with self._tx():
            cur = self._db.execute(
                "INSERT INTO power_runs (started_at, ended_at, result, cause, config_hash, setup, modes)"
                " VALUES (?, ?, ?, ?, ?, ?, ?)",
                (started_at, ended_at, result, cause, config_hash, setup, modes),
            )
        return int(cur.lastrowid or 0)

    @_reading
    def power_run(self, run_id: int) -> dict[str, Any] | None:
        row = self._rdb().execute("SELECT * FROM power_runs WHERE id = ?", (run_id,)).fetchone()
        return None if row is None else dict(row)

    @_reading
    def power_runs(self, limit: int = 20, done_only: bool = False) -> list[dict[str, Any]]:
        """The latest runs (only those that completed), newest first."""
        where = "WHERE result = 'done' " if done_only else ""
        cur = self._rdb().execute(f"SELECT * FROM power_runs {where}ORDER BY id DESC LIMIT ?", (limit,))
        return [dict(r) for r in cur]

    def _tx(self) -> sqlite3.Connection:
        # isolation_level=None: the connection context manager would not BEGIN; do it explicitly.
        return _Tx(self._db)  # type: ignore[return-value]


class _Tx:
    def __init__(self, db: sqlite3.Connection) -> None:
        self._db = db

    def __enter__(self) -> sqlite3.Connection:
        self._db.execute("BEGIN")
        return self._db

    def __exit__(self, exc_type: object, exc: object, tb: object) -> None:
        self._db.execute("ROLLBACK" if exc_type else "COMMIT")


def read_records(path: str, mission_id: int) -> list[dict[str, Any]]:
    """A mission's records as ``Store.records`` reads them, from another process (heavy.py's workers):
    a read-only connection of its own, so the rows never cross into the station's process."""
    db = sqlite3.connect(f"file:{path}?mode=ro", uri=True)
    try:
        db.row_factory = sqlite3.Row
        return _records(db, mission_id)
    finally:
        db.close()


def _records(db: sqlite3.Connection, mission_id: int) -> list[dict[str, Any]]:
    cur = db.execute(
        "SELECT seq, received_at, raw FROM records WHERE mission_id = ? ORDER BY seq", (mission_id,)
    )
    out = []
    for r in cur:
        packet, marked = _read(r["raw"])
        if packet is None:
            continue  # not a JSON object at all: nothing of it can be shown (its raw line is journaled)
        rec = {"seq": r["seq"], "received_at": _finite(r["received_at"]), "packet": packet}
        rec["raw"] = r["raw"] if marked is None else r["raw"][:200]
        if marked is not None:
            rec["unreadable"] = marked  # a row stored before records had a shape: what was left out
        out.append(rec)
    row = db.execute("SELECT predescent_live_json FROM missions WHERE id = ?", (mission_id,)).fetchone()
    live = _packet(row[0]) if row is not None else None
    for rec, utc in zip(out, record_utc_ms([r["packet"] for r in out], live), strict=True):
        rec["utc_ms"] = utc  # the packet's own, or derived from the pre-descent packet's (utc.py)
    return out


def _company(raw: str) -> str | None:
    packet = _packet(raw)
    value = packet.get("company_number") if packet else None
    return str(value) if value else None


def _packet(raw: str | None) -> dict[str, Any] | None:
    return _read(raw)[0]


def _read(raw: str | None) -> tuple[dict[str, Any] | None, str | None]:
    """A stored JSON line as a flat packet (record_shape.read: whatever the row holds, never raised),
    with any value an older station let through (NaN, Infinity, 1e999, out of range) read as missing
    (None): one bad value never costs the mission. An older firmware's phase label (hold_2_5m) reads
    as today's (hold_deep). Second: why the row is marked (fields left out), or None."""
    flat, marked = record_shape.read(raw)
    if flat is None:
        return None, marked
    return current_phase(finite_or_none(flat)), marked


def _finite(value: Any) -> float:
    """A stored time as a finite number (0.0 for a damaged one: the row is still shown)."""
    return float(value) if isinstance(value, int | float) and math.isfinite(value) else 0.0


# A mission flown in HIL mode (the float's SIM_ON): its records carry "hil": 1, their depths are
# simulated. Read from the stored records themselves, so it holds for every mission ever stored.
_HIL = (
    "EXISTS (SELECT 1 FROM records WHERE records.mission_id = missions.id"
    " AND json_valid(raw) AND json_extract(raw, '$.hil') = 1) AS hil"
)


def _mission_row(r: sqlite3.Row) -> dict[str, Any]:
    d = dict(r)
    d["complete"] = bool(d["complete"])
    d["hil"] = bool(d["hil"])
    d["simulated"] = None if d.get("simulated") is None else bool(d["simulated"])
    for key in ("predescent", "predescent_live"):
        d[key] = _packet(d.pop(f"{key}_json"))
    d.pop("content_sha256")
    for key, value in d.items():  # REAL columns: SQLite may hand back an infinity written earlier
        if isinstance(value, float) and not math.isfinite(value):
            d[key] = None
    return d
