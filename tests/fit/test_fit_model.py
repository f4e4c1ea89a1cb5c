"""The fit on synthetic data from float-sim's own plant (libfloat_plant.so), and its refusals."""

from __future__ import annotations

import json
import math
import subprocess

import numpy as np
import pytest

from float_station.fit import log as fitlog
from float_station.fit import model, report
from float_station.fit.plant import Plant, PlantParams, library_path
from float_station.fit.simrun import sim_binary

pytestmark = pytest.mark.built(library_path())

HIDDEN = dict(
    length_m=0.60,
    diameter_m=0.11,
    volume_full_m3=5.2e-3,
    compression_m3_per_m=-0.6e-6,
    drag_coefficient=1.05,
    added_mass_coefficient=0.15,
    linear_drag_n_s_per_m=0.08,
    syringe_volume_m3=55e-6,
    water_density_kg_m3=997.0,
)


def hidden_float(neutral: float = 0.55) -> PlantParams:
    p = PlantParams(**HIDDEN)
    p.mass_kg = Plant(p).trim_mass(1.5, neutral)
    return p


def synthetic_log(
    p: PlantParams, seconds: float = 240.0, noise_m: float = 0.002, seed: int = 3
) -> fitlog.FitLog:
    """The plant flown between 0.8 m and 2.2 m by a crude PD on its true state (steps every 30 s),
    through a stepper's rate limit, sampled at 1 Hz like the float's flash log, with sensor noise
    and 1-mm logging."""
    plant = Plant(p)
    b = plant.neutral_u(1.5)
    z, v, u = 0.8, 0.0, b
    ts, zs, us = [], [], []
    for k in range(int(seconds * 10)):
        t = k * 0.1
        target = 2.2 if (t // 30) % 2 == 0 else 0.8
        want = min(1.0, max(0.0, b + 0.5 * (target - z) - 3.0 * v))
        u_next = u + max(-0.006, min(0.006, want - u))  # 16-s stroke
        vel = np.zeros(2)
        top = plant.simulate(
            np.array([t, t + 0.1]),
            np.array([u, u_next]),
            np.zeros(2, dtype=int),
            np.array([z]),
            np.array([v]),
            velocity=vel,
        )
        if k % 10 == 0:
            ts.append(t)
            zs.append(z)
            us.append(u)
        z, v, u = float(top[1]), float(vel[1]), u_next
    top_a = np.array(zs)
    assert top_a.min() > 0.3 and top_a.max() < 3.5, "the synthetic flight must stay in the water column"
    rng = np.random.default_rng(seed)
    measured = np.round(top_a + rng.normal(0.0, noise_m, top_a.size), 3)
    return fitlog.FitLog(np.array(ts), measured, np.round(np.array(us), 4), "synthetic")


def test_fit_recovers_the_hidden_float() -> None:
    truth = hidden_float()
    tp = Plant(truth)
    geo = model.FloatGeometry(length_m=0.60, diameter_m=0.11, volume_l=5.0, stroke_ml=50.0, water_kg_m3=997.0)
    res = model.fit(synthetic_log(truth), geo)
    e = res.estimates
    assert abs(e["neutral_u_1_5m"].value - 0.55) < 0.01
    assert abs(e["kb_mps2"].value / tp.kb_mps2() - 1) < 0.05
    assert abs(e["drag_per_m"].value / tp.drag_per_m() - 1) < 0.15
    assert abs(e["neutral_u_2_0m"].value - tp.neutral_u(2.0)) < 0.01
    assert res.residual_rms_m < 0.004
    for est in e.values():  # every parameter carries a finite, positive uncertainty
        assert math.isfinite(est.sigma) and est.sigma > 0
    # The noise estimate is the residual: 2 mm in, about 2 mm out.
    assert 0.0012 < e["depth_noise_m"].value < 0.003


def test_the_report_says_which_parameters_the_log_cannot_tell_apart() -> None:
    """The report's correlation (the Jacobian's covariance at the optimum) is what docs/physics.md §8
    quotes: over legs of a few tenths of a metre per second C_d and the linear drag trade off almost
    one for one, while the neutral point stands apart from the drag."""
    geo = model.FloatGeometry(length_m=0.60, diameter_m=0.11, volume_l=5.0, stroke_ml=50.0, water_kg_m3=997.0)
    corr = report.report(model.fit(synthetic_log(hidden_float()), geo))["correlation"]
    assert list(corr) == list(model.GLOBALS)
    for a in model.GLOBALS:
        assert corr[a][a] == pytest.approx(1.0)
        for b in model.GLOBALS:
            assert -1.0 <= corr[a][b] <= 1.0 and corr[a][b] == pytest.approx(corr[b][a])
    assert corr["ln_drag_coefficient"]["linear_drag"] < -0.9
    assert abs(corr["neutral_u_1_5m"]["ln_drag_coefficient"]) < 0.3
    json.dumps(corr, allow_nan=False)  # the report is JSON: every entry finite


def test_a_different_float_gives_different_numbers() -> None:
    geo = model.FloatGeometry(length_m=0.60, diameter_m=0.11, volume_l=5.0, stroke_ml=50.0)
    light = model.fit(synthetic_log(hidden_float(0.45)), geo).estimates["neutral_u_1_5m"].value
    heavy = model.fit(synthetic_log(hidden_float(0.58)), geo).estimates["neutral_u_1_5m"].value
    assert abs(light - 0.45) < 0.01 and abs(heavy - 0.58) < 0.01


def test_progress_is_reported_against_a_total() -> None:
    seen: list[int] = []
    model.fit(
        synthetic_log(hidden_float(), seconds=120),
        model.FloatGeometry(diameter_m=0.11),
        progress=lambda n, _c: seen.append(n),
    )
    assert seen and seen == sorted(seen) and seen[-1] <= model.plant_runs_budget()


def rows(times: np.ndarray, top: float = 1.0, u: float = 0.5) -> list[dict[str, object]]:
    return [
        {"time_s": t, "depth_top_m": top + 0.001 * i, "syringe_u": u + 0.002 * i, "kind": "sample"}
        for i, t in enumerate(times)
    ]


def test_a_short_log_is_refused_with_what_the_fit_needs() -> None:
    lg = fitlog.from_rows(rows(np.arange(0.0, 30.0, 1.0)), "short")
    with pytest.raises(fitlog.FitDataError) as err:
        model.fit(lg, model.FloatGeometry())
    assert "short: 30 rows" in str(err.value)
    assert "at least 60 samples" in str(err.value) and "DUMP_LOG" in str(err.value)


def test_a_radio_download_without_samples_is_refused() -> None:
    # LISTENING replays the 5-s judge packets, not the 1-Hz samples: too sparse to see the dynamics.
    lg = fitlog.from_rows(rows(np.arange(0.0, 600.0, 5.0)), "mission_3")
    with pytest.raises(fitlog.FitDataError, match="0 of them at 1 Hz or faster"):
        fitlog.check(lg)


def test_a_syringe_that_never_moved_is_refused() -> None:
    lg = fitlog.from_rows([{"time_s": t, "depth_top_m": 1.0, "syringe_u": 0.5} for t in range(200)], "still")
    with pytest.raises(fitlog.FitDataError, match="syringe moved over 0.000"):
        fitlog.check(lg)


def test_bad_input_is_named() -> None:
    with pytest.raises(fitlog.FitDataError, match="not a mission CSV"):
        fitlog.from_csv_text("a,b\n1,2\n", "junk.csv")
    with pytest.raises(fitlog.FitDataError, match="no rows with time_s, syringe_u and depth_top_m"):
        fitlog.from_csv_text("time_s,depth_top_m,syringe_u\nnan,1,0.5\n1,inf,0.5\n2,1,\n", "nan.csv")
    lg = fitlog.from_csv_text("time_s,depth_top_m,syringe_u\n0,1,0.5\n1,nan,0.5\n2,1.01,0.51\n", "mixed")
    assert lg.t_s.tolist() == [0.0, 2.0]  # non-finite rows are dropped, the rest kept


def test_the_plant_library_refuses_bad_input() -> None:
    plant = Plant(PlantParams())
    with pytest.raises(ValueError):
        plant.simulate(
            np.array([0.0, 1.0, 0.5]),
            np.full(3, 0.5),
            np.zeros(3, dtype=int),
            np.array([1.0]),
            np.array([0.0]),
        )
    with pytest.raises(ValueError):
        Plant(PlantParams(mass_kg=math.nan)).simulate(
            np.array([0.0, 1.0]), np.full(2, 0.5), np.zeros(2, dtype=int), np.array([1.0]), np.array([0.0])
        )


@pytest.mark.built(sim_binary())
def test_the_scenario_loads_in_float_sim(tmp_path) -> None:
    truth = hidden_float()
    res = model.fit(synthetic_log(truth), model.FloatGeometry(diameter_m=0.11, stroke_ml=50.0))
    path = tmp_path / "fitted.json"
    path.write_text(json.dumps(report.scenario(res, "fitted float")))
    out = subprocess.run(
        [str(sim_binary()), "--list-params", "--scenario", str(path)],
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    assert f"hull.mass_kg={res.params.mass_kg:g}"[:18] in out.replace(" ", "")
    png = report.plot_png(res)
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 10_000
