import assert from "node:assert/strict";
import { test } from "node:test";

import { activeText, drillConfirmation, drillRows, drillState, durationText, faultRequest, lossRequest } from "../src/simulator_model.js";

const SIM = {
  drills: [
    { kind: "link_drop", windowed: true, value: null },
    { kind: "battery_sag", windowed: true, value: { meaning: "volts of extra sag", min: 0, max: 12 } },
    { kind: "espa_reset", windowed: false, value: { meaning: "bytes torn", min: 0, max: 200 } },
    { kind: "new_kind", windowed: false, value: null },
  ],
  active_faults: [{ kind: "link_drop", since_s: 10, duration_s: 20, ends_at_s: 30 }],
};

test("rows follow float-sim's catalog, with labels, confirmation and the active fault", () => {
  const rows = drillRows(SIM);
  assert.deepEqual(
    rows.map((r) => r.kind),
    ["link_drop", "battery_sag", "espa_reset", "new_kind"],
  );
  assert.equal(rows[0].label, "Radio drop");
  assert.equal(rows[0].active.ends_at_s, 30);
  assert.equal(rows[1].active, null);
  assert.equal(rows[2].confirm, true);
  assert.equal(rows[3].label, "new_kind"); // unknown to the dashboard: shown by name, still usable
  assert.deepEqual(drillRows(null), []);
});

test("typed values are checked against the drill's range before anything is sent", () => {
  const [drop, sag, reset] = drillRows(SIM);
  assert.deepEqual(faultRequest(drop, "", ""), { kind: "link_drop", durationS: 0, value: null });
  assert.deepEqual(faultRequest(sag, "30", "1.5"), { kind: "battery_sag", durationS: 30, value: 1.5 });
  assert.match(faultRequest(sag, "30", "40").error, /between 0 and 12/);
  assert.match(faultRequest(drop, "-1", "").error, /duration/);
  assert.match(faultRequest(drop, "NaN", "").error, /must be a number/);
  assert.match(faultRequest(sag, "", "Infinity").error, /must be a number/);
  assert.deepEqual(faultRequest(reset, "99", ""), { kind: "espa_reset", durationS: 0, value: null }); // no duration: one event
});

test("loss rate in [0, 1]", () => {
  assert.deepEqual(lossRequest("0.25"), { rate: 0.25 });
  assert.match(lossRequest("2").error, /between 0 and 1/);
  assert.match(lossRequest("").error, /number/);
});

test("disruptive drills ask first, the others do not", () => {
  const [drop, , reset] = drillRows(SIM);
  assert.equal(drillConfirmation(drop), null);
  assert.match(drillConfirmation(reset).text, /ESPA reset/);
});

test("an active fault says how long it has left", () => {
  assert.equal(activeText(SIM.active_faults[0], 18.2), "active, 12 s left");
  assert.equal(activeText({ ends_at_s: null }, 5), "active until ended");
});

test("a drill's duration says its unit and what it is on the deck's clock at float-sim's pace", () => {
  assert.equal(durationText(6, 1), "6 s");
  assert.equal(durationText(6, 5), "6 s simulated ≈ 1.2 s wall at 5×");
  assert.equal(durationText(120, 2), "120 s simulated ≈ 60 s wall at 2×");
  assert.equal(activeText({ ends_at_s: 30, duration_s: 20 }, 18.2, 5), "active, 12 s simulated ≈ 2.4 s wall at 5× left");
  assert.equal(durationText(NaN, 5), "");
});

test("a drill is sent, then active while float-sim says so, then ended; an instant one says it happened", () => {
  const windowed = { windowed: true, active: null };
  assert.deepEqual(drillState(windowed, undefined), { state: "", text: "" });
  assert.deepEqual(drillState(windowed, { sent: true }), { state: "sent", text: "sent" });
  assert.equal(drillState({ windowed: true, active: { ends_at_s: null } }, { sent: true }).state, "active");
  assert.deepEqual(drillState(windowed, { sent: true, wasActive: true }), { state: "ended", text: "ended" });
  assert.match(drillState({ windowed: false, active: null }, { sent: true }).text, /instant drill/);
});
