"""What the fit knows of the float (fit/geometry.py): each input from what the operator entered, else the
float's profile, else the default float, said in the report; and what the report says each input moves
is what it moves: one log of the fitting test plan fitted with other geometries."""

from __future__ import annotations

import pytest

from float_station.fit import geometry, model, plan, simrun
from float_station.fit import log as fitlog
from float_station.fit.plant import library_path

NOTHING = {"length_m": None, "diameter_m": None, "syringe_ml": None, "stroke_ml": None, "water_kg_m3": None}


def test_entered_beats_the_profile_which_beats_the_default() -> None:
    profile = {"float_length_m": 0.8, "hull_diameter_m": 0.15, "syringe_ml": 100.0}
    geo, account = geometry.resolve({**NOTHING, "length_m": 0.7}, profile, "the mission's float profile")
    assert (geo.length_m, geo.diameter_m, geo.water_kg_m3) == (0.7, 0.15, 997.0)
    sources = {k: v["source"] for k, v in account["inputs"].items()}
    assert sources["length_m"] == "entered" and sources["diameter_m"] == "the mission's float profile"
    assert sources["water_kg_m3"] == "default"
    # Two 100 mL syringes on the default float's 35 mm of travel; a measured stroke volume wins.
    assert geo.stroke_ml == pytest.approx(2 * 100 * 38.9 / 120)
    geo, account = geometry.resolve({**NOTHING, "stroke_ml": 70.0}, profile, "p")
    assert geo.stroke_ml == 70.0 and account["inputs"]["stroke_ml"]["source"] == "entered"


def test_the_default_float_is_two_60_ml_syringes_moving_38_9_ml() -> None:
    geo, account = geometry.resolve(NOTHING, None, "default")
    assert account["inputs"]["syringe_ml"]["value"] == 60.0
    assert geo.stroke_ml == pytest.approx(38.9)
    assert model.FloatGeometry().stroke_ml == pytest.approx(geo.stroke_ml)  # one default, everywhere


@pytest.mark.sim
@pytest.mark.skipif(
    not (simrun.sim_binary().is_file() and library_path().is_file()),
    reason="needs `make build` (float-sim, libfloat_plant.so)",
)
def test_what_the_report_says_each_input_moves_is_what_it_moves() -> None:
    run = simrun.run({"run": {"go_at_s": 5}}, [*plan.PLAN_CASCADE, plan.PLAN_PROFILE], seed=5)
    lg = fitlog.from_csv_text(run.flash_csv, "plan")

    def fitted(**entered: float) -> dict[str, float]:
        geo, _ = geometry.resolve({**NOTHING, **entered}, None, "default")
        return {k: e.value for k, e in model.fit(lg, geo).estimates.items()}

    base = fitted()
    for entered in ({"diameter_m": 0.12}, {"length_m": 0.72}, {"syringe_ml": 100.0}):
        (name,) = entered
        other = fitted(**entered)
        moves = geometry.AFFECTS[name]["moves"]
        for param, value in other.items():
            if param == "depth_noise_m":
                continue  # the residual, not a parameter
            change = abs(value / base[param] - 1)
            if param in moves:  # +20 % length or diameter: +20 % or +44 % of volume
                assert change > 0.1, (name, param, base[param], value)
            else:
                assert change < 0.05, (name, param, base[param], value)
    for param in geometry.CONTROLLER_INDEPENDENT:  # what the controller gets is what the trace says
        assert all(param not in a["moves"] for k, a in geometry.AFFECTS.items() if k != "water_kg_m3")
