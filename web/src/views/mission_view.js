// Mission view: the judges' plot (time against depth, downward) of both profiles with the target
// bands, the surface/ice line, profile boundaries and hold windows; the MATE checklist beside it;
// the packets table; CSV download, PNG save and the list of stored missions.

import { api } from "../api.js";
import { downloadView } from "../download_progress.js";
import { el, fixed } from "../format.js";
import { mateLine } from "../judge_model.js";
import { MARK_TEXT, missionMarks } from "../mission_marks.js";
import { missionLabel, missionModel } from "../mission_model.js";
import { holdPackets, packetMarkerDatasets } from "../packet_markers.js";
import { chartColors, depthAxis, timeAxis } from "./chart_theme.js";
import { marksPlugin } from "./marks_plugin.js";

const MARK_COLORS = { reset: "#a3001b", restart: "#b35900", fault: "#6b3d00", drill: "#5b2a86" };

/** The marks under the MATE checklist: what happened to the flight, at which mission time. */
function renderMarks(root, marks) {
  let list = root.querySelector("#mission-marks");
  if (!list) {
    list = el("ul", { id: "mission-marks", class: "mission-marks", "aria-label": "Marks: resets, restarted holds, faults, drills" });
    root.querySelector("#checklist").append(list);
  }
  list.replaceChildren(
    ...marks.map((m) =>
      el(
        "li",
        { "data-kind": m.kind, style: `color: ${MARK_COLORS[m.kind]}` },
        el("span", { class: "check-name", text: `${Math.round(m.t)} s · ${MARK_TEXT[m.kind]}` }),
        el("span", { class: "check-detail", text: m.text }),
      ),
    ),
  );
  list.hidden = marks.length === 0;
}

// A PNG saved from the canvas must not have a transparent background.
const opaqueBackground = {
  id: "opaqueBackground",
  beforeDraw(chart, _args, options) {
    const { ctx } = chart;
    ctx.save();
    ctx.globalCompositeOperation = "destination-over";
    ctx.fillStyle = options.color || "#fff";
    ctx.fillRect(0, 0, chart.width, chart.height);
    ctx.restore();
  },
};

export function annotations(model, colors) {
  const { deepTargetBottom: deep, shallowTargetTop: shallow, tolerance: tol } = model.rules;
  const out = {
    surface: {
      type: "line",
      yMin: 0,
      yMax: 0,
      borderColor: colors.surface,
      borderWidth: 3,
      label: {
        display: true,
        content: "surface / ice underside (0 m)",
        position: "center",
        yAdjust: -10,
        color: colors.text,
        backgroundColor: "transparent",
      },
    },
    deepBand: {
      type: "box",
      yMin: deep - tol,
      yMax: deep + tol,
      backgroundColor: colors.deepBand,
      borderWidth: 0,
      label: { display: true, content: `${deep} m ±${tol} (bottom of float)`, position: { x: "end", y: "start" }, color: colors.text },
    },
    shallowBand: {
      type: "box",
      yMin: Math.max(0, shallow - tol),
      yMax: shallow + tol,
      backgroundColor: colors.shallowBand,
      borderWidth: 0,
      label: { display: true, content: `${shallow} m ±${tol} (top of float)`, position: { x: "end", y: "end" }, color: colors.text },
    },
  };
  for (const b of model.boundaries) {
    out[`profile${b.id}`] = {
      type: "line",
      xMin: b.t,
      xMax: b.t,
      borderColor: colors.text,
      borderDash: [6, 4],
      borderWidth: 1.5,
      label: { display: true, content: `profile ${b.id}`, position: "end", color: colors.text, backgroundColor: "transparent" },
    };
  }
  model.holds.forEach((h, i) => {
    // The window is drawn over its own target band: 7 packets, 30 s, inside the band.
    const centre = h.kind === "deep_hold" ? deep : shallow;
    out[`hold${i}`] = {
      type: "box",
      xMin: h.start,
      xMax: h.end,
      yMin: Math.max(-0.1, centre - tol - 0.08),
      yMax: centre + tol + 0.08,
      backgroundColor: colors.hold,
      borderColor: h.pass ? "rgba(0,0,0,0.6)" : colors.bottom,
      borderWidth: h.pass ? 1 : 2,
      borderDash: h.pass ? [] : [4, 3],
      label: {
        display: true,
        content: `${h.pass ? "" : "✖ "}P${h.profile} ${h.kind === "deep_hold" ? "deep" : "shallow"} hold`,
        position: { x: "center", y: "start" },
        color: colors.text,
        font: { size: 10 },
      },
    };
  });
  return out;
}

export function datasets(model, colors) {
  const sets = [];
  const palette = [
    [colors.top, colors.bottom],
    [colors.profile2Top, colors.profile2Bottom],
  ];
  model.profiles.forEach((p, i) => {
    const [topColor, bottomColor] = palette[i % palette.length];
    sets.push({
      label: `profile ${p.id} · top of float`,
      data: p.points.map((pt) => ({ x: pt.t, y: pt.top })),
      borderColor: topColor,
      backgroundColor: topColor,
      pointRadius: 2.5,
      borderWidth: 2,
    });
    if (p.points.some((pt) => pt.bottom !== null)) {
      sets.push({
        label: `profile ${p.id} · bottom of float`,
        data: p.points.filter((pt) => pt.bottom !== null).map((pt) => ({ x: pt.t, y: pt.bottom })),
        borderColor: bottomColor,
        backgroundColor: bottomColor,
        borderDash: [5, 3],
        pointRadius: 2,
        borderWidth: 2,
      });
    }
  });
  return sets;
}

function renderChecklist(root, model) {
  const verdict = root.querySelector("#verdict");
  const items = root.querySelector("#checklist-items");
  const { pass, items: checks } = model.checklist;
  const text = pass === null ? "No verdict from the station for this mission" : pass ? "PASS" : "FAIL";
  verdict.textContent = model.hil ? `HIL · ${text} (simulated depth: a dry bench run, not a wet one)` : text;
  verdict.dataset.hil = String(model.hil);
  verdict.dataset.tone = pass === null ? "" : pass ? "ok" : "bad";
  items.replaceChildren(
    ...checks.map((c) =>
      el(
        "li",
        { class: c.pass ? "check-pass" : "check-fail", "data-pass": String(c.pass) },
        el("span", { class: "check-mark", "aria-label": c.pass ? "passed" : "failed", text: c.pass ? "✔" : "✖" }),
        el("span", { class: "check-name", text: c.profile ? `profile ${c.profile}: ${c.name}` : c.name }),
        c.detail ? el("span", { class: "check-detail", text: c.detail }) : null,
      ),
    ),
  );
}

function renderPreDescent(root, mission, model) {
  const line = root.querySelector("#mission-predescent");
  const p = model.preDescent;
  line.hidden = !p;
  if (!p) return;
  const at = mission.predescent_live_at ?? mission.predescent_received_at;
  const seen = typeof at === "number" ? ` · seen live by the station at ${new Date(at * 1000).toISOString().slice(11, 19)} UTC` : "";
  // In UTC: the live packet's own, else the UTC the station gave the replayed pre-descent record.
  const record = (mission.records ?? []).find((r) => r.packet?.phase === "deployed" || r.packet?.kind === "pre_descent");
  const live = mission.predescent_live;
  const text = live ? mateLine(live, live.utc_ms ?? record?.utc_ms) : mateLine(p, record?.utc_ms ?? p.utc_ms);
  line.textContent = `Pre-descent packet: ${text}${seen}`;
}

function cell(column, value) {
  if (typeof value === "number" && !Number.isInteger(value)) return fixed(value, column === "syringe_u" ? 4 : 2);
  return value === undefined || value === null ? "" : String(value);
}

function renderTable(root, model) {
  const table = root.querySelector("#packets-table");
  table.tHead.replaceChildren(el("tr", {}, ...model.columns.map((c) => el("th", { scope: "col", text: c }))));
  table.tBodies[0].replaceChildren(
    ...model.rows.map((row) =>
      el(
        "tr",
        { class: model.holdSeqs.has(row.seq) ? "in-hold" : "" },
        ...model.columns.map((c) => el("td", { text: cell(c, row.packet[c]) })),
      ),
    ),
  );
  root.querySelector("#packet-count").textContent = String(model.rows.length);
}

/** The judges' plot's axes, legend and MATE bands (also the replay page's). */
export function missionChartOptions(colors) {
  return {
    animation: false,
    maintainAspectRatio: false,
    parsing: false,
    scales: {
      x: timeAxis(colors, "mission time (s)", { min: 0 }),
      // Show the whole judged water column even before any data: surface to below the deep band.
      y: depthAxis(colors, { suggestedMin: -0.1, suggestedMax: 3.2 }),
    },
    plugins: {
      legend: { labels: { color: colors.text } },
      annotation: { annotations: annotations(missionModel({ records: [] }), colors) },
    },
  };
}

export function mountMissionView(store, root) {
  const colors = chartColors();
  const select = root.querySelector("#mission-select");
  const csv = root.querySelector("#csv-download");
  // The spreadsheet exports (docs/judges-and-csv.md): graphable CSV, judge packets only, metadata.
  const sheets = [
    [root.querySelector("#sheet-download"), ".sheet.csv", "sheet.csv"],
    [root.querySelector("#judge-csv-download"), ".judge.csv", "judge.csv"],
    [root.querySelector("#meta-download"), ".meta.json", "meta.json"],
  ].filter(([link]) => link);
  const png = root.querySelector("#png-save");
  const progress = root.querySelector("#download");
  const bar = root.querySelector("#download-progress");
  const count = root.querySelector("#download-count");
  const label = root.querySelector("#download label");

  const chart = new window.Chart(root.querySelector("#mission-chart"), {
    type: "line",
    data: { datasets: [] },
    plugins: [opaqueBackground, marksPlugin],
    options: missionChartOptions(colors),
  });
  chart.options.plugins.missionMarks = { marks: [], colors: MARK_COLORS };
  chart.options.plugins.opaqueBackground = {
    color: getComputedStyle(document.documentElement).getPropertyValue("--bg").trim() || "#fff",
  };

  async function drillJournal() {
    // Only the embedded float-sim journals drills; elsewhere there are none to mark.
    if (!store.state.sim) return [];
    try {
      return await api.drills();
    } catch {
      return [];
    }
  }

  async function show(mission) {
    // A fit test plan is judged by its own profile (the station's `judged`), not as a MATE run.
    const judged = mission.judged?.verdict ? { ...mission, verdict: mission.judged.verdict } : mission;
    const model = missionModel(judged);
    const marks = missionMarks(mission, await drillJournal());
    chart.data.datasets = [...datasets(model, colors), ...packetMarkerDatasets(holdPackets(judged.verdict), colors)];
    chart.options.plugins.annotation.annotations = annotations(model, colors);
    chart.options.plugins.missionMarks.marks = marks;
    chart.update();
    renderChecklist(root, model);
    renderMarks(root, marks);
    root.dataset.marks = marks.map((m) => m.kind).join(" ");
    renderPreDescent(root, mission, model);
    renderTable(root, model);
    csv.href = api.missionCsvUrl(model.id);
    csv.setAttribute("download", `mission-${model.id}.csv`);
    csv.removeAttribute("aria-disabled");
    for (const [link, suffix, name] of sheets) {
      link.href = api.missionCsvUrl(model.id).replace(/\.csv$/, suffix);
      link.setAttribute("download", `mission-${model.id}-${name}`);
      link.removeAttribute("aria-disabled");
    }
    png.disabled = false;
    root.dataset.missionId = String(model.id);
    root.dataset.profiles = String(model.profiles.length);
    store.set({ mission });
  }

  async function open(id) {
    try {
      await show(await api.mission(id));
    } catch (err) {
      store.addLog("error", `could not load mission ${id}: ${err.message}`);
    }
  }

  async function refresh(selectId) {
    let list;
    try {
      list = await api.missions();
    } catch (err) {
      store.addLog("error", `could not list the stored missions: ${err.message}`);
      return;
    }
    store.set({ missions: list });
    select.replaceChildren(...list.map((m) => el("option", { value: m.id, text: missionLabel(m) })));
    select.disabled = list.length === 0;
    if (list.length === 0) {
      select.append(el("option", { text: "none stored yet" }));
      return;
    }
    const target = selectId ?? list.reduce((a, b) => (b.id > a.id ? b : a)).id;
    select.value = String(target);
    await open(target);
  }

  select.addEventListener("change", () => open(select.value));
  for (const link of [csv, ...sheets.map(([l]) => l)]) {
    link.addEventListener("click", (ev) => {
      if (link.getAttribute("aria-disabled") === "true") ev.preventDefault();
    });
  }
  png.addEventListener("click", () => {
    const link = el("a", { href: chart.toBase64Image("image/png"), download: `mission-${root.dataset.missionId}.png` });
    document.body.append(link);
    link.click();
    link.remove();
  });

  store.onMissionStored = (id) => refresh(id);
  let previousCommand = null;
  let previousConnection = "connecting";
  store.subscribe((state) => {
    // A finished download is a new mission even if the station's "stored" event was missed, and
    // missions may have been stored while this page was disconnected.
    if (previousCommand === "LISTENING" && state.command === null) refresh();
    if (previousConnection === "reconnecting" && state.connection.state === "open") refresh();
    previousCommand = state.command?.name ?? null;
    previousConnection = state.connection.state;

    const d = state.download;
    progress.hidden = !d.active && d.received === 0;
    // With the float's announced total: n / N, bytes and an ETA; from an older float: the count so far.
    const view = downloadView(d);
    bar.max = view.max;
    if (view.value === null) bar.removeAttribute("value");
    else bar.value = view.value;
    const done = { stored: "Downloaded", incomplete: "Download incomplete", empty: "No data on the float", failed: "Download failed" };
    label.textContent = d.active ? "Downloading mission data" : done[d.state] || "Mission data";
    count.textContent = view.text;
  });
  refresh();
}
