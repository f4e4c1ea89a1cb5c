// What the float runs on its own (SIG job: the boot homing above all), as the station reports it
// (status `float_job`) and as `job` signals update it. Pure functions: web/test/float_job.test.js.

const LABELS = { homing: "Homing the syringe" };

/** The float job after one station event: {job, cause, since, expect_s} or null. */
export function nextFloatJob(current, event) {
  switch (event.type) {
    case "snapshot":
      return event.float_job ?? null;
    case "signal":
      if (event.sig !== "job") return current;
      if (event.phase === "end") return current && current.job === event.job ? null : current;
      if (event.phase === "running" && current && current.job === event.job) return current;
      // begin, or a repeat of a job this page had not seen begin (opened mid-job)
      return {
        job: event.job,
        cause: event.cause ?? null,
        since: event.ts - (event.elapsed_s ?? 0),
        expect_s: event.expect_s ?? null,
      };
    case "idle":
      return null;
    case "status":
      return event.bridge?.state?.startsWith("CONNECTED") && event.bridge.link === "CONN_OK" ? null : current;
    default:
      return current;
  }
}

/** {text, fraction} for a job in progress; fraction is elapsed / the float's estimate (capped below 1,
 * since the estimate is an upper bound), or null without an estimate. */
export function describeFloatJob(job, nowS) {
  const label = LABELS[job.job] ?? `Running ${job.job}`;
  const why = job.cause === "boot" ? " after boot" : "";
  const elapsed = Math.max(0, Math.round(nowS - job.since));
  if (typeof job.expect_s !== "number" || !(job.expect_s > 0)) {
    return { text: `${label}${why}: ${elapsed} s`, fraction: null };
  }
  const expect = Math.round(job.expect_s);
  const text = `${label}${why}: ${elapsed} s of about ${expect} s; commands wait until it is done`;
  return { text, fraction: Math.min(0.95, elapsed / job.expect_s) };
}
