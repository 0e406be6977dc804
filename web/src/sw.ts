/// <reference lib="webworker" />
export {};
// The service worker (vite-plugin-pwa injectManifest): precaches every asset of the build (the list
// is injected at build time as self.__WB_MANIFEST) and serves them offline, cache first; page
// navigations fall back to the cached index.html. Hand-written (no Workbox runtime): ~1 KB.
declare const self: ServiceWorkerGlobalScope & { __WB_MANIFEST: { url: string; revision: string | null }[] };

const MANIFEST = self.__WB_MANIFEST;
/** one cache per build: the revisions of all entries name it */
const CACHE = 'shieldpose-' + hash(MANIFEST.map((e) => `${e.url}@${e.revision ?? ''}`).join('|'));
/** each asset once (the injected list names includeAssets and the manifest's icons twice) */
const urls = [...new Set(MANIFEST.map((e) => new URL(e.url, self.registration.scope).href))];

function hash(s: string): string {
  let h = 2166136261;
  for (let i = 0; i < s.length; i++) h = Math.imul(h ^ s.charCodeAt(i), 16777619);
  return (h >>> 0).toString(36);
}

self.addEventListener('install', (e) => {
  e.waitUntil(caches.open(CACHE).then((c) => c.addAll(urls)).then(() => self.skipWaiting()));
});

self.addEventListener('activate', (e) => {
  e.waitUntil((async () => {
    for (const k of await caches.keys()) if (k.startsWith('shieldpose-') && k !== CACHE) await caches.delete(k);
    await self.clients.claim();
  })());
});

self.addEventListener('fetch', (e) => {
  const req = e.request;
  if (req.method !== 'GET' || new URL(req.url).origin !== self.location.origin) return;
  e.respondWith((async () => {
    const c = await caches.open(CACHE);
    const hit = await c.match(req, { ignoreSearch: true });
    if (hit) return hit;
    try {
      return await fetch(req);
    } catch (err) {
      // offline: a navigation gets the app's page
      if (req.mode === 'navigate') {
        const page = await c.match(new URL('index.html', self.registration.scope).href);
        if (page) return page;
      }
      throw err;
    }
  })());
});
