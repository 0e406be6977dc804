// The alarm tolerance has one implementation, the core's: the design_axis drive run through the
// real wasm Pipeline (web/pkg, `make wasm`) gives the app its tolerance (the project's, else the
// core's default, formats.md "Design axis": 50 mm), and the deviation plots' band and alarm rings
// follow it. The alarm cycles are counted here from the drive's expected.csv deviations.
import { describe, it, expect, beforeAll } from 'vitest';
import { readFileSync } from 'node:fs';
import init, * as wasm from '../pkg/shieldpose.js';
// the design axis is read by the cold module (web/pkg-cold) into the bytes the hot one takes
import initCold, { designAxisGeometry } from '../pkg-cold/shieldpose_cold.js';
import { setCore } from '../src/core';
import { defaults } from '../src/project';
import { infosOfTable, type RunOutput } from '../src/results';
import { prepare } from '../src/parts';
import { deviationData, type CycleAxis } from '../src/viz';
import { SHARED } from './shared';

const D = `${SHARED}drives/design_axis/`;

beforeAll(async () => {
  await init({ module_or_path: readFileSync(new URL('../pkg/shieldpose_bg.wasm', import.meta.url)) });
  await initCold({ module_or_path: readFileSync(new URL('../pkg-cold/shieldpose_cold_bg.wasm', import.meta.url)) });
  setCore(wasm);
});

/** The drive's typed results with `design_axis.tolerance_mm` set to `tol` (undefined: unset). */
function run(tol: number | undefined): wasm.ResultTable {
  const project = JSON.parse(readFileSync(`${D}project.json`, 'utf8'));
  if (tol === undefined) delete project.design_axis?.tolerance_mm;
  else project.design_axis = { ...(project.design_axis ?? {}), tolerance_mm: tol };
  const p = new wasm.Pipeline(JSON.stringify(project), 'ts.csv', 'incl.csv');
  try {
    p.setDesignAxisGeometry('axis.xml', designAxisGeometry(JSON.stringify(project), 'axis.xml', readFileSync(`${D}axis.xml`)));
    p.pushTotalStation(readFileSync(`${D}ts.csv`));
    p.endTotalStation();
    p.pushInclinometer(readFileSync(`${D}incl.csv`));
    p.finish();
    return p.table();
  } finally {
    p.free();
  }
}

/** Cycles with any |deviation| of tail or head above `tol`, from expected.csv. */
function alarmsOver(tol: number): string[] {
  const [head, ...rows] = readFileSync(`${D}expected.csv`, 'utf8').trim().split('\n').map((l) => l.split(','));
  const at = (n: string) => head.indexOf(n);
  return rows
    .filter((r) => ['hdev_tail_mm', 'vdev_tail_mm', 'hdev_head_mm', 'vdev_head_mm'].some((k) => r[at(k)] !== '' && Math.abs(Number(r[at(k)])) > tol))
    .map((r) => r[0]);
}

function axisOfRun(t: wasm.ResultTable) {
  const out = { table: t, messages: { files: [], rejected: [], cycleErrors: [], warnings: [] }, files: {}, stderrText: '', cyclesSolved: t.n, elapsedMs: 0 } as unknown as RunOutput;
  return prepare('k', out, new Blob()).head.axis;
}

describe('the alarm tolerance comes from the core', () => {
  it("without one in the project: the core's default, 50 mm", () => {
    expect(defaults().tolerance_mm).toBe(50);
    const t = run(undefined);
    expect(axisOfRun(t)?.tolerance_mm).toBe(50);
    const alarms = infosOfTable(t).filter((c) => c.axis?.alarm).map((c) => c.cycle);
    expect(alarms).toEqual(alarmsOver(50));
  });

  it("the project's tolerance: the band and the alarm rings of the plots follow it", () => {
    const t = run(20);
    const axis = axisOfRun(t);
    expect(axis?.tolerance_mm).toBe(20);
    const cycles = infosOfTable(t).map((c) => c.axis).filter((a): a is CycleAxis => a !== null);
    const d = deviationData(cycles, 'h', axis!.tolerance_mm);
    expect(d.band).toEqual([-20, 20]);
    const ringed = [...new Set(d.alarmIdx.map((i) => d.cycleAt[i]))].sort((a, b) => Number(a) - Number(b));
    const want = alarmsOver(20);
    expect(want.length).toBeGreaterThan(alarmsOver(50).length);
    expect(ringed).toEqual(want);
  });
});
