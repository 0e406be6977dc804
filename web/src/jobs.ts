// A run over two workers, like the native CLI's two threads (docs/performance.md): the reader
// worker feeds both logs to a core pipeline that emits the cycle jobs (`emitJobs`), the solver
// worker's pipeline solves them (`pushJobs`) and makes every output. The jobs cross a
// MessageChannel as transferred ArrayBuffers, encoded and decoded by the core only
// (crate/src/pipeline/run/job_codec.rs); nothing here reads them. The solver acknowledges each
// message with its count of solved cycles: the reader keeps at most MAX_IN_FLIGHT messages
// unacknowledged (bounded memory when the solver is the slower one) and reports that count.
import { drive, epochNow, outputsOf, setAxis, setupOutputs, steeringSource, type PipelineFactory, type PipelineLike, type Progress, type ReaderTimings, type RunInput, type RunOptions } from './pipeline';
import type { RunOutput } from './results';
import { fromWire, wire, type WireError } from './core-error';

/** reader → solver */
export type ToSolver =
  | { type: 'jobs'; bytes: ArrayBuffer }
  /** the last jobs and the reader's accounting of the logs, and the reader's timings */
  | { type: 'end'; bytes: ArrayBuffer; timings: ReaderTimings }
  /** the reader failed (its message is the run's error) */
  | ({ type: 'fail' } & WireError);

/** solver → reader: a message was taken; cycles solved so far */
export interface ToReader { type: 'took'; solved: number }

/** What the two sides need of a MessagePort (tests use Node's). */
export interface Port<In, Out> {
  postMessage(m: Out, transfer: Transferable[]): void;
  onmessage: ((e: MessageEvent<In>) => void) | null;
}

/** Messages the reader may have sent and the solver not yet taken. */
export const MAX_IN_FLIGHT = 4;

/** The bytes' own buffer, to transfer (a copy when they are a view into a larger one). */
function own(b: Uint8Array): ArrayBuffer {
  return b.byteOffset === 0 && b.byteLength === b.buffer.byteLength ? (b.buffer as ArrayBuffer) : (b.slice().buffer as ArrayBuffer);
}

function need<K extends keyof PipelineLike>(p: PipelineLike, k: K): NonNullable<PipelineLike[K]> {
  const f = p[k];
  if (typeof f !== 'function') throw new Error(`this build of the core cannot run over two workers (no ${String(k)})`);
  return (f as (...a: unknown[]) => unknown).bind(p) as NonNullable<PipelineLike[K]>;
}

/** The reader worker's run: both logs, the jobs out through `port`. Progress as a one-worker
 * run's, with the solver's count of solved cycles. A failure is sent to the solver too. */
export async function runReader(
  factory: PipelineFactory,
  input: RunInput,
  port: Port<ToReader, ToSolver>,
  onProgress: (p: Progress) => void,
  opts: RunOptions = {},
): Promise<ReaderTimings> {
  const now = opts.now ?? (() => performance.now());
  const t0 = now();
  const startAt = epochNow();
  let solved = 0;
  let inFlight = 0;
  let wake: (() => void) | null = null;
  port.onmessage = (e) => {
    if (e.data.type !== 'took') return;
    solved = e.data.solved;
    inFlight--;
    wake?.();
    wake = null;
  };
  const p = factory(input.projectJson, input.tsName, input.inclName);
  let blocked = 0;
  const send = async (bytes: Uint8Array) => {
    if (!bytes.length) return;
    const buf = own(bytes);
    port.postMessage({ type: 'jobs', bytes: buf }, [buf]);
    inFlight++;
    const b0 = now();
    while (inFlight >= MAX_IN_FLIGHT) await new Promise<void>((r) => (wake = r));
    blocked += now() - b0;
  };
  try {
    const takeJobs = need(p, 'takeJobs');
    let last: Uint8Array | null = null;
    const { timings } = await drive(p, { ...input, axis: null }, onProgress, opts, {
      setup: (p) => need(p, 'emitJobs')(),
      afterTs: () => void send(takeJobs()),
      drain: () => send(takeJobs()),
      finish: (p) => {
        last = need(p, 'finishJobs')();
      },
      solved: () => solved,
    });
    const rt: ReaderTimings = { wait: timings.wait, push: timings.push, blocked, finish: timings.finish, elapsed: now() - t0, startAt };
    const buf = own(last ?? new Uint8Array());
    port.postMessage({ type: 'end', bytes: buf, timings: rt }, [buf]);
    return rt;
  } catch (e) {
    port.postMessage({ type: 'fail', ...wire(e) }, []);
    throw e;
  } finally {
    try {
      p.free?.();
    } catch {
      /* already freed */
    }
  }
}

/** The solver worker's run: the jobs from `port`, then the outputs as a one-worker run's. */
export async function runSolver(
  factory: PipelineFactory,
  input: RunInput,
  port: Port<ToSolver, ToReader>,
  opts: Pick<RunOptions, 'now' | 'onCycles' | 'table'> = {},
): Promise<RunOutput> {
  const now = opts.now ?? (() => performance.now());
  const t0 = now();
  const startAt = epochNow();
  const p = factory(input.projectJson, input.tsName, input.inclName);
  try {
    const pushJobs = need(p, 'pushJobs');
    await setAxis(p, input);
    setupOutputs(p, input);
    const steer = steeringSource(p, input);
    const drain = () => steer?.drain();
    const timings = { wait: 0, push: 0, finish: 0, outputs: 0, idle: 0, startAt } as RunOutput['timings'] & { idle: number };
    let ready = now();
    await new Promise<void>((resolve, reject) => {
      port.onmessage = (e) => {
        const m = e.data;
        const t = now();
        timings.idle += t - ready;
        try {
          if (m.type === 'fail') throw fromWire(m);
          pushJobs(new Uint8Array(m.bytes));
          drain();
          const t1 = now();
          timings.push += t1 - t;
          if (m.type === 'end') {
            p.finish();
            drain();
            timings.finish = now() - t1;
            timings.solvedAt = epochNow();
            timings.reader = m.timings;
            port.onmessage = null;
            opts.onCycles?.(p, true);
            resolve();
            return;
          }
          port.postMessage({ type: 'took', solved: p.cyclesSolved() }, []);
          opts.onCycles?.(p, false);
        } catch (err) {
          port.onmessage = null;
          reject(err instanceof Error ? err : new Error(String(err)));
        }
        ready = now();
      };
    });
    return outputsOf(p, input, steer, timings, t0, now, opts.table);
  } finally {
    try {
      p.free?.();
    } catch {
      /* already freed */
    }
  }
}
