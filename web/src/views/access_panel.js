// Who may command from this browser (GET /api/v1/access): the station's own computer, a browser that
// holds the control token, or watch only. Shows it above the command buttons, with a field for the
// token when entering one can help. A token is kept only after the station has accepted it.

import { ApiError, api, controlToken } from "../api.js";

const MODE_TEXT = {
  local: "Control: this computer — commands allowed",
  token: "Control: with the control token (kept for this tab)",
  "watch-only": "Watch only — commands are disabled",
};

export function mountAccessPanel(store, root) {
  const mode = root.querySelector("#access-mode");
  const detail = root.querySelector("#access-detail");
  const form = root.querySelector("#token-form");
  const input = root.querySelector("#control-token");
  const error = root.querySelector("#token-error");
  const forget = root.querySelector("#token-forget");

  function render({ access }) {
    const control = access?.control ?? "unknown";
    root.dataset.control = control;
    mode.textContent = MODE_TEXT[control] ?? "Control: checking…";
    if (control === "watch-only" && access.token_accepted) {
      detail.textContent =
        "You can watch everything here. To command from this computer, ask the operator for the control token and enter it below.";
    } else if (control === "watch-only") {
      // A LAN station started without a token: no token can help, and a viewer cannot restart it.
      detail.textContent =
        "You can watch everything here. This station takes commands only on its own computer: ask the operator " +
        "to send them, or to restart the station with a control token (--token or FLOAT_STATION_TOKEN) and give it to you.";
    } else {
      detail.textContent = "";
    }
    form.hidden = !(control === "watch-only" && access.token_accepted);
    forget.hidden = control !== "token";
  }

  function showError(text) {
    error.textContent = text;
    input.setAttribute("aria-invalid", text ? "true" : "false");
  }

  /** Asks the station again, with the kept token; a kept token it no longer accepts is dropped. */
  async function refresh() {
    let access;
    try {
      access = await api.access();
    } catch (err) {
      if (!store.state.access) mode.textContent = `Control: unknown (${err.message})`;
      return; // the WebSocket's reconnect asks again
    }
    if (access.token === "wrong") {
      controlToken.forget();
      showError("The kept control token is no longer accepted (the station may have restarted with a new one); enter it again.");
      access = await api.access().catch(() => access);
    } else if (access.control !== "watch-only") {
      showError("");
    }
    store.set({ access });
  }

  async function unlock(ev) {
    ev.preventDefault();
    const candidate = input.value.trim();
    if (!candidate) {
      showError("Enter the control token first.");
      input.focus();
      return;
    }
    let access;
    try {
      access = await api.access(candidate);
    } catch (err) {
      const why = err instanceof ApiError && err.status ? err.message : "station unreachable";
      showError(`Could not check the token: ${why}.`);
      return;
    }
    if (access.control === "token") {
      controlToken.keep(candidate);
      input.value = "";
      showError("");
      store.addLog("info", "control token accepted: commands enabled");
    } else {
      showError(
        access.token === "wrong"
          ? "Wrong control token: the station refused it. Still watch only."
          : `Token not used: ${access.detail}`,
      );
      input.select();
    }
    store.set({ access: access.control === "token" ? access : { ...access, token: "none" } });
  }

  form.addEventListener("submit", unlock);
  forget.addEventListener("click", async () => {
    controlToken.forget();
    showError("");
    store.addLog("info", "control token forgotten: watch only");
    await refresh();
  });
  // A command refused for access (401/403): the token changed or was never right; ask again.
  store.onAccessRefused = refresh;
  store.subscribe(render);
  return { refresh };
}
