// Marks on the mission plot and in its checklist (issue 23 item 6): what happened to the flight beside
// the depth, from the stored mission's own event rows (an ESPA reset under water, a hold restarted or
// left, a timeout) and from the drills the station journaled (GET /api/v1/sim/drills), placed in mission
// time from the live pre-descent packet (the flight's t = 0 on the station's clock). Pure: no DOM.

const packetOf = (record) => (record && typeof record.packet === "object" ? record.packet : record);
const num = (v) => (typeof v === "number" && Number.isFinite(v) ? v : null);

/** The kind of an event row's phase text ("hold_deep:restarted:depth_gap=3.1s", ...), or null. */
export function eventKind(phase) {
  if (typeof phase !== "string") return null;
  if (phase.startsWith("resumed_after_reset")) return "reset";
  if (phase.includes(":restarted") || phase.includes(":left_band")) return "restart";
  if (phase.includes("timeout") || phase.includes(":hold_incomplete") || phase.includes("never_in_band")) return "fault";
  return null; // ":held" and the like: the flight as planned
}

export const MARK_TEXT = { reset: "ESPA reset", restart: "hold restarted", fault: "fault", drill: "drill" };

/** Marks from the mission's event rows: [{t, kind, text}] in time order. */
export function recordMarks(records) {
  const marks = [];
  for (const r of records ?? []) {
    const p = packetOf(r) ?? {};
    const kind = p.kind === "event" || p.kind === undefined ? eventKind(p.phase) : null;
    const t = num(p.time_s);
    if (kind && t !== null) marks.push({ t, kind, text: `${MARK_TEXT[kind]}: ${p.phase}` });
  }
  return marks.sort((a, b) => a.t - b.t);
}

/** The drill journal's rows ({ts, command, ok}) during the flight, in mission time from `zeroTs`. */
export function drillMarks(drills, zeroTs, endT) {
  if (typeof zeroTs !== "number") return [];
  const out = [];
  for (const d of drills ?? []) {
    if (!d || typeof d.ts !== "number" || !d.ok || typeof d.command !== "string") continue;
    if (d.command.startsWith("speed") || d.command.startsWith("truth")) continue; // pace, not a drill
    const t = d.ts - zeroTs;
    if (t < 0 || (typeof endT === "number" && t > endT)) continue;
    out.push({ t, kind: "drill", text: `drill: ${d.command}` });
  }
  return out;
}

/** All the marks of a stored mission (GET /missions/{id}) with the drill journal. */
export function missionMarks(mission, drills = []) {
  const fromRecords = recordMarks(mission?.records);
  const times = (mission?.records ?? []).map((r) => num(packetOf(r)?.time_s)).filter((t) => t !== null);
  const end = times.length ? Math.max(...times) : undefined;
  return fromRecords.concat(drillMarks(drills, mission?.predescent_received_at ?? null, end)).sort((a, b) => a.t - b.t);
}
