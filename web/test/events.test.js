// The dashboard's event handlers against the station's WebSocket event schema (docs/events.schema.json,
// made from server/float_station/events.py and checked against it by tests/station/test_event_schema.py).
import { test } from "node:test";
import assert from "node:assert/strict";
import { readFileSync } from "node:fs";

import { Store } from "../src/store.js";

const schema = JSON.parse(readFileSync(new URL("../../docs/events.schema.json", import.meta.url)));
const source = readFileSync(new URL("../src/store.js", import.meta.url), "utf8");

const types = Object.keys(schema.discriminator.mapping);
const defOf = (ref) => schema.$defs[ref.replace("#/$defs/", "")];

/** The smallest event the schema allows: every required field, with a value of its type. */
function example(node) {
  if (node.$ref) return example(defOf(node.$ref));
  if (node.oneOf) return example(node.oneOf[0]); // a signal: its first type
  if ("const" in node) return node.const;
  if (node.enum) return node.enum[0];
  if (node.anyOf) return example(node.anyOf.find((n) => n.type !== "null") ?? node.anyOf[0]);
  switch (node.type) {
    case "object": {
      const out = {};
      for (const key of node.required ?? []) out[key] = example(node.properties[key]);
      return out;
    }
    case "array":
      return [];
    case "string":
      return "x";
    case "integer":
    case "number":
      return 1;
    case "boolean":
      return false;
    default:
      return null;
  }
}

test("the schema lists every event type the station sends", () => {
  for (const t of ["snapshot", "status", "line", "command", "ack", "download", "mission", "serial", "packet"]) {
    assert.ok(types.includes(t), t);
  }
});

test("every event type store.js handles is one the station sends", () => {
  const handled = [...source.matchAll(/case "([a-z_]+)":/g)].map((m) => m[1]);
  assert.ok(handled.length >= 10);
  for (const t of handled) assert.ok(types.includes(t), `store.js handles "${t}", which no event has`);
});

test("the smallest valid event of every type applies without error", () => {
  for (const t of types) {
    const event = example(defOf(schema.discriminator.mapping[t]));
    assert.equal(event.type, t);
    const s = new Store();
    assert.doesNotThrow(() => s.apply(event), t);
  }
});

test("fields the store reads are the schema's: download progress and the serial link", () => {
  const download = example(defOf(schema.discriminator.mapping.download));
  const s = new Store();
  s.apply({ ...download, records: 5, total_records: 9 });
  assert.deepEqual([s.state.download.received, s.state.download.total], [5, 9]);
  const serial = defOf(schema.discriminator.mapping.serial);
  for (const key of ["connected", "port", "disconnects", "reconnects"]) assert.ok(key in serial.properties, key);
  const snapshot = defOf(schema.discriminator.mapping.snapshot);
  for (const key of ["bridge", "serial", "command", "consistency", "float_idle", "download"]) {
    assert.ok(snapshot.required.includes(key), key);
  }
});
