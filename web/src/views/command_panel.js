// Command panel, built from the station's command table (GET /api/v1/commands): GO, LISTENING and STOP
// on top, the rest in the table's sections (Mission, Tuning, Bench, Maintenance), one form per command.
// Parameters are validated inputs with the station's ranges, or selects where the valid names are known
// (the table's choices, the cascade parameters CASCADE_GET listed); fields are pre-filled with the
// float's reported values (PROFILE_GET, CASCADE_GET) or what this browser last sent and the float
// accepted. The commands whose table entry asks for it (GO, BALANCE, CLEAR_SD, TRY_UPLOAD) are
// confirmed in a modal dialog first; GO's also warns while the float holds data not downloaded.
// One command at a time, as the float's command cycle demands; STOP is never disabled by a command in
// flight. A watch-only browser (another computer without the control token, see access_panel.js) has
// every button disabled.

import { ApiError, api } from "../api.js";
import { cascadeRange, choicesFor, confirmationFor, groupCommands, PRIMARY, prefill } from "../command_model.js";
import { el } from "../format.js";

const ALWAYS_AVAILABLE = new Set(["STOP"]);
const LAST_SENT_KEY = "float-station.last-sent";

function loadLastSent() {
  try {
    return JSON.parse(localStorage.getItem(LAST_SENT_KEY) || "{}") || {};
  } catch {
    return {};
  }
}

function keepLastSent(lastSent) {
  try {
    localStorage.setItem(LAST_SENT_KEY, JSON.stringify(lastSent));
  } catch {
    // storage disabled: pre-fill from the float's values only
  }
}

// How each failure status reads to someone on the deck (docs/station-api.md).
const FAILURE = {
  0: "station unreachable",
  401: "control token needed",
  403: "refused, this browser may only watch",
  404: "unknown command",
  409: "refused, another command is in flight",
  422: "invalid parameter",
  502: "ESPB error",
  503: "serial link down",
  504: "no ACK in time, not committed",
};

const INTEGER_KINDS = new Set(["i32", "u16", "u64"]);
// "text" parameters (COMPANY_SET): min/max bound the length; the float accepts these characters only.
const TEXT_CHARS = /^[A-Za-z0-9_-]*$/;

/** Checks one parameter value against the station's description; returns [value, error]. */
export function checkParam(param, raw) {
  const text = String(raw).trim();
  if (param.kind === "text") {
    const range = `${param.min} to ${param.max} characters A-Z a-z 0-9 _ -`;
    if (text.length < param.min || text.length > param.max) return [null, `${param.name} must be ${range}`];
    if (!TEXT_CHARS.test(text)) return [null, `${param.name} may contain only ${range.split(" characters ")[1]}`];
    return [text, null];
  }
  const range = `${param.min} to ${param.max}${param.unit ? " " + param.unit : ""}`;
  if (text === "") return [null, `${param.name} is required (${range})`];
  const value = Number(text);
  if (!Number.isFinite(value)) return [null, `${param.name} must be a number (${range})`];
  if (INTEGER_KINDS.has(param.kind) && !Number.isInteger(value))
    return [null, `${param.name} must be a whole number (${range})`];
  if (value < param.min || value > param.max) return [null, `${param.name} must be within ${range}`];
  return [value, null];
}

function confirmWith(dialog, name, { text, warning, canForce }) {
  return new Promise((resolve) => {
    dialog.querySelector("#confirm-text").textContent = text;
    const warn = dialog.querySelector("#confirm-warning");
    warn.textContent = warning ?? "";
    warn.hidden = !warning;
    // GO while the float's profile differs: the station refuses it unless this is ticked.
    const forceRow = dialog.querySelector("#confirm-force-row");
    if (forceRow) {
      forceRow.hidden = !canForce;
      forceRow.querySelector("input").checked = false;
    }
    dialog.dataset.command = name;
    dialog.querySelector("#confirm-ok").textContent = `Send ${name}`;
    dialog.returnValue = "";
    dialog.addEventListener("close", () => resolve(dialog.returnValue === "ok"), { once: true });
    dialog.showModal();
  });
}

export function mountCommandPanel(store, root) {
  const primary = root.querySelector("#primary-commands");
  const list = document.querySelector("#command-list"); // the setup and bench commands, further down
  const result = root.querySelector("#command-result");
  const dialog = document.querySelector("#confirm-dialog");
  const forms = new Map(); // name -> {form, inputs, error, command}
  const sending = new Set(); // commands whose REST call has not answered yet (STOP may join one)
  const lastSent = loadLastSent(); // {NAME: {param: value}} accepted by the float, from this browser

  function showResult(text, tone) {
    result.textContent = text;
    result.dataset.tone = tone;
  }

  // CASCADE_SET's value is checked against the selected parameter's own range (CASCADE_GET).
  function effectiveParam(command, param, entry) {
    if (command.name !== "CASCADE_SET" || param.name !== "value") return param;
    const name = entry.inputs.find(([p]) => p.name === "name")?.[1].value;
    const range = cascadeRange(store.state.floatValues, name);
    return range ? { ...param, min: range.min, max: range.max } : param;
  }

  async function submit(command, entry) {
    const params = {};
    for (const [param, input] of entry.inputs) {
      const [value, error] = checkParam(effectiveParam(command, param, entry), input.value);
      input.setAttribute("aria-invalid", error ? "true" : "false");
      if (error) {
        entry.error.textContent = error;
        input.focus();
        return;
      }
      params[param.name] = value;
    }
    entry.error.textContent = "";
    if (watchOnly(store.state)) {
      showResult(`${command.name} not sent: watch only (ask the operator for the control token)`, "bad");
      return;
    }
    const confirmation = confirmationFor(command, store.state);
    if (confirmation && !(await confirmWith(dialog, command.name, confirmation))) {
      showResult(`${command.name} cancelled`, "info");
      return;
    }
    const force = confirmation?.canForce && /** @type {HTMLInputElement | null} */ (dialog.querySelector("#confirm-force-profile"))?.checked;
    if (busy() && !ALWAYS_AVAILABLE.has(command.name)) {
      const other = store.state.command?.name ?? [...sending][0];
      showResult(`${command.name} refused: ${other} is still in flight`, "bad");
      return;
    }
    sending.add(command.name);
    render(store.state);
    showResult(`${command.name} sent, waiting for ACK…`, "busy");
    try {
      const reply = await api.send(command.name, command.params.length ? params : undefined, force ? "?force_profile=true" : "");
      const took = typeof reply.elapsed_ms === "number" ? ` (${reply.elapsed_ms} ms)` : "";
      if (command.params.length) {
        lastSent[command.name] = params;
        keepLastSent(lastSent);
        for (const [, input] of entry.inputs) delete input.dataset.dirty; // the float's values may follow
      }
      store.set({ lastResult: { command: command.name, ok: true, text: `${command.name}: ${reply.ack}${took}` } });
    } catch (err) {
      const status = err instanceof ApiError ? err.status : 0;
      const why = FAILURE[status] || `HTTP ${status}`;
      // The station's message usually names the command already.
      const text = err.message.startsWith(command.name) ? `${why}: ${err.message}` : `${command.name} ${why}: ${err.message}`;
      store.set({ lastResult: { command: command.name, ok: false, text } });
      // A command that reached ESPB and failed (502, 504) is already in the log from the station's
      // "command failed" event; refusals before sending are not.
      if (status !== 502 && status !== 504) store.addLog("error", text);
      // GO refused for the float's profile: the Float panel reads it again, and GO's dialog then offers the override.
      if (command.name === "GO" && status === 409 && store.onProfileChanged) store.onProfileChanged();
      // The station's token changed (restart) or this browser never had the right one: re-check access.
      if ((status === 401 || status === 403) && store.onAccessRefused) store.onAccessRefused();
    } finally {
      sending.delete(command.name);
      render(store.state);
    }
  }

  function build(command) {
    const entry = { command };
    const error = el("p", { class: "param-error", role: "alert", id: `error-${command.name}` });
    const inputs = [];
    const fields = command.params.map((param) => {
      const id = `param-${command.name}-${param.name}`;
      const isText = param.kind === "text";
      const choices = choicesFor(command, param, store.state.floatValues);
      const input = choices
        ? el(
            "select",
            { id, name: param.name, required: true, "aria-describedby": `${id}-range error-${command.name}` },
            ...choices.map((c) => el("option", { value: c.value, text: c.hint ? `${c.value} (${c.hint})` : c.value })),
          )
        : el("input", {
        id,
        name: param.name,
        type: isText ? "text" : "number",
        inputmode: isText ? undefined : INTEGER_KINDS.has(param.kind) ? "numeric" : "decimal",
        min: isText ? undefined : param.min,
        max: isText ? undefined : param.max,
        minlength: isText ? param.min : undefined,
        maxlength: isText ? param.max : undefined,
        step: isText ? undefined : INTEGER_KINDS.has(param.kind) ? "1" : "any",
        required: true,
        autocomplete: "off",
        "aria-describedby": `${id}-range error-${command.name}`,
      });
      input.addEventListener("input", () => (input.dataset.dirty = "1"));
      input.addEventListener("change", () => {
        input.dataset.dirty = "1";
        if (command.name === "CASCADE_SET" && param.name === "name") showCascadeValue(entry, input.value);
      });
      inputs.push([param, input]);
      const unit = param.unit ? ` ${param.unit}` : "";
      const range = choices
        ? `one of ${choices.map((c) => c.value).join(", ")}`
        : isText
          ? `${param.min}…${param.max} chars`
          : `${param.min}…${param.max}${unit}`;
      return el(
        "label",
        { class: "param", for: id },
        el("span", { class: "param-name", text: param.name }),
        input,
        el("span", { class: "param-range", id: `${id}-range`, text: range }),
        // Time sync takes this laptop's clock; typing milliseconds since 1970 by hand helps nobody.
        param.name === "unix_ms"
          ? el("button", { type: "button", class: "small", text: "now", onclick: () => (input.value = String(Date.now())) })
          : null,
      );
    });
    const button = el("button", {
      type: "submit",
      class: `command ${command.name === "STOP" ? "danger" : ""} ${command.name === "GO" ? "go" : ""} ${
        command.confirm && command.name !== "GO" ? "caution" : ""
      }`,
      "data-command": command.name,
      title: command.effect || "",
      text: command.name,
    });
    const form = el(
      "form",
      { class: `command-form ${command.params.length > 3 ? "many" : ""}`, "data-command": command.name, novalidate: true },
      el("div", { class: "command-head" }, button, el("p", { class: "effect", text: command.effect || "" })),
      fields.length ? el("div", { class: "params" }, ...fields) : null,
      error,
    );
    entry.form = form;
    entry.inputs = inputs;
    entry.error = error;
    form.addEventListener("submit", (ev) => {
      ev.preventDefault();
      submit(command, entry);
    });
    forms.set(command.name, entry);
    return form;
  }

  function busy() {
    return sending.size > 0 || store.commandBusy();
  }

  function watchOnly(state) {
    return state.access?.control === "watch-only";
  }

  // CASCADE_SET: the selected parameter's range and current value next to the value field.
  function showCascadeValue(entry, name) {
    const valueInput = entry.inputs.find(([p]) => p.name === "value")?.[1];
    const range = cascadeRange(store.state.floatValues, name);
    if (!valueInput || !range) return;
    valueInput.min = String(range.min);
    valueInput.max = String(range.max);
    valueInput.value = String(range.now);
    valueInput.dataset.source = "float";
    delete valueInput.dataset.dirty;
    const hint = entry.form.querySelector(`#${valueInput.id}-range`);
    if (hint) hint.textContent = `${range.min}…${range.max} (float: ${range.now})`;
  }

  // Fields take the float's reported values (or the last accepted ones) unless someone is typing.
  function applyPrefill(state) {
    for (const entry of forms.values()) {
      const values = prefill(entry.command, state.floatValues, lastSent);
      for (const [param, input] of entry.inputs) {
        const got = values[param.name];
        if (!got || input.dataset.dirty || document.activeElement === input) continue;
        if (input.tagName === "SELECT" && ![...input.options].some((o) => o.value === got.value)) continue;
        input.value = got.value;
        input.dataset.source = got.source;
        const hint = entry.form.querySelector(`#${input.id}-range`);
        if (hint) hint.dataset.source = got.source;
      }
      if (entry.command.name === "CASCADE_SET" && values.name) showCascadeValue(entry, values.name.value);
    }
  }

  let shown = null;
  let prefilledFrom = null;
  let cascadeNames = "";

  function render(state) {
    // The cascade parameter names became known (CASCADE_GET): CASCADE_SET's name becomes a select.
    const names = Object.keys(state.floatValues?.cascade ?? {}).join(",");
    if (names !== cascadeNames && forms.has("CASCADE_SET")) {
      cascadeNames = names;
      const old = forms.get("CASCADE_SET").form;
      old.replaceWith(build(forms.get("CASCADE_SET").command));
      prefilledFrom = null;
    }
    if (state.floatValues !== prefilledFrom) {
      prefilledFrom = state.floatValues;
      applyPrefill(state);
    }
    if (state.lastResult && state.lastResult !== shown) {
      shown = state.lastResult;
      showResult(shown.text, shown.ok ? "ok" : "bad");
    }
    const inFlight = busy();
    const watching = watchOnly(state);
    for (const [name, entry] of forms) {
      // GO waits for the pre-GO checklist's blockers (the placeholder company number, pre_go_panel.js).
      const held = name === "GO" && !!state.preGo?.blocked;
      const locked = watching || (inFlight && !ALWAYS_AVAILABLE.has(name)) || held;
      entry.form.classList.toggle("locked", locked);
      entry.form.dataset.held = held ? "true" : "";
      for (const control of entry.form.querySelectorAll("button, input, select")) {
        control.disabled = locked;
        control.title = watching
          ? "watch only: ask the operator for the control token"
          : held
            ? `held by the checklist: ${state.preGo.blockers.join("; ")}`
            : control.dataset.command
              ? entry.command.effect || ""
              : "";
      }
    }
    const who = state.command?.name ?? [...sending][0];
    root.classList.toggle("busy", inFlight);
    root.classList.toggle("watch-only", watching);
    list.classList.toggle("watch-only", watching);
    root.dataset.inFlight = inFlight ? who : "";
    if (watching) {
      root.querySelector("#command-heading").textContent = "Commands — watch only";
    } else if (state.floatJob && !state.command) {
      root.querySelector("#command-heading").textContent = "Commands — the float is homing, others wait for idle";
    } else if (inFlight && state.command) {
      const phase = state.command.phase === "awaiting_ack" ? "awaiting ACK" : "executing";
      root.querySelector("#command-heading").textContent = `Commands — ${who} ${phase}, others wait for idle`;
    } else {
      root.querySelector("#command-heading").textContent = "Commands";
    }
  }

  async function load() {
    try {
      const commands = await api.commands();
      store.set({ commands });
      primary.replaceChildren();
      list.replaceChildren();
      forms.clear();
      for (const name of PRIMARY) {
        const command = commands.find((c) => c.name === name);
        if (command) primary.append(build(command));
      }
      for (const { group, commands: members } of groupCommands(commands)) {
        const id = `group-${group.toLowerCase()}`;
        list.append(
          el(
            "section",
            { class: "command-group", "data-group": group, "aria-labelledby": id },
            el("h3", { id, text: group }),
            el("div", { class: "command-group-items" }, ...members.map(build)),
          ),
        );
      }
      prefilledFrom = null;
      render(store.state);
    } catch (err) {
      showResult(`could not load the command table: ${err.message}; retrying`, "bad");
      setTimeout(load, 2000);
    }
  }

  store.subscribe(render);
  load();
}
