"""The twin's prediction: the fitted float (report.scenario) flown in float-sim with the settings the
float flew the mission with (its float profile recorded at GO: PROFILE_SET, the controller, every
CASCADE_SET field), closed loop from GO, so its top depth can be drawn beside the measured one. Unlike
the refitted plant (each 10-s window restarted from its own fitted state) nothing is reset: the gap is
what the twin gets wrong over the whole mission."""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np

from ..contract_gen import FLOAT_PROFILE
from ..protocol import COMMANDS_BY_NAME
from . import log as fitlog
from . import report, simrun
from .model import FitResult


def flown_setup(profile: Mapping[str, Any]) -> list[str]:
    """The command lines that configure a float as ``profile`` says (the ones a twin needs to fly)."""
    lines: list[str] = []
    plan = [p.name for p in COMMANDS_BY_NAME["PROFILE_SET"].params]
    if all(isinstance(profile.get(n), int | float) for n in plan):
        lines.append("PROFILE_SET " + " ".join(f"{float(profile[n]):.6g}" for n in plan))
    if isinstance(profile.get("controller"), str):
        lines.append(f"CONTROLLER_SET {profile['controller']}")
    for f in FLOAT_PROFILE["fields"]:
        v = profile.get(f["name"])
        if f["set_by"] == "CASCADE_SET" and isinstance(v, int | float) and math.isfinite(v):
            lines.append(f"CASCADE_SET {f['name']} {float(v):.6g}")
    return lines


def predict(result: FitResult, setup: list[str], seed: int = 1) -> dict[str, Any]:
    """The twin's top depth on the measured samples' times, and how far it is from them."""
    scenario = report.scenario(result, "twin")
    run = simrun.run(scenario, setup, seed=seed)
    twin = fitlog.from_csv_text(run.flash_csv, "twin", result.params.water_density_kg_m3)
    inside = (result.t_s >= twin.t_s[0]) & (result.t_s <= twin.t_s[-1])
    at = np.interp(result.t_s[inside], twin.t_s, twin.top_m)
    err = at - result.measured_top_m[inside]
    return {
        "t_s": twin.t_s.tolist(),
        "top_m": twin.top_m.tolist(),
        "rms_m": float(np.sqrt(np.mean(err**2))) if err.size else None,
        "max_m": float(np.max(np.abs(err))) if err.size else None,
        "setup_lines": len(setup),
    }
