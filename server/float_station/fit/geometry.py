"""What the fit knows of the float before it sees the log: hull length and diameter, the syringes and the
water, from the float's profile (the mission's own, recorded at its GO, when fitting a mission) unless
the operator entered them, else the contract's defaults. docs/fit.md says which result each one moves.

The profile's ``syringe_ml`` is one syringe's size as printed on its barrel (two are fitted); the fit's
plant needs the volume one full stroke moves, both syringes together. The default float moves its
plungers 35 mm (config.h: 23 494 full steps at 671.25 steps/mm) in 60 mL syringes of 26.6 mm bore,
whose scale is about 108 mm long: 2 x 19.45 mL = 38.9 mL, 0.324 of the two barrels (docs/physics.md
§2.2). Other sizes of the same family have about the same barrel length, so the fit starts from that
share; it fits the authority itself (``syringe_scale`` 0.3-3 x), and a team that measured its stroke
volume gives ``stroke_ml`` instead."""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

from ..contract_gen import FLOAT_PROFILE
from .model import FloatGeometry

DEFAULT_STROKE_ML = 38.9  # the default float: 2 x 60 mL syringes over 35 mm of plunger travel
SYRINGES = 2
_DEFAULTS = {f["name"]: f["default"] for f in FLOAT_PROFILE["fields"]}
DEFAULT_SYRINGE_ML = float(_DEFAULTS["syringe_ml"])
STROKE_SHARE = DEFAULT_STROKE_ML / (SYRINGES * DEFAULT_SYRINGE_ML)  # 0.324 of the barrels' volume

# The fit's inputs, each with the float-profile field it comes from.
PROFILE_FIELD = {
    "length_m": "float_length_m",
    "diameter_m": "hull_diameter_m",
    "syringe_ml": "syringe_ml",
    "water_kg_m3": "water_kg_m3",
}
UNITS = {"length_m": "m", "diameter_m": "m", "syringe_ml": "mL", "stroke_ml": "mL", "water_kg_m3": "kg/m^3"}

# Which reported parameters each input moves (tests/fit/test_fit_geometry.py fits one log with each
# changed and checks that these move and nothing else does; water measured once: a few % of the mass).
# What the controller is given (kb_mps2, drag_per_m, neutral_u_*) is what the trace itself identifies:
# the geometry only splits it into physical parts.
AFFECTS: dict[str, dict[str, Any]] = {
    "length_m": {
        "moves": [
            "dry_mass_kg",
            "stroke_ml",
            "compression_ml_per_m",
            "drag_coefficient",
            "linear_drag_n_s_per_m",
        ],
        "why": "the hull's volume, so its mass (trimmed to the fitted neutral point) and added mass, grow "
        "with the length and the frontal area does not: the same fitted kb and drag_per_m mean more mL, kg "
        "and C_d",
    },
    "diameter_m": {
        "moves": ["dry_mass_kg", "stroke_ml", "compression_ml_per_m", "linear_drag_n_s_per_m"],
        "why": "volume, mass and frontal area all grow with the diameter squared: the mL, kg and the linear "
        "drag scale with it, C_d (drag per area and mass) does not",
    },
    "syringe_ml": {
        "moves": [],
        "why": "only the fit's starting point: the stroke volume is fitted (syringe_scale 0.3-3 x of it)",
    },
    "water_kg_m3": {
        "moves": ["dry_mass_kg", "linear_drag_n_s_per_m"],
        "why": "the mass of the displaced water (a few % between fresh and salt); the depth comes from the "
        "float's own depth column, so the trace barely changes",
    },
}
CONTROLLER_INDEPENDENT = ("kb_mps2", "drag_per_m", "neutral_u_1_5m")


def stroke_ml(syringe_ml: float) -> float:
    """The volume one full stroke of both syringes moves, from one syringe's size."""
    return SYRINGES * syringe_ml * STROKE_SHARE


def resolve(
    entered: Mapping[str, float | None],
    profile: Mapping[str, Any] | None,
    profile_source: str,
) -> tuple[FloatGeometry, dict[str, Any]]:
    """The geometry to fit with, and the report's account of it: each input's value, unit and source
    ("entered", ``profile_source`` or "default"), plus what it affects."""
    values: dict[str, float] = {}
    sources: dict[str, str] = {}
    for key, field_name in PROFILE_FIELD.items():
        v = entered.get(key)
        got = None if profile is None else profile.get(field_name)
        if v is not None:
            values[key], sources[key] = float(v), "entered"
        elif isinstance(got, int | float) and not isinstance(got, bool) and math.isfinite(got):
            values[key], sources[key] = float(got), profile_source
        else:
            values[key], sources[key] = float(_DEFAULTS[field_name]), "default"
    stroke = entered.get("stroke_ml")
    if stroke is not None:
        values["stroke_ml"], sources["stroke_ml"] = float(stroke), "entered"
    else:
        values["stroke_ml"] = stroke_ml(values["syringe_ml"])
        sources["stroke_ml"] = f"2 x syringe_ml x {STROKE_SHARE:.3f}"
    geo = FloatGeometry(
        length_m=values["length_m"],
        diameter_m=values["diameter_m"],
        stroke_ml=values["stroke_ml"],
        water_kg_m3=values["water_kg_m3"],
    )
    account = {
        key: {"value": round(values[key], 6), "unit": UNITS[key], "source": sources[key]} for key in values
    }
    return geo, {
        "inputs": account,
        "affects": AFFECTS,
        "controller_independent": list(CONTROLLER_INDEPENDENT),
    }
