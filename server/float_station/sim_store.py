"""What the embedded float-sim did, kept beside the station's own tables and never mixed with the
float's data: every drill injected from the Simulator panel (who, what, float-sim's answer) and the
ground truth float-sim streamed (true depths of the float, one run per accepted GO).

Its own SQLite connection to the station's database file (WAL lets the two write side by side); truth
samples are buffered and committed in batches like the journal.
"""

from __future__ import annotations

import json
import threading
from pathlib import Path
from typing import Any

from .db_file import open_db

FLUSH_EVERY = 20  # samples: a few seconds of a flight at most are lost to a killed station

SCHEMA = """
CREATE TABLE IF NOT EXISTS sim_drills (
  id INTEGER PRIMARY KEY,
  ts REAL NOT NULL,            -- unix seconds the drill was sent
  client TEXT,                 -- the address it came from
  command TEXT NOT NULL,       -- the control line sent to float-sim
  ok INTEGER NOT NULL,         -- float-sim accepted it
  reply_json TEXT              -- float-sim's answer (or the station's error)
);
CREATE TABLE IF NOT EXISTS truth_runs (
  id INTEGER PRIMARY KEY,
  started_at REAL NOT NULL,    -- unix seconds of the run's first sample (just after GO)
  sim_pid INTEGER NOT NULL,    -- the float-sim process (a restarted one starts over)
  go INTEGER NOT NULL          -- which accepted GO of that process
);
CREATE TABLE IF NOT EXISTS truth_samples (
  run_id INTEGER NOT NULL REFERENCES truth_runs(id),
  mission_t_s REAL NOT NULL,   -- simulated seconds since GO, the float's own time_s axis
  received_at REAL NOT NULL,
  top_m REAL NOT NULL,         -- true depth of the top of the float
  bottom_m REAL NOT NULL,
  velocity_m_s REAL,
  link_up INTEGER
);
CREATE INDEX IF NOT EXISTS truth_samples_run ON truth_samples(run_id, mission_t_s);
"""


class SimStore:
    def __init__(self, path: Path) -> None:
        self._lock = threading.Lock()
        self._db = open_db(path, SCHEMA, fast_writes=True)
        self._pending: list[tuple[Any, ...]] = []

    def close(self) -> None:
        with self._lock:
            self._flush()
            self._db.close()

    # ---- drills -------------------------------------------------------------------------------------

    def add_drill(self, ts: float, client: str | None, command: str, ok: bool, reply: dict[str, Any]) -> int:
        with self._lock:
            cur = self._db.execute(
                "INSERT INTO sim_drills (ts, client, command, ok, reply_json) VALUES (?, ?, ?, ?, ?)",
                (ts, client, command, int(ok), json.dumps(reply, allow_nan=False)),
            )
            return int(cur.lastrowid or 0)

    def drills(
        self, after_id: int = 0, limit: int = 200, since: float | None = None, until: float | None = None
    ) -> list[dict[str, Any]]:
        sql = "SELECT * FROM sim_drills WHERE id > ?"
        args: list[Any] = [after_id]
        if since is not None:
            sql += " AND ts >= ?"
            args.append(since)
        if until is not None:
            sql += " AND ts <= ?"
            args.append(until)
        with self._lock:
            rows = self._db.execute(sql + " ORDER BY id LIMIT ?", (*args, limit)).fetchall()
        out = []
        for r in rows:
            d = dict(r)
            d["ok"] = bool(d["ok"])
            d["reply"] = json.loads(d.pop("reply_json") or "null")
            out.append(d)
        return out

    # ---- ground truth -------------------------------------------------------------------------------

    def begin_run(self, started_at: float, sim_pid: int, go: int) -> int:
        with self._lock:
            self._flush()
            cur = self._db.execute(
                "INSERT INTO truth_runs (started_at, sim_pid, go) VALUES (?, ?, ?)", (started_at, sim_pid, go)
            )
            return int(cur.lastrowid or 0)

    def add_sample(
        self,
        run_id: int,
        mission_t_s: float,
        received_at: float,
        top_m: float,
        bottom_m: float,
        velocity_m_s: float | None,
        link_up: bool | None,
    ) -> None:
        with self._lock:
            self._pending.append((run_id, mission_t_s, received_at, top_m, bottom_m, velocity_m_s, link_up))
            if len(self._pending) >= FLUSH_EVERY:
                self._flush()

    def flush(self) -> None:
        with self._lock:
            self._flush()

    def _flush(self) -> None:
        if not self._pending:
            return
        rows, self._pending = self._pending, []
        try:
            self._db.execute("BEGIN")
            self._db.executemany(
                "INSERT INTO truth_samples (run_id, mission_t_s, received_at, top_m, bottom_m,"
                " velocity_m_s, link_up) VALUES (?, ?, ?, ?, ?, ?, ?)",
                rows,
            )
            self._db.execute("COMMIT")
        except BaseException:
            self._db.execute("ROLLBACK")
            self._pending[:0] = rows  # kept, in order, for the next flush
            raise

    def runs(self) -> list[dict[str, Any]]:
        """Every truth run with its time span (wall clock and mission time)."""
        with self._lock:
            self._flush()
            rows = self._db.execute(
                "SELECT r.id, r.started_at, r.sim_pid, r.go, MAX(s.received_at) AS last_at,"
                " MAX(s.mission_t_s) AS last_t_s, COUNT(s.run_id) AS samples"
                " FROM truth_runs r LEFT JOIN truth_samples s ON s.run_id = r.id GROUP BY r.id ORDER BY r.id"
            ).fetchall()
        return [dict(r) for r in rows]

    def samples(self, run_id: int) -> list[dict[str, Any]]:
        with self._lock:
            self._flush()
            rows = self._db.execute(
                "SELECT mission_t_s, top_m, bottom_m FROM truth_samples WHERE run_id = ?"
                " ORDER BY mission_t_s",
                (run_id,),
            ).fetchall()
        return [dict(r) for r in rows]
