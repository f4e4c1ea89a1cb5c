// The wire client: REST calls and the WebSocket event stream of the station (docs/station-api.md).
// Nothing else in the dashboard talks HTTP or parses JSON from the wire.

const API = "/api/v1";

/**
 * A REST call that the station answered with an error status. Every error body is the station's
 * ErrorBody (docs/station-api.md, "Errors"): `detail` is its human message, `reason` a short code,
 * `field` and `valid` (min, max, choices, pattern) the input it is about, when it is about one.
 */
export class ApiError extends Error {
  constructor(status, detail, body = null) {
    super(detail);
    this.status = status;
    this.detail = detail;
    this.reason = body?.reason ?? null;
    this.field = body?.field ?? null;
    this.valid = body?.valid ?? null;
  }
}

function detailOf(body, status) {
  if (body && typeof body.detail === "string") return body.detail;
  return `HTTP ${status}`;
}

// The control token that lets this browser command a station served on the network (docs/station-api.md,
// "Access"). Kept in sessionStorage, not localStorage: it survives a reload of this tab (the deck
// laptop sleeps, the page is reloaded) but ends with the tab, so a judge's or teammate's laptop does
// not keep the power to command the float after the run, and a station restarted with a new token
// is met with a fresh prompt rather than a stale token in every tab.
const TOKEN_KEY = "float-station.control-token";
let memoryToken = null; // the same token for this page if sessionStorage is unavailable

export const controlToken = {
  get() {
    try {
      return sessionStorage.getItem(TOKEN_KEY) || null;
    } catch {
      return null; // storage disabled (private mode settings): commands still work from the station's computer
    }
  },
  /** Keep only a token the station has just accepted (see api.access). */
  keep(token) {
    try {
      sessionStorage.setItem(TOKEN_KEY, token);
    } catch {
      // not kept across reloads, but this page still has it
    }
    memoryToken = token;
  },
  forget() {
    try {
      sessionStorage.removeItem(TOKEN_KEY);
    } catch {
      // nothing kept
    }
    memoryToken = null;
  },
};

function currentToken() {
  return memoryToken ?? controlToken.get();
}

export async function request(method, path, body, token = method === "GET" ? null : currentToken()) {
  const init = { method, headers: {} };
  if (token) init.headers.Authorization = `Bearer ${token}`;
  if (body !== undefined) {
    init.headers["Content-Type"] = "application/json";
    init.body = JSON.stringify(body);
  }
  let response;
  for (let attempt = 0; ; attempt++) {
    try {
      response = await fetch(API + path, init);
    } catch (err) {
      throw new ApiError(0, `station unreachable (${err.message})`);
    }
    // A watching computer with too many requests at once is told to retry shortly (429, Retry-After:
    // 1); a GET changes nothing, so it is asked again a few times before the error is shown.
    const wait = Number(response.headers.get("Retry-After"));
    if (response.status !== 429 || method !== "GET" || attempt >= 3 || !(wait > 0 && wait <= 2)) break;
    await new Promise((resolve) => setTimeout(resolve, wait * 1000));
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
  if (!response.ok) throw new ApiError(response.status, detailOf(parsed, response.status), parsed);
  return parsed;
}

export const api = {
  commands: () => request("GET", "/commands"),
  status: () => request("GET", "/status"),
  /**
   * Whether this browser may command: {control: "local" | "token" | "watch-only", token_accepted,
   * token: "none" | "right" | "wrong", detail}. With `token`, asks as if commanding with it (to check
   * one before keeping it); without, uses the kept token.
   */
  access: (token) => request("GET", "/access", undefined, token ?? currentToken()),
  /** Sends a command; resolves with the acceptance result or rejects with ApiError (409, 422, 504...). */
  send: (name, params, query = "") =>
    request("POST", `/commands/${encodeURIComponent(name)}${query}`, params ? { params } : undefined),
  // The float profile (docs/station-api.md "Float profile"); `file` is the team's file as an object.
  // A GET never writes to ESPB: reading the float now (CONFIG_GET) is a POST with command rights.
  floatProfile: (read = false) => (read ? request("POST", "/float/read") : request("GET", "/float")),
  floatFields: () => request("GET", "/float/fields"),
  power: () => request("GET", "/float/power"),
  floatDiff: (file) => request("POST", "/float/diff", file),
  floatApply: (file) => request("POST", "/float/apply?confirm=true", file),
  floatReset: () => request("POST", "/float/reset?confirm=true"),
  floatVenue: (file, query) => request("POST", `/float/venue?${new URLSearchParams(query)}`, file),
  floatExportUrl: () => `${API}/float/export`,
  /** The event log so far (journal without chatter, and the station's notes), oldest first. */
  history: (limit = 300) => request("GET", `/history?limit=${limit}`),
  /** Switches the station's automatic download of a mission's data (journaled). */
  autoDownload: (enabled) => request("PUT", "/auto-download", { enabled }),
  /** The embedded float-sim's drill journal: {id, ts, client, command, ok, reply}, oldest first. */
  drills: () => request("GET", "/sim/drills?limit=500"),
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
  /** @param {{onEvent: (event: any) => void, onState: (state: string, retryMs?: number) => void, url?: string}} handlers */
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
