// The Fit panel's pure parts (views/fit_panel.js): the geometry the operator entered, a flash-log
// fetch's progress text and the report's account of the geometry.
import { test } from "node:test";
import assert from "node:assert/strict";

import { enteredGeometry, fetchText, geometryLines } from "../src/views/fit_panel.js";

test("empty geometry fields are left out, so the station takes them from the float's profile", () => {
  assert.deepEqual(enteredGeometry({ length_m: "", diameter_m: " 0.12 ", syringe_ml: "100", stroke_ml: "" }), {
    diameter_m: 0.12,
    syringe_ml: 100,
  });
  assert.deepEqual(enteredGeometry({ length_m: "" }), {});
});

test("a field that is no number is refused with its name", () => {
  assert.throws(() => enteredGeometry({ length_m: "0,6" }), /length_m: "0,6" is not a number/);
  assert.throws(() => enteredGeometry({ syringe_ml: "Infinity" }), /syringe_ml/);
});

test("a fetch's progress says rows of the total, and a resume after a drop", () => {
  assert.equal(fetchText({ rows: 40, total_records: 210, attempts: 1 }), "40 / 210 rows");
  assert.equal(fetchText({ rows: 40, total_records: null, attempts: 1 }), "40 / ? rows");
  assert.match(fetchText({ rows: 120, total_records: 210, attempts: 3 }), /attempt 3: resumed after a radio drop/);
  assert.equal(fetchText(null), "");
});

test("the report's geometry lines say where each input came from and what it moves", () => {
  const lines = geometryLines({
    inputs: {
      diameter_m: { value: 0.12, unit: "m", source: "the mission's float profile" },
      syringe_ml: { value: 60, unit: "mL", source: "default" },
    },
    affects: { diameter_m: { moves: ["dry_mass_kg", "drag_coefficient"] }, syringe_ml: { moves: [] } },
  });
  assert.deepEqual(lines, [
    "diameter_m 0.12 m from the mission's float profile; moves dry_mass_kg, drag_coefficient",
    "syringe_ml 60 mL from default; only the fit's start",
  ]);
  assert.deepEqual(geometryLines(null), []);
});
