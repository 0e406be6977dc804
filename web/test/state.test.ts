import { describe, it, expect } from 'vitest';
import { readFileSync } from 'node:fs';
import { PAPER, SHARED } from './shared';
import { rowsOfTable } from '../src/results';
import { tableFromCsv } from './table-from-csv';

const parseResults = (csv: string) => rowsOfTable(tableFromCsv(csv));
import {
  afterProjectImport, afterLogChoice, latestCycle, age, filterRows, downloadStem, readUi, chooseSelected,
  EXAMPLE_NAMES, isExampleFile,
} from '../src/state';

const paper = parseResults(readFileSync(`${PAPER}expected.csv`, 'utf8'));
const axis = parseResults(readFileSync(`${SHARED}drives/design_axis/expected.csv`, 'utf8'));
const f = (name: string) => ({ name });

describe('stale state: the example never leaks into the user\'s run', () => {
  it('importing a project drops the example\'s logs and axis, not the user\'s', () => {
    const ex = { ts: f(EXAMPLE_NAMES.ts), incl: f(EXAMPLE_NAMES.incl), axis: f(EXAMPLE_NAMES.axis) };
    const r = afterProjectImport(ex);
    expect(r.inputs).toEqual({ ts: null, incl: null, axis: null });
    expect(r.dropped).toEqual(['ts', 'incl', 'axis']);
    // the user's own files (even one called axis.xml) stay
    const mine = { ts: f('ts.csv'), incl: f(EXAMPLE_NAMES.incl), axis: f('axis.xml') };
    expect(afterProjectImport(mine)).toEqual({ inputs: { ts: f('ts.csv'), incl: null, axis: f('axis.xml') }, dropped: ['incl'] });
  });
  it('choosing a user log drops the example\'s axis', () => {
    const ex = { ts: f(EXAMPLE_NAMES.ts), incl: f(EXAMPLE_NAMES.incl), axis: f(EXAMPLE_NAMES.axis) };
    expect(afterLogChoice(ex, 'ts', f('shift3.csv'))).toEqual({ inputs: { ts: f('shift3.csv'), incl: f(EXAMPLE_NAMES.incl), axis: null }, droppedAxis: true });
    expect(afterLogChoice({ ...ex, axis: f('axis.xml') }, 'ts', f('shift3.csv')).droppedAxis).toBe(false);
    expect(isExampleFile(f('axis.xml'))).toBe(false);
  });
});

describe('guidance follows the latest cycle', () => {
  it('the latest cycle is the one with the greatest time', () => {
    expect(latestCycle(paper)?.cycle).toBe('60');
    const shuffled = parseResults('cycle,time,status\n3,2025-01-01T10:00:00Z,ok\n1,2025-01-01T12:00:00Z,ok\n2,2025-01-01T11:00:00Z,ok\n');
    expect(latestCycle(shuffled)?.cycle).toBe('1');
    // +02:00 vs Z compared as instants: 13:30+02:00 = 11:30Z is before 12:00Z
    const zones = parseResults('cycle,time,status\na,2025-01-01T13:30:00+02:00,ok\nb,2025-01-01T12:00:00Z,ok\n');
    expect(latestCycle(zones)?.cycle).toBe('b');
    expect(latestCycle([])).toBeNull();
  });
  it('keeps a chosen cycle unless following; falls back to the latest', () => {
    expect(chooseSelected(paper, '32', false)).toBe('32');
    expect(chooseSelected(paper, '32', true)).toBe('60');
    expect(chooseSelected(paper, 'nope', false)).toBe('60');
  });
  it('age of the last cycle in days, hours and minutes', () => {
    expect(age(1000, 1000 + 2 * 86400 + 3 * 3600 + 4 * 60 + 59)).toEqual({ d: 2, h: 3, m: 4 });
    expect(age(1000, 999)).toBeNull();
    expect(age(null, 5)).toBeNull();
  });
});

describe('filters are named for what they do', () => {
  it('"not ok or flagged" lists no ok cycle with an alarm; "alarm" lists exactly the alarm cycles', () => {
    expect(filterRows(paper, 'problem').map((r) => r.cycle)).toEqual(['32', '47']);
    const alarms = filterRows(axis, 'alarm').map((r) => r.cycle);
    const expected = axis.filter((r) => r.axis?.alarm === true).map((r) => r.cycle);
    expect(alarms).toEqual(expected);
    expect(alarms).toEqual(['19', '20', '21', '22', '23', '28', '29']);
    for (const r of filterRows(axis, 'problem')) expect(r.kind !== 'ok' || (r.flagged ?? 0) > 0).toBe(true);
    expect(filterRows(axis, 'all').length).toBe(axis.length);
  });
});

describe('download names carry the project and the time span', () => {
  it('project name and first–last cycle time in the log zone', () => {
    expect(downloadStem('Line 2 / east', axis, false)).toBe(`Line_2_east_${stamp(axis[0].time)}-${stamp(axis[axis.length - 1].time)}`);
    expect(downloadStem('', paper, true)).toBe('paper-example_20250916T074518-' + stamp(paper[paper.length - 1].time));
    expect(downloadStem('隧道 A', [], false)).toBe('隧道_A');
  });
});

describe('UI state over a reload', () => {
  it('reads what was saved and ignores junk', () => {
    expect(readUi(JSON.stringify({ tab: 'logs', selected: '32', follow: false, filter: 'alarm' }))).toEqual({ tab: 'logs', selected: '32', follow: false, filter: 'alarm' });
    expect(readUi('{bad')).toEqual({ tab: 'results', selected: null, follow: true, filter: 'all' });
    expect(readUi(JSON.stringify({ tab: 'x', filter: 'y' })).tab).toBe('results');
  });
});

/** an independent stamp: the digits of date and time as written */
function stamp(iso: string) {
  return iso.slice(0, 19).replace(/[-:]/g, '');
}
