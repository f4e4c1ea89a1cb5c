"""Fault-matrix rows of the float profile (issue 21), beside bench/faults.py (one of its PRODUCERS).

* "ESPA reset at random moments x N (population floats)": N headless missions (`float-sim run --go`),
  each on one of 10 floats drawn from bench/control's population (`control_bench --scenario-float I`:
  the float's truth, and its team's CASCADE_SET configuration as run.setup, sent over ESPB's serial
  before GO), with one ESPA reset at a uniform moment of the mission. The float persists its profile,
  so the rebooted ESPA flies the same float; before issue 21 it fell back to the compiled-in float.
  Judged by float-sim's ground truth: MATE pass, records lost (flash rows never downloaded), ice.
* "power cut while writing the profile x N": one population float's setup, then one more CASCADE_SET
  (the new profile); float-sim's `profile_power_cut` fault cuts ESPA's power after byte k of that
  write (k spread over the whole record), ESPA boots again and flies its mission. The profile it
  boots with (its hash, from the boot line) must be the old one or the new one, never anything else.

    .venv/bin/python bench/faults_profile.py [--quick]     # prints the rows as JSON
"""

from __future__ import annotations

import json
import random
import re
import subprocess
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "server"))

from float_station import float_profile as fp  # noqa: E402
from float_station.testing import flash_seqs, headless_run  # noqa: E402

CONTROL_BENCH = ROOT / "build" / "bench" / "control" / "control_bench"
POPULATION_SEED = 1  # bench/control's default population (make bench-control)
FLOATS = 10


def population_floats(n: int = FLOATS, seed: int = 21) -> list[int]:
    """Which of bench/control's 300 floats the rows fly (drawn once, reproducibly)."""
    return sorted(random.Random(seed).sample(range(300), n))


def write_scenario(index: int, path: Path) -> Path:
    out = subprocess.run(
        [
            str(CONTROL_BENCH),
            "--seed",
            str(POPULATION_SEED),
            "--controllers",
            "cascade",
            "--scenario-float",
            str(index),
        ],
        check=True,
        capture_output=True,
        text=True,
    )
    path.write_text(out.stdout)
    return path


COMMIT_RE = re.compile(r"^\[t=([0-9.]+)\] \[espa\] # commit (\w+) seq (\d+)")
BOOT_RE = re.compile(r"\[espa\] # ESPA boot: .* profile ([0-9a-f]{8}) \(([^)]*)\)")
# The record ESPA writes (firmware profile_store.h): a 16-byte header, the payload, a CRC-32.
RECORD_BYTES = 16 + sum(16 if f.type == "text" else 4 for f in fp.FIELDS) + 4
NEW_LINE = "CASCADE_SET v_max_mps 0.12"  # the write the power cut interrupts


def run_log(scenario: Path, faults: list[str], seed: int, data_dir: str) -> tuple[dict[str, Any], list[str]]:
    """A headless mission of `scenario` with `faults`: the report and ESPA's log."""
    args = ["--csv", "none", "--data-dir", data_dir, "--scenario", str(scenario)]
    args += ["--seed", str(seed), "--set", "run.go_at_s=25", "--set", "run.max_sim_s=900"]
    for f in faults:
        args += ["--fault", f]
    return headless_run(*args)


def hash_after(setup: list[str]) -> str:
    """The profile hash ESPA holds after these CASCADE_SET lines on the defaults (float32 values)."""
    values = fp.defaults()
    for line in setup:
        _, name, value = line.split()
        values[name] = float(value)
    return fp.profile_hash(values)


@dataclass
class Tally:
    """A row's missions added up: MATE passes, ice contacts, records brought and lost, downloads done."""

    runs: int = 0
    mate_pass: int = 0
    ice: int = 0
    lost: int = 0
    records: int = 0
    complete: int = 0

    def add(self, rep: dict[str, Any], have: set[int]) -> bool:
        """One mission's report and the seqs its flash held; True when it passed the MATE rules."""
        p, verdict = rep["packets"], rep["verdict"]
        self.runs += 1
        self.mate_pass += bool(verdict["pass"])
        self.ice += len(rep["ice_contacts"])
        self.lost += max(0, len(have) - p["downloaded"])
        self.records += p["downloaded"]
        self.complete += bool(p["stop_data"])
        return bool(verdict["pass"])

    def columns(self) -> dict[str, Any]:
        return {
            "commands": self.runs,  # one mission per run
            "duplicates": 0,
            "lost_commands": 0,
            "records_lost": self.lost,
            "records": self.records,
            "ice_contacts": self.ice,
            "mate_pass": self.mate_pass,
            "download_complete": self.complete == self.runs,
            "recovery_s": None,
        }


def power_cut_row(runs: int) -> dict[str, Any]:
    index = population_floats(1, seed=5)[0]
    tally = Tally()
    got = {"old": 0, "new": 0, "other": 0}
    others: list[str] = []
    with tempfile.TemporaryDirectory(prefix="faults-cut-") as work:
        scenario = write_scenario(index, Path(work) / "float.json")
        doc = json.loads(scenario.read_text())
        doc["run"]["setup"] = [*doc["run"]["setup"], NEW_LINE]
        scenario.write_text(json.dumps(doc))
        old, new = hash_after(doc["run"]["setup"][:-1]), hash_after(doc["run"]["setup"])
        with tempfile.TemporaryDirectory(prefix="run-", dir=work) as d:
            _, log = run_log(scenario, [], 300, d)
        commits = [float(m.group(1)) for m in map(COMMIT_RE.match, log) if m and m.group(2) == "CASCADE_SET"]
        at = (commits[-2] + commits[-1]) / 2  # after the old profile's last write, before the new one's
        for k in range(runs):
            # bytes 0 .. RECORD_BYTES of the new record reach NVS (all of them: the power goes just after)
            cut = k * RECORD_BYTES // max(1, runs - 1)
            with tempfile.TemporaryDirectory(prefix="run-", dir=work) as d:
                rep, log = run_log(scenario, [f"profile_power_cut@{at:.4f}:0:{cut}"], 300, d)
                have = flash_seqs(Path(d), previous=True)
            boots = [m.group(1) for m in map(BOOT_RE.search, log) if m]
            after = boots[-1] if len(boots) >= 2 else None
            which = "old" if after == old else "new" if after == new else "other"
            got[which] += 1
            if which == "other":
                others.append(f"cut at byte {cut}: booted with {after} ({len(boots)} boots)")
            tally.add(rep, have)
    return {
        "fault": f"power cut while writing the profile x{runs}",
        **tally.columns(),
        "profile_old": got["old"],
        "profile_new": got["new"],
        "profile_other": got["other"],
        "safe_action": "two slots with sequence and CRC: the boot reads the old profile or the new one",
        "notes": [
            f"float {index}, record {RECORD_BYTES} bytes, power cut after byte k = 0..{RECORD_BYTES}",
            *others,
        ],
    }


def fly(scenario: Path, faults: list[str], seed: int, data_dir: str) -> dict[str, Any]:
    return run_log(scenario, faults, seed, data_dir)[0]


def population_resets_row(runs: int, floats: int = FLOATS) -> dict[str, Any]:
    rng = random.Random(21)
    indices = population_floats(floats)
    tally = Tally()
    failed: list[str] = []
    with tempfile.TemporaryDirectory(prefix="faults-profile-") as work:
        scenarios = [write_scenario(i, Path(work) / f"float_{i}.json") for i in indices]
        for k in range(runs):
            f = k % len(indices)
            at = rng.uniform(40.0, 240.0)  # GO at 25 s; the population's missions take 150-250 s
            with tempfile.TemporaryDirectory(prefix="run-", dir=work) as d:
                rep = fly(scenarios[f], [f"espa_reset@{at:.2f}"], 200 + k, d)
                have = flash_seqs(Path(d), previous=True)
            if not tally.add(rep, have):
                failed.append(f"float {indices[f]} reset at {at:.0f} s")
    return {
        "fault": f"ESPA reset at random moments x{runs} (population floats)",
        **tally.columns(),
        "safe_action": "the rebooted ESPA loads the persisted float profile and resumes the same float",
        "notes": [f"floats {indices} of bench/control seed {POPULATION_SEED}", *failed],
    }


def profile_rows(quick: bool) -> list[dict[str, Any]]:
    if not CONTROL_BENCH.exists():
        raise FileNotFoundError(f"{CONTROL_BENCH} not built (make build)")
    return [
        population_resets_row(4 if quick else 40, 2 if quick else FLOATS),
        power_cut_row(4 if quick else 40),
    ]


if __name__ == "__main__":
    print(json.dumps(profile_rows("--quick" in sys.argv), indent=1))
