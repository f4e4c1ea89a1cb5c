// The judges' view: the rulebook's human line of a packet and each hold's packets.
import { test } from "node:test";
import assert from "node:assert/strict";

import { holdsOf, mateLine } from "../src/judge_model.js";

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
