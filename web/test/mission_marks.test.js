// The marks on the mission plot and in its checklist: resets, restarted holds, faults and drills.
import { test } from "node:test";
import assert from "node:assert/strict";

import { drillMarks, eventKind, missionMarks, recordMarks } from "../src/mission_marks.js";

const rec = (time_s, phase, kind = "event") => ({ seq: 1, packet: { company_number: "EX42", profile_id: 1, time_s, phase, kind } });

test("event rows: an ESPA reset, a hold restarted or left, a timeout are marks; a hold held is not", () => {
  assert.equal(eventKind("resumed_after_reset:hold_deep"), "reset");
  assert.equal(eventKind("hold_deep:restarted:depth_gap=3.1s"), "restart");
  assert.equal(eventKind("hold_shallow:left_band:held=12.0s"), "restart");
  assert.equal(eventKind("descent_timeout:never_in_band"), "fault");
  assert.equal(eventKind("hold_deep:held"), null);
  assert.equal(eventKind(undefined), null);
  const marks = recordMarks([rec(95, "hold_deep:restarted:depth_gap=3.1s"), rec(40, "resumed_after_reset:descending"), rec(60, "hold_deep", "judge"), rec(130, "hold_deep:held")]);
  assert.deepEqual(
    marks.map((m) => [m.t, m.kind, m.text]),
    [
      [40, "reset", "ESPA reset: resumed_after_reset:descending"],
      [95, "restart", "hold restarted: hold_deep:restarted:depth_gap=3.1s"],
    ],
  );
});

test("drills are placed in mission time from the live pre-descent packet; pace changes and refusals are not", () => {
  const zero = 1766390400;
  const drills = [
    { ts: zero - 5, command: "fault link_drop 5", ok: true }, // before the flight
    { ts: zero + 30, command: "fault link_drop 5", ok: true },
    { ts: zero + 31, command: "speed 20", ok: true },
    { ts: zero + 32, command: "fault bogus 1", ok: false },
    { ts: zero + 500, command: "fault espa_reset 0", ok: true }, // after the last record
  ];
  assert.deepEqual(drillMarks(drills, zero, 300), [{ t: 30, kind: "drill", text: "drill: fault link_drop 5" }]);
  assert.deepEqual(drillMarks(drills, null, 300), []);
});

test("a stored mission's marks: its event rows and the drills in its flight, in time order", () => {
  const mission = { predescent_received_at: 1000, records: [rec(0, "deployed", "pre_descent"), rec(80, "resumed_after_reset:hold_deep"), rec(200, "hold_shallow", "judge")] };
  const marks = missionMarks(mission, [{ ts: 1050, command: "fault espa_reset 0", ok: true }]);
  assert.deepEqual(marks.map((m) => [m.t, m.kind]), [[50, "drill"], [80, "reset"]]);
  assert.deepEqual(missionMarks({ records: [] }), []);
});
