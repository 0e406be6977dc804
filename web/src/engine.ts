// Owns the worker: hands it the wasm bytes, runs one job at a time, and cancels by terminating
// and re-creating it. When a worker cannot be had (e.g. a browser that blocks Blob workers on
// file://), the same chunked run happens on the main thread, yielding between chunks.
import wasmUrl from '../pkg/shieldpose_bg.wasm?url';
import CoreWorker from './worker?worker&inline';
import { CancelledError, runPipeline, wasmFactory, type Progress, type RunInput, type RunOutput } from './pipeline';
import type { FromWorker, ToWorker } from './protocol';

export { CancelledError };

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

interface Job {
  id: number;
  resolve: (o: RunOutput) => void;
  reject: (e: Error) => void;
  onProgress: (p: Progress) => void;
  cancelled?: boolean;
}

export type EngineMode = 'worker' | 'main-thread';

export class Engine {
  private worker: Worker | null = null;
  private workerReady: Promise<void> | null = null;
  private job: Job | null = null;
  private nextId = 1;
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
            reject(new Error(m.message));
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
    this.worker?.terminate();
    this.worker = null;
    this.workerReady = null;
  }

  private onMessage(m: FromWorker) {
    const job = this.job;
    if (!job || m.type === 'ready' || m.id !== job.id) return;
    if (m.type === 'progress') job.onProgress(m.progress);
    else if (m.type === 'done') {
      // the worker's output has arrived (the e2e tests split main-thread stalls at this mark)
      performance.mark('shieldpose:run-output');
      this.job = null;
      job.resolve(m.output);
    } else if (m.type === 'error') {
      this.job = null;
      job.reject(new Error(m.message));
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
  async run(input: RunInput, onProgress: (p: Progress) => void): Promise<RunOutput> {
    this.cancel();
    const id = this.nextId++;
    await this.prepare();
    if (this.nextId - 1 !== id) throw new CancelledError();
    return new Promise<RunOutput>((resolve, reject) => {
      const job: Job = { id, resolve, reject, onProgress };
      this.job = job;
      if (this.mode === 'worker' && this.worker) {
        const msg: ToWorker = { type: 'run', id, ...input };
        this.worker.postMessage(msg);
      } else {
        void this.runHere(job, input);
      }
    });
  }

  private async runHere(job: Job, input: RunInput) {
    try {
      const core = await import('../pkg/shieldpose.js');
      await core.default({ module_or_path: await loadWasmBytes() });
      const out = await runPipeline(wasmFactory(core as unknown as Record<string, unknown>), input, job.onProgress, {
        between: () => new Promise((r) => setTimeout(r, 0)),
        isCancelled: () => !!job.cancelled,
      });
      if (this.job === job) this.job = null;
      job.resolve(out);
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
