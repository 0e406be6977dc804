// Throughput of the wasm log pipeline under Node (run by `make bench-month`): a simulated drive
// (default: target/bench-month/c8640, a tenth of the 30-day drive) pushed through the wasm
// `Pipeline` class in 1 MiB chunks, as the web app does; the results and residuals CSVs are
// drained with takeResultsCsv()/takeResidualsCsv() after every chunk (and counted, not kept);
// the JSON export and the report are turned off (setOutputs(false, false)).
// Prints MB/s of input (ts.csv + incl.csv) and the peak RSS of the node process.
// `node tests/bench_wasm_pipeline.mjs [DIR]`; target: >= 75 MB/s.
import { openSync, readSync, closeSync, statSync, readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { join, dirname } from 'node:path';
import { fileURLToPath } from 'node:url';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const target = process.env.CARGO_TARGET_DIR ?? join(root, 'target');
const dir = process.argv[2] ?? join(target, 'bench-month', 'c8640');
const wasm = createRequire(import.meta.url)(join(root, 'target', 'wasm-node', 'shieldpose.js'));
const CHUNK = 1 << 20;

function stream(path, push) {
  const fd = openSync(path);
  const buf = new Uint8Array(CHUNK);
  try {
    for (;;) {
      const n = readSync(fd, buf, 0, CHUNK, null);
      if (n === 0) break;
      push(buf.subarray(0, n));
    }
  } finally {
    closeSync(fd);
  }
}

const bytes = statSync(join(dir, 'ts.csv')).size + statSync(join(dir, 'incl.csv')).size;
const t0 = process.hrtime.bigint();
const p = new wasm.Pipeline(readFileSync(join(dir, 'project.json'), 'utf8'), 'ts.csv', 'incl.csv');
p.setOutputs(false, false);
let out = 0;
stream(join(dir, 'ts.csv'), (c) => p.pushTotalStation(c));
p.endTotalStation();
stream(join(dir, 'incl.csv'), (c) => {
  p.pushInclinometer(c);
  out += p.takeResultsCsv().length + p.takeResidualsCsv().length;
});
p.finish();
out += p.takeResultsCsv().length + p.takeResidualsCsv().length;
const cycles = p.cycleCount();
const stderr = p.stderrText();
p.free();
const s = Number(process.hrtime.bigint() - t0) / 1e9;
const rssMb = process.resourceUsage().maxRSS / 1024;
for (const l of stderr.split('\n').filter((l) => l.includes('rows read'))) console.log(`  ${l}`);
const mbs = bytes / 1e6 / s;
console.log(`wasm pipeline (Node ${process.version}): input ${(bytes / 1e6).toFixed(1)} MB, ${cycles} cycles, ${(out / 1e6).toFixed(1)} MB of CSV, ${s.toFixed(2)} s: ${mbs.toFixed(1)} MB/s, peak RSS ${rssMb.toFixed(1)} MB`);
if (mbs < 75) console.log('MISS: wasm throughput below 75 MB/s');
if (process.env.STRICT === '1' && mbs < 75) process.exit(1);
