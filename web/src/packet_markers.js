// The seven packets of each hold, marked on the judges' plot (the dashboard's, the judges' page's and the
// replay's): the packets the station's verdict points out (mate.py evidence), drawn on the trace of the
// end the hold is judged on (MATE: the deep hold at the float's bottom, the shallow hold at its top).
// Pure: the Chart.js datasets are plain objects. Unit-tested in web/test/packet_markers.test.js.

const HOLDS = {
  deep_hold: { end: "bottom", name: "deep" },
  shallow_hold: { end: "top", name: "shallow" },
};

const finite = (v) => typeof v === "number" && Number.isFinite(v);

/** Each hold's pointed-out packets: [{profile, kind, name, end, pass, points: [{x, y, seq, n}]}]. A
 * failed hold's evidence is its longest partial run (or the offending packets). */
export function holdPackets(verdict) {
  const out = [];
  for (const p of verdict?.profiles ?? []) {
    for (const r of p.requirements ?? []) {
      const hold = HOLDS[r.id];
      if (!hold || !r.evidence?.length) continue;
      const key = hold.end === "bottom" ? "depth_bottom_m" : "depth_top_m";
      const points = r.evidence
        .filter((e) => finite(e.time_s) && finite(e[key]))
        .map((e, i) => ({ x: e.time_s, y: e[key], seq: e.seq, n: i + 1 }));
      out.push({ profile: p.profile_id, kind: r.id, name: hold.name, end: hold.end, pass: !!r.pass, points });
    }
  }
  return out;
}

/** How many packets are marked in all (28 for a two-profile mission that passed). */
export function markedCount(holds) {
  return holds.reduce((n, h) => n + h.points.length, 0);
}

/** One Chart.js dataset per hold: large diamonds over the traces, filled when the hold passed, hollow
 * when the verdict shows only a partial run. `colors` from chart_theme.chartColors(). */
export function packetMarkerDatasets(holds, colors, { radius = 6 } = {}) {
  return holds.map((h) => {
    const fill = h.end === "bottom" ? colors.bottom : colors.top;
    return {
      label: `P${h.profile} ${h.name} hold: ${h.points.length} packets (${h.end} of float)${h.pass ? "" : " ✖"}`,
      packetMarkers: { profile: h.profile, kind: h.kind, pass: h.pass },
      data: h.points.map(({ x, y }) => ({ x, y })),
      showLine: false,
      pointStyle: "rectRot",
      pointRadius: radius,
      pointHoverRadius: radius + 2,
      pointBorderWidth: 2,
      borderColor: colors.text,
      backgroundColor: h.pass ? fill : "rgba(0,0,0,0)",
      order: -1, // drawn over the depth traces
    };
  });
}
