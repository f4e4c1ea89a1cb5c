// The float's own job (boot homing) from station events, and how it reads on the deck.
import { test } from "node:test";
import assert from "node:assert/strict";

import { describeFloatJob, nextFloatJob } from "../src/float_job.js";

const begin = { type: "signal", sig: "job", job: "homing", phase: "begin", cause: "boot", expect_s: 26.9, ts: 100 };

test("a job begins with its signal and ends with its end signal", () => {
  const job = nextFloatJob(null, begin);
  assert.deepEqual(job, { job: "homing", cause: "boot", since: 100, expect_s: 26.9 });
  assert.equal(nextFloatJob(job, { type: "signal", sig: "job", job: "homing", phase: "end", result: "done" }), null);
});

test("an idle float or an idle, linked STATUS ends it; other signals and a busy STATUS do not", () => {
  const job = nextFloatJob(null, begin);
  assert.equal(nextFloatJob(job, { type: "idle", text: "FLOAT_IDLE" }), null);
  assert.equal(nextFloatJob(job, { type: "status", bridge: { state: "CONNECTED", link: "CONN_OK" } }), null);
  assert.equal(nextFloatJob(job, { type: "status", bridge: { state: "EXECUTING_CMD", link: "CONN_OK" } }), job);
  assert.equal(nextFloatJob(job, { type: "signal", sig: "busy", command: "GO" }), job);
  assert.equal(nextFloatJob(job, { type: "signal", sig: "job", job: "other", phase: "end" }), job);
});

test("a snapshot carries the station's view (a page opened mid-homing)", () => {
  const station = { job: "homing", cause: "boot", since: 90, expect_s: 26.9 };
  assert.deepEqual(nextFloatJob(null, { type: "snapshot", float_job: station }), station);
  assert.equal(nextFloatJob(station, { type: "snapshot", float_job: null }), null);
});

test("it reads as homing with elapsed time and the estimate, never past 95 %", () => {
  const job = nextFloatJob(null, begin);
  const early = describeFloatJob(job, 110);
  assert.match(early.text, /^Homing the syringe after boot: 10 s of about 27 s/);
  assert.ok(Math.abs(early.fraction - 10 / 26.9) < 1e-9);
  assert.equal(describeFloatJob(job, 200).fraction, 0.95);
  const noEstimate = describeFloatJob({ ...job, expect_s: null, cause: "command" }, 105);
  assert.deepEqual(noEstimate, { text: "Homing the syringe: 5 s", fraction: null });
});

test("a page that missed the begin learns the job from its repeats, and keeps when it began", () => {
  const running = { type: "signal", sig: "job", job: "homing", phase: "running", cause: "boot", elapsed_s: 4, expect_s: 26.9, ts: 104 };
  const job = nextFloatJob(null, running);
  assert.deepEqual(job, { job: "homing", cause: "boot", since: 100, expect_s: 26.9 });
  assert.equal(nextFloatJob(job, { ...running, elapsed_s: 5, ts: 105.2 }), job);
});
