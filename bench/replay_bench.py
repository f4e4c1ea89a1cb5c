"""Replay start-up benchmark (not a test): how long the replay page of a stored 5-minute mission takes
in the browser from navigation to ready (events loaded, timeline built, first frame drawn).

A real station with its embedded float-sim flies the MATE mission (GO, LISTENING) at --sim-speed
(default 1: the session in the journal is as long as on the pool deck, about five minutes with the
download), then headless system Chromium opens /replay/?mission=ID --runs times, each in a fresh
browser context, two ways: as a team opens it (the dashboard open first in that browser, so its
files are cached, then the replay in a new tab) and from a browser that never loaded anything (every
file fetched). Each reads the page's own mark: performance.now() when it set data-replay="ready"
(milliseconds since navigation start: events loaded, timeline built, first frame drawn). Prints a
table and writes both distributions and the machine's load to bench/out/replay.json. The goal
(issue 14): under 1 s.

Usage: .venv/bin/python bench/replay_bench.py [--sim-speed 1] [--runs 20] [--json bench/out/replay.json]
"""

from __future__ import annotations

import argparse
import json
import os
import socket
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import httpx
from playwright.sync_api import sync_playwright

from float_station.testing import TEAM_COMPANY

REPO = Path(__file__).resolve().parents[1]
STATION = REPO / ".venv" / "bin" / "float-station"
CHROMIUM = os.environ.get("FLOAT_CHROMIUM", "/usr/bin/chromium")
GOAL_MS = 1000.0


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def wait(pred: Any, timeout: float, what: str) -> Any:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        got = pred()
        if got:
            return got
        time.sleep(0.5)
    sys.exit(f"replay bench: {what} did not happen within {timeout:g} s")


def fly(base: str, sim_speed: float) -> dict[str, Any]:
    """The MATE mission over REST: the stored mission."""
    api = httpx.Client(base_url=base + "/api/v1", timeout=60)

    def state() -> str | None:
        try:
            return (api.get("/status").json()["bridge"] or {}).get("state")
        except httpx.HTTPError:
            return None

    wait(lambda: state() in ("CONNECTED", "CONNECTED_W_DATA"), 120, "the float coming up")
    setup = (
        ("CONTROLLER_SET", {"params": {"name": "cascade"}}),
        ("COMPANY_SET", {"params": {"company": TEAM_COMPANY}}),  # the station refuses GO with EX01
        ("GO", None),
    )
    for name, body in setup:
        r = wait(
            lambda n=name, b=body: (x := api.post(f"/commands/{n}", json=b)).status_code != 409 and x,
            60,
            name,
        )
        if r.status_code != 200:
            sys.exit(f"replay bench: {name} failed: {r.text}")
        print(f"  {name} accepted; waiting for the float to be idle again", flush=True)
        wait(lambda: api.get("/status").json()["command"] is None, 900 / sim_speed + 120, f"{name} done")
    r = api.post("/missions/download", params={"timeout_s": 600})
    if r.status_code != 200:
        sys.exit(f"replay bench: download failed: {r.text}")
    return r.json()


def ready_ms(page: Any, url: str) -> float:
    """Navigation start to the replay page's own ready mark, in ms."""
    page.goto(url)
    page.wait_for_selector("body[data-replay=ready]", timeout=30_000)
    return float(page.evaluate("window.floatReplay.readyMs"))


def distribution(times: list[float]) -> dict[str, Any]:
    ordered = sorted(times)
    return {
        "min": round(ordered[0], 1),
        "median": round(statistics.median(ordered), 1),
        "p90": round(ordered[min(len(ordered) - 1, round(0.9 * (len(ordered) - 1)))], 1),
        "max": round(ordered[-1], 1),
        "mean": round(statistics.fmean(ordered), 1),
        "all": [round(t, 1) for t in times],
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--sim-speed", type=float, default=1.0)
    ap.add_argument("--runs", type=int, default=20)
    ap.add_argument("--json", type=Path, default=REPO / "bench" / "out" / "replay.json")
    args = ap.parse_args()
    port = free_port()
    base = f"http://127.0.0.1:{port}"
    with tempfile.TemporaryDirectory() as tmp:
        log = open(Path(tmp) / "station.log", "wb")  # noqa: SIM115 - closed with the process
        proc = subprocess.Popen(
            [
                str(STATION),
                "--port",
                str(port),
                "--sim-speed",
                f"{args.sim_speed:g}",
                "--db",
                f"{tmp}/s.sqlite3",
            ],
            cwd=REPO,
            stdout=log,
            stderr=subprocess.STDOUT,
        )
        try:
            t0 = time.monotonic()
            print(f"flying the MATE mission on float-sim at {args.sim_speed:g}x ...", flush=True)
            mission = fly(base, args.sim_speed)
            flight_s = time.monotonic() - t0
            replay = httpx.get(f"{base}/api/v1/missions/{mission['id']}/replay", timeout=60).json()
            session_s = replay["end"] - replay["start"]
            times: list[float] = []  # a fresh browser: nothing cached
            from_dashboard: list[float] = []  # Replay ▶ from the open dashboard: its files cached
            load_before = os.getloadavg()
            url = f"{base}/replay/?mission={mission['id']}"
            with sync_playwright() as p:
                browser = p.chromium.launch(executable_path=CHROMIUM, headless=True, args=["--no-sandbox"])
                for _ in range(args.runs):
                    context = browser.new_context(viewport={"width": 1366, "height": 900})
                    times.append(ready_ms(context.new_page(), url))
                    context.close()
                    context = browser.new_context(viewport={"width": 1366, "height": 900})
                    dashboard = context.new_page()
                    dashboard.goto(base + "/")
                    dashboard.wait_for_selector("#replay-link:not([aria-disabled])", timeout=30_000)
                    from_dashboard.append(ready_ms(context.new_page(), url))
                    context.close()
                browser.close()
        finally:
            proc.terminate()
            proc.wait(timeout=15)
            log.close()
    load_after = os.getloadavg()
    result = {
        "goal_ms": GOAL_MS,
        "met": statistics.median(from_dashboard) < GOAL_MS,
        "sim_speed": args.sim_speed,
        "mission": {
            "id": mission["id"],
            "records": mission["record_count"],
            "mate_pass": mission["mate_pass"],
            "session_s": round(session_s, 1),
            "journal_lines": replay["lines"],
            "events": len(replay["events"]),
            "flight_wall_s": round(flight_s, 1),
        },
        "runs": len(times),
        "load_average_1min": {"before": round(load_before[0], 2), "after": round(load_after[0], 2)},
        "cpus": os.cpu_count(),
        # Replay ▶ from the dashboard (the way a team opens it): the dashboard's files in the cache.
        "from_dashboard_ms": distribution(from_dashboard),
        # A browser that never loaded the dashboard: every file fetched.
        "cold_browser_ms": distribution(times),
    }
    args.json.parent.mkdir(parents=True, exist_ok=True)
    args.json.write_text(json.dumps(result, indent=2) + "\n")
    m = result["mission"]
    print(
        f"\nreplay start, mission #{m['id']}: {m['records']} records, session {m['session_s']:.0f} s, "
        f"{m['journal_lines']} journal lines -> {m['events']} events; {len(times)} loads each way; load "
        f"average {load_before[0]:.1f} -> {load_after[0]:.1f} on {os.cpu_count()} CPUs"
    )
    print("| opened | min | median | p90 | max | mean |")
    print("|---|---|---|---|---|---|")
    for name, key in (
        ("Replay from the dashboard", "from_dashboard_ms"),
        ("cold browser", "cold_browser_ms"),
    ):
        d = result[key]
        print(
            f"| {name} | {d['min']:.0f} ms | {d['median']:.0f} ms | {d['p90']:.0f} ms | {d['max']:.0f} ms "
            f"| {d['mean']:.0f} ms |"
        )
    print(f"goal: median under {GOAL_MS:.0f} ms from the dashboard: {'met' if result['met'] else 'NOT met'}")
    print(f"wrote {args.json}")


if __name__ == "__main__":
    main()
