"""Issue 22: a replay is built once per session and kept by bytes, not by a count (watchers cycling over
more missions than a count missed every time); it is sent gzip-compressed to a client that accepts it,
304 for a matching ETag, and each send to a watcher is charged against its computer's budget (429 with
Retry-After beyond it) while the operator's STOP is answered. Exports and verdicts of stored missions
are built in worker processes. Real station on a scripted ESPB, SQLite on disk, this machine's LAN
address as another computer."""

from __future__ import annotations

import asyncio
import concurrent.futures
import gzip
import json
import threading
import time
from collections.abc import Coroutine
from pathlib import Path
from typing import Any, TypeVar

import crafted
import httpx
import pytest
from fake_espb import FakeEspb
from harness import make_settings, run_station

from float_station.export import mission_csv
from float_station.heavy import Overloaded
from float_station.replay_cache import Encoded, ReplayCache
from float_station.send_budget import SendBudget
from float_station.settings import Settings
from float_station.testing import lan_address, seed_downloads

T = TypeVar("T")

LAN = lan_address()
needs_lan = pytest.mark.skipif(LAN is None, reason="no non-loopback IPv4 address on this machine")


def _seed(db: Path, missions: int) -> None:
    """Missions as a download stores them (the LISTENING, the records' lines, STOP_DATA, the mission)
    a day ago: each stored a second after its download, so no line journaled now is in its session."""
    downloads = []
    for m in range(missions):
        records = [json.loads(raw) for raw in crafted.mission()]
        for r in records:
            r["time_s"] += 10_000 * m  # each mission's own records (the same ones are stored once)
        downloads.append([json.dumps(r) for r in records])
    seed_downloads(db, downloads, port="test")


def _seeded(tmp_path: Path, espb: FakeEspb, missions: int, host: str = "127.0.0.1") -> Settings:
    settings = make_settings(tmp_path, espb.url, host=host)
    _seed(settings.db_path, missions)
    return settings


def _on_own_loop(coro: Coroutine[Any, Any, T]) -> T:
    """asyncio.run on a thread of its own: the browser suite's event loop runs in pytest's main thread."""
    with concurrent.futures.ThreadPoolExecutor(1) as pool:
        return pool.submit(asyncio.run, coro).result()


def test_replays_of_8_missions_asked_twice_are_built_once_each(tmp_path: Path, espb: FakeEspb) -> None:
    with run_station(_seeded(tmp_path, espb, 8)) as st:
        ids = [m["id"] for m in st.http.get("/missions").json()]
        assert len(ids) == 8
        first = {i: st.http.get(f"/missions/{i}/replay") for i in ids}
        again = {i: st.http.get(f"/missions/{i}/replay") for i in ids}
        for i in ids:
            assert first[i].status_code == 200 and again[i].status_code == 200, first[i].text
            assert again[i].json() == first[i].json() and first[i].json()["mission"]["id"] == i
        # Eight sessions, more than the four the cache once kept: each built once, all still kept.
        assert st.station.replays.builds == 8
        assert len(st.station.replays) == 8
        assert st.station.heavy.done["session_encoded"] == 8


def test_a_replay_is_sent_gzip_when_accepted_and_304_for_its_etag(tmp_path: Path, espb: FakeEspb) -> None:
    with run_station(_seeded(tmp_path, espb, 1)) as st:
        mission = st.http.get("/missions").json()[0]["id"]
        url = f"/missions/{mission}/replay"
        zipped = st.http.get(url, headers={"Accept-Encoding": "gzip"})
        assert zipped.status_code == 200
        assert zipped.headers["content-encoding"] == "gzip"
        etag = zipped.headers["etag"]
        plain = st.http.get(url, headers={"Accept-Encoding": "identity"})
        assert plain.status_code == 200 and "content-encoding" not in plain.headers
        assert plain.headers["etag"] == etag
        assert json.loads(plain.content) == zipped.json()  # the same session, inflated by the station
        assert any(e["type"] == "record" for e in plain.json()["events"])
        refused = st.http.get(url, headers={"Accept-Encoding": "gzip;q=0, identity"})
        assert "content-encoding" not in refused.headers
        same = st.http.get(url, headers={"If-None-Match": etag})
        assert same.status_code == 304 and same.content == b"" and same.headers["etag"] == etag
        other = st.http.get(url, headers={"If-None-Match": '"not-this-one"'})
        assert other.status_code == 200 and other.json() == zipped.json()


@needs_lan
def test_a_watcher_beyond_its_send_budget_gets_429_while_the_operators_stop_is_answered(
    tmp_path: Path, espb: FakeEspb
) -> None:
    with run_station(_seeded(tmp_path, espb, 1, host="0.0.0.0"), bind="0.0.0.0") as st:
        st.wait_linked()
        mission = st.http.get("/missions").json()[0]["id"]
        assert st.http.get(f"/missions/{mission}/replay").status_code == 200  # cached: sends only now
        remote = f"http://{LAN}:{st.settings.http_port}/api/v1/missions/{mission}/replay"
        refused: list[httpx.Response] = []
        held_back = threading.Event()
        finish = threading.Event()

        def watch() -> None:
            with httpx.Client(timeout=30) as c:
                deadline = time.monotonic() + 60
                while not finish.is_set() and time.monotonic() < deadline:
                    r = c.get(remote)
                    assert r.status_code in (200, 429), r.text
                    if r.status_code == 429 and "replays already" in r.json()["detail"]:
                        refused.append(r)
                        held_back.set()

        threads = [threading.Thread(target=watch) for _ in range(4)]
        for t in threads:
            t.start()
        try:
            assert held_back.wait(90), "a watcher looping over a cached replay was never held back"
            # While the watchers are held back: the operator is never charged.
            stop = st.http.post("/commands/STOP")
            assert stop.status_code == 200, stop.text
            assert st.http.get(f"/missions/{mission}/replay").status_code == 200
        finally:
            finish.set()
            for t in threads:
                t.join(timeout=90)
        assert int(refused[0].headers["retry-after"]) >= 1


def test_exports_and_verdicts_of_stored_missions_are_built_in_worker_processes(
    tmp_path: Path, espb: FakeEspb
) -> None:
    with run_station(_seeded(tmp_path, espb, 1)) as st:
        mission = st.http.get("/missions").json()[0]["id"]
        heavy = st.station.heavy
        # Seeded without a stored verdict: the list judged it in a worker, and stored it.
        assert heavy.done["judge_stored"] == 1
        verdict = st.http.get(f"/missions/{mission}/verdict").json()
        assert heavy.done["judge_stored"] == 1
        csv = st.http.get(f"/missions/{mission}.csv")
        assert csv.status_code == 200 and csv.headers["content-type"].startswith("text/csv")
        assert csv.text == mission_csv(st.station.store.records(mission))
        doc = st.http.get(f"/missions/{mission}.json").json()
        n = len(crafted.mission())
        assert _judged(doc["verdict"]) == _judged(verdict) and len(doc["records"]) == n
        detail = st.http.get(f"/missions/{mission}").json()
        assert _judged(detail["verdict"]) == _judged(verdict) and len(detail["records"]) == n
        assert (heavy.done["csv_body"], heavy.done["json_body"], heavy.done["detail_body"]) == (1, 1, 1)
        assert st.http.get("/missions/999.csv").status_code == 404


def _judged(verdict: dict) -> tuple:
    """A verdict's outcome (the REST model fills optional keys with null; the JSON export has none)."""
    return verdict["pass"], [(r["id"], r["pass"], r["detail"]) for r in verdict["requirements"]]


def test_the_cache_is_bounded_by_bytes_least_recently_used_out_first() -> None:
    async def run() -> tuple[ReplayCache, list[str]]:
        cache = ReplayCache(max_bytes=250)
        built: list[str] = []

        def builder(key: str) -> object:
            async def build() -> Encoded:
                built.append(key)
                return Encoded(b"x" * 100, 1000, f'"{key}"')

            return build

        for key in ("a", "b", "a", "c", "a", "b"):
            await cache.get(key, builder(key))  # type: ignore[arg-type]
        return cache, built

    cache, built = _on_own_loop(run())
    # a, b kept (200 bytes); a used again; c pushes out b (least recently used), not a; b is built again.
    assert built == ["a", "b", "c", "b"]
    assert cache.bytes <= 250 and len(cache) == 2


def test_a_failed_build_is_not_kept() -> None:
    async def run() -> int:
        cache = ReplayCache()
        calls = 0

        async def build() -> Encoded:
            nonlocal calls
            calls += 1
            if calls == 1:
                raise Overloaded("beyond the budget")
            return Encoded(gzip.compress(b"{}"), 2, '"e"')

        with pytest.raises(Overloaded):
            await cache.get("k", build)
        assert (await cache.get("k", build)).size == 2
        return calls

    assert _on_own_loop(run()) == 2


def test_the_send_budget_charges_watchers_per_computer_and_in_all_never_the_operator() -> None:
    now = [0.0]
    budget = SendBudget(
        per_watcher_bytes_s=100,
        per_watcher_burst=300,
        watchers_bytes_s=150,
        watchers_burst=500,
        min_charge=50,
        clock=lambda: now[0],
    )
    for _ in range(100):
        budget.charge("127.0.0.1", True, 10_000)  # the operator: never refused, never counted
    budget.charge("a", False, 10)  # at least min_charge: 300 -> 250
    budget.charge("a", False, 400)  # allowed while not in debt: 250 -> -150
    with pytest.raises(Overloaded) as exc:
        budget.charge("a", False, 10)
    assert exc.value.headers["Retry-After"] == "2"  # 150 bytes of debt at 100 B/s
    with pytest.raises(Overloaded) as exc:  # all watchers: 500 - 450 = 50 left, then -150 ...
        budget.charge("b", False, 200)
        budget.charge("c", False, 10)
    assert "watchers were sent" in exc.value.detail
    now[0] = 2.0  # a's debt is paid back
    budget.charge("a", False, 10)
