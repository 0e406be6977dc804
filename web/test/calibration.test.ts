import { describe, it, expect } from 'vitest';
import { runCalibration, calibrationFactory, writtenValues, driftSeries, stepInstant, inconsistentParams, weakParams, type CalibrationCheckJson, type CalibrationCheckLike, type CalibrationProgress, type CalibrationResult } from '../src/calibration';
import { CancelledError } from '../src/pipeline';
import { CAL_DICTS, tc } from '../src/i18n-calibration';

const est = (estimate: number, sd: number) => ({ estimate, sd });

/** A check shaped like `shieldpose calibrate --json` (values made up for the helpers). */
function check(over: Partial<CalibrationCheckJson> = {}): CalibrationCheckJson {
  return {
    cycles_used: 499, cycles_rejected: 1, sigma0: 1.03, alpha: 0.001,
    parameters: {
      omega_p_deg: { project: 0.1, estimate: 0.1503, sd: 0.0008, w: 61.8, consistent: false, weak: false },
      omega_s_deg: { project: 0.1, estimate: 0.1004, sd: 0.001, w: 0.4, consistent: true, weak: false },
      theta_deg: { project: 0.1, estimate: 0.42, sd: 0.062, w: 5.2, consistent: false, weak: true },
    },
    correlation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]],
    consistent: false, effect_mm: { tail: 6.9, head: 10.8 }, warnings: [],
    cycles_eligible: 500, redundancy: 995, critical_value: 3.29, weak_sd_deg: 0.05, rejected_cycles: ['17'],
    attitude_range_deg: { pitch: 1.75, roll: 2.9 },
    written: { omega_p_deg: 0.15236, omega_s_deg: 0.0457, theta_deg: 0.09999999999999999, fixed: ['theta_deg'] },
    drift: {
      window_cycles: 100, fixed: ['theta_deg'],
      windows: [
        { first_cycle: '1', last_cycle: '100', first_time: '2025-11-03T08:00:00+02:00', last_time: '2025-11-03T08:49:30+02:00', first_t_s: 1762149600, last_t_s: 1762152570, cycles: 100, sigma0: 1, parameters: { omega_p_deg: est(0.15, 0.002), omega_s_deg: est(0.1, 0.002), theta_deg: est(0.1, 0) } },
        { first_cycle: '101', last_cycle: '200', first_time: '2025-11-03T08:50:00+02:00', last_time: '2025-11-03T09:39:30+02:00', first_t_s: 1762152600, last_t_s: 1762155570, cycles: 100, sigma0: null, parameters: null },
        { first_cycle: '201', last_cycle: '300', first_time: '2025-11-03T09:40:00+02:00', last_time: '2025-11-03T10:29:30+02:00', first_t_s: 1762155600, last_t_s: 1762158570, cycles: 100, sigma0: 1, parameters: { omega_p_deg: est(0.2, 0.002), omega_s_deg: est(0.1, 0.002), theta_deg: est(0.1, 0) } },
      ],
      step: { after_cycle: '200', after_time: '2025-11-03T09:39:30+02:00', after_t_s: 1762155570, cycles_before: 200, cycles_after: 100, jump: { omega_p_deg: est(0.05, 0.003), omega_s_deg: est(0, 0.003), theta_deg: est(0, 0) }, t: 300, critical: 13.8, significant: true },
    },
    ...over,
  };
}

class MockCheck implements CalibrationCheckLike {
  calls: string[] = [];
  ts = '';
  incl = '';
  freed = false;
  constructor(public project: string, public tsName: string, public inclName: string) {}
  pushTotalStation(c: Uint8Array) { this.calls.push('ts'); this.ts += new TextDecoder().decode(c); }
  endTotalStation() { this.calls.push('endTs'); }
  pushInclinometer(c: Uint8Array) { this.calls.push('incl'); this.incl += new TextDecoder().decode(c); }
  cycleCount() { return 7; }
  cyclesClosed() { return this.calls.filter((c) => c === 'incl').length; }
  finish(w?: number): CalibrationResult { this.calls.push(`finish:${w}`); return { check: check(), stderrText: `${this.tsName}: ok\n` }; }
  free() { this.freed = true; }
}

const tsText = 'time,point,x,y,z\n' + 'a,P1,1,2,3\n'.repeat(40);
const inclText = 'time,pitch,roll\n' + '1,0.1,0.2\n'.repeat(200);

describe('runCalibration', () => {
  it('feeds both logs whole and in order, ends the total station before the inclinometer, and frees the core', async () => {
    let m: MockCheck | null = null;
    const progress: CalibrationProgress[] = [];
    const r = await runCalibration((p, a, b) => (m = new MockCheck(p, a, b)),
      { projectJson: '{"p":1}', ts: new Blob([tsText]), tsName: 'ts.csv', incl: new Blob([inclText]), inclName: 'incl.csv', driftWindow: 50 },
      (p) => progress.push(p), { chunkBytes: 97 });
    const mock = m as unknown as MockCheck;
    expect(mock.ts).toBe(tsText);
    expect(mock.incl).toBe(inclText);
    expect(mock.project).toBe('{"p":1}');
    const end = mock.calls.indexOf('endTs');
    expect(mock.calls.slice(0, end).every((c) => c === 'ts')).toBe(true);
    expect(mock.calls.slice(end + 1, -1).every((c) => c === 'incl')).toBe(true);
    expect(mock.calls.at(-1)).toBe('finish:50');
    expect(mock.freed).toBe(true);
    expect(r.stderrText).toBe('ts.csv: ok\n');
    // progress: bytes only grow, reach the total, then the adjustment of the core's cycle count
    const total = tsText.length + inclText.length;
    const reads = progress.filter((p) => p.phase === 'read').map((p) => p.bytes);
    expect(reads).toEqual([...reads].sort((a, b) => a - b));
    expect(reads.at(-1)).toBe(total);
    expect(progress.at(-1)).toEqual({ phase: 'adjust', bytes: total, totalBytes: total, cycles: 7 });
  });

  it('stops with CancelledError between chunks and still frees the core', async () => {
    let m: MockCheck | null = null;
    let n = 0;
    await expect(runCalibration((p, a, b) => (m = new MockCheck(p, a, b)),
      { projectJson: '{}', ts: new Blob([tsText]), tsName: 't', incl: new Blob([inclText]), inclName: 'i' },
      () => {}, { chunkBytes: 50, isCancelled: () => ++n > 3 })).rejects.toBeInstanceOf(CancelledError);
    expect((m as unknown as MockCheck).freed).toBe(true);
    expect((m as unknown as MockCheck).calls).not.toContain('finish:undefined');
  });

  it('says so when the core has no calibration check', () => {
    expect(() => calibrationFactory(undefined)).toThrow(/no calibration check/);
    expect(calibrationFactory(MockCheck)('{}', 'a', 'b')).toBeInstanceOf(MockCheck);
  });
});

describe('what the view reads', () => {
  it('stores the core\'s written values, keeping the fixed (weak) ones exactly as the project has them', () => {
    const c = check();
    const { values, changed } = writtenValues(c, { omega_p_deg: 0.1, omega_s_deg: 0.1, theta_deg: 0.1 });
    expect(values).toEqual({ omega_p_deg: 0.15236, omega_s_deg: 0.0457, theta_deg: 0.1 });
    expect(changed).toEqual(['omega_p_deg', 'omega_s_deg']);
    // once stored, nothing is left to change
    expect(writtenValues(c, values).changed).toEqual([]);
  });

  it('reads the flags of the core, in the order of the unknowns', () => {
    expect(inconsistentParams(check())).toEqual(['omega_p_deg', 'theta_deg']);
    expect(weakParams(check())).toEqual(['theta_deg']);
  });

  it('places each window at the core\'s times (epoch seconds) and leaves out a failed window', () => {
    const c = check();
    const s = driftSeries(c, 'omega_p_deg');
    expect(s.map((p) => [p.first, p.last, p.estimate])).toEqual([['1', '100', 0.15], ['201', '300', 0.2]]);
    // 08:00 at +02:00 is 06:00 UTC
    expect(s[0].t0).toBe(Date.UTC(2025, 10, 3, 6, 0, 0) / 1000);
    expect(s[0].t1 - s[0].t0).toBe(49 * 60 + 30);
    expect(stepInstant(c)).toBe(Date.UTC(2025, 10, 3, 7, 39, 30) / 1000);
    // a window whose time the core could not read is left out too
    const num = check();
    num.drift.windows[0].first_t_s = null;
    expect(driftSeries(num, 'omega_p_deg').map((p) => p.first)).toEqual(['201']);
  });
});

describe('texts', () => {
  it('has every text in both languages, filled in; the Chinese ones are not the English ones', () => {
    const keys = Object.keys(CAL_DICTS.en) as (keyof typeof CAL_DICTS.en)[];
    expect(Object.keys(CAL_DICTS.zh).sort()).toEqual([...keys].sort());
    for (const k of keys) {
      const en = CAL_DICTS.en[k], zh = CAL_DICTS.zh[k];
      // the same placeholders
      expect((zh.match(/\{\w+\}/g) ?? []).sort(), k).toEqual((en.match(/\{\w+\}/g) ?? []).sort());
      if (/[a-z]{3}/i.test(en.replace(/\{\w+\}/g, ''))) expect(/[\u4e00-\u9fff]/.test(zh), k).toBe(true);
    }
    expect(tc('cal.badItem', { name: 'θ', d: '+0.3', k: '5.2' }, 'en')).toBe('θ differs by +0.3° (5.2 σ)');
    expect(tc('cal.badItem', { name: 'θ', d: '+0.3', k: '5.2' }, 'zh')).toBe('θ 相差 +0.3°（5.2 倍 σ）');
  });
});
