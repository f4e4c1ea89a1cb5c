"""The float's whole flash log, fetched over the radio (LOG_FETCH), kept with the stored mission it
belongs to: every row of that mission, the 1-Hz samples included, which the fit needs and a mission's
download (LISTENING: the judge packets) leaves out.

Its own SQLite connection to the station's database file (WAL lets the connections write side by side),
like profiles/store.py. Rows are written as they arrive, so a fetch cut short (a radio drop, a killed
station) keeps what came and the next one resumes from the highest seq held.
"""

from __future__ import annotations

import json
import threading
import time
from pathlib import Path
from typing import Any

from .db_file import open_db

SCHEMA = """
CREATE TABLE IF NOT EXISTS flash_logs (
  mission_id INTEGER PRIMARY KEY,  -- the stored mission (missions.id) the rows belong to
  end_seq INTEGER,                 -- the next mission's pre-descent row (NULL: none seen)
  first_seq INTEGER NOT NULL,      -- where the fetch started (the mission's first record)
  last_seq INTEGER NOT NULL,       -- the highest seq the float sent (of this mission or a later one)
  total_records INTEGER,           -- the float's DATA_TOTAL for the whole fetch (NULL: not yet told)
  complete INTEGER NOT NULL,       -- STOP_DATA came: nothing of the mission is missing
  updated_at REAL NOT NULL
);
CREATE TABLE IF NOT EXISTS flash_log_rows (
  mission_id INTEGER NOT NULL,
  seq INTEGER NOT NULL,
  ts REAL NOT NULL,               -- when the station received it
  raw TEXT NOT NULL,              -- the JSON packet as received
  PRIMARY KEY (mission_id, seq)
);
"""


class FlashLogStore:
    def __init__(self, db_path: Path) -> None:
        self._lock = threading.Lock()
        self._db = open_db(db_path, SCHEMA)

    def close(self) -> None:
        with self._lock:
            self._db.close()

    def begin(self, mission_id: int, first_seq: int) -> None:
        with self._lock:
            self._db.execute(
                "INSERT INTO flash_logs (mission_id, first_seq, last_seq, complete, updated_at)"
                " VALUES (?, ?, ?, 0, ?)"
                " ON CONFLICT(mission_id) DO UPDATE SET updated_at = excluded.updated_at",
                (mission_id, first_seq, first_seq - 1, time.time()),
            )

    def add(self, mission_id: int, seq: int, ts: float, raw: str) -> bool:
        """Keeps one row; False when that seq is held already (a retried frame, a resumed fetch)."""
        with self._lock:
            cur = self._db.execute(
                "INSERT OR IGNORE INTO flash_log_rows (mission_id, seq, ts, raw) VALUES (?, ?, ?, ?)",
                (mission_id, seq, ts, raw),
            )
            return cur.rowcount == 1

    def update(self, mission_id: int, **values: Any) -> None:
        cols = {k: v for k, v in values.items() if k in ("last_seq", "end_seq", "total_records", "complete")}
        if not cols:
            return
        sets = ", ".join(f"{k} = ?" for k in cols)
        with self._lock:
            self._db.execute(
                f"UPDATE flash_logs SET {sets}, updated_at = ? WHERE mission_id = ?",  # noqa: S608 (names fixed above)
                (*cols.values(), time.time(), mission_id),
            )

    def summary(self, mission_id: int) -> dict[str, Any] | None:
        with self._lock:
            row = self._db.execute("SELECT * FROM flash_logs WHERE mission_id = ?", (mission_id,)).fetchone()
            if row is None:
                return None
            n = self._db.execute(
                "SELECT COUNT(*) AS n, MAX(seq) AS top FROM flash_log_rows WHERE mission_id = ?",
                (mission_id,),
            ).fetchone()
        return {
            "mission_id": mission_id,
            "end_seq": row["end_seq"],
            "first_seq": row["first_seq"],
            "last_seq": row["last_seq"],
            "rows": int(n["n"]),
            "top_seq": n["top"],
            "total_records": row["total_records"],
            "complete": bool(row["complete"]),
            "updated_at": row["updated_at"],
        }

    def rows(self, mission_id: int) -> list[dict[str, Any]]:
        """The rows held, in seq order, as the packets the float sent."""
        with self._lock:
            raws = [
                r["raw"]
                for r in self._db.execute(
                    "SELECT raw FROM flash_log_rows WHERE mission_id = ? ORDER BY seq", (mission_id,)
                )
            ]
        out = []
        for raw in raws:
            try:
                obj = json.loads(raw)
            except ValueError:
                continue
            if isinstance(obj, dict):
                out.append(obj)
        return out
