"""bench-fit: the fit on hidden floats (bench-control's population, every range of docs/physics.md §3).

Per float, all in float-sim's world flying the firmware's own code: (1) the fitting test plan after a
15-min soak, whose flash log (what DUMP_LOG prints: 1-Hz samples, with the Bar02's noise) is fitted
with the station's fit over libfloat_plant.so; (2) the fitted parameters against the hidden truth
(neutral point, authority kb, quadratic drag); (3) a held-out MATE mission (another seed) predicted by
the twin from its recorded piston, and the true float flown again on a third seed against it (the
floor of that measure); (4) the MATE mission flown with the controller tuned from the fit. Each row
also carries what identifiability rests on: the fit's corr(C_d, linear drag), the linear drag's share
of the drag and the plan's true speeds (docs/performance.md). --currents-off and --plan are checks.

  .venv/bin/python bench/fit/fit_bench.py --floats 50 --json bench/out/fit.json
"""

from __future__ import annotations

import argparse
import csv
import io
import json
import math
import statistics
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

from float_station.fit import log as fitlog
from float_station.fit import model, plan, report, simrun, tune, validate
from float_station.fit.plant import REPO, Plant, params_of_scenario

POPULATION = REPO / "build" / "bench" / "fit" / "fit_population"
NEUTRAL_TOL = 0.02
REL_TOL = 0.15
TWIN_RMS_TOL = 0.05


def drag_at(p: Any, speed: float) -> float:
    """Deceleration from drag at `speed`, m/s^2 (quadratic and linear), through the plant library."""
    pl = Plant(p)
    mass = p.syringe_volume_m3 * p.water_density_kg_m3 * 9.80665 / pl.kb_mps2()  # m + m_a
    return pl.drag_per_m() * speed**2 + p.linear_drag_n_s_per_m * speed / mass


def config_value(config: list[str], name: str) -> float:
    for line in config:
        parts = line.split()
        if len(parts) == 3 and parts[1] == name:
            return float(parts[2])
    raise KeyError(name)


def step_offset(truth_csv: str) -> float:
    """Mean believed - true piston position over a run (the homing's TOF offset and missed steps)."""
    rows = list(csv.DictReader(io.StringIO(truth_csv)))
    d = [float(r["believed_u"]) - float(r["true_u"]) for r in rows if float(r["true_top_m"]) > 0.15]
    return float(np.mean(d)) if d else 0.0


def plan_drag_shares(truth_csv: str, p: Any, go_s: float) -> dict[str, float]:
    """The plan's true speeds (float-sim's ground truth, from GO, while moving faster than 3 cm/s) and the
    linear drag's share of the drag force over them: what a fit has to split C_d from b_lin with."""
    rows = [r for r in csv.DictReader(io.StringIO(truth_csv)) if float(r["t_s"]) >= go_s]
    v = np.abs(np.array([float(r["true_velocity_m_s"]) for r in rows]))
    v = v[v > 0.03]
    if v.size == 0:
        return {"speed_max_mps": 0.0, "speed_rms_mps": 0.0, "linear_share": math.nan}
    quad = 0.5 * p.water_density_kg_m3 * p.drag_coefficient * math.pi * p.diameter_m**2 / 4.0
    lin = p.linear_drag_n_s_per_m
    return {
        "speed_max_mps": float(v.max()),
        "speed_rms_mps": float(np.sqrt(np.mean(v**2))),
        "linear_share": float(np.mean(lin * v) / np.mean(quad * v**2 + lin * v)),
    }


def one_float(
    f: dict[str, Any],
    seed: int,
    currents: bool = True,
    plan_lines: tuple[str, ...] = (*plan.PLAN_CASCADE, plan.PLAN_PROFILE),
) -> dict[str, Any]:
    sc, config, drawn = f["scenario"], f["config"], f["drawn"]
    if not currents:  # a check of what the pool's vertical currents cost the fit (--currents-off)
        sc["hydro"]["current_sigma_m_s"] = 0.0
    sc["run"]["go_at_s"] = plan.SOAK_S
    sc["run"]["max_sim_s"] = plan.SOAK_S + 900
    truth = params_of_scenario(sc)
    tp = Plant(truth)
    geo = model.FloatGeometry(
        length_m=truth.length_m,
        diameter_m=truth.diameter_m,
        stroke_ml=truth.syringe_volume_m3 * 1e6,  # the stroke volume: the syringes' size on their barrels
        water_kg_m3=config_value(config, "water_kg_m3"),
    )
    row: dict[str, Any] = {"index": f["index"], "drawn": drawn}
    t0 = time.monotonic()
    run_plan = simrun.run(sc, [*config, *plan_lines], seed=seed)
    lg = fitlog.from_csv_text(run_plan.flash_csv, f"float {f['index']} plan", geo.water_kg_m3)
    row["plan_time_s"] = run_plan.report.get("mission_time_s")
    try:
        res = model.fit(lg, geo)
    except fitlog.FitDataError as exc:
        row["error"] = str(exc)
        return row
    row["fit_wall_s"] = time.monotonic() - t0
    e = res.estimates
    offset = step_offset(run_plan.truth_csv)
    true_b = tp.neutral_u(1.5)
    row["neutral_true"] = true_b
    row["neutral_fit"] = e["neutral_u_1_5m"].value
    row["neutral_sigma"] = e["neutral_u_1_5m"].sigma
    row["piston_offset"] = offset
    row["neutral_err"] = e["neutral_u_1_5m"].value - (true_b + offset)
    row["neutral_err_true_frame"] = e["neutral_u_1_5m"].value - true_b
    row["kb_true"], row["kb_fit"] = tp.kb_mps2(), e["kb_mps2"].value
    row["authority_err_rel"] = e["kb_mps2"].value / tp.kb_mps2() - 1.0
    row["drag_true"], row["drag_fit"] = tp.drag_per_m(), e["drag_per_m"].value
    row["drag_err_rel"] = e["drag_per_m"].value / tp.drag_per_m() - 1.0
    # Quadratic plus linear drag at 0.15 m/s (the legs' speed): what the controller feels.
    row["drag_at_0_15_err_rel"] = drag_at(res.params, 0.15) / drag_at(truth, 0.15) - 1.0
    row["residual_rms_m"] = res.residual_rms_m
    # Identifiability: how the fit's covariance ties C_d to the linear drag, and how much of the drag
    # the linear term is at the speeds the plan reached.
    row["corr_cd_linear"] = res.correlation["ln_drag_coefficient"]["linear_drag"]
    row["linear_drag_true"] = truth.linear_drag_n_s_per_m
    row["linear_drag_fit"] = e["linear_drag_n_s_per_m"].value
    row.update({f"plan_{k}": v for k, v in plan_drag_shares(run_plan.truth_csv, truth, plan.SOAK_S).items()})
    # Held-out: the MATE mission on another seed, with the team's untuned configuration.
    held = simrun.run(sc, config, seed=seed + 1000)
    hl = fitlog.from_csv_text(held.flash_csv, "held-out", geo.water_kg_m3)
    row["twin_open_loop_30s_rms_m"], _ = validate.prediction_rms(res.params, hl)
    # The same mission flown by the same firmware and configuration on the twin (report.scenario).
    twin = simrun.run(report.scenario(res, "twin"), config, seed=seed + 1000)
    row["twin_rms_m"] = validate.closed_loop_rms(
        held.truth_csv,
        twin.truth_csv,
        held.report["events"]["mission_start_s"],
        twin.report["events"]["mission_start_s"],
        held.report["hold_mission_time_s"] or 600.0,
    )
    row["twin_mission_time_s"] = twin.report.get("mission_time_s")
    # The floor of that measure: the true float itself flown again on a third seed (other currents,
    # noise, homing offset, missed steps) against the same held-out flight. No twin can beat it.
    again = simrun.run(sc, config, seed=seed + 3000)
    row["self_repeat_rms_m"] = validate.closed_loop_rms(
        held.truth_csv,
        again.truth_csv,
        held.report["events"]["mission_start_s"],
        again.report["events"]["mission_start_s"],
        held.report["hold_mission_time_s"] or 600.0,
    )
    row["held_mission_time_s"] = held.report.get("mission_time_s")
    row["untuned_pass"] = bool(held.report["verdict"]["pass"])
    # The MATE mission with the controller tuned from the fit.
    tuned_lines = tune.command_lines(tune.proposal(res))
    tuned = simrun.run(sc, [*config, *tuned_lines], seed=seed + 2000)
    row["tuned_pass"] = bool(tuned.report["verdict"]["pass"])
    row["tuned_mission_time_s"] = tuned.report.get("mission_time_s")
    row["tuned_ice_contacts"] = tuned.report.get("judged_ice_contacts")
    row["wall_s"] = time.monotonic() - t0
    return row


def floats(seed: int, count: int) -> list[dict[str, Any]]:
    """The hidden floats, from bench-control's population (fit_population)."""
    out = subprocess.run(
        [str(POPULATION), "--seed", str(seed), "--count", str(count)],
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    return [json.loads(line) for line in out.splitlines() if line.strip()]


def summarize(rows: list[dict[str, Any]]) -> dict[str, Any]:
    ok = [r for r in rows if "error" not in r]

    def worst(key: str) -> float:
        return max((abs(r[key]) for r in ok), default=math.nan)

    def dist(key: str) -> dict[str, float]:
        v = sorted(abs(r[key]) for r in ok)
        if not v:
            return {}
        return {
            "median": statistics.median(v),
            "p90": v[min(len(v) - 1, int(0.9 * len(v)))],
            "max": v[-1],
        }

    def spread(key: str) -> dict[str, float]:
        v = sorted(r[key] for r in ok if math.isfinite(r[key]))
        return {"median": statistics.median(v), "min": v[0], "max": v[-1]} if v else {}

    return {
        "floats": len(rows),
        "fitted": len(ok),
        "neutral_err_max": worst("neutral_err"),
        "authority_err_max_rel": worst("authority_err_rel"),
        "drag_err_max_rel": worst("drag_err_rel"),
        "twin_rms_m_max": worst("twin_rms_m"),
        "drag_at_0_15_err_max_rel": worst("drag_at_0_15_err_rel"),
        "neutral_err_true_frame_max": worst("neutral_err_true_frame"),
        "tuned_pass": sum(1 for r in ok if r["tuned_pass"]),
        "untuned_pass": sum(1 for r in ok if r["untuned_pass"]),
        "within_goals": sum(
            1
            for r in ok
            if abs(r["neutral_err"]) <= NEUTRAL_TOL
            and abs(r["authority_err_rel"]) <= REL_TOL
            and abs(r["drag_err_rel"]) <= REL_TOL
            and r["twin_rms_m"] <= TWIN_RMS_TOL
        ),
        "drag_within": sum(1 for r in ok if abs(r["drag_err_rel"]) <= REL_TOL),
        "twin_within": sum(1 for r in ok if r["twin_rms_m"] <= TWIN_RMS_TOL),
        "self_repeat_within": sum(1 for r in ok if r["self_repeat_rms_m"] <= TWIN_RMS_TOL),
        "distribution": {
            k: dist(k)
            for k in (
                "neutral_err",
                "authority_err_rel",
                "drag_err_rel",
                "drag_at_0_15_err_rel",
                "twin_rms_m",
                "self_repeat_rms_m",
                "residual_rms_m",
            )
        },
        # Signed, over the floats: median, least and most.
        "identifiability": {
            k: spread(k)
            for k in ("corr_cd_linear", "plan_linear_share", "plan_speed_max_mps", "plan_speed_rms_mps")
        },
    }


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--floats", type=int, default=50)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--json", type=Path, help="write the summary and per-float rows here")
    ap.add_argument("--check", action="store_true", help="exit 1 unless every float meets the goals")
    ap.add_argument(
        "--currents-off", action="store_true", help="a check: the same floats in a pool with no current"
    )
    ap.add_argument(
        "--plan",
        action="append",
        metavar="LINE",
        help="a check of another test plan: its command lines instead of fit/plan.py's, e.g. "
        "--plan 'CASCADE_SET v_max_mps 0.4' --plan 'PROFILE_SET 1 2.7 0.4 0.15 20 150 120'",
    )
    args = ap.parse_args(argv)
    plan_lines = tuple(args.plan) if args.plan else (*plan.PLAN_CASCADE, plan.PLAN_PROFILE)
    if not POPULATION.is_file():
        raise SystemExit(f"{POPULATION} not built: run `make build`")
    rows = []
    print(
        f"{'float':>5} {'b err':>7} {'kb err':>7} {'drag err':>8} {'twin RMS':>9} {'fit RMS':>8} "
        "tuned untuned r(Cd,lin) lin share  repeat"
    )
    for f in floats(args.seed, args.floats):
        r = one_float(
            f, seed=args.seed * 100000 + f["index"], currents=not args.currents_off, plan_lines=plan_lines
        )
        rows.append(r)
        if "error" in r:
            print(f"{r['index']:>5} fit refused: {r['error']}")
            continue
        print(
            f"{r['index']:>5} {r['neutral_err']:+7.4f} {r['authority_err_rel']:+7.1%} "
            f"{r['drag_err_rel']:+8.1%} "
            f"{r['twin_rms_m'] * 100:7.2f}cm {r['residual_rms_m'] * 1000:6.2f}mm "
            f"{'PASS' if r['tuned_pass'] else 'FAIL':>5} {'PASS' if r['untuned_pass'] else 'FAIL':>7} "
            f"{r['corr_cd_linear']:+9.2f} {r['plan_linear_share']:9.0%} "
            f"{r['self_repeat_rms_m'] * 100:5.2f}cm",
            flush=True,
        )
    summary = summarize(rows)
    print(json.dumps({k: v for k, v in summary.items() if k != "distribution"}, indent=1))
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps({**summary, "rows": rows}, indent=1) + "\n")
    if args.check and summary["within_goals"] < summary["floats"]:
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
