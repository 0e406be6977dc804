/// <reference lib="webworker" />
// Runs the wasm core's chunked pipeline off the main thread. The wasm bytes come from the main
// thread (one copy in the bundle, and it works for the single-file build from file:// too).
import init, * as core from '../pkg/shieldpose.js';
import { runPipeline, wasmFactory } from './pipeline';
import type { FromWorker, ToWorker } from './protocol';

declare const self: DedicatedWorkerGlobalScope;
let ready: Promise<unknown> | null = null;
const post = (m: FromWorker) => self.postMessage(m);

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
      post({ type: 'done', id: msg.id, output });
    } catch (e) {
      post({ type: 'error', id: msg.id, message: String((e as Error)?.message ?? e) });
    }
  }
};
