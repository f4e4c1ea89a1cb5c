import assert from "node:assert/strict";
import { test } from "node:test";

import { overlayDatasets, recordsSpan } from "../src/truth_model.js";

const COLORS = { truthTop: "#111", truthBottom: "#222" };
const BODY = {
  available: true,
  series: [
    {
      name: "truth",
      label: "float-sim ground truth",
      points: [
        { t_s: 0, top_m: 0, bottom_m: 0.6 },
        { t_s: 50, top_m: 1.9, bottom_m: 2.5 },
        { t_s: 400, top_m: 0, bottom_m: 0.6 },
      ],
    },
  ],
};

test("truth becomes two dashed series marked as an overlay, cut to the records' span", () => {
  const sets = overlayDatasets(BODY, COLORS, 60);
  assert.equal(sets.length, 2);
  assert.deepEqual(
    sets.map((s) => s.label),
    ["float-sim ground truth · top of float", "float-sim ground truth · bottom of float"],
  );
  assert.ok(sets.every((s) => s.overlay && s.borderDash.length === 2));
  assert.deepEqual(sets[1].data, [
    { x: 0, y: 0.6 },
    { x: 50, y: 2.5 },
  ]);
});

test("no truth: nothing drawn", () => {
  assert.deepEqual(overlayDatasets({ available: false, reason: "not simulated" }, COLORS), []);
  assert.deepEqual(overlayDatasets(null, COLORS), []);
});

test("the records' span is their last mission time", () => {
  const mission = { records: [{ packet: { time_s: 3 } }, { packet: { time_s: 250.5 } }, { packet: {} }] };
  assert.equal(recordsSpan(mission), 250.5);
  assert.equal(recordsSpan({ records: [] }), null);
});
