// Wires the wire client, the store and the views together.

import { EventStream, api } from "./api.js";
import { Store } from "./store.js";
import { mountAccessPanel } from "./views/access_panel.js";
import { mountCommandPanel } from "./views/command_panel.js";
import { mountDiveView } from "./views/dive_view.js";
import { mountEventLog } from "./views/event_log.js";
import { mountFitPanel } from "./views/fit_panel.js";
import { mountFloatPanel } from "./views/float_panel.js";
import { mountLiveView } from "./views/live_view.js";
import { mountPowerPanel } from "./views/power_panel.js";
import { mountMissionView } from "./views/mission_view.js";
import { mountPreGoPanel } from "./views/pre_go_panel.js";
import { mountReplayLink } from "./views/replay_link.js";
import { mountSimulatorPanel } from "./views/simulator_panel.js";
import { mountStatusBar } from "./views/status_bar.js";
import { mountTruthOverlay } from "./views/truth_overlay.js";

const store = new Store();
window.floatStation = { store }; // for debugging from the browser console

mountStatusBar(store, document.querySelector("#status-bar"));
const access = mountAccessPanel(store, document.querySelector("#access"));
mountCommandPanel(store, document.querySelector("#command-panel"));
mountDiveView(store, document.querySelector("#live-view"));
mountEventLog(store, document.querySelector("#event-log"));
mountFitPanel(document.querySelector("#fit-panel"), document.querySelector("#mission-select"), store);
mountPreGoPanel(store, document.querySelector("#pre-go"));
mountFloatPanel(store, document.querySelector("#float-panel"), document.querySelector("#float-confirm"));
mountPowerPanel(store, document.querySelector("#power-panel"));
mountSimulatorPanel(store, document.querySelector("main.layout"));
mountReplayLink(store, document.querySelector("#mission-view"));

// The charts need Chart.js (deferred classic scripts); modules run after them, but guard anyway so
// the controls and the log keep working if the vendor files are missing.
function mountCharts() {
  if (!window.Chart) {
    store.addLog("error", "Chart.js not loaded (/vendor/chart.js): plots disabled");
    return;
  }
  const annotation = window["chartjs-plugin-annotation"];
  if (annotation) window.Chart.register(annotation);
  else store.addLog("error", "chartjs-plugin-annotation not loaded: plots without target bands");
  mountLiveView(store, document.querySelector("#live-view"));
  mountMissionView(store, document.querySelector("#mission-view"));
  mountTruthOverlay(store, document.querySelector("#mission-view"));
}
mountCharts();

// The event log so far, from the station's journal: a page opened later starts with what happened.
// Asked once the event stream is open, after the page's first burst of requests (a watcher's are few).
let historyAsked = false;
function loadHistory() {
  if (historyAsked) return;
  historyAsked = true;
  api.history().then((rows) => store.loadHistory(rows), (err) => store.addLog("error", `event log history not loaded: ${err.message}`));
}

new EventStream({
  onEvent: (event) => store.apply(event),
  onState: (state, retryMs) => {
    const was = store.state.connection.state;
    store.set({ connection: { state, retryMs } });
    // Log the edges only; the status bar shows each retry.
    if (state === "reconnecting" && was !== "reconnecting") store.addLog("error", "station connection lost, reconnecting");
    if (state === "open" && was === "reconnecting") store.addLog("info", "station connection restored");
    // Each (re)connection may be a restarted station with another token or --host: ask who we are.
    // Then the event log so far: after the access check, never beside it (a watcher's requests are few).
    if (state === "open") access.refresh().finally(loadHistory);
  },
}).start();
