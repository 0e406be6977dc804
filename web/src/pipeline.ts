// The chunked pipeline contract of the wasm core, typed against the wasm-bindgen .d.ts
// (web/pkg/shieldpose.d.ts), behind a small interface so that the run logic can be exercised in
// Vitest with a mock. The real class is `Pipeline` of web/pkg.
import type { Pipeline } from '../pkg/shieldpose.js';
import type { RunFiles, RunOutput } from './results';
import type { CycleSteering, RingRecord } from './steering';

/** What runPipeline uses of the wasm class: its exact signatures (the optional ones may be
 * missing in a mock). */
export type PipelineLike = Pick<Pipeline,
  'pushTotalStation' | 'endTotalStation' | 'pushInclinometer' | 'finish' | 'cyclesSolved' | 'table' | 'messages'
  | 'resultsCsvBytes' | 'residualsCsvBytes' | 'jsonBytes' | 'stderrText'>
  & Partial<Pick<Pipeline, 'cycleCount' | 'reportHtmlBytes' | 'setDesignAxis' | 'keepSamples' | 'samplesInJson' | 'free'>>
  // the steering (docs/steering.md): a feed of each solved cycle's rows, and the ring table
  & { enableSteering?(): { take(): unknown; free?(): void }; rings?(): unknown };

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

export const CHUNK_BYTES = 1024 * 1024;
/** Inclinometer samples kept for the point cloud, over all cycles: 24 bytes each (pitch, roll,
 * weight as f64) in the typed results: 500 k ≈ 12 MB. */
export const KEEP_SAMPLES = 500_000;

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
}

/** Feeds both logs to a pipeline chunk by chunk (File.slice, so a large log is never read at
 * once) and returns the typed results, the messages and the download Blobs. */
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
      // the next chunk is read while the core works on this one
      const read = (off: number) => (off < blob.size ? blob.slice(off, off + chunkBytes).arrayBuffer() : null);
      let next = read(0);
      for (let off = 0; next; off += chunkBytes) {
        check();
        const chunk = new Uint8Array(await next);
        next = read(off + chunkBytes);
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
    // the samples go to the typed results only: the JSON download stays the CLI's
    if (typeof p.samplesInJson === 'function') p.samplesInJson(false);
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
    // the downloads: Blobs of the wasm bytes (no text decoding), byte-identical to the CLI's files
    const blob = (b: Uint8Array, type: string) => new Blob([b as Uint8Array<ArrayBuffer>], { type });
    const files: RunFiles = {
      resultsCsv: blob(p.resultsCsvBytes(), 'text/csv'),
      residualsCsv: blob(p.residualsCsvBytes(), 'text/csv'),
      json: blob(p.jsonBytes(), 'application/json'),
      ...(typeof p.reportHtmlBytes === 'function' ? { reportHtml: blob(p.reportHtmlBytes(input.lang), 'text/html') } : {}),
    };
    return {
      ...(steerFeed ? { steering } : {}),
      ...(typeof p.rings === 'function' ? { rings: p.rings() as RingRecord[] | null } : {}),
      table: p.table(),
      messages: p.messages(),
      files,
      stderrText: p.stderrText(),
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
export function wasmFactory(Cls: (new (projectJson: string, tsName: string, inclName: string) => PipelineLike) | undefined): PipelineFactory {
  if (typeof Cls !== 'function') {
    throw new Error('This build of the core has no Pipeline class (the chunked log pipeline); rebuild the wasm from a newer main.');
  }
  return (a, b, c) => new Cls(a, b, c);
}
