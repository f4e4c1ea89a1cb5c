// The judges' view (/judge): large type for a projector or a phone. The pre-descent packet as the MATE
// human line in UTC, the depth-vs-time graph (the dashboard's own plot: bands, hold windows, both ends
// of the float, the seven packets of each hold marked), each hold's packets as the download brings them
// (the station's verdict on the records held so far), the checklist and the verdict. Read-only: it
// sends no command.

import { EventStream, api } from "./api.js";
import { describeDive, diveElapsed, diveTimeline, elapsedClock } from "./dive_timeline.js";
import { downloadView } from "./download_progress.js";
import { MATE } from "./contract.js";
import { judgeProfileLines } from "./float_profile_model.js";
import { el } from "./format.js";
import { checklistOf, companyOf, downloadStatus, graphKey, holdsOf, mateLine } from "./judge_model.js";
import { missionModel } from "./mission_model.js";
import { holdPackets, markedCount, packetMarkerDatasets } from "./packet_markers.js";
import { Store } from "./store.js";
import { chartColors } from "./views/chart_theme.js";
import { annotations, datasets, missionChartOptions } from "./views/mission_view.js";

const store = new Store();
const view = {
  records: [], // {packet, utc_ms} in download order
  verdict: null, // by the mission's own standard (a fit test plan's is its plan's)
  provisional: false,
  predescent: null, // {packet, utc_ms}
  profile: null, // the mission's float profile (REST mission.profile), else the float's current one
  shown: null, // the stored mission on the page: {id, complete, records, storedAt, kindLabel}
  cleared: false, // a new mission began (GO): the last one's packets are no longer shown
};

const $ = (id) => document.getElementById(id);
let shownKey = [];

// The dashboard's plot on a canvas of its own (Chart.js is a deferred classic script; without it the
// page still shows the packets, the checklist and the verdict).
function mountGraph() {
  if (!window.Chart) return null;
  const annotation = window["chartjs-plugin-annotation"];
  if (annotation) window.Chart.register(annotation);
  window.Chart.defaults.font.size = chartFontPx();
  const colors = chartColors();
  const options = missionChartOptions(colors);
  options.plugins.legend.position = "bottom";
  options.plugins.legend.labels.usePointStyle = true;
  const chart = new window.Chart($("judge-chart"), { type: "line", data: { datasets: [] }, options });
  window.addEventListener("resize", () => {
    window.Chart.defaults.font.size = chartFontPx();
    drawGraph();
  });
  return { chart, colors };
}

// The plot's type follows the page's (which follows the screen): readable from the back of a room.
function chartFontPx() {
  return Math.round(parseFloat(getComputedStyle(document.documentElement).fontSize) * 0.62);
}

let graph = null;

function drawGraph() {
  if (!graph) return;
  const model = missionModel({ id: view.shown?.id ?? 0, records: view.records.filter(Boolean), verdict: view.verdict });
  const holds = holdPackets(view.verdict);
  const radius = Math.max(5, Math.round(chartFontPx() * 0.45));
  graph.chart.data.datasets = [...datasets(model, graph.colors), ...packetMarkerDatasets(holds, graph.colors, { radius })];
  graph.chart.options.plugins.annotation.annotations = annotations(model, graph.colors);
  graph.chart.update();
  $("judge-graph").dataset.marked = String(markedCount(holds));
  $("judge-graph-key").replaceChildren(...graphKey(view.profile, view.verdict?.rules).map((t) => el("li", { text: t })));
}

function render() {
  const live = store.state.preDescent?.packet;
  const pre = live ? { packet: live, utc_ms: live.utc_ms ?? null } : view.predescent;
  $("judge-predescent").textContent = pre ? mateLine(pre.packet, pre.utc_ms) : "no pre-descent packet yet";
  const company = companyOf(view.profile, pre?.packet);
  $("judge-company").textContent = company ? `company ${company}` : "company —";

  const rules = { ...MATE, ...(view.verdict?.rules ?? {}) };
  $("judge-float-profile").replaceChildren(...judgeProfileLines(view.profile, rules).map((t) => el("li", { text: t })));

  const d = store.state.download;
  const diving = diveElapsed(store.state, Date.now(), store.clockSkewMs);
  $("judge-progress").textContent = downloadStatus({
    diving: diving !== null,
    download: d,
    downloadText: downloadView(d).text,
    shown: view.provisional ? null : view.shown,
    cleared: view.cleared,
  });
  $("judge-mission-kind").textContent = view.shown && !view.cleared ? `· mission #${view.shown.id} · ${view.shown.kindLabel}` : "";

  const verdict = $("judge-verdict");
  if (diving !== null) {
    // Under water: the float is silent until it surfaces; say how long it has been down.
    const dive = describeDive(diveTimeline(store.state.floatValues?.profile), diving);
    verdict.textContent = `mission in progress · ${elapsedClock(diving)}${dive.overdue ? " · float overdue" : ""}`;
    verdict.dataset.pass = "";
    verdict.title = dive.text;
  } else if (!view.verdict) {
    verdict.textContent = "waiting for a mission";
    verdict.dataset.pass = "";
  } else if (view.provisional) {
    verdict.textContent = `downloading · ${view.records.length} packets so far`;
    verdict.dataset.pass = "";
  } else {
    const plan = view.shown?.kind === "fit_plan"; // judged on the plan's own profile, not a MATE run
    verdict.textContent = plan ? `fit test plan · ${view.verdict.pass ? "plan flown" : "plan not completed"}` : view.verdict.pass ? "PASS" : "FAIL";
    verdict.dataset.pass = String(!!view.verdict.pass);
  }

  // Rebuilt only when the verdict or the records change, not on every status event: a judge may be
  // pointing at a line, and the phone's scroll position must hold.
  const key = [view.verdict, view.records.length, view.provisional];
  if (key.every((v, i) => v === shownKey[i])) return;
  shownKey = key;
  drawGraph();
  const profiles = holdsOf(view.verdict, view.records, view.verdict?.rules?.hold_packets ?? MATE.hold_packets);
  $("judge-holds").replaceChildren(
    ...profiles.map((p) =>
      el(
        "section",
        { class: "judge-card judge-profile", "data-profile": p.profile, "aria-label": `Profile ${p.profile}` },
        el("h2", { text: `Profile ${p.profile}` }),
        ...p.holds.map((h) =>
          el(
            "div",
            { class: "judge-hold", "data-hold": h.id, "data-pass": String(h.pass) },
            el("h3", { text: `P${p.profile} ${h.label.toLowerCase()}: ${h.lines.length} / ${h.need} ${h.pass ? "✓" : view.provisional ? "…" : "✗"}` }),
            el("ol", { class: "hold-packets" }, ...h.lines.map((l) => el("li", { class: "mate-line", text: l.text }))),
          ),
        ),
      ),
    ),
  );

  const items = checklistOf(view.verdict).items;
  $("judge-checklist").replaceChildren(
    ...items.map((i) =>
      el(
        "li",
        { "data-pass": String(i.pass), title: i.detail },
        el("span", { class: "mark", text: i.pass ? "✓" : "✗" }),
        el("span", { text: `${i.profile ? `profile ${i.profile}: ` : ""}${i.name}` }),
        el("small", { text: i.detail }),
      ),
    ),
  );
}

async function loadCurrentProfile() {
  try {
    const state = await api.floatProfile();
    if (state.float) view.profile = { hash: state.float.hash, fields: state.float.fields };
    render();
  } catch {
    // shown once a mission or the next reconnection brings one
  }
}

async function loadLatest() {
  try {
    const list = await api.missions();
    if (!list.length) {
      await loadCurrentProfile(); // before the first mission: what the float carries now
      return;
    }
    const latest = list.reduce((a, b) => (b.id > a.id ? b : a));
    const m = await api.mission(latest.id);
    view.records = (m.records ?? []).map((r) => ({ packet: r.packet, utc_ms: r.utc_ms ?? null }));
    view.verdict = m.judged?.verdict ?? m.verdict ?? null;
    view.provisional = false;
    view.cleared = false;
    view.profile = m.profile ?? null;
    view.shown = {
      id: m.id,
      complete: m.complete,
      records: view.records.length,
      storedAt: m.stored_at,
      kind: m.kind,
      kindLabel: m.kind_label ?? "mission",
    };
    // The live packet as sent at GO, else the replayed record with the UTC the station gave it.
    const first = m.records?.find((r) => r.packet?.phase === "deployed" || r.packet?.kind === "pre_descent");
    view.predescent = m.predescent_live
      ? { packet: m.predescent_live, utc_ms: m.predescent_live.utc_ms ?? first?.utc_ms ?? null }
      : m.predescent
        ? { packet: m.predescent, utc_ms: first?.utc_ms ?? m.predescent.utc_ms ?? null }
        : null;
    render();
  } catch {
    // the next mission event or reconnection tries again
  }
}

function onEvent(event) {
  store.apply(event);
  if (event.type === "record") {
    if (event.seq === 0) view.records = [];
    view.records[event.seq] = { packet: event.packet, utc_ms: event.utc_ms ?? null };
    view.cleared = false; // the download of the new mission has begun
  } else if (event.type === "verdict") {
    view.verdict = event.verdict;
    view.provisional = !!event.provisional;
  } else if (event.type === "mission") {
    loadLatest();
  } else if (event.type === "packet" && event.kind === "predescent" && !store.state.download.active) {
    // A new mission started (GO): the last one's holds no longer apply.
    view.verdict = null;
    view.records = [];
    view.cleared = true;
    loadCurrentProfile();
  }
  render();
}

graph = mountGraph();
store.subscribe(render);
setInterval(render, 1000); // the dive's elapsed time advances without events
new EventStream({
  onEvent,
  onState: (state) => {
    store.set({ connection: { state, retryMs: 0 } });
    if (state === "open") loadLatest();
  },
}).start();
