"""make test's seeded slice of bench-fit: two hidden floats through the whole bench (plan in
float-sim, fit, truth comparison, twin vs a held-out mission, tuned MATE mission)."""

from __future__ import annotations

import importlib.util
import sys

import pytest

from float_station.fit.plant import REPO

BENCH = REPO / "bench" / "fit" / "fit_bench.py"
spec = importlib.util.spec_from_file_location("fit_bench", BENCH)
assert spec is not None and spec.loader is not None
fit_bench = importlib.util.module_from_spec(spec)
sys.modules["fit_bench"] = fit_bench
spec.loader.exec_module(fit_bench)

pytestmark = [
    pytest.mark.sim,
    pytest.mark.built(fit_bench.POPULATION),
]


def test_two_hidden_floats_meet_the_goals() -> None:
    rows = []
    for f in fit_bench.floats(seed=1, count=2):
        r = fit_bench.one_float(f, seed=100000 + f["index"])
        assert "error" not in r, r.get("error")
        rows.append(r)
        assert abs(r["neutral_err"]) <= fit_bench.NEUTRAL_TOL
        assert abs(r["authority_err_rel"]) <= fit_bench.REL_TOL
        assert abs(r["drag_err_rel"]) <= fit_bench.REL_TOL
        assert r["twin_rms_m"] <= fit_bench.TWIN_RMS_TOL
        assert r["tuned_pass"]
        # What the docs quote on identifiability comes from these: the fit's C_d-linear drag
        # correlation and the linear drag's share of the drag at the plan's true speeds.
        assert -1.0 <= r["corr_cd_linear"] < -0.5
        assert 0.0 <= r["plan_linear_share"] < 1.0 and 0.05 < r["plan_speed_max_mps"] < 0.6
    summary = fit_bench.summarize(rows)
    assert summary["floats"] == 2 and summary["within_goals"] == 2
    assert summary["drag_within"] == summary["twin_within"] == 2
    assert summary["identifiability"]["corr_cd_linear"]["max"] < -0.5
