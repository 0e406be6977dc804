// Owns the worker: hands it the wasm bytes, runs one job at a time, and cancels by terminating
// and re-creating it. When a worker cannot be had (e.g. a browser that blocks Blob workers on
// file://), the same chunked run happens on the main thread, yielding between chunks.
import wasmUrl from '../pkg/shieldpose_bg.wasm?url';
import CoreWorker from './worker?worker&inline';
import { CancelledError, runPipeline, wasmFactory, type Progress, type RunInput } from './pipeline';
import type { FromWorker, ToWorker } from './protocol';
import { assemble, Assembly, detailByName, isStoredOutput, packTable, prepare, unpackTable, type CycleDetail, type Prepared, type ResultTable, type RunSummary, type StoredOutput } from './results';
import { withAxisGeometry } from './cold';
import { fromWire } from './core-error';

export { CancelledError };

/** A saved run of an older app (CSV text instead of the typed results): it cannot be shown. */
export class OldSavedRunError extends Error {
  constructor() {
    super('saved results of an older version of the app');
    this.name = 'OldSavedRunError';
  }
}

let wasmBytes: Promise<ArrayBuffer> | null = null;

function decodeDataUrl(url: string): ArrayBuffer {
  const b64 = url.slice(url.indexOf(',') + 1);
  const bin = atob(b64);
  const out = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; i++) out[i] = bin.charCodeAt(i);
  return out.buffer;
}

export function loadWasmBytes(): Promise<ArrayBuffer> {
  if (!wasmBytes) {
    wasmBytes = wasmUrl.startsWith('data:')
      ? Promise.resolve(decodeDataUrl(wasmUrl))
      : fetch(wasmUrl).then((r) => {
          if (!r.ok) throw new Error(`wasm: HTTP ${r.status}`);
          return r.arrayBuffer();
        });
  }
  return wasmBytes;
}

let keySeq = 0;
const newKey = () => `${Date.now().toString(36)}-${++keySeq}`;

interface Job {
  id: number;
  /** the parts taken so far */
  parts: Assembly;
  nParts: number;
  resolve: (o: RunSummary) => void;
  reject: (e: Error) => void;
  onProgress: (p: Progress) => void;
  /** the run's inputs (a saved run's come with it) */
  input?: RunInput;
  cancelled?: boolean;
}

export type EngineMode = 'worker' | 'main-thread';

export class Engine {
  private worker: Worker | null = null;
  private workerReady: Promise<void> | null = null;
  private job: Job | null = null;
  private nextId = 1;
  private nextReq = 1;
  /** runs asked for (a later one wins over one still reading its axis) */
  private runSeq = 0;
  private reqs = new Map<number, { resolve: (d: CycleDetail | null) => void; reject: (e: Error) => void }>();
  /** main-thread fallback: the detail of the last run parsed here */
  private local: { key: string; table: Promise<ResultTable> } | null = null;
  mode: EngineMode = 'worker';
  /** why the worker could not be used, when mode is main-thread */
  fallbackReason = '';

  private startWorker(): Promise<void> {
    if (this.workerReady) return this.workerReady;
    this.workerReady = (async () => {
      const bytes = await loadWasmBytes();
      const w = new CoreWorker();
      this.worker = w;
      await new Promise<void>((resolve, reject) => {
        const timer = setTimeout(() => reject(new Error('worker did not start')), 10000);
        w.onmessage = (ev: MessageEvent<FromWorker>) => {
          const m = ev.data;
          if (m.type === 'ready') {
            clearTimeout(timer);
            w.onmessage = (e2: MessageEvent<FromWorker>) => this.onMessage(e2.data);
            resolve();
          } else if (m.type === 'error') {
            clearTimeout(timer);
            reject(fromWire(m));
          }
        };
        w.onerror = (e) => {
          clearTimeout(timer);
          e.preventDefault?.();
          reject(new Error(e.message || 'worker failed to load'));
        };
        // a copy: the cached bytes stay usable for the next worker
        const copy = bytes.slice(0);
        w.postMessage({ type: 'init', wasm: copy } satisfies ToWorker, [copy]);
      });
    })();
    this.workerReady.catch(() => {
      this.dropWorker();
    });
    return this.workerReady;
  }

  private dropWorker() {
    for (const r of this.reqs.values()) r.reject(new CancelledError());
    this.reqs.clear();
    this.worker?.terminate();
    this.worker = null;
    this.workerReady = null;
  }

  private onMessage(m: FromWorker) {
    if (m.type === 'detail') {
      const r = this.reqs.get(m.req);
      this.reqs.delete(m.req);
      if (r) r.resolve(m.detail);
      return;
    }
    const job = this.job;
    if (!job || m.type === 'ready' || m.id !== job.id) return;
    if (m.type === 'progress') job.onProgress(m.progress);
    else if (m.type === 'part') {
      // the worker's output is arriving (the e2e tests split main-thread stalls at this mark)
      if (!job.nParts++) performance.mark('shieldpose:run-output');
      job.parts.add(m.part);
      performance.mark('shieldpose:part');
      const w = this.worker;
      setTimeout(() => {
        if (this.job === job && this.worker === w) w?.postMessage({ type: 'ack', id: job.id } satisfies ToWorker);
      }, 0);
    } else if (m.type === 'done') {
      this.job = null;
      // for `make bench-web`: where the worker's time went
      performance.mark('shieldpose:run-timings', { detail: { ...m.head.timings, prepare: m.head.prepareMs } });
      const t0 = performance.now();
      job.resolve({ ...job.parts.done(m.head), ...(job.input ? { inputs: job.input } : {}) });
      performance.measure('shieldpose:assemble', { start: t0, end: performance.now() });
    } else if (m.type === 'error') {
      this.job = null;
      job.reject(fromWire(m));
    }
  }

  /** Warm up (load wasm, start the worker) so that the first Solve is quick. */
  async prepare(): Promise<void> {
    if (this.mode === 'main-thread') return;
    try {
      await this.startWorker();
    } catch (e) {
      this.mode = 'main-thread';
      this.fallbackReason = String((e as Error)?.message ?? e);
    }
  }

  /** Starts a run; a run still in progress is cancelled first. */
  async run(input: RunInput, onProgress: (p: Progress) => void): Promise<RunSummary> {
    // a design axis is read by the cold module (cold.ts) into the bytes the hot one takes
    const seq = ++this.runSeq;
    input = await withAxisGeometry(input);
    if (seq !== this.runSeq) throw new CancelledError();
    return this.start(onProgress, (id, key) => ({ type: 'run', id, key, ...input }), input, async (job, key) => {
      const core = await import('../pkg/shieldpose.js');
      await core.default({ module_or_path: await loadWasmBytes() });
      const out = await runPipeline(wasmFactory(core.Pipeline), input, job.onProgress, {
        between: () => new Promise((r) => setTimeout(r, 0)),
        isCancelled: () => !!job.cancelled,
      });
      this.local = { key, table: Promise.resolve(out.table) };
      return prepare(key, out, packTable(out.table));
    });
  }

  /** Parses a saved run (where a run would be parsed) into its summary. */
  load(output: StoredOutput): Promise<RunSummary> {
    if (!isStoredOutput(output)) return Promise.reject(new OldSavedRunError());
    return this.start(() => {}, (id, key) => ({ type: 'load', id, key, output }), output.inputs, async (_job, key) => {
      const table = await unpackTable(output.table);
      this.local = { key, table: Promise.resolve(table) };
      return prepare(key, { ...output, table }, output.table);
    });
  }

  /** One cycle's residuals and kept samples, from where run `key` was parsed. */
  async detail(key: string, cycle: string, table: Blob): Promise<CycleDetail | null> {
    if (this.mode === 'worker') await this.prepare();
    if (this.mode === 'worker' && this.worker) {
      const req = this.nextReq++;
      const w = this.worker;
      return new Promise((resolve, reject) => {
        this.reqs.set(req, { resolve, reject });
        w.postMessage({ type: 'detail', req, key, cycle, table } satisfies ToWorker);
      });
    }
    if (!this.local || this.local.key !== key) this.local = { key, table: unpackTable(table) };
    return detailByName(await this.local.table, cycle);
  }

  private async start(onProgress: (p: Progress) => void, msg: (id: number, key: string) => ToWorker, input: RunInput | undefined, here: (job: Job, key: string) => Promise<Prepared>): Promise<RunSummary> {
    this.cancel();
    const id = this.nextId++;
    await this.prepare();
    if (this.nextId - 1 !== id) throw new CancelledError();
    const key = newKey();
    return new Promise<RunSummary>((resolve, reject) => {
      const job: Job = { id, parts: new Assembly(), nParts: 0, resolve, reject, onProgress, ...(input ? { input } : {}) };
      this.job = job;
      if (this.mode === 'worker' && this.worker) {
        this.worker.postMessage(msg(id, key));
      } else {
        void this.runHere(job, key, here);
      }
    });
  }

  private async runHere(job: Job, key: string, here: (job: Job, key: string) => Promise<Prepared>) {
    try {
      const p = await here(job, key);
      performance.mark('shieldpose:run-output');
      if (this.job === job) this.job = null;
      job.resolve({ ...assemble(p.head, p.parts), ...(job.input ? { inputs: job.input } : {}) });
    } catch (e) {
      if (this.job === job) this.job = null;
      job.reject(e instanceof Error ? e : new Error(String(e)));
    }
  }

  /** Cancels the current run: the worker is terminated and a fresh one started. */
  cancel(): boolean {
    const job = this.job;
    if (!job) return false;
    this.job = null;
    job.cancelled = true;
    if (this.mode === 'worker') {
      this.dropWorker();
      void this.prepare();
    }
    job.reject(new CancelledError());
    return true;
  }

  get busy(): boolean {
    return this.job !== null;
  }
}
