// Bundle budget: JS + CSS + wasm of dist/ (the served app), gzip -9, in two sums.
// - initial: what the first page load fetches — the entry chunk and its static imports (Vite's
//   manifest, dist/.vite/manifest.json), their CSS, the service worker and the hot wasm module
//   (web/pkg); tests/e2e/lazy.spec.ts checks in the browser that the page fetches no other script
//   or wasm until the cold module is needed. Issue 12's goal is 330 KB: not met (433.5 KB after
//   the split, 460.3 KB after merging main at 23:3x; docs/performance.md "the lazy module";
//   385.9 KB after round 2 session 4's branch `size`: the Logs tab's parts, the plots, the Chinese
//   texts and the import preview's texts as chunks loaded on need, one sort instance, no
//   solver-thread code and no serde_json::Value for the project editor in the wasm;
//   docs/performance.md "Round 2 session 4: the first load"); 399.0 KB after merging main at
//   02:4x (the branches speed, solver and words: +11.4 KB of hot wasm; words typed the parsers'
//   English: serde's and roxmltree's texts as `serde.*`/`xml.*` messages, +8.8 KB), so the guard was
//   400 KB; 354.7 KB after round 2 session 5's branch `size` (no CSV/JSON writers nor report
//   summary in the hot module, header names matched with ASCII case folding, the catalogue's
//   Chinese with the i18n-zh chunk, the Project and Export tabs as chunks, one float parser;
//   docs/performance.md "Round 2 session 5: the first load"), so the guard is 355 KB.
//   341.7 KB after session 5 (LLVM's inline threshold 20); 328.7 KB in round 2 session 6
//   (docs/performance.md "Round 2 session 6: the first load under 330 KB"): no stable sort and no
//   B-tree in the hot module's run (-7.6 KB of wasm), the core worker loading the page's own run
//   chunk instead of an inlined second copy of the run's code and the glue (-3.3 KB), the Logs tab
//   as a chunk of its own (-1.9 KB), a rejection's params without a map type (-0.7 KB). The guard
//   is issue 12's goal, 330 KB.
//   The lazily loaded chunks of the app's own JS (view-logs-parts, plots, i18n-zh) count in total
//   only: a Chinese first load fetches i18n-zh (12.6 KB with the core's Chinese texts) too; the
//   Project and Export tabs (view-project, view-export) come when the tab is first shown.
// - total: every JS/CSS/wasm file, with the lazily loaded cold module (web/pkg-cold: report, JSON
//   export, design-axis readers, calibration check, import preview; cold.ts) and its chunks,
//   which the service worker precaches after the first visit. A guard against growth: 939.0 KB on
//   branch size, 962.2 KB after merging main at 02:4x; 931.0 KB after session 5's branch size,
//   892.3 KB with LLVM's inline threshold 20 (.cargo/config.toml), so 895 KB; 875.9 KB in
//   session 6, so 880 KB.
// History: round 2 took the single module from 275 KB to 445 KB gzip (limit 350 → 560 KB); round
// 2 session 2 to 607.3 KB (limit 612 KB, docs/performance.md "Wasm size"); round 2 session 3 614 KB
// for issue 12's typed errors (+5.6 KB). Round 2 session 3 (branch lazy, docs/performance.md "the
// lazy module"): the hot/cold split, initial and total guarded separately. Main's own history of
// the single-module limit (before the split was merged):
// Round 2 session 3 (branch `workers`): 612 → 620 KB for the run over two workers (issue 12's
// speed): the core's job codec (cycle jobs and the reader's accounting with every rejection reason,
// crate/src/pipeline/run/job_codec.rs), the split run (jobs.rs) and the steering on request
// (pipeline/steering_log.rs) add 10.5 KB gzip to the wasm, net of the per-cycle steering feed they
// replace (enableSteering, removed); web/src/jobs.ts and the engine's routing 1.5 KB of JS. The
// bundle was 607.3 KB before, 619.4 KB after (measured on the branch before merging the typed errors).
// Main at ddbb1c2 (typed errors + two workers): 625.0 KB; main at 5396f47 after merging `parse`
// (the reader hot path: ryu's float text, the fast line cutter): 639.3 KB, the wasm 528.2 → 542.4
// KB gzip (+14.3 KB, not accounted for in this file by that branch); main at 50a0c2c (typed
// mapping problems, the import preview's pickers): 640.8 KB. The limit is 642 KB so that main
// builds; measured by the `workers` branch, which adds 12.1 KB of it.
// Branch `msgs2` (issue 12: no English detail left in the project's, the profile's, the LandXML's and
// the time pattern's messages — typed ProjectInvalid, SyntaxError, CurveProblem, TimeFormatError and
// 26 en+zh templates): main's crate at 9003b9d 640.8 KB (wasm 543.9), this branch 644.3 KB (wasm
// 547.4, +3.5 KB gzip; the JS unchanged). The limit is 645 KB.
import { existsSync, readdirSync, readFileSync, statSync, writeFileSync } from 'node:fs';
import { join, relative } from 'node:path';
import { gzipSync } from 'node:zlib';

const dir = process.argv[2] ?? '../dist';
const LIMIT_INITIAL = 330 * 1000;
const LIMIT_TOTAL = 880 * 1000;

const files = [];
const walk = (d) => {
  for (const f of readdirSync(d)) {
    const p = join(d, f);
    if (statSync(p).isDirectory()) walk(p);
    else if (/\.(js|css|wasm)$/.test(f)) files.push(relative(dir, p));
  }
};
walk(dir);

// the static-import closure of the entry chunks
const manifestPath = join(dir, '.vite', 'manifest.json');
if (!existsSync(manifestPath)) {
  console.error(`${manifestPath} missing: build with build.manifest (vite.config.ts)`);
  process.exit(1);
}
const manifest = JSON.parse(readFileSync(manifestPath, 'utf8'));
const initial = new Set(['sw.js']);
const seen = new Set();
const visit = (key) => {
  if (seen.has(key) || !manifest[key]) return;
  seen.add(key);
  const c = manifest[key];
  initial.add(c.file);
  for (const css of c.css ?? []) initial.add(css);
  // the hot wasm is fetched at start; the cold one's URL is only a string until first need
  for (const a of c.assets ?? []) if (/\.wasm$/.test(a) && !/_cold_bg/.test(a)) initial.add(a);
  for (const k of c.imports ?? []) visit(k);
};
for (const [k, c] of Object.entries(manifest)) if (c.isEntry) visit(k);
// the hot module's glue is a dynamic import that the boot makes at once (core.ts loadCore)
for (const [k, c] of Object.entries(manifest)) if (/(^|\/)pkg\/shieldpose\.js$/.test(c.src ?? k)) visit(k);

let sumInitial = 0;
let sumTotal = 0;
const rows = [];
for (const f of files.sort()) {
  const g = gzipSync(readFileSync(join(dir, f)), { level: 9 }).length;
  const first = initial.has(f);
  sumTotal += g;
  if (first) sumInitial += g;
  rows.push(`${(g / 1000).toFixed(1).padStart(8)} KB  ${first ? 'initial' : 'lazy   '}  ${f}`);
}
console.log(rows.join('\n'));
// for tests/e2e/lazy.spec.ts: the files the first page load must fetch, and the others
writeFileSync(join(dir, '.vite', 'budget.json'), JSON.stringify({ initial: files.filter((f) => initial.has(f)), lazy: files.filter((f) => !initial.has(f)) }, null, 1));
console.log(`bundle initial (first page load: js+css+wasm, gzip): ${(sumInitial / 1000).toFixed(1)} KB of ${LIMIT_INITIAL / 1000} KB (issue 12's goal: 330 KB)`);
console.log(`bundle total (with the lazily loaded cold module): ${(sumTotal / 1000).toFixed(1)} KB of ${LIMIT_TOTAL / 1000} KB`);
let bad = false;
if (sumInitial > LIMIT_INITIAL) {
  console.error('bundle budget exceeded: initial');
  bad = true;
}
if (sumTotal > LIMIT_TOTAL) {
  console.error('bundle budget exceeded: total');
  bad = true;
}
if (bad) process.exit(1);
