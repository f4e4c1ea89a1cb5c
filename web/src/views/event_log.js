// Event log: every serial line (rx/tx), ACK, command change and error the station reports, newest last.

import { clockTime, el } from "../format.js";

const MARK = { rx: "◀", tx: "▶", ack: "✔", error: "✖", info: "•" };

export function mountEventLog(store, root) {
  const list = root.querySelector("#log-list");
  let lastId = 0;

  store.subscribe((state) => {
    const fresh = state.log.filter((entry) => entry.id > lastId);
    if (fresh.length === 0) return;
    const pinned = list.scrollTop + list.clientHeight >= list.scrollHeight - 8;
    for (const entry of fresh) {
      list.append(
        el(
          "li",
          { class: `log-${entry.kind}`, "data-kind": entry.kind },
          el("time", { text: clockTime(entry.ts) }),
          el("span", { class: "mark", "aria-label": entry.kind, text: MARK[entry.kind] || "•" }),
          el("span", { class: "text", text: entry.text }),
        ),
      );
      lastId = entry.id;
    }
    // Keep the DOM as bounded as the store.
    while (list.children.length > state.log.length) list.firstElementChild.remove();
    if (pinned) list.scrollTop = list.scrollHeight;
  });
}
