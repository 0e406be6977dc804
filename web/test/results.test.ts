import { describe, it, expect } from 'vitest';
import { readFileSync } from 'node:fs';
import { PAPER, SHARED } from './shared';
import { tableFromCsv } from './table-from-csv';
import { detailOf, detailByName, infosOfTable, packTable, rowsOfTable, unpackTable, type RunOutput } from '../src/results';
import { prepare, assemble, PART_ROWS } from '../src/parts';
import { rejectedByReason, reasonKind, statusCounts } from '../src/cycles';
import type { RejectedRow, ResultTable } from '../pkg/shieldpose.js';

const results = readFileSync(`${PAPER}expected.csv`, 'utf8');
const residuals = readFileSync(`${PAPER}expected_residuals.csv`, 'utf8');
const table = tableFromCsv(results, residuals);
const field = (row: number, name: string) => {
  const lines = results.trim().split('\n');
  return lines[row + 1].split(',')[lines[0].split(',').indexOf(name)];
};

describe('rows from the typed results', () => {
  const rows = rowsOfTable(table);
  it('every cycle with its status and the numbers of the CSV', () => {
    expect(rows).toHaveLength(60);
    expect(rows[0].cycle).toBe('1');
    expect(rows[0].pitch).toBe(Number(field(0, 'pitch_deg')));
    expect(rows[0].tail).toEqual([Number(field(0, 'tail_x')), Number(field(0, 'tail_y')), Number(field(0, 'tail_z'))]);
    expect(rows[0].inclRejected).toBe(6);
    expect(rows[0].t).toBe(Date.UTC(2025, 8, 16, 7, 45, 18, 850) / 1000);
    const c32 = rows.find((r) => r.cycle === '32')!;
    expect([c32.kind, c32.excluded]).toEqual(['prism-excluded', 'P2']);
    const c47 = rows.find((r) => r.cycle === '47')!;
    expect([c47.kind, c47.inclSamples, c47.inclRejected]).toEqual(['prisms-only', 0, null]);
    expect(rows.every((r) => r.axis === null)).toBe(true);
  });
  it('counts statuses', () => {
    expect(statusCounts(rows)).toEqual({ ok: 58, 'prisms-only': 1, 'prism-excluded': 1, error: 0 });
  });
  it('an error cycle has empty solution fields (NaN in the table)', () => {
    const t = tableFromCsv('cycle,time,status,prisms,excluded,incl_samples,incl_rejected,tail_x,tail_y,tail_z,pitch_deg\n59,52961.45,error: too few prisms,2,,0,,,,,\n');
    const [r] = rowsOfTable(t);
    expect([r.kind, r.tail, r.pitch, r.t]).toEqual(['error', null, null, 52961.45]);
    const [c] = infosOfTable(t);
    expect([c.status, c.robust, c.quality, c.axis]).toEqual(['error: too few prisms', null, null, null]);
  });
  it('the design-axis fields, empty vdev as null, alarm as a boolean', () => {
    const axis = rowsOfTable(tableFromCsv(readFileSync(`${SHARED}drives/design_axis/expected.csv`, 'utf8')));
    expect(axis[0].axis).toMatchObject({ chainage_tail_m: 2006.0001627831089, hdev_tail_mm: 47.74844438136339, alarm: false });
    expect(axis.filter((r) => r.axis?.alarm).map((r) => r.cycle)).toEqual(['19', '20', '21', '22', '23', '28', '29']);
  });
});

describe('cycle detail', () => {
  it('residual rows by cycle; excluded prisms have empty w and redundancy and are flagged', () => {
    const c32 = detailByName(table, '32')!.residuals;
    const p2 = c32.filter((r) => r.observation.startsWith('P2.'));
    expect(p2).toHaveLength(3);
    expect(p2.every((r) => r.excluded && r.flagged && r.w === null)).toBe(true);
    expect(detailByName(table, '47')!.residuals.some((r) => r.observation.startsWith('incl.'))).toBe(false);
    // the rows of cycle 1 are the CSV's, in order
    const want = residuals.trim().split('\n').slice(1).filter((l) => l.startsWith('1,')).map((l) => l.split(','));
    const got = detailOf(table, 0).residuals;
    expect(got.map((r) => [r.observation, r.unit, r.residual])).toEqual(want.map((w) => [w[1], w[2], Number(w[3])]));
    expect(detailByName(table, 'nope')).toBeNull();
  });
  it('kept samples and weights of a cycle', () => {
    const t = { ...table, sampleStart: Uint32Array.from({ length: 61 }, (_, i) => (i === 0 ? 0 : 2)), samplesDeg: Float64Array.from([1, 2, 1.5, 2.5]), sampleWeights: Float64Array.from([1, 0]) } as ResultTable;
    expect(detailOf(t, 0)).toMatchObject({ samples: [[1, 2], [1.5, 2.5]], weights: [1, 0] });
    expect(detailOf(t, 1).samples).toBeNull();
    expect(infosOfTable(t)[0].robust).toBeNull(); // no robust numbers in the CSV
  });
  it('quality figures and the robust estimate of a cycle from their columns', () => {
    const t = tableFromCsv('cycle,time,status,pitch_deg,global_redundancy,global_sigma0_sq,global_lower,global_upper,global_passed,tail_x,tail_y,head_x,head_y,ellipse_tail_a_mm,ellipse_tail_b_mm,ellipse_tail_azimuth_deg,critical_value,delta0,robust_pitch_deg,robust_roll_deg,robust_sigma_d_deg,robust_d0_00,robust_d0_01,robust_d0_10,robust_d0_11,robust_n_rejected,robust_n_downweighted,alpha\n'
      + '7,1,ok,1,5,0.8,0.0316,4.1031,1,10,20,18,21,2.5,1.2,12,3.2905,4.1321,1,2,0.1,1e-6,0,0,2e-6,1,2,0.001\n8,2,ok,1,,,,,,,,,,,,,,,,,,,,,,,,\n');
    const [c7, c8] = infosOfTable(t);
    expect(c7.quality).toEqual({ global: { redundancy: 5, sigma0_sq: 0.8, lower: 0.0316, upper: 4.1031, passed: true }, tailXY: [10, 20], headXY: [18, 21],
      tail: { a_mm: 2.5, b_mm: 1.2, azimuth_deg: 12 }, head: null, critical: 3.2905, delta0: 4.1321, alpha: 0.001 });
    expect(c7.robust).toEqual({ estimate: [1, 2], D0: [[1e-6, 0], [0, 2e-6]], sigmaD: 0.1, nRejected: 1, nDown: 2, samples: null, weights: null, hasSamples: false });
    expect([c8.quality, c8.robust]).toEqual([null, null]);
  });
});

describe('parts and IndexedDB', () => {
  it('cuts a long run into parts and assembles them back', () => {
    const many = tableFromCsv('cycle,time,status\n' + Array.from({ length: 2500 }, (_, i) => `${i + 1},${i},ok`).join('\n') + '\n');
    const out: RunOutput = { table: many, messages: { files: [], rejected: [], cycleErrors: [], warnings: [] }, files: { resultsCsv: new Blob([]), residualsCsv: new Blob([]) }, stderrText: '', cyclesSolved: 2500, elapsedMs: 1 };
    const p = prepare('k', out, new Blob([]));
    const parts = [...p.parts];
    const sizes = Array.from({ length: Math.ceil(2500 / PART_ROWS) }, (_, i) => Math.min(PART_ROWS, 2500 - i * PART_ROWS));
    expect(parts.map((x) => x.table.n)).toEqual(sizes);
    expect(parts.map((x) => x.table.from)).toEqual(sizes.map((_, i) => i * PART_ROWS));
    expect(sizes.reduce((a, b) => a + b)).toBe(2500);
    expect(parts[0].details).toBeUndefined(); // a long run keeps its detail in the worker
    const s = assemble(p.head, parts);
    expect(s.rows.map((r) => r.cycle)).toEqual(many.cycle);
    expect(s.byCycle.get('2500')?.status).toBe('ok');
    const small = assemble(...(() => { const q = prepare('s', { ...out, table }, new Blob([])); return [q.head, q.parts] as const; })());
    expect(small.details.get('32')?.residuals.length).toBe(detailByName(table, '32')!.residuals.length);
  });
  it('packs the typed results into a Blob and back, every array and text equal', async () => {
    const t = { ...table, sampleStart: Uint32Array.from({ length: 61 }, (_, i) => (i === 0 ? 0 : 3)), samplesDeg: Float64Array.from([1, 2, 3, 4, 5, 6]), sampleWeights: Float64Array.from([1, 0.5, 0]) } as ResultTable;
    const back = await unpackTable(packTable(t));
    expect(back.cycle).toEqual(t.cycle);
    expect(back.axis).toEqual(t.axis);
    expect(back.statusCode).toEqual(t.statusCode);
    expect(back.residualStart).toEqual(t.residualStart);
    expect(back.samplesDeg).toEqual(t.samplesDeg);
    expect(Object.keys(back.numbers).sort()).toEqual(Object.keys(t.numbers).sort());
    for (const k of Object.keys(t.numbers)) expect(back.numbers[k]).toEqual(t.numbers[k]);
    for (const k of Object.keys(t.residualNumbers)) expect(back.residualNumbers[k]).toEqual(t.residualNumbers[k]);
    expect(rowsOfTable(back)).toEqual(rowsOfTable(t));
    await expect(unpackTable(new Blob([new Uint32Array([2]), '{}']))).rejects.toThrow();
  });
});

describe('rejected rows, typed', () => {
  const row = (file: string, line: number, column: string, code: string, params: Record<string, string>, text: string): RejectedRow => ({ file, line, column, code, params, text });
  it('groups by file, column and reason code, the values left out', () => {
    const rows = [
      row('a.csv', 3, 'x', 'unparsable-number', { text: 'abc' }, "unparsable number 'abc'"),
      row('a.csv', 9, 'x', 'unparsable-number', { text: '1..2' }, "unparsable number '1..2'"),
      row('a.csv', 11, 'time', 'time-earlier', { text: '2025-01-01T00:00:00Z' }, 'time 2025-01-01T00:00:00Z is earlier than the previous accepted row'),
    ];
    expect(rejectedByReason(rows)).toEqual([
      { path: 'a.csv', column: 'x', code: 'unparsable-number', kind: "unparsable number '…'", params: { text: '…' }, count: 2 },
      { path: 'a.csv', column: 'time', code: 'time-earlier', kind: 'time … is earlier than the previous accepted row', params: { text: '…' }, count: 1 },
    ]);
    expect(reasonKind(row('ts.csv', 69, 'point', 'unknown-prism', { text: 'P9' }, "unknown prism 'P9'"))).toBe("unknown prism '…'");
  });
});
