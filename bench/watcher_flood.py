"""Watcher-flood benchmark (not a test): the operator's command latency on the station's own computer,
with and without a flood of watch-only clients from this machine's LAN address (another computer on
the deck). The station runs as `float-station serve --host 0.0.0.0` with its embedded float-sim, so
every command flies the firmware's real code path. Writes bench/out/watcher_flood.json.

- operator: PROFILE_GET from 127.0.0.1, one every 0.25 s; latency from request to HTTP answer.
- the journal holds ``--journal-rows`` lines first (a day on the deck), so a 5000-row page costs what
  it would there.
- flood: ``--watchers`` threads looping GET /journal?limit=5000, /missions and /status with keep-alive
  from the LAN address (no token), as fast as the station answers; their status codes are counted.

Usage: .venv/bin/python bench/watcher_flood.py [--seconds 15] [--watchers 16]
       [--json bench/out/watcher_flood.json]     (make bench-watchers)
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import tempfile
import threading
import time
from collections import Counter
from pathlib import Path
from typing import Any

import httpx

sys.path.insert(0, str(Path(__file__).resolve().parent))
from station_bench import OUT, _wait_idle, pct, start_station  # noqa: E402

from float_station.store import Store  # noqa: E402
from float_station.testing import lan_address

WATCHER_PATHS = ("/api/v1/journal?limit=5000", "/api/v1/missions", "/api/v1/status")


def operator_latencies(base: str, seconds: float) -> tuple[list[float], Counter[int | str]]:
    latencies: list[float] = []
    codes: Counter[int | str] = Counter()
    stop = time.monotonic() + seconds
    with httpx.Client(base_url=base + "/api/v1", timeout=30) as c:
        while time.monotonic() < stop:
            t0 = time.perf_counter()
            try:
                codes[c.post("/commands/PROFILE_GET").status_code] += 1
            except httpx.HTTPError as exc:
                codes[type(exc).__name__] += 1
            latencies.append((time.perf_counter() - t0) * 1000)
            time.sleep(0.25)
    return latencies, codes


def flood(
    remote: str, watchers: int, stop: threading.Event, codes: Counter[int | str]
) -> list[threading.Thread]:
    lock = threading.Lock()

    def watcher(i: int) -> None:
        with httpx.Client(base_url=remote, timeout=30) as c:
            n = i
            while not stop.is_set():
                try:
                    code: int | str = c.get(WATCHER_PATHS[n % len(WATCHER_PATHS)]).status_code
                except httpx.HTTPError as exc:
                    code = type(exc).__name__
                with lock:
                    codes[code] += 1
                n += 1

    threads = [threading.Thread(target=watcher, args=(i,), daemon=True) for i in range(watchers)]
    for t in threads:
        t.start()
    return threads


def summary(latencies: list[float], codes: Counter[int | str]) -> dict[str, Any]:
    return {
        "commands": len(latencies),
        "codes": {str(k): v for k, v in codes.items()},
        "median_ms": round(statistics.median(latencies), 1),
        "p90_ms": round(pct(latencies, 90), 1),
        "max_ms": round(max(latencies), 1),
    }


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seconds", type=float, default=15.0, help="operator commands per phase, in seconds")
    ap.add_argument("--watchers", type=int, default=16)
    ap.add_argument("--journal-rows", type=int, default=20_000)
    ap.add_argument("--json", type=Path, default=OUT / "watcher_flood.json")
    args = ap.parse_args()
    lan = lan_address()
    if lan is None:
        print("no non-loopback IPv4 address on this machine: nothing to flood from", file=sys.stderr)
        return 1
    with tempfile.TemporaryDirectory() as tmp:
        db = Path(tmp) / "station.sqlite3"
        seed = Store(db)
        for i in range(args.journal_rows):
            seed.journal(time.time(), "rx", f"# earlier line {i} " + "x" * 60)
        seed.close()
        proc, base = start_station(["--host", "0.0.0.0"], db)
        try:
            remote = base.replace("127.0.0.1", lan)
            with httpx.Client(base_url=base + "/api/v1", timeout=30) as c:
                _wait_idle(c)
                deadline = time.monotonic() + 60
                while c.post("/commands/PROFILE_GET").status_code != 200:  # the float has booted
                    if time.monotonic() > deadline:
                        raise TimeoutError("the float never accepted PROFILE_GET")
                    time.sleep(0.5)
            quiet = summary(*operator_latencies(base, args.seconds))
            stop = threading.Event()
            watcher_codes: Counter[int | str] = Counter()
            threads = flood(remote, args.watchers, stop, watcher_codes)
            time.sleep(1.0)  # the flood is under way first
            flooded = summary(*operator_latencies(base, args.seconds))
            stop.set()
            for t in threads:
                t.join(timeout=30)
        finally:
            proc.terminate()
            proc.wait(timeout=30)
    result = {
        "watchers": args.watchers,
        "journal_rows": args.journal_rows,
        "watcher_address": "this machine's LAN address",
        "watcher_paths": list(WATCHER_PATHS),
        "watcher_codes": {str(k): v for k, v in watcher_codes.items()},
        "operator_quiet": quiet,
        "operator_flooded": flooded,
        "median_ratio": round(flooded["median_ms"] / quiet["median_ms"], 2),
        "p90_ratio": round(flooded["p90_ms"] / quiet["p90_ms"], 2),
    }
    print(f"{'operator PROFILE_GET':24} {'n':>4} {'median ms':>10} {'p90 ms':>8} {'max ms':>8}  codes")
    for name, row in (("quiet", quiet), (f"{args.watchers} watchers flooding", flooded)):
        cells = f"{row['commands']:>4} {row['median_ms']:>10} {row['p90_ms']:>8} {row['max_ms']:>8}"
        print(f"{name:24} {cells}  {row['codes']}")
    ratios = f"median x{result['median_ratio']}, p90 x{result['p90_ratio']}"
    print(f"watchers' answers: {result['watcher_codes']}; {ratios}")
    args.json.parent.mkdir(parents=True, exist_ok=True)
    args.json.write_text(json.dumps(result, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
