// A whole run's CPU on the hot wasm module under Node, in-process (docs/performance.md "Round 2
// session 6"): `node web/scripts/run-cpu.mjs PKG DIR [reps]` runs one reader pipeline (emitJobs:
// both logs pushed in 1 MiB chunks, the jobs taken after each) and one solver pipeline fed those
// jobs, `reps` times (default 3), and prints each repetition's and the least CPU of each side
// (process.cpuUsage). PKG: a wasm-pack --target web directory (e.g. web/pkg); DIR holds
// project.json, ts.csv and incl.csv (e.g. /tmp/big from `shieldpose simulate`). A way to weigh a
// build option's size against the run's speed before a browser run (`make bench-web`).
import { readFileSync } from 'node:fs';
const [PKG, dir] = process.argv.slice(2); const reps = +(process.argv[4] ?? 3);
const { default: init, Pipeline } = await import(`${PKG}/shieldpose.js`);
await init({ module_or_path: readFileSync(`${PKG}/shieldpose_bg.wasm`) });
const project = readFileSync(`${dir}/project.json`, 'utf8');
const ts = readFileSync(`${dir}/ts.csv`), incl = readFileSync(`${dir}/incl.csv`);
const CH = 1 << 20;
const cpu = () => { const u = process.cpuUsage(); return (u.user + u.system) / 1000; };
let bestR = Infinity, bestS = Infinity;
for (let r = 0; r < reps; r++) {
  const rd = new Pipeline(project, 'ts.csv', 'incl.csv'); rd.emitJobs();
  const sv = new Pipeline(project, 'ts.csv', 'incl.csv');
  let t = cpu(); const jobs = [];
  for (let o = 0; o < ts.length; o += CH) rd.pushTotalStation(ts.subarray(o, o + CH));
  rd.endTotalStation();
  for (let o = 0; o < incl.length; o += CH) { rd.pushInclinometer(incl.subarray(o, o + CH)); jobs.push(rd.takeJobs()); }
  jobs.push(rd.finishJobs());
  const tr = cpu() - t; t = cpu();
  for (const j of jobs) sv.pushJobs(j);
  sv.finish(); const n = sv.cyclesSolved();
  const ts_ = cpu() - t;
  bestR = Math.min(bestR, tr); bestS = Math.min(bestS, ts_);
  console.log(`rep ${r}: reader ${tr.toFixed(0)} ms, solver ${ts_.toFixed(0)} ms, cycles ${n}`);
  rd.free(); sv.free();
}
console.log(`best: reader ${bestR.toFixed(0)} ms solver ${bestS.toFixed(0)} ms`);
