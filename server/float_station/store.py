"""SQLite on disk (WAL): the journal of every serial line, and the missions downloaded with LISTENING.

Used from the event loop thread only. Journal lines are buffered and committed in small batches (a
few per second) so a burst of serial lines never waits on the disk; ``flush()`` runs on shutdown.
"""

from __future__ import annotations

import hashlib
import json
import sqlite3
import time
from pathlib import Path
from typing import Any

SCHEMA = """
CREATE TABLE IF NOT EXISTS journal (
  id INTEGER PRIMARY KEY,
  ts REAL NOT NULL,            -- unix seconds when the line was received or written
  direction TEXT NOT NULL CHECK (direction IN ('rx', 'tx')),
  text TEXT NOT NULL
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
  port TEXT
);
CREATE TABLE IF NOT EXISTS records (
  mission_id INTEGER NOT NULL REFERENCES missions(id),
  seq INTEGER NOT NULL,        -- order of arrival in the download
  received_at REAL NOT NULL,
  raw TEXT NOT NULL,           -- the JSON line exactly as received
  PRIMARY KEY (mission_id, seq)
);
CREATE INDEX IF NOT EXISTS missions_sha ON missions(content_sha256);
"""


class Store:
    def __init__(self, path: Path) -> None:
        self.path = path
        path.parent.mkdir(parents=True, exist_ok=True)
        self._db = sqlite3.connect(path, check_same_thread=False, isolation_level=None)
        self._db.row_factory = sqlite3.Row
        self._db.execute("PRAGMA journal_mode=WAL")
        self._db.execute("PRAGMA synchronous=NORMAL")
        self._db.executescript(SCHEMA)
        self._pending: list[tuple[float, str, str]] = []

    def close(self) -> None:
        self.flush()
        self._db.close()

    # ---- journal ----------------------------------------------------------------------------------

    def journal(self, ts: float, direction: str, text: str) -> None:
        self._pending.append((ts, direction, text))

    def flush(self) -> None:
        if not self._pending:
            return
        rows, self._pending = self._pending, []
        with self._tx():
            self._db.executemany("INSERT INTO journal (ts, direction, text) VALUES (?, ?, ?)", rows)

    def journal_lines(self, after_id: int = 0, limit: int = 200) -> list[dict[str, Any]]:
        self.flush()
        cur = self._db.execute(
            "SELECT id, ts, direction, text FROM journal WHERE id > ? ORDER BY id LIMIT ?", (after_id, limit)
        )
        return [dict(r) for r in cur]

    # ---- missions ---------------------------------------------------------------------------------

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
    ) -> tuple[int, bool]:
        """Store one download; returns (mission id, duplicate). A download identical to an already
        stored one (same records, equally complete) is not stored twice."""
        sha = hashlib.sha256("\n".join(raw for _, raw in records).encode()).hexdigest()
        row = self._db.execute(
            "SELECT id FROM missions WHERE content_sha256 = ? AND complete = ?", (sha, int(complete))
        ).fetchone()
        if row is not None:
            return int(row["id"]), True
        company = None
        for _, raw in records:
            company = _company(raw)
            if company:
                break
        with self._tx():
            cur = self._db.execute(
                "INSERT INTO missions (started_at, stored_at, complete, record_count, byte_count,"
                " company_number, predescent_json, predescent_live_json, predescent_live_at, content_sha256,"
                " port)"
                " VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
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
                ),
            )
            mission_id = int(cur.lastrowid or 0)
            self._db.executemany(
                "INSERT INTO records (mission_id, seq, received_at, raw) VALUES (?, ?, ?, ?)",
                [(mission_id, i, ts, raw) for i, (ts, raw) in enumerate(records)],
            )
        return mission_id, False

    def missions(self) -> list[dict[str, Any]]:
        cur = self._db.execute("SELECT * FROM missions ORDER BY id")
        return [_mission_row(r) for r in cur]

    def mission(self, mission_id: int) -> dict[str, Any] | None:
        row = self._db.execute("SELECT * FROM missions WHERE id = ?", (mission_id,)).fetchone()
        return None if row is None else _mission_row(row)

    def records(self, mission_id: int) -> list[dict[str, Any]]:
        cur = self._db.execute(
            "SELECT seq, received_at, raw FROM records WHERE mission_id = ? ORDER BY seq", (mission_id,)
        )
        out = []
        for r in cur:
            packet = json.loads(r["raw"])
            out.append({"seq": r["seq"], "received_at": r["received_at"], "packet": packet, "raw": r["raw"]})
        return out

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


def _company(raw: str) -> str | None:
    try:
        value = json.loads(raw).get("company_number")
    except (ValueError, AttributeError):
        return None
    return str(value) if value else None


def _mission_row(r: sqlite3.Row) -> dict[str, Any]:
    d = dict(r)
    d["complete"] = bool(d["complete"])
    for key in ("predescent", "predescent_live"):
        raw = d.pop(f"{key}_json")
        d[key] = json.loads(raw) if raw else None
    d.pop("content_sha256")
    return d
