import assert from "node:assert/strict";
import { test } from "node:test";

import { clampSpeed, clock, MAX_SPEED, ReplayTimeline } from "../src/replay_model.js";

const T0 = 1_800_000_000;
const events = [
  { type: "line", ts: T0 + 12 },
  { type: "status", ts: T0 + 5 }, // out of order on purpose: the timeline sorts
  { type: "packet", ts: T0 + 30 },
  { type: "record", ts: T0 + 90 },
];

const types = (r) => r.events.map((e) => e.type);

test("the span covers the session and every event, in time order", () => {
  const tl = new ReplayTimeline(events, { start: T0, end: T0 + 100 });
  assert.equal(tl.duration, 100);
  assert.deepEqual(
    tl.events.map((e) => e.ts - T0),
    [5, 12, 30, 90],
  );
  const wider = new ReplayTimeline(events, { start: T0 + 10, end: T0 + 20 });
  assert.equal(wider.start, T0 + 5);
  assert.equal(wider.end, T0 + 90);
});

test("seeking forward applies what lies between; back starts over from an empty state", () => {
  const tl = new ReplayTimeline(events, { start: T0, end: T0 + 100 });
  assert.deepEqual(tl.seek(0), { reset: false, events: [] });
  const a = tl.seek(20);
  assert.equal(a.reset, false);
  assert.deepEqual(types(a), ["status", "line"]);
  assert.deepEqual(types(tl.seek(95)), ["packet", "record"]);
  const back = tl.seek(15);
  assert.equal(back.reset, true);
  assert.deepEqual(types(back), ["status", "line"]);
  assert.equal(tl.seek(500).events.length, 2); // clamped to the end
  assert.equal(tl.position, 100);
  tl.seek(-5); // clamped to the start
  assert.equal(tl.position, 0);
});

test("play advances with wall time times the speed, and stops at the end", () => {
  const tl = new ReplayTimeline(events, { start: T0, end: T0 + 100 });
  tl.play(1000);
  assert.deepEqual(types(tl.tick(3000)), []); // 2 s at 1x
  assert.equal(tl.position, 2);
  tl.setSpeed(10, 3000);
  assert.deepEqual(types(tl.tick(4000)), ["status", "line"]); // 10 s more: at 12 s
  assert.equal(tl.position, 12);
  tl.setSpeed(50, 4000);
  const rest = tl.tick(6000); // 100 s more: past the end
  assert.deepEqual(types(rest), ["packet", "record"]);
  assert.equal(tl.playing, false);
  assert.equal(tl.ended, true);
  const again = tl.play(7000); // playing an ended replay starts it over
  assert.equal(again.reset, true);
  assert.equal(tl.position, 0);
});

test("pause holds the position; ticks while paused move nothing", () => {
  const tl = new ReplayTimeline(events, { start: T0, end: T0 + 100 });
  tl.play(0);
  tl.pause(6000);
  assert.equal(tl.position, 6);
  assert.deepEqual(tl.tick(60000), { reset: false, events: [] });
  assert.equal(tl.position, 6);
});

test("speed is kept within 1–50x", () => {
  assert.equal(clampSpeed(0), 1);
  assert.equal(clampSpeed(75), MAX_SPEED);
  assert.equal(clampSpeed("20"), 20);
  assert.equal(clampSpeed(NaN), 1);
  assert.equal(clock(125.7), "2:05");
});

test("an empty session is a zero-length replay", () => {
  const tl = new ReplayTimeline([], {});
  assert.equal(tl.duration, 0);
  assert.deepEqual(tl.seek(10), { reset: false, events: [] });
});
