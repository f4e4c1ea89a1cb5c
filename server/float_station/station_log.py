"""The station's own log, on disk: what the station decided and said ("# station: …" lines: the
automatic download, a GO forced, float-sim restarted, a download resumed), beside the journal of
serial lines. A page opened later shows it with the journal as the event log so far (GET
/api/v1/history).

Its own SQLite connection to the station's database file (WAL), like profiles/store.py. A note is a
few a minute at most, so each is committed as it is written.
"""

from __future__ import annotations

import logging
import sqlite3
import threading
from pathlib import Path
from typing import Any

from .db_file import open_db

SCHEMA = """
CREATE TABLE IF NOT EXISTS station_log (
  id INTEGER PRIMARY KEY,
  ts REAL NOT NULL,            -- unix seconds the station said it
  text TEXT NOT NULL           -- the line as the event log shows it ("# station: ...")
);
CREATE INDEX IF NOT EXISTS station_log_ts ON station_log(ts);
"""

log = logging.getLogger(__name__)

MAX_TEXT = 2000  # a note is a sentence; a longer one is cut, never refused


class StationLog:
    def __init__(self, db_path: Path) -> None:
        self._lock = threading.Lock()
        self._db = open_db(db_path, SCHEMA, fast_writes=True)  # as the journal: no fsync per note on the loop

    def close(self) -> None:
        with self._lock:
            self._db.close()

    def write(self, ts: float, text: str) -> None:
        """Keeps a note; a disk that refuses it costs the note's history, never the event itself."""
        try:
            with self._lock:
                self._db.execute("INSERT INTO station_log (ts, text) VALUES (?, ?)", (ts, text[:MAX_TEXT]))
        except sqlite3.Error:
            log.exception("station log: could not keep %r", text[:200])

    def tail(self, limit: int) -> list[dict[str, Any]]:
        """The last ``limit`` notes, oldest first."""
        with self._lock:
            rows = self._db.execute(
                "SELECT id, ts, text FROM station_log ORDER BY id DESC LIMIT ?", (limit,)
            ).fetchall()
        return [dict(r) for r in reversed(rows)]
