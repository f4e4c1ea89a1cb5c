// "Replay" beside the selected stored mission: opens the replay page in its own tab, so the live
// dashboard (and its connection) carries on untouched.

import { el } from "../format.js";

export function mountReplayLink(store, root) {
  const link = el("a", {
    class: "button",
    id: "replay-link",
    href: "#",
    target: "_blank",
    rel: "noopener",
    "aria-disabled": "true",
    text: "Replay ▶",
  });
  root.querySelector(".mission-head").append(link);
  link.addEventListener("click", (ev) => {
    if (link.getAttribute("aria-disabled") === "true") ev.preventDefault();
  });
  store.subscribe((state) => {
    const id = state.mission?.id;
    if (id === undefined || id === null) return;
    link.href = `replay/?mission=${encodeURIComponent(id)}`;
    link.removeAttribute("aria-disabled");
  });
}
