// The bridge tablet at sea: what the master opened (the app, each vessel's chart and its PDF, the latest
// briefing and departures) stays readable without a network. Reads go to the network first; a copy of
// each answer is kept with the time it was fetched, and served, so marked, only when the network fails.
// Nothing else is answered from here: writes and any other read fail as they would without this worker.
const CACHE = "safespeed-offline-v1";
const STORED_AT = "X-Safespeed-Stored-At";
const STORED_URL = "X-Safespeed-Stored-Url";
// The reads a master needs at sea, by path under /api/v1 (the query may differ: the latest is kept too).
const KEPT = [
  /^\/api\/v1\/me$/,
  /^\/api\/v1\/auth\/session$/,
  /^\/api\/v1\/vessels$/,
  /^\/api\/v1\/vessels\/[^/]+$/,
  /^\/api\/v1\/vessels\/[^/]+\/(chart|chart\.pdf|briefing|briefing\.pdf|routes|revisions)$/,
  /^\/api\/v1\/vessels\/[^/]+\/routes\/[^/]+$/,
  /^\/api\/v1\/vessels\/[^/]+\/routes\/[^/]+\/(departures|departures\.pdf|forecast)$/,
];

self.addEventListener("install", () => self.skipWaiting());
self.addEventListener("activate", (event) => event.waitUntil(self.clients.claim()));

// The page asks for the copies to go when its user logs out: the next user of the tablet sees none.
self.addEventListener("message", (event) => {
  if (event.data === "forget") event.waitUntil(caches.delete(CACHE));
});

self.addEventListener("fetch", (event) => {
  const request = event.request;
  if (request.method !== "GET") return;
  const url = new URL(request.url);
  if (url.origin !== self.location.origin) return;
  if (request.mode === "navigate") {
    event.respondWith(networkFirst(request, new URL("/", url).href));
  } else if (url.pathname.startsWith("/assets/")) {
    event.respondWith(cacheFirst(request));
  } else if (KEPT.some((path) => path.test(url.pathname))) {
    event.respondWith(networkFirst(request, url.origin + url.pathname));
  }
});

async function cacheFirst(request) {
  const cache = await caches.open(CACHE);
  const kept = await cache.match(request);
  if (kept) return kept;
  const answer = await fetch(request);
  if (answer.ok) await cache.put(request, answer.clone());
  return answer;
}

// `latest`: a second key for the same answer (the path without its query, or the app's page), served
// when the exact request was never kept: the last briefing fetched, whatever sea it was asked for.
async function networkFirst(request, latest) {
  const cache = await caches.open(CACHE);
  try {
    const answer = await fetch(request);
    if (answer.status === 401) await caches.delete(CACHE);
    else if (answer.status === 200) {
      const copy = await stamped(answer.clone(), request.url);
      await cache.put(request, copy.clone());
      await cache.put(latest, copy);
    }
    return answer;
  } catch (error) {
    const kept = (await cache.match(request)) || (await cache.match(latest));
    if (kept) return kept;
    throw error;
  }
}

async function stamped(answer, url) {
  const headers = new Headers(answer.headers);
  headers.set(STORED_AT, new Date().toISOString());
  headers.set(STORED_URL, url);
  return new Response(await answer.blob(), { status: answer.status, statusText: answer.statusText, headers });
}
