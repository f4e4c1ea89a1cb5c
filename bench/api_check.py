"""The station's API checked against its own OpenAPI document by a property-based API tester.

schemathesis (the dev dependencies' copy) reads /openapi.json of a real `float-station serve` on a
free port with its embedded float-sim at speed, generates requests for every operation (valid ones,
invalid ones, undeclared methods, stateful sequences) and runs `--checks all`: status codes, content
types, headers and bodies must be what the document declares, valid input must be accepted, invalid
input refused with a 4xx, an undeclared method answered 405 with an `Allow` naming exactly the
operation's methods. Nothing is excluded: drills (ESPB unplugged, the pace slowed, faults), GO and the
long jobs run like any other operation, and the 409 / 503 / 504 they cause are in the document.

Usage: .venv/bin/python bench/api_check.py [--examples 25] [--seed 2026] [--max-time 600]
       [--json bench/out/api_check.json]    (make bench-api; tests/property/test_api_document.py
       runs a short seeded slice inside make test)
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import httpx

from float_station.testing import SIM, free_port, stop_process

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "bench" / "out" / "api_check.json"
SCHEMATHESIS = Path(sys.executable).parent / "schemathesis"
CONFIG = ROOT / "bench" / "schemathesis.toml"  # how the checks judge the station, and why
# A drill may slow float-sim to 0.1x and a fit plan waits for its mission: the slowest honest answer
# (GO's ACK timeout, a download's own timeout) stays well inside this.
REQUEST_TIMEOUT_S = 120


def start_station(tmp: Path, speed: float) -> tuple[subprocess.Popen[bytes], str]:
    """`float-station serve` as a user starts it, on a free port, with its embedded float-sim."""
    port = free_port()
    cmd = [str(Path(sys.executable).parent / "float-station"), "serve", "--port", str(port)]
    cmd += ["--db", str(tmp / "station.sqlite3"), "--sim-data-dir", str(tmp / "sim")]
    cmd += ["--sim-speed", f"{speed:g}", "--log-level", "warning"]
    log = (tmp / "station.log").open("wb")
    proc = subprocess.Popen(
        cmd, stdout=log, stderr=subprocess.STDOUT, env={**os.environ, "FLOAT_SIM": str(SIM)}
    )
    base = f"http://127.0.0.1:{port}"
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:
        try:
            body = httpx.get(base + "/api/v1/status", timeout=2).json()
            if body["serial"]["connected"] and body["bridge"] is not None:
                return proc, base
        except (httpx.HTTPError, ValueError, KeyError):
            pass
        if proc.poll() is not None:
            raise RuntimeError((tmp / "station.log").read_text(errors="replace")[-2000:])
        time.sleep(0.2)
    stop_process(proc)
    raise TimeoutError("station did not come up within 60 s")


def run(examples: int, seed: int, max_time: float, speed: float, workdir: Path) -> dict[str, Any]:
    proc, base = start_station(workdir, speed)
    report = workdir / "schemathesis.json"
    cmd = [str(SCHEMATHESIS), "--config-file", str(CONFIG), "run", f"{base}/openapi.json", "--checks", "all"]
    cmd += ["--max-examples", str(examples), "--seed", str(seed), "--generation-deterministic"]
    cmd += ["--max-time", f"{max_time:g}", "--request-timeout", str(REQUEST_TIMEOUT_S)]
    cmd += ["--workers", "1", "--continue-on-failure", "--no-color", "--suppress-health-check", "all"]
    cmd += ["--report", "json", "--report-json-path", str(report)]
    t0 = time.monotonic()
    try:
        done = subprocess.run(cmd, capture_output=True, text=True, timeout=max_time + 600)
    finally:
        stop_process(proc)
    elapsed = time.monotonic() - t0
    result = summarise(json.loads(report.read_text()) if report.is_file() else {})
    result.update(
        {
            "examples_per_operation": examples,
            "seed": seed,
            "sim_speed": speed,
            "max_time_s": max_time,
            "elapsed_s": round(elapsed, 1),
            "exit_code": done.returncode,
            "output_tail": done.stdout[-6000:] + done.stderr[-2000:],
        }
    )
    return result


def summarise(report: dict[str, Any]) -> dict[str, Any]:
    """Unique failures, by check, from schemathesis's JSON run report (each failure group names its
    check's code and title, how many unique failures it had and the operations)."""
    groups = [f for f in report.get("failures", []) if isinstance(f, dict)]
    by_check = {f"{f.get('code')} {f.get('title')}": int(f.get("count", 0)) for f in groups}
    cases = report.get("test_cases", {})
    return {
        "operations": _tested(report),
        "test_cases": cases.get("generated"),
        "failures": cases.get("unique_failures", sum(by_check.values())),
        "failures_by_check": dict(sorted(by_check.items())),
        "failure_groups": groups,
        "phases": report.get("phases"),
        "stop_reason": report.get("stop_reason"),
        "errors": report.get("errors", []),
        "schemathesis_version": report.get("schemathesis_version"),
    }


def _tested(report: dict[str, Any]) -> int | None:
    ops = report.get("operations")
    if isinstance(ops, int):
        return ops
    if isinstance(ops, dict):
        return ops.get("tested", ops.get("selected"))
    return len(report["valid_rates"]) if isinstance(report.get("valid_rates"), dict) else None


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--examples", type=int, default=25, help="examples per operation (default 25)")
    ap.add_argument("--seed", type=int, default=2026)
    ap.add_argument("--max-time", type=float, default=1200.0, help="schemathesis's time budget, s")
    ap.add_argument("--speed", type=float, default=20.0, help="float-sim's pace (--sim-speed)")
    ap.add_argument("--json", type=Path, default=OUT)
    args = ap.parse_args(argv)
    if not SIM.is_file():
        print(f"error: {SIM} not built: run `make build`", file=sys.stderr)
        return 2
    with tempfile.TemporaryDirectory(prefix="api-check-") as tmp:
        result = run(args.examples, args.seed, args.max_time, args.speed, Path(tmp))
    args.json.parent.mkdir(parents=True, exist_ok=True)
    args.json.write_text(json.dumps(result, indent=2) + "\n")
    print(
        f"{result['operations']} operations, {args.examples} examples each, seed {args.seed}, "
        f"{result['elapsed_s']} s: {result['failures']} failures"
    )
    for check, n in result["failures_by_check"].items():
        print(f"  {check:40s} {n}")
    print(f"written {args.json}")
    return 0 if result["failures"] == 0 and result["exit_code"] == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
