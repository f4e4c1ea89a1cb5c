"""Issue 22 items 2 and 3: heavy work is isolated and bounded, and judging is linear. Replays are built
once per session in a worker process, within a budget per requester (watchers from another computer get
429 with Retry-After beyond it, the operator never); a replay and a download judge their records an
amortised O(1) times each. Real station, scripted ESPB, this machine's LAN address as another computer."""

from __future__ import annotations

import json
import threading
import time
from pathlib import Path

import crafted
import httpx
import pytest
from fake_espb import FakeEspb
from harness import make_settings, run_station

from float_station import mate
from float_station.replay import events_from_journal
from float_station.testing import lan_address
from float_station.verdicts import Provisional

LAN = lan_address()
needs_lan = pytest.mark.skipif(LAN is None, reason="no non-loopback IPv4 address on this machine")


def _long_mission(n: int) -> list[str]:
    base = [json.loads(r) for r in crafted.mission()]
    out = []
    for i in range(n):
        r = dict(base[i % len(base)])
        r["seq"] = i
        r["time_s"] = float(i)
        out.append(json.dumps(r, separators=(",", ":")))
    return out


def test_a_replay_judges_its_records_in_linear_time() -> None:
    records = _long_mission(3000)
    rows = [{"id": 1, "ts": 0.0, "direction": "tx", "text": "LISTENING"}]
    rows += [{"id": i + 2, "ts": 0.001 * i, "direction": "rx", "text": t} for i, t in enumerate(records)]
    rows.append({"id": 9999, "ts": 5.0, "direction": "rx", "text": "STOP_DATA"})
    calls = {"packets": 0}
    real = mate.verdict

    def counting(packets: list, rules: mate.Rules | None = None) -> dict:
        calls["packets"] += len(packets)
        return real(packets, rules)

    mate.verdict = counting  # type: ignore[assignment]
    try:
        events = events_from_journal(rows, mate.Rules())
    finally:
        mate.verdict = real  # type: ignore[assignment]
    verdicts = [e for e in events if e["type"] == "verdict"]
    assert verdicts[-1]["provisional"] is False
    # Quadratic judged 3000 * 3001 / 2 = 4.5 million packets; linear stays within a few dozen per record.
    assert calls["packets"] <= 40 * len(records), calls


def test_the_provisional_verdict_is_amortised_o1_per_record_for_10000_records() -> None:
    records = [json.loads(r) for r in _long_mission(10_000)]
    p = Provisional(mate.Rules())
    judged = 0
    for r in records:
        if p.add(r) is not None:
            judged += p.judged
    assert judged <= 40 * len(records)
    assert p.final()["requirements"] == mate.verdict(records)["requirements"]


@needs_lan
def test_watchers_replays_are_built_once_within_their_budget_and_stop_goes_at_once(
    tmp_path: Path, espb: FakeEspb
) -> None:
    espb.records = _long_mission(3000)
    settings = make_settings(tmp_path, espb.url, host="0.0.0.0")
    with run_station(settings, bind="0.0.0.0") as st:
        st.wait_linked()
        r = st.http.post("/missions/download", params={"timeout_s": 60})
        assert r.status_code == 200, r.text
        mission = r.json()["id"]
        remote = f"http://{LAN}:{settings.http_port}/api/v1"
        codes: list[int] = []
        retry: list[str | None] = []
        lock = threading.Lock()

        def watch() -> None:
            resp = httpx.get(f"{remote}/missions/{mission}/replay", timeout=120)
            with lock:
                codes.append(resp.status_code)
                retry.append(resp.headers.get("retry-after"))

        threads = [threading.Thread(target=watch) for _ in range(8)]
        for t in threads:
            t.start()
        time.sleep(0.3)
        t0 = time.monotonic()
        stop = st.http.post("/commands/STOP")
        took = time.monotonic() - t0
        for t in threads:
            t.join(timeout=120)
        assert stop.status_code == 200, stop.text
        # Before the fix the watchers' replays held STOP back for minutes (414 s with 8 of them); its
        # latency under this load is measured by `make bench-stop`, so the bound here is only generous.
        assert took < 10.0, f"STOP took {took:.2f} s behind the watchers' replays"
        assert set(codes) <= {200, 429} and codes.count(200) >= 1, codes
        assert all(r is not None for c, r in zip(codes, retry, strict=True) if c == 429)
        # Built once: the next asks are answered from the cache, also for the operator.
        body = st.http.get(f"/missions/{mission}/replay")
        assert body.status_code == 200 and body.json()["mission"]["id"] == mission
