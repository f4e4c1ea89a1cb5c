"""Replay start-up benchmark (not a test): how long the replay page of a stored 5-minute mission takes
in the browser from navigation to ready (events loaded, timeline built, first frame drawn).

A real station with its embedded float-sim flies the MATE mission (GO, LISTENING) at --sim-speed
(default 1: the session in the journal is as long as on the pool deck, about five minutes with the
download), then headless system Chromium opens /replay/?mission=ID --runs times, each in a fresh
browser context (cold HTTP cache), and reads the page's own mark: performance.now() when it set
data-replay="ready" (milliseconds since navigation start). Prints a table and writes the distribution
to bench/out/replay.json. The goal (issue 14): under 1 s.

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
    for name, body in (("CONTROLLER_SET", {"params": {"name": "cascade"}}), ("GO", None)):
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
            times: list[float] = []
            load_before = os.getloadavg()
            with sync_playwright() as p:
                browser = p.chromium.launch(executable_path=CHROMIUM, headless=True, args=["--no-sandbox"])
                for _ in range(args.runs):
                    context = browser.new_context(viewport={"width": 1366, "height": 900})
                    page = context.new_page()
                    page.goto(f"{base}/replay/?mission={mission['id']}")
                    page.wait_for_selector("body[data-replay=ready]", timeout=30_000)
                    times.append(float(page.evaluate("window.floatReplay.readyMs")))
                    context.close()
                browser.close()
        finally:
            proc.terminate()
            proc.wait(timeout=15)
            log.close()
    load_after = os.getloadavg()
    times_sorted = sorted(times)
    p90 = times_sorted[min(len(times) - 1, int(round(0.9 * (len(times) - 1))))]
    result = {
        "goal_ms": GOAL_MS,
        "met": max(times) < GOAL_MS,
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
        # The first load builds the session's events on the station; later ones get them cached.
        "first_load_ms": round(times[0], 1),
        "load_average_1min": {"before": round(load_before[0], 2), "after": round(load_after[0], 2)},
        "cpus": os.cpu_count(),
        "start_ms": {
            "min": round(min(times), 1),
            "median": round(statistics.median(times), 1),
            "p90": round(p90, 1),
            "max": round(max(times), 1),
            "mean": round(statistics.fmean(times), 1),
            "all": [round(t, 1) for t in times],
        },
    }
    args.json.parent.mkdir(parents=True, exist_ok=True)
    args.json.write_text(json.dumps(result, indent=2) + "\n")
    m, s = result["mission"], result["start_ms"]
    print(
        f"\nreplay start, mission #{m['id']}: {m['records']} records, session {m['session_s']:.0f} s, "
        f"{m['journal_lines']} journal lines -> {m['events']} events; {len(times)} cold page loads"
    )
    print("| min | median | p90 | max | mean | goal |")
    print("|---|---|---|---|---|---|")
    print(
        f"| {s['min']:.0f} ms | {s['median']:.0f} ms | {s['p90']:.0f} ms | {s['max']:.0f} ms | "
        f"{s['mean']:.0f} ms | < {GOAL_MS:.0f} ms: {'met' if result['met'] else 'NOT met'} |"
    )
    print(
        f"first load (events built on the station) {result['first_load_ms']:.0f} ms; load average "
        f"{load_before[0]:.1f} -> {load_after[0]:.1f} on {os.cpu_count()} CPUs"
    )
    print(f"wrote {args.json}")


if __name__ == "__main__":
    main()
