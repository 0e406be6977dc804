// Cross-layer check: the native CLI (`shieldpose cycle FILE`) and the wasm build under Node
// (`solveCycle`) give the same result for every fusion vector, to 1e-12 relative, and the same
// error for bad input. Native and wasm use different libm implementations of sin/cos, so tiny
// quantities that are differences of large ones (residuals of a few µm, computed from
// coordinates of tens of metres in the local origin) get an absolute floor of 1e-15 (~10 ulp of
// those coordinates) besides the 1e-12 relative bound; the statistics computed from those
// residuals (w-tests, omega, sigma0²) inherit their relative error (~1e-9 for a 0.3 µm residual)
// and are compared to 1e-9.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync, spawnSync } from 'node:child_process';
import { readFileSync, readdirSync, writeFileSync, mkdtempSync } from 'node:fs';
import { createRequire } from 'node:module';
import { join, dirname } from 'node:path';
import { fileURLToPath } from 'node:url';
import { tmpdir } from 'node:os';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const shared = process.env.SHIELDPOSE_SHARED ?? join(root, '..', 'shared');
const cli = join(root, 'target', 'release', 'shieldpose');
const wasm = createRequire(import.meta.url)(join(root, 'target', 'wasm-node', 'shieldpose.js'));

function agree(path, a, b) {
  if (typeof a === 'number' && typeof b === 'number') {
    const scale = Math.max(Math.abs(a), Math.abs(b), 1e-300);
    const fromResiduals = /\.(w_test|omega|sigma0_sq)\b/.test(path);
    const tol = fromResiduals ? 1e-9 * Math.max(scale, 1) : Math.max(1e-12 * scale, 1e-15);
    assert.ok(Math.abs(a - b) <= tol, `${path}: ${a} vs ${b}`);
  } else if (Array.isArray(a)) {
    assert.equal(a.length, b.length, path);
    a.forEach((x, i) => agree(`${path}[${i}]`, x, b[i]));
  } else if (a && typeof a === 'object') {
    assert.deepEqual(Object.keys(a).sort(), Object.keys(b).sort(), path);
    for (const k of Object.keys(a)) agree(`${path}.${k}`, a[k], b[k]);
  } else {
    assert.equal(a, b, path);
  }
}

const files = readdirSync(join(shared, 'vectors')).filter((f) => f.startsWith('fusion_')).sort();
assert.equal(files.length, 14, `fusion vectors in ${shared}/vectors`);

for (const f of files) {
  test(`native and wasm agree on ${f}`, () => {
    const path = join(shared, 'vectors', f);
    const native = JSON.parse(execFileSync(cli, ['cycle', path], { encoding: 'utf8' }));
    const js = wasm.solveCycle(JSON.parse(readFileSync(path, 'utf8')));
    assert.ok(!(js instanceof Map));
    agree(f, js, native);
  });
}

test('bad input: the CLI exits non-zero with the message, wasm throws an Error', () => {
  const v = JSON.parse(readFileSync(join(shared, 'vectors', files[0]), 'utf8'));
  v.calibration.head_m = v.calibration.tail_m;
  const dir = mkdtempSync(join(tmpdir(), 'sp-'));
  const p = join(dir, 'bad.json');
  writeFileSync(p, JSON.stringify(v));
  const r = spawnSync(cli, ['cycle', p], { encoding: 'utf8' });
  assert.notEqual(r.status, 0);
  assert.match(r.stderr, /zero-length shield/);
  assert.throws(() => wasm.solveCycle(v), (e) => e instanceof Error && /zero-length shield/.test(e.message));
});
