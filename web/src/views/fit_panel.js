// The fit on a stored mission: "Fit float-sim" runs the station's fit (POST /fit/missions/{id}, or a
// DUMP_LOG CSV the operator picks), follows its progress, shows the report and the plot of measured
// vs refitted depth, and applies the proposed controller settings after a confirmation. The label
// names the scenario the embedded float-sim runs (serve --scenario).
//
// No cable: "Run fitting test plan" flies the plan (POST /fit/plan: PROFILE_SET, GO, download and the
// whole flash log over the radio); "Fetch flash log" brings a mission's log (LOG_FETCH, the 1-Hz
// samples the fit needs) with n / N progress; "Fit float-sim" fetches it first when the station does
// not hold it yet. The geometry fields left empty come from the float's profile (docs/fit.md).

import { controlToken } from "../api.js";

const API = "/api/v1";
const POLL_MS = 500;

async function call(method, path, body, contentType = "application/json") {
  /** @type {Record<string, string>} */
  const headers = {};
  const token = controlToken.get();
  if (token && method !== "GET") headers.Authorization = `Bearer ${token}`;
  if (body !== undefined) headers["Content-Type"] = contentType;
  const response = await fetch(API + path, { method, headers, body });
  const data = await response.json().catch(() => ({ detail: `HTTP ${response.status}` }));
  if (!response.ok) throw new Error(data.detail || `HTTP ${response.status}`);
  return data;
}

/** Rows of the report table: [name, "value ± sigma unit"], the neutral point and authority first. */
export function reportRows(report) {
  const order = ["neutral_u_1_5m", "neutral_u_0_4m", "neutral_u_2_0m", "kb_mps2", "drag_per_m"];
  const names = Object.keys(report.parameters);
  names.sort((a, b) => (order.indexOf(a) + 1 || 99) - (order.indexOf(b) + 1 || 99));
  return names.map((name) => {
    const { value, sigma, unit } = report.parameters[name];
    const digits = sigma > 0 ? Math.min(6, Math.max(2, 2 - Math.floor(Math.log10(sigma)))) : 4;
    return [name, `${value.toFixed(digits)} ± ${sigma.toFixed(digits)} ${unit}`.trim()];
  });
}

/** The geometry the operator entered, as the fit's body: empty fields are left out (the profile's). */
export function enteredGeometry(values) {
  const out = {};
  for (const [name, text] of Object.entries(values)) {
    const t = String(text ?? "").trim();
    if (t === "") continue;
    const v = Number(t);
    if (!Number.isFinite(v)) throw new Error(`${name}: "${t}" is not a number`);
    out[name] = v;
  }
  return out;
}

/** "rows / total" of a flash-log fetch (status.log_fetch or the POST's answer). */
export function fetchText(p) {
  if (!p) return "";
  const total = p.total_records ?? "?";
  const tries = p.attempts > 1 ? ` (attempt ${p.attempts}: resumed after a radio drop)` : "";
  return `${p.rows} / ${total} rows${tries}`;
}

/** The report's geometry lines: each input, where it came from, what it moves. */
export function geometryLines(geometry) {
  if (!geometry) return [];
  return Object.entries(geometry.inputs).map(([name, v]) => {
    const moves = geometry.affects[name]?.moves;
    const what = moves ? (moves.length ? `moves ${moves.join(", ")}` : "only the fit's start") : "";
    return `${name} ${v.value} ${v.unit} from ${v.source}${what ? `; ${what}` : ""}`;
  });
}

export function mountFitPanel(root, missionSelect, store) {
  const button = root.querySelector("#fit-run");
  const file = root.querySelector("#fit-file");
  const out = root.querySelector("#fit-output");
  const label = root.querySelector("#fit-scenario");
  const planButton = root.querySelector("#fit-plan");
  const fetchButton = root.querySelector("#fit-fetch");
  const inputs = [...root.querySelectorAll("#fit-geometry input")];
  let job = null;

  call("GET", "/float")
    .then((f) => {
      const fields = f.float?.fields ?? {};
      const from = { length_m: "float_length_m", diameter_m: "hull_diameter_m", syringe_ml: "syringe_ml" };
      for (const input of inputs) {
        const v = fields[from[input.name]];
        input.placeholder = v === undefined ? (input.name === "stroke_ml" ? "from syringe" : "default") : String(v);
      }
    })
    .catch(() => {});

  function geometry() {
    return enteredGeometry(Object.fromEntries(inputs.map((i) => [i.name, i.value])));
  }

  call("GET", "/status")
    .then((s) => {
      const scenario = s.simulator && s.simulator.scenario;
      label.textContent = s.simulator ? `float-sim runs: ${scenario || "default float"}` : "real ESPB";
    })
    .catch(() => {});

  function show(text, kind = "info") {
    out.hidden = false;
    out.replaceChildren();
    const p = document.createElement("p");
    p.className = kind === "error" ? "fit-error" : "fit-note";
    p.textContent = text;
    out.append(p);
  }

  function render(body) {
    out.replaceChildren();
    const head = document.createElement("p");
    head.textContent = `Fit of ${body.source}: residual RMS ${(body.report.residual_rms_m * 1000).toFixed(2)} mm over ${body.report.samples} samples`;
    const twin = document.createElement("p");
    twin.className = "fit-twin";
    const t = body.report.twin;
    if (t && t.rms_m == null && !t.error) twin.textContent = "The twin's flight does not overlap the measured trace";
    else if (t) twin.textContent = t.error ?? `Twin flying the mission's settings (dashed in the plot): RMS ${(t.rms_m * 100).toFixed(1)} cm, largest gap ${(t.max_m * 100).toFixed(1)} cm from the measured depth`;
    const geo = document.createElement("ul");
    geo.className = "fit-geometry-used";
    for (const line of geometryLines(body.report.geometry)) geo.append(Object.assign(document.createElement("li"), { textContent: line }));
    const table = document.createElement("table");
    table.className = "fit-table";
    for (const [name, text] of reportRows(body.report)) {
      const tr = table.insertRow();
      tr.insertCell().textContent = name;
      tr.insertCell().textContent = text;
    }
    const img = document.createElement("img");
    img.alt = "Measured vs refitted depth";
    img.className = "fit-plot";
    img.src = body.plot;
    const settings = body.report.controller.map((s) => `${s.name} ${s.value}`).join(", ");
    const apply = document.createElement("button");
    apply.type = "button";
    apply.id = "fit-apply";
    apply.textContent = "Apply controller settings";
    apply.title = settings;
    apply.addEventListener("click", async () => {
      if (!window.confirm(`Send CASCADE_SET ${settings} to the float? (stored in the float's profile; the station expects it from then on)`)) return;
      apply.disabled = true;
      try {
        const r = await call("POST", `/fit/jobs/${body.id}/apply`);
        apply.textContent = `Applied: ${r.applied.map((a) => `${a.name} ${a.ack}`).join(", ")}`;
        apply.title = r.note; // says whether the float stored them in its profile
        const note = document.createElement("p");
        note.className = r.persisted ? "fit-note" : "fit-error";
        note.id = "fit-apply-note";
        note.textContent = r.note;
        apply.after(note);
      } catch (err) {
        apply.disabled = false;
        apply.textContent = `Apply failed: ${err.message}`;
      }
    });
    const scenario = document.createElement("a");
    scenario.className = "button";
    scenario.download = `${body.scenario.name}.scenario.json`;
    scenario.href = URL.createObjectURL(new Blob([JSON.stringify(body.scenario, null, 1)], { type: "application/json" }));
    scenario.textContent = "Download float-sim scenario";
    out.append(head, ...(t ? [twin] : []), geo, table, img, apply, scenario);
  }

  async function follow(started) {
    job = started.id;
    while (job === started.id) {
      const body = await call("GET", `/fit/jobs/${started.id}`);
      if (body.state === "done") return render(body);
      if (body.state === "failed") return show(`Fit failed: ${body.error}`, "error");
      show(`Fitting: ${body.progress.plant_runs} / ${body.progress.max} plant runs…`);
      await new Promise((resolve) => setTimeout(resolve, POLL_MS));
    }
  }

  async function start(request) {
    button.disabled = true;
    show("Starting the fit…");
    try {
      await follow(await request());
    } catch (err) {
      show(err.message, "error");
    } finally {
      button.disabled = false;
    }
  }

  // A watch-only browser cannot start a fit (it needs command rights): disabled, saying who can.
  store?.subscribe((state) => {
    const watching = state.access?.control === "watch-only";
    root.classList.toggle("watch-only", watching);
    for (const c of [button, file, planButton, fetchButton]) {
      if (watching) c.disabled = true;
      else if (c.dataset.watchLocked) c.disabled = false;
      c.dataset.watchLocked = watching ? "1" : "";
      c.title = watching ? "watch only: ask the operator for the control token" : c === button ? "Fit float-sim's plant to this mission's log" : "";
    }
  });

  /** Shows status.log_fetch (or what else the float is doing) while `work` runs. */
  async function withProgress(work, what) {
    let running = true;
    const watch = (async () => {
      while (running) {
        const s = await call("GET", "/status").catch(() => null);
        if (running && s) {
          if (s.log_fetch) show(`Fetching the flash log over the radio: ${fetchText(s.log_fetch)}`);
          else if (s.download) show(`Downloading the mission: ${s.download.records} / ${s.download.total_records ?? "?"} records`);
          else if (s.command) show(`${what}: ${s.command.name} ${s.command.phase}…`);
        }
        await new Promise((resolve) => setTimeout(resolve, POLL_MS));
      }
    })();
    try {
      return await work();
    } finally {
      running = false;
      await watch;
    }
  }

  async function fetchLog(id) {
    const got = await withProgress(() => call("POST", `/missions/${encodeURIComponent(id)}/flash-log`), "Fetching");
    if (!got.complete) throw new Error(`The flash log came in part only (${fetchText(got)}); fetch again to resume.`);
    return got;
  }

  async function heldLog(id) {
    try {
      return await call("GET", `/missions/${encodeURIComponent(id)}/flash-log`);
    } catch {
      return null; // never fetched
    }
  }

  function missionId() {
    const id = missionSelect.value;
    if (!/^[0-9]+$/.test(id)) throw new Error("Pick a stored mission first.");
    return id;
  }

  button.addEventListener("click", async () => {
    let id;
    let body;
    try {
      id = missionId();
      body = JSON.stringify(geometry());
    } catch (err) {
      return show(err.message, "error");
    }
    start(async () => {
      const held = await heldLog(id);
      if (!held || !held.complete) await fetchLog(id);
      return call("POST", `/fit/missions/${encodeURIComponent(id)}`, body);
    });
  });

  fetchButton.addEventListener("click", async () => {
    let id;
    try {
      id = missionId();
    } catch (err) {
      return show(err.message, "error");
    }
    fetchButton.disabled = true;
    try {
      const got = await fetchLog(id);
      show(`Flash log of mission ${id}: ${fetchText(got)} held (1-Hz samples included).`);
    } catch (err) {
      show(err.message, "error");
    } finally {
      fetchButton.disabled = false;
    }
  });

  planButton.addEventListener("click", async () => {
    if (!window.confirm("Fly the fitting test plan now? The float dives (one profile, about 3 minutes), then the station downloads it and fetches its flash log over the radio.")) return;
    planButton.disabled = true;
    try {
      const r = await withProgress(() => call("POST", "/fit/plan"), "Fitting test plan");
      show(`Mission ${r.mission.id} stored with its flash log (${fetchText(r.flash_log)}). Next: ${r.next}`);
      missionSelect.value = String(r.mission.id);
    } catch (err) {
      show(err.message, "error");
    } finally {
      planButton.disabled = false;
    }
  });
  file.addEventListener("change", () => {
    const picked = file.files && file.files[0];
    if (!picked) return;
    const name = picked.name.replace(/\.[^.]*$/, "").replace(/[^A-Za-z0-9_.-]/g, "_").slice(0, 60) || "upload";
    let query;
    try {
      query = new URLSearchParams({ name, ...geometry() });
    } catch (err) {
      return show(err.message, "error");
    }
    start(async () => call("POST", `/fit/csv?${query}`, await picked.text(), "text/csv"));
    file.value = "";
  });
}
