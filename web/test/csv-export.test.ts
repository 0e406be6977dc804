// The results and residuals CSVs on request (src/pipeline.ts runCsvExport, the cold module's
// `setCsvOnly` run, as the Export tab makes them) against the native CLI's `--out` and
// `--residuals` files of the same inputs, byte for byte: the three shared drives (design_axis with
// its axis) and a simulated drive with blunders, dropouts and bad rows, in odd chunk sizes so that
// the takes cut rows anywhere. Needs the CLI (`make web-cli`; `make web-test` builds it).
import { describe, it, expect, beforeAll } from 'vitest';
import { execFileSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import initCold, { Pipeline } from '../pkg-cold/shieldpose_cold.js';
import { runCsvExport, wasmFactory, type RunInput } from '../src/pipeline';
import { SHARED } from './shared';

const ROOT = fileURLToPath(new URL('../../', import.meta.url));
const CLI = join(process.env.CARGO_TARGET_DIR ?? join(ROOT, 'target'), 'release', 'shieldpose');

beforeAll(async () => {
  await initCold({ module_or_path: readFileSync(new URL('../pkg-cold/shieldpose_cold_bg.wasm', import.meta.url)) });
});

function input(dir: string, axis: boolean): RunInput {
  const f = (n: string) => readFileSync(join(dir, n));
  return {
    projectJson: f('project.json').toString('utf8'),
    ts: new Blob([f('ts.csv')]), tsName: 'ts.csv',
    incl: new Blob([f('incl.csv')]), inclName: 'incl.csv',
    ...(axis ? { axis: new Blob([f('axis.xml')]), axisName: 'axis.xml' } : {}),
  };
}

/** The CLI's two CSV files of the drive in `dir`. */
function cli(dir: string, axis: boolean): { results: Buffer; residuals: Buffer } {
  const out = mkdtempSync(join(tmpdir(), 'sp-csv-'));
  try {
    const args = ['solve', '--project', join(dir, 'project.json'), '--total-station', join(dir, 'ts.csv'), '--inclinometer', join(dir, 'incl.csv'),
      '--out', join(out, 'R.csv'), '--residuals', join(out, 'RES.csv'), ...(axis ? ['--design-axis', join(dir, 'axis.xml')] : [])];
    execFileSync(CLI, args, { stdio: 'pipe' });
    return { results: readFileSync(join(out, 'R.csv')), residuals: readFileSync(join(out, 'RES.csv')) };
  } finally {
    rmSync(out, { recursive: true, force: true });
  }
}

async function same(dir: string, axis: boolean) {
  const want = cli(dir, axis);
  expect(want.results.length).toBeGreaterThan(1000);
  for (const chunkBytes of [4099, 1 << 20]) {
    const got = await runCsvExport(wasmFactory(Pipeline), input(dir, axis), { chunkBytes });
    expect(got.resultsCsv.type).toBe('text/csv');
    expect(Buffer.from(await got.resultsCsv.arrayBuffer()).equals(want.results), `${dir}: results CSV, chunks of ${chunkBytes}`).toBe(true);
    expect(Buffer.from(await got.residualsCsv.arrayBuffer()).equals(want.residuals), `${dir}: residuals CSV, chunks of ${chunkBytes}`).toBe(true);
  }
}

describe.skipIf(!existsSync(CLI))(`the CSVs on request are the CLI's files (${CLI})`, () => {
  for (const [d, axis] of [['paper_example', false], ['mixed_formats', false], ['design_axis', true]] as const) {
    it(d, () => same(`${SHARED}drives/${d}`, axis));
  }

  it('a simulated drive with blunders, dropouts and bad rows, with its design axis', async () => {
    const dir = mkdtempSync(join(tmpdir(), 'sp-csv-sim-'));
    try {
      execFileSync(CLI, ['simulate', '--out', dir, '--cycles', '300', '--seed', '5', '--blunders', '5', '--dropouts', '0.02', '--bad-rows', '5'], { stdio: 'pipe' });
      await same(dir, true);
    } finally {
      rmSync(dir, { recursive: true, force: true });
    }
  }, 60_000);
});
