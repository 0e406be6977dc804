// Owns the worker: hands it the wasm bytes, runs one job at a time, and cancels by terminating
// and re-creating it. A run of the logs goes over two workers when a second can be had (jobs.ts:
// a reader worker sends the cycle jobs to this one over a MessageChannel, like the native run's
// reader and solver threads); else over the one worker as before. When no worker can be had
// (e.g. a browser that blocks Blob workers on file://), the same chunked run happens on the main
// thread, yielding between chunks.
import wasmUrl from '../pkg/shieldpose_bg.wasm?url';
import { WORKER_URL } from './worker';
import { CancelledError, runPipeline, steeringRows, wasmFactory, type Progress, type RunInput, type SteeringHolder } from './pipeline';
import type { FromWorker, ToWorker } from './protocol';
import type { SteeringRow } from './steering';
import { detailByName, steeringLookup, withSteering, isStoredOutput, packTable, unpackTable, type CycleDetail, type ResultTable, type RunSummary, type StoredOutput } from './results';
import { assemble, Assembly, prepare, type Prepared } from './parts';
import { withAxisGeometry } from './cold';
import { loadCore } from './core';
import { fromWire, type WireError } from './core-error';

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

let wasmModule: Promise<WebAssembly.Module | null> | null = null;

/** The core compiled once (off the main thread's event loop), for every worker; null where it
 * cannot be compiled here (the workers then compile the bytes themselves). */
function compiledModule(): Promise<WebAssembly.Module | null> {
  wasmModule ??= loadWasmBytes().then((b) => WebAssembly.compile(b)).catch(() => null);
  return wasmModule;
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
  /** run over two workers (the reader is dropped when the run fails: it may wait for the solver) */
  overTwo?: boolean;
}

/** A worker running worker.ts: in the served build a module worker of the page's own chunk (one
 * copy of the run's code and the glue); in the single-file build, where a module worker does not
 * load from file://, a classic one inlined (Vite drops the branch of the other build). */
async function coreWorker(): Promise<Worker> {
  if (import.meta.env.MODE === 'singlefile') {
    const { default: Inline } = await import('./worker?worker&inline');
    return new Inline();
  }
  return new Worker(WORKER_URL, { type: 'module', name: 'shieldpose-core' });
}

export type EngineMode = 'worker' | 'main-thread';

/** Workers a run of the logs uses: 2 unless the page's URL says `?workers=1` (`make bench-web`
 * measures both) or there is no MessageChannel. */
function workersWanted(): 1 | 2 {
  if (typeof MessageChannel !== 'function') return 1;
  const q = typeof location === 'object' ? new URLSearchParams(location.search).get('workers') : null;
  return q === '1' ? 1 : 2;
}

/** The main-thread fallback's pipelines: the core loaded on the main thread (core.ts, the same
 * instance as the project check's), and a yield to the event loop between chunks. */
const hereFactory = async () => wasmFactory((await loadCore(loadWasmBytes)).Pipeline);
const yieldHere = () => new Promise<void>((r) => setTimeout(r, 0));

export class Engine {
  private worker: Worker | null = null;
  private workerReady: Promise<void> | null = null;
  /** the second worker of a run over two (it reads the logs); null when it could not start */
  private reader: Worker | null = null;
  private readerReady: Promise<void> | null = null;
  /** workers a run of the logs uses (2: the reader and this.worker solving) */
  workers: 1 | 2 = workersWanted();
  private job: Job | null = null;
  private nextId = 1;
  private nextReq = 1;
  /** runs asked for (a later one wins over one still reading its axis) */
  private runSeq = 0;
  /** the worker's answers awaited ('detail', 'steer'), by request number */
  private reqs = new Map<number, { resolve: (v: never) => void; reject: (e: Error) => void }>();
  /** main-thread fallback: the detail of the last run parsed here */
  private local: ({ key: string; table: Promise<ResultTable> } & SteeringHolder) | null = null;
  mode: EngineMode = 'worker';
  /** why the worker could not be used, when mode is main-thread */
  fallbackReason = '';

  /** A worker with the core initialised (its messages go to `onMessage` once it is ready). */
  private async spawn(onMessage: (m: FromWorker) => void): Promise<Worker> {
    const bytes = await loadWasmBytes();
    const mod = await compiledModule();
    const w = await coreWorker();
    try {
      await new Promise<void>((resolve, reject) => {
        const timer = setTimeout(() => reject(new Error('worker did not start')), 10000);
        w.onmessage = (ev: MessageEvent<FromWorker>) => {
          const m = ev.data;
          if (m.type === 'ready') {
            clearTimeout(timer);
            w.onmessage = (e2: MessageEvent<FromWorker>) => onMessage(e2.data);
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
        let sent = false;
        if (mod) {
          try {
            w.postMessage({ type: 'init', wasm: mod } satisfies ToWorker);
            sent = true;
          } catch {
            /* a module that cannot be posted: the bytes */
          }
        }
        if (!sent) {
          const copy = bytes.slice(0);
          w.postMessage({ type: 'init', wasm: copy } satisfies ToWorker, [copy]);
        }
      });
    } catch (e) {
      w.terminate();
      throw e;
    }
    return w;
  }

  private startWorker(): Promise<void> {
    if (this.workerReady) return this.workerReady;
    this.workerReady = this.spawn((m) => this.onMessage(m)).then((w) => {
      this.worker = w;
    });
    this.workerReady.catch(() => {
      this.dropWorker();
    });
    return this.workerReady;
  }

  /** The reader worker; a failure only means runs use one worker. */
  private startReader(): Promise<void> {
    if (this.readerReady) return this.readerReady;
    this.readerReady = this.spawn((m) => this.onReaderMessage(m)).then(
      (w) => {
        this.reader = w;
        // a reader that dies fails its run (the solver would wait for its jobs)
        w.onerror = (e) => {
          e.preventDefault?.();
          this.readerFailed({ message: e.message || 'the reader worker failed' });
        };
      },
      () => {
        this.reader = null;
      },
    );
    return this.readerReady;
  }

  private dropReader() {
    this.reader?.terminate();
    this.reader = null;
    this.readerReady = null;
  }

  /** The reader's progress is the run's; its error ends the run (the solver is told too). */
  private onReaderMessage(m: FromWorker) {
    const job = this.job;
    if (!job || !('id' in m) || m.id !== job.id) return;
    if (m.type === 'progress') job.onProgress(m.progress);
    else if (m.type === 'error') this.readerFailed(m);
  }

  /** `m`: the reader's failure, typed when it is the core's (core-error.ts). */
  private readerFailed(m: WireError) {
    const job = this.job;
    this.dropReader();
    if (!job) return;
    // the solver is waiting for jobs that will not come: start it afresh
    this.job = null;
    this.dropWorker();
    void this.prepare();
    job.reject(fromWire(m));
  }

  private dropWorker() {
    for (const r of this.reqs.values()) r.reject(new CancelledError());
    this.reqs.clear();
    this.worker?.terminate();
    this.worker = null;
    this.workerReady = null;
    this.dropReader();
  }

  private onMessage(m: FromWorker) {
    if (m.type === 'detail' || m.type === 'steer') {
      const r = this.reqs.get(m.req);
      this.reqs.delete(m.req);
      if (!r) return;
      if (m.type === 'detail') r.resolve(m.detail as never);
      else if (m.message !== undefined) r.reject(fromWire(m));
      else r.resolve(m.rows as never);
      return;
    }
    const job = this.job;
    if (!job || m.type === 'ready' || m.id !== job.id) return;
    if (m.type === 'progress') job.onProgress(m.progress);
    else if (m.type === 'part') {
      // the worker's output is arriving (the e2e tests split main-thread stalls at this mark)
      if (!job.nParts++) performance.mark('shieldpose:run-output');
      const p0 = performance.now();
      try {
        job.parts.add(m.part);
      } catch (e) {
        this.job = null;
        this.dropWorker();
        void this.prepare();
        job.reject(e instanceof Error ? e : new Error(String(e)));
        return;
      }
      // its arrival and the time it took to become rows (`make bench-web`)
      performance.measure('shieldpose:part', { start: p0, end: performance.now() });
    } else if (m.type === 'done') {
      performance.mark('shieldpose:run-done');
      this.job = null;
      // for `make bench-web`: where the worker's time went (a run over two: the reader's too)
      const { reader, ...solver } = m.head.timings ?? { wait: 0, push: 0, finish: 0, outputs: 0 };
      const readerTimes = Object.fromEntries(Object.entries(reader ?? {}).map(([k, v]) => [`reader_${k}`, v]));
      performance.mark('shieldpose:run-timings', { detail: { workers: reader ? 2 : 1, ...solver, prepare: m.head.prepareMs, ...readerTimes } });
      const t0 = performance.now();
      job.resolve({ ...job.parts.done(m.head), ...(job.input ? { inputs: job.input } : {}) });
      performance.measure('shieldpose:assemble', { start: t0, end: performance.now() });
    } else if (m.type === 'error') {
      this.job = null;
      if (job.overTwo) this.dropReader();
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
      return;
    }
    if (this.workers === 2) await this.startReader();
  }

  /** Starts a run; a run still in progress is cancelled first. */
  async run(input: RunInput, onProgress: (p: Progress) => void): Promise<RunSummary> {
    // a design axis is read by the cold module (cold.ts) into the bytes the hot one takes
    const seq = ++this.runSeq;
    const a0 = performance.now();
    input = await withAxisGeometry(input);
    performance.measure('shieldpose:axis', { start: a0, end: performance.now() });
    if (seq !== this.runSeq) throw new CancelledError();
    return this.start(onProgress, (id, key) => ({ type: 'run', id, key, ...input }), input, async (job, key) => {
      const out = await runPipeline(await hereFactory(), input, job.onProgress, {
        between: yieldHere,
        isCancelled: () => !!job.cancelled,
      });
      this.local?.free?.();
      this.local = { key, table: Promise.resolve(out.table), steerOf: steeringLookup(out), ...(out.steerFree ? { free: out.steerFree } : {}) };
      return prepare(key, out, packTable(out.table));
    });
  }

  /** Parses a saved run (where a run would be parsed) into its summary. */
  load(output: StoredOutput): Promise<RunSummary> {
    if (!isStoredOutput(output)) return Promise.reject(new OldSavedRunError());
    return this.start(() => {}, (id, key) => ({ type: 'load', id, key, output }), output.inputs, async (_job, key) => {
      const table = await unpackTable(output.table);
      this.local?.free?.();
      this.local = { key, table: Promise.resolve(table), ...(output.inputs ? { inputs: output.inputs } : {}) };
      return prepare(key, { ...output, table }, output.table);
    });
  }

  /** Asks the worker (when the runs are parsed there) and waits for its answer; null on the
   * main thread. */
  private async ask<T>(msg: (req: number) => ToWorker): Promise<{ answer: Promise<T> } | null> {
    if (this.mode === 'worker') await this.prepare();
    const w = this.worker;
    if (this.mode !== 'worker' || !w) return null;
    const req = this.nextReq++;
    return {
      answer: new Promise<T>((resolve, reject) => {
        this.reqs.set(req, { resolve: resolve as (v: never) => void, reject });
        w.postMessage(msg(req));
      }),
    };
  }

  /** One cycle's residuals and kept samples, from where run `key` was parsed. */
  async detail(key: string, cycle: string, table: Blob): Promise<CycleDetail | null> {
    const asked = await this.ask<CycleDetail | null>((req) => ({ type: 'detail', req, key, cycle, table }));
    if (asked) return asked.answer;
    if (!this.local || this.local.key !== key) {
      this.local?.free?.();
      this.local = { key, table: unpackTable(table) };
    }
    const local = this.local;
    const d = detailByName(await local.table, cycle);
    return d && withSteering(d, local.steerOf?.(cycle));
  }

  /** One cycle's steering rows of run `key` (docs/steering.md), where it was parsed: a saved
   * run's steering is made again from its inputs at the first request (a read of its logs). */
  async steering(key: string, cycle: string): Promise<SteeringRow[] | undefined> {
    const asked = await this.ask<SteeringRow[] | undefined>((req) => ({ type: 'steer', req, key, cycle }));
    if (asked) return asked.answer;
    const local = this.local;
    if (!local || local.key !== key) return undefined;
    return steeringRows(local, cycle, hereFactory, () => this.local === local, { between: yieldHere });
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
        const m = msg(id, key);
        job.overTwo = m.type === 'run' && !!input && this.overTwo(id, key, input);
        if (!job.overTwo) this.worker.postMessage(m);
        performance.mark('shieldpose:run-posted');
      } else {
        void this.runHere(job, key, here);
      }
    });
  }

  /** Starts a run over the reader worker and this.worker; false when there is no reader. */
  private overTwo(id: number, key: string, input: RunInput): boolean {
    if (this.workers !== 2 || !this.reader || !this.worker) return false;
    const { port1, port2 } = new MessageChannel();
    const { projectJson, ts, tsName, incl, inclName } = input;
    this.worker.postMessage({ type: 'solve', id, key, port: port1, ...input } satisfies ToWorker, [port1]);
    this.reader.postMessage({ type: 'read', id, port: port2, projectJson, ts, tsName, incl, inclName } satisfies ToWorker, [port2]);
    return true;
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
