// The pre-GO checklist: what it checks, what it asks, and that only the placeholder company blocks GO.
import { test } from "node:test";
import assert from "node:assert/strict";

import { CONTRACT_HASH } from "../src/contract.js";
import { goSummary, PLACEHOLDER_COMPANY, preGoChecklist, releaseCheck, targets } from "../src/pre_go_checklist.js";

const MATE_FIELDS = { company: "EX42", count: 2, deep_bottom_m: 2.5, shallow_top_m: 0.4, tolerance_m: 0.33, hold_s: 30 };

function ready(overrides = {}) {
  return {
    serial: { connected: true },
    bridge: {
      state: "CONNECTED",
      link: "CONN_OK",
      battery_mv: 12600,
      rssi_dbm: -55,
      bridge_contract: CONTRACT_HASH,
      float_contract: CONTRACT_HASH,
    },
    floatJob: null,
    clockSync: { enabled: true, needed: false, last: { ok: true, at: 1766390400, unix_ms: 1766390400000 } },
    floatProfile: { float: { hash: "1a2b3c4d", fields: { ...MATE_FIELDS } }, expected: { hash: "1a2b3c4d" }, matches: true },
    releases: { station: CONTRACT_HASH, bridge: CONTRACT_HASH, float: CONTRACT_HASH, agree: true, detail: "all three" },
    unsentData: false,
    asked: { deck: true, offset: true },
    ...overrides,
  };
}

const byId = (check) => Object.fromEntries(check.items.map((i) => [i.id, i]));

test("a float ready to fly: every item ok, GO not held", () => {
  const check = preGoChecklist(ready());
  assert.equal(check.blocked, false);
  assert.deepEqual(check.items.filter((i) => i.state !== "ok").map((i) => i.id), []);
  assert.equal(byId(check).company.detail, "EX42");
  assert.match(byId(check).utc.detail, /^set at 08:00:00 UTC/);
});

test("the placeholder company number holds GO, saying what to do; a team's number lets it pass", () => {
  assert.equal(PLACEHOLDER_COMPANY, "EX01");
  const fp = { float: { hash: "x", fields: { ...MATE_FIELDS, company: "EX01" } }, expected: null };
  const held = preGoChecklist(ready({ floatProfile: fp }));
  assert.equal(held.blocked, true);
  assert.equal(byId(held).company.state, "bad");
  assert.match(held.blockers[0], /EX01 is MATE's example.*enter your company number/);
  const set = preGoChecklist(ready({ floatProfile: { ...fp, float: { ...fp.float, fields: { ...MATE_FIELDS } } } }));
  assert.equal(set.blocked, false);
  assert.equal(set.company, "EX42");
});

test("what it cannot know yet waits instead of blocking; the station checks at GO", () => {
  const check = preGoChecklist(ready({ floatProfile: null, bridge: null }));
  const items = byId(check);
  assert.equal(check.blocked, false);
  assert.equal(items.company.state, "wait");
  assert.equal(items.link.state, "wait");
  assert.equal(items.battery.state, "wait");
  assert.equal(check.company, null);
});

test("the boot homing, a dead link, a low battery and data left on the float are each said", () => {
  const items = byId(
    preGoChecklist(
      ready({
        floatJob: { job: "homing", cause: "boot" },
        bridge: { state: "EXECUTING_CMD", link: "CONN_LOST", battery_mv: 11200 },
        unsentData: true,
      }),
    ),
  );
  assert.match(items.homed.detail, /homing the syringe after boot/);
  assert.equal(items.homed.state, "wait");
  assert.equal(items.link.state, "bad");
  assert.match(items.battery.detail, /11\.20 V, below 12\.0 V/);
  assert.equal(items.data.state, "bad");
  assert.equal(preGoChecklist(ready({ serial: { connected: false } })).items[0].detail, "ESPB's serial link is down: plug ESPB in");
});

test("a profile that is not the team's file, or targets that are not MATE's, are flagged or asked", () => {
  const differs = byId(preGoChecklist(ready({ floatProfile: { float: { hash: "aa", fields: MATE_FIELDS }, expected: { hash: "bb" }, matches: false } })));
  assert.equal(differs.profile.state, "bad");
  assert.match(differs.profile.detail, /not the team's bb: Apply the file/);
  const noFile = byId(preGoChecklist(ready({ floatProfile: { float: { hash: "aa", fields: MATE_FIELDS }, expected: null } })));
  assert.equal(noFile.profile.state, "ask");
  const shallowPool = byId(preGoChecklist(ready({ floatProfile: { float: { hash: "aa", fields: { ...MATE_FIELDS, deep_bottom_m: 1.8 } }, expected: null } })));
  assert.equal(shallowPool.targets.state, "ask");
  assert.match(shallowPool.targets.detail, /deep 1\.8 m \(bottom\).*not MATE's/);
  assert.equal(targets(MATE_FIELDS).mate, true);
});

test("UTC off is asked; no sync yet is set right before GO; the hand checks ask until confirmed", () => {
  const off = byId(preGoChecklist(ready({ clockSync: { enabled: false, needed: true, last: null }, asked: {} })));
  assert.equal(off.utc.state, "ask");
  assert.equal(off.deck.state, "ask");
  assert.equal(off.offset.detail, "confirm by hand");
  assert.equal(byId(preGoChecklist(ready({ clockSync: { enabled: true, needed: true, last: null } }))).utc.detail, "the station sets it right before GO");
});

test("GO's dialog names the company number and the profile it flies", () => {
  const text = goSummary({ float: { hash: "1a2b3c4d", fields: MATE_FIELDS }, expected: { hash: "1a2b3c4d" }, matches: true });
  assert.equal(text, "Company EX42 · float profile 1a2b3c4d (the team's file) · 2 profiles · deep 2.5 m (bottom) · shallow 0.4 m (top) · ±0.33 m · 30 s holds.");
  assert.match(goSummary(null), /not read yet/);
});

test("a float or ESPB of another release is said plainly, as the station judged it; an older board is only noted", () => {
  const station = (agree, detail) => ({ station: CONTRACT_HASH, bridge: null, float: null, agree, detail });
  assert.deepEqual(releaseCheck(station(true, "all run it")), { state: "ok", detail: "all run it" });
  const other = releaseCheck(station(false, `the float (ESPA) runs contract 0badf00d, this station ${CONTRACT_HASH}: flash`));
  assert.equal(other.state, "bad");
  assert.match(other.detail, /^the float \(ESPA\) runs contract 0badf00d/);
  assert.equal(releaseCheck(station(null, "ESPB does not report its contract (an older release)")).state, "info");
  assert.equal(releaseCheck(null).state, "wait");
  const item = byId(preGoChecklist(ready({ releases: station(false, "ESPB runs contract 11111111") }))).releases;
  assert.equal(item.state, "bad");
  assert.equal(item.blocks, false, "said, not blocking: the station's own checks answer GO");
});
