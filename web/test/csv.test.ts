import { describe, it, expect } from 'vitest';
import { readFileSync } from 'node:fs';
import { PAPER } from './shared';
import { parseResults, parseResiduals, parseStderr, rejectedByReason, reasonKind, splitCsvLine, parseTime, statusCounts } from '../src/csv';

const EX = PAPER;
const results = readFileSync(`${EX}expected.csv`, 'utf8');
const residuals = readFileSync(`${EX}expected_residuals.csv`, 'utf8');
const stderr = readFileSync(`${EX}expected_stderr.txt`, 'utf8');

describe('results CSV', () => {
  const rows = parseResults(results);
  it('reads every cycle with its status and numbers', () => {
    expect(rows).toHaveLength(60);
    expect(rows[0].cycle).toBe('1');
    expect(rows[0].pitch).toBeCloseTo(0.5491058005675211, 12);
    expect(rows[0].tail).toEqual([28176.826757311363, 23357.424792782826, -8.651043774453905]);
    expect(rows[0].inclRejected).toBe(6);
    const c32 = rows.find((r) => r.cycle === '32')!;
    expect(c32.kind).toBe('prism-excluded');
    expect(c32.excluded).toBe('P2');
    const c47 = rows.find((r) => r.cycle === '47')!;
    expect(c47.kind).toBe('prisms-only');
    expect(c47.inclSamples).toBe(0);
    expect(c47.inclRejected).toBeNull();
  });
  it('counts statuses', () => {
    expect(statusCounts(rows)).toEqual({ ok: 58, 'prisms-only': 1, 'prism-excluded': 1, error: 0 });
  });
  it('keeps error cycles with empty solution fields', () => {
    const r = parseResults('cycle,time,status,prisms,excluded,incl_samples,incl_rejected,tail_x,tail_y,tail_z,pitch_deg\n59,52961.45,error: too few prisms,2,,0,,,,,\n');
    expect(r[0].kind).toBe('error');
    expect(r[0].tail).toBeNull();
    expect(r[0].pitch).toBeNull();
    expect(r[0].t).toBe(52961.45);
  });
});

describe('residuals CSV', () => {
  const m = parseResiduals(residuals);
  it('groups by cycle; excluded prisms have empty w and redundancy and are flagged', () => {
    expect(m.size).toBe(60);
    const c32 = m.get('32')!;
    const p2 = c32.filter((r) => r.observation.startsWith('P2.'));
    expect(p2).toHaveLength(3);
    expect(p2.every((r) => r.excluded && r.flagged && r.w === null)).toBe(true);
    expect(m.get('47')!.some((r) => r.observation.startsWith('incl.'))).toBe(false);
  });
});

describe('stderr text', () => {
  const s = parseStderr(stderr);
  it('reads the located rejected rows', () => {
    expect(s.rejected.map((r) => `${r.path}:${r.line}:${r.column}`)).toEqual(['ts.csv:69:point', 'incl.csv:4325:roll', 'incl.csv:12350:time']);
    expect(s.rejected[0].reason).toBe("unknown prism 'P9'");
  });
  it('reads the summary lines', () => {
    expect(s.files).toEqual([
      { path: 'ts.csv', read: 180, accepted: 179, rejected: 1, outside: null },
      { path: 'incl.csv', read: 17868, accepted: 17866, rejected: 2, outside: 12647 },
    ]);
  });
  it('reads cycle errors, whole-row problems and paths with colons', () => {
    const t = parseStderr('cycle 59: fewer than 2 prisms and no inclinometer\nC:/logs/ts.csv:12:-: more fields than the header\nts.csv: 3 rows read, 2 accepted, 1 rejected\n');
    expect(t.cycleErrors).toEqual([{ cycle: '59', reason: 'fewer than 2 prisms and no inclinometer' }]);
    expect(t.rejected[0]).toMatchObject({ path: 'C:/logs/ts.csv', line: 12, column: '-' });
    expect(t.files[0].outside).toBeNull();
  });
  it('groups rejected rows by reason', () => {
    const t = parseStderr("a.csv:3:x: unparsable number 'abc'\na.csv:9:x: unparsable number '1..2'\na.csv:11:time: time 2025-01-01T00:00:00Z is earlier than the previous accepted row\n");
    expect(rejectedByReason(t.rejected)).toEqual([
      { path: 'a.csv', column: 'x', kind: 'unparsable number …', count: 2 },
      { path: 'a.csv', column: 'time', kind: 'time … is earlier than the previous accepted row', count: 1 },
    ]);
    expect(reasonKind("unknown prism 'P9'")).toBe('unknown prism …');
  });
});

describe('CSV details', () => {
  it('splits quoted fields', () => {
    expect(splitCsvLine('1,"say ""hi""",3')).toEqual(['1', 'say "hi"', '3']);
    expect(splitCsvLine('1,"a,b",')).toEqual(['1', 'a,b', '']);
  });
  it('reads ISO and numeric times', () => {
    expect(parseTime('2025-09-16T07:45:18.85Z')).toBeCloseTo(Date.UTC(2025, 8, 16, 7, 45, 18, 850) / 1000, 6);
    expect(parseTime('2025-09-16T09:45:18+02:00')).toBe(Date.UTC(2025, 8, 16, 7, 45, 18) / 1000);
    expect(parseTime('2025-09-16 07:45:18')).toBe(Date.UTC(2025, 8, 16, 7, 45, 18) / 1000);
    expect(parseTime('52961.45')).toBe(52961.45);
    expect(parseTime('')).toBeNull();
  });
});
