"""Station benchmarks (not tests): WebSocket latency, download time vs the serial line limit, reader
throughput. Writes bench/out/station.json and prints a table.

Over 400 lines: three benchmarks that share one scripted ESPB and one station rig.

- ws_latency_ms: an ESPB line (a `# bench` log line stamped with its send time by a scripted ESPB on
  TCP) to its `log` event at each WebSocket client, p50/p99, with 1 and 50 clients.
- download_ratio_to_line_limit: a full mission replay from float-sim (GO, then LISTENING) timed from
  the LISTENING line to STOP_DATA, divided by bytes / 11520 B/s (115200 baud, 8N1), over float-sim's
  paced line at --speed 1. Falls back to the scripted ESPB (pacing lines at the line rate) when
  build/float-sim is missing.
- download_line_full: the same replay at --sim-speed (the radio then replays faster than the line:
  ESPB's output waits for it), and for both a STATUS round trip through the station
  (POST /status/refresh every 0.25 s) idle and during the download.
- reader_lines_per_s: lines from ESPB to the first WebSocket client while 50 clients are connected,
  the scripted ESPB sending as fast as TCP allows.

Usage: .venv/bin/python bench/station_bench.py [--sim-speed 40] [--quick] [--json bench/out/station.json]
"""

from __future__ import annotations

import argparse
import asyncio
import json
import os
import socket
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path
from typing import Any

import httpx
import websockets

from float_station.testing import free_port, name_the_team, socket_lines

REPO = Path(__file__).resolve().parents[1]
OUT = REPO / "bench" / "out"
LINE_LIMIT_BPS = 115200 / 10  # 8N1: 10 bits per byte = 11520 B/s
SIM = Path(os.environ.get("FLOAT_SIM") or REPO / "build" / "float-sim")


class ScriptedEspb:
    """Answers STATUS; sends what the bench asks for. One client (the station)."""

    STATUS = "CONNECTED | AUTO_MODE_NO | CONN_OK | BATTERY: 12450 | RSSI: -63"

    def __init__(self) -> None:
        self._srv = socket.socket()
        self._srv.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        self._srv.bind(("127.0.0.1", 0))
        self._srv.listen(1)
        self.port = self._srv.getsockname()[1]
        self.client: socket.socket | None = None
        self.connected = threading.Event()
        self._lock = threading.Lock()
        threading.Thread(target=self._run, daemon=True).start()

    def _run(self) -> None:
        c, _ = self._srv.accept()
        c.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        self.client = c
        self.connected.set()
        for raw in socket_lines(c):
            if raw.strip() == b"STATUS":
                self.send(self.STATUS)

    def send(self, line: str) -> None:
        with self._lock:
            assert self.client is not None
            self.client.sendall(line.encode() + b"\r\n")


def start_station(args: list[str], db: Path) -> tuple[subprocess.Popen[bytes], str]:
    port = free_port()
    cmd = [sys.executable, "-m", "float_station.cli", "serve", "--port", str(port), "--db", str(db)]
    cmd += ["--log-level", "warning", *args]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    base = f"http://127.0.0.1:{port}"
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline:
        try:
            body = httpx.get(base + "/api/v1/status", timeout=1).json()
            if body["serial"]["connected"]:
                return proc, base
        except (httpx.HTTPError, ValueError):
            pass
        if proc.poll() is not None:
            raise RuntimeError(proc.stderr.read().decode() if proc.stderr else "station exited")
        time.sleep(0.1)
    proc.terminate()
    raise TimeoutError("station did not come up")


def pct(values: list[float], q: float) -> float:
    if not values:
        return float("nan")
    s = sorted(values)
    return s[min(len(s) - 1, round(q / 100 * (len(s) - 1)))]


async def ws_latency(
    base: str, espb: ScriptedEspb, clients: int, lines: int, rate_hz: float
) -> dict[str, Any]:
    url = base.replace("http", "ws") + "/api/v1/ws"
    latencies: list[float] = []
    conns = [await websockets.connect(url, max_size=None) for _ in range(clients)]
    for c in conns:
        json.loads(await c.recv())  # snapshot

    async def reader(c: Any) -> None:
        got = 0
        while got < lines:
            ev = json.loads(await c.recv())
            if ev["type"] == "log" and ev["text"].startswith("# bench "):
                now = time.time_ns()
                latencies.append((now - int(ev["text"].split()[3])) / 1e6)
                got += 1

    tasks = [asyncio.create_task(reader(c)) for c in conns]
    loop = asyncio.get_running_loop()

    def sender() -> None:
        for i in range(lines):
            espb.send(f"# bench {i} {time.time_ns()}")
            time.sleep(1 / rate_hz)

    await loop.run_in_executor(None, sender)
    await asyncio.wait_for(asyncio.gather(*tasks), 60)
    for c in conns:
        await c.close()
    return {
        "clients": clients,
        "samples": len(latencies),
        "p50": round(pct(latencies, 50), 3),
        "p99": round(pct(latencies, 99), 3),
        "mean": round(statistics.fmean(latencies), 3),
    }


async def throughput(base: str, espb: ScriptedEspb, clients: int, lines: int) -> dict[str, Any]:
    """The station's serial reader and dispatch (journal, typed events, fan-out to every client) while
    ``clients`` WebSocket clients are connected and reading."""
    url = base.replace("http", "ws") + "/api/v1/ws"
    conns = [await websockets.connect(url, max_size=None) for _ in range(clients)]
    for c in conns:
        json.loads(await c.recv())
    dropped = 0

    async def reader(c: Any) -> None:
        nonlocal dropped
        try:
            async for _ in c:
                pass
        except websockets.ConnectionClosedError:
            dropped += 1  # closed by the station for being too slow (1013)

    tasks = [asyncio.create_task(reader(c)) for c in conns]
    payload = '{"company_number":"EX01","profile_id":1,"time_s":35.00,"pressure_kpa":118.73,"depth_m":2.03}'
    async with httpx.AsyncClient(base_url=base + "/api/v1", timeout=120) as http:
        start_rx = (await http.get("/status")).json()["serial"]["lines_rx"]
        loop = asyncio.get_running_loop()
        t0 = time.perf_counter()
        sent_bytes = 0

        def sender() -> None:
            nonlocal sent_bytes
            for i in range(lines):
                line = f"# flood {i} {payload}"
                sent_bytes += len(line) + 2
                espb.send(line)

        await loop.run_in_executor(None, sender)
        while (await http.get("/status")).json()["serial"]["lines_rx"] < start_rx + lines:
            await asyncio.sleep(0.005)
        elapsed = time.perf_counter() - t0
    for c in conns:
        await c.close()
    await asyncio.gather(*tasks, return_exceptions=True)
    return {
        "clients": clients,
        "lines": lines,
        "bytes": sent_bytes,
        "elapsed_s": round(elapsed, 3),
        "reader_lines_per_s": round(lines / elapsed),
        "reader_bytes_per_s": round(sent_bytes / elapsed),
        "vs_line_limit": round(sent_bytes / elapsed / LINE_LIMIT_BPS, 1),
        "clients_dropped_as_too_slow": dropped,
    }


def _wait_idle(http: httpx.Client, timeout_s: float = 120) -> None:
    deadline = time.monotonic() + timeout_s
    while (http.get("/status").json().get("bridge") or {}).get("state") not in (
        "CONNECTED",
        "CONNECTED_W_DATA",
    ):
        if time.monotonic() > deadline:
            raise TimeoutError("float-sim never idle")
        time.sleep(0.2)


class StatusProbe:
    """`POST /status/refresh` (a STATUS round trip over the serial line) every 0.25 s, from its
    own thread: how long ESPB's answer takes while a download fills the line."""

    def __init__(self, base: str) -> None:
        self._http = httpx.Client(base_url=base + "/api/v1", timeout=30)
        self._stop = threading.Event()
        self.latencies_ms: list[float] = []
        self.failures: list[int] = []  # HTTP codes other than 200 (504: no reply in status_timeout_s)
        self._thread = threading.Thread(target=self._run, daemon=True)

    def __enter__(self) -> StatusProbe:
        self._thread.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self._stop.set()
        self._thread.join(timeout=60)

    def _run(self) -> None:
        while not self._stop.is_set():
            t0 = time.perf_counter()
            r = self._http.post("/status/refresh")
            if r.status_code == 200:
                self.latencies_ms.append((time.perf_counter() - t0) * 1000)
            else:
                self.failures.append(r.status_code)
            self._stop.wait(0.25)

    def summary(self) -> dict[str, Any]:
        lat = self.latencies_ms
        return {
            "samples": len(lat) + len(self.failures),
            "p50_ms": round(pct(lat, 50), 1),
            "max_ms": round(max(lat), 1) if lat else None,
            "no_reply": len(self.failures),
        }


def fly_mission(tmp: Path, speed: float) -> Path:
    """GO with the cascade controller at ``speed`` x; returns float-sim's flash directory."""
    data = tmp / "flash"
    common = ["--sim-binary", str(SIM), "--sim-data-dir", str(data), "--no-auto-download"]
    proc, base = start_station([*common, "--sim-speed", f"{speed:g}"], tmp / "fly.sqlite3")
    try:
        http = httpx.Client(base_url=base + "/api/v1", timeout=600)
        _wait_idle(http)
        # the controller that flies the MATE profile in float-sim (the seed PID stays at the surface)
        http.post("/commands/CONTROLLER_SET", json={"params": {"name": "cascade"}}).raise_for_status()
        while http.get("/status").json()["command"] is not None:
            time.sleep(0.1)
        name_the_team(base + "/api/v1")  # the station refuses GO with the placeholder company number
        http.post("/commands/GO").raise_for_status()
        while http.get("/status").json()["command"] is not None:
            time.sleep(0.5)
    finally:
        proc.terminate()
        proc.wait(timeout=10)
    return data


def download_ratio_sim(tmp: Path, data: Path, speed: float) -> dict[str, Any]:
    """Restart float-sim at ``speed`` x on the flown flash and time the replay over its paced line
    (115 200 baud, 8N1, wall clock), from the LISTENING line to STOP_DATA, while a STATUS probe runs.
    ESP-NOW pacing is modelled in simulated time: at 1x the radio replays at its real rate; at
    higher speeds it replays faster than the line can carry, so ESPB's output waits for the line
    (the line is full) and the ratio is the line's alone."""
    common = ["--sim-binary", str(SIM), "--sim-data-dir", str(data)]
    proc, base = start_station([*common, "--sim-speed", f"{speed:g}"], tmp / f"download-{speed:g}.sqlite3")
    try:
        http = httpx.Client(base_url=base + "/api/v1", timeout=600)
        _wait_idle(http, 180)
        last_id = 0
        while True:  # the journal's end before LISTENING
            page = http.get("/journal", params={"after_id": last_id, "limit": 5000}).json()
            if not page:
                break
            last_id = page[-1]["id"]
        idle_probe = StatusProbe(base)
        with idle_probe:
            time.sleep(2.5)
        with StatusProbe(base) as probe:
            m = http.post("/missions/download", params={"timeout_s": 600}).json()
        lines = http.get("/journal", params={"after_id": last_id, "limit": 5000}).json()
        t_tx = next(x["ts"] for x in lines if x["direction"] == "tx" and x["text"] == "LISTENING")
        rx = [x for x in lines if x["direction"] == "rx" and x["ts"] >= t_tx]
        end = next(i for i, x in enumerate(rx) if x["text"] == "STOP_DATA")
        replay = rx[: end + 1]
        data_lines = [x for x in replay if x["text"].startswith("{") or x["text"] == "STOP_DATA"]
        nbytes = sum(len(x["text"]) + 2 for x in data_lines)
        line_bytes = sum(len(x["text"]) + 2 for x in replay)  # with the STATUS replies and logs between
        elapsed = rx[end]["ts"] - t_tx
        limit = nbytes / LINE_LIMIT_BPS
        return {
            "source": f"float-sim --speed {speed:g} on a 115200-baud paced line",
            "records": m["record_count"],
            "complete": m["complete"],
            "bytes": nbytes,
            "bytes_on_line": line_bytes,
            "elapsed_s": round(elapsed, 3),
            "line_limit_s": round(limit, 3),
            "ratio": round(elapsed / limit, 2),
            "line_use": round(line_bytes / elapsed / LINE_LIMIT_BPS, 2),
            "mate_pass": m["mate_pass"],
            "status_idle": idle_probe.summary(),
            "status_during_download": probe.summary(),
        }
    finally:
        proc.terminate()
        proc.wait(timeout=10)


def download_ratio_scripted(base: str, espb: ScriptedEspb, records: int) -> dict[str, Any]:
    """Without float-sim: the scripted ESPB replays at exactly the line rate (bytes / 11520 B/s)."""
    http = httpx.Client(base_url=base + "/api/v1", timeout=600)
    lines = [
        f'{{"company_number":"EX01","profile_id":1,"time_s":{5 * i}.00,"pressure_kpa":118.73,"depth_m":2.03,'
        '"phase":"hold_deep","sensor_depth_m":2.05}'
        for i in range(records)
    ] + ["STOP_DATA"]
    nbytes = sum(len(x) + 2 for x in lines)

    def replay() -> None:
        time.sleep(0.05)
        for x in lines:
            espb.send(x)
            time.sleep((len(x) + 2) / LINE_LIMIT_BPS)
        espb.send("FLOAT_IDLE_W_DATA")

    t = threading.Thread(target=replay)
    t0 = time.perf_counter()
    t.start()
    r = http.post("/missions/download", params={"timeout_s": 120})
    elapsed = time.perf_counter() - t0
    t.join()
    r.raise_for_status()
    limit = nbytes / LINE_LIMIT_BPS
    return {
        "source": "scripted ESPB at line rate (no float-sim)",
        "records": records,
        "bytes": nbytes,
        "elapsed_s": round(elapsed, 3),
        "line_limit_s": round(limit, 3),
        "ratio": round(elapsed / limit, 2),
    }


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--sim-speed", type=float, default=40.0)
    ap.add_argument("--quick", action="store_true", help="fewer samples")
    ap.add_argument("--json", type=Path, default=OUT / "station.json", help="where to write the results")
    args = ap.parse_args()
    n_lat = 200 if args.quick else 1000
    n_flood = 1000 if args.quick else 2000  # 2 events per line stay within a client queue (5000)
    args.json.parent.mkdir(parents=True, exist_ok=True)
    results: dict[str, Any] = {
        "generated_at": time.time(),
        "host_cpus": os.cpu_count(),
        "load_average_at_start": os.getloadavg(),
    }
    with tempfile.TemporaryDirectory() as tmpdir:
        tmp = Path(tmpdir)
        espb = ScriptedEspb()
        proc, base = start_station(
            ["--serial", f"socket://127.0.0.1:{espb.port}", "--status-poll", "3"], tmp / "s.sqlite3"
        )
        try:
            lat1 = asyncio.run(ws_latency(base, espb, 1, n_lat, 200))
            lat50 = asyncio.run(ws_latency(base, espb, 50, n_lat // 2, 50))
            tp = asyncio.run(throughput(base, espb, 50, n_flood))
            results["ws_latency_ms"] = {"1": lat1, "50": lat50}
            results["reader_throughput"] = tp
            if not SIM.is_file():
                results["download"] = download_ratio_scripted(base, espb, 60)
        finally:
            proc.terminate()
            proc.wait(timeout=10)
        if SIM.is_file():
            flash = fly_mission(tmp, args.sim_speed)
            results["download"] = download_ratio_sim(tmp, flash, 1)
            results["download_line_full"] = download_ratio_sim(tmp, flash, args.sim_speed)
    results["download_ratio_to_line_limit"] = results["download"]["ratio"]
    args.json.write_text(json.dumps(results, indent=2) + "\n")

    lat = results["ws_latency_ms"]
    dl = results["download"]
    rows = [
        (
            "WS latency, 1 client",
            f"p50 {lat['1']['p50']} ms, p99 {lat['1']['p99']} ms ({lat['1']['samples']} lines)",
        ),
        (
            "WS latency, 50 clients",
            f"p50 {lat['50']['p50']} ms, p99 {lat['50']['p99']} ms ({lat['50']['samples']} samples)",
        ),
        (
            "serial reader, 50 clients",
            f"{tp['reader_lines_per_s']} lines/s, {tp['reader_bytes_per_s']} B/s "
            f"({tp['vs_line_limit']}x the 11520 B/s line; "
            f"{tp['clients_dropped_as_too_slow']} slow clients dropped)",
        ),
        (
            "download vs line limit",
            f"{dl['ratio']}x ({dl['records']} records, {dl['bytes']} B in {dl['elapsed_s']} s; "
            f"limit {dl['line_limit_s']} s; {dl['source']})",
        ),
    ]
    for key, label in (("download", "1x"), ("download_line_full", "line full")):
        d = results.get(key)
        if d is None or "status_during_download" not in d:
            continue
        idle, busy = d["status_idle"], d["status_during_download"]
        if key == "download_line_full":
            rows.append(
                (
                    "download, line full",
                    f"{d['ratio']}x ({d['bytes']} B in {d['elapsed_s']} s, line {d['line_use']} used; "
                    f"{d['records']} records, complete {d['complete']}; {d['source']})",
                )
            )
        rows.append(
            (
                f"STATUS round trip, {label}",
                f"idle p50 {idle['p50_ms']} ms; during the download p50 {busy['p50_ms']} ms, "
                f"max {busy['max_ms']} ms, {busy['no_reply']} of {busy['samples']} unanswered",
            )
        )
    width = max(len(r[0]) for r in rows)
    print(f"{'measure':<{width}}  result")
    for name, value in rows:
        print(f"{name:<{width}}  {value}")
    print(f"-> {args.json}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
