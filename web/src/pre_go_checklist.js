// The pre-GO checklist (issue 23, docs/deck-routine-features.md): what the station can check before
// GO, and what it must ask the team. Pure: no DOM, no fetch; the view (views/pre_go_panel.js) feeds
// it the dashboard's state and renders the items.
//
// Only the placeholder company number blocks GO here (the station refuses it too, unless forced):
// every packet carries it and the judges take only their team's. The other items say what is wrong
// and what to do; the station's own checks (profile, busy float) still answer GO with a clear error.

import { MATE } from "./contract.js";
import { LOW_BATTERY_V, volts } from "./format.js";

/** MATE's example number, and what a float leaves the factory with. */
export const PLACEHOLDER_COMPANY = MATE.company_number;

const IDLE_STATES = new Set(["CONNECTED", "CONNECTED_W_DATA"]);

/** What the team confirms by hand (the station cannot see it). */
export const ASKED = [
  { id: "deck", label: "Float on deck, antenna up, recovery line ready" },
  { id: "offset", label: "Judge told the sensor offset and the adjusted bands (Float panel)" },
];

/**
 * The checklist for the state given:
 *   {serial, bridge, floatJob, clockSync, floatProfile, releases, unsentData, command, asked: {id: true}}
 * Returns {items: [{id, label, state: "ok"|"bad"|"wait"|"ask"|"info", detail, blocks}], blocked,
 * blockers: [detail], company}. `company`: the float's number, or null when not read yet.
 */
export function preGoChecklist(s) {
  const items = [];
  const add = (id, label, state, detail, blocks = false) => items.push({ id, label, state, detail, blocks });
  const b = s.bridge;

  // Connected: the serial link to ESPB and ESPB's radio link to the float.
  if (!s.serial?.connected) add("link", "Float connected", "bad", "ESPB's serial link is down: plug ESPB in");
  else if (!b) add("link", "Float connected", "wait", "waiting for ESPB's first STATUS");
  else if (b.link !== "CONN_OK") add("link", "Float connected", "bad", "no radio contact with the float: switch it on, bring it closer");
  else add("link", "Float connected", "ok", `radio ${b.rssi_dbm ?? "?"} dBm`);

  // Homed: the boot homing (SIG job) or any job of the float's own ends first.
  if (s.floatJob?.job === "homing") add("homed", "Syringe homed", "wait", "homing the syringe after boot: GO waits until it is done");
  else if (b && b.state === "EXECUTING_CMD") add("homed", "Syringe homed", "wait", "the float is executing a command");
  else if (b && IDLE_STATES.has(b.state)) add("homed", "Syringe homed", "ok", "the float is idle");
  else add("homed", "Syringe homed", "wait", b ? `float state ${b.state}` : "not known yet");

  // UTC: the station sets it after a (re)connect and again right before GO.
  const sync = s.clockSync;
  if (sync && sync.enabled === false) add("utc", "Float clock on UTC", "ask", "time sync is off (--no-time-sync): packets carry float time; send TIME_SYNC by hand");
  else if (sync?.last?.ok && !sync.needed) add("utc", "Float clock on UTC", "ok", `set at ${utcClock(sync.last.unix_ms ?? sync.last.at * 1000)}; set again right before GO`);
  else add("utc", "Float clock on UTC", "info", "the station sets it right before GO");

  // Releases: the contract hashes ESPB and the float report against the station's (releases.py).
  const r = releaseCheck(b ? s.releases : null); // before ESPB's first STATUS: waiting, not "unknown"
  add("releases", "Float, ESPB and station of one release", r.state, r.detail);

  // Company number: read from the float's profile (CONFIG_GET).
  const fields = s.floatProfile?.float?.fields ?? null;
  const company = typeof fields?.company === "string" ? fields.company : null;
  if (company === null) add("company", "Company number", "wait", "not read yet: Read the float (the station also checks it at GO)");
  else if (company === PLACEHOLDER_COMPANY)
    add("company", "Company number", "bad", `${company} is MATE's example, not your team's: enter your company number and Set`, true);
  else add("company", "Company number", "ok", company);

  // Battery.
  const v = volts(b?.battery_mv);
  if (v === null) add("battery", "Battery", "wait", "no reading yet");
  else if (v < LOW_BATTERY_V) add("battery", "Battery", "bad", `${v.toFixed(2)} V, below ${LOW_BATTERY_V.toFixed(1)} V: charge or swap it before the dive`);
  else add("battery", "Battery", "ok", `${v.toFixed(2)} V`);

  // The float's profile against the team's file the station expects.
  const fp = s.floatProfile;
  if (!fp?.float) add("profile", "Float profile as expected", "wait", "not read yet");
  else if (!fp.expected) add("profile", "Float profile as expected", "ask", `no team file at the station: the float flies its own profile (${fp.float.hash}); apply the team's file in the Float panel`);
  else if (fp.matches === false) add("profile", "Float profile as expected", "bad", `the float's ${fp.float.hash} is not the team's ${fp.expected.hash}: Apply the file (GO is refused otherwise)`);
  else add("profile", "Float profile as expected", "ok", `${fp.float.hash}, the team's file`);

  // The targets the profile flies, against MATE's.
  if (fields) {
    const t = targets(fields);
    add("targets", "Profile targets", t.mate ? "ok" : "ask", t.text + (t.mate ? "" : ": not MATE's 2.5 m / 0.40 m, 30 s, 2 profiles; as the venue asks?"));
  } else add("targets", "Profile targets", "wait", "not read yet");

  // Data on the float not downloaded yet.
  if (s.unsentData) add("data", "No data left on the float", "bad", "the float holds data not downloaded: LISTENING first, or GO adds the new mission to the same log");
  else add("data", "No data left on the float", "ok", "nothing undownloaded");

  for (const a of ASKED) add(a.id, a.label, s.asked?.[a.id] ? "ok" : "ask", s.asked?.[a.id] ? "confirmed" : "confirm by hand");

  const blockers = items.filter((i) => i.blocks).map((i) => i.detail);
  return { items, blocked: blockers.length > 0, blockers, company };
}

/**
 * Whether ESPB and the float were built from this station's contract (STATUS ` | CONTRACT b/f`), from
 * the station's `releases` {agree, detail}: {state: "ok"|"bad"|"info"|"wait", detail}. A board of
 * another release may read a command number as another command, so a mismatch is said plainly; an
 * older board that reports nothing is only noted.
 */
export function releaseCheck(releases) {
  // The station's verdict (releases.py, on /status and every status event): said here, judged there.
  if (!releases) return { state: "wait", detail: "waiting for ESPB's first STATUS" };
  const state = releases.agree === true ? "ok" : releases.agree === false ? "bad" : "info";
  return { state, detail: releases.detail };
}

/** The targets a profile flies: {text, mate} (mate: MATE's 2.5 m bottom / 0.40 m top, 30 s, ≥ 2). */
export function targets(fields) {
  const n = (x) => (typeof x === "number" ? Number(x.toPrecision(4)) : "?");
  const text = `${n(fields.count)} profiles · deep ${n(fields.deep_bottom_m)} m (bottom) · shallow ${n(fields.shallow_top_m)} m (top) · ±${n(fields.tolerance_m)} m · ${n(fields.hold_s)} s holds`;
  const near = (a, b) => typeof a === "number" && Math.abs(a - b) < 0.005;
  const mate =
    near(fields.deep_bottom_m, MATE.deep_target_bottom_m) &&
    near(fields.shallow_top_m, MATE.shallow_target_top_m) &&
    typeof fields.hold_s === "number" &&
    fields.hold_s >= MATE.hold_s &&
    typeof fields.count === "number" &&
    fields.count >= 2;
  return { text, mate };
}

/** What GO's dialog says of the flight: the company number and the profile it flies. */
export function goSummary(floatProfile) {
  const f = floatProfile?.float;
  if (!f) return "Company number and profile: not read yet (the station reads and checks them before GO).";
  const company = f.fields?.company ?? "?";
  const which = floatProfile.expected ? (floatProfile.matches ? "the team's file" : `not the team's ${floatProfile.expected.hash}`) : "no team file";
  return `Company ${company} · float profile ${f.hash} (${which}) · ${targets(f.fields ?? {}).text}.`;
}

function utcClock(ms) {
  if (typeof ms !== "number" || !Number.isFinite(ms)) return "?";
  return new Date(ms).toISOString().slice(11, 19) + " UTC";
}
