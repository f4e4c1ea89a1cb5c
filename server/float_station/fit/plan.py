"""The fitting test plan: a short mission that makes the fit's parameters identifiable, flown with
the firmware's own commands (under five minutes of pool time).

  1. soak: the float in the water ≥ 10 min before (the hull takes the water's temperature; meanwhile
     its neutral point drifts by up to a few mL, which the fit does not model)
  2. CASCADE_SET v_max_mps 0.25 and PROFILE_SET 1 2.4 0.9 0.15 20 150 120: one profile, a 20-s hold
     at 2.4 m (bottom) and one at 0.9 m (top): the neutral point at two depths gives its slope (hull
     compression and trapped air); the descent and the ascent at up to 0.25 m/s swing the syringe far
     from neutral: authority and drag
  3. GO, wait until the float is back, LISTENING (the station stores the mission), LOG_FETCH (the
     whole flash log over the radio, the 1-Hz samples the fit needs, kept with the mission), then
     PROFILE_SET back to the MATE mission's profile and v_max_mps back to 0.13
  4. `float-station fit <mission id>` or *Fit float-sim* on that mission in the dashboard (DUMP_LOG on
     ESPA's USB console stays for the bench: `float-station fit dump.csv`)"""

from __future__ import annotations

from ..mate import Rules

PLAN_PROFILE = "PROFILE_SET 1 2.4 0.9 0.15 20 150 120"
# Faster legs for the plan only: drag grows with the square of the speed, so 0.25 m/s instead of the
# mission's 0.13 makes it stand out from the authority (the float's own value is put back afterwards,
# PLAN_RESTORE when it cannot be read).
PLAN_CASCADE = ("CASCADE_SET v_max_mps 0.25",)
PLAN_RESTORE = ("CASCADE_SET v_max_mps 0.13",)
PLAN_PROFILE_PARAMS = {
    "count": 1,
    "deep_bottom_m": 2.4,
    "shallow_top_m": 0.9,
    "tolerance_m": 0.15,
    "hold_s": 20,
    "descent_timeout_s": 150,
    "ascent_timeout_s": 120,
}
# Afterwards the mission profile goes back to the MATE mission: the rule book's bands (mate.Rules)
# with config.h's phase timeouts (DESCENT_TIMEOUT_S, ASCENT_TIMEOUT_S).
_RULES = Rules()
MATE_PROFILE_PARAMS = {
    "count": len(_RULES.profiles),
    "deep_bottom_m": _RULES.deep_target_bottom_m,
    "shallow_top_m": _RULES.shallow_target_top_m,
    "tolerance_m": _RULES.tolerance_m,
    "hold_s": (_RULES.hold_packets - 1) * _RULES.packet_period_s,
    "descent_timeout_s": 180,
    "ascent_timeout_s": 120,
}


def next_step(mission: dict[str, object]) -> str:
    """fit-plan's "next:" line: the mission and its radio log are stored, so the fit needs no cable."""
    m = mission.get("id")
    return (
        f"fit mission {m} from its flash log fetched over the radio: `float-station fit {m}`, or Fit "
        "float-sim on that mission in the dashboard (DUMP_LOG on ESPA's USB console stays for the bench)"
    )


SOAK_S = 900.0  # the bench's soak: hull thermal time constants are 60-300 s
POOL_TIME_S = 300.0  # the plan's budget: GO to back at the surface
