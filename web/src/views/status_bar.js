// Status bar: what the station knows about ESPB, the float and the link, with stale values marked.

import { describeDive, diveElapsed, diveTimeline } from "../dive_timeline.js";
import { describeFloatJob } from "../float_job.js";
import { LOW_BATTERY_V, ageText, clockTime, el, volts } from "../format.js";
import { batteryText } from "../power_model.js";
import { STALE_AFTER_MS } from "../store.js";

const FIELDS = [
  ["connection", "Station"],
  ["serial", "Serial"],
  ["state", "ESPB state"],
  ["auto", "Auto Mode"],
  ["link", "Link"],
  ["battery", "Battery"],
  ["rssi", "RSSI"],
  ["hil", "Depth"],
  ["command", "In flight"],
];

const BRIDGE_FIELDS = ["state", "auto", "link", "battery", "rssi", "hil"];

// Bridge states the spec lists; anything else is shown as STATUS_ERROR by the station.
const STATE_TONE = {
  CONNECTED: "ok",
  CONNECTED_W_DATA: "info",
  EXECUTING_CMD: "busy",
  UNKNOWN: "warn",
  STATUS_ERROR: "bad",
};

/**
 * Follows the serial link across events: the station's own counts when it sends them (snapshot,
 * REST), otherwise the ups and downs this page saw since (a `serial` event may carry only
 * connected/port), so a pulled USB cable shows as "reconnecting" and a replug as one more reconnect.
 */
export class SerialHistory {
  constructor() {
    this.last = null;
    this.everUp = false;
    this.reconnects = 0;
    this.lastReconnectAt = null; // station seconds
    this.lostAt = null;
  }

  update(serial, nowS = Date.now() / 1000) {
    if (!serial || serial === this.last) return this;
    if (typeof serial.reconnects === "number") {
      this.reconnects = serial.reconnects;
      this.everUp = this.everUp || serial.connected || serial.state === "reconnecting" || serial.reconnects > 0;
      if (serial.reconnects > 0 && serial.last_connect_at) this.lastReconnectAt = serial.last_connect_at;
      if (serial.last_disconnect_at) this.lostAt = serial.last_disconnect_at;
    } else if (this.last) {
      if (!this.last.connected && serial.connected && this.everUp) {
        this.reconnects += 1;
        this.lastReconnectAt = nowS;
      }
      if (this.last.connected && !serial.connected) this.lostAt = nowS;
    }
    this.everUp = this.everUp || !!serial.connected;
    this.last = serial;
    return this;
  }

  /** [text, tone, title] for the Serial cell. */
  describe(serial) {
    const port = serial.port || "";
    if (serial.connected) {
      if (!this.reconnects) return ["open", "ok", port];
      const last = this.lastReconnectAt ? ` (last ${clockTime(this.lastReconnectAt)})` : "";
      const n = `${this.reconnects} reconnect${this.reconnects === 1 ? "" : "s"}`;
      return [`open · ${n}${last}`, "ok", `${port}: found again by itself after ${n}`];
    }
    if (this.everUp) {
      const since = this.lostAt ? ` since ${clockTime(this.lostAt)}` : "";
      return [
        "disconnected · reconnecting…",
        "bad",
        `ESPB's port ${port} went away${since}; the station keeps looking for it (same name, its by-id name, then a STATUS handshake)`,
      ];
    }
    return ["closed · connecting…", "warn", port];
  }
}

export function mountStatusBar(store, root) {
  function underwaterOverdue(state) {
    const elapsed = diveElapsed(state, Date.now(), store.clockSkewMs);
    return elapsed !== null && describeDive(diveTimeline(state.floatValues?.profile), elapsed).overdue;
  }

  const list = root.querySelector("#status-fields");
  const line = root.querySelector("#status-line");
  const warning = root.querySelector("#consistency");
  const cells = {};
  const serialHistory = new SerialHistory();
  for (const [key, label] of FIELDS) {
    const value = el("dd", { "data-field": key, text: "—" });
    list.append(el("div", { class: "field" }, el("dt", { text: label }), value));
    cells[key] = value;
  }

  function show(key, text, tone, title) {
    const cell = cells[key];
    cell.textContent = text;
    cell.dataset.tone = tone || "";
    if (title) cell.title = title;
    else cell.removeAttribute("title");
  }

  function render(state) {
    const conn = state.connection;
    if (conn.state === "open") show("connection", "online", "ok");
    else if (conn.state === "reconnecting")
      show("connection", `reconnecting (${(conn.retryMs / 1000).toFixed(1)} s)`, "bad");
    else show("connection", "connecting", "warn");

    const serial = state.serial;
    if (!serial) show("serial", "—", "");
    else show("serial", ...serialHistory.update(serial).describe(serial));
    cells.serial.dataset.reconnects = String(serialHistory.reconnects);

    const b = state.bridge;
    const age = Date.now() - state.bridgeSeenAt;
    // Everything from ESPB's cache goes stale together: no fresh STATUS, the socket or the port down.
    const stale = !b || age > STALE_AFTER_MS || conn.state !== "open" || (serial && !serial.connected);
    if (!b) {
      for (const key of BRIDGE_FIELDS) show(key, "—", "");
      line.textContent = "no STATUS yet";
    } else {
      show("state", b.state, STATE_TONE[b.state] || "bad");
      show("auto", b.auto_mode ? "ON" : "off", b.auto_mode ? "warn" : "");
      if (b.link === "CONN_OK") show("link", b.link, "ok");
      else if (diveElapsed(state, Date.now(), store.clockSkewMs) !== null && !underwaterOverdue(state))
        show("link", "silent · under water (expected)", "info", "ESP-NOW does not carry through water: the float reports back at the surface");
      else if (state.consistency?.consistent && state.consistency.note)
        show("link", "back in contact · probe pending", "info", state.consistency.note);
      else show("link", b.link, "bad");
      const v = volts(b.battery_mv);
      if (v === null) show("battery", "—", "");
      else if (v < LOW_BATTERY_V) show("battery", `${v.toFixed(2)} V LOW`, "bad", `below ${LOW_BATTERY_V.toFixed(1)} V`);
      else show("battery", batteryText(v, b.current_ma), "ok", b.current_ma == null ? "" : "battery · the float's current draw (INA219)");
      show("rssi", b.rssi_dbm ? `${b.rssi_dbm} dBm` : "—", "");
      if (b.hil) show("hil", "HIL · simulated", "warn", "the float runs in HIL mode (SIM_ON): its depth is simulated");
      else show("hil", "Bar02", "");
      line.textContent = stale ? `${b.line}  (stale, ${ageText(age)})` : b.line;
    }
    for (const key of BRIDGE_FIELDS) {
      cells[key].classList.toggle("stale", !!b && stale);
      if (b && stale) cells[key].title = `stale: last STATUS ${ageText(age)}`;
    }

    // The station's judgement of whether ESPB's cached state can be trusted (the spec's Auto Mode
    // warning): shown in words, never hidden.
    const c = state.consistency;
    warning.hidden = !c || c.consistent;
    if (c && !c.consistent) {
      warning.textContent = `ESPB state may be wrong: ${c.reason}`;
      warning.dataset.tone = c.auto_mode_risk ? "bad" : "warn";
    }

    const cmd = state.command;
    const job = state.floatJob;
    if (cmd) show("command", `${cmd.name} (${cmd.phase.replace("_", " ")})`, "busy");
    else if (job) show("command", describeFloatJob(job, Date.now() / 1000 - store.clockSkewMs / 1000).text, "busy");
    else show("command", "none", "");
    cells.command.dataset.floatJob = job ? job.job : "";
  }

  store.subscribe(render);
  // Re-render once a second so ages and stale marks advance without new events.
  setInterval(() => render(store.state), 1000);
}
