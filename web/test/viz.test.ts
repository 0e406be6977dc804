import { describe, it, expect } from 'vitest';
import {
  CHI2_2_95, confidenceEllipse, weightClass, weightColor, weightCounts, WEIGHT_COLORS, deviationData, guidanceGeometry,
  niceCeil, niceTicks, tickDecimals, signed, type CycleAxis, type Dev,
} from '../src/viz';

const dev = (chainage_m: number, hdev_mm: number, vdev_mm: number, sd = 1): Dev => ({ chainage_m, hdev_mm, vdev_mm, sd_hdev_mm: sd, sd_vdev_mm: sd });
/** (x−c)ᵀ D⁻¹ (x−c) */
const mahal = (p: [number, number], c: [number, number], D: number[][]) => {
  const det = D[0][0] * D[1][1] - D[0][1] * D[1][0];
  const dx = p[0] - c[0], dy = p[1] - c[1];
  return (D[1][1] * dx * dx - 2 * D[0][1] * dx * dy + D[0][0] * dy * dy) / det;
};

describe('95 % ellipse from D0', () => {
  it('is a circle of radius sqrt(5.991)·σ for D0 = σ²·I', () => {
    const e = confidenceEllipse([1, 2], [[4, 0], [0, 4]]);
    expect(e.semi[0]).toBeCloseTo(2 * Math.sqrt(CHI2_2_95), 12);
    expect(e.semi[1]).toBeCloseTo(2 * Math.sqrt(CHI2_2_95), 12);
    for (const p of e.points) expect(Math.hypot(p[0] - 1, p[1] - 2)).toBeCloseTo(2 * Math.sqrt(5.991), 10);
  });
  it('has its axes along the eigenvectors of a correlated D0, every point on the χ² contour', () => {
    const D: [[number, number], [number, number]] = [[4.5851136527259365e-7, -7.888570042879829e-8], [-7.88857004287983e-8, 5.691562489418265e-7]];
    const c: [number, number] = [1.0785931235889241, -0.11150398433235163];
    const e = confidenceEllipse(c, D);
    for (const p of e.points) expect(mahal(p, c, D)).toBeCloseTo(CHI2_2_95, 8);
    // λ of [[a,b],[b,c]]
    const a = D[0][0], b = D[0][1], d = D[1][1];
    const l1 = (a + d) / 2 + Math.hypot((a - d) / 2, b), l2 = (a + d) / 2 - Math.hypot((a - d) / 2, b);
    expect(e.semi[0]).toBeCloseTo(Math.sqrt(CHI2_2_95 * l1), 14);
    expect(e.semi[1]).toBeCloseTo(Math.sqrt(CHI2_2_95 * l2), 14);
    // major axis direction: D·v = λ1·v
    const v = [Math.cos(e.angle), Math.sin(e.angle)];
    expect(a * v[0] + b * v[1]).toBeCloseTo(l1 * v[0], 18);
    expect(b * v[0] + d * v[1]).toBeCloseTo(l1 * v[1], 18);
    expect(e.points.length).toBe(73);
    expect(e.points[0][0]).toBeCloseTo(e.points[72][0], 14);
  });
  it('is elongated along x for a larger first variance, and degenerates without NaN', () => {
    const e = confidenceEllipse([0, 0], [[9, 0], [0, 1]]);
    expect(e.angle).toBe(0);
    expect(e.semi[0] / e.semi[1]).toBeCloseTo(3, 12);
    const z = confidenceEllipse([0, 0], [[0, 0], [0, 0]]);
    expect(z.semi).toEqual([0, 0]);
    expect(z.points.every(([x, y]) => x === 0 && y === 0)).toBe(true);
  });
});

describe('weight → colour', () => {
  it('classifies 1 as full, 0 as rejected and everything between as down-weighted', () => {
    expect(weightClass(1)).toBe('full');
    expect(weightClass(0)).toBe('rejected');
    expect(weightClass(0.5)).toBe('down');
    expect(weightClass(0.999)).toBe('down');
    expect(weightClass(1e-3)).toBe('down');
    expect(weightClass(NaN)).toBe('rejected');
    expect(weightCounts([1, 1, 0.3, 0, 1])).toEqual({ full: 3, down: 1, rejected: 1 });
  });
  it('maps the ends to blue and red and the middle to a ramp distinct from both', () => {
    expect(weightColor(1)).toBe(WEIGHT_COLORS.full);
    expect(weightColor(0)).toBe(WEIGHT_COLORS.rejected);
    expect(weightColor(0.5)).toMatch(/^#[0-9a-f]{6}$/);
    expect(weightColor(1e-9)).toBe('#c2410c');
    expect(weightColor(0.999999)).toBe('#facc15');
    const mid = weightColor(0.5);
    expect(mid).not.toBe(WEIGHT_COLORS.full);
    expect(mid).not.toBe(WEIGHT_COLORS.rejected);
    expect(weightColor(0.25)).not.toBe(weightColor(0.75));
  });
});

describe('tolerance band data along chainage', () => {
  const cycles: CycleAxis[] = [
    { cycle: '2', tail: dev(2004, 10, -5), head: dev(2011.5, -60, 20), alarm: true },
    { cycle: '1', tail: dev(2000, 12, -4), head: dev(2007.5, 5, 3), alarm: false },
    { cycle: '3', tail: null, head: null, alarm: null },
    { cycle: '4', tail: dev(2008, 1, 2), head: null, alarm: false },
  ];
  it('sorts tail and head points by chainage, each in its own series', () => {
    const d = deviationData(cycles, 'h', 50);
    expect(d.x).toEqual([2000, 2004, 2007.5, 2008, 2011.5]);
    expect(d.tail).toEqual([12, 10, null, 1, null]);
    expect(d.head).toEqual([null, null, 5, null, -60]);
    expect(d.cycleAt).toEqual(['1', '2', '1', '4', '2']);
    expect(d.alarmIdx).toEqual([1, 4]);
    expect(d.band).toEqual([-50, 50]);
  });
  it('keeps the band and every point in the y range', () => {
    const h = deviationData(cycles, 'h', 50);
    expect(h.range[0]).toBeLessThan(-60);
    expect(h.range[1]).toBeGreaterThan(60);
    const v = deviationData(cycles, 'v', 25);
    expect(v.tail).toEqual([-4, -5, null, 2, null]);
    expect(v.band).toEqual([-25, 25]);
    expect(v.range[0]).toBeLessThan(-30);
    expect(v.range[1]).toBeGreaterThan(30);
  });
  it('is empty without deviations', () => {
    expect(deviationData([{ cycle: '1', tail: null, head: null, alarm: null }], 'h', 50).x).toEqual([]);
  });
});

describe('guidance geometry', () => {
  it('puts +hdev to the right and +vdev up, on a nice scale that shows the tolerance', () => {
    const g = guidanceGeometry(dev(2000, -7, -0.3, 0.8), dev(2007.5, 30, 20, 1.7), 50, 400, 46);
    expect(g.half_mm).toBe(75); // 1.25 × 50 = 62.5 → 75
    expect(g.scale).toBeCloseTo((200 - 46) / 75, 12);
    expect(g.tol_px).toBeCloseTo(50 * g.scale, 12);
    expect(g.head!.x).toBeGreaterThan(g.cx);
    expect(g.head!.y).toBeLessThan(g.cy);
    expect(g.tail!.x).toBeLessThan(g.cx);
    expect(g.tail!.y).toBeGreaterThan(g.cy);
    expect(g.head!.x).toBeCloseTo(200 + 30 * g.scale, 12);
    expect(g.head!.y).toBeCloseTo(200 - 20 * g.scale, 12);
    expect(g.head!.ex).toBeCloseTo(1.7 * g.scale, 12);
    expect(g.head!.offScale).toBe(false);
    expect(g.ticks_mm).toEqual([-75, -50, -25, 25, 50, 75]);
  });
  it('grows with the deviations, up to 4 × tolerance, and pins a mark beyond to the edge', () => {
    expect(guidanceGeometry(dev(0, 90, 0, 1), null, 50).half_mm).toBe(150); // 91 × 1.12 = 101.9 → 150
    const g = guidanceGeometry(dev(0, -1000, 500, 1), dev(0, 0, 0), 50, 400, 46);
    expect(g.half_mm).toBe(200);
    expect(g.tail!.offScale).toBe(true);
    expect(g.tail!.x).toBeCloseTo(200 - 200 * 1.04 * g.scale, 9);
    expect(g.tail!.y).toBeCloseTo(200 - 200 * 1.04 * g.scale, 9);
    expect(g.tail!.hdev_mm).toBe(-1000);
    expect(g.head!.offScale).toBe(false);
  });
  it('handles missing marks', () => {
    const g = guidanceGeometry(null, null, 50);
    expect(g.tail).toBeNull();
    expect(g.head).toBeNull();
    expect(g.half_mm).toBe(75);
  });
  it('nice numbers, ticks and signs', () => {
    expect([0.7, 1, 1.1, 2.2, 62.5, 101.9, 260, 0.0031].map(niceCeil)).toEqual([0.75, 1, 1.5, 2.5, 75, 150, 300, 0.004]);
    expect(niceTicks(0.6, 0.64, 4)).toEqual([0.6, 0.61, 0.62, 0.63, 0.64]);
    expect(niceTicks(-75, 75, 6)).toEqual([-75, -50, -25, 0, 25, 50, 75]);
    expect(niceTicks(-80, 80, 6)).toEqual([-50, 0, 50]);
    expect(tickDecimals([0.6, 0.61])).toBe(2);
    expect(tickDecimals([-75, -50])).toBe(0);
    expect(tickDecimals([0.6, 0.625])).toBe(3);
    expect(tickDecimals([-37.5, 0])).toBe(1);
    expect(signed(12.345)).toBe('+12.3');
    expect(signed(-4.56)).toBe('−4.6');
    expect(signed(-0.01)).toBe('0.0');
  });
});
