import { defineConfig, type Plugin } from 'vite';
import { VitePWA } from 'vite-plugin-pwa';
import { viteSingleFile } from 'vite-plugin-singlefile';
import { fileURLToPath } from 'node:url';


// Content-Security-Policy of the served web app. The single-file build gets its own, with the
// hashes of its inline script and style (see singleFileCsp below).
const CSP_WEB = [
  "default-src 'self'",
  "script-src 'self' 'wasm-unsafe-eval'",
  "worker-src 'self' blob:",
  "style-src 'self'",
  "img-src 'self' data: blob:",
  "connect-src 'self'",
  "font-src 'self'",
  "manifest-src 'self'",
  "object-src 'none'",
  "base-uri 'none'",
  "form-action 'none'",
  "frame-src 'none'",
].join('; ');

/** The wasm-bindgen glue (of the hot module, web/pkg, and of the cold one, web/pkg-cold) falls back to `new URL('shieldpose_bg.wasm', import.meta.url)`; Vite
 * would bundle the wasm a second time for it (into the worker). The app always passes the
 * bytes, so the fallback is cut out. */
function noGlueWasmUrl(): Plugin {
  return {
    name: 'shieldpose-no-glue-wasm-url',
    enforce: 'pre',
    transform(code, id) {
      if (!id.includes('/pkg/shieldpose.js') && !id.includes('/pkg-cold/shieldpose_cold.js')) return null;
      const out = code.replace(/new URL\(['"]shieldpose(_cold)?_bg\.wasm['"],\s*import\.meta\.url\)/g, 'undefined');
      return out === code ? null : { code: out, map: null };
    },
  };
}

type ModuleInfoOf = (id: string) => { importedIds: readonly string[] } | null;
let closure: Set<string> | null = null;
/** worker.ts and the modules it imports statically (Rollup's module ids). */
function workerClosure(info: ModuleInfoOf): Set<string> {
  if (closure) return closure;
  const root = fileURLToPath(new URL('./src/worker.ts', import.meta.url));
  const seen = new Set<string>();
  const visit = (id: string) => {
    if (seen.has(id)) return;
    const m = info(id);
    if (!m) return;
    seen.add(id);
    m.importedIds.forEach(visit);
  };
  visit(root);
  if (seen.size > 0) closure = seen;
  return seen;
}

function csp(single: boolean): Plugin {
  return {
    name: 'shieldpose-csp',
    transformIndexHtml: {
      order: 'post',
      handler(html, ctx) {
        if (ctx.server) return html.replace(/\s*<meta http-equiv="Content-Security-Policy"[^>]*>/, '');
        if (single) return html; // filled in after inlining (scripts/singlefile-csp.mjs)
        return html.replace('__CSP__', CSP_WEB);
      },
    },
  };
}

export default defineConfig(({ mode }) => {
  const single = mode === 'singlefile';
  const mock = mode === 'mock';
  return {
    root: fileURLToPath(new URL('.', import.meta.url)),
    base: './',
    publicDir: single ? false : '../static',
    resolve: mock ? { alias: [{ find: /^.*\/pkg\/shieldpose\.js$/, replacement: fileURLToPath(new URL('./test/mock/shieldpose.ts', import.meta.url)) }] } : {},
    server: { fs: { allow: ['..', '../../shared'] } },
    plugins: [
      noGlueWasmUrl(),
      csp(single),
      ...(single
        ? [viteSingleFile({ removeViteModuleLoader: true })]
        : [
            VitePWA({
              injectRegister: false,
              registerType: 'autoUpdate',
              // a hand-written service worker (src/sw.ts, ~1 KB) with the precache list injected:
              // no Workbox runtime in the bundle (it was 5.2 KB gzip of the budget)
              strategies: 'injectManifest',
              srcDir: 'src',
              filename: 'sw.ts',
              manifestFilename: 'manifest.webmanifest',
              includeAssets: ['icons/*', 'example/*'],
              injectManifest: {
                // every chunk, the cold module's too (cold.ts: loaded on first need, offline after the first visit)
                globPatterns: ['**/*.{js,css,html,wasm,svg,png,webmanifest,json,csv,xml,spax}'],
                globIgnores: ['shieldpose-offline.html', 'sw.js'],
                maximumFileSizeToCacheInBytes: 8 * 1024 * 1024,
              },
              manifest: {
                name: 'ShieldPose',
                short_name: 'ShieldPose',
                description: 'TBM shield attitude from prisms and an inclinometer, offline.',
                start_url: './',
                scope: './',
                display: 'standalone',
                orientation: 'any',
                background_color: '#f1f5f9',
                theme_color: '#0b2e4f',
                icons: [
                  { src: 'icons/icon-192.png', sizes: '192x192', type: 'image/png' },
                  { src: 'icons/icon-512.png', sizes: '512x512', type: 'image/png' },
                  { src: 'icons/icon-maskable-512.png', sizes: '512x512', type: 'image/png', purpose: 'maskable' },
                  { src: 'icons/icon.svg', sizes: 'any', type: 'image/svg+xml' },
                ],
              },
            }),
          ]),
    ],
    // classic (iife) worker: a module worker from a blob: URL does not load on file:// pages
    worker: { format: 'iife', plugins: () => [noGlueWasmUrl()] },
    build: {
      outDir: single ? '../dist-single' : '../dist',
      emptyOutDir: true,
      target: 'es2022',
      assetsInlineLimit: single ? 100_000_000 : 0,
      chunkSizeWarningLimit: 2000,
      reportCompressedSize: false,
      // which files the first page load fetches (scripts/budget.mjs: initial vs total)
      manifest: !single,
      // The core worker (worker.ts) and every module it imports in one chunk, which the page
      // imports and the workers load as their module (engine.ts coreWorker): one copy of the run's
      // code and of the wasm glue in the first load. The chunk imports no other chunk (the
      // closure of its static imports is in it), so a worker never runs the page's code.
      rollupOptions: single ? {} : { output: { manualChunks: (id, { getModuleInfo }) => (workerClosure(getModuleInfo).has(id) ? 'run' : undefined) } },
    },
    test: {
      include: ['test/**/*.test.ts'],
      environment: 'node',
      // Tests run whole drives through the real wasm (1–2 s each on a quiet machine); on a loaded
      // CI machine the default 5 s failed a correct change. No test asserts a time.
      testTimeout: 60_000,
    },
  };
});


