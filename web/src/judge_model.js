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
  const utc = num(utcMs) ?? num(packet.utc_ms); // the record's UTC (station), else the packet's own
  if (typeof packet.time === "string" && packet.time.endsWith(" UTC")) time = packet.time;
  else if (utc !== null && utc > 0) time = clockUtc(utc);
  else if (typeof packet.time === "string" && packet.time) time = packet.time;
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

/** The company number the judges see: the float profile's (COMPANY_SET), else the packet's. */
export function companyOf(profile, packet) {
  const fromProfile = profile?.fields?.company;
  if (typeof fromProfile === "string" && fromProfile) return fromProfile;
  return packet?.company_number || null;
}

function utcClock(seconds) {
  return new Date(seconds * 1000).toISOString().slice(11, 19);
}

/**
 * The download line, agreeing with what the page shows. `diving`: the float is under water;
 * `download`: the store's download state; `downloadText`: its progress text; `shown`: the stored
 * mission on the page ({id, complete, records, storedAt}) or null; `cleared`: a new mission began (GO).
 */
export function downloadStatus({ diving, download, downloadText, shown, cleared }) {
  if (download?.active) return `downloading · ${downloadText}`;
  if (diving) return "float under water: its packets are downloaded once it is back on the surface";
  if (cleared) return "mission in progress: its packets are downloaded after recovery";
  if (shown) {
    const when = typeof shown.storedAt === "number" ? ` at ${utcClock(shown.storedAt)} UTC` : "";
    const rest = shown.complete === false ? " · incomplete: the rest is still on the float" : "";
    return `mission #${shown.id} downloaded${when} · ${shown.records} packets${rest}`;
  }
  if (download?.state === "failed") return "download failed: the data stays on the float";
  return "no download yet";
}

/** What the graph's traces and marks are, from the mission's float profile (or the rules' length). */
export function graphKey(profile, rules) {
  const f = profile?.fields ?? {};
  const length = num(f.float_length_m) ?? num(rules?.float_length_m);
  const port = num(f.port_top_m);
  const hull = length !== null ? ` (top + ${length.toFixed(2)} m hull)` : "";
  const lines = [
    `Solid line: top of the float. Dashed line: bottom of the float${hull}.`,
    "◆ the seven packets of each hold, on the end it is judged on: deep hold at the float's bottom, shallow hold at its top.",
  ];
  if (port !== null) lines.push(`Depth sensor (Bar02 port) ${port.toFixed(2)} m below the top of the float.`);
  return lines;
}
