// The Float panel: the float's stored profile (CONFIG_GET) beside the team's file, differences
// highlighted; apply the file in one confirmed action, export the float's profile as a file, factory
// reset (confirmed), and the venue presets (they change the file, nothing is sent until Apply).

import { api } from "../api.js";
import { el } from "../format.js";
import { applyQuestion, profileRows, showValue } from "../float_profile_model.js";

export function mountFloatPanel(store, root, dialog) {
  const $ = (sel) => root.querySelector(sel);
  const table = $("#float-table tbody");
  const status = $("#float-status");
  let fields = [];
  let profileVersion = null; // the contract's float-profile version (GET /float/fields)
  let teamFile = null; // the team's file as loaded (an object), or the station's expected profile

  function say(text, tone = "info") {
    status.textContent = text;
    status.dataset.tone = tone;
  }

  function render() {
    const state = store.state.floatProfile;
    const floatFields = state?.float?.fields ?? null;
    const fileFields = teamFile?.fields ?? state?.expected?.fields ?? null;
    const rows = profileRows(fields, floatFields, fileFields);
    const differing = rows.filter((r) => r.differs).length;
    $("#float-hash").textContent = state?.float ? `${state.float.hash} (${state.float.source}${state.float.experiment ? ", experiment" : ""})` : "not read";
    $("#float-file-label").textContent = teamFile ? `team's file${teamFile.venue ? ` · ${teamFile.venue}` : ""}` : state?.expected ? "expected by the station" : "no file";
    $("#float-diff-count").textContent = floatFields && fileFields ? `${differing} field(s) differ` : "";
    table.replaceChildren(
      ...rows.map((r) =>
        el(
          "tr",
          { class: r.differs ? "differs" : "", "data-field": r.name, title: r.valid },
          el("td", { text: r.group }),
          el("th", { scope: "row", text: r.name }),
          el("td", { text: showValue(r.float) }),
          el("td", { text: showValue(r.file) }),
          el("td", { text: r.unit }),
        ),
      ),
    );
    $("#float-apply").disabled = !teamFile;
  }

  async function refresh(read) {
    try {
      store.set({ floatProfile: await api.floatProfile(read) });
      if (read) say("float profile read (CONFIG_GET)", "ok");
    } catch (err) {
      say(`could not read the float's profile: ${err.message}`, "bad");
    }
    render();
  }

  function ask(text) {
    return new Promise((resolve) => {
      dialog.querySelector("#float-confirm-text").textContent = text;
      dialog.returnValue = "";
      dialog.addEventListener("close", () => resolve(dialog.returnValue === "ok"), { once: true });
      dialog.showModal();
    });
  }

  $("#float-read").addEventListener("click", () => refresh(true));
  $("#float-file").addEventListener("change", async (e) => {
    const file = e.target.files?.[0];
    if (!file) return;
    try {
      teamFile = JSON.parse(await file.text());
      say(`loaded ${file.name}`, "ok");
    } catch (err) {
      teamFile = null;
      say(`${file.name} is not a JSON float-profile file: ${err.message}`, "bad");
    }
    render();
  });
  $("#float-venue-set").addEventListener("click", async () => {
    const base = teamFile ?? (store.state.floatProfile?.expected ? { format: "float-station/float-profile", version: profileVersion, fields: store.state.floatProfile.expected.fields } : null);
    if (!base) {
      say("load the team's file (or read the float) first", "bad");
      return;
    }
    const query = { venue: $("#float-venue").value };
    const temp = $("#float-venue-temp").value;
    if (query.venue === "fresh" && temp !== "") query.temperature_c = temp;
    try {
      teamFile = await api.floatVenue(base, query);
      say(`venue preset set in the team's file: ${teamFile.venue} (nothing sent; Apply sends it)`, "ok");
    } catch (err) {
      say(`venue preset refused: ${err.message}`, "bad");
    }
    render();
  });
  $("#float-apply").addEventListener("click", async () => {
    let diff;
    try {
      diff = await api.floatDiff(teamFile);
    } catch (err) {
      say(`not applied: ${err.message}`, "bad");
      return;
    }
    if (!(await ask(applyQuestion(diff)))) {
      say("apply cancelled: nothing sent", "info");
      return;
    }
    say("applying…", "busy");
    try {
      const r = await api.floatApply(teamFile);
      say(r.verified ? `applied and verified: hash ${r.hash}; the station expects it from now on` : `applied, but the float's hash is ${r.hash}, not the file's ${r.file_hash}`, r.verified ? "ok" : "bad");
    } catch (err) {
      say(`apply failed: ${err.message}`, "bad");
    }
    await refresh(false);
  });
  $("#float-reset").addEventListener("click", async () => {
    if (!(await ask("Factory reset: every field of the float's stored profile goes back to its default?"))) {
      say("reset cancelled: nothing sent", "info");
      return;
    }
    try {
      const r = await api.floatReset();
      say(`float profile reset to the defaults (hash ${r.float.hash})`, "ok");
    } catch (err) {
      say(`reset failed: ${err.message}`, "bad");
    }
    await refresh(false);
  });
  $("#float-export").href = api.floatExportUrl();

  api
    .floatFields()
    .then((body) => {
      fields = body.fields;
      profileVersion = body.version;
      render();
    })
    .catch((err) => say(`float profile fields not available: ${err.message}`, "bad"));
  refresh(false);
  store.onProfileChanged = () => refresh(false); // e.g. after a GO refused for its profile
  return { refresh };
}
