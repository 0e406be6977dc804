import { describe, it, expect } from 'vitest';
import { runPipeline, type PipelineLike } from '../src/pipeline';
import { prepare } from '../src/parts';
import { tableFromCsv } from './table-from-csv';
import type { ResultTable, RunMessages } from '../pkg/shieldpose.js';

const enc = (x: string) => new TextEncoder().encode(x);
import { steerCurve, type SteeringRow } from '../src/steering';

const row = (k: number): SteeringRow => ({
  ahead_m: 1.5 * k, chainage_tail_m: 100 + 1.5 * k, hdev_tail_mm: 1, vdev_tail_mm: 2, chainage_head_m: 107 + 1.5 * k,
  hdev_head_mm: 10 + k, vdev_head_mm: k === 5 ? null : -k, sd_hdev_head_mm: 1, sd_vdev_head_mm: 1, rejoin_m: 7.5, rejoin_rings: 5,
  steer_h_mm_per_m: -2, steer_v_mm_per_m: 1, kappa_h_per_m: -0.002, kappa_v_per_m: 0.001, switch_h_m: 3, switch_v_m: 3,
  corr_hdev_head_mm: 10 - k, corr_vdev_head_mm: k, feasible: true, sd_hdev_tail_mm: 1, sd_vdev_tail_mm: 1,
  trend_kappa_h_per_m: null, trend_kappa_v_per_m: null, trend_hdev_head_mm: null, trend_vdev_head_mm: null, sd_trend_hdev_head_mm: null, sd_trend_vdev_head_mm: null,
});

class Mock implements PipelineLike {
  calls: string[] = [];
  pushTotalStation() { this.calls.push('ts'); }
  endTotalStation() { this.calls.push('endTs'); }
  pushInclinometer() { this.calls.push('incl'); }
  finish() { this.calls.push('finish'); }
  resultsCsvBytes() { return enc('cycle,time,status\n7,1,ok\n'); }
  residualsCsvBytes() { return enc('cycle,observation\n'); }
  jsonBytes() { return enc('{}'); }
  table(): ResultTable { return tableFromCsv('cycle,time,status\n7,1,ok\n'); }
  messages(): RunMessages { return { files: [], rejected: [], cycleErrors: [], warnings: [] }; }
  stderrText() { return ''; }
  cyclesSolved() { return 1; }
  setDesignAxis() { this.calls.push('axis'); }
  keepSteering() {
    this.calls.push('steer');
    return { rows: (c: string) => { this.calls.push(`rows:${c}`); return c === '7' ? [row(1), row(2)] : null; }, free: () => this.calls.push('freeLog') };
  }
  rings() { return [{ ring: 'R1' }]; }
}

describe('steering in the run', () => {
  it('keeps the steering for on request after the total-station log and before the inclinometer log, only with an axis', async () => {
    let m: Mock | null = null;
    const input = { projectJson: '{}', ts: new Blob(['time,point,x,y,z\n']), tsName: 't', incl: new Blob(['time,pitch,roll\n']), inclName: 'i' };
    const out = await runPipeline(() => (m = new Mock()), { ...input, axis: new Blob(['x']), axisName: 'a.xml' }, () => {});
    const calls = (m as unknown as Mock).calls;
    expect(calls.indexOf('steer')).toBeGreaterThan(calls.indexOf('endTs'));
    expect(calls.indexOf('steer')).toBeLessThan(calls.indexOf('incl'));
    // nothing is computed during the run: a cycle's rows when asked for
    expect(calls.filter((c) => c.startsWith('rows:'))).toEqual([]);
    expect(out.steerOf?.('7')?.map((r) => r.ahead_m)).toEqual([1.5, 3]);
    expect(out.steerOf?.('8')).toBeUndefined();
    expect(out.rings).toEqual([{ ring: 'R1' }]);
    out.steerFree?.();
    expect(calls.at(-1)).toBe('freeLog');
    // the rows go into the cycle's detail, the rings into the head
    const p = prepare('k', out, new Blob([]));
    expect(p.head.rings).toEqual([{ ring: 'R1' }]);
    expect([...p.parts][0].details?.[0]).toEqual(['7', expect.objectContaining({ steering: [row(1), row(2)] })]);
    const plain = await runPipeline(() => (m = new Mock()), input, () => {});
    expect((m as unknown as Mock).calls).not.toContain('steer');
    expect(plain.steerOf).toBeUndefined();
  });

  it('places the core\'s numbers on the plot: correction at head + ahead, prognosis where predicted', () => {
    const rows = [1, 2, 3, 4, 5].map(row);
    const c = steerCurve('7', { chainage_m: 107, hdev_mm: 10, vdev_mm: 0 }, rows);
    expect(c.correction.map((p) => p.chainage_m)).toEqual([108.5, 110, 111.5, 113, 114.5]);
    expect(c.correction.map((p) => p.h)).toEqual([9, 8, 7, 6, 5]);
    expect(c.prognosis.map((p) => [p.chainage_m, p.h, p.v])).toEqual([[108.5, 11, -1], [110, 12, -2], [111.5, 13, -3], [113, 14, -4], [114.5, 15, null]]);
  });
});
