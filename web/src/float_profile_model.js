// The float profile as the dashboard shows it (docs/station-api.md "Float profile"): the float's
// profile beside the team's file, the warning GO gets when they differ, and the sensor offset with the
// adjusted bands the judges are told before deployment. Pure: no DOM, no fetch.

/** Rows for the Float panel: every field in the contract's order, grouped, the differing ones marked. */
export function profileRows(fields, floatFields, fileFields) {
  return fields.map((f) => {
    const onFloat = floatFields ? floatFields[f.name] : undefined;
    const inFile = fileFields ? fileFields[f.name] : undefined;
    return {
      name: f.name,
      group: f.group,
      unit: f.unit ?? "",
      valid: f.valid ?? "",
      float: onFloat,
      file: inFile,
      differs: floatFields != null && fileFields != null && !sameValue(onFloat, inFile),
    };
  });
}

function sameValue(a, b) {
  if (typeof a === "number" && typeof b === "number") return Math.fround(a) === Math.fround(b);
  return a === b;
}

/** A value as the panel prints it: numbers short (0.8, not 0.800000011920929), missing as "—". */
export function showValue(v) {
  if (v === undefined || v === null) return "—";
  if (typeof v === "number") return String(Number(v.toPrecision(7)));
  return String(v);
}

/** "float_length_m 0.6 on the float, 0.8 expected; …" (at most `max` fields, then a count). */
export function describeDifferences(differences, max = 6) {
  const shown = differences.slice(0, max).map((d) => `${d.name} ${showValue(d.float)} on the float, ${showValue(d.file)} expected`);
  const more = differences.length > max ? `; and ${differences.length - max} more` : "";
  return shown.join("; ") + more;
}

/**
 * What GO's dialog says about the profile (GET /api/v1/float's body), or null when there is nothing to
 * say: {warning, canForce}. canForce: the station will refuse GO unless force_profile is ticked.
 */
export function goProfileCheck(state) {
  if (!state || !state.expected) return null;
  if (state.matches === false) {
    const what = state.differences?.length ? describeDifferences(state.differences) : `hash ${state.float?.hash}`;
    return {
      warning: `The float's profile (${state.float?.hash}) is not the one the station expects (${state.expected.hash}): ${what}. ` +
        "Apply the team's file in the Float panel, or tick the box to fly the float as it is.",
      canForce: true,
    };
  }
  if (state.float && state.status_hash && state.status_hash !== state.float.hash) {
    return { warning: "The float's profile changed since it was last read; the station reads it again before GO.", canForce: true };
  }
  return null;
}

const round2 = (x) => Math.round(x * 100) / 100;

/**
 * The sensor offset and the bands in the sensor's own depth (MATE: the team tells the judge the offset
 * and the adjusted ranges before deployment). `fields`: a profile's fields; `rules`: the verdict's rules
 * (or the contract's MATE numbers); `bands`: the deep band both ways the manual states it.
 */
export function sensorBands(fields, rules) {
  if (!fields || typeof fields.float_length_m !== "number" || typeof fields.port_top_m !== "number") return null;
  const length = fields.float_length_m;
  const port = fields.port_top_m;
  const toBottom = length - port;
  const tol = rules.tolerance_m;
  const deep = rules.deep_target_bottom_m;
  const shallow = rules.shallow_target_top_m;
  const asWritten = rules.deep_band_as_written_m ?? [rules.deep_band_as_written_lo_m, rules.deep_band_as_written_hi_m];
  const band = (lo, hi, shift) => ({ lo: round2(lo), hi: round2(hi), sensorLo: round2(lo + shift), sensorHi: round2(hi + shift) });
  return {
    lengthM: length,
    portBelowTopM: port,
    portAboveBottomM: round2(toBottom),
    deepPlusMinus: band(deep - tol, deep + tol, -toBottom),
    deepAsWritten: band(asWritten[0], asWritten[1], -toBottom),
    shallow: band(shallow - tol, shallow + tol, port),
    judgedOn: rules.deep_band ?? "plus_minus",
  };
}

/** The judges' lines for a profile: its hash and length, the sensor offset, each band for the sensor. */
export function judgeProfileLines(profile, rules) {
  if (!profile || !profile.fields) return ["float profile not known (this station saw no GO before the mission)"];
  const b = sensorBands(profile.fields, rules);
  const forced = profile.forced ? " · flown with force_profile (it differed from the expected profile)" : "";
  if (!b) return [`profile ${profile.hash ?? "?"}${forced}`];
  const judged = b.judgedOn === "as_written" ? "the band as written" : "±";
  return [
    `profile ${profile.hash ?? "?"} · float ${showValue(b.lengthM)} m${forced}`,
    `Bar02 port ${showValue(b.portBelowTopM)} m below the top, ${showValue(b.portAboveBottomM)} m above the bottom`,
    `deep band for the sensor ${b.deepPlusMinus.sensorLo}–${b.deepPlusMinus.sensorHi} m (bottom ${b.deepPlusMinus.lo}–${b.deepPlusMinus.hi} m); ` +
      `as written ${b.deepAsWritten.lo}–${b.deepAsWritten.hi} m = sensor ${b.deepAsWritten.sensorLo}–${b.deepAsWritten.sensorHi} m; on ${judged}`,
    `shallow band for the sensor ${b.shallow.sensorLo}–${b.shallow.sensorHi} m (top ${b.shallow.lo}–${b.shallow.hi} m)`,
  ];
}

/** Apply's dialog text from POST /float/diff's answer. */
export function applyQuestion(diff) {
  if (diff.same) return `The float already has this profile (${diff.float_hash}). Keep it as the profile the station expects?`;
  const cmds = diff.commands.map((c) => `${c.command} ${Object.values(c.params).map(showValue).join(" ")}`);
  return `Apply the team's file to the float? ${diff.differences.length} field(s) differ; ${cmds.length} command(s): ${cmds.join("; ")}. ` +
    "Then CONFIG_GET checks the float's hash.";
}
