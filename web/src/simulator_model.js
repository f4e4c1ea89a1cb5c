// The Simulator panel's logic, pure (no DOM): which drills float-sim offers (its ready line lists the
// kinds and value ranges; the station passes them on in GET /sim), what the deck crew reads for each,
// which need a confirmation, and the checks on what was typed before anything is sent.

/** What each float-sim fault kind is for the crew; a kind float-sim adds later shows by its name. */
export const DRILL_TEXT = {
  link_drop: { label: "Radio drop", hint: "ESP-NOW between float and ESPB goes silent" },
  serial_close: { label: "Serial port closes", hint: "ESPB's USB serial stops passing data (the float keeps running)" },
  espa_reset: { label: "ESPA reset", hint: "the float's board reboots (flash and settings survive)", confirm: true },
  pressure_stick: { label: "Bar02 stuck", hint: "the pressure sensor keeps returning its last value" },
  lose_steps: { label: "Stepper loses steps", hint: "the piston moves less than commanded" },
  battery_sag: { label: "Battery sag", hint: "the battery voltage drops by the volts given" },
  pressure_invalid: { label: "Bar02 failing", hint: "pressure reads fail" },
  tof_dropout: { label: "TOF dropout", hint: "the piston's distance sensor reads fail" },
  profile_power_cut: {
    label: "Power cut while saving the profile",
    hint: "the float's next profile write keeps only the bytes given, then it reboots (old or new profile, never a mix)",
    confirm: true,
  },
  retrieve: {
    label: "ROV retrieve",
    hint: "the ROV lifts the float to the surface and holds it there",
    confirm: true,
  },
};

/** Paces the panel offers (simulated seconds per second); the station accepts 0.1–100. */
export const PACES = [1, 2, 5, 10, 20, 50];

/** One row per drill: label, whether it lasts (duration field), its value field, active state. */
export function drillRows(sim) {
  const active = new Map((sim?.active_faults ?? []).map((f) => [f.kind, f]));
  return (sim?.drills ?? []).map((d) => {
    const text = DRILL_TEXT[d.kind] ?? { label: d.kind, hint: "" };
    return {
      kind: d.kind,
      label: text.label,
      hint: text.hint,
      windowed: !!d.windowed,
      value: d.value ?? null, // {meaning, min, max}
      confirm: !!text.confirm,
      active: active.get(d.kind) ?? null,
    };
  });
}

function numberIn(text, min, max, what) {
  const trimmed = String(text ?? "").trim();
  const v = Number(trimmed);
  if (trimmed === "" || !Number.isFinite(v)) return { error: `${what} must be a number` };
  if (v < min || v > max) return { error: `${what} must be between ${min} and ${max}` };
  return { value: v };
}

/**
 * The fault request for a row from what was typed: {kind, durationS, value} or {error}. An empty
 * duration means "until ended"; an empty value leaves float-sim's default (0).
 */
export function faultRequest(row, durationText, valueText) {
  let durationS = 0;
  if (row.windowed && String(durationText ?? "").trim() !== "") {
    const d = numberIn(durationText, 0, 86400, "duration (s)");
    if (d.error) return d;
    durationS = d.value;
  }
  let value = null;
  if (row.value && String(valueText ?? "").trim() !== "") {
    const v = numberIn(valueText, row.value.min, row.value.max, row.value.meaning);
    if (v.error) return v;
    value = v.value;
  }
  return { kind: row.kind, durationS, value };
}

export function lossRequest(text) {
  const r = numberIn(text, 0, 1, "loss rate");
  return r.error ? r : { rate: r.value };
}

/** The confirmation a drill needs before it is sent, or null. */
export function drillConfirmation(row) {
  if (!row.confirm) return null;
  return {
    text: `${row.label}: ${row.hint}. Inject it into the simulated float now?`,
    warning: "A mission in progress is disrupted, exactly as the real fault would disrupt it.",
    ok: `Inject ${row.label}`,
  };
}

export const UNPLUG_CONFIRMATION = {
  text: "Pull ESPB's USB cable? The station loses the serial port until you plug it in again.",
  warning: "Commands cannot reach the float while it is unplugged.",
  ok: "Unplug",
};

/**
 * A drill's duration as the crew reads it: float-sim counts simulated seconds, and runs `speed` times
 * faster than real time, so "6 s" at 5× lasts 1.2 s on the deck's clock.
 */
export function durationText(simS, speed = 1) {
  if (typeof simS !== "number" || !Number.isFinite(simS)) return "";
  const s = `${Number(simS.toPrecision(4))} s`;
  if (!(typeof speed === "number" && speed > 0) || speed === 1) return s;
  const wall = simS / speed;
  return `${s} simulated ≈ ${wall < 10 ? Number(wall.toFixed(1)) : Math.round(wall)} s wall at ${speed}×`;
}

/** "active, 12 s left" for an active fault, given the simulated time now (and the pace: wall time). */
export function activeText(fault, nowS, speed = 1) {
  if (!fault) return "";
  if (fault.ends_at_s === null || fault.ends_at_s === undefined) return "active until ended";
  if (typeof nowS !== "number") return `active for ${durationText(fault.duration_s, speed)}`;
  return `active, ${durationText(Math.max(0, Math.ceil(fault.ends_at_s - nowS)), speed)} left`;
}

/**
 * A drill's state for the crew: "sent" (float-sim took it, not active yet, or an instant one),
 * "active …" while float-sim reports it, "ended" once it was active and is no more; "" before any.
 */
export function drillState(row, seen, nowS, speed = 1) {
  if (row.active) return { state: "active", text: activeText(row.active, nowS, speed) };
  if (seen?.wasActive) return { state: "ended", text: "ended" };
  if (seen?.sent) return { state: "sent", text: row.windowed ? "sent" : "sent (an instant drill: it has happened)" };
  return { state: "", text: "" };
}
