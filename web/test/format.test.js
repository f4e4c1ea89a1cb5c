// Display helpers: units and times as every view shows them.
import { test } from "node:test";
import assert from "node:assert/strict";

import { ageText, fixed, volts } from "../src/format.js";

test("volts: millivolts as volts, nothing for a missing or zero reading", () => {
  assert.equal(volts(12582), 12.582);
  assert.equal(volts(0), null);
  assert.equal(volts(undefined), null);
  assert.equal(volts("12582"), null);
});

test("ageText: seconds under a minute, then minutes and seconds", () => {
  assert.equal(ageText(4400), "4 s ago");
  assert.equal(ageText(59_400), "59 s ago");
  assert.equal(ageText(125_000), "2 min 5 s ago");
});

test("fixed: a dash for anything that is not a finite number", () => {
  assert.equal(fixed(2.456, 2), "2.46");
  assert.equal(fixed(NaN, 2), "—");
  assert.equal(fixed(Infinity, 1), "—");
  assert.equal(fixed(null, 1), "—");
  assert.equal(fixed("2.5", 1), "—");
});
