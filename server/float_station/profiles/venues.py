"""Venue presets: the water the depth is computed with, and the targets the coordinator sets.

- ``fresh``: a regional pool, fresh water at its temperature. The density of air-free pure water
  (Tanaka et al. 2001, the CIPM formula; pool water's few hundred mg/L of salts and chlorine add well
  under 0.5 kg/m^3) -- about 997 kg/m^3 at 25 C, falling about 0.26 kg/m^3 per C.
- ``world``: the World Championship's ice tank, EGADS salt solution of specific gravity about 1.025
  ("can vary slightly"): 1.025 x 1000 kg/m^3 unless the team measured another SG.
Either may carry regional targets: the deep target (float bottom), the shallow target (float top)
and the band's half-width, written into PROFILE_SET's fields of the profile. Nothing is sent: a
preset changes the team's file, which is then applied like any other change.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from .document import Profile, check_values
from .schema import ProfileError

TEMP_RANGE_C = (0.0, 40.0)
SG_RANGE = (1.0, 1.05)
WORLD_SG = 1.025


def fresh_water_kg_m3(temperature_c: float) -> float:
    """Pure water's density at 1 atm (Tanaka et al. 2001), kg/m^3."""
    t = temperature_c
    a1, a2, a3, a4, a5 = -3.983035, 301.797, 522528.9, 69.34881, 999.974950
    return a5 * (1.0 - (t + a1) ** 2 * (t + a2) / (a3 * (t + a4)))


@dataclass(frozen=True)
class Venue:
    name: str
    label: str
    what: str


VENUES = (
    Venue("fresh", "Fresh pool (regional)", "fresh water at the pool's temperature (temperature_c, 0-40 C)"),
    Venue(
        "world",
        "World Championship salt water",
        "EGADS salt solution, specific gravity 1.025 (sg, 1.000-1.050)",
    ),
)
VENUE_NAMES = tuple(v.name for v in VENUES)


def apply_venue(
    profile: Profile,
    venue: str,
    *,
    temperature_c: float | None = None,
    sg: float | None = None,
    deep_bottom_m: float | None = None,
    shallow_top_m: float | None = None,
    tolerance_m: float | None = None,
) -> Profile:
    """The profile with the venue's water density (and any regional targets) set; ProfileError if a
    value is out of its range."""
    changes: dict[str, Any] = {}
    if venue == "fresh":
        t = 25.0 if temperature_c is None else temperature_c
        if not (TEMP_RANGE_C[0] <= t <= TEMP_RANGE_C[1]):  # NaN fails too
            raise ProfileError(f"temperature_c must be a number in [0, 40] C; got {t!r}", "temperature_c")
        changes["water_kg_m3"] = round(fresh_water_kg_m3(t), 2)
        label = f"fresh pool, {t:g} C"
    elif venue == "world":
        s = WORLD_SG if sg is None else sg
        if not (SG_RANGE[0] <= s <= SG_RANGE[1]):
            raise ProfileError(f"sg must be a number in [1, 1.05]; got {s!r}", "sg")
        changes["water_kg_m3"] = round(s * 1000.0, 2)
        label = f"World Championship salt water, SG {s:g}"
    else:
        raise ProfileError(f"unknown venue {venue[:40]!r}; valid venues: {', '.join(VENUE_NAMES)}", "venue")
    for key, value in (
        ("deep_bottom_m", deep_bottom_m),
        ("shallow_top_m", shallow_top_m),
        ("tolerance_m", tolerance_m),
    ):
        if value is not None:
            changes[key] = value
    if any(k in changes for k in ("deep_bottom_m", "shallow_top_m", "tolerance_m")):
        label += ", regional targets"
    values = check_values(changes, base=profile.values)
    return Profile(values, venue=label, comment=profile.comment)


def venues_json() -> list[dict[str, str]]:
    return [{"name": v.name, "label": v.label, "what": v.what} for v in VENUES]
