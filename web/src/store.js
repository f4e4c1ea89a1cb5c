// Dashboard state and the one place where station events become state. Views read the state and
// subscribe to changes; they never look at wire messages.

import { BenchLogParser } from "./bench_log.js";
import { mergeCascade } from "./command_model.js";
import { REPLIES } from "./contract.js";
import { nextFloatJob } from "./float_job.js";

const LOG_LIMIT = 400;
const LIVE_LIMIT = 2000;

/** Bridge values older than this are shown as stale (the station polls STATUS every few seconds). */
export const STALE_AFTER_MS = 10000;

function initialState() {
  return {
    connection: { state: "connecting", retryMs: 0 },
    bridge: null, // last parsed STATUS (docs/station-api.md)
    bridgeSeenAt: 0, // local ms at which the station received that STATUS
    serial: null,
    command: null, // the command in flight at the station: {name, phase, ack}
    lastResult: null, // {command, ok, text}: the ACK, refusal or timeout of the last command sent
    commands: [], // the station's command table
    access: null, // GET /api/v1/access: {control: "local" | "token" | "watch-only", token_accepted, token, detail}
    log: [], // {id, ts, kind, text}
    live: [], // {ts, depth_m, packet}: depth as it arrives
    preDescent: null, // {ts, packet, text}
    bench: null, // {title, samples: [{t_s, depth_m, target_m}]}: the latest bench log (SYRINGE_SET, PID_*)
    // A LISTENING replay: records and bytes so far; total/totalBytes the float announced (DATA_TOTAL; null
    // from an older float), etaS the station's estimate.
    download: { active: false, state: null, received: 0, bytes: 0, total: null, totalBytes: null, etaS: null },
    floatIdle: null, // the last FLOAT_IDLE / FLOAT_IDLE_W_DATA line
    // The float's own values as it last reported them: profile (PROFILE_GET's packet), cascade
    // ({name: [value, min, max]} from CASCADE_GET's packets). The command panel pre-fills from them.
    floatValues: { profile: null, cascade: null },
    floatProfile: null, // GET /api/v1/float: the float's profile, the expected one and their differences
    consistency: null, // {consistent, reason, auto_mode_risk}: whether ESPB's cached state can be trusted
    floatJob: null, // {job, cause, since, expect_s}: what the float runs on its own (the boot homing)
    releases: null, // the station's check of the contract hashes float and ESPB report (releases.py)
    missions: [],
    mission: null, // the selected stored mission (full body)
    sim: null, // GET /api/v1/sim (embedded float-sim only): pace, loss rate, active faults, drills
    simSpeed: 1, // simulated seconds per wall second (1 on a real float): the dive timeline runs on it
    clockSync: null, // {enabled, needed, last}: the station's TIME_SYNC of the float (GET /status)
    autoDownload: null, // {enabled, armed, state, mission_id, detail}: the download without asking
    preGo: null, // the pre-GO checklist's verdict {blocked, blockers} (views/pre_go_panel.js)
    marks: [], // {ts, kind, text}: drills, resets, faults this session (mission_marks.js)
  };
}

let logId = 0;

const HEARTBEATS = new Set([REPLIES.float_idle, REPLIES.float_idle_w_data]);
const STATUS_LINE = /^[A-Z_]+ \| AUTO_MODE_(YES|NO) \| CONN_/;

function isChatter(event) {
  if (event.direction === "tx") return event.text === "STATUS";
  return HEARTBEATS.has(event.text) || STATUS_LINE.test(event.text);
}

/** A download progress event (docs/station-api.md) as dashboard state. */
export function downloadState(event) {
  return {
    active: (event.state ?? "running") === "running",
    state: event.state ?? "running",
    received: event.records ?? 0,
    bytes: event.bytes ?? 0,
    total: event.total_records ?? null,
    totalBytes: event.total_bytes ?? null,
    etaS: event.eta_s ?? null,
  };
}

export class Store {
  constructor() {
    this.state = initialState();
    this.listeners = new Set();
    this.clockSkewMs = 0; // local clock minus station clock, from each event's ts
    this.benchParser = new BenchLogParser();
    /** @type {((missionId: number) => void) | null} the mission view's refresh, once mounted */
    this.onMissionStored = null;
  }

  subscribe(fn) {
    this.listeners.add(fn);
    fn(this.state);
    return () => this.listeners.delete(fn);
  }

  set(patch) {
    this.state = { ...this.state, ...patch };
    for (const fn of this.listeners) fn(this.state);
  }

  addLog(kind, text, ts = Date.now() / 1000) {
    const log = this.state.log.concat({ id: ++logId, ts, kind, text });
    if (log.length > LOG_LIMIT) log.splice(0, log.length - LOG_LIMIT);
    this.set({ log });
  }

  /**
   * The event log so far (GET /api/v1/history: {ts, kind: rx|tx|station, text}) in front of what the
   * WebSocket brought since the page opened; an entry already shown (same time and text) once.
   */
  loadHistory(rows) {
    const seen = new Set(this.state.log.map((e) => `${e.ts}|${e.text}`));
    const first = this.state.log.length ? this.state.log[0].ts : Infinity;
    const older = [];
    for (const r of rows ?? []) {
      if (typeof r?.ts !== "number" || typeof r.text !== "string" || r.ts > first) continue;
      const kind = r.kind === "station" ? "info" : r.kind === "tx" ? "tx" : "rx";
      if (seen.has(`${r.ts}|${r.text}`)) continue;
      older.push({ id: ++logId, ts: r.ts, kind, text: r.text, history: true });
    }
    const log = older.concat(this.state.log);
    if (log.length > LOG_LIMIT) log.splice(0, log.length - LOG_LIMIT);
    this.set({ log });
  }

  /** True when a new command would be refused (the cycle allows one at a time; the float ignores
   * commands while it runs a job of its own, such as the boot homing). */
  commandBusy() {
    if (this.state.floatJob) return true;
    return this.state.command !== null && this.state.command.phase !== "done" && this.state.command.phase !== "failed";
  }

  setBridge(bridge, eventTs) {
    // received_at is station time; convert through the skew so an old snapshot shows as stale.
    const seen = bridge && bridge.received_at ? bridge.received_at * 1000 + this.clockSkewMs : Date.now();
    this.set({ bridge, bridgeSeenAt: Math.min(seen, eventTs ? eventTs * 1000 + this.clockSkewMs : seen) });
  }

  /** Applies one WebSocket event from the station. */
  apply(event) {
    if (typeof event.ts === "number") this.clockSkewMs = Date.now() - event.ts * 1000;
    const ts = event.ts ?? Date.now() / 1000;
    const floatJob = nextFloatJob(this.state.floatJob, event);
    if (floatJob !== this.state.floatJob) this.set({ floatJob });
    switch (event.type) {
      case "snapshot":
        this.setBridge(event.bridge, ts);
        this.set({
          serial: event.serial ?? null,
          command: event.command ?? null,
          consistency: event.consistency ?? null,
          floatIdle: event.float_idle ?? this.state.floatIdle,
          simSpeed: event.simulator?.speed ?? 1,
          clockSync: event.clock_sync ?? this.state.clockSync,
          autoDownload: event.auto_download ?? this.state.autoDownload,
          download: event.download ? downloadState(event.download) : this.state.download,
          releases: event.releases ?? null,
        });
        break;
      case "status":
        this.setBridge(event.bridge, ts);
        if (event.releases) this.set({ releases: event.releases });
        break;
      case "line":
        // Heartbeats and STATUS polls arrive several times a second; the status bar shows them, and
        // in the log they would push out the lines that matter.
        if (!isChatter(event)) this.addLog(event.direction === "tx" ? "tx" : "rx", event.text, ts);
        break;
      case "signal":
        this.applyBenchSignal(event);
        if (event.sig === "power_end") this.set({ powerRunEndedAt: ts }); // the Power panel re-reads
        break;
      case "ack":
        if (event.unsolicited) {
          // An ACK for no command of this station (a late reply, or the float acting on its own).
          this.addLog("error", `unexpected ${event.ack} (no such command in flight)`, ts);
          break;
        }
        {
          // The reply was a packet the station rejected (a NaN, a value out of range): say so and why.
          const why = event.rejected ? ` (packet rejected: ${event.rejected.replace(/^packet rejected: /, "")})` : "";
          this.set({ lastResult: { command: event.command, ok: true, text: `${event.command}: ${event.ack}${why}` } });
          this.addLog("ack", `${event.command} accepted: ${event.ack}${why}`, ts);
        }
        break;
      case "rejected":
        this.addLog("error", `${event.reason}: ${event.text}`, ts);
        break;
      case "command":
        this.applyCommand(event, ts);
        break;
      case "packet":
        this.applyPacket(event, ts);
        break;
      case "error":
        this.addLog("error", event.text, ts);
        break;
      case "serial":
        // The whole event: the status bar shows its disconnect/reconnect counts and times.
        this.set({ serial: { ...event, connected: !!event.connected, port: event.port ?? null } });
        this.addLog(event.connected ? "info" : "error", `serial ${event.connected ? "up" : "down"}: ${event.port ?? ""}`, ts);
        break;
      case "download":
        this.set({ download: downloadState(event) });
        break;
      case "log_fetch": // LOG_FETCH: a mission's whole flash log over the radio (the Fit panel shows it)
        this.set({ logFetch: event.state === "running" ? event : null });
        if (event.state !== "running") this.addLog("info", `flash log of mission #${event.mission_id}: ${event.rows} rows, ${event.state}`, ts);
        break;
      case "idle":
        this.set({ floatIdle: event.text ?? null });
        break;
      case "mission":
        this.addLog("info", `mission #${event.mission?.id} stored${event.duplicate ? " (same data as before)" : ""}`, ts);
        if (this.onMissionStored) this.onMissionStored(event.mission?.id);
        break;
      case "consistency":
        this.set({ consistency: event });
        break;
      case "auto_download":
        this.set({ autoDownload: event });
        if (event.state === "done" && event.mission_id != null) this.addLog("info", `automatic download done: mission #${event.mission_id}`, ts);
        break;
      case "sim":
        this.set({ sim: event.sim ?? null, simSpeed: event.sim?.speed ?? this.state.simSpeed });
        if (event.text) this.addLog("info", event.text, ts);
        break;
      default:
        break; // an event type this dashboard does not know yet: ignore, never break
    }
  }

  applyCommand(event, ts) {
    const { command: name, phase } = event;
    if (phase === "done" || phase === "failed") {
      this.set({ command: null });
      if (phase === "failed") {
        this.set({ lastResult: { command: name, ok: false, text: `${name} failed: ${event.reason || "no reason given"}` } });
        this.addLog("error", `${name} failed: ${event.reason || "no reason given"}`, ts);
      } else {
        this.addLog("info", `${name} done`, ts);
      }
      return;
    }
    const previous = this.state.command;
    const same = previous && previous.name === name ? previous : {};
    // When it was accepted (the dive timeline counts from there); a snapshot brings the station's own.
    const accepted_at = same.accepted_at ?? (phase === "executing" ? ts : null);
    this.set({ command: { ...same, name, phase, accepted_at } });
  }

  applyBenchSignal(signal) {
    const got = this.benchParser.feed(signal);
    if (!got) return;
    if (got.started) {
      this.set({ bench: { title: got.started.title, samples: [] } });
      return;
    }
    const bench = this.state.bench;
    const samples = bench.samples.concat({ t_s: got.t_s, depth_m: got.depth_m, target_m: got.target_m });
    if (samples.length > LIVE_LIMIT) samples.splice(0, samples.length - LIVE_LIMIT);
    this.set({ bench: { ...bench, samples } });
  }

  applyPacket(event, ts) {
    const { packet, kind, text } = event;
    if (!packet || typeof packet !== "object") return;
    if (kind === "profile") {
      this.set({ floatValues: { ...this.state.floatValues, profile: packet } });
      return;
    }
    if (kind === "cascade_params") {
      this.set({ floatValues: { ...this.state.floatValues, cascade: mergeCascade(this.state.floatValues.cascade, packet) } });
      return;
    }
    // A replayed record (LISTENING) belongs to the mission view, not to the live view.
    if (this.state.command?.name === "LISTENING" || this.state.download.active) return;
    if (kind === "predescent") this.set({ preDescent: { ts, packet, text } });
    if (typeof packet.depth_m === "number") {
      const live = this.state.live.concat({ ts, depth_m: packet.depth_m, packet, kind });
      if (live.length > LIVE_LIMIT) live.splice(0, live.length - LIVE_LIMIT);
      this.set({ live });
    }
  }
}
