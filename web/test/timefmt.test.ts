import { describe, it, expect } from 'vitest';
import { parseLogTime, runZone, formatInstant, tickLabel, displayTime, fileStamp, zoneLabel } from '../src/timefmt';

describe('one time display: the log zone, 24-hour, ISO-like', () => {
  it('reads the zone from the text and keeps the wall clock as written', () => {
    expect(parseLogTime('2025-11-03T15:05:18.45+02:00')).toEqual({ date: '2025-11-03', time: '15:05:18.45', offsetMin: 120, zone: 'UTC+02:00' });
    expect(parseLogTime('2025-09-16T07:45:18.85Z')).toEqual({ date: '2025-09-16', time: '07:45:18.85', offsetMin: 0, zone: 'UTC' });
    // zone-less ISO times are UTC (formats.md)
    expect(parseLogTime('2025-09-16 23:59:59')?.zone).toBe('UTC');
    expect(parseLogTime('-0530')).toBeNull();
    expect(parseLogTime('1234.5')).toBeNull();
    expect(zoneLabel(-330)).toBe('UTC−05:30');
  });
  it('formats instants in a fixed offset whatever the device zone (13:05:18Z = 15:05:18 at +02:00)', () => {
    const t = Date.UTC(2025, 10, 3, 13, 5, 18, 450) / 1000;
    expect(formatInstant(t, 120)).toBe('2025-11-03 15:05:18.45 UTC+02:00');
    expect(formatInstant(t, 0)).toBe('2025-11-03 13:05:18.45 UTC');
    // across midnight: 23:30Z at +02:00 is 01:30 the next day
    expect(formatInstant(Date.UTC(2025, 11, 31, 23, 30) / 1000, 120, false)).toBe('2026-01-01 01:30:00');
    expect(formatInstant(Date.UTC(2025, 0, 1, 0, 0) / 1000, -330, true)).toBe('2024-12-31 18:30:00 UTC−05:30');
  });
  it('ticks are 24-hour (no AM/PM) at every span', () => {
    const t = Date.UTC(2025, 10, 3, 13, 5, 18) / 1000;
    expect(tickLabel(t, 120, 600)).toBe('15:05:18');
    expect(tickLabel(t, 120, 3600)).toBe('15:05');
    expect(tickLabel(t, 120, 5 * 86400)).toBe('11-03 15:05');
  });
  it('a run zone, the table text and file stamps', () => {
    expect(runZone(['', '2025-11-03T15:05:18+02:00', '2025-11-03T16:00:00+02:00'])).toEqual({ offsetMin: 120, zone: 'UTC+02:00', mixed: false });
    expect(runZone(['2025-11-03T15:05:18+02:00', '2025-11-03T16:00:00Z'])?.mixed).toBe(true);
    // rows of the same zone text, then one of another zone of the same length, then back
    const z = Array.from({ length: 50 }, (_, i) => `2025-11-03T15:${String(i).padStart(2, '0')}:18.45Z`);
    expect(runZone(z)).toEqual({ offsetMin: 0, zone: 'UTC', mixed: false });
    expect(runZone([...z, '2025-11-03T15:05:18+01:00', ...z])?.mixed).toBe(true);
    expect(runZone([...z, '2025-11-03T16:05:18.4+00:00'])?.mixed).toBe(false);
    expect(runZone(['2025-11-03T15:05:18-05:30', '2025-11-03T15:05:18+05:30'])?.mixed).toBe(true);
    expect(runZone(['12.5', '13'])).toBeNull();
    expect(displayTime('2025-11-03T15:05:18.45+02:00')).toBe('2025-11-03 15:05:18.45');
    expect(displayTime('2025-11-03T15:05:18.45+02:00', true)).toBe('2025-11-03 15:05:18.45 UTC+02:00');
    expect(displayTime('12.5')).toBe('12.5');
    expect(fileStamp('2025-11-03T15:05:18.45+02:00')).toBe('20251103T150518');
    expect(fileStamp('12.5')).toBe('t12.5');
  });
});
