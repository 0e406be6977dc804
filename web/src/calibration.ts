// "Check the calibration" (issue 14, formats.md 1.1 "Calibration check", docs/calibration.md):
// the shape of the core's check as the wasm `CalibrationCheck` class returns it (the object of
// `shieldpose calibrate --json`), the chunked feeding of the two logs (in the worker, or on the
// main thread as a fallback), and the read-only helpers the view draws from. Every rule (which
// cycles count, the adjustment, the tests, `weak`, the drift step) is the core's: nothing here
// decides anything about the calibration, it only reads the core's flags and numbers.
import { CancelledError } from './pipeline';

/** The three installation parameters, in the order of the unknowns (the core's `NAMES`). */
export const PARAMS = ['omega_p_deg', 'omega_s_deg', 'theta_deg'] as const;
export type Param = (typeof PARAMS)[number];

export interface ParameterCheck { project: number; estimate: number; sd: number; w: number; consistent: boolean; weak: boolean }
export interface EstimateSd { estimate: number; sd: number }
export type ParameterSet = Record<Param, EstimateSd>;

export interface DriftWindow {
  first_cycle: string; last_cycle: string; first_time: string; last_time: string;
  /** the same times in seconds (since the epoch for ISO times), read by the core; null: no time */
  first_t_s: number | null; last_t_s: number | null;
  cycles: number; sigma0: number | null; parameters: ParameterSet | null;
}
export interface DriftStep {
  after_cycle: string; after_time: string; after_t_s: number | null; cycles_before: number; cycles_after: number;
  jump: ParameterSet; t: number; critical: number; significant: boolean;
}

/** `shieldpose calibrate --json` (docs/calibration.md "The result (JSON)"). */
export interface CalibrationCheckJson {
  cycles_used: number;
  cycles_rejected: number;
  sigma0: number;
  alpha: number;
  parameters: Record<Param, ParameterCheck>;
  correlation: number[][];
  consistent: boolean;
  effect_mm: { tail: number; head: number };
  /** the core's warnings (English; the view words them from the flags below instead) */
  warnings: string[];
  cycles_eligible: number;
  redundancy: number;
  critical_value: number;
  weak_sd_deg: number;
  rejected_cycles: string[];
  attitude_range_deg: { pitch: number; roll: number };
  /** what "Use the estimated calibration" stores: weak parameters keep the project's value */
  written: Record<Param, number> & { fixed: Param[] };
  drift: { window_cycles: number; fixed: Param[]; windows: DriftWindow[]; step: DriftStep | null };
}

export interface CalibrationResult {
  check: CalibrationCheckJson;
  /** the pipeline's stderr text: the logs' rejected rows and summaries */
  stderrText: string;
}

/** The wasm class (web/pkg `CalibrationCheck`), behind an interface for the tests' mock. */
export interface CalibrationCheckLike {
  pushTotalStation(chunk: Uint8Array): void;
  endTotalStation(): void;
  pushInclinometer(chunk: Uint8Array): void;
  cycleCount(): number;
  cyclesClosed(): number;
  finish(driftWindow?: number): CalibrationResult;
  free?(): void;
}
export type CalibrationFactory = (projectJson: string, tsName: string, inclName: string) => CalibrationCheckLike;

export interface CalibrationInput {
  projectJson: string;
  ts: Blob;
  tsName: string;
  incl: Blob;
  inclName: string;
  /** cycles per drift window (default: the core's, 100) */
  driftWindow?: number;
}

/** How far the check is: bytes of both logs read, then the adjustment (`phase: 'adjust'`). */
export interface CalibrationProgress { phase: 'read' | 'adjust'; bytes: number; totalBytes: number; cycles: number }

export const CAL_CHUNK_BYTES = 256 * 1024;

/** Feeds both logs to the core's check chunk by chunk (Blob.slice: a large log is never read at
 * once) and returns its result unchanged. */
export async function runCalibration(
  factory: CalibrationFactory,
  input: CalibrationInput,
  onProgress: (p: CalibrationProgress) => void,
  opts: { chunkBytes?: number; between?: () => Promise<void> | void; isCancelled?: () => boolean } = {},
): Promise<CalibrationResult> {
  const chunkBytes = opts.chunkBytes ?? CAL_CHUNK_BYTES;
  const totalBytes = input.ts.size + input.incl.size;
  let bytes = 0;
  const c = factory(input.projectJson, input.tsName, input.inclName);
  const check = () => {
    if (opts.isCancelled?.()) throw new CancelledError();
  };
  try {
    const feed = async (blob: Blob, push: (b: Uint8Array) => void) => {
      for (let off = 0; off < blob.size; off += chunkBytes) {
        check();
        const chunk = new Uint8Array(await blob.slice(off, off + chunkBytes).arrayBuffer());
        push(chunk);
        bytes += chunk.length;
        onProgress({ phase: 'read', bytes, totalBytes, cycles: c.cyclesClosed() });
        if (opts.between) await opts.between();
      }
    };
    onProgress({ phase: 'read', bytes, totalBytes, cycles: 0 });
    await feed(input.ts, (b) => c.pushTotalStation(b));
    check();
    c.endTotalStation();
    await feed(input.incl, (b) => c.pushInclinometer(b));
    check();
    onProgress({ phase: 'adjust', bytes, totalBytes, cycles: c.cycleCount() });
    if (opts.between) await opts.between();
    return c.finish(input.driftWindow);
  } finally {
    try { c.free?.(); } catch { /* already freed */ }
  }
}

/** A factory for the wasm module's `CalibrationCheck` class (as `wasmFactory` for `Pipeline`), or a
 * clear error when this build of the core has none. */
export function calibrationFactory(Cls: (new (projectJson: string, tsName: string, inclName: string) => CalibrationCheckLike) | undefined): CalibrationFactory {
  if (typeof Cls !== 'function') throw new Error('This build of the core has no calibration check; rebuild the wasm from a newer main.');
  return (a, b, c) => new Cls(a, b, c);
}

// ---------------------------------------------------------------- what the view reads

/** The parameters whose test failed (the core's `consistent: false`), in the unknowns' order. */
export function inconsistentParams(c: CalibrationCheckJson): Param[] {
  return PARAMS.filter((p) => !c.parameters[p].consistent);
}

/** The parameters the core calls weakly determined (`weak`). */
export function weakParams(c: CalibrationCheckJson): Param[] {
  return PARAMS.filter((p) => c.parameters[p].weak);
}

/** The values "Use the estimated calibration" stores: the core's `written` (the parameters it
 * holds `fixed`, the weak ones, keep the project's value: `current`, exactly as typed), and
 * which of them differ from `current`. */
export function writtenValues(c: CalibrationCheckJson, current: Record<Param, number>): { values: Record<Param, number>; changed: Param[] } {
  const values = {} as Record<Param, number>;
  for (const p of PARAMS) values[p] = c.written.fixed.includes(p) ? current[p] : c.written[p];
  return { values, changed: PARAMS.filter((p) => values[p] !== current[p]) };
}

/** One drift panel's points: per window its time span (epoch seconds, or the cycles' own numbers
 * for numeric times), the estimate and its σ; windows whose adjustment failed are left out. */
export interface DriftPoint { t0: number; t1: number; estimate: number; sd: number; first: string; last: string }

export function driftSeries(c: CalibrationCheckJson, p: Param): DriftPoint[] {
  const out: DriftPoint[] = [];
  for (const w of c.drift.windows) {
    const e = w.parameters?.[p];
    const t0 = w.first_t_s, t1 = w.last_t_s;
    if (!e || t0 === null || t1 === null || !Number.isFinite(e.estimate)) continue;
    out.push({ t0, t1, estimate: e.estimate, sd: e.sd, first: w.first_cycle, last: w.last_cycle });
  }
  return out;
}

/** The step's instant (epoch seconds), when the core found one and its time reads. */
export function stepInstant(c: CalibrationCheckJson): number | null {
  const s = c.drift.step;
  return s?.after_t_s ?? null;
}
