// Event log: every serial line (rx/tx), ACK, command change and error the station reports, newest last.
// A page opened later starts with the event log so far (GET /api/v1/history, Store.loadHistory): those
// entries go in front of what the WebSocket brought meanwhile, marked as history.

import { clockTime, el } from "../format.js";

const MARK = { rx: "◀", tx: "▶", ack: "✔", error: "✖", info: "•" };

function item(entry) {
  return el(
    "li",
    { class: `log-${entry.kind}${entry.history ? " log-history" : ""}`, "data-kind": entry.kind, "data-history": entry.history ? "true" : null },
    el("time", { text: clockTime(entry.ts) }),
    el("span", { class: "mark", "aria-label": entry.kind, text: MARK[entry.kind] || "•" }),
    el("span", { class: "text", text: entry.text }),
  );
}

export function mountEventLog(store, root) {
  const list = root.querySelector("#log-list");
  let lastId = 0;
  let historyShown = false;

  store.subscribe((state) => {
    const pinned = list.scrollTop + list.clientHeight >= list.scrollHeight - 8;
    if (!historyShown && state.log.some((e) => e.history)) {
      historyShown = true;
      // History arrived in front of the live entries: draw the whole (bounded) log again, in order.
      list.replaceChildren(...state.log.map(item));
      lastId = Math.max(...state.log.map((e) => e.id));
    } else {
      const fresh = state.log.filter((entry) => entry.id > lastId);
      if (fresh.length === 0) return;
      for (const entry of fresh) {
        list.append(item(entry));
        lastId = entry.id;
      }
      // Keep the DOM as bounded as the store.
      while (list.children.length > state.log.length) list.firstElementChild.remove();
    }
    if (pinned) list.scrollTop = list.scrollHeight;
  });
}
