// Turns a stored mission from the station (GET /api/v1/missions/{id}) into what the mission view
// draws. This is the only module that knows the mission body's field names; the MATE verdict and its
// evidence are computed by the station (server/float_station/mate.py), never here.

import { MATE, SPEC_COLUMNS as CSV_SPEC_COLUMNS } from "./contract.js";

/** MATE Task 4.1 targets, shown as bands before any mission exists (the station's verdict.rules win). */
const MATE_RULES = {
  deep_target_bottom_m: MATE.deep_target_bottom_m,
  shallow_target_top_m: MATE.shallow_target_top_m,
  tolerance_m: MATE.tolerance_m,
  float_length_m: null,
};

/** The packets table's leading columns: the spec's CSV columns in order, then the syringe; other
 * packet fields follow them. */
export const SPEC_COLUMNS = [...CSV_SPEC_COLUMNS, "syringe_u"];

/** The checklist's names, from the rules the verdict was judged by (MATE's, or a fit plan's own). */
function requirementLabels(rules) {
  const r = { ...MATE, ...(rules || {}) };
  const tol = `±${r.tolerance_m}`;
  const profiles = Array.isArray(r.profiles) ? r.profiles.length : r.profiles;
  return {
    min_packets: `at least ${r.min_packets} judge packets`,
    both_profiles: profiles === 1 ? "its profile present" : "both profiles present",
    deep_hold: `deep hold: ${r.hold_packets} packets at ${r.deep_target_bottom_m} m ${tol} (bottom)`,
    shallow_hold: `shallow hold: ${r.hold_packets} packets at ${Number(r.shallow_target_top_m).toFixed(2)} m ${tol} (top)`,
    no_surface_breach: "no surface breach / ice contact",
  };
}

const HOLDS = ["deep_hold", "shallow_hold"];

const num = (v) => (typeof v === "number" && Number.isFinite(v) ? v : null);

/** A stored record is {seq, received_at, packet, raw}; the packet is what the float sent. */
const packetOf = (record) => (record && typeof record.packet === "object" ? record.packet : record);

function rulesOf(mission) {
  const r = { ...MATE_RULES, ...(mission.verdict?.rules || {}) };
  return {
    deepTargetBottom: r.deep_target_bottom_m,
    shallowTargetTop: r.shallow_target_top_m,
    tolerance: r.tolerance_m,
    floatLength: num(r.float_length_m),
    depthReference: r.depth_m_reference || "top",
  };
}

/** Top and bottom of the float for one packet: explicit fields first, else depth_m and the length. */
function depths(p, rules) {
  let top = num(p.depth_top_m);
  let bottom = num(p.depth_bottom_m);
  const depth = num(p.depth_m);
  if (top === null && bottom === null && depth !== null) {
    // Each record may say which end of the float depth_m measures ("ref"); else the mission's rule.
    if ((p.ref ?? rules.depthReference) === "bottom") bottom = depth;
    else top = depth;
  }
  if (rules.floatLength !== null) {
    if (top === null && bottom !== null) top = bottom - rules.floatLength;
    if (bottom === null && top !== null) bottom = top + rules.floatLength;
  }
  return { top, bottom };
}

function checklistOf(verdict) {
  if (!verdict) return { pass: null, items: [] };
  const labels = requirementLabels(verdict.rules);
  const item = (r, profile) => ({
    id: r.id,
    name: labels[r.id] || r.id,
    pass: !!r.pass,
    detail: r.detail || "",
    profile,
  });
  const items = (verdict.requirements || []).map((r) => item(r, null));
  for (const p of verdict.profiles || []) {
    for (const r of p.requirements || []) items.push(item(r, p.profile_id));
  }
  return { pass: !!verdict.pass, items };
}

/** The 7-packet hold windows from the verdict's evidence (the best partial run when a hold failed). */
function holdWindows(verdict) {
  const windows = [];
  for (const p of verdict?.profiles || []) {
    for (const r of p.requirements || []) {
      if (!HOLDS.includes(r.id) || !r.evidence?.length) continue;
      const times = r.evidence.map((e) => e.time_s);
      windows.push({
        profile: p.profile_id,
        kind: r.id,
        pass: !!r.pass,
        start: Math.min(...times),
        end: Math.max(...times),
        seqs: r.evidence.map((e) => e.seq),
      });
    }
  }
  return windows;
}

export function missionModel(mission) {
  const rules = rulesOf(mission);
  const packets = (mission.records || []).map(packetOf);
  const byProfile = new Map();
  for (const p of packets) {
    const id = num(p.profile_id) ?? 0;
    const t = num(p.time_s);
    // The pre-descent packet (profile 0) and event rows are not part of a profile trace.
    if (id < 1 || t === null || (p.kind !== undefined && p.kind !== "judge")) continue;
    const { top, bottom } = depths(p, rules);
    if (top === null && bottom === null) continue;
    if (!byProfile.has(id)) byProfile.set(id, []);
    byProfile.get(id).push({ t, top, bottom, phase: p.phase });
  }
  const profiles = [...byProfile.entries()].sort((a, b) => a[0] - b[0]).map(([id, points]) => ({ id, points }));
  const columns = SPEC_COLUMNS.filter((c) => packets.some((p) => c in p));
  for (const p of packets) for (const k of Object.keys(p)) if (!columns.includes(k)) columns.push(k);
  const holds = holdWindows(mission.verdict);
  return {
    id: mission.id,
    complete: mission.complete,
    // Flown in HIL mode (the float's SIM_ON): the depths are simulated, never a wet run.
    hil: mission.hil === true,
    rules,
    profiles,
    boundaries: profiles.map((p) => ({ id: p.id, t: p.points[0].t })),
    holds,
    holdSeqs: new Set(holds.flatMap((h) => h.seqs)),
    checklist: checklistOf(mission.verdict),
    rows: (mission.records || []).map((r, i) => ({ seq: r.seq ?? i, packet: packetOf(r) })),
    columns,
    preDescent: mission.predescent ?? packets.find((p) => p.phase === "deployed") ?? null,
  };
}

const utcMinute = (seconds) => `${new Date(seconds * 1000).toISOString().slice(0, 16).replace("T", " ")} UTC`;

/** One line for the missions list: id, kind, GO time in UTC, packets, and the verdict by the kind's
 * own standard (a fit test plan is "plan flown", never a MATE FAIL). */
export function missionLabel(m) {
  let date = "";
  if (typeof m.go_at === "number") date = `GO ${utcMinute(m.go_at)}`;
  else if (typeof m.stored_at === "number" && m.stored_at > 0) date = `stored ${utcMinute(m.stored_at)}`;
  let verdict = m.verdict?.pass === true ? "PASS" : m.verdict?.pass === false ? "FAIL" : "";
  if (typeof m.judged?.summary === "string") verdict = m.judged.summary;
  const parts = [
    `#${m.id}`,
    m.kind_label ?? "",
    m.hil === true ? "HIL (simulated depth)" : "",
    date,
    `${m.record_count ?? "?"} packets`,
    m.complete === false ? "incomplete" : "",
    verdict,
  ];
  return parts.filter(Boolean).join(" · ");
}
