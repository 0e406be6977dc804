/// <reference lib="webworker" />
// Runs the wasm core's chunked pipeline off the main thread. The wasm bytes come from the main
// thread (one copy in the bundle, and it works for the single-file build from file:// too).
// The core's typed results go to the main thread in parts of columns (parts.ts), sent while the
// run goes; the table stays here for each cycle's detail on request (and is packed into a Blob
// for IndexedDB).
// A run over two workers (jobs.ts) has two instances of this worker: one 'read's, one 'solve's.
// The served build loads this module as a module worker from the chunk the page loads it in
// (`WORKER_URL`; vite.config.ts puts its imports in that one chunk), so the page holds one copy
// of the run's code and of the wasm glue instead of a second one inlined for the worker; the
// single-file build (file://, where a module worker does not load) inlines it (engine.ts).
import init, { Pipeline } from '../pkg/shieldpose.js';
import { runPipeline, steeringRows, wasmFactory, type RunInput, type SteeringHolder } from './pipeline';
import type { FromWorker, ToWorker } from './protocol';
import { detailByName, packTable, steeringLookup, unpackTable, withSteering, type ResultTable, type RunOutput } from './results';
import { PartStream, prepare, transferables, type Prepared } from './parts';
import { wire } from './core-error';
import { runReader, runSolver } from './jobs';

declare const self: DedicatedWorkerGlobalScope;
let ready: Promise<unknown> | null = null;
const post = (m: FromWorker, transfer: Transferable[] = []) => self.postMessage(m, transfer);

/** The run shown now: its typed results (for the detail of a cycle) and its steering. */
interface Current extends SteeringHolder {
  key: string;
  table: Promise<ResultTable>;
}
let current: Current | null = null;

/** The run shown now (the last one's steering log is freed); a saved run's `inputs` make its
 * steering again when it is first asked for. */
function show(key: string, table: Promise<ResultTable>, out?: RunOutput, inputs?: RunInput) {
  current?.free?.();
  current = { key, table, ...(out ? { steerOf: steeringLookup(out), ...(out.steerFree ? { free: out.steerFree } : {}) } : {}), ...(inputs ? { inputs } : {}) };
}

/** Posts the parts left and then the head (the main thread takes each part in a task of its own). */
function send(id: number, p: Prepared) {
  for (const part of p.parts) post({ type: 'part', id, part }, transferables(part.table));
  post({ type: 'done', id, head: p.head });
}

/** The typed results packed for IndexedDB (packTable), timed for `make bench-web`. */
function packed(out: RunOutput): Blob {
  const t0 = performance.now();
  const b = packTable(out.table);
  if (out.timings) out.timings.pack = performance.now() - t0;
  return b;
}

/** The parts of run `id` as its cycles are solved; they are kept (posted as copies) for the run's
 * whole table (PartStream.table). */
const streamOf = (id: number) => new PartStream((part) => post({ type: 'part', id, part }), { keep: true });

/** Answers the main thread's messages: this module is a worker's own. */
function serve() {
  self.onmessage = async (ev: MessageEvent<ToWorker>) => {
    const msg = ev.data;
    if (msg.type === 'init') {
      ready = init({ module_or_path: msg.wasm });
      try {
        await ready;
        post({ type: 'ready' });
      } catch (e) {
        post({ type: 'error', id: -1, ...wire(e) });
      }
      return;
    }
    if (msg.type === 'detail') {
      try {
        if (!current || current.key !== msg.key) show(msg.key, unpackTable(msg.table));
        const cur = current!;
        const d = detailByName(await cur.table, msg.cycle);
        post({ type: 'detail', req: msg.req, detail: d && withSteering(d, cur.steerOf?.(msg.cycle)) });
      } catch (e) {
        post({ type: 'detail', req: msg.req, detail: null, ...wire(e) });
      }
      return;
    }
    if (msg.type === 'steer') {
      try {
        const cur = current;
        const rows = cur && cur.key === msg.key
          ? await steeringRows(cur, msg.cycle, async () => {
            await ready;
            return wasmFactory(Pipeline);
          }, () => current === cur)
          : undefined;
        post({ type: 'steer', req: msg.req, ...(rows ? { rows } : {}) });
      } catch (e) {
        post({ type: 'steer', req: msg.req, ...wire(e) });
      }
      return;
    }
    if (msg.type === 'load') {
      try {
        const o = msg.output;
        const table = await unpackTable(o.table);
        show(msg.key, Promise.resolve(table), undefined, o.inputs);
        send(msg.id, prepare(msg.key, { ...o, table }, o.table));
      } catch (e) {
        post({ type: 'error', id: msg.id, ...wire(e) });
      }
      return;
    }
    if (msg.type === 'read') {
      const { id, port, ...input } = msg;
      try {
        if (!ready) throw new Error('core not initialised');
        await ready;
        await runReader(wasmFactory(Pipeline), input, port, (progress) => post({ type: 'progress', id, progress }));
      } catch (e) {
        post({ type: 'error', id, ...wire(e) });
      } finally {
        port.close();
      }
      return;
    }
    if (msg.type === 'solve') {
      const { id, key, port, ...input } = msg;
      try {
        if (!ready) throw new Error('core not initialised');
        await ready;
        const stream = streamOf(id);
        const output = await runSolver(wasmFactory(Pipeline), input, port, { onCycles: (p, end) => stream.take(p, end), table: (p) => stream.table(p) });
        port.close();
        show(key, Promise.resolve(output.table), output);
        send(id, prepare(key, output, packed(output), stream.sent, stream.ms));
      } catch (e) {
        port.close();
        post({ type: 'error', id, ...wire(e) });
      }
      return;
    }
    if (msg.type === 'run') {
      try {
        if (!ready) throw new Error('core not initialised');
        await ready;
        const stream = streamOf(msg.id);
        const output = await runPipeline(wasmFactory(Pipeline), msg, (progress) => post({ type: 'progress', id: msg.id, progress }), { onCycles: (p, end) => stream.take(p, end), table: (p) => stream.table(p) });
        show(msg.key, Promise.resolve(output.table), output);
        send(msg.id, prepare(msg.key, output, packed(output), stream.sent, stream.ms));
      } catch (e) {
        post({ type: 'error', id: msg.id, ...wire(e) });
      }
    }
  };
}

/** This module's URL (the chunk that holds it, in the served build), for the workers (engine.ts). */
export const WORKER_URL = import.meta.url;

// a worker's own module answers; the page imports it for WORKER_URL only
if (typeof WorkerGlobalScope !== 'undefined' && self instanceof WorkerGlobalScope) serve();
