// What the main thread gets of a run: compact per-cycle rows (table, plots, guidance) built
// from the core's typed results (`Pipeline.table()`: one typed array per field, no text to
// parse), the run's messages as data (`Pipeline.messages()`), and the downloads as Blobs made
// from the wasm bytes. Per-cycle detail (residuals, kept samples) stays where the run happened
// (the worker, or the main-thread fallback) and is sliced out of the table on selection.
// docs/performance.md "App".
import type { ResultTable, RunMessages, TablePart } from '../pkg/shieldpose.js';
import type { AxisInfo, CycleInfo, RobustInfo, CycleQuality, Dev } from './viz';
import type { RunInput, RunTimings } from './pipeline';
import { statusKind, type AxisRow, type CycleRow, type ResidualRow } from './cycles';
import type { CycleSteering, RingRecord, SteeringRow } from './steering';

export type { ResultTable, RunMessages, TablePart };

/** The downloads a run made itself (what IndexedDB keeps too), byte-identical to the CLI's files:
 * none in this app's runs (the CSVs, the JSON export and the report are made on request by another
 * run of `inputs`: runCsvExport, runJsonExport, runReport); saved runs of older apps have them. */
export interface RunFiles {
  resultsCsv?: Blob;
  residualsCsv?: Blob;
  reportHtml?: Blob;
}

/** A saved run: the downloads, the typed results packed into a Blob (packTable) and a few numbers. */
export interface StoredOutput {
  files: RunFiles;
  /** the inputs of the run (for the downloads on request, and a saved run's steering) */
  inputs?: RunInput;
  table: Blob;
  messages: RunMessages;
  stderrText: string;
  cyclesSolved: number;
  elapsedMs: number;
  /** the ring table (one small record per ring), when the run knew rings */
  rings?: RingRecord[] | null;
}

/** What a run hands over (the worker's runPipeline), before it is cut into parts. */
export interface RunOutput {
  table: ResultTable;
  /** where the run's time went (a saved run has none) */
  timings?: RunTimings;
  messages: RunMessages;
  files: RunFiles;
  stderrText: string;
  cyclesSolved: number;
  elapsedMs: number;
  /** per solved cycle its steering rows (with a design axis; docs/steering.md) */
  steering?: CycleSteering[];
  /** or, computed on request by the core, a cycle's steering rows (undefined: none) */
  steerOf?: (cycle: string) => SteeringRow[] | undefined;
  /** frees what steerOf needs (the core's steering log) */
  steerFree?: () => void;
  /** the ring table, when the run knew rings */
  rings?: RingRecord[] | null;
}

export interface CycleDetail {
  residuals: ResidualRow[];
  /** [pitch, roll] of the kept samples and their weights, when the core kept them */
  samples: [number, number][] | null;
  weights: number[] | null;
  /** the cycle's steering rows (k = 1 … ahead_rings), from a run with a design axis */
  steering?: SteeringRow[];
}

/** Everything but the per-cycle lists (those come in parts of PART_ROWS). */
export interface RunHead {
  key: string;
  axis: AxisInfo | null;
  messages: RunMessages;
  stderrText: string;
  cyclesSolved: number;
  elapsedMs: number;
  files: RunFiles;
  /** the typed results packed (for IndexedDB and for re-reading the detail in a new worker) */
  table: Blob;
  /** the inputs of the run (for the downloads on request, and a saved run's steering) */
  inputs?: RunInput;
  timings?: RunTimings;
  /** ms the worker spent cutting the typed results into parts */
  prepareMs?: number;
  /** the ring table (docs/steering.md), when the run knew rings */
  rings?: RingRecord[] | null;
}

export interface RunSummary extends RunHead {
  rows: CycleRow[];
  cycles: CycleInfo[];
  byCycle: Map<string, CycleInfo>;
  details: Map<string, CycleDetail>;
}

const val = (a: Float64Array | undefined, i: number): number | null => {
  const v = a?.[i];
  return v === undefined || Number.isNaN(v) ? null : v;
};

/** The columns a view reads, looked up once per table or part. */
export function cols(t: Pick<TablePart, 'numbers'>) {
  const c = (name: string) => t.numbers[name];
  return {
    t: c('t_s'), prisms: c('prisms'), inclSamples: c('incl_samples'), inclRejected: c('incl_rejected'),
    tail: [c('tail_x'), c('tail_y'), c('tail_z')], head: [c('head_x'), c('head_y'), c('head_z')],
    pitch: c('pitch_deg'), roll: c('roll_deg'), yaw: c('yaw_deg'),
    sdTail: [c('sd_tail_x_mm'), c('sd_tail_y_mm'), c('sd_tail_z_mm')], sdHead: [c('sd_head_x_mm'), c('sd_head_y_mm'), c('sd_head_z_mm')],
    sigma0: c('sigma0'), flagged: c('flagged'),
    axis: {
      chainage_tail_m: c('chainage_tail_m'), hdev_tail_mm: c('hdev_tail_mm'), vdev_tail_mm: c('vdev_tail_mm'),
      chainage_head_m: c('chainage_head_m'), hdev_head_mm: c('hdev_head_mm'), vdev_head_mm: c('vdev_head_mm'),
      sd_hdev_tail_mm: c('sd_hdev_tail_mm'), sd_vdev_tail_mm: c('sd_vdev_tail_mm'), sd_hdev_head_mm: c('sd_hdev_head_mm'), sd_vdev_head_mm: c('sd_vdev_head_mm'),
    },
    alarm: c('alarm'),
    global: [c('global_redundancy'), c('global_sigma0_sq'), c('global_lower'), c('global_upper'), c('global_passed')],
    critical: c('critical_value'), delta0: c('delta0'), alpha: c('alpha'),
    ellTail: [c('ellipse_tail_a_mm'), c('ellipse_tail_b_mm'), c('ellipse_tail_azimuth_deg')],
    ellHead: [c('ellipse_head_a_mm'), c('ellipse_head_b_mm'), c('ellipse_head_azimuth_deg')],
    robust: [c('robust_pitch_deg'), c('robust_roll_deg'), c('robust_sigma_d_deg'), c('robust_d0_00'), c('robust_d0_01'), c('robust_d0_10'), c('robust_d0_11'), c('robust_n_rejected'), c('robust_n_downweighted')],
    tailXY: [c('tail_x'), c('tail_y')], headXY: [c('head_x'), c('head_y')],
  };
}
export type Cols = ReturnType<typeof cols>;

function all<T extends (Float64Array | undefined)[]>(a: T, i: number): number[] | null {
  const out: number[] = [];
  for (const c of a) {
    const v = val(c, i);
    if (v === null) return null;
    out.push(v);
  }
  return out;
}
const triple = (a: (Float64Array | undefined)[], i: number) => all(a, i) as [number, number, number] | null;

/** A whole table as one part (views, no copy): what rowOf and infoOf read. */
export function whole(t: ResultTable): TablePart {
  return {
    from: 0, n: t.n, cycle: t.cycle, time: t.time, status: t.status, excluded: t.excluded, statusCode: t.statusCode,
    statusMessage: t.statusMessage, numbers: t.numbers, sampleStart: t.sampleStart, hasAxis: t.axis !== null,
  };
}

/** Row i of a part (cycle t.from + i of the run). */
export function rowOf(t: TablePart, c: Cols, i: number): CycleRow {
  let axis: AxisRow | null = null;
  if (t.hasAxis) {
    const a = c.axis;
    const alarm = val(c.alarm, i);
    axis = {
      chainage_tail_m: val(a.chainage_tail_m, i), hdev_tail_mm: val(a.hdev_tail_mm, i), vdev_tail_mm: val(a.vdev_tail_mm, i),
      chainage_head_m: val(a.chainage_head_m, i), hdev_head_mm: val(a.hdev_head_mm, i), vdev_head_mm: val(a.vdev_head_mm, i),
      alarm: alarm === null ? null : alarm === 1,
    };
  }
  const status = t.status[i];
  return {
    cycle: t.cycle[i], time: t.time[i], t: val(c.t, i), status, kind: statusKind(status), reason: t.statusMessage?.[i] ?? null,
    prisms: val(c.prisms, i), excluded: t.excluded[i], inclSamples: val(c.inclSamples, i), inclRejected: val(c.inclRejected, i),
    tail: triple(c.tail, i), head: triple(c.head, i), pitch: val(c.pitch, i), roll: val(c.roll, i), yaw: val(c.yaw, i),
    sdTail: triple(c.sdTail, i), sdHead: triple(c.sdHead, i), sigma0: val(c.sigma0, i), flagged: val(c.flagged, i),
    index: t.from + i, axis,
  };
}

function dev(c: Cols['axis'], which: 'tail' | 'head', i: number): Dev | null {
  const ch = val(c[`chainage_${which}_m`], i), hd = val(c[`hdev_${which}_mm`], i), vd = val(c[`vdev_${which}_mm`], i);
  if (ch === null || hd === null || vd === null) return null;
  return { chainage_m: ch, hdev_mm: hd, vdev_mm: vd, sd_hdev_mm: val(c[`sd_hdev_${which}_mm`], i) ?? 0, sd_vdev_mm: val(c[`sd_vdev_${which}_mm`], i) ?? 0 };
}

/** Cycle i of a part for the plots, the guidance and the quality view (the samples stay in the detail). */
export function infoOf(t: TablePart, c: Cols, i: number): CycleInfo {
  const cycle = t.cycle[i];
  const solved = t.statusCode[i] !== 3;
  let robust: RobustInfo | null = null;
  const r = all(c.robust, i);
  if (solved && r) {
    robust = {
      estimate: [r[0], r[1]], D0: [[r[3], r[4]], [r[5], r[6]]], sigmaD: r[2], nRejected: r[7], nDown: r[8],
      samples: null, weights: null, hasSamples: t.sampleStart[i + 1] > t.sampleStart[i],
    };
  }
  let quality: CycleQuality | null = null;
  if (solved) {
    const g = all(c.global, i);
    const el = (a: (Float64Array | undefined)[]) => {
      const e = all(a, i);
      return e ? { a_mm: e[0], b_mm: e[1], azimuth_deg: e[2] } : null;
    };
    const q: CycleQuality = {
      global: g ? { redundancy: g[0], sigma0_sq: g[1], lower: g[2], upper: g[3], passed: g[4] === 1 } : null,
      tailXY: all(c.tailXY, i) as [number, number] | null, headXY: all(c.headXY, i) as [number, number] | null,
      tail: el(c.ellTail), head: el(c.ellHead), critical: val(c.critical, i), delta0: val(c.delta0, i), alpha: val(c.alpha, i),
    };
    quality = q.global || q.tail || q.head ? q : null;
  }
  const alarm = val(c.alarm, i);
  return {
    cycle, status: t.status[i], pitch: val(c.pitch, i), roll: val(c.roll, i), yaw: val(c.yaw, i),
    axis: solved && t.hasAxis ? { cycle, tail: dev(c.axis, 'tail', i), head: dev(c.axis, 'head', i), alarm: alarm === null ? null : alarm === 1 } : null,
    robust, quality,
  };
}

/** Cycle i's residual rows and kept samples. */
export function detailOf(t: ResultTable, i: number): CycleDetail {
  const residuals: ResidualRow[] = [];
  const n = t.residualNumbers;
  for (let j = t.residualStart[i]; j < t.residualStart[i + 1]; j++) {
    const w = val(n.w, j), redundancy = val(n.redundancy, j);
    residuals.push({
      cycle: t.cycle[i], observation: t.names[t.residualObservation[j]], unit: t.names[t.residualUnit[j]],
      residual: val(n.residual, j), w, redundancy, flagged: t.residualFlagged[j] === 1,
      excluded: w === null && redundancy === null, mdb: val(n.mdb, j), extTail: val(n.ext_tail_mm, j), extHead: val(n.ext_head_mm, j),
    });
  }
  const a = t.sampleStart[i], b = t.sampleStart[i + 1];
  if (b <= a) return { residuals, samples: null, weights: null };
  const samples: [number, number][] = [];
  for (let k = a; k < b; k++) samples.push([t.samplesDeg[2 * k], t.samplesDeg[2 * k + 1]]);
  return { residuals, samples, weights: Array.from(t.sampleWeights.subarray(a, b)) };
}

/** The detail of the cycle named `cycle` (first match), or null. */
export function detailByName(t: ResultTable, cycle: string): CycleDetail | null {
  const i = t.cycle.indexOf(cycle);
  return i < 0 ? null : detailOf(t, i);
}

/** Every row of the table (tests, small runs). */
export function rowsOfTable(t: ResultTable): CycleRow[] {
  const p = whole(t), c = cols(t);
  return Array.from({ length: t.n }, (_, i) => rowOf(p, c, i));
}

/** Every cycle of the table for the plots (tests, small runs). */
export function infosOfTable(t: ResultTable): CycleInfo[] {
  const p = whole(t), c = cols(t);
  return Array.from({ length: t.n }, (_, i) => infoOf(p, c, i));
}

export function axisOf(t: ResultTable): AxisInfo | null {
  const a = t.axis;
  if (!a) return null;
  return { source: a.source, start_chainage_m: a.start_chainage_m, end_chainage_m: a.end_chainage_m, tolerance_mm: a.tolerance_mm };
}

/** A run's steering rows of a cycle: on request, or from the rows of every cycle. */
export function steeringLookup(out: Pick<RunOutput, 'steering' | 'steerOf'>): (cycle: string) => SteeringRow[] | undefined {
  if (out.steerOf) return out.steerOf;
  const m = steeringByCycle(out.steering);
  return (c) => m.get(c);
}

/** A run's steering rows by cycle (empty without). */
export function steeringByCycle(s: CycleSteering[] | undefined): Map<string, SteeringRow[]> {
  return new Map((s ?? []).map((x) => [x.cycle, x.rows]));
}

/** A detail with the cycle's steering rows, when there are any. */
export function withSteering(d: CycleDetail, rows: SteeringRow[] | undefined): CycleDetail {
  if (rows) d.steering = rows;
  return d;
}

/** What IndexedDB keeps of a run: Blobs and a few small values (no big strings, no per-cycle
 * objects; the ring table's one record per ring). */
export function storedOf(s: RunHead): StoredOutput {
  return {
    files: s.files, ...(s.inputs ? { inputs: s.inputs } : {}), table: s.table, messages: s.messages, stderrText: s.stderrText, cyclesSolved: s.cyclesSolved, elapsedMs: s.elapsedMs,
    ...(s.rings !== undefined ? { rings: s.rings } : {}),
  };
}

/** Whether a saved value is a run this app can show (saved runs of older apps kept CSV text). */
export function isStoredOutput(o: unknown): o is StoredOutput {
  const s = o as StoredOutput | null;
  return !!s && s.table instanceof Blob && !!s.files && (s.files.resultsCsv instanceof Blob || !!s.inputs) && !!s.messages && Array.isArray(s.messages.files);
}

// ------------------------------------------------------------------ packing for IndexedDB

type Arr = Float64Array | Uint32Array | Uint8Array;
const KINDS = { Float64Array, Uint32Array, Uint8Array } as const;
type Kind = keyof typeof KINDS;
const kindOf = (a: Arr): Kind => (a instanceof Float64Array ? 'Float64Array' : a instanceof Uint32Array ? 'Uint32Array' : 'Uint8Array');
const NESTED = ['numbers', 'residualNumbers'] as const;

/** The typed results as one Blob: a little-endian u32 header length, the header (JSON: the text
 * fields and where each typed array lies), then the arrays, each at an offset a multiple of 8. */
export function packTable(t: ResultTable): Blob {
  const arrays: [string, Kind, number, number][] = [];
  const body: BlobPart[] = [];
  let off = 0;
  const add = (path: string, a: Arr) => {
    const pad = (8 - (off % 8)) % 8;
    if (pad) body.push(new Uint8Array(pad));
    off += pad;
    arrays.push([path, kindOf(a), off, a.length]);
    body.push(a as Uint8Array<ArrayBuffer>);
    off += a.byteLength;
  };
  const plain: Record<string, unknown> = {};
  for (const [k, v] of Object.entries(t)) {
    if (ArrayBuffer.isView(v)) add(k, v as Arr);
    else if ((NESTED as readonly string[]).includes(k)) for (const [c, a] of Object.entries(v as Record<string, Arr>)) add(`${k}.${c}`, a);
    else plain[k] = v;
  }
  const head = new TextEncoder().encode(JSON.stringify({ format: 'shieldpose-table/1', plain, arrays }));
  const pad = (8 - ((4 + head.length) % 8)) % 8;
  return new Blob([new Uint32Array([head.length]), head, new Uint8Array(pad), ...body], { type: 'application/octet-stream' });
}

/** packTable's Blob back into the typed results. */
export async function unpackTable(b: Blob): Promise<ResultTable> {
  const buf = await b.arrayBuffer();
  const len = new DataView(buf).getUint32(0, true);
  const head = JSON.parse(new TextDecoder().decode(new Uint8Array(buf, 4, len))) as { format: string; plain: Record<string, unknown>; arrays: [string, Kind, number, number][] };
  if (head.format !== 'shieldpose-table/1') throw new Error(`not a saved result table: ${head.format}`);
  const base = 4 + len + ((8 - ((4 + len) % 8)) % 8);
  const t: Record<string, unknown> = { ...head.plain };
  for (const k of NESTED) t[k] = {};
  for (const [path, kind, off, n] of head.arrays) {
    const a = new KINDS[kind](buf, base + off, n);
    const dot = path.indexOf('.');
    if (dot < 0) t[path] = a;
    else (t[path.slice(0, dot)] as Record<string, Arr>)[path.slice(dot + 1)] = a;
  }
  return t as unknown as ResultTable;
}
