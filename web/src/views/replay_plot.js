// The judges' plot in a replay: the mission's depth trace and MATE bands growing as the download
// brought the records, drawn by the mission view's own datasets and annotations.

import { missionModel } from "../mission_model.js";
import { holdPackets, packetMarkerDatasets } from "../packet_markers.js";
import { chartColors } from "./chart_theme.js";
import { annotations, datasets, missionChartOptions } from "./mission_view.js";

export function mountReplayPlot(root, missionId) {
  const colors = chartColors();
  const chart = new window.Chart(root.querySelector("#mission-chart"), {
    type: "line",
    data: { datasets: [] },
    options: missionChartOptions(colors),
  });
  const verdictText = root.querySelector("#verdict");
  let records = [];
  let verdict = null;
  let provisional = false;
  let dirty = true;

  return {
    reset() {
      records = [];
      verdict = null;
      dirty = true;
    },
    feed(event) {
      if (event.type === "record") {
        if (event.seq === 0) records = [];
        records[event.seq] = { packet: event.packet };
        dirty = true;
      } else if (event.type === "verdict") {
        verdict = event.verdict;
        provisional = !!event.provisional;
        dirty = true;
      }
    },
    render() {
      if (!dirty) return;
      dirty = false;
      const model = missionModel({ id: missionId, records: records.filter(Boolean), verdict });
      chart.data.datasets = [...datasets(model, colors), ...packetMarkerDatasets(holdPackets(verdict), colors)];
      chart.options.plugins.annotation.annotations = annotations(model, colors);
      chart.update();
      root.dataset.records = String(model.rows.length);
      if (!verdict) verdictText.textContent = "no records yet: they arrive with the download (LISTENING)";
      else if (provisional) verdictText.textContent = `downloading · ${model.rows.length} records so far`;
      else verdictText.textContent = verdict.pass ? "PASS" : "FAIL";
      verdictText.dataset.tone = !verdict || provisional ? "" : verdict.pass ? "ok" : "bad";
    },
  };
}
