// Live view: depth against arrival time for every live packet, the pre-descent packet shown large
// (the judges check it before the float dives), and the latest bench test's depth log on its own time base.

import { clockTime, el, fixed } from "../format.js";
import { chartColors, depthAxis, timeAxis } from "./chart_theme.js";

function preDescentCard(pre) {
  const p = pre.packet;
  // The rulebook's form (EX01 1:51:42 UTC 9.8 kpa 1.00 meters); the float labels its time UTC once
  // synced (TIME_SYNC), FLOAT otherwise.
  const time = p.time ?? (typeof p.time_s === "number" ? `${p.time_s.toFixed(2)} s` : "—");
  return el(
    "div",
    { class: "pre-descent-card", "data-testid": "pre-descent" },
    el("h3", { text: "Pre-descent packet" }),
    el(
      "p",
      { class: "pre-descent-line" },
      el("strong", { text: p.company_number ?? "—" }),
      ` ${time} `,
      el("strong", { text: `${fixed(p.pressure_kpa, 1)} kPa` }),
      " ",
      el("strong", { text: `${fixed(p.depth_m, 2)} m` }),
    ),
    el("p", { class: "hint", text: `received ${clockTime(pre.ts)} · ${pre.text ?? ""}` }),
  );
}

export function mountLiveView(store, root) {
  const preBox = root.querySelector("#pre-descent");
  const hint = root.querySelector("#live-hint");
  const colors = chartColors();
  const chart = new window.Chart(root.querySelector("#live-chart"), {
    type: "line",
    data: {
      datasets: [
        {
          label: "depth (top of float), m",
          data: [],
          borderColor: colors.top,
          backgroundColor: colors.top,
          pointRadius: 3,
          borderWidth: 2,
        },
      ],
    },
    options: {
      animation: false,
      maintainAspectRatio: false,
      parsing: false,
      scales: {
        x: timeAxis(colors, "time (s since first packet)", { min: 0, suggestedMax: 60 }),
        y: depthAxis(colors, { suggestedMin: 0, suggestedMax: 3 }),
      },
      plugins: { legend: { labels: { color: colors.text } } },
    },
  });

  const benchBox = root.querySelector("#bench");
  const benchTitle = root.querySelector("#bench-title");
  const bench = new window.Chart(root.querySelector("#bench-chart"), {
    type: "line",
    data: {
      datasets: [
        { label: "depth, m", data: [], borderColor: colors.top, backgroundColor: colors.top, pointRadius: 0, borderWidth: 2 },
        { label: "PID target, m", data: [], borderColor: colors.bottom, borderDash: [6, 4], pointRadius: 0, borderWidth: 2 },
      ],
    },
    options: {
      animation: false,
      maintainAspectRatio: false,
      parsing: false,
      scales: {
        x: timeAxis(colors, "time since the test started (s)"),
        y: depthAxis(colors),
      },
      plugins: { legend: { labels: { color: colors.text } } },
    },
  });

  let shownBench = null;
  let shownLive = null;
  let shownPre = null;
  store.subscribe((state) => {
    if (state.preDescent !== shownPre) {
      shownPre = state.preDescent;
      preBox.replaceChildren(shownPre ? preDescentCard(shownPre) : "");
    }
    if (state.bench !== shownBench) {
      shownBench = state.bench;
      benchBox.hidden = !shownBench;
      if (shownBench) {
        benchTitle.textContent = `Bench test: ${shownBench.title}`;
        bench.data.datasets[0].data = shownBench.samples.map((s) => ({ x: s.t_s, y: s.depth_m }));
        bench.data.datasets[1].data = shownBench.samples
          .filter((s) => s.target_m !== null)
          .map((s) => ({ x: s.t_s, y: s.target_m }));
        bench.update();
      }
    }
    // Under water the radio is dead: say where the data will come from instead of showing nothing.
    if (state.command?.name === "GO" && state.command.phase === "executing") {
      hint.textContent = "Mission running: the float is out of radio contact under water; its data arrives with LISTENING after recovery.";
      hint.hidden = false;
    } else {
      hint.textContent = "Depth appears here as live packets arrive (SEND_PACKAGE, pre-descent packet).";
      hint.hidden = state.live.length > 0;
    }
    if (state.live === shownLive) return;
    shownLive = state.live;
    const t0 = state.live.length ? state.live[0].ts : 0;
    chart.data.datasets[0].data = state.live.map((s) => ({ x: s.ts - t0, y: s.depth_m }));
    chart.update();
    root.dataset.points = String(state.live.length);
  });
}
