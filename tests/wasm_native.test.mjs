// Cross-layer check: the native CLI (`shieldpose cycle FILE`) and the wasm build under Node
// (`solveCycle`) give the same result for every fusion vector, to 1e-12 relative, and the same
// error for bad input. The core takes its transcendental functions from the `libm` crate on
// every target (crate/src/fm.rs), so the two builds are in fact bit-identical; the test asks for
// the 1e-12 relative agreement the issue sets (and a failure prints both values).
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
    assert.ok(Math.abs(a - b) <= 1e-12 * scale, `${path}: ${a} vs ${b}`);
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
