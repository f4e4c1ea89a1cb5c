"""Controller settings from a fit: the cascade controller's float-dependent parameters
(CASCADE_SET kb_mps2, drag_per_m, neutral_initial, neutral_sigma), applied with the existing setter."""

from __future__ import annotations

from typing import Any

from .model import FitResult

# The fitted neutral is known to about a hundredth of the travel (the homing's TOF offset and the
# temperature on the day add more): the estimator starts from it with this uncertainty instead of 0.3.
NEUTRAL_SIGMA = 0.05


def proposal(result: FitResult) -> list[dict[str, Any]]:
    """[{name, value, why}] for CASCADE_SET, in the order to send them."""
    e = result.estimates
    neutral = min(0.95, max(0.05, e["neutral_u_1_5m"].value))
    return [
        {
            "name": "kb_mps2",
            "value": round(e["kb_mps2"].value, 5),
            "why": "fitted authority of a full stroke",
        },
        {"name": "drag_per_m", "value": round(e["drag_per_m"].value, 4), "why": "fitted quadratic drag"},
        {"name": "neutral_initial", "value": round(neutral, 4), "why": "fitted neutral point at 1.5 m"},
        {"name": "neutral_sigma", "value": NEUTRAL_SIGMA, "why": "the neutral point is known from the fit"},
    ]


def command_lines(settings: list[dict[str, Any]]) -> list[str]:
    return [f"CASCADE_SET {s['name']} {s['value']:.6g}" for s in settings]
