// The wire client: REST calls and the WebSocket event stream of the station (docs/station-api.md).
// Nothing else in the dashboard talks HTTP or parses JSON from the wire.

const API = "/api/v1";

/** A REST call that the station answered with an error status; `detail` is its human message. */
export class ApiError extends Error {
  constructor(status, detail) {
    super(detail);
    this.status = status;
    this.detail = detail;
  }
}

function detailOf(body, status) {
  if (body && typeof body.detail === "string") return body.detail;
  // FastAPI's own 422 body is a list of {loc, msg}; name the parameter in the message.
  if (body && Array.isArray(body.detail)) {
    return body.detail.map((d) => `${(d.loc || []).slice(-1)[0] ?? "?"}: ${d.msg}`).join("; ");
  }
  return `HTTP ${status}`;
}

async function request(method, path, body) {
  const init = { method, headers: {} };
  if (body !== undefined) {
    init.headers["Content-Type"] = "application/json";
    init.body = JSON.stringify(body);
  }
  let response;
  try {
    response = await fetch(API + path, init);
  } catch (err) {
    throw new ApiError(0, `station unreachable (${err.message})`);
  }
  const text = await response.text();
  let parsed = null;
  if (text) {
    try {
      parsed = JSON.parse(text);
    } catch {
      // Not the station's JSON (e.g. a proxy's HTML page): report the status, not the markup.
      parsed = { detail: `HTTP ${response.status} ${response.statusText}`.trim() };
    }
  }
  if (!response.ok) throw new ApiError(response.status, detailOf(parsed, response.status));
  return parsed;
}

export const api = {
  commands: () => request("GET", "/commands"),
  status: () => request("GET", "/status"),
  /** Sends a command; resolves with the acceptance result or rejects with ApiError (409, 422, 504...). */
  send: (name, params) =>
    request("POST", `/commands/${encodeURIComponent(name)}`, params ? { params } : undefined),
  missions: () => request("GET", "/missions"),
  mission: (id) => request("GET", `/missions/${encodeURIComponent(id)}`),
  missionCsvUrl: (id) => `${API}/missions/${encodeURIComponent(id)}.csv`,
};

/** Reconnect delays: start fast so a station restart is barely visible, cap so a dead one is not hammered. */
export const BACKOFF_FIRST_MS = 500;
export const BACKOFF_MAX_MS = 5000;
/** The station sends STATUS events every few seconds; this much silence means a dead connection. */
export const WATCHDOG_MS = 20000;

/**
 * The station's event stream. Calls onEvent(obj) for every message and onState(state, retryMs)
 * on each change of the connection: "connecting", "open", "reconnecting".
 */
export class EventStream {
  constructor({ onEvent, onState, url }) {
    this.onEvent = onEvent;
    this.onState = onState;
    const scheme = location.protocol === "https:" ? "wss:" : "ws:";
    this.url = url || `${scheme}//${location.host}${API}/ws`;
    this.delayMs = BACKOFF_FIRST_MS;
    this.socket = null;
    this.watchdog = null;
  }

  start() {
    this.onState("connecting", 0);
    this.open();
  }

  open() {
    const socket = new WebSocket(this.url);
    this.socket = socket;
    socket.onopen = () => {
      this.delayMs = BACKOFF_FIRST_MS;
      this.feedWatchdog(socket);
      this.onState("open", 0);
    };
    socket.onmessage = (msg) => {
      this.feedWatchdog(socket);
      let event;
      try {
        event = JSON.parse(msg.data);
      } catch {
        return; // not ours to show; the station only sends JSON objects
      }
      if (event && typeof event.type === "string") this.onEvent(event);
    };
    socket.onclose = () => this.lost(socket);
    socket.onerror = () => this.lost(socket);
  }

  feedWatchdog(socket) {
    clearTimeout(this.watchdog);
    // A half-open connection (laptop Wi-Fi dropped) never fires close by itself.
    this.watchdog = setTimeout(() => this.lost(socket), WATCHDOG_MS);
  }

  lost(socket) {
    if (this.socket !== socket) return; // already replaced
    this.socket = null;
    clearTimeout(this.watchdog);
    socket.onclose = socket.onerror = socket.onmessage = null;
    socket.close();
    const wait = this.delayMs;
    this.delayMs = Math.min(this.delayMs * 2, BACKOFF_MAX_MS);
    this.onState("reconnecting", wait);
    setTimeout(() => this.open(), wait);
  }
}
