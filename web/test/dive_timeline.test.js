// The dive predicted from the profile while the radio is silent under water.
import { test } from "node:test";
import assert from "node:assert/strict";

import { describeDive, diveElapsed, diveTimeline, missionProfile } from "../src/dive_timeline.js";

test("the default profile: two profiles of four legs, then the surface wait; float-sim's 223 s / 253 s", () => {
  const t = diveTimeline(null);
  assert.deepEqual(
    t.legs.map((l) => `${l.leg}:${l.profile}`),
    ["descending:1", "hold_deep:1", "ascending:1", "hold_shallow:1", "descending:2", "hold_deep:2", "ascending:2", "hold_shallow:2", "surface_wait:2"],
  );
  for (let i = 1; i < t.legs.length; i += 1) assert.equal(t.legs[i].start_s, t.legs[i - 1].end_s);
  // float-sim flies the default mission to the surface wait in 223 s and ends it in 253 s.
  assert.ok(Math.abs(t.surface_s - 223) < 10, t.surface_s);
  assert.ok(Math.abs(t.done_s - 253) < 10, t.done_s);
  assert.equal(t.overdue_s, 2 * (180 + 120) + 30 + 60);
});

test("the float's own profile changes the prediction: more profiles, longer holds", () => {
  const base = diveTimeline(null);
  const longer = diveTimeline({ count: 3, hold_s: 60, descent_timeout_s: 200, ascent_timeout_s: 100 });
  assert.equal(longer.legs.length, 3 * 4 + 1);
  assert.ok(longer.surface_s > base.surface_s + 60 * 4);
  assert.equal(longer.overdue_s, 3 * 300 + 30 + 60);
  assert.equal(missionProfile({ count: Number.NaN }).count, 2, "a non-finite value falls back to the rule");
});

test("it names the current leg and the time to the surface, then waits, then raises the alarm", () => {
  const t = diveTimeline(null);
  const holding = describeDive(t, t.legs[1].start_s + 5);
  assert.equal(holding.leg, "hold_deep");
  assert.match(holding.text, /elapsed: holding deep \(profile 1\), predicted; back at the surface in about \d+:\d\d/);
  assert.equal(holding.overdue, false);
  assert.match(describeDive(t, t.surface_s + 5).text, /at the surface, waiting for recovery, predicted; mission ends in about/);
  const late = describeDive(t, t.done_s + 30);
  assert.equal(late.overdue, false);
  assert.match(late.text, /expected done and at the surface since/);
  const overdue = describeDive(t, t.overdue_s + 1);
  assert.equal(overdue.overdue, true);
  assert.match(overdue.text, /OVERDUE/);
});

test("the elapsed time counts from GO's acceptance, in the float's seconds (a simulated float's pace)", () => {
  const state = { command: { name: "GO", phase: "executing", accepted_at: 1000 }, simSpeed: 20 };
  assert.equal(diveElapsed(state, 1010_000, 0), 200);
  assert.equal(diveElapsed({ ...state, simSpeed: 1 }, 1010_000, 0), 10);
  assert.equal(diveElapsed({ ...state, command: { ...state.command, phase: "awaiting_ack" } }, 1010_000, 0), null);
  assert.equal(diveElapsed({ ...state, command: { ...state.command, name: "LISTENING" } }, 1010_000, 0), null);
});
