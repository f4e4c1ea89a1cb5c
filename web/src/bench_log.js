// Bench runs (SYRINGE_SET, PID_HOLD, PID_STEP) from ESPA's machine signals, as the station's typed
// "signal" WebSocket events (grammar: firmware/lib/protocol/include/protocol/signals.h):
//   {sig: "bench_begin", test, dur_s, u, target_m, controller}    a run starts
//   {sig: "bench_sample", t_ms, depth_m, u, motor_pos}             (the target is the run's)
//   {sig: "bench_end", test, result, cause}                        the run ends (done or aborted)
// Turns them into depth samples for the live view; no log text is read.

const BENCH_TESTS = new Set(["SYRINGE_SET", "PID_HOLD", "PID_STEP"]);

function title(begin) {
  const parts = [begin.test];
  if (typeof begin.u === "number") parts.push(`u=${begin.u}`);
  if (typeof begin.target_m === "number") parts.push(`target=${begin.target_m} m`);
  if (typeof begin.dur_s === "number") parts.push(`${begin.dur_s} s`);
  if (begin.controller) parts.push(begin.controller);
  return parts.join(" ");
}

export class BenchLogParser {
  constructor() {
    this.run = null; // {name, title, target_m}
  }

  /** Feeds one signal event; returns {started: run}, {run, t_s, depth_m, target_m} for a sample, or null. */
  feed(signal) {
    if (!signal || typeof signal !== "object") return null;
    if (signal.sig === "bench_begin" && BENCH_TESTS.has(signal.test)) {
      const target = Number.isFinite(signal.target_m) ? signal.target_m : null;
      this.run = { name: signal.test, title: title(signal), target_m: target };
      return { started: this.run };
    }
    if (!this.run) return null;
    if (signal.sig === "bench_end") {
      this.run = null;
      return null;
    }
    if (signal.sig !== "bench_sample") return null;
    if (!Number.isFinite(signal.t_ms) || !Number.isFinite(signal.depth_m)) return null; // no depth reading
    return { run: this.run, t_s: signal.t_ms / 1000, depth_m: signal.depth_m, target_m: this.run.target_m };
  }
}
