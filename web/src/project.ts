// The project file (formats.md "Project file"): defaults, the paper's settings, validation of
// the form and the derived shield frame (model.md §1).

export type Vec3 = [number, number, number];

export interface Prism { name: string; xyz_m: Vec3 }

export interface IsotropicTS { sigma_mm: number }
export interface PolarTS {
  station_m: Vec3;
  sigma_hz_arcsec: number;
  sigma_v_arcsec: number;
  sigma_d_mm: number;
  sigma_d_ppm: number;
}

export interface Project {
  format: 'shieldpose-project/1';
  name?: string;
  calibration: {
    tail_m: Vec3;
    head_m: Vec3;
    prisms: Prism[];
    omega_p_deg: number;
    omega_s_deg: number;
    theta_deg: number;
  };
  total_station: IsotropicTS | PolarTS;
  inclinometer: { k0: number; k1: number; start: 'median' | 'mean'; covariance: 'm-sandwich' | 'paper'; min_samples: number };
  cycles: { max_gap_s: number; margin_s: number };
  outliers: { alpha: number; exclude: boolean };
  design_axis?: { tolerance_mm: number };
  /** docs/steering.md; the core checks the ranges */
  steering?: SteeringKeys;
  model: 1 | 2;
}

/** The project's `steering` keys (formats.md 1.1; `rejoin_rings`, `trend_cycles`: ShieldPose's own). */
export interface SteeringKeys {
  ring_length_m?: number;
  ahead_rings?: number;
  min_radius_m?: number;
  max_mm_per_m?: number;
  rejoin_rings?: number;
  trend_cycles?: number;
}

export const DEFAULT_INCLINOMETER: Project['inclinometer'] = { k0: 1.5, k1: 3.0, start: 'median', covariance: 'm-sandwich', min_samples: 5 };
export const DEFAULT_CYCLES: Project['cycles'] = { max_gap_s: 120, margin_s: 0 };
export const DEFAULT_OUTLIERS: Project['outliers'] = { alpha: 0.001, exclude: true };

/** The paper's settings (Pan & Fan): mean start, eq. 11 covariance, k0 1.5, k1 3.0. */
export const PAPER_INCLINOMETER: Project['inclinometer'] = { k0: 1.5, k1: 3.0, start: 'mean', covariance: 'paper', min_samples: 5 };
export const PAPER_OUTLIERS: Project['outliers'] = { alpha: 0.001, exclude: true };

export const DEFAULT_POLAR: PolarTS = { station_m: [0, 0, 0], sigma_hz_arcsec: 1, sigma_v_arcsec: 1, sigma_d_mm: 1, sigma_d_ppm: 1.5 };

export function isPolar(ts: Project['total_station']): ts is PolarTS {
  return 'station_m' in ts;
}

export function emptyProject(): Project {
  return {
    format: 'shieldpose-project/1',
    name: '',
    calibration: {
      tail_m: [NaN, NaN, NaN],
      head_m: [NaN, NaN, NaN],
      prisms: [
        { name: 'P1', xyz_m: [NaN, NaN, NaN] },
        { name: 'P2', xyz_m: [NaN, NaN, NaN] },
        { name: 'P3', xyz_m: [NaN, NaN, NaN] },
      ],
      omega_p_deg: 0,
      omega_s_deg: 0,
      theta_deg: 0,
    },
    total_station: { sigma_mm: 1 },
    inclinometer: { ...DEFAULT_INCLINOMETER },
    cycles: { ...DEFAULT_CYCLES },
    outliers: { ...DEFAULT_OUTLIERS },
    model: 2,
  };
}

/** The keys the form edits. Other keys of the file (formats.md 1.1: `import`, `steering`,
 * `cycles.order`, `inclinometer.range_deg`, `design_axis.linear_unit`, polar `orientation_deg`, …)
 * are kept as they are and written back: the core checks every key (unknown keys, ranges, with
 * their key paths) when the run starts, one implementation of the rule. */
const OBJECTS = ['calibration', 'inclinometer', 'cycles', 'outliers', 'design_axis'];

/** Parses a project file: missing optional parts take the formats.md defaults; keys the form
 * does not edit are kept (the core checks them). Throws Error with a readable message. */
export function parseProject(text: string): Project {
  let j: unknown;
  try {
    j = JSON.parse(text);
  } catch (e) {
    throw new Error(`not valid JSON: ${(e as Error).message}`);
  }
  if (typeof j !== 'object' || j === null || Array.isArray(j)) throw new Error('the project file must be a JSON object');
  const o = j as Record<string, any>;
  if (o.format !== undefined && o.format !== 'shieldpose-project/1') throw new Error(`unsupported format "${o.format}"`);
  if (typeof o.calibration !== 'object' || o.calibration === null) throw new Error('missing "calibration"');
  for (const k of OBJECTS) {
    if (o[k] !== undefined && (typeof o[k] !== 'object' || o[k] === null)) throw new Error(`"${k}" must be an object`);
  }
  const c = o.calibration;
  const ts = o.total_station ?? { sigma_mm: 1 };
  const p: Project = {
    ...o,
    format: 'shieldpose-project/1',
    name: typeof o.name === 'string' ? o.name : '',
    calibration: {
      tail_m: c.tail_m,
      head_m: c.head_m,
      ...c,
      prisms: Array.isArray(c.prisms) ? c.prisms.map((x: any) => ({ ...x, name: String(x?.name ?? ''), xyz_m: x?.xyz_m })) : [],
      omega_p_deg: c.omega_p_deg,
      omega_s_deg: c.omega_s_deg,
      theta_deg: c.theta_deg,
    },
    // Polar without `station_m` (the rows carry their station) stays as written.
    total_station: 'station_m' in ts
      ? { ...DEFAULT_POLAR, ...ts }
      : Object.keys(DEFAULT_POLAR).some((k) => k in ts) ? ts : { ...ts, sigma_mm: ts.sigma_mm ?? 1 },
    inclinometer: { ...DEFAULT_INCLINOMETER, ...(o.inclinometer ?? {}) },
    cycles: { ...DEFAULT_CYCLES, ...(o.cycles ?? {}) },
    outliers: { ...DEFAULT_OUTLIERS, ...(o.outliers ?? {}) },
    model: o.model ?? 2,
  };
  if (o.design_axis) p.design_axis = { tolerance_mm: 50, ...o.design_axis };
  if (o.steering && typeof o.steering === 'object') p.steering = { ...o.steering };
  return p;
}

export function serializeProject(p: Project): string {
  const out: Record<string, unknown> = { ...p };
  if (!p.name) delete out.name;
  return JSON.stringify(out, null, 2) + '\n';
}

export interface Issue {
  /** dotted path of the field, e.g. calibration.prisms.1.xyz_m.0 */
  field: string;
  /** i18n key */
  key: string;
  args?: Record<string, string | number>;
}

const finite = (v: unknown): v is number => typeof v === 'number' && Number.isFinite(v);

export function validateProject(p: Project): Issue[] {
  const out: Issue[] = [];
  const need = (field: string, v: unknown, cond?: (x: number) => boolean, key = 'v.number') => {
    if (!finite(v)) out.push({ field, key: 'v.number' });
    else if (cond && !cond(v)) out.push({ field, key });
  };
  const vec = (field: string, v: unknown) => {
    if (!Array.isArray(v) || v.length !== 3) {
      out.push({ field, key: 'v.vec3' });
      return;
    }
    v.forEach((x, i) => need(`${field}.${i}`, x));
  };
  const c = p.calibration;
  vec('calibration.tail_m', c.tail_m);
  vec('calibration.head_m', c.head_m);
  const names = new Set<string>();
  c.prisms.forEach((pr, i) => {
    const n = pr.name.trim();
    if (!n) out.push({ field: `calibration.prisms.${i}.name`, key: 'v.name' });
    else if (names.has(n)) out.push({ field: `calibration.prisms.${i}.name`, key: 'v.dupName', args: { name: n } });
    names.add(n);
    vec(`calibration.prisms.${i}.xyz_m`, pr.xyz_m);
  });
  if (c.prisms.length < 2) out.push({ field: 'calibration.prisms', key: 'v.twoPrisms' });
  const angle = (x: number) => Math.abs(x) < 90;
  need('calibration.omega_p_deg', c.omega_p_deg, angle, 'v.angle');
  need('calibration.omega_s_deg', c.omega_s_deg, angle, 'v.angle');
  need('calibration.theta_deg', c.theta_deg, (x) => Math.abs(x) <= 180, 'v.angle');
  if (out.length === 0) {
    const L = dist(c.tail_m, c.head_m);
    if (!(L > 0)) out.push({ field: 'calibration.head_m', key: 'v.sameTailHead' });
  }
  const pos = (x: number) => x > 0;
  const nonneg = (x: number) => x >= 0;
  if (isPolar(p.total_station)) {
    vec('total_station.station_m', p.total_station.station_m);
    need('total_station.sigma_hz_arcsec', p.total_station.sigma_hz_arcsec, pos, 'v.positive');
    need('total_station.sigma_v_arcsec', p.total_station.sigma_v_arcsec, pos, 'v.positive');
    need('total_station.sigma_d_mm', p.total_station.sigma_d_mm, pos, 'v.positive');
    need('total_station.sigma_d_ppm', p.total_station.sigma_d_ppm, nonneg, 'v.nonnegative');
  } else {
    need('total_station.sigma_mm', p.total_station.sigma_mm, pos, 'v.positive');
  }
  const inc = p.inclinometer;
  need('inclinometer.k0', inc.k0, pos, 'v.positive');
  need('inclinometer.k1', inc.k1, (x) => x > (finite(inc.k0) ? inc.k0 : 0), 'v.k1');
  need('inclinometer.min_samples', inc.min_samples, (x) => Number.isInteger(x) && x >= 1, 'v.integer1');
  need('cycles.max_gap_s', p.cycles.max_gap_s, pos, 'v.positive');
  need('cycles.margin_s', p.cycles.margin_s, nonneg, 'v.nonnegative');
  need('outliers.alpha', p.outliers.alpha, (x) => x > 0 && x < 1, 'v.alpha');
  if (p.design_axis) need('design_axis.tolerance_mm', p.design_axis.tolerance_mm, pos, 'v.positive');
  return out;
}

const sub = (a: Vec3, b: Vec3): Vec3 => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
const dot = (a: Vec3, b: Vec3) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const cross = (a: Vec3, b: Vec3): Vec3 => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
const norm = (a: Vec3) => Math.sqrt(dot(a, a));
const dist = (a: Vec3, b: Vec3) => norm(sub(a, b));

export interface DerivedFrame {
  length_m: number;
  /** calibration pitch beta = asin(ex_z) */
  pitch_deg: number;
  /** gamma0: azimuth of the axis, from X (north) towards Y (east) */
  azimuth_deg: number;
  prisms: { name: string; shield_m: Vec3 }[];
  /** largest prism spacing */
  baseline_m: number;
  warnings: Issue[];
}

/** Shield frame of the calibration survey (model.md §1): ex = unit(H − T), ey horizontal to
 * the right, ez = ex × ey; prism shield coordinates p = Eᵀ(P − T). */
export function deriveFrame(p: Project): DerivedFrame | null {
  const c = p.calibration;
  const ok = (v: Vec3) => Array.isArray(v) && v.length === 3 && v.every(finite);
  if (!ok(c.tail_m) || !ok(c.head_m) || !c.prisms.every((x) => ok(x.xyz_m))) return null;
  const d = sub(c.head_m, c.tail_m);
  const L = norm(d);
  if (!(L > 0)) return null;
  const ex: Vec3 = [d[0] / L, d[1] / L, d[2] / L];
  const hn = Math.hypot(ex[0], ex[1]);
  if (hn < 1e-12) return null;
  const h: Vec3 = [ex[0] / hn, ex[1] / hn, 0];
  const ey: Vec3 = [-h[1], h[0], 0];
  const ez = cross(ex, ey);
  const rad = 180 / Math.PI;
  const prisms = c.prisms.map((pr) => {
    const r = sub(pr.xyz_m, c.tail_m);
    return { name: pr.name, shield_m: [dot(ex, r), dot(ey, r), dot(ez, r)] as Vec3 };
  });
  let baseline = 0;
  for (let i = 0; i < c.prisms.length; i++)
    for (let j = i + 1; j < c.prisms.length; j++) baseline = Math.max(baseline, dist(c.prisms[i].xyz_m, c.prisms[j].xyz_m));
  const warnings: Issue[] = [];
  if (c.prisms.length === 2) warnings.push({ field: 'calibration.prisms', key: 'w.twoPrisms' });
  if (c.prisms.length >= 3) {
    // thinness of the prism set: the largest distance of any prism from the line through the
    // farthest pair, over that pair's distance
    let ia = 0, ib = 1;
    for (let i = 0; i < c.prisms.length; i++)
      for (let j = i + 1; j < c.prisms.length; j++)
        if (dist(c.prisms[i].xyz_m, c.prisms[j].xyz_m) >= dist(c.prisms[ia].xyz_m, c.prisms[ib].xyz_m)) { ia = i; ib = j; }
    const a = c.prisms[ia].xyz_m, u = sub(c.prisms[ib].xyz_m, a);
    const un = norm(u);
    let off = 0;
    for (const pr of c.prisms) off = Math.max(off, un > 0 ? norm(cross(u, sub(pr.xyz_m, a))) / un : 0);
    const ratio = un > 0 ? off / un : 0;
    if (ratio < 0.1) warnings.push({ field: 'calibration.prisms', key: 'w.collinear', args: { ratio: ratio.toFixed(3) } });
  }
  if (baseline < 1.0) warnings.push({ field: 'calibration.prisms', key: 'w.shortBaseline', args: { b: baseline.toFixed(3) } });
  if (L < 2.0) warnings.push({ field: 'calibration.head_m', key: 'w.shortShield', args: { L: L.toFixed(3) } });
  return { length_m: L, pitch_deg: Math.asin(Math.max(-1, Math.min(1, ex[2]))) * rad, azimuth_deg: ((Math.atan2(ex[1], ex[0]) * rad) % 360 + 360) % 360, prisms, baseline_m: baseline, warnings };
}
