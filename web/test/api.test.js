// The wire client against a stand-in fetch: the request it makes, the errors it reports, the token.
import { afterEach, test } from "node:test";
import assert from "node:assert/strict";

const stored = new Map();
globalThis.sessionStorage = {
  getItem: (k) => stored.get(k) ?? null,
  setItem: (k, v) => stored.set(k, String(v)),
  removeItem: (k) => stored.delete(k),
};

const { ApiError, api, controlToken } = await import("../src/api.js");

let calls = [];
function answer(...responses) {
  calls = [];
  globalThis.fetch = async (url, init) => {
    calls.push({ url, init });
    const next = responses.length > 1 ? responses.shift() : responses[0];
    if (next instanceof Error) throw next;
    return next();
  };
}
const json = (status, body, headers = {}) => () =>
  new Response(JSON.stringify(body), { status, headers: { "Content-Type": "application/json", ...headers } });

afterEach(() => controlToken.forget());

test("send: POST /api/v1/commands/NAME with the params as JSON, the result as returned", async () => {
  answer(json(200, { command: "PROFILE_SET", ack: "PROFILE_RECVD", accepted: true }));
  const got = await api.send("PROFILE_SET", { deep_m: 2.5 });
  assert.equal(got.ack, "PROFILE_RECVD");
  assert.equal(calls[0].url, "/api/v1/commands/PROFILE_SET");
  assert.equal(calls[0].init.method, "POST");
  assert.deepEqual(JSON.parse(calls[0].init.body), { params: { deep_m: 2.5 } });
  assert.equal(calls[0].init.headers.Authorization, undefined);
});

test("a kept token goes with commands as a bearer header, never with a GET", async () => {
  controlToken.keep("s3cret-token");
  answer(json(200, {}));
  await api.send("STOP");
  assert.equal(calls[0].init.headers.Authorization, "Bearer s3cret-token");
  assert.equal(calls[0].init.body, undefined);
  await api.status();
  assert.equal(calls[1].init.headers.Authorization, undefined);
  controlToken.forget();
  assert.equal(controlToken.get(), null);
});

test("an error status rejects with ApiError carrying the station's detail", async () => {
  answer(json(409, { detail: "GO is executing" }));
  await assert.rejects(api.send("GO"), (e) => e instanceof ApiError && e.status === 409 && e.detail === "GO is executing");
  const why = "PROFILE_SET: parameter deep_m must be a number in [0, 3] m; got 99";
  answer(json(422, { detail: why, reason: "less_than_equal", field: "deep_m", valid: { min: 0, max: 3 } }));
  await assert.rejects(api.send("PROFILE_SET", { deep_m: 99 }), (e) =>
    e.detail === why && e.reason === "less_than_equal" && e.field === "deep_m" && e.valid.max === 3);
  answer(() => new Response("<html>proxy</html>", { status: 502, statusText: "Bad Gateway" }));
  await assert.rejects(api.missions(), { status: 502, detail: "HTTP 502 Bad Gateway" });
  answer(new TypeError("connection refused"));
  await assert.rejects(api.status(), { status: 0, detail: "station unreachable (connection refused)" });
});

test("a GET told 429 with Retry-After is asked again; a command is not", async () => {
  answer(json(429, { detail: "busy" }, { "Retry-After": "1" }), json(200, { missions: [] }));
  assert.deepEqual(await api.missions(), { missions: [] });
  assert.equal(calls.length, 2);
  answer(json(429, { detail: "too many" }, { "Retry-After": "1" }));
  await assert.rejects(api.send("STOP"), { status: 429 });
  assert.equal(calls.length, 1);
});

test("ids and names are URL-encoded", () => {
  assert.equal(api.missionCsvUrl("7/../x"), "/api/v1/missions/7%2F..%2Fx.csv");
});
