import type { Progress, RunOutput } from './pipeline';

export type ToWorker =
  | { type: 'init'; wasm: ArrayBuffer }
  | { type: 'run'; id: number; projectJson: string; ts: Blob; tsName: string; incl: Blob; inclName: string; axis?: Blob | null; axisName?: string };

export type FromWorker =
  | { type: 'ready' }
  | { type: 'progress'; id: number; progress: Progress }
  | { type: 'done'; id: number; output: RunOutput }
  | { type: 'error'; id: number; message: string };
