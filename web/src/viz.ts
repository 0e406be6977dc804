// Pure logic behind the design-axis plots, the guidance view and the inclinometer cloud: the
// per-cycle figures (built from the core's typed results in results.ts), the 95 %
// ellipse of the robust estimate, the weight colours, the tolerance band data and the guidance
// geometry. No DOM here, so that Vitest covers it in Node.

/** χ²(2) 95 % quantile: the 95 % confidence ellipse of a 2-D normal estimate. */
export const CHI2_2_95 = 5.991;

export interface Dev { chainage_m: number; hdev_mm: number; vdev_mm: number; sd_hdev_mm: number; sd_vdev_mm: number }
export interface CycleAxis { cycle: string; tail: Dev | null; head: Dev | null; alarm: boolean | null }
export interface AxisInfo { source: string; start_chainage_m?: number; end_chainage_m?: number; tolerance_mm: number }
export interface RobustInfo {
  estimate: [number, number];
  D0: [[number, number], [number, number]];
  sigmaD: number | null;
  nRejected: number | null;
  nDown: number | null;
  /** [pitch, roll] of each sample, when the core kept them for this cycle */
  samples: [number, number][] | null;
  weights: number[] | null;
  /** set on a compact copy whose samples stay with the worker: whether the core kept any */
  hasSamples?: boolean;
}
/** The global test of a cycle's σ0² (formats.md 1.1; `solved.global_test`). */
export interface GlobalTestInfo { redundancy: number; sigma0_sq: number; lower: number; upper: number; passed: boolean }
/** A standard (1σ) ellipse in plan: semi-axes in mm, azimuth of the major axis in degrees from
 * north (x) towards east (y) (`solved.ellipses.tail|head`). */
export interface PlanEllipse { a_mm: number; b_mm: number; azimuth_deg: number }
export interface CycleQuality {
  global: GlobalTestInfo | null;
  /** plan positions [x north, y east] (m) and standard ellipses of tail and head */
  tailXY: [number, number] | null;
  headXY: [number, number] | null;
  tail: PlanEllipse | null;
  head: PlanEllipse | null;
  /** the w-test's critical value c and the MDB's non-centrality δ0 (`solved.critical_value`, `.delta0`) */
  critical: number | null;
  delta0: number | null;
  /** the significance α of those tests (`solved.alpha`) */
  alpha: number | null;
}
export interface CycleInfo {
  cycle: string;
  quality?: CycleQuality | null;
  status: string;
  pitch: number | null;
  roll: number | null;
  yaw: number | null;
  axis: CycleAxis | null;
  robust: RobustInfo | null;
}
export interface Report { axis: AxisInfo | null; cycles: CycleInfo[]; byCycle: Map<string, CycleInfo> }


// ---------------------------------------------------------------- ellipse

export interface Ellipse {
  center: [number, number];
  /** semi-axes (same unit as the centre), major first */
  semi: [number, number];
  /** angle of the major axis from the first coordinate axis, radians */
  angle: number;
  points: [number, number][];
}

/** The confidence ellipse of an estimate with covariance D (2×2, symmetric): the points with
 * (x−c)ᵀ D⁻¹ (x−c) = k, k = χ²₂ quantile (95 %: 5.991). */
export function confidenceEllipse(center: [number, number], D: [[number, number], [number, number]], k = CHI2_2_95, n = 72): Ellipse {
  const a = D[0][0], b = (D[0][1] + D[1][0]) / 2, c = D[1][1];
  const m = (a + c) / 2, r = Math.hypot((a - c) / 2, b);
  const l1 = Math.max(m + r, 0), l2 = Math.max(m - r, 0);
  const angle = r === 0 ? 0 : 0.5 * Math.atan2(2 * b, a - c);
  const s1 = Math.sqrt(k * l1), s2 = Math.sqrt(k * l2);
  const ca = Math.cos(angle), sa = Math.sin(angle);
  const points: [number, number][] = [];
  for (let i = 0; i <= n; i++) {
    const f = (2 * Math.PI * i) / n;
    const u = s1 * Math.cos(f), v = s2 * Math.sin(f);
    points.push([center[0] + ca * u - sa * v, center[1] + sa * u + ca * v]);
  }
  return { center, semi: [s1, s2], angle, points };
}

/** The outline of a plan ellipse (semi-axes a ≥ b in px, major axis at `azimuth_deg` from north
 * towards east) around `center` in SVG coordinates (north up = −y, east right = +x):
 * p(f) = c + a·cos f·u + b·sin f·v with u = (sin az, −cos az), v = (cos az, sin az). */
export function planEllipsePoints(center: [number, number], a: number, b: number, azimuth_deg: number, n = 72): [number, number][] {
  const az = (azimuth_deg * Math.PI) / 180;
  const u = [Math.sin(az), -Math.cos(az)], v = [Math.cos(az), Math.sin(az)];
  const out: [number, number][] = [];
  for (let i = 0; i <= n; i++) {
    const f = (2 * Math.PI * i) / n, ca = a * Math.cos(f), sb = b * Math.sin(f);
    out.push([center[0] + ca * u[0] + sb * v[0], center[1] + ca * u[1] + sb * v[1]]);
  }
  return out;
}

/** SVG path data of a closed polyline. */
export function pathOf(points: [number, number][]): string {
  return points.map(([x, y], i) => `${i ? 'L' : 'M'}${x.toFixed(2)} ${y.toFixed(2)}`).join('') + 'Z';
}

// ---------------------------------------------------------------- weights

export type WeightClass = 'full' | 'down' | 'rejected';
export const WEIGHT_COLORS = { full: '#1d4ed8', rejected: '#dc2626', downLow: [194, 65, 12] as const, downHigh: [250, 204, 21] as const };

export function weightClass(w: number): WeightClass {
  if (!(w > 1e-12)) return 'rejected';
  if (w >= 1 - 1e-9) return 'full';
  return 'down';
}

const hex2 = (v: number) => Math.round(Math.min(255, Math.max(0, v))).toString(16).padStart(2, '0');

/** 1 → blue (full weight), 0 → red (rejected), in between → dark orange (w near 0) to yellow
 * (w near 1), so that a down-weighted sample is never mistaken for either end. */
export function weightColor(w: number): string {
  const k = weightClass(w);
  if (k === 'full') return WEIGHT_COLORS.full;
  if (k === 'rejected') return WEIGHT_COLORS.rejected;
  const [lo, hi] = [WEIGHT_COLORS.downLow, WEIGHT_COLORS.downHigh];
  return '#' + [0, 1, 2].map((i) => hex2(lo[i] + (hi[i] - lo[i]) * w)).join('');
}

export function weightCounts(weights: number[]): Record<WeightClass, number> {
  const out = { full: 0, down: 0, rejected: 0 };
  for (const w of weights) out[weightClass(w)]++;
  return out;
}

// ---------------------------------------------------------------- deviation along chainage

export interface DeviationData {
  /** chainage (m), ascending; each entry is the tail or the head point of one cycle */
  x: number[];
  tail: (number | null)[];
  head: (number | null)[];
  /** the cycle of each x entry */
  cycleAt: string[];
  /** indices into x of points of alarm cycles */
  alarmIdx: number[];
  band: [number, number];
  /** y range that always shows the band with a margin */
  range: [number, number];
}

export function deviationData(cycles: CycleAxis[], which: 'h' | 'v', tolerance_mm: number): DeviationData {
  const pts: { x: number; v: number; head: boolean; cycle: string; alarm: boolean }[] = [];
  for (const c of cycles) {
    for (const [d, head] of [[c.tail, false], [c.head, true]] as const) {
      if (!d) continue;
      pts.push({ x: d.chainage_m, v: which === 'h' ? d.hdev_mm : d.vdev_mm, head, cycle: c.cycle, alarm: c.alarm === true });
    }
  }
  pts.sort((a, b) => a.x - b.x);
  const tol = Math.abs(tolerance_mm);
  let lo = -tol * 1.2, hi = tol * 1.2;
  for (const p of pts) {
    lo = Math.min(lo, p.v);
    hi = Math.max(hi, p.v);
  }
  const pad = (hi - lo) * 0.04;
  return {
    x: pts.map((p) => p.x),
    tail: pts.map((p) => (p.head ? null : p.v)),
    head: pts.map((p) => (p.head ? p.v : null)),
    cycleAt: pts.map((p) => p.cycle),
    alarmIdx: pts.flatMap((p, i) => (p.alarm ? [i] : [])),
    band: [-tol, tol],
    range: [lo - pad, hi + pad],
  };
}

// ---------------------------------------------------------------- guidance geometry

const NICE = [1, 1.5, 2, 2.5, 3, 4, 5, 7.5];

/** The smallest "nice" number ≥ v (1, 1.5, 2, 2.5, 3, 4, 5, 7.5 × 10ⁿ). */
export function niceCeil(v: number): number {
  if (!(v > 0)) return 1;
  const e = Math.floor(Math.log10(v));
  for (let k = e - 1; k <= e + 1; k++) for (const m of NICE) if (m * 10 ** k >= v * (1 - 1e-12)) return m * 10 ** k;
  return 10 ** (e + 1);
}

export interface Mark { hdev_mm: number; vdev_mm: number; sd_h: number; sd_v: number; x: number; y: number; ex: number; ey: number; offScale: boolean }
export interface Guidance {
  size: number;
  cx: number;
  cy: number;
  /** half width of the plotted area, mm */
  half_mm: number;
  /** px per mm */
  scale: number;
  tol_px: number;
  ticks_mm: number[];
  tail: Mark | null;
  head: Mark | null;
}

/** Geometry of the guidance crosshair in a size×size box with the given margin: the scale shows
 * the tolerance square and both marks (never more than 4× the tolerance: a mark beyond that is
 * pinned to the edge and flagged off-scale). hdev is to the right, vdev up (SVG y grows down). */
export function guidanceGeometry(tail: Dev | null, head: Dev | null, tolerance_mm: number, size = 400, margin = 46): Guidance {
  // the run's tolerance (the core checks it is > 0)
  const tol = Math.abs(tolerance_mm);
  let need = tol * 1.25;
  for (const d of [tail, head]) if (d) need = Math.max(need, (Math.max(Math.abs(d.hdev_mm) + d.sd_hdev_mm, Math.abs(d.vdev_mm) + d.sd_vdev_mm)) * 1.12);
  const half_mm = niceCeil(Math.min(need, tol * 4));
  const cx = size / 2, cy = size / 2;
  const scale = (size / 2 - margin) / half_mm;
  const lim = half_mm * 1.04;
  const mark = (d: Dev | null): Mark | null => {
    if (!d) return null;
    const h = Math.max(-lim, Math.min(lim, d.hdev_mm)), v = Math.max(-lim, Math.min(lim, d.vdev_mm));
    return {
      hdev_mm: d.hdev_mm, vdev_mm: d.vdev_mm, sd_h: d.sd_hdev_mm, sd_v: d.sd_vdev_mm,
      x: cx + h * scale, y: cy - v * scale, ex: d.sd_hdev_mm * scale, ey: d.sd_vdev_mm * scale,
      offScale: h !== d.hdev_mm || v !== d.vdev_mm,
    };
  };
  const ticks_mm = niceTicks(-half_mm, half_mm, 6).filter((v) => v !== 0 && Math.abs(v) <= half_mm * (1 + 1e-9));
  return { size, cx, cy, half_mm, scale, tol_px: tol * scale, ticks_mm, tail: mark(tail), head: mark(head) };
}

// ---------------------------------------------------------------- axis ticks

/** About n round tick values covering [lo, hi]. */
export function niceTicks(lo: number, hi: number, n = 5): number[] {
  if (!(hi > lo)) return [lo];
  const raw = (hi - lo) / n;
  const e = 10 ** Math.floor(Math.log10(raw));
  const step = [1, 2, 2.5, 5, 10].map((m) => m * e).find((s) => s >= raw * (1 - 1e-9)) ?? 10 * e;
  const out: number[] = [];
  // by index, so that the ticks carry no accumulated rounding (0.6 + 3 × 0.01 ≠ 0.63)
  for (let k = Math.ceil(lo / step - 1e-9); k * step <= hi + step * 1e-9; k++) out.push(k === 0 ? 0 : Number((k * step).toPrecision(12)));
  return out;
}

/** decimals needed to tell ticks `step` apart */
export function tickDecimals(ticks: number[]): number {
  if (ticks.length < 2) return 2;
  const step = Math.abs(ticks[1] - ticks[0]);
  for (let d = 0; d < 8; d++) {
    const k = step * 10 ** d;
    if (Math.abs(k - Math.round(k)) < 1e-6 * Math.max(1, k)) return d;
  }
  return 8;
}

/** +12.3 / −4.5 / 0.0 (a true minus sign; no sign when it rounds to zero) */
export function signed(v: number, d = 1): string {
  const s = Math.abs(v).toFixed(d);
  if (Number(s) === 0) return s;
  return (v > 0 ? '+' : '−') + s;
}
