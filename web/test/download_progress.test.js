// The download bar: n / N records with the float's announced total, an indeterminate bar without one.
import { test } from "node:test";
import assert from "node:assert/strict";

import { downloadView } from "../src/download_progress.js";

const base = { active: true, state: "running", received: 12, bytes: 2048, total: null, totalBytes: null, etaS: null };

test("with DATA_TOTAL: records n / N, kB of kB and the ETA; the bar counts bytes", () => {
  const v = downloadView({ ...base, total: 57, totalBytes: 13312, etaS: 9.2 });
  assert.equal(v.text, "12 / 57 records · 2.0 kB / 13.0 kB · ETA 10 s");
  assert.deepEqual([v.max, v.value], [13312, 2048]);
});

test("a stored download fills the bar; a long ETA reads in minutes", () => {
  assert.equal(downloadView({ ...base, total: 57, totalBytes: 13312, state: "stored", active: false }).value, 13312);
  assert.match(downloadView({ ...base, total: 57, totalBytes: 13312, etaS: 125 }).text, /ETA 2 min 5 s$/);
  assert.match(downloadView({ ...base, total: 57, totalBytes: 13312, etaS: 0 }).text, /almost done$/);
});

test("an older float that announces no total: the count so far and an indeterminate bar", () => {
  const v = downloadView(base);
  assert.equal(v.text, "12 records · 2.0 kB");
  assert.equal(v.value, null);
  assert.equal(downloadView({ ...base, active: false, state: "incomplete" }).value, 12);
});
