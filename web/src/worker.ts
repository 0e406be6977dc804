/// <reference lib="webworker" />
// Runs the wasm core's chunked pipeline off the main thread. The wasm bytes come from the main
// thread (one copy in the bundle, and it works for the single-file build from file:// too).
// The results are parsed here too: the main thread gets compact per-cycle parts, the downloads
// as Blobs, and each cycle's detail on request.
import init, * as core from '../pkg/shieldpose.js';
import { runPipeline, wasmFactory } from './pipeline';
import type { FromWorker, ToWorker } from './protocol';
import { prepareRun, prepareStored, type CycleDetail, type Prepared } from './results';
import { calibrationFactory, runCalibration } from './calibration';

declare const self: DedicatedWorkerGlobalScope;
let ready: Promise<unknown> | null = null;
const post = (m: FromWorker) => self.postMessage(m);

/** the detail of the last run parsed here */
let current: { key: string; details: Promise<Map<string, CycleDetail>> } | null = null;

/** resolves the part being sent when the main thread acknowledges it */
let acked: { id: number; resolve: () => void } | null = null;

/** One part at a time: the next goes only when the main thread has taken the last one and run
 * its event loop, so that queued messages never add up to one long stretch there. */
async function send(id: number, p: Prepared) {
  for (const part of p.parts) {
    const ack = new Promise<void>((resolve) => (acked = { id, resolve }));
    post({ type: 'part', id, part });
    await ack;
  }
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
      post({ type: 'error', id: -1, message: String((e as Error)?.message ?? e) });
    }
    return;
  }
  if (msg.type === 'ack') {
    if (acked?.id === msg.id) acked.resolve();
    return;
  }
  if (msg.type === 'detail') {
    try {
      if (!current || current.key !== msg.key) {
        const { key, files } = msg;
        current = { key, details: prepareStored(key, { ...files, stderrText: '', cyclesSolved: 0, elapsedMs: 0 }).then((p) => p.details) };
      }
      const d = (await current.details).get(msg.cycle) ?? null;
      post({ type: 'detail', req: msg.req, detail: d });
    } catch (e) {
      post({ type: 'detail', req: msg.req, detail: null, message: String((e as Error)?.message ?? e) });
    }
    return;
  }
  if (msg.type === 'load') {
    try {
      const p = await prepareStored(msg.key, msg.output);
      current = { key: msg.key, details: Promise.resolve(p.details) };
      await send(msg.id, p);
    } catch (e) {
      post({ type: 'error', id: msg.id, message: String((e as Error)?.message ?? e) });
    }
    return;
  }
  if (msg.type === 'calibrate') {
    const { req } = msg;
    try {
      if (!ready) throw new Error('core not initialised');
      await ready;
      const factory = calibrationFactory(core as unknown as Record<string, unknown>);
      const result = await runCalibration(factory, msg, (progress) => post({ type: 'calibration-progress', req, progress }));
      post({ type: 'calibration', req, result });
    } catch (e) {
      post({ type: 'calibration', req, result: null, message: String((e as Error)?.message ?? e) });
    }
    return;
  }
  if (msg.type === 'run') {
    try {
      if (!ready) throw new Error('core not initialised');
      await ready;
      const factory = wasmFactory(core as unknown as Record<string, unknown>);
      const output = await runPipeline(
        factory,
        msg,
        (progress) => post({ type: 'progress', id: msg.id, progress }),
      );
      const p = prepareRun(msg.key, output);
      current = { key: msg.key, details: Promise.resolve(p.details) };
      await send(msg.id, p);
    } catch (e) {
      post({ type: 'error', id: msg.id, message: String((e as Error)?.message ?? e) });
    }
  }
};
