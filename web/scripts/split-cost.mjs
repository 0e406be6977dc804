// The CPU work of the app's run parts on the wasm core under Node, for `perf stat -e
// instructions:u` (docs/performance.md "two workers"): `node web/scripts/split-cost.mjs MODE DIR`
// with MODE `one` (one pipeline reads and solves, the steering kept for on request like the
// app: keepSteering), `encode` (the reader's side only: reads both logs and encodes the cycle
// jobs, written to DIR/jobs.bin) and `solve` (the solver's side only: the jobs of DIR/jobs.bin,
// keepSteering). Prints the cycles solved and the ms of the part. (The per-cycle steering feed
// the app used before, `enableSteering`, is gone from the wasm; its cost is in
// docs/performance.md.)
import { readFileSync, writeFileSync } from 'node:fs';
import init, { Pipeline } from '../pkg/shieldpose.js';

const [mode, dir] = process.argv.slice(2);
await init({ module_or_path: readFileSync(new URL('../pkg/shieldpose_bg.wasm', import.meta.url)) });
const project = readFileSync(`${dir}/project.json`, 'utf8');
const axis = readFileSync(`${dir}/axis.xml`);
const CHUNK = 1 << 20;
const chunks = (b, f) => { for (let o = 0; o < b.length; o += CHUNK) f(b.subarray(o, o + CHUNK)); };

function solver() {
  const p = new Pipeline(project, 'ts.csv', 'incl.csv');
  p.setDesignAxis('axis.xml', axis);
  p.setOutputs(false, true);
  p.keepSamples(500000);
  p.samplesInJson(false);
  p.keepSteering();
  return { p };
}

const t0 = performance.now();
let solved = 0;
if (mode === 'one') {
  const ts = readFileSync(`${dir}/ts.csv`), incl = readFileSync(`${dir}/incl.csv`);
  const { p } = solver();
  chunks(ts, (c) => p.pushTotalStation(c));
  p.endTotalStation();
  chunks(incl, (c) => p.pushInclinometer(c));
  p.finish();
  p.table(); p.resultsCsvBytes(); p.residualsCsvBytes(); p.reportHtmlBytes('en');
  solved = p.cyclesSolved();
} else if (mode === 'encode') {
  const ts = readFileSync(`${dir}/ts.csv`), incl = readFileSync(`${dir}/incl.csv`);
  const p = new Pipeline(project, 'ts.csv', 'incl.csv');
  p.emitJobs();
  chunks(ts, (c) => p.pushTotalStation(c));
  p.endTotalStation();
  const out = [p.takeJobs()];
  chunks(incl, (c) => { p.pushInclinometer(c); out.push(p.takeJobs()); });
  out.push(p.finishJobs());
  const n = out.reduce((a, b) => a + b.length, 0);
  const all = new Uint8Array(n);
  let o = 0;
  for (const b of out) { all.set(b, o); o += b.length; }
  writeFileSync(`${dir}/jobs.bin`, all);
  solved = p.cycleCount();
} else if (mode === 'solve') {
  const jobs = readFileSync(`${dir}/jobs.bin`);
  const { p } = solver();
  p.pushJobs(jobs);
  p.finish();
  p.table(); p.resultsCsvBytes(); p.residualsCsvBytes(); p.reportHtmlBytes('en');
  solved = p.cyclesSolved();
} else throw new Error(`mode? ${mode}`);
console.log(`${mode}: ${solved} cycles, ${(performance.now() - t0).toFixed(0)} ms`);
