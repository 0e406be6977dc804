// The cold wasm module (web/pkg-cold: the crate built with the `cold` feature; docs/performance.md
// "the lazy module"), loaded on first need and never at start: the design-axis readers (LandXML,
// point tables) whose result goes to the hot run as compact bytes, the JSON export and the HTML
// report (another run of the inputs), the calibration check and the import preview. Its glue,
// its worker and its wasm are separate chunks of the web build (precached by the service worker
// for offline use); the single-file build inlines them. While it loads, a status line says so.
import coldWasmUrl from '../pkg-cold/shieldpose_cold_bg.wasm?url';
import { CancelledError, runCsvExport, runJsonExport, runReport, wasmFactory, type CsvFiles, type RunInput } from './pipeline';
import { runCalibration as runCalibrationHere, calibrationFactory, type CalibrationInput, type CalibrationProgress, type CalibrationResult } from './calibration';
import type { ColdFromWorker, ColdToWorker } from './cold-protocol';
import { t } from './i18n';
import { fromWire } from './core-error';
import type { AxisInfo } from './axis-info';

export type ColdModule = typeof import('../pkg-cold/shieldpose_cold.js');

function decodeDataUrl(url: string): ArrayBuffer {
  const bin = atob(url.slice(url.indexOf(',') + 1));
  const out = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; i++) out[i] = bin.charCodeAt(i);
  return out.buffer;
}

let bytes: Promise<ArrayBuffer> | null = null;
/** The cold module's bytes (fetched once; a data: URL in the single-file build). */
export function loadColdBytes(): Promise<ArrayBuffer> {
  bytes ??= (async () => {
    const url = coldWasmUrl;
    if (url.startsWith('data:')) return decodeDataUrl(url);
    const r = await fetch(url);
    if (!r.ok) throw new Error(`cold wasm: HTTP ${r.status}`);
    return r.arrayBuffer();
  })();
  bytes.catch(() => (bytes = null));
  return bytes;
}

// ---------------------------------------------------------------- the visible loading state

let loads = 0;
let status: HTMLElement | null = null;

/** Shows "loading the module…" while `p` runs, when the module is not loaded yet. */
async function loading<T>(p: () => Promise<T>, already: boolean): Promise<T> {
  if (already || typeof document === 'undefined') return p();
  if (loads++ === 0) {
    status = document.createElement('p');
    status.className = 'cold-loading';
    // a live region of its own (not role=status: the app's status line is the one status)
    status.setAttribute('aria-live', 'polite');
    status.dataset.testid = 'cold-loading';
    status.textContent = t('cold.loading');
    document.body.append(status);
  }
  try {
    return await p();
  } finally {
    if (--loads === 0) {
      status?.remove();
      status = null;
    }
  }
}

// ---------------------------------------------------------------- on the main thread

let mod: ColdModule | null = null;
let modLoading: Promise<ColdModule> | null = null;

/** The cold module on the main thread (the axis reader and the import preview: small calls). */
export function loadColdModule(): Promise<ColdModule> {
  if (mod) return Promise.resolve(mod);
  modLoading ??= loading(async () => {
    const m = await import('../pkg-cold/shieldpose_cold.js');
    await m.default({ module_or_path: await loadColdBytes() });
    mod = m;
    document.documentElement.dataset.coldLoaded = '1';
    return m;
  }, false);
  modLoading.catch(() => (modLoading = null));
  return modLoading;
}

// ---------------------------------------------------------------- the design axis for a run

/** Axis bytes already made, by axis file and the project's `design_axis.linear_unit` (the one
 * project key the reader takes): the example's come with the build (no cold module at first start). */
const geometries = new WeakMap<Blob, Map<string, Uint8Array>>();

/** The cache key of a project for its axis reads: its `design_axis.linear_unit` (the one project
 * key the reader takes). */
export function unitKey(projectJson: string): string {
  try {
    const u = (JSON.parse(projectJson) as { design_axis?: { linear_unit?: unknown } })?.design_axis?.linear_unit;
    return typeof u === 'string' ? u : '';
  } catch {
    return '\u0000unparsable';
  }
}

/** Remembers the encoded axis of `axis` read with `projectJson`'s unit. */
export function rememberAxisGeometry(axis: Blob, projectJson: string, geometry: Uint8Array) {
  let m = geometries.get(axis);
  if (!m) geometries.set(axis, (m = new Map()));
  m.set(unitKey(projectJson), geometry);
}

/** The run's inputs with the design axis read by the cold module into the bytes the hot module's
 * `setDesignAxisGeometry` takes (throws the reader's `PATH:LINE: REASON`). */
export async function withAxisGeometry(input: RunInput): Promise<RunInput> {
  if (!input.axis || input.axisGeometry) return input;
  const g = geometries.get(input.axis)?.get(unitKey(input.projectJson)) ?? (await readAxisFile(input.axis, input.projectJson, input.axisName ?? 'axis')).geometry;
  return { ...input, axisGeometry: g };
}

/** A design-axis file read by the core (`designAxisRead`): what the app shows about it and the
 * bytes of the run's axis. */
export interface AxisRead {
  info: AxisInfo;
  geometry: Uint8Array;
}

/** Axis reads under way or done, by file and unit: the file is read once when the user chooses
 * it, for its summary (axis-info.ts) and for the run (a run started while its axis is being
 * read waits for that read); a failed read is dropped, so that the run reads again and shows
 * the error. */
const reading = new WeakMap<Blob, Map<string, Promise<AxisRead>>>();

/** Reads `axis` with `projectJson`'s `design_axis.linear_unit` (once per file and unit). */
export function readAxisFile(axis: Blob, projectJson: string, name: string): Promise<AxisRead> {
  const k = unitKey(projectJson);
  let m = reading.get(axis);
  if (!m) reading.set(axis, (m = new Map()));
  let p = m.get(k);
  if (!p) {
    const own = m;
    p = (async () => {
      const mod = await loadColdModule();
      const r = mod.designAxisRead(projectJson, name, new Uint8Array(await axis.arrayBuffer())) as AxisRead;
      rememberAxisGeometry(axis, projectJson, r.geometry);
      return r;
    })();
    m.set(k, p);
    p.catch(() => own.delete(k));
  }
  return p;
}

// ---------------------------------------------------------------- the cold jobs, in a worker

type Pending = { resolve: (v: never) => void; reject: (e: Error) => void; onProgress?: (p: CalibrationProgress) => void; calibration?: boolean };

class ColdEngine {
  private worker: Worker | null = null;
  private started: Promise<Worker | null> | null = null;
  private reqs = new Map<number, Pending>();
  private nextReq = 1;
  /** set when the worker could not be started: the jobs then run on the main thread */
  mainThread = false;

  private start(): Promise<Worker | null> {
    if (this.mainThread) return Promise.resolve(null);
    this.started ??= loading(async () => {
      try {
        const wasm = (await loadColdBytes()).slice(0);
        const { default: ColdWorker } = await import('./cold-worker?worker&inline');
        const w = new ColdWorker();
        await new Promise<void>((resolve, reject) => {
          const timer = setTimeout(() => reject(new Error('cold worker did not start')), 15000);
          w.onmessage = (ev: MessageEvent<ColdFromWorker>) => {
            clearTimeout(timer);
            if (ev.data.type === 'ready') resolve();
            else reject(ev.data.type === 'failed' ? fromWire(ev.data) : new Error('cold worker failed'));
          };
          w.onerror = (e) => {
            clearTimeout(timer);
            e.preventDefault?.();
            reject(new Error(e.message || 'cold worker failed to load'));
          };
          w.postMessage({ type: 'init', wasm } satisfies ColdToWorker, [wasm]);
        });
        w.onmessage = (ev: MessageEvent<ColdFromWorker>) => this.onMessage(ev.data);
        this.worker = w;
        document.documentElement.dataset.coldLoaded = '1';
        return w;
      } catch {
        this.mainThread = true;
        return null;
      }
    }, false);
    return this.started;
  }

  private onMessage(m: ColdFromWorker) {
    if (m.type === 'ready' || m.type === 'failed') return;
    const r = this.reqs.get(m.req);
    if (!r) return;
    if (m.type === 'calibration-progress') {
      r.onProgress?.(m.progress);
      return;
    }
    this.reqs.delete(m.req);
    if (m.type === 'error') r.reject(fromWire(m));
    else r.resolve((m.type === 'blob' ? m.blob : m.type === 'csv' ? m.files : m.result) as never);
  }

  private async ask<T>(msg: (req: number) => ColdToWorker, here: (m: ColdModule) => Promise<T>, extra: Partial<Pending> = {}): Promise<T> {
    // The request is pending from the call on, also while the cold module is still loading,
    // so that a Cancel in that time is not lost (it is then never posted).
    const req = this.nextReq++;
    let cancelled = false;
    const pending = new Promise<T>((resolve, reject) => {
      this.reqs.set(req, { ...extra, resolve: resolve as (v: never) => void, reject: (e) => { cancelled = true; reject(e); } });
    });
    const w = await this.start();
    if (cancelled) {
      this.reqs.delete(req);
      return pending;
    }
    if (!w) {
      this.reqs.delete(req);
      return here(await loadColdModule());
    }
    w.postMessage(msg(req));
    return pending;
  }

  /** The JSON export of a run's inputs (formats.md "JSON export"). */
  async json(input: RunInput): Promise<Blob> {
    return this.ask((req) => ({ type: 'json', req, input }), (m) => runJsonExport(wasmFactory(m.Pipeline), input, () => {}, { between: yieldNow }));
  }

  /** The results and residuals CSVs of a run's inputs (the CLI's `--out` and `--residuals` files). */
  async csv(input: RunInput): Promise<CsvFiles> {
    return this.ask((req) => ({ type: 'csv', req, input }), (m) => runCsvExport(wasmFactory(m.Pipeline), input, { between: yieldNow }));
  }

  /** The HTML report of a run's inputs in `lang` (the CLI's `--report` file). */
  async report(input: RunInput, lang?: string): Promise<Blob> {
    return this.ask((req) => ({ type: 'report', req, input, lang }), (m) => runReport(wasmFactory(m.Pipeline), input, lang, { between: yieldNow }));
  }

  /** The calibration check (calibration.ts) of the project and the two logs. */
  calibrate(input: CalibrationInput, onProgress: (p: CalibrationProgress) => void): Promise<CalibrationResult> {
    let cancelled = false;
    const entry = { onProgress, calibration: true };
    return this.ask((req) => ({ type: 'calibrate', req, input }), async (m) => {
      const here = { reject: () => (cancelled = true), resolve: () => {}, calibration: true };
      this.reqs.set(-1, here);
      try {
        return await runCalibrationHere(calibrationFactory(m.CalibrationCheck), input, onProgress, { between: yieldNow, isCancelled: () => cancelled });
      } finally {
        if (this.reqs.get(-1) === here) this.reqs.delete(-1);
      }
    }, entry);
  }

  /** Cancels the calibration checks in flight (the worker is ended; the next job starts another). */
  cancelCalibration(): boolean {
    const cal = [...this.reqs.values()].filter((r) => r.calibration);
    if (!cal.length) return false;
    if (this.worker) {
      this.worker.terminate();
      this.worker = null;
      this.started = null;
      for (const r of this.reqs.values()) r.reject(new CancelledError());
      this.reqs.clear();
    } else {
      for (const r of cal) r.reject(new CancelledError());
    }
    return true;
  }

  get calibrating(): boolean {
    return [...this.reqs.values()].some((r) => r.calibration);
  }
}

const yieldNow = () => new Promise<void>((r) => setTimeout(r, 0));

/** The app's one cold engine. */
export const cold = new ColdEngine();
