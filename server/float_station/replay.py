"""Replay of a stored mission: the journal of the session that recorded it, turned back into the typed
events the dashboard got live, by the station's own code path (protocol.parse_line, the command cycle,
the MATE verdict on the records as the download brought them).

The session is the span from the GO that started the flight (the last one sent before the download
began; else the pre-descent packet the station saw live) to a few seconds after the mission was
stored. Drills injected on the embedded float-sim in that span come with it. Nothing here writes: a
replay never sends a line and never touches the live station.
"""

from __future__ import annotations

import asyncio
import concurrent.futures
import gzip
import hashlib
import json
import math
import sqlite3
from collections.abc import Callable, Coroutine
from typing import Any

from . import mate, record_shape, releases
from .cycle import CommandCycle
from .protocol import (
    COMMANDS_BY_NAME,
    DOWNLOAD_COMMANDS,
    DataTotalLine,
    ErrorLine,
    IdleLine,
    LogLine,
    PacketLine,
    RejectedLine,
    StatusLine,
    StopDataLine,
    parse_line,
)
from .replay_cache import Encoded
from .verdicts import Provisional

LEAD_S = 10.0  # seconds of the session shown before GO (the float idle at the surface)
TAIL_S = 5.0  # after the mission was stored
FALLBACK_S = 1800.0  # no GO nor live pre-descent packet in the journal: this long before the download
MAX_LINES = 200_000


def session_window(mission: dict[str, Any], go_sent_at: float | None) -> tuple[float, float]:
    """(start, end) in unix seconds of the session that recorded the mission."""
    started = float(mission["started_at"])
    live = mission.get("predescent_live_at")
    anchor = go_sent_at if go_sent_at is not None else live if isinstance(live, int | float) else None
    start = (anchor - LEAD_S) if anchor is not None else started - FALLBACK_S
    return start, float(mission["stored_at"]) + TAIL_S


def events_from_journal(
    rows: list[dict[str, Any]], rules: mate.Rules, ack_timeout_s: float = 3.0
) -> list[dict[str, Any]]:
    """The typed events of these journal rows, in order, each with the ts of its line."""
    out: list[dict[str, Any]] = []
    now = [rows[0]["ts"] if rows else 0.0]

    def emit(ev: dict[str, Any]) -> None:
        ev.setdefault("ts", now[0])
        out.append(ev)

    _run_apart(_replay(rows, rules, ack_timeout_s, emit, now))
    return out


def _run_apart(coro: Coroutine[Any, Any, None]) -> None:
    """Runs the replay's own event loop; from a thread whose loop is running (a caller inside async
    code, not the station's executor) on a worker thread, as asyncio.run cannot nest."""
    try:
        asyncio.get_running_loop()
    except RuntimeError:
        asyncio.run(coro)
        return
    with concurrent.futures.ThreadPoolExecutor(1) as pool:
        pool.submit(asyncio.run, coro).result()


async def _replay(
    rows: list[dict[str, Any]],
    rules: mate.Rules,
    ack_timeout_s: float,
    emit: Callable[[dict[str, Any]], None],
    now: list[float],
) -> None:
    # The cycle's futures need a running loop; this one is private to the replay (a worker thread).
    cycle = CommandCycle(emit, clock=lambda: now[0])
    records = Provisional(rules)  # the live download's verdict, judged as often as the station did
    downloading = False
    for row in rows:
        ts, text = float(row["ts"]), str(row["text"])
        cur = cycle.current
        if cur is not None and cur.phase.value == "awaiting_ack" and ts - cur.sent_at > ack_timeout_s:
            now[0] = cur.sent_at + ack_timeout_s
            cycle.ack_timed_out(cur, ack_timeout_s)
        now[0] = ts
        emit({"type": "line", "direction": row["direction"], "text": text, "ts": ts})
        if row["direction"] == "tx":
            spec = COMMANDS_BY_NAME.get(text.split(" ", 1)[0])
            if spec is None:
                continue  # STATUS polls
            try:
                cycle.begin(spec, text)
            except RuntimeError:
                continue  # a line the cycle would not take (a STOP with nothing to stop): a line only
            if spec.name in DOWNLOAD_COMMANDS:
                downloading = True
                if spec.name == "LISTENING":
                    records = Provisional(rules)
            continue
        try:
            ev = parse_line(text, ts)
        except Exception:  # noqa: BLE001 - a line the parser cannot take is shown as a line only
            continue
        if isinstance(ev, StatusLine):
            emit(
                {
                    "type": "status",
                    "bridge": ev.status.as_dict(),
                    "releases": releases.check(ev.status),
                    "ts": ts,
                }
            )
        elif isinstance(ev, IdleLine):
            emit({"type": "idle", "text": ev.text, "has_data": ev.has_data, "ts": ts})
        elif isinstance(ev, PacketLine):
            packet = record_shape.flat(ev.packet)  # a nested value is never replayed (nor stored)
            emit({"type": "packet", "kind": ev.kind, "packet": packet, "text": ev.text[:4096], "ts": ts})
            if downloading and record_shape.shape(ev.packet, ev.text).packet is not None:
                judged = records.add(packet)
                n = len(records.packets)
                emit({"type": "record", "seq": n - 1, "packet": packet, "ts": ts})
                emit({"type": "download", "state": "running", "records": n, "ts": ts})
                if judged is not None:
                    emit({"type": "verdict", "provisional": True, "verdict": judged, "ts": ts})
        elif isinstance(ev, DataTotalLine):
            emit(
                {
                    "type": "download",
                    "state": "running",
                    "records": 0,
                    "total_records": ev.records,
                    "total_bytes": ev.bytes,
                    "ts": ts,
                }
            )
        elif isinstance(ev, StopDataLine):
            emit({"type": "stop_data", "ts": ts})
        elif isinstance(ev, ErrorLine):
            emit({"type": "error", "text": ev.text, "result": ev.result, "command": ev.command, "ts": ts})
        elif isinstance(ev, RejectedLine):
            emit({"type": "rejected", "text": ev.text, "reason": ev.reason, "ts": ts})
        elif isinstance(ev, LogLine):
            emit({"type": "log", "text": ev.text, "known": ev.known, "ts": ts})
        cycle.on_line(ev)
        if downloading and (isinstance(ev, StopDataLine) or cycle.current is None):
            downloading = False
            emit(
                {
                    "type": "download",
                    "state": "stored" if isinstance(ev, StopDataLine) else "incomplete",
                    "records": len(records.packets),
                    "ts": ts,
                }
            )
            emit({"type": "verdict", "provisional": False, "verdict": records.final(), "ts": ts})


def session_bytes(
    head: dict[str, Any],
    db_path: str,
    drills: list[dict[str, Any]],
    rules: mate.Rules,
    ack_timeout_s: float,
) -> bytes:
    """A replay session encoded (the replay route's body): run in a worker process (heavy.py), which
    reads the session's journal span itself (its own SQLite connection: the rows never cross into the
    station's process, whose interpreter lock the event loop needs)."""
    con = sqlite3.connect(f"file:{db_path}?mode=ro", uri=True)
    try:
        con.row_factory = sqlite3.Row
        cur = con.execute(
            "SELECT id, ts, direction, text FROM journal WHERE ts >= ? AND ts <= ? ORDER BY id LIMIT ?",
            (head["start"], head["end"], MAX_LINES),
        )
        rows = [dict(r) for r in cur]
    finally:
        con.close()
    lines = events_from_journal(rows, rules, ack_timeout_s)
    session = {**head, "lines": len(rows), "truncated": len(rows) >= MAX_LINES}
    session["events"] = merge(lines, drill_events(drills))
    return json.dumps(finite(session), separators=(",", ":"), allow_nan=False).encode()


def session_encoded(
    head: dict[str, Any],
    db_path: str,
    drills: list[dict[str, Any]],
    rules: mate.Rules,
    ack_timeout_s: float,
) -> Encoded:
    """The session as the replay route sends it: gzip-compressed once, here in the worker (only the
    compressed bytes cross back to the station), with an ETag of its content."""
    body = session_bytes(head, db_path, drills, rules, ack_timeout_s)
    etag = '"' + hashlib.sha256(body).hexdigest()[:32] + '"'
    return Encoded(gzip.compress(body, compresslevel=6, mtime=0), len(body), etag)


def drill_events(drills: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """The Simulator panel's drills in the session, as the log lines the dashboard showed."""
    out = []
    for d in drills:
        outcome = "" if d["ok"] else f" (refused: {json.dumps(d['reply'])[:200]})"
        out.append(
            {"type": "log", "text": f"# sim drill: {d['command']}{outcome}", "known": True, "ts": d["ts"]}
        )
    return out


def merge(a: list[dict[str, Any]], b: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Two time-ordered event lists as one (stable: a's event first at equal times)."""
    return sorted(a + b, key=lambda e: e["ts"])


def finite(value: Any) -> Any:
    """The value with any non-finite number as None: strict JSON whatever an old line held."""
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {k: finite(v) for k, v in value.items()}
    if isinstance(value, list):
        return [finite(v) for v in value]
    return value
