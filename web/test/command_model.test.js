// The command panel's decisions: sections, confirmations, pre-filled fields and CASCADE_GET's values.
import { test } from "node:test";
import assert from "node:assert/strict";

import { cascadeRange, choicesFor, confirmationFor, groupCommands, mergeCascade, prefill } from "../src/command_model.js";

const table = [
  { name: "GO", group: "Mission", confirm: "starts the mission", params: [] },
  { name: "PROFILE_SET", group: "Mission", params: [{ name: "deep_m" }, { name: "shallow_m" }] },
  { name: "CASCADE_SET", group: "Tuning", params: [{ name: "name" }, { name: "value" }] },
  { name: "CLEAR_SD", group: "Maintenance", confirm: "erases the log", params: [] },
  { name: "NEW_THING", group: "Future", params: [] },
];

test("sections in the panel's order without the primary commands; an unknown group goes to Other", () => {
  const sections = groupCommands(table);
  assert.deepEqual(
    sections.map((s) => [s.group, s.commands.map((c) => c.name)]),
    [
      ["Mission", ["PROFILE_SET"]],
      ["Tuning", ["CASCADE_SET"]],
      ["Maintenance", ["CLEAR_SD"]],
      ["Other", ["NEW_THING"]],
    ],
  );
});

test("GO asks first, and warns while the float holds data not yet downloaded", () => {
  const go = table[0];
  assert.equal(confirmationFor(table[1], {}), null);
  assert.equal(confirmationFor(go, { bridge: { state: "CONNECTED" } }).warning, null);
  const c = confirmationFor(go, { bridge: { state: "CONNECTED_W_DATA" } });
  // GO's dialog names the company number and profile it flies (here: not read yet)
  assert.equal(c.text, "GO: starts the mission. Company number and profile: not read yet (the station reads and checks them before GO).");
  const read = confirmationFor(go, { floatProfile: { float: { hash: "1a2b3c4d", fields: { company: "EX42" } }, expected: null } });
  assert.match(read.text, /^GO: starts the mission\. Company EX42 · float profile 1a2b3c4d \(no team file\)/);
  assert.match(c.warning, /CONNECTED_W_DATA/);
  assert.match(confirmationFor(go, { bridge: null, floatIdle: "FLOAT_IDLE_W_DATA" }).warning, /LISTENING/);
});

test("fields pre-fill from the float's reported values first, else from what was last sent", () => {
  const got = prefill(table[1], { profile: { deep_m: 2.5 } }, { PROFILE_SET: { deep_m: 3, shallow_m: 0.4 } });
  assert.deepEqual(got, { deep_m: { value: "2.5", source: "float" }, shallow_m: { value: "0.4", source: "last sent" } });
});

test("CASCADE_GET's parameters become CASCADE_SET's choices, value and range", () => {
  let cascade = mergeCascade(null, { params: { kp: [1.5, 0, 10], bad: [1, "x", 2] } });
  cascade = mergeCascade(cascade, { params: { ki: [0.1, 0, 1] } });
  assert.deepEqual(Object.keys(cascade), ["kp", "ki"]);
  const cs = table[2];
  assert.deepEqual(prefill(cs, { cascade }, {}), {
    name: { value: "kp", source: "float" },
    value: { value: "1.5", source: "float" },
  });
  assert.deepEqual(choicesFor(cs, cs.params[0], { cascade })[1], { value: "ki", hint: "0…1, now 0.1" });
  assert.deepEqual(cascadeRange({ cascade }, "ki"), { now: 0.1, min: 0, max: 1 });
  assert.equal(cascadeRange({ cascade }, "nope"), null);
});
