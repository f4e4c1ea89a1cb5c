// The dive as a timeline: while GO runs the radio is silent (ESP-NOW does not carry through water),
// so the dashboard predicts the legs from the mission profile and the time GO was accepted. Pure
// functions, unit-tested in web/test/dive_timeline.test.js.

import { MATE } from "./contract.js";

// Cruise speed of the cascade's guidance (CascadeParams v_max_mps), the time a leg takes to brake and
// settle inside the hold's start window, the extra the first descent takes to leave the surface, and
// the mission's recovery wait at the surface (the sequencer's surface_wait_s). With them the default
// mission predicts 220 s to the surface and 250 s to the end; float-sim flies it in 223 s and 253 s.
const CRUISE_MPS = 0.13;
const SETTLE_S = 10;
const LEAVE_SURFACE_S = 10;
const SURFACE_WAIT_S = 30;
// After the last timeout the float surfaces on its own; give it this long before calling it overdue.
const OVERDUE_MARGIN_S = 60;
const FLOAT_LENGTH_M = 0.6;

/** The profile GO flies: the float's own (PROFILE_GET's packet) where known, else the MATE defaults. */
export function missionProfile(reported) {
  const p = reported ?? {};
  const num = (v, fallback) => (typeof v === "number" && Number.isFinite(v) ? v : fallback);
  return {
    count: num(p.count, MATE.profiles),
    deep_bottom_m: num(p.deep_bottom_m, MATE.deep_target_bottom_m),
    shallow_top_m: num(p.shallow_top_m, MATE.shallow_target_top_m),
    hold_s: num(p.hold_s, MATE.hold_s),
    descent_timeout_s: num(p.descent_timeout_s, 180),
    ascent_timeout_s: num(p.ascent_timeout_s, 120),
    float_length_m: num(p.float_length_m, FLOAT_LENGTH_M),
    surface_offset_m: num(p.surface_offset_m, 0.1),
  };
}

/** The predicted legs [{leg, profile, start_s, end_s}] (seconds after GO was accepted), when the float
 * heads back to the surface (surface_s), when the mission ends (done_s), and after when it is overdue
 * (every leg's timeout spent). */
export function diveTimeline(reported) {
  const p = missionProfile(reported);
  const travel = (m) => Math.abs(m) / CRUISE_MPS + SETTLE_S;
  const legs = [];
  let t = 0;
  const push = (leg, profile, duration) => {
    legs.push({ leg, profile, start_s: t, end_s: t + duration });
    t += duration;
  };
  // The top of the float: at the surface offset, at the deep hold (bottom on target), at the shallow one.
  const deepTop = p.deep_bottom_m - p.float_length_m;
  for (let i = 1; i <= p.count; i += 1) {
    const down = i === 1 ? travel(deepTop - p.surface_offset_m) + LEAVE_SURFACE_S : travel(deepTop - p.shallow_top_m);
    push("descending", i, down);
    push("hold_deep", i, p.hold_s);
    push("ascending", i, travel(deepTop - p.shallow_top_m));
    push("hold_shallow", i, p.hold_s);
  }
  const surface = t;
  push("surface_wait", p.count, SURFACE_WAIT_S);
  const overdue = p.count * (p.descent_timeout_s + p.ascent_timeout_s) + SURFACE_WAIT_S + OVERDUE_MARGIN_S;
  return { legs, surface_s: surface, done_s: t, overdue_s: overdue };
}

const LEG_TEXT = {
  descending: "descending to the deep hold",
  hold_deep: "holding deep",
  ascending: "ascending to the shallow hold",
  hold_shallow: "holding shallow",
  surface_wait: "at the surface, waiting for recovery",
};

/** Seconds as m:ss. */
export function elapsedClock(s) {
  const whole = Math.max(0, Math.round(s));
  return `${Math.floor(whole / 60)}:${String(whole % 60).padStart(2, "0")}`;
}

/** What the dive panel says `elapsed_s` after GO was accepted: {text, leg, fraction, overdue}. */
export function describeDive(timeline, elapsedS) {
  const { legs, surface_s: surface, done_s: done, overdue_s: overdue } = timeline;
  const at = legs.find((l) => elapsedS < l.end_s);
  const elapsed = `${elapsedClock(elapsedS)} elapsed`;
  if (elapsedS > overdue) {
    return {
      text: `${elapsed}: OVERDUE — every leg's timeout has passed (${elapsedClock(overdue)}) and the float has not reported back`,
      leg: null,
      fraction: 1,
      overdue: true,
    };
  }
  if (!at) {
    return {
      text: `${elapsed}: expected done and at the surface since ${elapsedClock(done)}; waiting for its radio (overdue after ${elapsedClock(overdue)})`,
      leg: "surface_wait",
      fraction: 1,
      overdue: false,
    };
  }
  const where = at.leg === "surface_wait" ? LEG_TEXT[at.leg] : `${LEG_TEXT[at.leg]} (profile ${at.profile})`;
  const next =
    elapsedS < surface
      ? `back at the surface in about ${elapsedClock(surface - elapsedS)}`
      : `mission ends in about ${elapsedClock(done - elapsedS)}`;
  return { text: `${elapsed}: ${where}, predicted; ${next}`, leg: at.leg, fraction: Math.min(1, elapsedS / done), overdue: false };
}

/** The float's seconds since this station's GO was accepted (station time, times the simulated float's
 * pace), while it runs; else null. */
export function diveElapsed(state, nowMs, skewMs) {
  const cmd = state.command;
  if (!cmd || cmd.name !== "GO" || cmd.phase !== "executing" || typeof cmd.accepted_at !== "number") return null;
  const speed = typeof state.simSpeed === "number" && state.simSpeed > 0 ? state.simSpeed : 1;
  return ((nowMs - skewMs) / 1000 - cmd.accepted_at) * speed;
}
