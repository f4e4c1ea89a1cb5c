// The Simulator panel: fault drills and pace on the station's embedded float-sim, so the deck crew can
// practise what they would do. It exists only while the station runs float-sim (state.serial's
// embedded_sim): with a real ESPB connected it is never built. Disruptive drills (ESPA reset, ROV
// retrieve, unplugging the cable) ask first; watch-only browsers see it but cannot drill.

import { el } from "../format.js";
import { simApi } from "../sim_api.js";
import {
  drillState,
  durationText,
  drillConfirmation,
  drillRows,
  faultRequest,
  lossRequest,
  PACES,
  UNPLUG_CONFIRMATION,
} from "../simulator_model.js";

function confirmWith(dialog, { text, warning, ok }) {
  return new Promise((resolve) => {
    dialog.querySelector("#confirm-text").textContent = text;
    const warn = dialog.querySelector("#confirm-warning");
    warn.textContent = warning ?? "";
    warn.hidden = !warning;
    dialog.dataset.command = "simulator";
    dialog.querySelector("#confirm-ok").textContent = ok;
    dialog.returnValue = "";
    dialog.addEventListener("close", () => resolve(dialog.returnValue === "ok"), { once: true });
    dialog.showModal();
  });
}

function buildPanel() {
  return el(
    "section",
    { class: "panel wide simulator-panel", id: "simulator-panel", "aria-labelledby": "simulator-heading" },
    el("h2", { id: "simulator-heading" }, "Simulator ", el("span", { class: "sim-badge", text: "float-sim · drills, not a real float" })),
    el("p", {
      class: "hint",
      text: "Faults injected here happen to the simulated float only, as they would on deck; each one is journaled.",
    }),
    el("p", { class: "sim-result", id: "sim-result", role: "status", "aria-live": "polite" }),
    el(
      "div",
      { class: "sim-controls" },
      el(
        "form",
        { class: "sim-pace", id: "sim-pace-form" },
        el("label", { for: "sim-pace", text: "Pace" }),
        el("select", { id: "sim-pace" }, ...PACES.map((p) => el("option", { value: String(p), text: `${p}×` }))),
        el("button", { type: "submit", id: "sim-pace-set", text: "Set pace" }),
      ),
      el(
        "form",
        { class: "sim-loss", id: "sim-loss-form" },
        el("label", { for: "sim-loss", text: "Radio loss rate (0–1)" }),
        el("input", { id: "sim-loss", type: "number", min: "0", max: "1", step: "0.05", inputmode: "decimal", placeholder: "scenario's" }),
        el("button", { type: "submit", id: "sim-loss-set", text: "Set loss" }),
      ),
      el(
        "div",
        { class: "sim-serial" },
        el("span", { id: "sim-serial-state", text: "serial cable plugged in" }),
        el("button", { type: "button", id: "sim-unplug", class: "danger", text: "Unplug ESPB cable" }),
        el("button", { type: "button", id: "sim-replug", text: "Plug cable in", hidden: true }),
      ),
    ),
    el("div", { class: "sim-drills", id: "sim-drills" }),
  );
}

export function mountSimulatorPanel(store, layout) {
  let root = null;
  let rowsKey = "";
  const inputs = new Map(); // kind -> {duration, value, start, end, state, wall}
  const seen = new Map(); // kind -> {sent, wasActive}: what this page did and saw of each drill

  function say(text, ok) {
    const result = root.querySelector("#sim-result");
    result.textContent = text;
    result.dataset.tone = ok ? "ok" : "bad";
  }

  async function run(what, call) {
    try {
      const body = await call();
      if (body?.sim) store.set({ sim: body.sim });
      say(`${what}: sent`, true); // float-sim took it; the row says when it is active and ended
      return true;
    } catch (err) {
      say(`${what} failed: ${err.message}`, false);
      store.addLog("error", `simulator: ${what} failed: ${err.message}`);
      return false;
    }
  }

  function showWall(input, wall) {
    const v = Number(input.value);
    const speed = store.state.sim?.speed ?? 1;
    wall.textContent = input.value.trim() === "" ? "" : Number.isFinite(v) && v >= 0 ? `= ${durationText(v, speed)}` : "";
  }

  function drillRow(row) {
    const id = `sim-${row.kind}`;
    const duration = row.windowed
      ? el("input", { id: `${id}-duration`, type: "number", min: "0", step: "1", placeholder: "s, empty: until ended", "aria-label": `${row.label} duration (s, simulated)` })
      : null;
    const value = row.value
      ? el("input", {
          id: `${id}-value`,
          type: "number",
          min: String(row.value.min),
          max: String(row.value.max),
          step: "any",
          placeholder: `${row.value.meaning} (${row.value.min}–${row.value.max})`,
          "aria-label": `${row.label}: ${row.value.meaning}`,
        })
      : null;
    const start = el("button", { type: "button", id: `${id}-start`, class: row.confirm ? "danger" : "", text: row.confirm ? `${row.label} ⚠` : "Inject" });
    const end = el("button", { type: "button", id: `${id}-end`, class: "small", text: "End", hidden: true });
    const state = el("span", { class: "sim-active", id: `${id}-state` });
    start.addEventListener("click", async () => {
      const req = faultRequest(row, duration?.value, value?.value);
      if (req.error) {
        say(`${row.label}: ${req.error}`, false);
        return;
      }
      const confirmation = drillConfirmation(row);
      if (confirmation && !(await confirmWith(document.querySelector("#confirm-dialog"), confirmation))) return;
      seen.set(row.kind, { sent: false, wasActive: false });
      if (await run(row.label, () => simApi.fault(req.kind, req.durationS, req.value))) {
        seen.set(row.kind, { ...seen.get(row.kind), sent: true });
        render(store.state);
      }
    });
    // The duration in float-sim's seconds, and what that is on the deck's clock at the current pace.
    const wall = el("span", { class: "hint sim-wall", id: `${id}-wall` });
    duration?.addEventListener("input", () => showWall(duration, wall));
    end.addEventListener("click", () => run(`end ${row.label}`, () => simApi.endFault(row.kind)));
    inputs.set(row.kind, { start, end, state, duration, wall });
    return el(
      "div",
      { class: "sim-drill", "data-kind": row.kind },
      el("span", { class: "sim-drill-label", text: row.label }),
      el("span", { class: "hint sim-drill-hint", text: row.hint }),
      duration ? el("span", { class: "sim-duration" }, duration, wall) : el("span", { class: "sim-slot" }), // empty slots keep the columns aligned
      value ?? el("span", { class: "sim-slot" }),
      start,
      end,
      state,
    );
  }

  function build() {
    root = buildPanel();
    const anchor = layout.querySelector("#more-commands");
    layout.insertBefore(root, anchor);
    root.querySelector("#sim-pace-form").addEventListener("submit", (ev) => {
      ev.preventDefault();
      const speed = Number(root.querySelector("#sim-pace").value);
      run(`pace ${speed}×`, () => simApi.speed(speed));
    });
    root.querySelector("#sim-loss-form").addEventListener("submit", (ev) => {
      ev.preventDefault();
      const req = lossRequest(root.querySelector("#sim-loss").value);
      if (req.error) say(req.error, false);
      else run(`loss rate ${req.rate}`, () => simApi.loss(req.rate));
    });
    root.querySelector("#sim-unplug").addEventListener("click", async () => {
      if (!(await confirmWith(document.querySelector("#confirm-dialog"), UNPLUG_CONFIRMATION))) return;
      run("unplug", () => simApi.unplug(false));
    });
    root.querySelector("#sim-replug").addEventListener("click", () => run("plug in", () => simApi.replug()));
    simApi
      .state()
      .then((sim) => store.set({ sim }))
      .catch((err) => say(`simulator state unavailable: ${err.message}`, false));
  }

  function render(state) {
    const sim = state.sim;
    if (!sim) return;
    const rows = drillRows(sim);
    const key = rows.map((r) => r.kind).join(",");
    if (key !== rowsKey) {
      rowsKey = key;
      inputs.clear();
      root.querySelector("#sim-drills").replaceChildren(...rows.map(drillRow));
    }
    const nowS = sim.truth?.t_s;
    for (const row of rows) {
      const ui = inputs.get(row.kind);
      ui.end.hidden = !row.active;
      const mine = seen.get(row.kind);
      if (row.active && mine) mine.wasActive = true;
      const shown = drillState(row, mine, nowS, sim.speed);
      ui.state.textContent = shown.text;
      ui.state.dataset.state = shown.state;
      if (ui.duration) showWall(ui.duration, ui.wall);
      root.querySelector(`.sim-drill[data-kind="${row.kind}"]`).dataset.active = String(!!row.active);
    }
    root.querySelector("#sim-pace").value = PACES.includes(sim.speed) ? String(sim.speed) : root.querySelector("#sim-pace").value;
    root.dataset.speed = String(sim.speed);
    root.querySelector("#sim-serial-state").textContent = sim.unplugged ? "serial cable UNPLUGGED" : "serial cable plugged in";
    root.querySelector("#sim-unplug").hidden = !!sim.unplugged;
    root.querySelector("#sim-replug").hidden = !sim.unplugged;
    const watching = state.access?.control === "watch-only";
    root.classList.toggle("watch-only", watching);
    for (const b of root.querySelectorAll("button")) b.disabled = watching;
  }

  store.subscribe((state) => {
    if (!root && state.serial?.embedded_sim === true) build();
    if (root) render(state);
  });
}
