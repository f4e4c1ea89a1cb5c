// Starts loading the replayed session as the page opens, while the modules are still arriving
// (a classic script: it runs before the module graph is fetched). replay_page.js takes the promise.
"use strict";
{
  const id = new URLSearchParams(location.search).get("mission");
  if (id && /^\d+$/.test(id)) {
    window.replayPrefetch = fetch(`/api/v1/missions/${id}/replay`).then(async (r) => ({
      ok: r.ok,
      status: r.status,
      body: await r.json().catch(() => null),
    }));
  }
}
