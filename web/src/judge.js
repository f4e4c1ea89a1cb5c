// The judges' view (/judge): large type for a projector or a phone. The pre-descent packet as the MATE
// human line, each hold's packets as the download brings them (the station's verdict on the records
// held so far), the checklist and the verdict. Read-only: it sends no command.

import { EventStream, api } from "./api.js";
import { downloadView } from "./download_progress.js";
import { el } from "./format.js";
import { checklistOf, holdsOf, mateLine } from "./judge_model.js";
import { Store } from "./store.js";

const store = new Store();
const view = {
  records: [], // {packet, utc_ms} in download order
  verdict: null,
  provisional: false,
  predescent: null, // {packet, utc_ms}
};

const $ = (id) => document.getElementById(id);
let shownKey = [];

function render() {
  const pre = store.state.preDescent ? { packet: store.state.preDescent.packet } : view.predescent;
  $("judge-predescent").textContent = pre ? mateLine(pre.packet, pre.utc_ms) : "no pre-descent packet yet";
  $("judge-company").textContent = pre?.packet?.company_number ? `company ${pre.packet.company_number}` : "company —";

  const d = store.state.download;
  $("judge-progress").textContent = d.active || d.received ? downloadView(d).text : "no download yet";

  const verdict = $("judge-verdict");
  if (!view.verdict) {
    verdict.textContent = "waiting for a mission";
    verdict.dataset.pass = "";
  } else if (view.provisional) {
    verdict.textContent = `downloading · ${view.records.length} packets so far`;
    verdict.dataset.pass = "";
  } else {
    verdict.textContent = view.verdict.pass ? "PASS" : "FAIL";
    verdict.dataset.pass = String(!!view.verdict.pass);
  }

  // Rebuilt only when the verdict or the records change, not on every status event: a judge may be
  // pointing at a line, and the phone's scroll position must hold.
  const key = [view.verdict, view.records.length, view.provisional];
  if (key.every((v, i) => v === shownKey[i])) return;
  shownKey = key;
  const profiles = holdsOf(view.verdict, view.records);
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
            el("h3", { text: `${h.label}: ${h.lines.length} / ${h.need} ${h.pass ? "✓" : view.provisional ? "…" : "✗"}` }),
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
        { "data-pass": String(i.pass) },
        el("span", { class: "mark", text: i.pass ? "✓" : "✗" }),
        el("span", { text: `${i.profile ? `profile ${i.profile}: ` : ""}${i.name}` }),
        el("small", { text: i.detail }),
      ),
    ),
  );
}

async function loadLatest() {
  try {
    const list = await api.missions();
    if (!list.length) return;
    const latest = list.reduce((a, b) => (b.id > a.id ? b : a));
    const m = await api.mission(latest.id);
    view.records = (m.records ?? []).map((r) => ({ packet: r.packet, utc_ms: r.utc_ms ?? null }));
    view.verdict = m.verdict ?? null;
    view.provisional = false;
    const live = m.predescent_live ?? m.predescent;
    view.predescent = live ? { packet: live, utc_ms: view.records[0]?.utc_ms ?? null } : null;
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
  } else if (event.type === "verdict") {
    view.verdict = event.verdict;
    view.provisional = !!event.provisional;
  } else if (event.type === "mission") {
    loadLatest();
  } else if (event.type === "packet" && event.kind === "predescent" && !store.state.download.active) {
    // A new mission started (GO): the last one's holds no longer apply.
    view.verdict = null;
    view.records = [];
  }
  render();
}

store.subscribe(render);
new EventStream({
  onEvent,
  onState: (state) => {
    store.set({ connection: { state, retryMs: 0 } });
    if (state === "open") loadLatest();
  },
}).start();
