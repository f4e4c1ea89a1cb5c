// Chart colours and the depth axis, shared by the live and mission charts. Colours come from the CSS
// custom properties so the high-contrast theme is defined in one place.

export function chartColors() {
  const css = getComputedStyle(document.documentElement);
  const v = (name, fallback) => css.getPropertyValue(name).trim() || fallback;
  return {
    text: v("--fg", "#000"),
    grid: v("--grid", "#999"),
    top: v("--series-top", "#0047ab"),
    bottom: v("--series-bottom", "#b00020"),
    profile2Top: v("--series-top-2", "#006d2c"),
    profile2Bottom: v("--series-bottom-2", "#7a3e00"),
    deepBand: v("--band-deep", "rgba(176,0,32,0.14)"),
    shallowBand: v("--band-shallow", "rgba(0,71,171,0.14)"),
    hold: v("--hold", "rgba(255,176,0,0.30)"),
    surface: v("--surface", "#00a3cc"),
  };
}

/** Depth grows downward, as the float sees the water column. */
export function timeAxis(colors, title, extra = {}) {
  return {
    type: "linear",
    title: { display: true, text: title, color: colors.text },
    ticks: { color: colors.text },
    grid: { color: colors.grid },
    ...extra,
  };
}

export function depthAxis(colors, extra = {}) {
  return {
    type: "linear",
    reverse: true,
    title: { display: true, text: "depth (m)", color: colors.text },
    ticks: { color: colors.text },
    grid: { color: colors.grid },
    ...extra,
  };
}
