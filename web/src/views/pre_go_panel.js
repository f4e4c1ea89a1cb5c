// The pre-GO checklist above GO (pre_go_checklist.js decides; this draws it): each item ok / to do /
// waiting / to confirm, the company number field with Set (COMPANY_SET, then the float is read back),
// Read float (CONFIG_GET), and the automatic download's switch and what it is doing. It keeps the
// verdict in the store (`preGo`), which the command panel uses to hold GO while the company number is
// the placeholder.

import { api } from "../api.js";
import { hasUnsentData } from "../command_model.js";
import { el } from "../format.js";
import { preGoChecklist } from "../pre_go_checklist.js";

const MARK = { ok: "✔", bad: "✖", wait: "…", ask: "?", info: "•" };
const AUTO_TEXT = {
  idle: "on: a mission's data comes home by itself once the float is back",
  waiting: "on: waiting for the float to come back with data",
  downloading: "downloading the mission by itself…",
  done: "done",
  gave_up: "gave up",
  off: "off: download with LISTENING",
};

export function mountPreGoPanel(store, root) {
  const $ = (sel) => root.querySelector(sel);
  const list = $("#pre-go-items");
  const verdict = $("#pre-go-verdict");
  const companyInput = $("#company-input");
  const companySet = $("#company-set");
  const readButton = $("#pre-go-read");
  const autoSwitch = $("#auto-download-switch");
  const autoText = $("#auto-download-text");
  const asked = {};
  let working = false;

  function say(text, tone) {
    verdict.textContent = text;
    verdict.dataset.tone = tone;
  }

  function watching() {
    return store.state.access?.control === "watch-only";
  }

  // Until the float is idle again after a command of the panel's own (COMPANY_SET, CONFIG_GET).
  function idle() {
    return new Promise((resolve) => {
      const off = store.subscribe(() => {
        if (!store.commandBusy()) {
          queueMicrotask(() => off());
          resolve();
        }
      });
    });
  }

  async function read() {
    working = true;
    render(store.state);
    try {
      store.set({ floatProfile: await api.floatProfile(true) });
    } catch (err) {
      say(`could not read the float: ${err.message}`, "bad");
    } finally {
      working = false;
      render(store.state);
    }
  }

  async function setCompany(ev) {
    ev.preventDefault();
    const company = companyInput.value.trim();
    if (!/^[A-Za-z0-9_-]{1,15}$/.test(company)) {
      say("the company number is 1 to 15 characters A-Z a-z 0-9 _ - (e.g. EX42)", "bad");
      companyInput.focus();
      return;
    }
    working = true;
    render(store.state);
    try {
      await api.send("COMPANY_SET", { company });
      store.addLog("info", `company number set to ${company}`);
      await idle();
      store.set({ floatProfile: await api.floatProfile(true) }); // read back: the float's word, not ours
    } catch (err) {
      say(`COMPANY_SET not done: ${err.message}`, "bad");
    } finally {
      working = false;
      render(store.state);
    }
  }

  let drawn = "";
  function render(state) {
    const check = preGoChecklist({
      serial: state.serial,
      bridge: state.bridge,
      floatJob: state.floatJob,
      clockSync: state.clockSync,
      floatProfile: state.floatProfile,
      releases: state.releases,
      unsentData: hasUnsentData(state),
      asked,
    });
    const key = JSON.stringify([check.items, working, state.access?.control, state.autoDownload]);
    const preGo = { blocked: check.blocked, blockers: check.blockers, company: check.company };
    if (JSON.stringify(preGo) !== JSON.stringify(state.preGo)) {
      store.set({ preGo });
      return; // set() drew it again
    }
    if (key === drawn) return;
    drawn = key;
    list.replaceChildren(
      ...check.items.map((i) =>
        el(
          "li",
          { class: `check-${i.state}`, "data-item": i.id, "data-state": i.state },
          el("span", { class: "mark", "aria-hidden": "true", text: MARK[i.state] }),
          el("span", { class: "label", text: i.label }),
          el("span", { class: "detail", text: i.detail }),
          i.state === "ask" && (i.id === "deck" || i.id === "offset")
            ? el("button", { type: "button", class: "small", text: "Confirm", onclick: () => ((asked[i.id] = true), (drawn = ""), render(store.state)) })
            : null,
        ),
      ),
    );
    const watch = watching();
    if (check.blocked) say(`GO held: ${check.blockers.join("; ")}`, "bad");
    else if (check.items.some((i) => i.state === "bad")) say("GO allowed, but see the items marked ✖", "warn");
    else say("ready for GO", "ok");
    if (check.company && check.company !== companyInput.dataset.shown && document.activeElement !== companyInput) {
      companyInput.value = check.company;
      companyInput.dataset.shown = check.company;
    }
    for (const c of [companyInput, companySet, readButton, autoSwitch]) c.disabled = watch || working;
    const title = watch ? "watch only: ask the operator for the control token" : "";
    for (const c of [companySet, readButton, autoSwitch]) c.title = title;
    const auto = state.autoDownload;
    autoSwitch.checked = !!auto?.enabled;
    autoText.textContent = auto ? `${AUTO_TEXT[auto.state] ?? auto.state}${auto.detail && auto.state !== "idle" ? `: ${auto.detail}` : ""}` : "";
    autoText.dataset.state = auto?.state ?? "";
  }

  root.querySelector("#company-form").addEventListener("submit", setCompany);
  readButton.addEventListener("click", read);
  autoSwitch.addEventListener("change", async () => {
    try {
      store.set({ autoDownload: await api.autoDownload(autoSwitch.checked) });
    } catch (err) {
      say(`automatic download not switched: ${err.message}`, "bad");
      autoSwitch.checked = !!store.state.autoDownload?.enabled;
    }
  });

  // The station's clock sync as GET /status has it: the snapshot brings it, but a sync after the page
  // opened is only a log line, so an operator's page asks again now and then (a watcher's does not:
  // its requests are few by design, guard.py).
  async function refreshStatus() {
    if (store.state.access?.control !== "local" && store.state.access?.control !== "token") return;
    try {
      const s = await api.status();
      store.set({ clockSync: s.clock_sync ?? null, autoDownload: s.auto_download ?? store.state.autoDownload });
    } catch {
      // the status bar says when the station is unreachable
    }
  }
  setInterval(refreshStatus, 5000);
  store.subscribe(render); // the float's profile: the Float panel fetches it into the store
}
