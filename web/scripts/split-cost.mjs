// The CPU work of the app's run parts on the wasm core under Node, for `perf stat -e task-clock`
// or `node --cpu-prof` (docs/performance.md "two workers", "the solver's and reader's CPU"):
// `node web/scripts/split-cost.mjs MODE DIR` with MODE
// - `one`: one pipeline reads and solves as the one-worker app does (typed results, the steering
//   kept for on request: keepSteering, no CSV text);
// - `encode`: the reader worker's side only: reads both logs and encodes the cycle jobs, written
//   to DIR/jobs.bin (DIR must be writable);
// - `solve`: the solver worker's side only, as the app's solver: the jobs of DIR/jobs.bin, the
//   typed results, keepSteering, no CSV text;
// - `csv`: the CSVs on request (the Export tab's run: both logs, only the two CSVs on).
// DIR holds project.json, ts.csv, incl.csv and axis.xml. The module is the one of the directory
// SP_PKG (default web/pkg): it needs `setDesignAxis` (and for `csv` `setCsvOnly`), i.e. a build
// without the `hot` feature, e.g. `wasm-pack build crate ... --target web --out-dir ../target/prof
// -- --no-default-features` (no wasm-opt: the function names stay for --cpu-prof). SP_CSV=1
// makes `one`/`solve` write the CSV text during the run too (the app before the CSVs on request),
// SP_REPORT=1 the report's summary. Prints the cycles solved and the ms of the part.
import { readFileSync, writeFileSync } from 'node:fs';

const PKG = process.env.SP_PKG ?? new URL('../pkg/', import.meta.url).pathname;
const { default: init, Pipeline } = await import(`${PKG}/shieldpose.js`);
const [mode, dir] = process.argv.slice(2);
await init({ module_or_path: readFileSync(`${PKG}/shieldpose_bg.wasm`) });
const project = readFileSync(`${dir}/project.json`, 'utf8');
const axis = readFileSync(`${dir}/axis.xml`);
const CHUNK = 1 << 20;
const chunks = (b, f) => { for (let o = 0; o < b.length; o += CHUNK) f(b.subarray(o, o + CHUNK)); };
const csv = process.env.SP_CSV === '1';
const report = process.env.SP_REPORT === '1';

/** A pipeline set up as the app's solver (web/src/pipeline.ts setupOutputs). */
function solver() {
  const p = new Pipeline(project, 'ts.csv', 'incl.csv');
  p.setDesignAxis('axis.xml', axis);
  p.setOutputs(false, report, csv);
  p.keepSamples(500000);
  p.samplesInJson(false);
  p.keepSteering();
  return p;
}

/** The app's outputs of a finished run (web/src/pipeline.ts outputsOf). */
function outputs(p) {
  p.table();
  p.messages();
  p.stderrText();
  if (csv) { p.resultsCsvBytes(); p.residualsCsvBytes(); }
  if (report) p.reportHtmlBytes('en');
}

const t0 = performance.now();
let solved = 0;
const ts = () => readFileSync(`${dir}/ts.csv`);
const incl = () => readFileSync(`${dir}/incl.csv`);
if (mode === 'one') {
  const p = solver();
  chunks(ts(), (c) => p.pushTotalStation(c));
  p.endTotalStation();
  chunks(incl(), (c) => p.pushInclinometer(c));
  p.finish();
  outputs(p);
  solved = p.cyclesSolved();
} else if (mode === 'encode') {
  const p = new Pipeline(project, 'ts.csv', 'incl.csv');
  p.emitJobs();
  chunks(ts(), (c) => p.pushTotalStation(c));
  p.endTotalStation();
  solved = p.cycleCount();
  const out = [p.takeJobs()];
  chunks(incl(), (c) => { p.pushInclinometer(c); out.push(p.takeJobs()); });
  out.push(p.finishJobs());
  const n = out.reduce((a, b) => a + b.length, 0);
  const all = new Uint8Array(n);
  let o = 0;
  for (const b of out) { all.set(b, o); o += b.length; }
  writeFileSync(`${dir}/jobs.bin`, all);
} else if (mode === 'solve') {
  const jobs = readFileSync(`${dir}/jobs.bin`);
  const p = solver();
  // all of the reader's messages at once (the app pushes one per 1 MiB of log)
  p.pushJobs(jobs);
  p.finish();
  outputs(p);
  solved = p.cyclesSolved();
} else if (mode === 'csv') {
  const p = new Pipeline(project, 'ts.csv', 'incl.csv');
  p.setDesignAxis('axis.xml', axis);
  p.setCsvOnly();
  let bytes = 0;
  const take = () => { bytes += p.takeResultsCsvBytes().length + p.takeResidualsCsvBytes().length; };
  chunks(ts(), (c) => p.pushTotalStation(c));
  p.endTotalStation();
  chunks(incl(), (c) => { p.pushInclinometer(c); take(); });
  p.finish();
  take();
  solved = p.cyclesSolved();
  console.log(`csv: ${bytes} bytes`);
} else throw new Error(`mode? ${mode}`);
console.log(`${mode}: ${solved} cycles, ${(performance.now() - t0).toFixed(0)} ms`);
