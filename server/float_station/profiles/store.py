"""What the station keeps of float profiles, beside its database:

- the profile it *expects* the float to fly (the last one applied, or ``serve --float-profile FILE``):
  ``float-profile.json`` in the data directory (next to the database), written atomically (a temporary
  file renamed over it), in the file format the team keeps in its repository;
- the profile *on the float at each GO* (values, hash, how it was read), in the table
  ``go_profiles``; a stored mission carries the last one before its download began.

Its own SQLite connection to the station's database file (WAL lets the connections write side by side).
"""

from __future__ import annotations

import json
import os
import threading
import time
from pathlib import Path
from typing import Any

from ..db_file import open_db
from .document import Profile, dumps, parse
from .schema import ProfileError

EXPECTED_FILE = "float-profile.json"

SCHEMA = """
CREATE TABLE IF NOT EXISTS go_profiles (
  id INTEGER PRIMARY KEY,
  go_at REAL NOT NULL,          -- unix seconds GO was accepted
  hash TEXT,                    -- the float's profile hash (CONFIG_GET), NULL: could not be read
  profile_json TEXT,            -- {"fields": {...}, "source": ..., "experiment": ...} as CONFIG_GET said
  expected_hash TEXT,           -- the profile the station expected then (NULL: none)
  forced INTEGER NOT NULL,      -- GO was sent with force_profile despite a mismatch
  differences_json TEXT         -- the fields that differed from the expected profile
);
CREATE INDEX IF NOT EXISTS go_profiles_at ON go_profiles(go_at);
"""


class ProfileStore:
    def __init__(self, db_path: Path) -> None:
        self.dir = db_path.parent
        self.expected_path = self.dir / EXPECTED_FILE
        self._lock = threading.Lock()
        self._db = open_db(db_path, SCHEMA)

    def close(self) -> None:
        with self._lock:
            self._db.close()

    # ---- the expected profile ---------------------------------------------------------------------

    def expected(self) -> tuple[Profile | None, str | None]:
        """(the expected profile, None) or (None, why it could not be read); (None, None): none kept."""
        try:
            text = self.expected_path.read_text(encoding="utf-8")
        except FileNotFoundError:
            return None, None
        except OSError as exc:
            return None, f"{self.expected_path}: {exc}"
        try:
            return parse(text), None
        except ProfileError as exc:
            return None, f"{self.expected_path}: {exc}"

    def set_expected(self, profile: Profile) -> None:
        tmp = self.expected_path.with_suffix(".json.tmp")
        with open(tmp, "w", encoding="utf-8") as f:
            f.write(dumps(profile))
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, self.expected_path)

    # ---- the profile each GO flew -----------------------------------------------------------------

    def record_go(
        self,
        *,
        hash_: str | None,
        profile: dict[str, Any] | None,
        expected_hash: str | None,
        forced: bool,
        differences: list[dict[str, Any]],
        go_at: float | None = None,
    ) -> int:
        with self._lock:
            cur = self._db.execute(
                "INSERT INTO go_profiles (go_at, hash, profile_json, expected_hash, forced, differences_json)"
                " VALUES (?, ?, ?, ?, ?, ?)",
                (
                    time.time() if go_at is None else go_at,
                    hash_,
                    None if profile is None else json.dumps(profile),
                    expected_hash,
                    int(forced),
                    json.dumps(differences),
                ),
            )
            return int(cur.lastrowid or 0)

    def for_mission(self, started_at: float, go_at: float | None = None) -> dict[str, Any] | None:
        """The profile of the last GO before a mission's download began (its live pre-descent packet's
        arrival, when known, is the GO itself), or None when this station saw no GO before it."""
        at = go_at + 5.0 if go_at is not None else started_at
        with self._lock:
            row = self._db.execute(
                "SELECT * FROM go_profiles WHERE go_at <= ? ORDER BY go_at DESC, id DESC LIMIT 1", (at,)
            ).fetchone()
        if row is None:
            return None
        profile = json.loads(row["profile_json"]) if row["profile_json"] else None
        return {
            "go_at": row["go_at"],
            "hash": row["hash"],
            "fields": (profile or {}).get("fields"),
            "source": (profile or {}).get("source"),
            "experiment": bool((profile or {}).get("experiment", False)),
            "expected_hash": row["expected_hash"],
            "forced": bool(row["forced"]),
            "differences": json.loads(row["differences_json"] or "[]"),
        }
