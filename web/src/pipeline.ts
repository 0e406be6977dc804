// The chunked pipeline contract of the wasm core, behind a small interface so that the run
// logic can be exercised in Vitest with a mock. The real class is `Pipeline` of web/pkg.

import type { CycleSteering, RingRecord } from './steering';

export interface PipelineLike {
  pushTotalStation(chunk: Uint8Array): void;
  endTotalStation(): void;
  pushInclinometer(chunk: Uint8Array): void;
  finish(): void;
  resultsCsv(): string;
  residualsCsv(): string;
  stderrText(): string;
  json(): string;
  cyclesSolved(): number;
  /** cycles of the total-station log, known after endTotalStation (optional in the contract) */
  cycleCount?(): number;
  /** a small HTML report (optional in the contract) */
  reportHtml?(lang?: string): string;
  /** design axis file (LandXML or point-table CSV), before the logs */
  setDesignAxis?(fileName: string, bytes: Uint8Array, alignment?: string): void;
  /** keep the inclinometer samples and their robust weights in json() for cycles until
   * maxTotal samples in all are kept; before pushInclinometer (optional in the contract) */
  keepSamples?(maxTotal: number): void;
  /** the steering of every solved cycle (needs the design axis; before pushInclinometer):
   * a feed whose take() gives the rows since the last take (docs/steering.md) */
  enableSteering?(): { take(): unknown; free?(): void };
  /** after finish(): the ring table rows, or null */
  rings?(): unknown;
  free?(): void;
}

export type PipelineFactory = (projectJson: string, tsName: string, inclName: string) => PipelineLike;

export interface RunInput {
  projectJson: string;
  ts: Blob;
  tsName: string;
  incl: Blob;
  inclName: string;
  axis?: Blob | null;
  axisName?: string;
  /** the report's language (the UI language: 'en' or 'zh') */
  lang?: string;
  /** maximum number of inclinometer samples kept for the point cloud (default KEEP_SAMPLES) */
  keepSamples?: number;
}

export interface RunOutput {
  resultsCsv: string;
  residualsCsv: string;
  stderrText: string;
  json: string;
  reportHtml?: string;
  cyclesSolved: number;
  elapsedMs: number;
  /** per solved cycle its steering rows (with a design axis and a core that has them) */
  steering?: CycleSteering[];
  /** the ring table, when the run knew rings */
  rings?: RingRecord[] | null;
}

export type Phase = 'ts' | 'incl' | 'solve';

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

export const CHUNK_BYTES = 256 * 1024;
/** Inclinometer samples kept for the point cloud, over all cycles. Each costs about 60 bytes of
 * JSON (pitch, roll, weight) in the worker's message, in JSON.parse and in IndexedDB: 500 k
 * ≈ 30 MB, which a tablet still handles (2 M would be ≈ 120 MB). */
export const KEEP_SAMPLES = 500_000;

function countLines(chunk: Uint8Array): number {
  let n = 0;
  for (let i = 0; i < chunk.length; i++) if (chunk[i] === 10) n++;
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
}

/** Feeds both logs to a pipeline chunk by chunk (File.slice, so a large log is never read at
 * once) and returns the wasm's strings unchanged. */
export async function runPipeline(
  factory: PipelineFactory,
  input: RunInput,
  onProgress: (p: Progress) => void,
  opts: RunOptions = {},
): Promise<RunOutput> {
  const chunkBytes = opts.chunkBytes ?? CHUNK_BYTES;
  const now = opts.now ?? (() => performance.now());
  const every = opts.progressEveryMs ?? 100;
  const t0 = now();
  const total = input.ts.size + input.incl.size;
  let bytes = 0;
  let rows = 0;
  let lastReport = -Infinity;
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
  const p = factory(input.projectJson, input.tsName, input.inclName);
  let ended = false;
  const solved = () => { try { return p.cyclesSolved(); } catch { return undefined; } };
  const count = () => { try { return ended && p.cycleCount ? p.cycleCount() : undefined; } catch { return undefined; } };
  try {
    const feed = async (blob: Blob, phase: Phase, push: (c: Uint8Array) => void) => {
      for (let off = 0; off < blob.size; off += chunkBytes) {
        check();
        const chunk = new Uint8Array(await blob.slice(off, off + chunkBytes).arrayBuffer());
        push(chunk);
        bytes += chunk.length;
        rows += countLines(chunk);
        report(phase);
        if (opts.between) await opts.between();
      }
      report(phase, true);
    };
    if (input.axis) {
      if (typeof p.setDesignAxis !== 'function') throw new Error('this build of the core cannot read a design axis');
      p.setDesignAxis(input.axisName ?? 'axis', new Uint8Array(await input.axis.arrayBuffer()));
    }
    if (typeof p.keepSamples === 'function') p.keepSamples(input.keepSamples ?? KEEP_SAMPLES);
    report('ts', true);
    await feed(input.ts, 'ts', (c) => p.pushTotalStation(c));
    check();
    p.endTotalStation();
    ended = true;
    const steerFeed = input.axis && typeof p.enableSteering === 'function' ? p.enableSteering() : null;
    // the steering is drained as the cycles are solved (the core's buffer stays small)
    const steering: CycleSteering[] = [];
    const drain = () => { if (steerFeed) for (const x of steerFeed.take() as CycleSteering[]) steering.push(x); };
    await feed(input.incl, 'incl', (c) => { p.pushInclinometer(c); drain(); });
    check();
    report('solve', true);
    if (opts.between) await opts.between();
    p.finish();
    drain();
    steerFeed?.free?.();
    return {
      ...(steerFeed ? { steering } : {}),
      ...(typeof p.rings === 'function' ? { rings: p.rings() as RingRecord[] | null } : {}),
      resultsCsv: p.resultsCsv(),
      residualsCsv: p.residualsCsv(),
      stderrText: p.stderrText(),
      json: p.json(),
      ...(typeof p.reportHtml === 'function' ? { reportHtml: p.reportHtml(input.lang) } : {}),
      cyclesSolved: p.cyclesSolved(),
      elapsedMs: now() - t0,
    };
  } finally {
    try {
      p.free?.();
    } catch {
      /* already freed */
    }
  }
}

/** Returns a factory for the wasm module's `Pipeline` class, or throws a clear error when the
 * core in this build has none. */
export function wasmFactory(mod: Record<string, unknown>): PipelineFactory {
  const Cls = mod['Pipeline'] as (new (a: string, b: string, c: string) => PipelineLike) | undefined;
  if (typeof Cls !== 'function') {
    throw new Error('This build of the core has no Pipeline class (the chunked log pipeline); rebuild the wasm from a newer main.');
  }
  return (a, b, c) => new Cls(a, b, c);
}
