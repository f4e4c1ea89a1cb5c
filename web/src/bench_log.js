// Bench logs that ESPA streams while SYRINGE_SET, PID_HOLD or PID_STEP run (spec: "Bench logs"):
//   # SYRINGE_SET u=0.5 target_steps=... dur=10s      <- header naming the test
//   t_ms,depth_m,motor_pos                            <- optional column names
//   100,0.52,1200                                     <- one sample per line
//   # done
// Turns those lines into depth samples for the live view. Other lines are not bench samples.

const BENCH_HEADER = /^#\s*(SYRINGE_SET|PID_HOLD|PID_STEP)\b(.*)$/;
const NUMBERS = /^-?\d+(\.\d+)?(,-?\d+(\.\d+)?)+$/;
const DEFAULT_COLUMNS = { SYRINGE_SET: ["t_ms", "depth_m", "motor_pos"] };
const PID_COLUMNS = ["t_ms", "depth_m", "target_m", "error_m", "u_norm", "motor_pos"];

export class BenchLogParser {
  constructor() {
    this.run = null; // {name, title, columns}
  }

  /** Feeds one received line; returns {run, t_s, depth_m, target_m} for a sample, a new run, or null. */
  feed(text) {
    const header = BENCH_HEADER.exec(text);
    if (header) {
      const name = header[1];
      this.run = { name, title: `${name}${header[2]}`.trim(), columns: DEFAULT_COLUMNS[name] || PID_COLUMNS };
      return { started: this.run };
    }
    if (!this.run) return null;
    if (text.startsWith("#")) {
      this.run = null; // "# done" or an abort message ends the run
      return null;
    }
    if (/^[a-z_]+(,[a-z_]+)+$/.test(text)) {
      this.run.columns = text.split(",");
      return null;
    }
    if (!NUMBERS.test(text)) return null;
    const values = text.split(",").map(Number);
    const col = (name) => {
      const i = this.run.columns.indexOf(name);
      return i >= 0 && i < values.length ? values[i] : null;
    };
    const t = col("t_ms");
    const depth = col("depth_m");
    if (t === null || depth === null) return null;
    return { run: this.run, t_s: t / 1000, depth_m: depth, target_m: col("target_m") };
  }
}
