// The fit on a stored mission: "Fit float-sim" runs the station's fit (POST /fit/missions/{id}, or a
// DUMP_LOG CSV the operator picks), follows its progress, shows the report and the plot of measured
// vs refitted depth, and applies the proposed controller settings after a confirmation. The label
// names the scenario the embedded float-sim runs (serve --scenario).

import { controlToken } from "../api.js";

const API = "/api/v1";
const POLL_MS = 500;

async function call(method, path, body, contentType = "application/json") {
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

export function mountFitPanel(root, missionSelect) {
  const button = root.querySelector("#fit-run");
  const file = root.querySelector("#fit-file");
  const out = root.querySelector("#fit-output");
  const label = root.querySelector("#fit-scenario");
  let job = null;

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
      if (!window.confirm(`Send CASCADE_SET ${settings} to the float? (RAM only until ESPA reboots)`)) return;
      apply.disabled = true;
      try {
        const r = await call("POST", `/fit/jobs/${body.id}/apply`);
        apply.textContent = `Applied: ${r.applied.map((a) => `${a.name} ${a.ack}`).join(", ")}`;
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
    out.append(head, table, img, apply, scenario);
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

  button.addEventListener("click", () => {
    const id = missionSelect.value;
    if (!/^[0-9]+$/.test(id)) return show("Pick a stored mission first.", "error");
    start(() => call("POST", `/fit/missions/${encodeURIComponent(id)}`));
  });
  file.addEventListener("change", () => {
    const picked = file.files && file.files[0];
    if (!picked) return;
    const name = picked.name.replace(/\.[^.]*$/, "").replace(/[^A-Za-z0-9_.-]/g, "_").slice(0, 60) || "upload";
    start(async () => call("POST", `/fit/csv?name=${encodeURIComponent(name)}`, await picked.text(), "text/csv"));
    file.value = "";
  });
}
