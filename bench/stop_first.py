"""STOP-first benchmark (not a test, issue 22): the operator's STOP latency, and another command's, under
the loads that once held STOP back for minutes. Writes bench/out/stop_first.json and prints a table.

The station runs as `float-station serve --host 0.0.0.0` (a process of its own) on a scripted ESPB over
TCP that answers like ESPB (each command's ACK, FLOAT_IDLE 50 ms later; LISTENING replays records
paced at 115 200 baud, 8N1, and STOP ends a replay as ESPA does). The database is seeded with 8
missions of 3000 records and their journal. Phases, each ``--seconds`` long:

- quiet: nothing else;
- watchers: 8 watchers on this machine's LAN address (another computer, no token) each GET the replay
  of one of the 8 missions in a loop (once more sessions than the cache kept, so each ask rebuilt one;
  now each is built once, and sends are charged against the watcher's budget: 429, Retry-After);
- fits: 6 concurrent fits from the operator (POST /fit/csv of a float-sim flight's log), again as each ends;
- download: POST /missions/download of a 10 000-record log, paced as the line carries it (each of the
  operator's STOPs ends it with the records kept; the operator asks again and the station resumes
  with LISTENING_FROM);
- all: the three at once.

The operator, on 127.0.0.1, sends STOP every 0.5 s and, outside the download (where any other command is
refused by design while the replay executes), PROFILE_GET after it. Latency is request to HTTP answer;
"refused" counts every STOP not answered 200. Goals: STOP p99 <= 250 ms, max <= 1 s, 0 refused; other
commands p99 <= 1 s.

Usage: .venv/bin/python bench/stop_first.py [--seconds 20] [--quick] [--json bench/out/stop_first.json]
"""

from __future__ import annotations

import argparse
import contextlib
import json
import os
import socket
import sqlite3
import subprocess
import sys
import tempfile
import threading
import time
from collections import Counter
from pathlib import Path
from typing import Any

import httpx

sys.path.insert(0, str(Path(__file__).resolve().parent))
from station_bench import OUT, pct  # noqa: E402

from float_station.protocol import COMMANDS_BY_NAME  # noqa: E402
from float_station.testing import free_port, lan_address, seed_downloads, socket_lines  # noqa: E402

BYTE_S = 10 / 115200  # one byte on the line, 8N1
RECORD = (
    '{{"company_number":"EX01","profile_id":{p},"time_s":{t:.2f},"pressure_kpa":{kpa:.2f},'
    '"depth_m":{d:.2f},"phase":"{ph}","sensor_depth_m":{sd:.2f},"seq":{seq},"kind":"judge",'
    '"depth_top_m":{d:.2f},"depth_bottom_m":{b:.2f}}}'
)


def record(seq: int) -> str:
    d = 2.2 if seq % 200 < 100 else 0.4
    return RECORD.format(
        p=1 + (seq // 1000) % 2,
        t=5.0 * seq,
        kpa=101.3 + 9.8 * d,
        d=d,
        ph="hold_deep",
        sd=d,
        seq=seq,
        b=d + 0.6,
    )


class Espb:
    """Scripted ESPB: STATUS, each command's ACK then FLOAT_IDLE, paced LISTENING / LISTENING_FROM."""

    STATUS = "CONNECTED | AUTO_MODE_NO | CONN_OK | BATTERY: 12450 | RSSI: -63"

    def __init__(self, records: int) -> None:
        self.records = records
        self._srv = socket.socket()
        self._srv.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        self._srv.bind(("127.0.0.1", 0))
        self._srv.listen(1)
        self.port = self._srv.getsockname()[1]
        self._client: socket.socket | None = None
        self._lock = threading.Lock()
        self._stream = 0  # generation of the replay being sent; a new one (or STOP) ends the old
        threading.Thread(target=self._run, daemon=True).start()

    @property
    def url(self) -> str:
        return f"socket://127.0.0.1:{self.port}"

    def send(self, line: str) -> None:
        with self._lock, contextlib.suppress(OSError):  # the station has gone at the end of the run
            if self._client is not None:
                self._client.sendall(line.encode() + b"\r\n")

    def _run(self) -> None:
        while True:
            c, _ = self._srv.accept()
            c.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
            self._client = c
            for raw in socket_lines(c):
                self._on(raw.decode().strip())

    def _on(self, line: str) -> None:
        name = line.split(" ", 1)[0]
        if name == "STATUS":
            self.send(self.STATUS)
            return
        spec = COMMANDS_BY_NAME.get(name)
        if spec is None:
            return
        self._stream += 1
        if name in ("LISTENING", "LISTENING_FROM"):
            first = int(line.split()[1]) if name == "LISTENING_FROM" else 0
            threading.Thread(target=self._replay, args=(self._stream, first), daemon=True).start()
            return
        self.send(spec.ack)
        if name == "PROFILE_GET":
            self.send('{"type":"profile","company_number":"EX01"}')
        threading.Timer(0.05, self.send, args=("FLOAT_IDLE",)).start()

    def _replay(self, gen: int, first: int) -> None:
        t = time.perf_counter()
        for seq in range(first, self.records):
            if gen != self._stream:
                return  # STOP, or another replay
            line = record(seq)
            t += (len(line) + 2) * BYTE_S
            time.sleep(max(0.0, t - time.perf_counter()))
            self.send(line)
        if gen == self._stream:
            self.send("STOP_DATA")
            self.send("FLOAT_IDLE_W_DATA")


def start_station(args: list[str], db: Path, log: Path) -> tuple[subprocess.Popen[bytes], str]:
    """`float-station serve` with its log in a file (a pipe nobody reads would fill and block it)."""
    port = free_port()
    cmd = [sys.executable, "-m", "float_station.cli", "serve", "--port", str(port), "--db", str(db)]
    cmd += ["--log-level", "warning", *args]
    with log.open("wb") as err:
        proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=err)
    base = f"http://127.0.0.1:{port}"
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:
        with contextlib.suppress(httpx.HTTPError, ValueError, KeyError, TypeError):
            if httpx.get(base + "/api/v1/status", timeout=2).json()["bridge"] is not None:
                return proc, base
        if proc.poll() is not None:
            raise RuntimeError(log.read_text()[-2000:])
        time.sleep(0.2)
    proc.terminate()
    raise TimeoutError("station did not come up")


def seed(db: Path, missions: int, records: int) -> None:
    """Missions an hour apart, each stored a second after its download ended (as the station stores
    one), so each replay's session is its own 3000 records. (Stored all at seeding time, the first
    mission's session reached to now: a replay of all 8 downloads, 24 000 records.)"""
    seed_downloads(db, [[record(i) for i in range(records)] for _ in range(missions)], port="bench")


def fit_log() -> bytes:
    """A real flight's log to fit: float-sim flying the fitting test plan (fit/plan.py)."""
    from float_station.fit import plan, simrun

    run = simrun.run({"name": "bench"}, [*plan.PLAN_CASCADE, plan.PLAN_PROFILE], seed=7)
    return run.flash_csv.encode()


class Load:
    def __init__(self) -> None:
        self.stop = threading.Event()
        self.codes: Counter[str] = Counter()
        self.lock = threading.Lock()
        self.threads: list[threading.Thread] = []

    def count(self, what: str) -> None:
        with self.lock:
            self.codes[what] += 1

    def spawn(self, fn: Any, *args: Any) -> None:
        t = threading.Thread(target=fn, args=args, daemon=True)
        t.start()
        self.threads.append(t)

    def end(self) -> None:
        self.stop.set()
        for t in self.threads:
            t.join(timeout=5)  # a download still running is left to the station


def watchers(load: Load, remote: str, missions: list[int]) -> None:
    def watch(i: int) -> None:
        with httpx.Client(base_url=remote, timeout=120) as c:
            n = i
            while not load.stop.is_set():
                try:
                    r = c.get(f"/missions/{missions[n % len(missions)]}/replay")
                    load.count(f"replay {r.status_code}")
                    if r.status_code == 429:
                        time.sleep(float(r.headers.get("retry-after", "1")))
                except httpx.HTTPError as exc:
                    load.count(f"replay {type(exc).__name__}")
                n += 1

    for i in range(8):
        load.spawn(watch, i)


def fits(load: Load, base: str, log: bytes) -> None:
    def fit() -> None:
        with httpx.Client(base_url=base, timeout=60) as c:
            while not load.stop.is_set():
                r = c.post(
                    "/fit/csv", params={"name": "bench"}, content=log, headers={"Content-Type": "text/csv"}
                )
                load.count(f"fit {r.status_code}")
                if r.status_code != 200:
                    time.sleep(1)
                    continue
                job = r.json()
                while job["state"] == "running" and not load.stop.is_set():
                    time.sleep(0.5)
                    job = c.get(f"/fit/jobs/{job['id']}").json()
                load.count(f"fit {job['state']}")

    for _ in range(6):
        load.spawn(fit)


def download(load: Load, base: str) -> None:
    """The operator's download: STOP ends it with the records kept, so the operator asks again (the
    station resumes with LISTENING_FROM) until it is complete or the phase ends."""

    def run() -> None:
        with httpx.Client(base_url=base, timeout=600) as c:
            while not load.stop.is_set():
                r = c.post("/missions/download", params={"timeout_s": 600})
                body = r.json() if r.headers.get("content-type", "").startswith("application/json") else {}
                load.count(f"download {r.status_code}{' stopped' if body.get('stopped') else ''}")
                load.codes["download records"] = int(body.get("record_count") or 0)
                if body.get("complete"):
                    return
                if r.status_code == 409:  # a STOP still in flight: ask again once it is done
                    load.stop.wait(0.05)

    load.spawn(run)


def operator(base: str, seconds: float, others: bool, sent: list[tuple[float, float]]) -> dict[str, Any]:
    """The operator's probes; each STOP's (asked, answered) wall-clock times are appended to ``sent``."""
    stop_ms: list[float] = []
    other_ms: list[float] = []
    stop_codes: Counter[str] = Counter()
    other_codes: Counter[str] = Counter()
    end = time.monotonic() + seconds
    with httpx.Client(base_url=base, timeout=60) as c:
        while time.monotonic() < end:
            t0, w0 = time.perf_counter(), time.time()
            try:
                stop_codes[str(c.post("/commands/STOP").status_code)] += 1
            except httpx.HTTPError as exc:
                stop_codes[type(exc).__name__] += 1
            stop_ms.append((time.perf_counter() - t0) * 1000)
            sent.append((w0, time.time()))
            time.sleep(0.15)  # STOP's FLOAT_IDLE comes 50 ms after its ACK
            if others:
                t0 = time.perf_counter()
                try:
                    other_codes[str(c.post("/commands/PROFILE_GET").status_code)] += 1
                except httpx.HTTPError as exc:
                    other_codes[type(exc).__name__] += 1
                other_ms.append((time.perf_counter() - t0) * 1000)
                time.sleep(0.15)
            time.sleep(0.2)
    return {"stop": stats(stop_ms, stop_codes), "other": stats(other_ms, other_codes) if others else None}


def stop_split(db: Path, sent: list[tuple[float, float]]) -> dict[str, Any]:
    """Where each STOP's time went, from the station's journal (same clock: this machine's): asked ->
    written to ESPB (the station's HTTP and event loop), written -> ACK read (ESPB and the reader
    thread), ACK read -> answered (the loop waking the request, the reply). p50 / p99 / max in ms."""
    if not sent:
        return {}
    ack = COMMANDS_BY_NAME["STOP"].ack
    with contextlib.closing(sqlite3.connect(db)) as con:
        rows = con.execute(
            "SELECT ts, direction, text FROM journal"
            " WHERE ts >= ? AND ts <= ? AND text IN ('STOP', ?) ORDER BY id",
            (sent[0][0] - 1, sent[-1][1] + 1, ack),
        ).fetchall()
    tx = [ts for ts, d, t in rows if d == "tx" and t == "STOP"]
    rx = [ts for ts, d, t in rows if d == "rx" and t == ack]
    parts: dict[str, list[float]] = {"asked_to_written": [], "written_to_ack": [], "ack_to_answered": []}
    for asked, answered in sent:
        written = next((x for x in tx if asked <= x <= answered), None)
        acked = next((x for x in rx if written is not None and written <= x <= answered), None)
        if written is None or acked is None:
            continue
        parts["asked_to_written"].append((written - asked) * 1000)
        parts["written_to_ack"].append((acked - written) * 1000)
        parts["ack_to_answered"].append((answered - acked) * 1000)
    return {
        k: {"p50_ms": round(pct(v, 50), 1), "p99_ms": round(pct(v, 99), 1), "max_ms": round(max(v), 1)}
        for k, v in parts.items()
        if v
    }


def stats(ms: list[float], codes: Counter[str]) -> dict[str, Any]:
    return {
        "n": len(ms),
        "p50_ms": round(pct(ms, 50), 1),
        "p99_ms": round(pct(ms, 99), 1),
        "max_ms": round(max(ms), 1) if ms else None,
        "refused": sum(v for k, v in codes.items() if k != "200"),
        "codes": dict(codes),
    }


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seconds", type=float, default=20.0, help="operator probes per phase")
    ap.add_argument("--quick", action="store_true", help="8 s phases, 1000-record missions")
    ap.add_argument("--json", type=Path, default=OUT / "stop_first.json")
    ap.add_argument("--phases", default="quiet,watchers,fits,download,all", help="which, comma-separated")
    args = ap.parse_args()
    seconds = 8.0 if args.quick else args.seconds
    per_mission = 1000 if args.quick else 3000
    lan = lan_address()
    if lan is None:
        print("no non-loopback IPv4 address: no other computer to watch from", file=sys.stderr)
        return 1
    load_before = os.getloadavg()
    wanted = args.phases.split(",")
    log = fit_log() if {"fits", "all"} & set(wanted) else b""
    espb = Espb(records=10_000)
    phases: dict[str, Any] = {}
    sent: dict[str, list[tuple[float, float]]] = {}
    with tempfile.TemporaryDirectory() as tmp:
        db = Path(tmp) / "station.sqlite3"
        seed(db, 8, per_mission)
        station_log = Path(tmp) / "station.log"
        proc, base = start_station(["--host", "0.0.0.0", "--serial", espb.url], db, station_log)
        api = base + "/api/v1"
        remote = api.replace("127.0.0.1", lan)
        try:
            missions = [m["id"] for m in httpx.get(api + "/missions", timeout=60).json()]
            plan = {
                "quiet": (False, False, False),
                "watchers": (True, False, False),
                "fits": (False, True, False),
                "download": (False, False, True),
                "all": (True, True, True),
            }
            for name, (w, f, d) in plan.items():
                if name not in wanted:
                    continue
                load = Load()
                if w:
                    watchers(load, remote, missions)
                if f:
                    fits(load, api, log)
                if d:
                    download(load, api)
                time.sleep(1.0)  # the load is under way first
                sent[name] = []
                row = operator(api, seconds, not d, sent[name])
                row["load"] = dict(load.codes)
                row["loadavg_1min"] = round(os.getloadavg()[0], 2)
                load.end()
                phases[name] = row
                print(f"{name:9} STOP {row['stop']}  other {row['other']}  load {row['load']}", flush=True)
                time.sleep(1.0)
        finally:
            t0 = time.monotonic()
            proc.terminate()
            try:
                proc.wait(timeout=30)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()
            stopped_s = round(time.monotonic() - t0, 2)
            log_tail = station_log.read_text(errors="replace")[-3000:]
        for name, times in sent.items():
            phases[name]["stop_split"] = stop_split(db, times)
    result = {
        "goals": {"stop_p99_ms": 250, "stop_max_ms": 1000, "stop_refused": 0, "other_p99_ms": 1000},
        "records_per_mission": per_mission,
        "download_records": 10_000,
        "seconds_per_phase": seconds,
        "loadavg_before": [round(x, 2) for x in load_before],
        "loadavg_after": [round(x, 2) for x in os.getloadavg()],
        "cpus": os.cpu_count(),
        "phases": phases,
        "sigterm_to_exit_s": stopped_s,
    }
    args.json.parent.mkdir(parents=True, exist_ok=True)
    args.json.write_text(json.dumps(result, indent=2) + "\n")
    print(
        f"{'phase':9} {'STOP p50':>9} {'p99':>7} {'max':>7} {'refused':>8}   {'other p99':>9} {'refused':>8}"
    )
    for name, row in phases.items():
        s, o = row["stop"], row["other"] or {}
        print(
            f"{name:9} {s['p50_ms']:>9} {s['p99_ms']:>7} {s['max_ms']:>7} {s['refused']:>8}   "
            f"{o.get('p99_ms', '-'):>9} {o.get('refused', '-'):>8}"
        )
    for name, row in phases.items():
        split = "  ".join(
            f"{k} {v['p50_ms']}/{v['p99_ms']}/{v['max_ms']}" for k, v in row["stop_split"].items()
        )
        print(f"{name:9} STOP split (p50/p99/max ms): {split}")
    print(f"SIGTERM to exit: {stopped_s} s")
    if log_tail.strip():
        print("station log (tail):\n" + log_tail)
    print(f"load average before {result['loadavg_before']}, after {result['loadavg_after']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
