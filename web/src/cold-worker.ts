/// <reference lib="webworker" />
// The cold wasm module's worker (web/pkg-cold, crate feature `cold`; docs/performance.md "the
// lazy module"): the jobs that are not a run and are asked for now and then — the JSON export and
// the results and residuals CSVs, the HTML report (another run of the inputs, with only that output
// on) and the calibration check.
// Started on first need by cold.ts, with the cold module's bytes from the main thread.
import init, { CalibrationCheck, Pipeline } from '../pkg-cold/shieldpose_cold.js';
import { runCsvExport, runJsonExport, runReport, wasmFactory } from './pipeline';
import { calibrationFactory, runCalibration } from './calibration';
import type { ColdFromWorker, ColdToWorker } from './cold-protocol';
import { wire } from './core-error';

declare const self: DedicatedWorkerGlobalScope;
let ready: Promise<unknown> | null = null;
const post = (m: ColdFromWorker) => self.postMessage(m);

self.onmessage = async (ev: MessageEvent<ColdToWorker>) => {
  const msg = ev.data;
  if (msg.type === 'init') {
    ready = init({ module_or_path: msg.wasm });
    try {
      await ready;
      post({ type: 'ready' });
    } catch (e) {
      post({ type: 'failed', ...wire(e) });
    }
    return;
  }
  const { req } = msg;
  try {
    if (!ready) throw new Error('cold core not initialised');
    await ready;
    if (msg.type === 'json') post({ type: 'blob', req, blob: await runJsonExport(wasmFactory(Pipeline), msg.input) });
    else if (msg.type === 'csv') post({ type: 'csv', req, files: await runCsvExport(wasmFactory(Pipeline), msg.input) });
    else if (msg.type === 'report') post({ type: 'blob', req, blob: await runReport(wasmFactory(Pipeline), msg.input, msg.lang) });
    else if (msg.type === 'calibrate') {
      const r = await runCalibration(calibrationFactory(CalibrationCheck), msg.input, (progress) => post({ type: 'calibration-progress', req, progress }));
      post({ type: 'calibration', req, result: r });
    }
  } catch (e) {
    post({ type: 'error', req, ...wire(e) });
  }
};
