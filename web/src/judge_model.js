// What the judges' view (/judge) shows, from the station's records and verdict: the MATE human line
// of a packet, each hold's packets (the station's evidence, growing as the download arrives) and the
// checklist. Pure; unit-tested in the browser. The verdict itself is the station's (mate.py).

import { MATE } from "./contract.js";
import { missionModel } from "./mission_model.js";

const HOLD_LABELS = { deep_hold: "Deep hold", shallow_hold: "Shallow hold" };

function clockUtc(ms) {
  const s = Math.floor(ms / 1000) % 86400;
  const pad = (n) => String(n).padStart(2, "0");
  return `${Math.floor(s / 3600)}:${pad(Math.floor(s / 60) % 60)}:${pad(s % 60)} UTC`;
}

const num = (v) => (typeof v === "number" && Number.isFinite(v) ? v : null);

/** The rulebook's human form of a packet: "EX01 1:51:42 UTC 9.8 kPa 1.00 meters". Time: the packet's own
 * text (the pre-descent packet), else its UTC, else mission time. */
// A depth of -0.004 m rounds to "-0.00": the rulebook line says "0.00".
function fixed(value, digits) {
  const text = value.toFixed(digits);
  return /^-0(\.0+)?$/.test(text) ? text.slice(1) : text;
}

export function mateLine(packet, utcMs = null) {
  if (!packet) return "—";
  let time;
  if (typeof packet.time === "string" && packet.time) time = packet.time;
  else if (num(utcMs) !== null && utcMs > 0) time = clockUtc(utcMs);
  else if (num(packet.time_s) !== null) time = `t=${packet.time_s.toFixed(0)} s`;
  else time = "—";
  const kpa = num(packet.pressure_kpa) !== null ? `${fixed(packet.pressure_kpa, 1)} kPa` : "— kPa";
  const depth = num(packet.depth_m) !== null ? `${fixed(packet.depth_m, 2)} meters` : "— meters";
  return `${packet.company_number ?? "—"} ${time} ${kpa} ${depth}`;
}

/** Each profile's holds from the verdict: {profile, holds: [{id, label, pass, detail, need, lines}]}.
 * `records` are {packet, utc_ms} by download order (the verdict's evidence seq). */
export function holdsOf(verdict, records, needed = MATE.hold_packets) {
  const out = [];
  for (const p of verdict?.profiles ?? []) {
    const holds = [];
    for (const r of p.requirements ?? []) {
      if (!HOLD_LABELS[r.id]) continue;
      const lines = (r.evidence ?? []).map((e) => {
        const rec = records[e.seq];
        return { seq: e.seq, text: rec ? mateLine(rec.packet, rec.utc_ms) : `packet ${e.seq}` };
      });
      holds.push({ id: r.id, label: HOLD_LABELS[r.id], pass: !!r.pass, detail: r.detail ?? "", need: needed, lines });
    }
    out.push({ profile: p.profile_id, holds });
  }
  return out;
}

/** The checklist items of the verdict (the dashboard's labels): [{name, pass, detail, profile}]. */
export function checklistOf(verdict) {
  return missionModel({ verdict, records: [] }).checklist;
}
