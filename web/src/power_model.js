// DOC-004's power table (GET /api/v1/float/power, server power.py): pure functions the Power panel
// renders from, unit-tested under node.

const MODE_LABEL = {
  waiting: "Waiting mode",
  buoyancy_change: "Buoyancy-change mode (both directions)",
  filling: "· filling (syringes draw water in)",
  emptying: "· emptying (syringes push water out)",
};

const amps = (a) => (Number.isFinite(a) ? `${a.toFixed(3)} A` : "—");
const volts = (v) => (Number.isFinite(v) ? `${v.toFixed(2)} V` : "—");

/** The table's rows: label, peak and mean amps, battery voltage (mean, lowest), samples. */
export function powerRows(run) {
  if (!run || !Array.isArray(run.table)) return [];
  return run.table.map((r) => ({
    mode: r.mode,
    label: MODE_LABEL[r.mode] ?? r.mode,
    peak: amps(r.peak_a),
    mean: amps(r.mean_a),
    battery: `${volts(r.mean_v)} (lowest ${volts(r.min_v)})`,
    detail: `${r.samples} samples over ${Number.isFinite(r.dur_s) ? r.dur_s.toFixed(1) : "?"} s`,
    leg: r.mode === "filling" || r.mode === "emptying",
  }));
}

/** One line about the run: when, at what speed, and a run that did not complete. */
export function powerSummary(figures) {
  const latest = figures?.latest;
  const last = figures?.runs?.[0];
  if (!latest && !last) return "no POWER_TEST yet: run it from Bench (POWER_TEST wait_s stroke_u)";
  const parts = [];
  if (latest) {
    const s = latest.setup ?? {};
    parts.push(
      `measured ${new Date(latest.ended_at * 1000).toISOString().slice(0, 19).replace("T", " ")} UTC` +
        ` · stroke ${s.stroke_u} at ${s.speed_hz} steps/s (mission speed)` +
        (latest.config_hash ? ` · profile ${latest.config_hash}` : ""),
    );
  }
  if (last && last.result !== "done") parts.push(`last run aborted (${last.cause ?? "unknown"})`);
  return parts.join(" · ");
}

/** The status bar's battery text with the float's current when STATUS carries it. */
export function batteryText(volts, currentMa) {
  const v = `${volts.toFixed(2)} V`;
  return Number.isInteger(currentMa) ? `${v} · ${currentMa} mA` : v;
}
