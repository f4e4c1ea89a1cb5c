"""How the station's parts open the database file: each part that keeps tables of its own (missions,
profiles, the flash log, the station's notes, float-sim's samples) has its own connection to the one
SQLite file, in WAL mode so readers never wait for a writer, shared between threads behind the part's
own lock (``check_same_thread=False``), in autocommit (each part decides when to commit)."""

from __future__ import annotations

import sqlite3
from pathlib import Path


def open_db(
    path: Path, schema: str, *, fast_writes: bool = False, timeout_s: float = 10.0
) -> sqlite3.Connection:
    """The connection, with ``schema`` (CREATE ... IF NOT EXISTS) applied. ``fast_writes``: no fsync on
    every commit (``synchronous=NORMAL``, still safe against corruption in WAL mode) for parts that
    write on every line or sample."""
    path.parent.mkdir(parents=True, exist_ok=True)
    db = sqlite3.connect(path, check_same_thread=False, isolation_level=None, timeout=timeout_s)
    db.row_factory = sqlite3.Row
    db.execute("PRAGMA journal_mode=WAL")
    if fast_writes:
        db.execute("PRAGMA synchronous=NORMAL")
    db.executescript(schema)
    return db
