import assert from "node:assert/strict";
import { test } from "node:test";

import { applyQuestion, goProfileCheck, judgeProfileLines, profileRows, sensorBands, showValue } from "../src/float_profile_model.js";
import { MATE } from "../src/contract.js";

const FIELDS = [
  { name: "company", group: "company" },
  { name: "float_length_m", group: "geometry", unit: "m" },
  { name: "port_top_m", group: "geometry", unit: "m" },
];

test("rows mark exactly the fields that differ, comparing as float32", () => {
  const rows = profileRows(FIELDS, { company: "EX01", float_length_m: 0.800000011920929, port_top_m: 0.02 }, { company: "EX42", float_length_m: 0.8, port_top_m: 0.02 });
  assert.deepEqual(rows.map((r) => [r.name, r.differs]), [["company", true], ["float_length_m", false], ["port_top_m", false]]);
  assert.equal(profileRows(FIELDS, null, { company: "EX42" })[0].differs, false); // nothing to compare yet
});

test("values print short", () => {
  assert.equal(showValue(0.800000011920929), "0.8");
  assert.equal(showValue(undefined), "—");
  assert.equal(showValue("cascade"), "cascade");
});

test("GO's dialog warns with the differing fields only when the float is not the expected profile", () => {
  assert.equal(goProfileCheck(null), null);
  assert.equal(goProfileCheck({ expected: null, matches: null }), null);
  assert.equal(goProfileCheck({ expected: { hash: "aa" }, float: { hash: "aa" }, status_hash: "aa", matches: true, differences: [] }), null);
  const check = goProfileCheck({
    expected: { hash: "c6c4e913" },
    float: { hash: "7b8b4a17" },
    matches: false,
    differences: [{ name: "float_length_m", float: 0.6, file: 0.8 }],
  });
  assert.ok(check.canForce);
  assert.match(check.warning, /float_length_m 0\.6 on the float, 0\.8 expected/);
  assert.match(check.warning, /7b8b4a17.*c6c4e913/);
});

test("the judges get the sensor offset and each band in the sensor's depth", () => {
  const rules = { ...MATE, deep_band: "plus_minus" };
  const b = sensorBands({ float_length_m: 0.8, port_top_m: 0.02 }, rules);
  assert.equal(b.portAboveBottomM, 0.78);
  assert.deepEqual(b.deepPlusMinus, { lo: 2.17, hi: 2.83, sensorLo: 1.39, sensorHi: 2.05 });
  assert.deepEqual(b.deepAsWritten, { lo: 2.27, hi: 2.83, sensorLo: 1.49, sensorHi: 2.05 });
  assert.deepEqual(b.shallow, { lo: 0.07, hi: 0.73, sensorLo: 0.09, sensorHi: 0.75 });
  const lines = judgeProfileLines({ hash: "c6c4e913", fields: { float_length_m: 0.8, port_top_m: 0.02, hull_diameter_m: 0.15, syringe_ml: 100, water_kg_m3: 996.79 } }, rules);
  assert.ok(lines.some((l) => l.includes("0.02 m below the top, 0.78 m above the bottom")));
  assert.ok(lines.some((l) => l.includes("as written 2.27–2.83 m = sensor 1.49–2.05 m")));
  assert.ok(lines.some((l) => l.includes("deep band for the sensor 1.39–2.05 m (bottom 2.17–2.83 m)")));
  assert.ok(lines.some((l) => l.includes("shallow band for the sensor 0.09–0.75 m (top 0.07–0.73 m)")));
  assert.match(judgeProfileLines(null, rules)[0], /not known/);
});

test("apply's question lists the commands it will send", () => {
  const q = applyQuestion({
    same: false,
    float_hash: "a",
    differences: [{ name: "company" }],
    commands: [{ command: "COMPANY_SET", params: { company: "EX42" } }],
  });
  assert.match(q, /1 field\(s\) differ; 1 command\(s\): COMPANY_SET EX42/);
});
