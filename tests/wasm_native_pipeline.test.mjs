// Cross-layer check of the log pipeline: `shieldpose solve` (native, target/release) and the
// wasm `Pipeline` class under Node (target/wasm-node, `make wasm-node`) give BYTE-IDENTICAL
// results CSV, residuals CSV and stderr text on the three shared drives (design_axis with its
// axis.xml too) and on a simulated drive with blunders, dropouts and bad rows. Both logs go
// to wasm in 64 KiB chunks; the CSVs are drained with takeResultsCsv()/takeResidualsCsv()
// while the inclinometer log is pushed, and the rest is read after finish(). The CSVs as the app
// makes them on request (`setCsvOnly`, bytes taken after every chunk) are the CLI's files too.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync, spawnSync } from 'node:child_process';
import { readFileSync, mkdtempSync, existsSync } from 'node:fs';
import { createRequire } from 'node:module';
import { join, dirname } from 'node:path';
import { fileURLToPath } from 'node:url';
import { tmpdir } from 'node:os';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const shared = process.env.SHIELDPOSE_SHARED ?? join(root, '..', 'shared');
const cli = join(root, 'target', 'release', 'shieldpose');
const wasm = createRequire(import.meta.url)(join(root, 'target', 'wasm-node', 'shieldpose.js'));
const CHUNK = 64 * 1024;

function native(dir, axis) {
  const out = mkdtempSync(join(tmpdir(), 'sp-pipe-'));
  const args = ['solve', '--project', join(dir, 'project.json'), '--total-station', join(dir, 'ts.csv'),
    '--inclinometer', join(dir, 'incl.csv'), '--out', join(out, 'results.csv'), '--residuals', join(out, 'residuals.csv')];
  if (axis) args.push('--design-axis', join(dir, 'axis.xml'));
  const r = spawnSync(cli, args, { encoding: 'utf8', maxBuffer: 1 << 28 });
  assert.equal(r.status, 0, r.stderr);
  return { results: readFileSync(join(out, 'results.csv'), 'utf8'), residuals: readFileSync(join(out, 'residuals.csv'), 'utf8'), stderr: r.stderr };
}

function viaWasm(dir, axis) {
  // The names printed in the stderr text: the paths the CLI was given.
  const p = new wasm.Pipeline(readFileSync(join(dir, 'project.json'), 'utf8'), join(dir, 'ts.csv'), join(dir, 'incl.csv'));
  try {
    if (axis) p.setDesignAxis('axis.xml', readFileSync(join(dir, 'axis.xml')), undefined);
    const ts = readFileSync(join(dir, 'ts.csv'));
    for (let i = 0; i < ts.length; i += CHUNK) p.pushTotalStation(ts.subarray(i, i + CHUNK));
    p.endTotalStation();
    const incl = readFileSync(join(dir, 'incl.csv'));
    let results = '';
    let residuals = '';
    for (let i = 0; i < incl.length; i += CHUNK) {
      p.pushInclinometer(incl.subarray(i, i + CHUNK));
      results += p.takeResultsCsv();
      residuals += p.takeResidualsCsv();
    }
    p.finish();
    results += p.resultsCsv();
    residuals += p.residualsCsv();
    return { results, residuals, stderr: p.stderrText(), json: p.json(), cycles: p.cycleCount() };
  } finally {
    p.free();
  }
}

/** The CSVs as the app's Export tab makes them (a run with only the two CSVs on, their bytes
 * taken after every chunk). */
function csvOnly(dir, axis) {
  const p = new wasm.Pipeline(readFileSync(join(dir, 'project.json'), 'utf8'), 'ts.csv', 'incl.csv');
  try {
    if (axis) p.setDesignAxis('axis.xml', readFileSync(join(dir, 'axis.xml')), undefined);
    p.setCsvOnly();
    const results = [];
    const residuals = [];
    const take = () => { results.push(p.takeResultsCsvBytes()); residuals.push(p.takeResidualsCsvBytes()); };
    const ts = readFileSync(join(dir, 'ts.csv'));
    for (let i = 0; i < ts.length; i += CHUNK) p.pushTotalStation(ts.subarray(i, i + CHUNK));
    p.endTotalStation();
    const incl = readFileSync(join(dir, 'incl.csv'));
    for (let i = 0; i < incl.length; i += CHUNK) {
      p.pushInclinometer(incl.subarray(i, i + CHUNK));
      take();
    }
    p.finish();
    take();
    return { results: Buffer.concat(results), residuals: Buffer.concat(residuals) };
  } finally {
    p.free();
  }
}

function same(name, dir, axis) {
  const n = native(dir, axis);
  const w = viaWasm(dir, axis);
  const c = csvOnly(dir, axis);
  assert.ok(c.results.equals(Buffer.from(n.results)), `${name}: results CSV on request`);
  assert.ok(c.residuals.equals(Buffer.from(n.residuals)), `${name}: residuals CSV on request`);
  assert.ok(n.results.split('\n').length > 3, `${name}: results`);
  assert.equal(w.results, n.results, `${name}: results CSV`);
  assert.equal(w.residuals, n.residuals, `${name}: residuals CSV`);
  assert.equal(w.stderr, n.stderr, `${name}: stderr text`);
  const doc = JSON.parse(w.json);
  assert.equal(doc.cycles.length, w.cycles, `${name}: JSON cycles`);
}

for (const name of ['paper_example', 'mixed_formats']) {
  test(`native and wasm pipelines are byte-identical on ${name}`, () => same(name, join(shared, 'drives', name), false));
}

test('native and wasm pipelines are byte-identical on design_axis (without and with axis.xml)', () => {
  const dir = join(shared, 'drives', 'design_axis');
  assert.ok(existsSync(join(dir, 'axis.xml')));
  same('design_axis', dir, false);
  same('design_axis + axis.xml', dir, true);
});

test('native and wasm pipelines are byte-identical on a simulated drive', () => {
  const dir = mkdtempSync(join(tmpdir(), 'sp-sim-'));
  // `--dropouts` is a probability: 3 % of the cycles.
  execFileSync(cli, ['simulate', '--out', dir, '--cycles', '300', '--seed', '3', '--blunders', '3', '--dropouts', '0.03', '--bad-rows', '5'], { stdio: 'pipe' });
  same('simulated', dir, false);
  // The wasm `simulate` of the dev-tools build writes the CLI's logs, byte for byte; truth.csv's
  // derived angles may differ in the last bit (std's trigonometry on wasm is not the host's).
  const sim = wasm.simulate({ cycles: 300, seed: 3, blunders: 3, dropouts: 0.03, bad_rows: 5 });
  for (const [k, f] of [['project', 'project.json'], ['axis', 'axis.xml'], ['ts', 'ts.csv'], ['incl', 'incl.csv']]) {
    assert.equal(sim[k], readFileSync(join(dir, f), 'utf8'), f);
  }
  const rows = (t) => t.trim().split('\n').map((l) => l.split(','));
  const [a, b] = [rows(sim.truth), rows(readFileSync(join(dir, 'truth.csv'), 'utf8'))];
  assert.equal(a.length, b.length);
  a.forEach((r, i) => r.forEach((x, j) => {
    const [u, v] = [Number(x), Number(b[i][j])];
    if (x === '' || Number.isNaN(u)) assert.equal(x, b[i][j], `truth ${i}:${j}`);
    else assert.ok(Math.abs(u - v) <= 1e-12 * Math.max(1, Math.abs(v)), `truth ${i}:${j}: ${x} vs ${b[i][j]}`);
  }));
});

test('keepSamples puts samples and weights into the JSON export within the budget', () => {
  const dir = join(shared, 'drives', 'paper_example');
  const p = new wasm.Pipeline(readFileSync(join(dir, 'project.json'), 'utf8'), 'ts.csv', 'incl.csv');
  p.pushTotalStation(readFileSync(join(dir, 'ts.csv')));
  p.endTotalStation();
  p.keepSamples(1000);
  p.pushInclinometer(readFileSync(join(dir, 'incl.csv')));
  p.finish();
  const cycles = JSON.parse(p.json()).cycles;
  p.free();
  let total = 0;
  let stopped = false;
  for (const c of cycles) {
    const r = c.solved?.robust;
    if (!r) continue;
    if (r.samples_deg) {
      assert.ok(!stopped, `cycle ${c.cycle}: samples after a cycle without`);
      assert.equal(r.samples_deg.length, c.incl_samples);
      assert.equal(r.weights.length, c.incl_samples);
      total += r.samples_deg.length;
    } else {
      assert.equal(r.weights, undefined);
      stopped = true;
    }
  }
  assert.ok(total > 0 && total <= 1000 && stopped, `kept ${total}`);
});
