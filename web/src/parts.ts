// A run's per-cycle results on their way from the worker to the main thread (docs/performance.md
// "the run's flow"): parts of PART_ROWS cycles as columns (`TablePart`: typed arrays and a few
// string arrays, no object per cycle), cut from the core's table while the run goes (`Pipeline.tablePart`:
// the core solves the cycles in order, so the cycles before the last one solved are final) or
// from a whole table (a saved run, the end of a small run), and turned into the rows and plot
// cycles on the main thread (results.ts rowOf / infoOf), one part per task. At the end of a long
// run only the last part and the head remain to be sent, and the worker's own whole table is the
// parts it sent joined with the core's rest of it (joinTable: no second copy of the per-cycle
// fields out of wasm memory).
import type { CycleInfo } from './viz';
import type { CycleRow } from './cycles';
import type { RunInput } from './pipeline';
import type { TableRest } from '../pkg/shieldpose.js';
import { axisOf, cols, detailOf, infoOf, rowOf, steeringLookup, withSteering, type CycleDetail, type ResultTable, type RunHead, type RunOutput, type RunSummary, type TablePart } from './results';

/** cycles per part: each part is its own message and its own main-thread task (≈ 2–4 ms on a
 * quiet machine to make 250 rows; 500 reached 80 ms at load 8 on the 2 cores) */
export const PART_ROWS = 250;
/** runs with at most this many cycles send every cycle's detail along (cut at the run's end) */
export const PRELOAD_CYCLES = 2000;

export interface RunPart {
  /** cycles table.from .. table.from + table.n, as columns */
  table: TablePart;
  /** detail of these cycles, sent along for small runs */
  details?: [string, CycleDetail][];
}

/** Cycles from .. from + max of a whole table (fewer at its end), with buffers of their own (to
 * transfer; the table stays usable). */
export function sliceTable(t: ResultTable, from: number, max = PART_ROWS): TablePart {
  const a = Math.min(Math.max(0, from), t.n), b = Math.min(t.n, a + max);
  const numbers: Record<string, Float64Array> = {};
  for (const [k, v] of Object.entries(t.numbers)) numbers[k] = v.slice(a, b);
  return {
    from: a, n: b - a, cycle: t.cycle.slice(a, b), time: t.time.slice(a, b), status: t.status.slice(a, b), excluded: t.excluded.slice(a, b),
    statusCode: t.statusCode.slice(a, b), statusMessage: (t.statusMessage ?? []).slice(a, b), numbers, sampleStart: t.sampleStart.slice(a, b + 1), hasAxis: t.axis !== null,
  };
}

/** The buffers of a part's typed arrays (each once), to transfer with its message. */
export function transferables(p: TablePart): ArrayBuffer[] {
  const s = new Set<ArrayBuffer>();
  for (const a of [p.statusCode, p.sampleStart, ...Object.values(p.numbers)]) s.add(a.buffer as ArrayBuffer);
  return [...s];
}

/** The whole table of a run from the parts it sent (in order, every cycle) and the core's rest
 * of it (`tableRest()`: residual rows, kept samples, names, axis): what `table()` gives, without
 * making the per-cycle fields a second time. */
export function joinTable(parts: TablePart[], rest: TableRest): ResultTable {
  const n = rest.n;
  let at = 0;
  for (const p of parts) {
    if (p.from !== at) throw new PartOrderError(p.from, at);
    at += p.n;
  }
  if (at !== n) throw new Error(`the parts have ${at} cycles, the table ${n}`);
  // concat, not flatMap: V8's flatMap is tens of times slower on 22 000 strings
  const texts = <K extends 'cycle' | 'time' | 'status' | 'excluded' | 'statusMessage'>(k: K): TablePart[K] =>
    ([] as unknown[]).concat(...parts.map((p) => p[k])) as TablePart[K];
  const numbers: Record<string, Float64Array> = {};
  for (const k of Object.keys(parts[0]?.numbers ?? {})) {
    const a = new Float64Array(n);
    for (const p of parts) a.set(p.numbers[k], p.from);
    numbers[k] = a;
  }
  const statusCode = new Uint8Array(n);
  for (const p of parts) statusCode.set(p.statusCode, p.from);
  return {
    ...rest, cycle: texts('cycle'), time: texts('time'), status: texts('status'), excluded: texts('excluded'),
    statusCode, statusMessage: texts('statusMessage'), numbers,
  };
}

/** What a PartStream reads of the core's Pipeline. */
export interface PartSource {
  cyclesSolved(): number;
  tablePart?(from: number, max: number): TablePart;
  table?(): ResultTable;
  tableRest?(): TableRest;
}

/** The worker's side while a run goes: posts each whole part of PART_ROWS cycles as soon as
 * they are solved, once the run has more than PRELOAD_CYCLES cycles (a smaller run's parts
 * carry their detail: prepare() cuts them at its end); after finish() the rest. */
export class PartStream {
  /** cycles posted so far (the first cycle prepare() still has to cut) */
  sent = 0;
  /** ms spent cutting parts */
  ms = 0;
  private readonly rows: number;
  private readonly after: number;
  /** the parts sent (for table(); kept when `keep`: they must then be posted without transfer) */
  private readonly kept: TablePart[] | null;
  /** `rows`, `after`: PART_ROWS and PRELOAD_CYCLES (tests use smaller ones) */
  constructor(private readonly post: (part: RunPart) => void, opts: { rows?: number; after?: number; keep?: boolean } = {}) {
    this.rows = opts.rows ?? PART_ROWS;
    this.after = opts.after ?? PRELOAD_CYCLES;
    this.kept = opts.keep ? [] : null;
  }

  /** After finish(): the run's whole table, joined from the parts kept and the core's rest when
   * every cycle went as a part, else the core's table(). */
  table(p: PartSource & { table(): ResultTable }): ResultTable {
    if (this.kept && this.sent > 0 && typeof p.tableRest === 'function') {
      const rest = p.tableRest();
      if (rest.n === this.sent) return joinTable(this.kept, rest);
    }
    return p.table();
  }

  /** After a push (end: after finish(), every cycle left). */
  take(p: PartSource, end: boolean) {
    if (typeof p.tablePart !== 'function') return;
    const solved = p.cyclesSolved();
    if (solved <= this.after) return;
    const t0 = performance.now();
    while (end ? this.sent < solved : solved - this.sent >= this.rows) {
      const table = p.tablePart(this.sent, this.rows);
      if (table.n === 0 || (!end && table.n < this.rows)) break;
      this.post({ table });
      this.kept?.push(table);
      this.sent += table.n;
    }
    this.ms += performance.now() - t0;
  }
}

export interface Prepared {
  head: RunHead;
  /** made one at a time as they are taken */
  parts: Iterable<RunPart>;
}

/** A run's head and its parts from cycle `from` on (the cycles before were streamed: `ms` the
 * time that took), cut from its typed results. */
export function prepare(key: string, out: RunOutput, table: Blob, from = 0, ms = 0): Prepared {
  const t = out.table;
  const head: RunHead = {
    key, axis: axisOf(t), messages: out.messages, stderrText: out.stderrText, cyclesSolved: out.cyclesSolved, elapsedMs: out.elapsedMs, files: out.files, table,
    ...(out.timings ? { timings: out.timings } : {}),
    ...('inputs' in out && out.inputs ? { inputs: out.inputs as RunInput } : {}),
    ...(out.rings !== undefined ? { rings: out.rings } : {}),
    prepareMs: ms,
  };
  const steerOf = steeringLookup(out);
  function* parts(): Generator<RunPart> {
    const preload = t.n <= PRELOAD_CYCLES;
    for (let i = from; i === 0 || i < t.n; i += PART_ROWS) {
      const t0 = performance.now();
      const part: RunPart = { table: sliceTable(t, i) };
      if (preload) {
        part.details = [];
        for (let k = i; k < i + part.table.n; k++) part.details.push([t.cycle[k], withSteering(detailOf(t, k), steerOf(t.cycle[k]))]);
      }
      head.prepareMs! += performance.now() - t0;
      yield part;
    }
  }
  return { head, parts: parts() };
}

/** A part that does not continue the cycles taken so far (a programming error between the
 * worker and the main thread: parts are sent in cycle order). */
export class PartOrderError extends Error {
  constructor(got: number, want: number) {
    super(`result part out of order: it starts at cycle ${got}, ${want} taken`);
    this.name = 'PartOrderError';
  }
}

/** The per-cycle lists of a run, filled part by part (each part in the task it arrives in). */
export class Assembly {
  rows: CycleRow[] = [];
  cycles: CycleInfo[] = [];
  byCycle = new Map<string, CycleInfo>();
  details = new Map<string, CycleDetail>();
  add(p: RunPart) {
    const t = p.table;
    if (t.from !== this.rows.length) throw new PartOrderError(t.from, this.rows.length);
    const c = cols(t);
    for (let i = 0; i < t.n; i++) {
      this.rows.push(rowOf(t, c, i));
      const info = infoOf(t, c, i);
      this.cycles.push(info);
      this.byCycle.set(info.cycle, info);
    }
    if (p.details) for (const [c, d] of p.details) this.details.set(c, d);
  }
  done(head: RunHead): RunSummary {
    return { ...head, rows: this.rows, cycles: this.cycles, byCycle: this.byCycle, details: this.details };
  }
}

export function assemble(head: RunHead, parts: Iterable<RunPart>): RunSummary {
  const a = new Assembly();
  for (const p of parts) a.add(p);
  return a.done(head);
}
