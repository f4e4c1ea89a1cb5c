// Small display helpers shared by the views: units, times and DOM building.

/** The float's low-battery threshold (spec: BATT_THRESH, 12.0 V, red LED on the float). */
export const LOW_BATTERY_V = 12.0;

export function volts(mv) {
  return typeof mv === "number" && mv > 0 ? mv / 1000 : null;
}

export function clockTime(tsSeconds) {
  const d = new Date(tsSeconds * 1000);
  return d.toLocaleTimeString([], { hour12: false });
}

export function ageText(ms) {
  const s = Math.round(ms / 1000);
  if (s < 60) return `${s} s ago`;
  return `${Math.floor(s / 60)} min ${s % 60} s ago`;
}

export function fixed(value, digits) {
  return typeof value === "number" && Number.isFinite(value) ? value.toFixed(digits) : "—";
}

/** Creates an element: el("p", {class: "x", text: "y"}, child...). */
export function el(tag, attrs = {}, ...children) {
  const node = document.createElement(tag);
  for (const [key, value] of Object.entries(attrs)) {
    if (value === undefined || value === null || value === false) continue;
    if (key === "text") node.textContent = value;
    else if (key === "class") node.className = value;
    else if (key.startsWith("on")) node.addEventListener(key.slice(2), value);
    else node.setAttribute(key, value === true ? "" : value);
  }
  for (const child of children) if (child !== null && child !== undefined) node.append(child);
  return node;
}
