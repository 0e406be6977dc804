// Test-only: a ResultTable (the core's typed results, web/pkg/shieldpose.d.ts) built from the
// core's CSV files, e.g. the shared drives' expected.csv / expected_residuals.csv, so that the
// app's decoding of the typed results (web/src/results.ts) is checked against independent files.
// The fixtures have no quoted fields; a quote fails loudly.
import type { ResultTable } from '../pkg/shieldpose.js';

function rows(text: string): { header: string[]; rows: string[][] } {
  const lines = text.split('\n').filter((l) => l.length > 0);
  if (lines.some((l) => l.includes('"'))) throw new Error('quoted CSV fields are not supported here');
  const [h, ...rest] = lines;
  return { header: h.split(','), rows: rest.map((l) => l.split(',')) };
}

const num = (s: string | undefined) => (s === undefined || s === '' ? NaN : Number(s));
const TEXT = ['cycle', 'time', 'status', 'excluded'];
const CODES: Record<string, number> = { ok: 0, 'prisms-only': 1, 'prism-excluded': 2 };

/** `axis`: the run's design axis (the table's `axis`), default: one when the CSV has `alarm`. */
export function tableFromCsv(results: string, residuals = '', axis?: ResultTable['axis']): ResultTable {
  const r = rows(results);
  const n = r.rows.length;
  const col = (name: string) => r.header.indexOf(name);
  const numbers: Record<string, Float64Array> = {};
  for (const [k, name] of r.header.entries()) {
    if (TEXT.includes(name)) continue;
    numbers[name] = Float64Array.from(r.rows, (x) => num(x[k]));
  }
  const text = (name: string) => r.rows.map((x) => x[col(name)] ?? '');
  // the instant of each time: a number of seconds, or ISO (a zone-less one as UTC)
  numbers.t_s = Float64Array.from(text('time'), (s) => (/^[+-]?[\d.]+$/.test(s) ? Number(s) : Date.parse(/(Z|[+-]\d\d:\d\d)$/.test(s) ? s : `${s}Z`) / 1000));
  const status = text('status');
  const res = residuals ? rows(residuals) : { header: [], rows: [] };
  const rc = (name: string) => res.header.indexOf(name);
  const names: string[] = [];
  const nameOf = (s: string) => (names.includes(s) ? names.indexOf(s) : names.push(s) - 1);
  const cycles = text('cycle');
  const start = new Uint32Array(n + 1);
  const ordered: string[][] = [];
  for (let i = 0; i < n; i++) {
    for (const x of res.rows) if (x[rc('cycle')] === cycles[i]) ordered.push(x);
    start[i + 1] = ordered.length;
  }
  const resNumbers: Record<string, Float64Array> = {};
  for (const name of ['residual', 'w', 'redundancy', 'mdb', 'ext_tail_mm', 'ext_head_mm']) resNumbers[name] = Float64Array.from(ordered, (x) => num(x[rc(name)]));
  return {
    n, cycle: cycles, time: text('time'), status, excluded: text('excluded'),
    statusCode: Uint8Array.from(status, (s) => CODES[s] ?? 3),
    numbers,
    residualStart: start,
    residualObservation: Uint32Array.from(ordered, (x) => nameOf(x[rc('observation')])),
    residualUnit: Uint32Array.from(ordered, (x) => nameOf(x[rc('unit')])),
    residualFlagged: Uint8Array.from(ordered, (x) => Number(x[rc('flagged')] === '1')),
    residualNumbers: resNumbers,
    names,
    sampleStart: new Uint32Array(n + 1),
    samplesDeg: new Float64Array(0),
    sampleWeights: new Float64Array(0),
    axis: axis !== undefined ? axis : r.header.includes('alarm') ? { source: 'landxml', start_chainage_m: 0, end_chainage_m: 0, tolerance_mm: 50 } : null,
  } as unknown as ResultTable;
}
