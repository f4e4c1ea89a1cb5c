"""float-sim speed benchmark (not a test): how much faster than real time a headless mission flies.

Runs `build/float-sim run --go` on the default scenario for several seeds, pinned to one core when
`taskset` exists, and reports simulated seconds per wall second two ways: the simulator's own
measurement of its loop (`timing.speed_factor`) and the whole process from outside (start-up and
report included). Writes bench/out/sim.json and prints a table.

Usage: .venv/bin/python bench/sim_bench.py [--runs 10] [--json bench/out/sim.json]
"""

from __future__ import annotations

import argparse
import json
import shutil
import statistics
import time
from pathlib import Path

from float_station.testing import SIM, headless_run

REPO = Path(__file__).resolve().parents[1]


def fly(seed: int) -> dict:
    pin = ["taskset", "-c", "0"] if shutil.which("taskset") else []
    start = time.perf_counter()
    report, _ = headless_run("--seed", str(seed), "--csv", "none", "--quiet", prefix=pin)
    wall = time.perf_counter() - start
    return {
        "seed": seed,
        "sim_time_s": report["sim_time_s"],
        "mission_time_s": report["mission_time_s"],
        "pass": report["verdict"]["pass"],
        "loop_speed_factor": report["timing"]["speed_factor"],
        "process_wall_s": wall,
        "process_speed_factor": report["sim_time_s"] / wall,
    }


def summary(values: list[float]) -> dict:
    return {"median": statistics.median(values), "min": min(values), "max": max(values)}


def main() -> int:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--runs", type=int, default=10)
    parser.add_argument("--json", type=Path, default=REPO / "bench" / "out" / "sim.json")
    args = parser.parse_args()
    if not SIM.exists():
        raise SystemExit(f"{SIM} is missing: run `make build` first")

    runs = [fly(seed) for seed in range(1, args.runs + 1)]
    result = {
        "scenario": "default",
        "runs": len(runs),
        "pinned_to_one_core": bool(shutil.which("taskset")),
        "loop_speed_factor": summary([r["loop_speed_factor"] for r in runs]),
        "process_speed_factor": summary([r["process_speed_factor"] for r in runs]),
        "sim_time_s": summary([r["sim_time_s"] for r in runs]),
        "passed": sum(r["pass"] for r in runs),
        "per_run": runs,
    }
    args.json.parent.mkdir(parents=True, exist_ok=True)
    args.json.write_text(json.dumps(result, indent=2) + "\n")

    print(f"float-sim headless missions (default scenario, {len(runs)} seeds, one core)")
    print(f"{'figure':<38}{'median':>10}{'min':>10}{'max':>10}")
    for key, label in [
        ("loop_speed_factor", "speed factor (simulator loop)"),
        ("process_speed_factor", "speed factor (whole process)"),
        ("sim_time_s", "simulated seconds per run"),
    ]:
        s = result[key]
        print(f"{label:<38}{s['median']:>10.0f}{s['min']:>10.0f}{s['max']:>10.0f}")
    print(f"MATE verdict passed: {result['passed']}/{len(runs)}")
    print(f"JSON: {args.json}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
