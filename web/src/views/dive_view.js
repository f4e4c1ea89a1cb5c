// The dive panel: while GO runs, the elapsed time, the leg predicted from the float's profile and
// when it should be back (dive_timeline.js); the alarm only once the float is overdue.

import { describeDive, diveElapsed, diveTimeline } from "../dive_timeline.js";

export function mountDiveView(store, root) {
  const box = root.querySelector("#dive");
  const text = root.querySelector("#dive-text");
  const bar = root.querySelector("#dive-progress");
  function render(state) {
    const elapsed = diveElapsed(state, Date.now(), store.clockSkewMs);
    box.hidden = elapsed === null;
    if (elapsed === null) return;
    const dive = describeDive(diveTimeline(state.floatValues?.profile), elapsed);
    text.textContent = dive.text;
    bar.value = dive.fraction;
    box.dataset.leg = dive.leg ?? "";
    box.dataset.overdue = String(dive.overdue);
  }
  store.subscribe(render);
  setInterval(() => render(store.state), 1000);
}
