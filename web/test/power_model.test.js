// DOC-004's power table as the Power panel shows it (src/power_model.js).
import { test } from "node:test";
import assert from "node:assert/strict";

import { batteryText, powerRows, powerSummary } from "../src/power_model.js";

const run = {
  id: 3,
  started_at: 1766390400,
  ended_at: 1766390420,
  result: "done",
  cause: null,
  config_hash: "0a1b2c3d",
  setup: { wait_s: 5, stroke_u: 0.3, speed_hz: 1496, u: 0 },
  table: [
    { mode: "waiting", mean_a: 0.0651, peak_a: 0.0668, mean_v: 12.59, min_v: 12.588, samples: 250, dur_s: 5 },
    { mode: "buoyancy_change", mean_a: 0.2512, peak_a: 0.2549, mean_v: 12.562, min_v: 12.56, samples: 470, dur_s: 9.4 },
    { mode: "filling", mean_a: 0.251, peak_a: 0.2549, mean_v: 12.562, min_v: 12.56, samples: 235, dur_s: 4.7 },
    { mode: "emptying", mean_a: 0.2514, peak_a: 0.2547, mean_v: 12.562, min_v: 12.56, samples: 235, dur_s: 4.7 },
  ],
};

test("powerRows: DOC-004's two modes first, peak and mean amps with the battery voltage, then the legs", () => {
  const rows = powerRows(run);
  assert.deepEqual(
    rows.map((r) => r.mode),
    ["waiting", "buoyancy_change", "filling", "emptying"],
  );
  assert.equal(rows[0].label, "Waiting mode");
  assert.equal(rows[0].peak, "0.067 A");
  assert.equal(rows[0].mean, "0.065 A");
  assert.equal(rows[0].battery, "12.59 V (lowest 12.59 V)");
  assert.equal(rows[1].peak, "0.255 A");
  assert.equal(rows[1].leg, false);
  assert.equal(rows[2].leg, true);
  assert.equal(rows[3].detail, "235 samples over 4.7 s");
});

test("powerRows: nothing before the first completed run, a dash for a missing number", () => {
  assert.deepEqual(powerRows(null), []);
  const [row] = powerRows({ table: [{ mode: "waiting", mean_a: null, peak_a: 0.1, mean_v: 12, min_v: 12, samples: 1, dur_s: 1 }] });
  assert.equal(row.mean, "—");
});

test("powerSummary: when and at what speed, and a later run that was aborted", () => {
  assert.match(powerSummary({ latest: null, runs: [] }), /no POWER_TEST yet/);
  const text = powerSummary({ latest: run, runs: [{ ...run, id: 4, result: "aborted", cause: "stop" }] });
  assert.match(text, /measured 2025-12-22 08:00:20 UTC/);
  assert.match(text, /1496 steps\/s \(mission speed\)/);
  assert.match(text, /last run aborted \(stop\)/);
});

test("batteryText: the current beside the voltage only when STATUS carried it (an older float does not)", () => {
  assert.equal(batteryText(12.45, 65), "12.45 V · 65 mA");
  assert.equal(batteryText(12.45, null), "12.45 V");
  assert.equal(batteryText(12.45, undefined), "12.45 V");
});
