/// <reference lib="webworker" />
// Runs the wasm core's chunked pipeline off the main thread. The wasm bytes come from the main
// thread (one copy in the bundle, and it works for the single-file build from file:// too).
// The core's typed results are cut into compact per-cycle parts for the main thread here; the
// table stays here for each cycle's detail on request (and is packed into a Blob for IndexedDB).
// A run over two workers (jobs.ts) has two instances of this worker: one 'read's, one 'solve's.
import init, { Pipeline } from '../pkg/shieldpose.js';
import { runPipeline, wasmFactory } from './pipeline';
import type { FromWorker, ToWorker } from './protocol';
import { detailByName, packTable, prepare, steeringLookup, unpackTable, withSteering, type Prepared, type ResultTable, type RunOutput } from './results';
import type { SteeringRow } from './steering';
import { wire } from './core-error';
import { runReader, runSolver } from './jobs';

declare const self: DedicatedWorkerGlobalScope;
let ready: Promise<unknown> | null = null;
const post = (m: FromWorker) => self.postMessage(m);

/** the typed results of the last run shown (for the detail of a cycle) */
let current: { key: string; table: Promise<ResultTable>; steerOf?: (cycle: string) => SteeringRow[] | undefined; free?: () => void } | null = null;

/** The run shown now (the last one's steering log is freed). */
function show(key: string, table: Promise<ResultTable>, out?: RunOutput) {
  current?.free?.();
  current = { key, table, ...(out ? { steerOf: steeringLookup(out), ...(out.steerFree ? { free: out.steerFree } : {}) } : {}) };
}

/** counts the main thread's acknowledgements of the parts being sent */
let acked: { id: number; resolve: () => void } | null = null;

/** Parts the main thread has not acknowledged yet, at most: the next part is cut while the main
 * thread takes the last one, and each part is still its own message (its own short task there),
 * so queued messages never add up to one long stretch. */
const PARTS_IN_FLIGHT = 3;

async function send(id: number, p: Prepared) {
  let out = 0;
  let wake: (() => void) | null = null;
  const taken = () => new Promise<void>((resolve) => (wake = resolve));
  acked = { id, resolve: () => { out--; const w = wake; wake = null; w?.(); } };
  for (const part of p.parts) {
    while (out >= PARTS_IN_FLIGHT) await taken();
    out++;
    post({ type: 'part', id, part });
  }
  while (out > 0) await taken();
  acked = null;
  post({ type: 'done', id, head: p.head });
}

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
  if (msg.type === 'ack') {
    if (acked?.id === msg.id) acked.resolve();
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
  if (msg.type === 'load') {
    try {
      const o = msg.output;
      const table = await unpackTable(o.table);
      show(msg.key, Promise.resolve(table));
      await send(msg.id, prepare(msg.key, { ...o, table }, o.table));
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
      const output = await runSolver(wasmFactory(Pipeline), input, port);
      port.close();
      show(key, Promise.resolve(output.table), output);
      await send(id, prepare(key, output, packTable(output.table)));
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
      const output = await runPipeline(wasmFactory(Pipeline), msg, (progress) => post({ type: 'progress', id: msg.id, progress }));
      show(msg.key, Promise.resolve(output.table), output);
      await send(msg.id, prepare(msg.key, output, packTable(output.table)));
    } catch (e) {
      post({ type: 'error', id: msg.id, ...wire(e) });
    }
  }
};
