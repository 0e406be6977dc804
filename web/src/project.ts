// The project file (formats.md "Project file") as the form edits it: a typed view of the core's
// `ProjectJson`. The defaults, the checks and the derived shield frame come from the core through
// wasm (crate/src/pipeline/project_form.rs: `projectDefaults`, `projectParse`, `projectCheck`);
// nothing here decides what a valid project is.
import { core, type CoreMessage } from './core';

export type { CoreMessage };

export type Vec3 = [number, number, number];

export interface Prism { name: string; xyz_m: Vec3 }

export interface IsotropicTS { sigma_mm?: number }
export interface PolarTS {
  station_m: Vec3;
  sigma_hz_arcsec: number;
  sigma_v_arcsec: number;
  sigma_d_mm: number;
  sigma_d_ppm: number;
}

export interface Inclinometer { k0: number; k1: number; start: 'median' | 'mean'; covariance: 'm-sandwich' | 'paper'; min_samples: number; range_deg?: number }
export interface Outliers { alpha: number; exclude: boolean }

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
  inclinometer: Inclinometer;
  cycles: { max_gap_s: number; margin_s: number };
  outliers: Outliers;
  design_axis?: { tolerance_mm?: number; linear_unit?: string };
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

/** A problem of the project at a key path of the file (`calibration.prisms[1].name`). */
export interface ProjectProblem extends CoreMessage { key: string; message: string }

/** `project_form::Defaults` of the core. */
export interface Defaults {
  empty: Project;
  inclinometer: Inclinometer;
  outliers: Outliers;
  cycles: Project['cycles'];
  tolerance_mm: number;
  sigma_mm: number;
  polar: PolarTS;
  paper_inclinometer: Inclinometer;
  paper_outliers: Outliers;
}

let cachedDefaults: Defaults | null = null;

/** The core's defaults and starting values (fresh copies). */
export function defaults(): Defaults {
  if (!cachedDefaults) {
    const d = core().projectDefaults() as Defaults;
    // the empty project's unset coordinates come as NaN (null in a JSON text): the form's NaN
    const unset = (v: (number | null)[]) => v.map((x) => x ?? NaN) as Vec3;
    const c = d.empty.calibration;
    c.tail_m = unset(c.tail_m);
    c.head_m = unset(c.head_m);
    for (const p of c.prisms) p.xyz_m = unset(p.xyz_m);
    cachedDefaults = d;
  }
  return structuredClone(cachedDefaults);
}

export function isPolar(ts: Project['total_station']): ts is PolarTS {
  return 'station_m' in ts;
}

export function emptyProject(): Project {
  const p = defaults().empty;
  p.name = '';
  return p;
}

/** A project file the core refuses to read (its problem carries the core's message). */
export class ProjectFileError extends Error {
  constructor(readonly problem: ProjectProblem) {
    super(problem.message);
  }
}

/** Reads a project file through the core: every default filled in; a file the core cannot read
 * (not JSON, an unknown key, a wrong type) throws ProjectFileError. */
export function parseProject(text: string): Project {
  const r = core().projectParse(text) as { project?: Project; problems: ProjectProblem[] };
  if (!r.project) throw new ProjectFileError(r.problems[0]);
  const p = r.project;
  p.name ??= '';
  return p;
}

export function serializeProject(p: Project): string {
  const out: Record<string, unknown> = { ...p };
  if (!p.name) delete out.name;
  return JSON.stringify(out, null, 2) + '\n';
}

/** A problem shown at a form field. `field` is the input's id: the key path with `.N` for `[N]`. */
export interface Issue {
  field: string;
  msg: CoreMessage;
}

/** The form's id of a core key path: `calibration.prisms[1].xyz_m[0]` → `calibration.prisms.1.xyz_m.0`. */
export const fieldOf = (key: string) => key.replace(/\[(\d+)\]/g, '.$1');

export interface FrameWarning extends CoreMessage { key: string; text: string }

export interface DerivedFrame {
  length_m: number;
  /** calibration pitch beta = asin(ex_z) */
  pitch_deg: number;
  /** gamma0: azimuth of the axis, from X (north) towards Y (east) */
  azimuth_deg: number;
  prisms: { name: string; shield_m: Vec3 }[];
  /** largest prism spacing */
  baseline_m: number;
  warnings: FrameWarning[];
}

interface Checked { issues: Issue[]; frame: DerivedFrame | null }

/** The fields that hold no number yet (an empty or unreadable input): JSON cannot carry them, so
 * they go to the core as 0 and come back as the core's "must be a finite number". */
function withoutNaN(p: Project): { clean: unknown; unset: string[] } {
  const unset: string[] = [];
  const walk = (v: unknown, path: string): unknown => {
    if (typeof v === 'number') {
      if (Number.isFinite(v)) return v;
      unset.push(path);
      return 0;
    }
    if (Array.isArray(v)) return v.map((x, i) => walk(x, `${path}.${i}`));
    if (v && typeof v === 'object') {
      const o: Record<string, unknown> = {};
      for (const [k, x] of Object.entries(v)) o[k] = walk(x, path ? `${path}.${k}` : k);
      return o;
    }
    return v;
  };
  return { clean: walk(p, ''), unset };
}

/** Problems the placeholder 0 of an unset field can cause elsewhere (the calibration's geometry). */
const GEOMETRY = new Set(['project.coincident', 'project.vertical-shield', 'project.coincident-prisms']);

let last: { text: string; result: Checked } | null = null;

/** The core's check of the form's project (cached for the same project). */
function check(p: Project): Checked {
  const { clean, unset } = withoutNaN(p);
  const text = JSON.stringify(clean);
  if (last?.text === text && unset.length === 0) return last.result;
  const r = core().projectCheck(text) as { problems: ProjectProblem[]; frame: DerivedFrame | null };
  const calibrationUnset = unset.some((f) => f.startsWith('calibration.'));
  const issues: Issue[] = unset.map((field) => ({ field, msg: { code: 'project.not-finite' } }));
  for (const pr of r.problems) {
    const field = fieldOf(pr.key);
    if (unset.includes(field) || (calibrationUnset && GEOMETRY.has(pr.code))) continue;
    issues.push({ field, msg: { code: pr.code, params: pr.params } });
  }
  const result = { issues, frame: calibrationUnset ? null : r.frame ?? null };
  if (unset.length === 0) last = { text, result };
  return result;
}

/** Every problem of the project (the same checks as a run), each at its field. */
export function validateProject(p: Project): Issue[] {
  return check(p).issues;
}

/** The shield frame of the calibration survey (model.md §1), or null while it is undefined. */
export function deriveFrame(p: Project): DerivedFrame | null {
  return check(p).frame;
}
