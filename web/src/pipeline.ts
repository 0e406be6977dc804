// The chunked pipeline contract of the wasm core, typed against the wasm-bindgen .d.ts
// (web/pkg/shieldpose.d.ts), behind a small interface so that the run logic can be exercised in
// Vitest with a mock. The real class is `Pipeline` of web/pkg.
import type { Pipeline } from '../pkg/shieldpose.js';
import type { Pipeline as ColdPipeline } from '../pkg-cold/shieldpose_cold.js';
import type { ResultTable, RunFiles, RunOutput } from './results';
import type { RingRecord, SteeringRow } from './steering';

/** What every run through a core uses (the hot module's `Pipeline`, web/pkg, and the cold
 * module's, web/pkg-cold): their exact signatures (the optional ones may be missing in a mock or in
 * one of the two modules). */
export type DriveLike = Pick<Pipeline, 'pushTotalStation' | 'endTotalStation' | 'pushInclinometer' | 'finish' | 'cyclesSolved'>
  & Partial<Pick<Pipeline, 'cycleCount' | 'rowsRead' | 'setDesignAxisGeometry' | 'setRings' | 'keepSamples' | 'samplesInJson' | 'setOutputs' | 'free'
    // a run over two workers: the reader's and the solver's side (jobs.ts)
    | 'emitJobs' | 'takeJobs' | 'finishJobs' | 'pushJobs'>>
  // the cold module's: the axis readers, the JSON export and the report
  & Partial<Pick<ColdPipeline, 'setDesignAxis' | 'reportHtmlBytes' | 'setJsonOnly' | 'takeJsonCycles' | 'jsonHead' | 'jsonTail'
    // the CSVs on request (runCsvExport; the hot module writes no CSV text)
    | 'setCsvOnly' | 'takeResultsCsvBytes' | 'takeResidualsCsvBytes'>>;

/** What runPipeline uses of the hot module's class. */
export type PipelineLike = DriveLike & Pick<Pipeline, 'table' | 'messages' | 'stderrText'>
  // the cycles solved so far, while the run goes, and the rest of the table (parts.ts PartStream)
  & Partial<Pick<Pipeline, 'tablePart' | 'tableRest'>>
  // the steering (docs/steering.md): a cycle's rows computed when it is looked at, and the ring table
  & { keepSteering?(): { rows(cycle: string): unknown; free?(): void }; rings?(): unknown };

export type Factory<P> = (projectJson: string, tsName: string, inclName: string) => P;
export type PipelineFactory = Factory<PipelineLike>;

export interface RunInput {
  projectJson: string;
  ts: Blob;
  tsName: string;
  incl: Blob;
  inclName: string;
  axis?: Blob | null;
  axisName?: string;
  /** the axis read by the cold module (cold.ts withAxisGeometry): what the hot module takes */
  axisGeometry?: Uint8Array;
  /** the rings file (`ring,chainage_m`, docs/steering.md "Ring table"; needs the axis) */
  rings?: Blob | null;
  ringsName?: string;
  /** the report's language (the UI language: 'en' or 'zh') */
  lang?: string;
  /** maximum number of inclinometer samples kept for the point cloud (default KEEP_SAMPLES) */
  keepSamples?: number;
}

export type Phase = 'ts' | 'incl' | 'solve';

/** Where a run's time went (ms): waiting for Blob chunks, in the core's push calls, in finish(),
 * and making the outputs (download bytes, typed results). Printed by `make bench-web`. */
export interface RunTimings {
  wait: number;
  push: number;
  finish: number;
  outputs: number;
  /** a run over two workers (jobs.ts): the other worker's timings, as it reported them */
  reader?: ReaderTimings;
  /** the solver: ms waiting for the reader's next jobs */
  idle?: number;
  /** when the run started and when its last cycle was solved (epoch ms, `epochNow`: comparable
   * across the page and its workers; `make bench-web` maps them onto the page's clock) */
  startAt?: number;
  solvedAt?: number;
  /** of `outputs`: ms in the core's table() (the rest: the download Blobs, the messages) */
  table?: number;
  /** ms packing the typed results into a Blob (packTable, for IndexedDB) */
  pack?: number;
}

/** Now in epoch ms (performance.timeOrigin + now: the same clock in the page and its workers). */
export const epochNow = () => performance.timeOrigin + performance.now();

/** The reader worker's time (ms): waiting for Blob chunks, in its push calls (parsing, cycle
 * windows, encoding the jobs), and waiting for the solver to take its jobs (flow control). */
export interface ReaderTimings {
  wait: number;
  push: number;
  blocked: number;
  finish: number;
  elapsed: number;
  /** epoch ms (epochNow) */
  startAt?: number;
}

export interface Progress {
  phase: Phase;
  /** bytes pushed so far, over both files */
  bytes: number;
  totalBytes: number;
  /** physical lines pushed so far, over both files */
  rows: number;
  rowsPerSec: number;
  mbPerSec: number;
  /** cycles solved so far and cycles found, when the core tells */
  cyclesSolved?: number;
  cycleCount?: number;
}

export const CHUNK_BYTES = 1024 * 1024;
/** Chunk reads kept in flight ahead of the core (each a `Blob.slice().arrayBuffer()`) when the Blob
 * cannot stream: with one, the reader worker waited ≈ 0.5 s for I/O on the 104 MB log
 * (docs/performance.md "the run's flow"); a Blob with `stream()` is read as a stream. */
export const READS_AHEAD = 4;
/** Inclinometer samples kept for the point cloud, over all cycles: 24 bytes each (pitch, roll,
 * weight as f64) in the typed results: 500 k ≈ 12 MB. */
export const KEEP_SAMPLES = 500_000;

/** The line ends of a chunk: the rows of a core without `rowsRead` (a mock). */
function countLines(chunk: Uint8Array): number {
  let n = 0;
  for (let i = chunk.indexOf(10); i >= 0; i = chunk.indexOf(10, i + 1)) n++;
  return n;
}

export class CancelledError extends Error {
  constructor() {
    super('cancelled');
    this.name = 'CancelledError';
  }
}

export interface RunOptions {
  chunkBytes?: number;
  /** Called between chunks; the main-thread fallback yields to the event loop here. */
  between?: () => Promise<void> | void;
  isCancelled?: () => boolean;
  now?: () => number;
  /** Minimum milliseconds between two progress reports (the last one is always sent). */
  progressEveryMs?: number;
  /** chunk reads in flight (default READS_AHEAD) for a Blob without `stream()` */
  readsAhead?: number;
  /** After each push that may have solved cycles, and once after finish() (`end`), before the
   * outputs are made: the worker sends the cycles solved so far (parts.ts PartStream). */
  onCycles?: (p: PipelineLike, end: boolean) => void;
  /** the run's typed results after finish() (default: the core's table()) */
  table?: (p: PipelineLike) => ResultTable;
}

/** What `drive` leaves to its callers: set the outputs up before the logs, take them after. */
export interface Stage<P extends DriveLike = PipelineLike> {
  setup(p: P): void;
  /** after the total-station log has ended */
  afterTs?(p: P): void;
  /** after each inclinometer chunk, and after finish() (awaited outside the push timing) */
  drain?(p: P): void | Promise<void>;
  /** ends the logs instead of p.finish() */
  finish?(p: P): void | Promise<void>;
  /** cycles solved so far, when not the pipeline's own count */
  solved?(): number | undefined;
}

/** Feeds both logs to a pipeline chunk by chunk (File.slice, so a large log is never read at
 * once), then finishes it; `stage` sets the outputs up and drains them. */
export async function drive<P extends DriveLike>(
  p: P,
  input: RunInput,
  onProgress: (p: Progress) => void,
  opts: RunOptions,
  stage: Stage<P>,
): Promise<{ timings: RunTimings; t0: number; now: () => number }> {
  const chunkBytes = opts.chunkBytes ?? CHUNK_BYTES;
  const now = opts.now ?? (() => performance.now());
  const every = opts.progressEveryMs ?? 100;
  const t0 = now();
  const total = input.ts.size + input.incl.size;
  let bytes = 0;
  let rows = 0;
  let lastReport = -Infinity;
  let ended = false;
  const timings: RunTimings = { wait: 0, push: 0, finish: 0, outputs: 0, startAt: epochNow() };
  const solved = () => { try { return stage.solved ? stage.solved() : p.cyclesSolved(); } catch { return undefined; } };
  const count = () => { try { return ended && p.cycleCount ? p.cycleCount() : undefined; } catch { return undefined; } };
  const report = (phase: Phase, force = false) => {
    const t = now();
    if (!force && t - lastReport < every) return;
    lastReport = t;
    const s = Math.max((t - t0) / 1000, 1e-6);
    onProgress({ phase, bytes, totalBytes: total, rows, rowsPerSec: rows / s, mbPerSec: bytes / 1e6 / s, cyclesSolved: solved(), cycleCount: count() });
  };
  const check = () => {
    if (opts.isCancelled?.()) throw new CancelledError();
  };
  const ahead = Math.max(1, opts.readsAhead ?? READS_AHEAD);
  type Push = (c: Uint8Array) => void;
  type After = (() => void | Promise<void>) | undefined;
  /** After each `chunkBytes` of the file (and its last bytes): the stage's drain, progress. */
  const boundary = async (phase: Phase, size: number, lines: number, after: After) => {
    const d = after?.();
    if (d) await d;
    bytes += size;
    rows = p.rowsRead ? p.rowsRead() : rows + lines;
    report(phase);
    if (opts.between) await opts.between();
  };
  const pushTimed = (push: Push, c: Uint8Array) => {
    const t = now();
    push(c);
    timings.push += now() - t;
  };
  // The file as the browser streams it (Blob.stream(): no Blob slice, read or ArrayBuffer per
  // chunk; docs/performance.md "Round 2 session 5"): its pieces pushed as they come, cut at the
  // multiples of `chunkBytes`, where the stage drains (one jobs message per chunk, as before).
  const feedStream = async (blob: Blob, phase: Phase, push: Push, after: After) => {
    const reader = blob.stream().getReader();
    let done = false;
    try {
      let inChunk = 0, lines = 0;
      for (;;) {
        check();
        const w0 = now();
        const r = await reader.read();
        timings.wait += now() - w0;
        if (r.done) break;
        let v: Uint8Array = r.value;
        while (v.length) {
          check();
          const piece = v.length > chunkBytes - inChunk ? v.subarray(0, chunkBytes - inChunk) : v;
          v = v.subarray(piece.length);
          pushTimed(push, piece);
          if (!p.rowsRead) lines += countLines(piece);
          inChunk += piece.length;
          if (inChunk === chunkBytes) {
            await boundary(phase, inChunk, lines, after);
            inChunk = lines = 0;
          }
        }
      }
      done = true;
      if (inChunk) await boundary(phase, inChunk, lines, after);
    } finally {
      if (!done) reader.cancel().catch(() => {});
    }
    report(phase, true);
  };
  const feed = async (blob: Blob, phase: Phase, push: Push, after?: After) => {
    if (typeof blob.stream === 'function') return feedStream(blob, phase, push, after);
    // the next chunks are read while the core works on this one (a cancelled run leaves its
    // reads unawaited: they are caught here)
    const reads: Promise<ArrayBuffer>[] = [];
    let next = 0;
    const fill = () => {
      for (; reads.length < ahead && next < blob.size; next += chunkBytes) {
        const r = blob.slice(next, next + chunkBytes).arrayBuffer();
        r.catch(() => {});
        reads.push(r);
      }
    };
    fill();
    while (reads.length) {
      check();
      const w0 = now();
      const chunk = new Uint8Array(await reads.shift()!);
      fill();
      timings.wait += now() - w0;
      pushTimed(push, chunk);
      await boundary(phase, chunk.length, p.rowsRead ? 0 : countLines(chunk), after);
    }
    report(phase, true);
  };
  await setAxis(p, input);
  stage.setup(p);
  report('ts', true);
  await feed(input.ts, 'ts', (c) => p.pushTotalStation(c));
  check();
  p.endTotalStation();
  ended = true;
  stage.afterTs?.(p);
  await feed(input.incl, 'incl', (c) => p.pushInclinometer(c), stage.drain && (() => stage.drain!(p)));
  check();
  report('solve', true);
  if (opts.between) await opts.between();
  const f0 = now();
  if (stage.finish) await stage.finish(p);
  else {
    p.finish();
    await stage.drain?.(p);
  }
  timings.finish = now() - f0;
  timings.solvedAt = epochNow();
  return { timings, t0, now };
}

/** The run's design axis: the bytes the cold module read it into (hot module), else the file
 * (the cold module's own reader); then the rings file, if any (the core reads it whole). */
export async function setAxis(p: DriveLike, input: RunInput) {
  if (!input.axis) return;
  if (input.axisGeometry && typeof p.setDesignAxisGeometry === 'function') p.setDesignAxisGeometry(input.axisName ?? 'axis', input.axisGeometry);
  else if (typeof p.setDesignAxis === 'function') p.setDesignAxis(input.axisName ?? 'axis', new Uint8Array(await input.axis.arrayBuffer()));
  else throw new Error('this build of the core cannot read a design axis');
  if (!input.rings) return;
  if (typeof p.setRings !== 'function') throw new Error('this build of the core cannot read a rings file');
  p.setRings(input.ringsName ?? 'rings.csv', new Uint8Array(await input.rings.arrayBuffer()));
}

function freed(p: DriveLike) {
  try {
    p.free?.();
  } catch {
    /* already freed */
  }
}

const blob = (b: Uint8Array | Uint8Array[], type: string) => new Blob((Array.isArray(b) ? b : [b]) as Uint8Array<ArrayBuffer>[], { type });

/** Runs both logs through the core and returns its typed results and its messages. The
 * downloads are not made here: the results and residuals CSVs (runCsvExport) and the JSON export
 * (runJsonExport) are made when they are asked for, by another run of the same inputs. */
export async function runPipeline(
  factory: PipelineFactory,
  input: RunInput,
  onProgress: (p: Progress) => void,
  opts: RunOptions = {},
): Promise<RunOutput> {
  const p = factory(input.projectJson, input.tsName, input.inclName);
  let steer: SteeringSource | null = null;
  try {
    const { timings, t0, now } = await drive(p, input, onProgress, opts, {
      afterTs(p) {
        steer = steeringSource(p, input);
      },
      drain(p) {
        steer?.drain();
        opts.onCycles?.(p, false);
      },
      setup(p) {
        setupOutputs(p, input);
      },
    });
    opts.onCycles?.(p, true);
    return outputsOf(p, input, steer as SteeringSource | null, timings, t0, now, opts.table);
  } finally {
    freed(p);
  }
}

/** The outputs of a finished run (the one worker's or the solver's): the typed results, the
 * messages, the ring table (and the report, from a core that makes it during the run). */
export function outputsOf(p: PipelineLike, input: RunInput, steer: SteeringSource | null, timings: RunTimings, t0: number, now: () => number, tableOf?: (p: PipelineLike) => ResultTable): RunOutput {
  const f1 = now();
  const files: RunFiles = typeof p.reportHtmlBytes === 'function' ? { reportHtml: blob(p.reportHtmlBytes(input.lang), 'text/html') } : {};
  const f2 = now();
  const table = tableOf ? tableOf(p) : p.table();
  timings.table = now() - f2;
  timings.outputs = now() - f1;
  return {
    ...(steer ? steer.output() : {}),
    ...(typeof p.rings === 'function' ? { rings: p.rings() as RingRecord[] | null } : {}),
    table, messages: p.messages(), timings, files, stderrText: p.stderrText(), cyclesSolved: p.cyclesSolved(), elapsedMs: now() - t0,
  };
}

/** A run's steering (with a design axis; docs/steering.md), on request: the core keeps the
 * cycles' steering inputs (keepSteering) and computes a cycle's rows when it is looked at. */
export interface SteeringSource {
  drain(): void;
  output(): Pick<RunOutput, 'steerOf' | 'steerFree'>;
}

export function steeringSource(p: PipelineLike, input: RunInput): SteeringSource | null {
  if (!input.axis || typeof p.keepSteering !== 'function') return null;
  const log = p.keepSteering();
  return {
    drain() {},
    output: () => ({ steerOf: (c: string) => (log.rows(c) as SteeringRow[] | null) ?? undefined, steerFree: () => log.free?.() }),
  };
}

/** The steering of a saved run (docs/steering.md), made again after a reload: the run's saved
 * inputs read once more with no output but the steering log (`keepSteering`), whose rows are
 * then computed when a cycle is looked at — the same core, the same numbers as the run's own.
 * `null` when the inputs hold no design axis read into the hot module's bytes (`axisGeometry`). */
export async function runSteering(factory: PipelineFactory, input: RunInput, opts: RunOptions = {}): Promise<Pick<RunOutput, 'steerOf' | 'steerFree'> | null> {
  if (!input.axis || !input.axisGeometry) return null;
  const p = factory(input.projectJson, input.tsName, input.inclName);
  let steer: SteeringSource | null = null;
  try {
    await drive(p, input, () => {}, opts, {
      setup(p) {
        // no CSV text, no report summary, no kept samples: only the steering log
        p.setOutputs?.(false, false, false);
        p.keepSamples?.(0);
      },
      afterTs(p) {
        steer = steeringSource(p, input);
      },
    });
    return (steer as SteeringSource | null)?.output() ?? null;
  } finally {
    freed(p);
  }
}

/** Where a shown run's steering is (the worker's run shown, the main-thread fallback's). */
export interface SteeringHolder {
  steerOf?: (cycle: string) => SteeringRow[] | undefined;
  free?: () => void;
  /** a saved run's inputs: its steering is made again from them at the first request */
  inputs?: RunInput;
  steering?: Promise<void>;
}

/** A cycle's steering rows of the run in `h`; for a saved run the steering log is made first
 * (runSteering, once; the read stops as soon as `shown()` says another run is shown). */
export async function steeringRows(h: SteeringHolder, cycle: string, factory: () => Promise<PipelineFactory>, shown: () => boolean, opts: RunOptions = {}): Promise<SteeringRow[] | undefined> {
  if (!h.steerOf && h.inputs && !h.steering) {
    const inputs = h.inputs;
    h.steering = (async () => {
      const o = await runSteering(await factory(), inputs, { ...opts, isCancelled: () => !shown() });
      if (!o) return;
      if (!shown()) {
        o.steerFree?.();
        return;
      }
      h.steerOf = o.steerOf;
      if (o.steerFree) h.free = o.steerFree;
    })();
  }
  await h.steering;
  return h.steerOf?.(cycle);
}

/** The solver's side of setting up a run (one worker, or the solver of two): the typed results
 * and the report summary, no CSV text (made on request: runCsvExport), no JSON; the kept samples
 * for the typed results only. */
export function setupOutputs(p: PipelineLike, input: RunInput) {
  // the report's summary only in a core that makes the report (the hot module does not: cold.ts)
  p.setOutputs?.(false, typeof p.reportHtmlBytes === 'function', false);
  if (typeof p.keepSamples === 'function') p.keepSamples(input.keepSamples ?? KEEP_SAMPLES);
  // the samples go to the typed results only: the JSON export stays the CLI's
  if (typeof p.samplesInJson === 'function') p.samplesInJson(false);
}

/** The JSON export of a run (formats.md "JSON export"; the CLI's `--json` file), made by running
 * the same inputs again with only the JSON on; its cycle objects are taken out of wasm memory as
 * they are written. */
export async function runJsonExport(factory: Factory<DriveLike>, input: RunInput, onProgress: (p: Progress) => void = () => {}, opts: RunOptions = {}): Promise<Blob> {
  const p = factory(input.projectJson, input.tsName, input.inclName);
  const parts: Uint8Array[] = [];
  try {
    await drive(p, input, onProgress, opts, {
      setup(p) {
        if (typeof p.setJsonOnly !== 'function') throw new Error('this build of the core cannot make the JSON export');
        p.setJsonOnly();
      },
      drain(p) {
        const b = p.takeJsonCycles?.();
        if (b && b.length) parts.push(b);
      },
    });
    if (!p.jsonHead || !p.jsonTail) throw new Error('this build of the core cannot make the JSON export');
    return blob([p.jsonHead(), ...parts, p.jsonTail()], 'application/json');
  } finally {
    freed(p);
  }
}

/** The results and residuals CSVs of a run (the CLI's `--out` and `--residuals` files, byte for
 * byte), made by running the same inputs again with only the two CSVs on; their bytes are taken
 * out of wasm memory after each chunk (no text decoding) into the Blobs. */
export async function runCsvExport(factory: Factory<DriveLike>, input: RunInput, opts: RunOptions = {}): Promise<CsvFiles> {
  const p = factory(input.projectJson, input.tsName, input.inclName);
  const results: Uint8Array[] = [];
  const residuals: Uint8Array[] = [];
  const take = (p: DriveLike) => {
    const r = p.takeResultsCsvBytes!();
    if (r.length) results.push(r);
    const s = p.takeResidualsCsvBytes!();
    if (s.length) residuals.push(s);
  };
  try {
    await drive(p, input, () => {}, opts, {
      setup(p) {
        if (typeof p.setCsvOnly !== 'function' || typeof p.takeResultsCsvBytes !== 'function' || typeof p.takeResidualsCsvBytes !== 'function') throw new Error('this build of the core cannot make the CSV files');
        p.setCsvOnly();
      },
      // the headers are written when the total-station log ends
      afterTs: take,
      drain: take,
    });
    return { resultsCsv: blob(results, 'text/csv'), residualsCsv: blob(residuals, 'text/csv') };
  } finally {
    freed(p);
  }
}

/** The two CSV downloads of a run. */
export interface CsvFiles {
  resultsCsv: Blob;
  residualsCsv: Blob;
}

/** The HTML report of a run (the CLI's `--report` file, in `lang`), made by running the same
 * inputs again with only the report's summary kept (the cold module: web/pkg-cold). */
export async function runReport(factory: Factory<DriveLike>, input: RunInput, lang?: string, opts: RunOptions = {}): Promise<Blob> {
  const p = factory(input.projectJson, input.tsName, input.inclName);
  try {
    await drive(p, input, () => {}, opts, {
      setup(p) {
        if (typeof p.reportHtmlBytes !== 'function' || typeof p.setOutputs !== 'function') throw new Error('this build of the core cannot make the report');
        // the report's summary only, no CSV text
        p.setOutputs(false, true, false);
      },
    });
    return blob(p.reportHtmlBytes!(lang ?? input.lang), 'text/html');
  } finally {
    freed(p);
  }
}

/** Returns a factory for the wasm module's `Pipeline` class, or throws a clear error when the
 * core in this build has none. */
export function wasmFactory<P extends DriveLike>(Cls: (new (projectJson: string, tsName: string, inclName: string) => P) | undefined): Factory<P> {
  if (typeof Cls !== 'function') {
    throw new Error('This build of the core has no Pipeline class (the chunked log pipeline); rebuild the wasm from a newer main.');
  }
  return (a, b, c) => new Cls(a, b, c);
}
