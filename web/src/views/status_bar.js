// Status bar: what the station knows about ESPB, the float and the link, with stale values marked.

import { LOW_BATTERY_V, ageText, el, volts } from "../format.js";
import { STALE_AFTER_MS } from "../store.js";

const FIELDS = [
  ["connection", "Station"],
  ["serial", "Serial"],
  ["state", "ESPB state"],
  ["auto", "Auto Mode"],
  ["link", "Link"],
  ["battery", "Battery"],
  ["rssi", "RSSI"],
  ["command", "In flight"],
];

const BRIDGE_FIELDS = ["state", "auto", "link", "battery", "rssi"];

// Bridge states the spec lists; anything else is shown as STATUS_ERROR by the station.
const STATE_TONE = {
  CONNECTED: "ok",
  CONNECTED_W_DATA: "info",
  EXECUTING_CMD: "busy",
  UNKNOWN: "warn",
  STATUS_ERROR: "bad",
};

export function mountStatusBar(store, root) {
  const list = root.querySelector("#status-fields");
  const line = root.querySelector("#status-line");
  const warning = root.querySelector("#consistency");
  const cells = {};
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
    else show("serial", serial.connected ? "open" : "closed", serial.connected ? "ok" : "bad", serial.port || "");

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
      show("link", b.link, b.link === "CONN_OK" ? "ok" : "bad");
      const v = volts(b.battery_mv);
      if (v === null) show("battery", "—", "");
      else if (v < LOW_BATTERY_V) show("battery", `${v.toFixed(2)} V LOW`, "bad", `below ${LOW_BATTERY_V.toFixed(1)} V`);
      else show("battery", `${v.toFixed(2)} V`, "ok");
      show("rssi", b.rssi_dbm ? `${b.rssi_dbm} dBm` : "—", "");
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
    show("command", cmd ? `${cmd.name} (${cmd.phase.replace("_", " ")})` : "none", cmd ? "busy" : "");
  }

  store.subscribe(render);
  // Re-render once a second so ages and stale marks advance without new events.
  setInterval(() => render(store.state), 1000);
}
