// Truth overlay on the mission view: on the simulated float, float-sim's ground truth (true depths of
// the top and bottom of the float) drawn dashed over the reported trace, with its own legend entries.
// Only offered while the station runs its embedded float-sim; off until the crew ticks it.

import { el } from "../format.js";
import { simApi } from "../sim_api.js";
import { overlayDatasets, recordsSpan } from "../truth_model.js";

export function mountTruthOverlay(store, root) {
  const canvas = root.querySelector("#mission-chart");
  const css = getComputedStyle(document.documentElement);
  const colors = {
    truthTop: css.getPropertyValue("--series-truth-top").trim() || "#5a189a",
    truthBottom: css.getPropertyValue("--series-truth-bottom").trim() || "#c2185b",
  };
  const toggle = el("input", { type: "checkbox", id: "truth-toggle" });
  const note = el("span", { class: "hint", id: "truth-note", role: "status" });
  const box = el(
    "label",
    { class: "truth-toggle", hidden: true },
    toggle,
    " Overlay float-sim ground truth",
  );
  root.querySelector(".mission-head").append(box, note);

  const cache = new Map(); // mission id -> truth body
  let drawnFor = null; // the mission object whose chart has the overlay applied
  let wanted = false;

  async function apply(mission) {
    const chart = window.Chart.getChart(canvas);
    if (!chart) return;
    let sets = [];
    if (wanted && mission) {
      let body = cache.get(mission.id);
      if (!body) {
        try {
          body = await simApi.truth(mission.id);
          cache.set(mission.id, body);
        } catch (err) {
          note.textContent = `ground truth unavailable: ${err.message}`;
          return;
        }
      }
      if (store.state.mission !== mission) return; // another mission was opened meanwhile
      note.textContent = body.available ? "" : body.reason;
      sets = overlayDatasets(body, colors, recordsSpan(mission));
    } else {
      note.textContent = "";
    }
    chart.data.datasets = chart.data.datasets.filter((d) => !d.overlay).concat(sets);
    chart.update();
    root.dataset.overlay = String(sets.length > 0);
  }

  toggle.addEventListener("change", () => {
    wanted = toggle.checked;
    apply(store.state.mission);
  });
  store.subscribe((state) => {
    box.hidden = state.serial?.embedded_sim !== true;
    if (box.hidden && wanted) {
      wanted = toggle.checked = false;
    }
    // The mission view redraws its datasets when it shows a mission: put the overlay back on top.
    if (state.mission !== drawnFor) {
      drawnFor = state.mission;
      if (wanted) apply(state.mission);
    }
  });
}
