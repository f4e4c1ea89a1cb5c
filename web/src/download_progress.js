// A LISTENING download as the page shows it: n / N records, bytes and the ETA when the float announced
// its total (DATA_TOTAL), else the count so far with an indeterminate bar. Pure; unit-tested.

function kB(bytes) {
  return `${(bytes / 1024).toFixed(1)} kB`;
}

function eta(seconds) {
  if (seconds < 60) return `${Math.ceil(seconds)} s`;
  return `${Math.floor(seconds / 60)} min ${Math.round(seconds % 60)} s`;
}

/** {max, value, text} for a <progress> and its label; value null = indeterminate (no total known). */
export function downloadView(d) {
  const known = typeof d.total === "number";
  const parts = [];
  if (known) {
    parts.push(`${d.received} / ${d.total} records`);
    if (typeof d.totalBytes === "number") parts.push(`${kB(d.bytes)} / ${kB(d.totalBytes)}`);
    if (d.active && typeof d.etaS === "number") parts.push(d.etaS > 0 ? `ETA ${eta(d.etaS)}` : "almost done");
  } else {
    parts.push(`${d.received} records`);
    if (d.bytes) parts.push(kB(d.bytes));
  }
  const text = parts.join(" · ");
  if (known && typeof d.totalBytes === "number" && d.totalBytes > 0) {
    return { max: d.totalBytes, value: d.state === "stored" ? d.totalBytes : Math.min(d.bytes, d.totalBytes), text };
  }
  if (known) return { max: Math.max(d.total, 1), value: d.state === "stored" ? Math.max(d.total, 1) : d.received, text };
  const max = Math.max(d.received, 1);
  return { max, value: d.active ? null : d.state === "stored" ? max : d.received, text };
}
