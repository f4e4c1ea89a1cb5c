// The truth overlay's series, pure: float-sim's ground truth (GET /missions/{id}/truth) as dashed chart
// datasets over the mission's reported trace, cut to the span the records cover.

const num = (v) => (typeof v === "number" && Number.isFinite(v) ? v : null);

/** The last mission time (s) the records reach, or null. */
export function recordsSpan(mission) {
  let last = null;
  for (const r of mission?.records ?? []) {
    const t = num(r?.packet?.time_s);
    if (t !== null && (last === null || t > last)) last = t;
  }
  return last;
}

/**
 * Chart.js datasets for each overlay series ({name, label, points: [{t_s, top_m, bottom_m}]}), dashed
 * and marked `overlay: true` so they can be told from the reported trace. `untilS`: the last time shown.
 */
export function overlayDatasets(body, colors, untilS = null, marginS = 10) {
  if (!body?.available) return [];
  const sets = [];
  const limit = untilS === null ? Infinity : untilS + marginS;
  for (const series of body.series ?? []) {
    const points = (series.points ?? []).filter((p) => num(p.t_s) !== null && p.t_s <= limit);
    const dash = series.name === "truth" ? [8, 4] : [2, 3];
    for (const [key, end, color] of [
      ["top_m", "top", colors.truthTop],
      ["bottom_m", "bottom", colors.truthBottom],
    ]) {
      const data = points.filter((p) => num(p[key]) !== null).map((p) => ({ x: p.t_s, y: p[key] }));
      if (data.length === 0) continue;
      sets.push({
        label: `${series.label ?? series.name} · ${end} of float`,
        data,
        borderColor: color,
        backgroundColor: color,
        borderDash: dash,
        borderWidth: 1.5,
        pointRadius: 0,
        overlay: true,
        overlayName: series.name,
      });
    }
  }
  return sets;
}
