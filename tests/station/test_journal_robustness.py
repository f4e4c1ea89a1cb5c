"""The journal under load and failure (issue 15): a command before its ACK, watchers reading while
lines are journaled, a failed flush keeps its lines, a line the parser chokes on."""

from __future__ import annotations

import sqlite3
import threading
import time
from pathlib import Path
from typing import Any

import httpx
import pytest
from fake_espb import FakeEspb
from harness import RunningStation, WsWatcher, make_settings, of_type, run_station

from float_station import serial_link
from float_station.store import Store


def test_the_journal_orders_a_command_before_its_ack(
    tmp_path: Path, espb: FakeEspb, monkeypatch: pytest.MonkeyPatch
) -> None:
    # ESPB answers while the station is still in flush(): the ACK is read before the write returns.
    real_open = serial_link.SerialLink._open

    def slow_flush_open(self: Any, port: str) -> Any:
        s = real_open(self, port)
        flush = s.flush

        def slow() -> None:
            flush()
            time.sleep(0.15)

        s.flush = slow
        return s

    monkeypatch.setattr(serial_link.SerialLink, "_open", slow_flush_open)
    with run_station(make_settings(tmp_path, espb.url, status_poll_s=3600)) as st:
        st.wait_status(lambda b: b["serial"]["connected"])
        for _ in range(3):
            assert st.http.post("/commands/DEBUG").status_code == 200
        journal = st.http.get("/journal", params={"limit": 5000}).json()
    texts = [j["text"] for j in journal if j["text"] in ("DEBUG", "DEBUG_MODE_RECVD")]
    assert texts == ["DEBUG", "DEBUG_MODE_RECVD"] * 3


def test_watchers_reading_while_lines_are_journaled_never_fail_nor_lose_a_line(
    station: RunningStation, espb: FakeEspb
) -> None:
    # FastAPI runs the missions/journal routes in its threadpool while the event loop journals lines:
    # the same SQLite connection from two threads at once.
    stop = time.monotonic() + 3.0
    codes: dict[int | str, int] = {}
    lock = threading.Lock()

    def watch() -> None:
        with httpx.Client(base_url=station.base + "/api/v1", timeout=10) as c:
            while time.monotonic() < stop:
                for path in ("/journal?limit=1&after_id=999999999", "/missions", "/journal?limit=50"):
                    try:
                        code: int | str = c.get(path).status_code
                    except httpx.HTTPError as exc:
                        code = type(exc).__name__
                    with lock:
                        codes[code] = codes.get(code, 0) + 1

    watchers = [threading.Thread(target=watch) for _ in range(6)]
    for t in watchers:
        t.start()
    sent = 0
    while time.monotonic() < stop:
        for _ in range(20):
            espb.send(f"# spray {sent}")
            sent += 1
        time.sleep(0.01)
    for t in watchers:
        t.join()
    assert set(codes) == {200}, codes
    espb.send("# spray end")
    deadline = time.monotonic() + 10
    while True:
        rows = station.http.get("/journal", params={"limit": 5000, "after_id": 0}).json()
        texts = [j["text"] for j in rows if j["text"].startswith("# spray")]
        after = [j for j in rows if j["text"] == "# spray end"]
        if after or time.monotonic() > deadline:
            break
        time.sleep(0.1)
    db_count = (
        sqlite3.connect(station.settings.db_path)
        .execute("SELECT COUNT(*) FROM journal WHERE text LIKE '# spray %' AND text != '# spray end'")
        .fetchone()[0]
    )
    assert db_count == sent, (db_count, sent, len(texts))


def test_a_failed_journal_flush_keeps_its_lines(tmp_path: Path) -> None:
    store = Store(tmp_path / "s.sqlite3")
    store.journal(1.0, "rx", "# one")
    store.journal(2.0, "rx", "# two")
    real_tx = store._tx

    def failing() -> Any:
        raise sqlite3.OperationalError("cannot start a transaction within a transaction")

    store._tx = failing  # type: ignore[method-assign]
    with pytest.raises(sqlite3.OperationalError):
        store.flush()
    store._tx = real_tx  # type: ignore[method-assign]
    store.journal(3.0, "rx", "# three")
    assert [j["text"] for j in store.journal_lines()] == ["# one", "# two", "# three"]
    store.close()


def test_a_line_the_parser_chokes_on_is_journaled_and_the_batch_goes_on(
    station: RunningStation, espb: FakeEspb, ws: WsWatcher, monkeypatch: pytest.MonkeyPatch
) -> None:
    from float_station import station as station_module

    real = station_module.parse_line

    def choking(text: str, ts: float) -> Any:
        if text == "# poison":
            raise ValueError("a parser bug")
        return real(text, ts)

    monkeypatch.setattr(station_module, "parse_line", choking)
    espb.send("# poison")
    espb.send("# after the poison")
    ws.wait_for(of_type("log", text="# after the poison"))
    journal = station.http.get("/journal", params={"limit": 5000}).json()
    row = next(j for j in journal if j["text"] == "# poison")
    assert "could not parse" in row["note"]
