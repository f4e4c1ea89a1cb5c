// Wires the wire client, the store and the views together.

import { EventStream } from "./api.js";
import { Store } from "./store.js";
import { mountAccessPanel } from "./views/access_panel.js";
import { mountCommandPanel } from "./views/command_panel.js";
import { mountEventLog } from "./views/event_log.js";
import { mountFitPanel } from "./views/fit_panel.js";
import { mountLiveView } from "./views/live_view.js";
import { mountMissionView } from "./views/mission_view.js";
import { mountReplayLink } from "./views/replay_link.js";
import { mountSimulatorPanel } from "./views/simulator_panel.js";
import { mountStatusBar } from "./views/status_bar.js";
import { mountTruthOverlay } from "./views/truth_overlay.js";

const store = new Store();
window.floatStation = { store }; // for debugging from the browser console

mountStatusBar(store, document.querySelector("#status-bar"));
const access = mountAccessPanel(store, document.querySelector("#access"));
mountCommandPanel(store, document.querySelector("#command-panel"));
mountEventLog(store, document.querySelector("#event-log"));
mountFitPanel(document.querySelector("#fit-panel"), document.querySelector("#mission-select"));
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

new EventStream({
  onEvent: (event) => store.apply(event),
  onState: (state, retryMs) => {
    const was = store.state.connection.state;
    store.set({ connection: { state, retryMs } });
    // Log the edges only; the status bar shows each retry.
    if (state === "reconnecting" && was !== "reconnecting") store.addLog("error", "station connection lost, reconnecting");
    if (state === "open" && was === "reconnecting") store.addLog("info", "station connection restored");
    // Each (re)connection may be a restarted station with another token or --host: ask who we are.
    if (state === "open") access.refresh();
  },
}).start();
