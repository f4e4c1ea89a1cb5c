// The seven packets of each hold, marked on the judges' plot on the end the hold is judged on.
import { test } from "node:test";
import assert from "node:assert/strict";

import { holdPackets, markedCount, packetMarkerDatasets } from "../src/packet_markers.js";

const evidence = (t0, top) =>
  Array.from({ length: 7 }, (_, i) => ({ seq: i + t0, time_s: t0 + 5 * i, depth_top_m: top + i / 100, depth_bottom_m: top + 0.6 + i / 100 }));

const verdict = {
  profiles: [1, 2].map((id) => ({
    profile_id: id,
    requirements: [
      { id: "deep_hold", pass: true, evidence: evidence(20 + 100 * (id - 1), 1.9) },
      { id: "shallow_hold", pass: id === 1, evidence: evidence(65 + 100 * (id - 1), 0.4).slice(0, id === 1 ? 7 : 3) },
      { id: "no_surface_breach", pass: true, evidence: [{ seq: 1, time_s: 5, depth_top_m: 0.1, depth_bottom_m: 0.7 }] },
    ],
  })),
};

const colors = { text: "#000", top: "#00f", bottom: "#f00" };

test("holdPackets: deep holds on the bottom, shallow holds on the top, other requirements left out", () => {
  const holds = holdPackets(verdict);
  assert.deepEqual(
    holds.map((h) => [h.profile, h.name, h.end, h.points.length, h.pass]),
    [
      [1, "deep", "bottom", 7, true],
      [1, "shallow", "top", 7, true],
      [2, "deep", "bottom", 7, true],
      [2, "shallow", "top", 3, false],
    ],
  );
  const deep = holds[0].points;
  assert.deepEqual(deep[0], { x: 20, y: 2.5, seq: 20, n: 1 });
  assert.equal(holds[1].points[6].y, 0.46); // the top's depth, 7th packet
  assert.equal(markedCount(holds), 24);
});

test("holdPackets: no verdict, no marks; a packet without the judged depth is not drawn", () => {
  assert.deepEqual(holdPackets(null), []);
  const broken = { profiles: [{ profile_id: 1, requirements: [{ id: "deep_hold", pass: false, evidence: [{ seq: 3, time_s: 9, depth_top_m: 1 }] }] }] };
  assert.equal(markedCount(holdPackets(broken)), 0);
});

test("packetMarkerDatasets: one point-only dataset per hold, filled when it passed, hollow when not", () => {
  const sets = packetMarkerDatasets(holdPackets(verdict), colors, { radius: 8 });
  assert.equal(sets.length, 4);
  assert.ok(sets.every((s) => s.showLine === false && s.pointRadius === 8 && s.packetMarkers));
  assert.equal(sets[0].label, "P1 deep hold: 7 packets (bottom of float)");
  assert.equal(sets[0].backgroundColor, colors.bottom);
  assert.equal(sets[1].backgroundColor, colors.top);
  assert.equal(sets[3].backgroundColor, "rgba(0,0,0,0)");
  assert.match(sets[3].label, /✖$/);
  assert.deepEqual(sets[0].data[0], { x: 20, y: 2.5 });
});
