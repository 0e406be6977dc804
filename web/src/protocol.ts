import type { Progress } from './pipeline';
import type { CycleDetail, RunHead, StoredOutput } from './results';
import type { RunPart } from './parts';
import type { WireError } from './core-error';
import type { SteeringRow } from './steering';

export type ToWorker =
  /** the core: compiled once on the main thread and shared by the workers (their instances share
   * its code and its tier-up), or its bytes where a module cannot be posted */
  | { type: 'init'; wasm: ArrayBuffer | WebAssembly.Module }
  | { type: 'run'; id: number; key: string; projectJson: string; ts: Blob; tsName: string; incl: Blob; inclName: string; axis?: Blob | null; axisName?: string; axisGeometry?: Uint8Array; rings?: Blob | null; ringsName?: string; lang?: string }
  /** a saved run: parse it (the summary comes back like a run's) and keep its detail */
  | { type: 'load'; id: number; key: string; output: StoredOutput }
  /** one cycle's detail of run `key`; the worker re-reads `table` (packTable) when it holds another run */
  | { type: 'detail'; req: number; key: string; cycle: string; table: Blob }
  /** one cycle's steering rows of run `key` (a saved run's are made again from its inputs, once) */
  | { type: 'steer'; req: number; key: string; cycle: string }
  /** a run over two workers (jobs.ts): this worker reads both logs and sends the cycle jobs on `port` */
  | { type: 'read'; id: number; port: MessagePort; projectJson: string; ts: Blob; tsName: string; incl: Blob; inclName: string }
  /** a run over two workers: this worker solves the jobs from `port` and gives the run's output like 'run' */
  | { type: 'solve'; id: number; key: string; port: MessagePort; projectJson: string; ts: Blob; tsName: string; incl: Blob; inclName: string; axis?: Blob | null; axisName?: string; axisGeometry?: Uint8Array; rings?: Blob | null; ringsName?: string; lang?: string };

export type FromWorker =
  | { type: 'ready' }
  | { type: 'progress'; id: number; progress: Progress }
  /** cycles part.table.from … of the run, in cycle order (while the run goes, and at its end) */
  | { type: 'part'; id: number; part: RunPart }
  | { type: 'done'; id: number; head: RunHead }
  | ({ type: 'detail'; req: number; detail: CycleDetail | null } & Partial<WireError>)
  /** the rows of a 'steer' request (undefined: the cycle has none, or the run cannot have any) */
  | ({ type: 'steer'; req: number; rows?: SteeringRow[] } & Partial<WireError>)
  | ({ type: 'error'; id: number } & WireError);
