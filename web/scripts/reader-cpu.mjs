// The reader worker's CPU per phase on the wasm core under Node, in-process and warm
// (docs/performance.md "Round 2 session 5"): `node web/scripts/reader-cpu.mjs PKG DIR [reps]` runs
// the reader's side (emitJobs: both logs pushed in 1 MiB chunks, the jobs taken after each) `reps`
// times (default 5) on one instance and prints the first (cold) run's and the least (warm) CPU
// time of each phase: process.cpuUsage, so the other processes' load changes it less than wall
// time (it still counts V8's compiler and GC threads). PKG: a wasm-pack --target web directory
// (any build with emitJobs, e.g. web/pkg); DIR holds project.json, ts.csv and incl.csv.
// CHUNK=bytes changes the chunk size.
import { readFileSync } from 'node:fs';
const [PKG, dir] = process.argv.slice(2); const reps = +(process.argv[4] ?? 5);
const { default: init, Pipeline } = await import(`${PKG}/shieldpose.js`);
await init({ module_or_path: readFileSync(`${PKG}/shieldpose_bg.wasm`) });
const project = readFileSync(`${dir}/project.json`, 'utf8');
const ts = readFileSync(`${dir}/ts.csv`), incl = readFileSync(`${dir}/incl.csv`);
const CHUNK = +(process.env.CHUNK ?? (1 << 20));
const cpu = () => { const u = process.cpuUsage(); return (u.user + u.system) / 1000; };
const best = {};
const keep = (k, v) => { best[k] = Math.min(best[k] ?? Infinity, v); };
for (let r = 0; r < reps; r++) {
  const p = new Pipeline(project, 'ts.csv', 'incl.csv');
  p.emitJobs();
  let t = cpu(), t0 = t;
  for (let o = 0; o < ts.length; o += CHUNK) p.pushTotalStation(ts.subarray(o, o + CHUNK));
  keep('ts push', cpu() - t); t = cpu();
  p.endTotalStation();
  keep('endTs', cpu() - t); t = cpu();
  let jobs = p.takeJobs().length, tj = 0;
  for (let o = 0; o < incl.length; o += CHUNK) { p.pushInclinometer(incl.subarray(o, o + CHUNK)); const a = cpu(); jobs += p.takeJobs().length; tj += cpu() - a; }
  keep('incl push', cpu() - t - tj); keep('takeJobs', tj); t = cpu();
  jobs += p.finishJobs().length;
  keep('finishJobs', cpu() - t);
  keep('total', cpu() - t0);
  if (r === 0) console.log(`cold: ${Object.entries(best).map(([k, v]) => `${k} ${v.toFixed(1)}`).join(" | ")}`);
  p.free();
}
console.log('warm: ' + Object.entries(best).map(([k, v]) => `${k} ${v.toFixed(1)}`).join(' | '));
