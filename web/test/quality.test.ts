import { describe, it, expect } from 'vitest';
import { planEllipsePoints, pathOf } from '../src/viz';
import { detailOf } from '../src/results';
import { tableFromCsv } from './table-from-csv';

describe('plan ellipse outline', () => {
  it('lies on the 1σ ellipse of the covariance it was built from (x north, y east)', () => {
    for (const [a, b, az] of [[3, 1, 30], [2, 0.5, 135], [1.5, 1.5, 0], [4, 0.2, 90]]) {
      // covariance in (north, east) with the major axis at azimuth az: Q = R diag(a², b²) Rᵀ
      const r = (az * Math.PI) / 180, c = Math.cos(r), s = Math.sin(r);
      const qnn = a * a * c * c + b * b * s * s, qee = a * a * s * s + b * b * c * c, qne = (a * a - b * b) * s * c;
      const det = qnn * qee - qne * qne;
      const center: [number, number] = [100, 50];
      const pts = planEllipsePoints(center, a, b, az, 36);
      expect(pts.length).toBe(37);
      let far = 0, farDir = 0;
      for (const [x, y] of pts) {
        const e = x - center[0], n = -(y - center[1]); // SVG: east right, north up
        // nᵀ Q⁻¹ n = 1 on the standard ellipse
        const m = (qee * n * n - 2 * qne * n * e + qnn * e * e) / det;
        expect(m).toBeCloseTo(1, 10);
        const d = Math.hypot(n, e);
        if (d > far) { far = d; farDir = ((Math.atan2(e, n) * 180) / Math.PI + 360) % 180; }
      }
      expect(far).toBeCloseTo(a, 10);
      if (a > b) expect(farDir).toBeCloseTo(az % 180, 6);
    }
  });
  it('writes a closed SVG path through the points', () => {
    expect(pathOf([[0, 0], [1.234, 5], [2, 3.006]])).toBe('M0.00 0.00L1.23 5.00L2.00 3.01Z');
  });
});

describe('quality figures from the core (the global test etc.: results.test.ts)', () => {
  it('reads mdb and the external reliability of the residuals CSV (formats.md 1.1), empty as null', () => {
    const csv = 'cycle,observation,unit,residual,w,redundancy,flagged,mdb,ext_tail_mm,ext_head_mm\n'
      + '1,P1.x,mm,0.5,0.2,0.4,0,5.7172,1.7439,4.6877\n1,P2.x,mm,0.1,,,1,,,\n';
    const rows = detailOf(tableFromCsv('cycle,time,status\n1,1,ok\n', csv), 0).residuals;
    expect([rows[0].mdb, rows[0].extTail, rows[0].extHead]).toEqual([5.7172, 1.7439, 4.6877]);
    expect([rows[1].mdb, rows[1].extTail, rows[1].extHead, rows[1].excluded]).toEqual([null, null, null, true]);
  });
});
