// The Power panel: DOC-004's full-load amps (waiting and buoyancy-change mode, peak and mean, with the
// battery voltage) from the latest completed POWER_TEST; refreshed when a run ends.

import { api } from "../api.js";
import { el } from "../format.js";
import { powerRows, powerSummary } from "../power_model.js";

export function mountPowerPanel(store, root) {
  const body = root.querySelector("#power-table tbody");
  const summary = root.querySelector("#power-summary");
  let seen = null;

  async function refresh() {
    try {
      const figures = await api.power();
      summary.textContent = powerSummary(figures);
      body.replaceChildren(
        ...powerRows(figures.latest).map((r) =>
          el(
            "tr",
            { class: r.leg ? "leg" : "", "data-mode": r.mode, title: r.detail },
            el("th", { scope: "row", text: r.label }),
            el("td", { text: r.peak }),
            el("td", { text: r.mean }),
            el("td", { text: r.battery }),
          ),
        ),
      );
    } catch (err) {
      summary.textContent = `power figures unavailable: ${err.message}`;
    }
  }

  store.subscribe(() => {
    const ended = store.state.powerRunEndedAt ?? null;
    if (ended !== seen) {
      seen = ended;
      refresh();
    }
  });
  refresh();
}
