"""Runs float-sim headless (`float-sim run`) on a scenario: the firmware's own code path in
float-sim's world. Used by the rehearsal, the fitting test plan's rehearsal and bench-fit."""

from __future__ import annotations

import json
import os
import subprocess
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from .plant import REPO

FLASH_CSV = Path("flash/mission/current_profile.csv")  # config.h FLASH_LOG_PATH under --data-dir


class SimRunError(RuntimeError):
    pass


@dataclass
class SimRun:
    report: dict[str, Any]
    flash_csv: str  # the float's own log (what DUMP_LOG prints), with the 1-Hz sample rows
    truth_csv: str  # float-sim's ground truth, 10 Hz


def sim_binary() -> Path:
    return Path(os.environ.get("FLOAT_SIM", REPO / "build" / "float-sim"))


def run(
    scenario: dict[str, Any],
    setup: list[str],
    *,
    seed: int | None = None,
    go: bool = True,
    sets: tuple[str, ...] = (),
    binary: Path | None = None,
    timeout_s: float = 300.0,
) -> SimRun:
    """Flies `scenario` with `setup` command lines before GO; returns the report and both CSVs."""
    exe = binary or sim_binary()
    if not exe.is_file():
        raise SimRunError(f"float-sim not found at {exe}: run `make build` (or set FLOAT_SIM)")
    sc = json.loads(json.dumps(scenario))
    sc.setdefault("run", {})["setup"] = list(setup)
    with tempfile.TemporaryDirectory(prefix="float-fit-") as tmp:
        d = Path(tmp)
        (d / "scenario.json").write_text(json.dumps(sc))
        args = [str(exe), "run", "--scenario", str(d / "scenario.json"), "--quiet"]
        args += [
            "--data-dir",
            str(d / "data"),
            "--report",
            str(d / "report.json"),
            "--csv",
            str(d / "truth.csv"),
        ]
        if go:
            args.append("--go")
        if seed is not None:
            args += ["--seed", str(seed)]
        for s in sets:
            args += ["--set", s]
        proc = subprocess.run(args, capture_output=True, text=True, timeout=timeout_s, check=False)
        if proc.returncode != 0:
            raise SimRunError(f"float-sim failed ({proc.returncode}): {proc.stderr.strip()[-400:]}")
        flash = d / "data" / FLASH_CSV
        return SimRun(
            report=json.loads((d / "report.json").read_text()),
            flash_csv=flash.read_text() if flash.is_file() else "",
            truth_csv=(d / "truth.csv").read_text(),
        )
