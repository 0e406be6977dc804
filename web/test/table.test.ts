import { describe, it, expect } from 'vitest';
import { readFileSync } from 'node:fs';
import { PAPER } from './shared';
import { rowsOfTable } from '../src/results';
import { tableFromCsv } from './table-from-csv';

const parseResults = (csv: string) => rowsOfTable(tableFromCsv(csv));
import { sortCycles, toggleSort } from '../src/table';
import { filterRows, isProblem } from '../src/state';

const rows = parseResults(readFileSync(`${PAPER}expected.csv`, 'utf8'));
const withError = parseResults(
  'cycle,time,status,prisms,pitch_deg,flagged\n1,1,ok,3,0.5,0\n2,2,error: x,1,,\n3,3,ok,3,0.4,1\n10,4,prisms-only,3,0.6,0\n',
);

describe('sorting', () => {
  it('sorts cycles numerically, both ways', () => {
    const a = sortCycles(withError, { key: 'cycle', dir: 'asc' }).map((r) => r.cycle);
    expect(a).toEqual(['1', '2', '3', '10']);
    expect(sortCycles(withError, { key: 'cycle', dir: 'desc' }).map((r) => r.cycle)).toEqual(['10', '3', '2', '1']);
  });
  it('puts empty values last in either direction', () => {
    expect(sortCycles(withError, { key: 'pitch', dir: 'asc' }).map((r) => r.cycle)).toEqual(['3', '1', '10', '2']);
    expect(sortCycles(withError, { key: 'pitch', dir: 'desc' }).map((r) => r.cycle)).toEqual(['10', '1', '3', '2']);
  });
  it('sorts by status with problems first', () => {
    expect(sortCycles(withError, { key: 'status', dir: 'asc' }).map((r) => r.kind)).toEqual(['error', 'prisms-only', 'ok', 'ok']);
  });
  it('sorts 60 real cycles by yaw', () => {
    const s = sortCycles(rows, { key: 'yaw', dir: 'asc' });
    for (let i = 1; i < s.length; i++) expect(s[i].yaw!).toBeGreaterThanOrEqual(s[i - 1].yaw!);
  });
  it('toggles direction on the same key and resets on another', () => {
    expect(toggleSort({ key: 'cycle', dir: 'asc' }, 'cycle')).toEqual({ key: 'cycle', dir: 'desc' });
    expect(toggleSort({ key: 'cycle', dir: 'desc' }, 'pitch')).toEqual({ key: 'pitch', dir: 'asc' });
  });
});

describe('filter', () => {
  it('"not ok or flagged": any status but ok, or flagged observations', () => {
    expect(filterRows(withError, 'problem').map((r) => r.cycle)).toEqual(['2', '3', '10']);
    expect(filterRows(withError, 'all')).toHaveLength(4);
    expect(filterRows(rows, 'problem').map((r) => r.cycle)).toEqual(['32', '47']);
    expect(isProblem(rows[0])).toBe(false);
  });
});

describe('design-axis alarm', () => {
  it('an ok cycle with an alarm is listed by the alarm filter, not by "not ok or flagged"', () => {
    const r = parseResults('cycle,time,status,flagged,alarm\n1,1,ok,0,0\n2,2,ok,0,1\n');
    expect(filterRows(r, 'alarm').map((x) => x.cycle)).toEqual(['2']);
    expect(filterRows(r, 'problem').map((x) => x.cycle)).toEqual([]);
  });
});
