// Replay timeline, pure (no DOM, no clock of its own): a stored session's events in time order, a
// position on it, play/pause at 1–50× and seeking. Every move returns what to apply to a fresh or the
// current dashboard state: {reset, events} (reset: start again from an empty state, then apply them).

export const MIN_SPEED = 1;
export const MAX_SPEED = 50;

export function clampSpeed(value) {
  const v = Number(value);
  if (!Number.isFinite(v)) return MIN_SPEED;
  return Math.min(MAX_SPEED, Math.max(MIN_SPEED, v));
}

/** "m:ss" of a number of seconds. */
export function clock(seconds) {
  const s = Math.max(0, Math.floor(seconds));
  return `${Math.floor(s / 60)}:${String(s % 60).padStart(2, "0")}`;
}

export class ReplayTimeline {
  /**
   * events: [{ts, ...}] (unix seconds); start/end: the session's span (GET /missions/{id}/replay).
   * @param {Array<any>} events
   * @param {{start?: number, end?: number}} [span]
   */
  constructor(events, { start, end } = {}) {
    this.events = events.filter((e) => Number.isFinite(e?.ts)).sort((a, b) => a.ts - b.ts);
    const first = this.events.length ? this.events[0].ts : 0;
    const last = this.events.length ? this.events[this.events.length - 1].ts : first;
    this.start = Math.min(Number.isFinite(start) ? start : first, first);
    this.end = Math.max(Number.isFinite(end) ? end : last, last);
    this.position = 0; // seconds since start
    this.cursor = 0; // events[0..cursor) are applied
    this.speed = MIN_SPEED;
    this.playing = false;
    this.lastMs = null;
  }

  get duration() {
    return this.end - this.start;
  }

  get ended() {
    return this.position >= this.duration;
  }

  /** Index of the first event later than absolute time t. */
  indexAfter(t) {
    let lo = 0;
    let hi = this.events.length;
    while (lo < hi) {
      const mid = (lo + hi) >> 1;
      if (this.events[mid].ts <= t) lo = mid + 1;
      else hi = mid;
    }
    return lo;
  }

  /** Moves to `seconds` since the start (clamped); forward applies what lies between, back starts over. */
  seek(seconds) {
    const target = Math.min(this.duration, Math.max(0, Number.isFinite(seconds) ? seconds : 0));
    const upTo = this.indexAfter(this.start + target);
    const reset = upTo < this.cursor || target < this.position;
    const from = reset ? 0 : this.cursor;
    this.position = target;
    this.cursor = upTo;
    return { reset, events: this.events.slice(from, upTo) };
  }

  play(nowMs) {
    const out = this.ended ? this.seek(0) : { reset: false, events: [] };
    this.playing = true;
    this.lastMs = nowMs;
    return out;
  }

  pause(nowMs) {
    const out = this.tick(nowMs);
    this.playing = false;
    return out;
  }

  setSpeed(value, nowMs) {
    const out = this.tick(nowMs); // the time so far at the old pace
    this.speed = clampSpeed(value);
    return out;
  }

  /** Advances by the wall time since the last call at the current speed; stops at the end. */
  tick(nowMs) {
    if (!this.playing) return { reset: false, events: [] };
    const dt = ((nowMs - (this.lastMs ?? nowMs)) / 1000) * this.speed;
    this.lastMs = nowMs;
    const out = this.seek(this.position + Math.max(0, dt));
    if (this.ended) this.playing = false;
    return out;
  }
}
