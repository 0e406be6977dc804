import type { Progress, RunInput } from './pipeline';
import type { CycleDetail, RunHead, RunPart, StoredOutput } from './results';
import type { CalibrationInput, CalibrationProgress, CalibrationResult } from './calibration';
import type { WireError } from './core-error';

export type ToWorker =
  /** the core: compiled once on the main thread and shared by the workers (their instances share
   * its code and its tier-up), or its bytes where a module cannot be posted */
  | { type: 'init'; wasm: ArrayBuffer | WebAssembly.Module }
  | { type: 'run'; id: number; key: string; projectJson: string; ts: Blob; tsName: string; incl: Blob; inclName: string; axis?: Blob | null; axisName?: string; lang?: string }
  /** a saved run: parse it (the summary comes back like a run's) and keep its detail */
  | { type: 'load'; id: number; key: string; output: StoredOutput }
  /** one cycle's detail of run `key`; the worker re-reads `table` (packTable) when it holds another run */
  | { type: 'detail'; req: number; key: string; cycle: string; table: Blob }
  /** the JSON export of a run's inputs (runJsonExport) */
  | { type: 'json'; req: number; input: RunInput }
  /** the main thread has taken a part (and let its event loop run): send the next one */
  | { type: 'ack'; id: number }
  /** a run over two workers (jobs.ts): this worker reads both logs and sends the cycle jobs on `port` */
  | { type: 'read'; id: number; port: MessagePort; projectJson: string; ts: Blob; tsName: string; incl: Blob; inclName: string }
  /** a run over two workers: this worker solves the jobs from `port` and gives the run's output like 'run' */
  | { type: 'solve'; id: number; key: string; port: MessagePort; projectJson: string; ts: Blob; tsName: string; incl: Blob; inclName: string; axis?: Blob | null; axisName?: string; lang?: string }
  /** the calibration check (calibration.ts) of the project and the two logs */
  | ({ type: 'calibrate'; req: number } & CalibrationInput);

export type FromWorker =
  | { type: 'ready' }
  | { type: 'progress'; id: number; progress: Progress }
  | { type: 'part'; id: number; part: RunPart }
  | { type: 'done'; id: number; head: RunHead }
  | ({ type: 'detail'; req: number; detail: CycleDetail | null } & Partial<WireError>)
  | ({ type: 'json'; req: number; blob: Blob | null } & Partial<WireError>)
  | ({ type: 'error'; id: number } & WireError)
  | { type: 'calibration-progress'; req: number; progress: CalibrationProgress }
  | ({ type: 'calibration'; req: number; result: CalibrationResult | null } & Partial<WireError>);
