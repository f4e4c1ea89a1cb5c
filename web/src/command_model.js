// What the command panel shows, decided from the station's command table and the float's reported
// values: pure functions, unit-tested in the browser (tests/browser/test_web_logic.py).

import { goProfileCheck } from "./float_profile_model.js";
import { goSummary } from "./pre_go_checklist.js";

/** Panel sections in order; a command's section is its `group` in the table (contract/float_contract.json). */
export const GROUPS = ["Mission", "Tuning", "Bench", "Maintenance"];

/** The commands kept at the top of the panel, always in view. */
export const PRIMARY = ["GO", "LISTENING", "STOP"];

/** The table's commands by section, in table order, without the primary ones. */
export function groupCommands(commands) {
  const sections = GROUPS.map((group) => ({ group, commands: [] }));
  const other = { group: "Other", commands: [] }; // a table newer than this dashboard
  for (const command of commands) {
    if (PRIMARY.includes(command.name)) continue;
    (sections.find((s) => s.group === command.group) ?? other).commands.push(command);
  }
  return [...sections, other].filter((s) => s.commands.length > 0);
}

const UNSENT_DATA = new Set(["CONNECTED_W_DATA", "FLOAT_IDLE_W_DATA"]);

/** True when the float reports data not yet downloaded (ESPB's state or the float's idle line). */
export function hasUnsentData(state) {
  return UNSENT_DATA.has(state.bridge?.state) || (state.bridge == null && UNSENT_DATA.has(state.floatIdle));
}

/** The confirmation a command needs before it is sent, or null: {text, warning}. The text is the table's
 * `confirm`; GO additionally warns while the float holds data not yet downloaded. */
export function confirmationFor(command, state) {
  if (!command.confirm) return null;
  const warnings = [];
  let canForce = false;
  if (command.name === "GO" && hasUnsentData(state)) {
    warnings.push(
      "The float still holds data that was not downloaded (" +
        (state.bridge?.state ?? state.floatIdle) +
        "). Download it first with LISTENING; GO now adds the new mission to the same log.",
    );
  }
  if (command.name === "GO") {
    // The station refuses GO while the float's profile is not the expected one, unless forced.
    const profile = goProfileCheck(state.floatProfile);
    if (profile) {
      warnings.push(profile.warning);
      canForce = profile.canForce;
    }
  }
  // GO's dialog names what flies: the company number every packet carries, and the float's profile.
  const text = command.name === "GO" ? `GO: ${command.confirm}. ${goSummary(state.floatProfile)}` : `${command.name}: ${command.confirm}.`;
  return { text, warning: warnings.join(" ") || null, canForce };
}

// Where the float reports a command's current values: PROFILE_GET's {"type":"profile",...} packet
// names them like PROFILE_SET's parameters, plus the surface offset and the company number.
const FROM_PROFILE = {
  PROFILE_SET: (p) => p,
  SURFACE_OFFSET: (p) => ({ m: p.surface_offset_m }),
  COMPANY_SET: (p) => ({ company: p.company_number }),
};

/** The values to pre-fill a command's fields with: {param: {value, source}}. The float's reported
 * values first (PROFILE_GET, CASCADE_GET), else what this browser last sent and the float accepted. */
export function prefill(command, floatValues, lastSent) {
  const out = {};
  const fromFloat = floatValues.profile && FROM_PROFILE[command.name] ? FROM_PROFILE[command.name](floatValues.profile) : {};
  for (const param of command.params) {
    const reported = fromFloat[param.name];
    if (reported !== undefined && reported !== null && reported !== "") {
      out[param.name] = { value: String(reported), source: "float" };
    } else if (lastSent?.[command.name]?.[param.name] !== undefined) {
      out[param.name] = { value: String(lastSent[command.name][param.name]), source: "last sent" };
    }
  }
  if (command.name === "CASCADE_SET" && floatValues.cascade) {
    const name = out.name?.value in floatValues.cascade ? out.name.value : Object.keys(floatValues.cascade)[0];
    if (name !== undefined) {
      out.name = { value: name, source: "float" };
      out.value = { value: String(floatValues.cascade[name][0]), source: "float" };
    }
  }
  return out;
}

/** The choices of a parameter shown as a select: the table's (CONTROLLER_SET name), or the cascade
 * parameters the float listed (CASCADE_SET name); null for a free field. Each {value, hint}. */
export function choicesFor(command, param, floatValues) {
  if (param.choices && param.choices.length) return param.choices.map((value) => ({ value, hint: "" }));
  if (command.name === "CASCADE_SET" && param.name === "name" && floatValues.cascade) {
    return Object.entries(floatValues.cascade).map(([value, [now, min, max]]) => ({
      value,
      hint: `${min}…${max}, now ${now}`,
    }));
  }
  return null;
}

/** The valid range of CASCADE_SET's value for the selected parameter (CASCADE_GET), else null. */
export function cascadeRange(floatValues, name) {
  const entry = floatValues.cascade?.[name];
  return entry ? { now: entry[0], min: entry[1], max: entry[2] } : null;
}

/** Merges a CASCADE_GET packet ({"type":"cascade_params","part":k,"params":{name:[v,min,max]}}). */
export function mergeCascade(current, packet) {
  const params = packet && typeof packet.params === "object" && packet.params ? packet.params : {};
  const out = { ...(current ?? {}) };
  for (const [name, entry] of Object.entries(params)) {
    if (Array.isArray(entry) && entry.length === 3 && entry.every((v) => typeof v === "number")) out[name] = entry;
  }
  return out;
}
