// The judges' view: the rulebook's human line of a packet and each hold's packets.
import { test } from "node:test";
import assert from "node:assert/strict";

import { companyOf, downloadStatus, graphKey, holdsOf, mateLine } from "../src/judge_model.js";

test("mateLine: the packet's own time, else UTC, else mission time; no negative zero", () => {
  const p = { company_number: "EX01", pressure_kpa: 101.54, depth_m: -0.004 };
  assert.equal(mateLine({ ...p, time: "1:51:42 UTC" }), "EX01 1:51:42 UTC 101.5 kPa 0.00 meters");
  assert.equal(mateLine(p, Date.UTC(2026, 11, 17, 6, 5, 9)), "EX01 6:05:09 UTC 101.5 kPa 0.00 meters");
  assert.equal(mateLine({ ...p, time_s: 64.4 }), "EX01 t=64 s 101.5 kPa 0.00 meters");
  assert.equal(mateLine({ company_number: "EX01" }), "EX01 — — kPa — meters");
  assert.equal(mateLine(null), "—");
});

test("holdsOf: each hold's evidence as MATE lines by download order", () => {
  const verdict = {
    profiles: [
      {
        profile_id: 1,
        requirements: [
          { id: "deep_hold", pass: true, detail: "7 of 7", evidence: [{ seq: 0 }, { seq: 5 }] },
          { id: "no_surface_breach", pass: true },
        ],
      },
    ],
  };
  const records = [{ packet: { company_number: "EX01", time_s: 70, pressure_kpa: 125, depth_m: 2.5 }, utc_ms: null }];
  const [profile] = holdsOf(verdict, records);
  assert.equal(profile.profile, 1);
  assert.equal(profile.holds.length, 1);
  assert.deepEqual(
    profile.holds[0].lines.map((l) => l.text),
    ["EX01 t=70 s 125.0 kPa 2.50 meters", "packet 5"],
  );
});

test("mateLine: a replayed pre-descent record shows its UTC, not float time", () => {
  const p = { company_number: "EX07", time_s: 0, pressure_kpa: 101.54, depth_m: 0.1 };
  const utc = Date.UTC(2026, 11, 22, 7, 31, 5);
  assert.equal(mateLine(p, utc), "EX07 7:31:05 UTC 101.5 kPa 0.10 meters");
  assert.equal(mateLine({ ...p, utc_ms: utc }), "EX07 7:31:05 UTC 101.5 kPa 0.10 meters"); // the packet's own
  // A float-clock time string gives way to UTC when the record has one.
  assert.equal(mateLine({ ...p, time: "0:00:12 FLOAT" }, utc), "EX07 7:31:05 UTC 101.5 kPa 0.10 meters");
  assert.equal(mateLine({ ...p, time: "0:00:12 FLOAT" }), "EX07 0:00:12 FLOAT 101.5 kPa 0.10 meters");
});

test("companyOf: the float profile's company number first, else the packet's", () => {
  assert.equal(companyOf({ fields: { company: "EX42" } }, { company_number: "EX01" }), "EX42");
  assert.equal(companyOf(null, { company_number: "EX09" }), "EX09");
  assert.equal(companyOf({ fields: {} }, null), null);
});

test("downloadStatus: says what the page shows", () => {
  const shown = { id: 3, complete: true, records: 58, storedAt: Date.UTC(2026, 11, 22, 7, 40, 2) / 1000 };
  const base = { diving: false, download: { active: false }, downloadText: "", shown: null, cleared: false };
  assert.equal(downloadStatus(base), "no download yet");
  assert.equal(downloadStatus({ ...base, shown }), "mission #3 downloaded at 07:40:02 UTC · 58 packets");
  assert.equal(
    downloadStatus({ ...base, shown: { ...shown, complete: false } }),
    "mission #3 downloaded at 07:40:02 UTC · 58 packets · incomplete: the rest is still on the float",
  );
  assert.match(downloadStatus({ ...base, shown, diving: true }), /^float under water/);
  assert.match(downloadStatus({ ...base, cleared: true }), /^mission in progress/);
  const active = { ...base, shown, download: { active: true }, downloadText: "12 / 58 records" };
  assert.equal(downloadStatus(active), "downloading · 12 / 58 records");
});

test("graphKey: the traces named, the hull length and the sensor port from the profile", () => {
  const lines = graphKey({ fields: { float_length_m: 0.8, port_top_m: 0.03 } }, { float_length_m: 0.6 });
  assert.match(lines[0], /top \+ 0\.80 m hull/);
  assert.match(lines[1], /deep hold at the float's bottom, shallow hold at its top/);
  assert.match(lines[2], /0\.03 m below the top/);
  assert.match(graphKey(null, { float_length_m: 0.6 })[0], /0\.60 m hull/);
  assert.equal(graphKey(null, {}).length, 2);
});
