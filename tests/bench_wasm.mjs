// Benchmark of the wasm build under Node: a whole cycle (100 samples + 3 prisms, default
// options) inside wasm, and through solveCycle with JS objects in and out.
import { readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { join, dirname } from 'node:path';
import { fileURLToPath } from 'node:url';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const shared = process.env.SHIELDPOSE_SHARED ?? join(root, '..', 'shared');
const wasm = createRequire(import.meta.url)(join(root, 'target', 'wasm-node', 'shieldpose.js'));
const input = JSON.parse(readFileSync(join(shared, 'vectors', 'fusion_v6_E_3prisms_samples.json'), 'utf8'));
delete input.expected;
delete input.truth;

function time(label, n, f) {
  f(Math.max(1, n / 10)); // warm-up
  const best = [];
  for (let r = 0; r < 5; r++) {
    const t0 = process.hrtime.bigint();
    f(n);
    best.push(Number(process.hrtime.bigint() - t0) / 1e3 / n);
  }
  best.sort((a, b) => a - b);
  console.log(`${label}: min ${best[0].toFixed(2)} µs, median ${best[2].toFixed(2)} µs per cycle`);
}

time('wasm whole cycle (core inside wasm)', 20000, (n) => wasm.benchmarkCycle(input, n));
time('wasm solveCycle (JS object in and out)', 5000, (n) => { for (let i = 0; i < n; i++) wasm.solveCycle(input); });
