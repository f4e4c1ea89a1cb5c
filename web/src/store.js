// Dashboard state and the one place where station events become state. Views read the state and
// subscribe to changes; they never look at wire messages.

import { BenchLogParser } from "./bench_log.js";
import { mergeCascade } from "./command_model.js";
import { REPLIES } from "./contract.js";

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
    consistency: null, // {consistent, reason, auto_mode_risk}: whether ESPB's cached state can be trusted
    missions: [],
    mission: null, // the selected stored mission (full body)
    sim: null, // GET /api/v1/sim (embedded float-sim only): pace, loss rate, active faults, drills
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

  /** True when a new command would be refused by the station (the cycle allows one at a time). */
  commandBusy() {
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
    switch (event.type) {
      case "snapshot":
        this.setBridge(event.bridge, ts);
        this.set({
          serial: event.serial ?? null,
          command: event.command ?? null,
          consistency: event.consistency ?? null,
          floatIdle: event.float_idle ?? this.state.floatIdle,
          download: event.download ? downloadState(event.download) : this.state.download,
        });
        break;
      case "status":
        this.setBridge(event.bridge, ts);
        break;
      case "line":
        // Heartbeats and STATUS polls arrive several times a second; the status bar shows them, and
        // in the log they would push out the lines that matter.
        if (!isChatter(event)) this.addLog(event.direction === "tx" ? "tx" : "rx", event.text, ts);
        break;
      case "signal":
        this.applyBenchSignal(event);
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
      case "sim":
        this.set({ sim: event.sim ?? null });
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
    this.set({ command: { ...(previous && previous.name === name ? previous : {}), name, phase } });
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
