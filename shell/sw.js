// Bricklayer's service worker (registered by web/bricklayer-boot.js): after one visit the
// editor starts and works with no network, and a page never runs a mix of two versions.
//
// - The build writes sw-version.js beside this file: the site's version and the SHA-256 of
//   every file of the site (tools/lib/site_version.py). A new build changes it, and so the
//   browser installs a new worker.
// - Install fetches every listed file, checks it against its hash and keeps the set in the
//   cache 'bricklayer-site-<version>'. A file that does not match (the site was being rebuilt)
//   fails the install: the old version stays, whole, and the next visit tries again.
// - A page is started from one source and keeps it for its whole life: the cache of this
//   version, or the network when the server has a newer version than this worker (so a reload
//   after a rebuild shows the new build at once, while the new worker installs). Which source
//   each open page has is kept in the cache 'bricklayer-clients', so that a newer worker (which
//   takes over at once: skipWaiting) still answers an older page from that page's own cache,
//   and deletes an old cache only when no open page uses it.
// - Files outside the list (another site's ?model=, anything the site does not ship) go to the
//   network as usual.
'use strict';
importScripts('sw-version.js');

const SITE = self.BL_SITE;
const CACHE = 'bricklayer-site-' + SITE.version;
const CLIENTS = 'bricklayer-clients';
const CHECK_MS = 3000;  // how long a start waits for the server before it uses the cache
const scope = new URL(self.registration.scope);

// The site-relative path of a URL of this site ('' for the scope itself), or null.
function sitePath(url) {
  const u = new URL(url);
  if (u.origin !== scope.origin || !u.pathname.startsWith(scope.pathname)) return null;
  try { return decodeURIComponent(u.pathname.slice(scope.pathname.length)); } catch (e) { return null; }
}
const isPage = (path) => /\.html$/.test(path) && path in SITE.files;

async function sha256(bytes) {
  const digest = new Uint8Array(await crypto.subtle.digest('SHA-256', bytes));
  return Array.from(digest, (b) => b.toString(16).padStart(2, '0')).join('');
}

// fetch() that gives up after CHECK_MS; null on any failure (offline, refused, timed out).
async function fetchQuickly(request, init) {
  const abort = new AbortController();
  const timer = setTimeout(() => abort.abort(), CHECK_MS);
  try {
    return await fetch(request, { ...init, signal: abort.signal });
  } catch (e) {
    return null;
  } finally {
    clearTimeout(timer);
  }
}

self.addEventListener('install', (event) => {
  event.waitUntil((async () => {
    await caches.delete(CACHE);  // what a failed install of this version may have left
    const cache = await caches.open(CACHE);
    await Promise.all(Object.entries(SITE.files).map(async ([path, hash]) => {
      const url = new URL(path, scope);
      const response = await fetch(url, { cache: 'no-cache' });
      if (!response.ok) throw new Error(`${path}: HTTP ${response.status}`);
      const bytes = await response.arrayBuffer();
      if (await sha256(bytes) !== hash) throw new Error(`${path} is not the file of version ${SITE.version} (was the site rebuilt meanwhile?)`);
      // A plain copy (the server's headers, CSP included), never a redirected response.
      await cache.put(url, new Response(bytes, { status: 200, headers: response.headers }));
    }));
    await self.skipWaiting();
  })().catch(async (e) => {
    await caches.delete(CACHE);
    throw e;
  }));
});

// ---- which source each open page was started from: a cache name, or 'network' ----
const sources = new Map();
const sourceKey = (id) => new URL(`__bricklayer/client/${encodeURIComponent(id)}`, scope).href;
async function remember(clientId, source) {
  if (!clientId) return;
  sources.set(clientId, source);
  const store = await caches.open(CLIENTS);
  await store.put(sourceKey(clientId), new Response(JSON.stringify({ source, time: Date.now() })));
}
async function sourceOf(clientId) {
  if (!clientId) return CACHE;
  if (sources.has(clientId)) return sources.get(clientId);
  const hit = await caches.match(sourceKey(clientId), { cacheName: CLIENTS });
  const source = hit ? (await hit.json()).source : CACHE;  // a page this worker never saw start
  sources.set(clientId, source);
  return source;
}

// Forgets the pages that are closed and deletes the caches no open page uses (but this
// version's). A page that is still starting is not among the clients yet: entries younger than
// START_MS stay.
const START_MS = 10000;
async function prune() {
  // Only the newest worker deletes. An older one, replaced or with a newer one installing, does
  // not know the newer version's cache, which no page has started from yet: its prune (a late
  // one, from the timer below) would delete the cache the newer worker has just filled.
  const me = self.serviceWorker;
  if ((me && me.state === 'redundant') || self.registration.installing || self.registration.waiting) return;
  const open = new Set((await self.clients.matchAll({ includeUncontrolled: true, type: 'all' })).map((c) => c.id));
  const store = await caches.open(CLIENTS);
  const inUse = new Set([CACHE]);
  let young = false;  // kept only because it may still be starting: look again once it is not
  for (const request of await store.keys()) {
    const id = decodeURIComponent(request.url.slice(request.url.lastIndexOf('/') + 1));
    const entry = await (await store.match(request)).json().catch(() => null);
    if (entry && (open.has(id) || Date.now() - entry.time < START_MS)) {
      inUse.add(entry.source);
      young = young || !open.has(id);
    } else {
      await store.delete(request);
      sources.delete(id);
    }
  }
  for (const name of await caches.keys()) {
    if (name.startsWith('bricklayer-site-') && !inUse.has(name)) await caches.delete(name);
  }
  // A page closed within START_MS of its start would keep its cache until the next page starts;
  // the browser keeps an idle worker alive for a while, long enough for this (best effort).
  if (young && !pruneAgain) pruneAgain = setTimeout(() => { pruneAgain = 0; prune(); }, START_MS + 500);
}
let pruneAgain = 0;

self.addEventListener('activate', (event) => event.waitUntil(prune()));

// The version the server has now (its sw-version.js), or null when it cannot be reached.
async function serverVersion() {
  const response = await fetchQuickly(new URL('sw-version.js', scope), { cache: 'no-store' });
  if (!response || !response.ok) return null;
  const m = /"version":\s*"([0-9a-f]+)"/.exec(await response.text().catch(() => ''));
  return m ? m[1] : null;
}

// A page: from the network when the server has another version (and this worker is then
// replaced), else from this version's cache. Online, the page itself is the server's
// response when its bytes are this version's: its headers (the CSP, embed.html's
// frame-ancestors for its ?origins=) are then the server's for this very request. Offline, it
// is the cached copy with the headers the server sent at install.
async function startPage(event, path) {
  const [version, fresh] = await Promise.all([serverVersion(), fetchQuickly(event.request)]);
  if (version && version !== SITE.version) {
    await remember(event.resultingClientId, 'network');
    self.registration.update().catch(() => {});
    return fresh || fetch(event.request);
  }
  await remember(event.resultingClientId, CACHE);
  event.waitUntil(prune());
  if (fresh && fresh.status === 200) {
    const bytes = await fresh.arrayBuffer();
    if (await sha256(bytes) === SITE.files[path]) return new Response(bytes, { status: 200, headers: fresh.headers });
  }
  const cached = await caches.match(new URL(path, scope).href, { cacheName: CACHE });
  return cached || fetch(event.request);
}

// Any other file of the site: from the cache its page was started from, else the network.
async function answer(event, path) {
  const source = await sourceOf(event.clientId);
  if (source !== 'network') {
    const hit = await caches.match(new URL(path, scope).href, { cacheName: source });
    if (hit) return hit;
  }
  return fetch(event.request);
}

self.addEventListener('fetch', (event) => {
  const request = event.request;
  if (request.method !== 'GET') return;
  const path = sitePath(request.url);
  if (path === null) return;  // another site: the browser's own way
  if (request.mode === 'navigate') {
    const page = path === '' ? 'index.html' : path;
    if (isPage(page)) event.respondWith(startPage(event, page));
    return;
  }
  if (new URL(request.url).search) return;  // the site's files have no query: not ours
  event.respondWith(answer(event, path));
});
