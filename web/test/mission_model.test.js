// A stored mission as the mission view draws it: profiles, hold windows, checklist, columns, label.
import { test } from "node:test";
import assert from "node:assert/strict";

import { missionLabel, missionModel } from "../src/mission_model.js";

const rec = (seq, packet) => ({ seq, received_at: 0, packet, raw: JSON.stringify(packet) });

const mission = {
  id: 3,
  complete: true,
  hil: false,
  predescent: { company_number: "EX01", profile_id: 0, time_s: 0, depth_m: 0 },
  records: [
    rec(0, { company_number: "EX01", profile_id: 0, time_s: 0, depth_m: 0, kind: "pre_descent" }),
    rec(1, { company_number: "EX01", profile_id: 1, time_s: 5, depth_m: 1.0, phase: "descend", kind: "judge" }),
    rec(2, { company_number: "EX01", profile_id: 1, time_s: 10, depth_m: 2.2, ref: "bottom", kind: "judge" }),
    rec(3, { company_number: "EX01", profile_id: 1, time_s: 10, depth_m: 2.5, kind: "event" }),
    rec(4, { company_number: "EX01", profile_id: 2, time_s: 60, depth_m: 0.4, kind: "judge", extra: 1 }),
  ],
  verdict: {
    pass: false,
    rules: { deep_target_bottom_m: 2.5, shallow_target_top_m: 0.4, tolerance_m: 0.33, float_length_m: 0.6 },
    requirements: [{ id: "min_packets", pass: false, detail: "3 of 20" }],
    profiles: [
      {
        profile_id: 1,
        requirements: [{ id: "deep_hold", pass: false, detail: "1 of 7", evidence: [{ seq: 2, time_s: 10 }] }],
      },
    ],
  },
};

test("judge packets per profile, with top and bottom from depth_m, ref and the float's length", () => {
  const m = missionModel(mission);
  assert.deepEqual(
    m.profiles.map((p) => [p.id, p.points.length]),
    [
      [1, 2],
      [2, 1],
    ],
  );
  const [top, bottom] = [m.profiles[0].points[1].top, m.profiles[0].points[1].bottom];
  assert.equal(bottom, 2.2); // ref: bottom
  assert.ok(Math.abs(top - 1.6) < 1e-9);
  assert.deepEqual(m.boundaries, [
    { id: 1, t: 5 },
    { id: 2, t: 60 },
  ]);
});

test("hold windows and the checklist come from the station's verdict", () => {
  const m = missionModel(mission);
  assert.deepEqual(m.holds, [{ profile: 1, kind: "deep_hold", pass: false, start: 10, end: 10, seqs: [2] }]);
  assert.ok(m.holdSeqs.has(2));
  assert.equal(m.checklist.pass, false);
  assert.deepEqual(
    m.checklist.items.map((i) => [i.id, i.profile]),
    [
      ["min_packets", null],
      ["deep_hold", 1],
    ],
  );
});

test("the spec's columns first, in order, then any other key", () => {
  const m = missionModel(mission);
  assert.deepEqual(m.columns.slice(0, 4), ["company_number", "profile_id", "time_s", "depth_m"]);
  assert.ok(m.columns.includes("extra"));
  assert.equal(m.rows.length, 5);
  assert.equal(m.preDescent.company_number, "EX01");
});

test("a mission without a verdict still draws, with the MATE bands by default", () => {
  const m = missionModel({ id: 1, records: [] });
  assert.equal(m.rules.deepTargetBottom, 2.5);
  assert.deepEqual(m.checklist, { pass: null, items: [] });
});

test("missionLabel: id, HIL, packets, incomplete and the verdict", () => {
  const label = missionLabel({ id: 4, hil: true, record_count: 57, complete: false, verdict: { pass: true } });
  assert.equal(label, "#4 · HIL (simulated depth) · 57 packets · incomplete · PASS");
  assert.equal(missionLabel({ id: 5, record_count: 9, verdict: { pass: false } }), "#5 · 9 packets · FAIL");
});

test("missionLabel: the kind, the GO time in UTC and the verdict by the kind's own standard", () => {
  const go = Date.UTC(2026, 11, 22, 7, 31, 40) / 1000;
  const plan = { id: 6, kind_label: "fit test plan", go_at: go, record_count: 24, verdict: { pass: true }, mate_pass: null, judged: { summary: "plan flown" } };
  assert.equal(missionLabel(plan), "#6 · fit test plan · GO 2026-12-22 07:31 UTC · 24 packets · plan flown");
  assert.doesNotMatch(missionLabel({ ...plan, judged: { summary: "plan not completed" } }), /FAIL/);
  const run = { id: 7, kind_label: "MATE run", go_at: go, record_count: 58, verdict: { pass: false }, judged: { summary: "FAIL" } };
  assert.equal(missionLabel(run), "#7 · MATE run · GO 2026-12-22 07:31 UTC · 58 packets · FAIL");
  assert.equal(missionLabel({ id: 8, stored_at: go, record_count: 3 }), "#8 · stored 2026-12-22 07:31 UTC · 3 packets");
});

test("missionModel: a fit plan's verdict names its own holds in the checklist", () => {
  const rules = { min_packets: 10, profiles: [1], deep_target_bottom_m: 2.4, shallow_target_top_m: 0.9, tolerance_m: 0.15, hold_packets: 5 };
  const verdict = { pass: true, rules, requirements: [{ id: "both_profiles", pass: true }], profiles: [{ profile_id: 1, requirements: [{ id: "deep_hold", pass: true, evidence: [] }] }] };
  const names = missionModel({ id: 1, records: [], verdict }).checklist.items.map((i) => i.name);
  assert.deepEqual(names, ["its profile present", "deep hold: 5 packets at 2.4 m ±0.15 (bottom)"]);
});
