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
    pytest.mark.skipif(not fit_bench.POPULATION.is_file(), reason="needs `make build`"),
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
    summary = fit_bench.summarize(rows)
    assert summary["floats"] == 2 and summary["within_goals"] == 2
