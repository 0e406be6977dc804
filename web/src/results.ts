// What the main thread gets of a run: compact per-cycle summaries (table, plots, guidance) and
// the downloads as Blobs (byte-identical to the wasm strings). The heavy parsing (results and
// residuals CSV, the JSON export with the kept samples) happens where the run happened (the
// worker, or the main-thread fallback); per-cycle detail (residuals, robust samples) stays there
// and is fetched on selection. docs/performance.md "App (issue 4)".
import { parseResults, parseResiduals, type CycleRow, type ResidualRow } from './csv';
import { readReport, type AxisInfo, type CycleInfo } from './viz';
import type { RunOutput } from './pipeline';
import type { CycleSteering, RingRecord, SteeringRow } from './steering';

/** The downloads of a run (what IndexedDB keeps too). */
export interface RunFiles {
  resultsCsv: Blob;
  residualsCsv: Blob;
  json: Blob;
  reportHtml?: Blob;
}

/** A saved run: strings (an older app) or Blobs. */
export interface StoredOutput {
  resultsCsv: Blob | string;
  residualsCsv: Blob | string;
  json: Blob | string;
  reportHtml?: Blob | string;
  stderrText: string;
  cyclesSolved: number;
  elapsedMs: number;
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
  stderrText: string;
  cyclesSolved: number;
  elapsedMs: number;
  files: RunFiles;
  /** the ring table (docs/steering.md), when the run knew rings */
  rings?: RingRecord[] | null;
}

export interface RunPart {
  rows: CycleRow[];
  /** report cycles without samples (robust.samples/weights null; hasSamples tells) */
  cycles: CycleInfo[];
  /** detail of these rows' cycles, sent along for small runs */
  details?: [string, CycleDetail][];
}

export interface RunSummary extends RunHead {
  rows: CycleRow[];
  cycles: CycleInfo[];
  byCycle: Map<string, CycleInfo>;
  details: Map<string, CycleDetail>;
}

/** cycles per message part: each part is deserialised in its own main-thread task */
export const PART_ROWS = 1000;
/** runs with at most this many cycles send every cycle's detail along */
export const PRELOAD_CYCLES = 2000;

/** result columns the UI reads from `raw` (design-axis columns) */
const RAW_KEYS = ['chainage_tail_m', 'chainage_head_m', 'hdev_tail_mm', 'vdev_tail_mm', 'hdev_head_mm', 'vdev_head_mm', 'alarm'];

export function toText(v: Blob | string | undefined): Promise<string | undefined> {
  return v === undefined ? Promise.resolve(undefined) : typeof v === 'string' ? Promise.resolve(v) : v.text();
}

export function toBlob(v: Blob | string, type: string): Blob {
  return typeof v === 'string' ? new Blob([v], { type }) : v;
}

export function filesOf(o: StoredOutput | RunOutput): RunFiles {
  return {
    resultsCsv: toBlob(o.resultsCsv, 'text/csv'),
    residualsCsv: toBlob(o.residualsCsv, 'text/csv'),
    json: toBlob(o.json, o.reportHtml !== undefined ? 'application/json' : 'application/json'),
    ...(o.reportHtml !== undefined ? { reportHtml: toBlob(o.reportHtml, 'text/html') } : {}),
  };
}

export interface Prepared {
  head: RunHead;
  parts: RunPart[];
  details: Map<string, CycleDetail>;
}

/** Parses a run's strings into the head, the parts for the main thread and the detail store. */
export function prepare(key: string, text: { resultsCsv: string; residualsCsv: string; json: string; steering?: CycleSteering[] }, head: Omit<RunHead, 'key' | 'axis'>): Prepared {
  const rows = parseResults(text.resultsCsv);
  for (const r of rows) {
    const raw: Record<string, string> = {};
    for (const k of RAW_KEYS) if (k in r.raw) raw[k] = r.raw[k];
    r.raw = raw;
  }
  const residuals = parseResiduals(text.residualsCsv);
  const rep = readReport(text.json);
  const details = new Map<string, CycleDetail>();
  const cycles: CycleInfo[] = rep.cycles.map((c) => {
    const d: CycleDetail = { residuals: residuals.get(c.cycle) ?? [], samples: c.robust?.samples ?? null, weights: c.robust?.weights ?? null };
    details.set(c.cycle, d);
    return c.robust ? { ...c, robust: { ...c.robust, samples: null, weights: null, hasSamples: !!c.robust.samples } } : c;
  });
  for (const [cycle, list] of residuals) if (!details.has(cycle)) details.set(cycle, { residuals: list, samples: null, weights: null });
  for (const st of text.steering ?? []) {
    const d = details.get(st.cycle);
    if (d) d.steering = st.rows;
  }
  const preload = rows.length <= PRELOAD_CYCLES;
  const parts: RunPart[] = [];
  const n = Math.max(rows.length, cycles.length);
  for (let i = 0; i === 0 || i < n; i += PART_ROWS) {
    const pr = rows.slice(i, i + PART_ROWS);
    const pc = cycles.slice(i, i + PART_ROWS);
    const part: RunPart = { rows: pr, cycles: pc };
    if (preload) {
      const names = new Set([...pr.map((r) => r.cycle), ...pc.map((c) => c.cycle)]);
      part.details = [...names].flatMap((c) => (details.has(c) ? [[c, details.get(c)!] as [string, CycleDetail]] : []));
    }
    parts.push(part);
  }
  if (preload) {
    // cycles only in the residuals (none expected): with the last part
    const sent = new Set(parts.flatMap((p) => p.details!.map(([c]) => c)));
    for (const [c, d] of details) if (!sent.has(c)) parts[parts.length - 1].details!.push([c, d]);
  }
  // the JSON text is not kept: readReport's cache would hold it
  readReport('');
  return { head: { key, axis: rep.axis, ...head }, parts, details };
}

/** prepare() from the Blobs (or strings) of a saved run. */
export async function prepareStored(key: string, o: StoredOutput): Promise<Prepared> {
  const [resultsCsv, residualsCsv, json] = await Promise.all([toText(o.resultsCsv), toText(o.residualsCsv), toText(o.json)]);
  return prepare(key, { resultsCsv: resultsCsv!, residualsCsv: residualsCsv!, json: json! }, {
    stderrText: o.stderrText, cyclesSolved: o.cyclesSolved, elapsedMs: o.elapsedMs, files: filesOf(o),
  });
}

/** prepare() right after a run: the download Blobs are made from the wasm strings unchanged. */
export function prepareRun(key: string, out: RunOutput): Prepared {
  return prepare(key, out, { stderrText: out.stderrText, cyclesSolved: out.cyclesSolved, elapsedMs: out.elapsedMs, files: filesOf(out), ...(out.rings !== undefined ? { rings: out.rings } : {}) });
}

export function assemble(head: RunHead, parts: RunPart[]): RunSummary {
  const rows: CycleRow[] = [];
  const cycles: CycleInfo[] = [];
  const details = new Map<string, CycleDetail>();
  for (const p of parts) {
    for (const r of p.rows) rows.push(r);
    for (const c of p.cycles) cycles.push(c);
    if (p.details) for (const [c, d] of p.details) details.set(c, d);
  }
  return { ...head, rows, cycles, byCycle: new Map(cycles.map((c) => [c.cycle, c])), details };
}

/** What IndexedDB keeps of a run: the Blobs and a few numbers (no big strings, no objects). */
export function storedOf(s: RunHead): StoredOutput {
  return { ...s.files, stderrText: s.stderrText, cyclesSolved: s.cyclesSolved, elapsedMs: s.elapsedMs };
}
