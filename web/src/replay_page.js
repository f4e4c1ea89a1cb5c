// The replay page (/replay/?mission=ID): a stored mission's session played back through the
// dashboard's own store and views (status bar, live view, event log, judges' plot), clearly marked as
// a replay. It opens no WebSocket and has no command panel: nothing can be sent from here, and the
// live dashboard in another tab is not disturbed.

import { showValue } from "./float_profile_model.js";
import { ReplayTimeline } from "./replay_model.js";
import { simApi } from "./sim_api.js";
import { Store } from "./store.js";
import { mountEventLog } from "./views/event_log.js";
import { mountLiveView } from "./views/live_view.js";
import { mountReplayControls } from "./views/replay_controls.js";
import { mountReplayPlot } from "./views/replay_plot.js";
import { mountStatusBar } from "./views/status_bar.js";

const TICK_MS = 100;
performance.mark("replay-modules");
const banner = document.querySelector("#replay-banner");
const missionId = new URLSearchParams(location.search).get("mission");

const store = new Store();
const asRecorded = { connection: { state: "open", retryMs: 0 } }; // the session's own connection
store.set(asRecorded);

/** Applies many events with one render at the end (a seek may replay thousands). */
function applyAll(events, plot) {
  const listeners = store.listeners;
  store.listeners = new Set();
  try {
    for (const event of events) {
      store.apply(event);
      plot?.feed(event);
    }
  } finally {
    store.listeners = listeners;
    store.set({});
    plot?.render();
  }
}

function startOver(plot) {
  const blank = new Store();
  store.clockSkewMs = 0;
  store.benchParser = blank.benchParser;
  store.set({ ...blank.state, ...asRecorded });
  plot?.reset();
}

/** The session, from the page's early fetch (replay_prefetch.js) when it ran, else fetched now. */
async function loadSession() {
  const early = window.replayPrefetch;
  if (early) {
    const got = await early.catch(() => null);
    if (got?.ok && got.body) return got.body;
  }
  return simApi.replay(missionId); // the error, if any, with the station's own message
}

async function main() {
  if (!/^\d+$/.test(missionId ?? "")) {
    banner.textContent = "REPLAY · no mission given: open this page from a stored mission (?mission=ID)";
    document.body.dataset.replay = "error";
    return;
  }
  let body;
  try {
    body = await loadSession();
  } catch (err) {
    banner.textContent = `REPLAY · mission ${missionId} could not be loaded: ${err.message}`;
    document.body.dataset.replay = "error";
    return;
  }
  performance.mark("replay-session");
  const m = body.mission;
  const when = new Date(body.start * 1000).toLocaleString();
  banner.textContent =
    `REPLAY of mission #${m.id} · recorded ${when} · ${m.record_count} records` +
    `${m.mate_pass === true ? " · PASS" : m.mate_pass === false ? " · FAIL" : ""}` +
    // The float profile it flew with (the geometry that turned the sensor's depth into top and bottom).
    `${m.profile?.fields ? ` · profile ${m.profile.hash}: float ${showValue(m.profile.fields.float_length_m)} m, port ${showValue(m.profile.fields.port_top_m)} m below the top${m.profile.forced ? " (forced)" : ""}` : " · float profile not known"}` +
    `${body.truncated ? " · session cut to its first lines" : ""}` +
    `${body.lines === 0 ? " · the journal holds no lines of its session" : ""} — nothing can be sent from a replay`;
  document.title = `REPLAY · mission #${m.id} · Float Station`;

  mountStatusBar(store, document.querySelector("#status-bar"));
  mountEventLog(store, document.querySelector("#event-log"));
  let plot = null;
  if (window.Chart) {
    const annotation = window["chartjs-plugin-annotation"];
    if (annotation) window.Chart.register(annotation);
    mountLiveView(store, document.querySelector("#live-view"));
    performance.mark("replay-live-view");
    plot = mountReplayPlot(document.querySelector("#mission-view"), m.id);
  }
  performance.mark("replay-views");
  const timeline = new ReplayTimeline(body.events, { start: body.start, end: body.end });
  const apply = ({ reset, events }) => {
    if (reset) startOver(plot);
    applyAll(events, plot);
  };
  const controls = mountReplayControls(document.querySelector("#replay-controls"), timeline, apply);
  apply(timeline.seek(0));
  performance.mark("replay-first-frame");
  /** @type {HTMLButtonElement} */ (document.querySelector("#replay-play")).disabled = false;
  setInterval(() => {
    if (!timeline.playing) return;
    apply(timeline.tick(performance.now()));
    controls.render();
  }, TICK_MS);
  window.floatReplay = { timeline, store, readyMs: performance.now(), events: timeline.events.length };
  document.body.dataset.replay = "ready";
}

main();
