// The one place station events become dashboard state: each event type as the views rely on it.
import { test } from "node:test";
import assert from "node:assert/strict";

import { Store, downloadState } from "../src/store.js";

const ts = Date.now() / 1000;

test("a snapshot sets the bridge, serial link, command in flight and download", () => {
  const s = new Store();
  s.apply({
    type: "snapshot",
    ts,
    bridge: { state: "CONNECTED", received_at: ts },
    serial: { connected: true, port: "/dev/pts/3" },
    command: { name: "GO", phase: "executing" },
    consistency: { consistent: true, reason: null, auto_mode_risk: false },
    float_idle: "FLOAT_IDLE",
    download: { type: "download", state: "running", records: 3, bytes: 700, total_records: 57 },
  });
  assert.equal(s.state.bridge.state, "CONNECTED");
  assert.equal(s.state.serial.port, "/dev/pts/3");
  assert.equal(s.commandBusy(), true);
  assert.equal(s.state.floatIdle, "FLOAT_IDLE");
  assert.deepEqual([s.state.download.active, s.state.download.received, s.state.download.total], [true, 3, 57]);
});

test("a command's phases: busy while awaiting and executing, free and logged when done or failed", () => {
  const s = new Store();
  s.apply({ type: "command", command: "GO", phase: "awaiting_ack", ts });
  assert.equal(s.commandBusy(), true);
  s.apply({ type: "ack", command: "GO", ack: "GO_RECVD", ts });
  assert.deepEqual(s.state.lastResult, { command: "GO", ok: true, text: "GO: GO_RECVD" });
  s.apply({ type: "command", command: "GO", phase: "done", ts });
  assert.equal(s.commandBusy(), false);
  s.apply({ type: "command", command: "PROFILE_SET", phase: "failed", reason: "no PROFILE_RECVD within 3 s", ts });
  assert.equal(s.state.lastResult.ok, false);
  assert.match(s.state.log.at(-1).text, /PROFILE_SET failed: no PROFILE_RECVD within 3 s/);
});

test("an unsolicited ACK and a rejected packet are shown as errors, not as results", () => {
  const s = new Store();
  s.apply({ type: "ack", command: "GO", ack: "GO_RECVD", unsolicited: true, ts });
  assert.equal(s.state.lastResult, null);
  s.apply({ type: "rejected", text: '{"depth_m":NaN}', reason: "packet rejected: depth_m is not finite", ts });
  assert.deepEqual(
    s.state.log.map((l) => l.kind),
    ["error", "error"],
  );
});

test("heartbeats and STATUS polls stay out of the log; other lines go in", () => {
  const s = new Store();
  s.apply({ type: "line", direction: "tx", text: "STATUS", ts });
  s.apply({ type: "line", direction: "rx", text: "FLOAT_IDLE", ts });
  s.apply({ type: "line", direction: "rx", text: "CONNECTED | AUTO_MODE_NO | CONN_OK | BATTERY: 12582 |", ts });
  s.apply({ type: "line", direction: "rx", text: "GO_RECVD", ts });
  assert.deepEqual(
    s.state.log.map((l) => l.text),
    ["GO_RECVD"],
  );
});

test("live packets draw the live view, replayed records do not; PROFILE_GET and CASCADE_GET fill values", () => {
  const s = new Store();
  s.apply({ type: "packet", kind: "predescent", packet: { depth_m: 0.01, company_number: "EX01" }, text: "{}", ts });
  s.apply({ type: "packet", kind: "judge", packet: { depth_m: 1.2 }, text: "{}", ts });
  assert.equal(s.state.live.length, 2);
  assert.equal(s.state.preDescent.packet.company_number, "EX01");
  s.apply({ type: "download", state: "running", records: 1, bytes: 200, ts });
  s.apply({ type: "packet", kind: "judge", packet: { depth_m: 2.4 }, text: "{}", ts });
  assert.equal(s.state.live.length, 2, "a replayed record is not live");
  s.apply({ type: "packet", kind: "profile", packet: { deep_m: 2.5 }, text: "{}", ts });
  s.apply({ type: "packet", kind: "cascade_params", packet: { params: { kp: [1, 0, 5] } }, text: "{}", ts });
  assert.deepEqual(s.state.floatValues, { profile: { deep_m: 2.5 }, cascade: { kp: [1, 0, 5] } });
});

test("serial, idle, consistency and mission events; an unknown type changes nothing", () => {
  const s = new Store();
  const stored = [];
  s.onMissionStored = (id) => stored.push(id);
  s.apply({ type: "serial", connected: false, port: "/dev/ttyUSB0", disconnects: 1, ts });
  assert.deepEqual([s.state.serial.connected, s.state.serial.disconnects], [false, 1]);
  s.apply({ type: "idle", text: "FLOAT_IDLE_W_DATA", has_data: true, ts });
  assert.equal(s.state.floatIdle, "FLOAT_IDLE_W_DATA");
  s.apply({ type: "consistency", consistent: false, reason: "CONN_LOST", auto_mode_risk: false, ts });
  assert.equal(s.state.consistency.reason, "CONN_LOST");
  s.apply({ type: "mission", mission: { id: 7 }, duplicate: false, ts });
  assert.deepEqual(stored, [7]);
  const before = s.state;
  s.apply({ type: "from_a_newer_station", ts });
  assert.equal(s.state, before);
});

test("the log keeps the last 400 lines", () => {
  const s = new Store();
  for (let i = 0; i < 450; i++) s.apply({ type: "error", text: `e${i}`, ts });
  assert.equal(s.state.log.length, 400);
  assert.equal(s.state.log[0].text, "e50");
});

test("downloadState: a progress event's fields, running unless it says otherwise", () => {
  assert.deepEqual(downloadState({ records: 2, bytes: 10 }), {
    active: true,
    state: "running",
    received: 2,
    bytes: 10,
    total: null,
    totalBytes: null,
    etaS: null,
  });
  assert.equal(downloadState({ state: "stored" }).active, false);
});

test("the event log so far goes in front of what the WebSocket brought, each line once", () => {
  const s = new Store();
  s.apply({ type: "line", direction: "rx", text: "GO_RECVD", ts: ts + 10 });
  s.loadHistory([
    { ts: ts + 1, kind: "tx", text: "GO" },
    { ts: ts + 2, kind: "station", text: "# station: GO accepted: its data will be downloaded automatically" },
    { ts: ts + 10, kind: "rx", text: "GO_RECVD" }, // the WebSocket brought it already
    { ts: ts + 20, kind: "rx", text: "LATER" }, // after the first live entry: the WebSocket's to bring
  ]);
  assert.deepEqual(
    s.state.log.map((e) => [e.kind, e.text, !!e.history]),
    [
      ["tx", "GO", true],
      ["info", "# station: GO accepted: its data will be downloaded automatically", true],
      ["rx", "GO_RECVD", false],
    ],
  );
});

test("the automatic download's state follows its events and says when it is done", () => {
  const s = new Store();
  s.apply({ type: "snapshot", ts, bridge: null, serial: { connected: true }, auto_download: { enabled: true, state: "idle" } });
  assert.equal(s.state.autoDownload.state, "idle");
  s.apply({ type: "auto_download", ts, enabled: true, armed: false, state: "done", mission_id: 3, detail: "mission 3 downloaded" });
  assert.equal(s.state.autoDownload.mission_id, 3);
  assert.equal(s.state.log.at(-1).text, "automatic download done: mission #3");
});
