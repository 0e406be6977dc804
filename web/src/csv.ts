// Reading the strings the core writes (formats.md "Written files" and "What the CLI prints on
// stderr") into structures for the UI. The strings themselves are exported unchanged.

/** Splits one CSV line written by the core (`,`, optional double quotes). */
export function splitCsvLine(line: string): string[] {
  const out: string[] = [];
  let cur = '';
  let q = false;
  for (let i = 0; i < line.length; i++) {
    const ch = line[i];
    if (q) {
      if (ch === '"') {
        if (line[i + 1] === '"') {
          cur += '"';
          i++;
        } else q = false;
      } else cur += ch;
    } else if (ch === '"') q = true;
    else if (ch === ',') {
      out.push(cur);
      cur = '';
    } else cur += ch;
  }
  out.push(cur);
  return out;
}

export interface CsvTable {
  header: string[];
  rows: Record<string, string>[];
}

export function parseCsv(text: string): CsvTable {
  const lines = text.split(/\r?\n/).filter((l) => l.length > 0);
  if (lines.length === 0) return { header: [], rows: [] };
  const header = splitCsvLine(lines[0]).map((h) => h.trim());
  const rows = lines.slice(1).map((l) => {
    const f = splitCsvLine(l);
    const r: Record<string, string> = {};
    header.forEach((h, i) => (r[h] = f[i] ?? ''));
    return r;
  });
  return { header, rows };
}

const num = (s: string | undefined): number | null => {
  if (s === undefined || s.trim() === '') return null;
  const v = Number(s);
  return Number.isFinite(v) ? v : null;
};

export type StatusKind = 'ok' | 'prisms-only' | 'prism-excluded' | 'error';

export function statusKind(status: string): StatusKind {
  if (status === 'ok') return 'ok';
  if (status === 'prisms-only') return 'prisms-only';
  if (status === 'prism-excluded') return 'prism-excluded';
  return 'error';
}

export interface CycleRow {
  cycle: string;
  time: string;
  /** time as epoch seconds (ISO) or the plain number of seconds */
  t: number | null;
  status: string;
  kind: StatusKind;
  prisms: number | null;
  excluded: string;
  inclSamples: number | null;
  inclRejected: number | null;
  tail: [number, number, number] | null;
  head: [number, number, number] | null;
  pitch: number | null;
  roll: number | null;
  yaw: number | null;
  sdTail: [number, number, number] | null;
  sdHead: [number, number, number] | null;
  sigma0: number | null;
  flagged: number | null;
  /** original order in the file */
  index: number;
  raw: Record<string, string>;
}

export function parseTime(s: string): number | null {
  if (s.trim() === '') return null;
  if (/^[+-]?\d+(\.\d+)?$/.test(s.trim())) return Number(s);
  const iso = s.trim().replace(' ', 'T');
  const hasZone = /(Z|[+-]\d\d:?\d\d)$/.test(iso);
  const ms = Date.parse(hasZone ? iso : iso + 'Z');
  return Number.isFinite(ms) ? ms / 1000 : null;
}

const triple = (r: Record<string, string>, a: string, b: string, c: string): [number, number, number] | null => {
  const x = num(r[a]), y = num(r[b]), z = num(r[c]);
  return x === null || y === null || z === null ? null : [x, y, z];
};

export function parseResults(text: string): CycleRow[] {
  return parseCsv(text).rows.map((r, index) => ({
    cycle: r.cycle ?? '',
    time: r.time ?? '',
    t: parseTime(r.time ?? ''),
    status: r.status ?? '',
    kind: statusKind(r.status ?? ''),
    prisms: num(r.prisms),
    excluded: r.excluded ?? '',
    inclSamples: num(r.incl_samples),
    inclRejected: num(r.incl_rejected),
    tail: triple(r, 'tail_x', 'tail_y', 'tail_z'),
    head: triple(r, 'head_x', 'head_y', 'head_z'),
    pitch: num(r.pitch_deg),
    roll: num(r.roll_deg),
    yaw: num(r.yaw_deg),
    sdTail: triple(r, 'sd_tail_x_mm', 'sd_tail_y_mm', 'sd_tail_z_mm'),
    sdHead: triple(r, 'sd_head_x_mm', 'sd_head_y_mm', 'sd_head_z_mm'),
    sigma0: num(r.sigma0),
    flagged: num(r.flagged),
    index,
    raw: r,
  }));
}

export interface ResidualRow {
  cycle: string;
  observation: string;
  unit: string;
  residual: number | null;
  w: number | null;
  redundancy: number | null;
  flagged: boolean;
  /** excluded prism rows have w and redundancy empty */
  excluded: boolean;
  /** formats.md 1.1: minimal detectable bias (in `unit`) and the tail/head shift it causes (mm);
   * null where r < 1e-6, for excluded prisms and in files of an older core */
  mdb: number | null;
  extTail: number | null;
  extHead: number | null;
}

export function parseResiduals(text: string): Map<string, ResidualRow[]> {
  const m = new Map<string, ResidualRow[]>();
  for (const r of parseCsv(text).rows) {
    const row: ResidualRow = {
      cycle: r.cycle,
      observation: r.observation,
      unit: r.unit,
      residual: num(r.residual),
      w: num(r.w),
      redundancy: num(r.redundancy),
      flagged: r.flagged === '1',
      excluded: (r.w ?? '') === '' && (r.redundancy ?? '') === '',
      mdb: num(r.mdb),
      extTail: num(r.ext_tail_mm),
      extHead: num(r.ext_head_mm),
    };
    const list = m.get(row.cycle);
    if (list) list.push(row);
    else m.set(row.cycle, [row]);
  }
  return m;
}

export interface RejectedRow {
  path: string;
  line: number;
  column: string;
  reason: string;
}

export interface FileSummary {
  path: string;
  read: number;
  accepted: number;
  rejected: number;
  outside: number | null;
}

export interface StderrSummary {
  rejected: RejectedRow[];
  cycleErrors: { cycle: string; reason: string }[];
  files: FileSummary[];
  other: string[];
}

const SUMMARY_RE = /^(.*): (\d+) rows read, (\d+) accepted, (\d+) rejected(?:, (\d+) outside any cycle)?$/;
const CYCLE_RE = /^cycle (\S+): (.*)$/;
const ROW_RE = /^(.*?):(\d+):([^:]*): (.*)$/;

export function parseStderr(text: string): StderrSummary {
  const s: StderrSummary = { rejected: [], cycleErrors: [], files: [], other: [] };
  for (const line of text.split(/\r?\n/)) {
    if (line.trim() === '') continue;
    let m = SUMMARY_RE.exec(line);
    if (m) {
      s.files.push({ path: m[1], read: +m[2], accepted: +m[3], rejected: +m[4], outside: m[5] === undefined ? null : +m[5] });
      continue;
    }
    m = CYCLE_RE.exec(line);
    if (m) {
      s.cycleErrors.push({ cycle: m[1], reason: m[2] });
      continue;
    }
    m = ROW_RE.exec(line);
    if (m) {
      s.rejected.push({ path: m[1], line: +m[2], column: m[3], reason: m[4] });
      continue;
    }
    s.other.push(line);
  }
  return s;
}

/** A reason with its quoted values, times and numbers blanked: rows rejected for the same
 * kind of problem fall into one group. */
export function reasonKind(reason: string): string {
  return reason
    .replace(/'[^']*'/g, '…')
    .replace(/"[^"]*"/g, '…')
    .replace(/\d{4}-\d\d-\d\d[T ][0-9:.]+(Z|[+-]\d\d:?\d\d)?/g, '…')
    .replace(/[+-]?\d+([.,]\d+)?/g, '…');
}

export interface ReasonCount {
  path: string;
  column: string;
  kind: string;
  count: number;
}

export function rejectedByReason(rows: RejectedRow[]): ReasonCount[] {
  const m = new Map<string, ReasonCount>();
  for (const r of rows) {
    const kind = reasonKind(r.reason);
    const key = `${r.path}\u0000${r.column}\u0000${kind}`;
    const c = m.get(key);
    if (c) c.count++;
    else m.set(key, { path: r.path, column: r.column, kind, count: 1 });
  }
  return [...m.values()];
}

export function statusCounts(rows: CycleRow[]): Record<StatusKind, number> {
  const c: Record<StatusKind, number> = { ok: 0, 'prisms-only': 0, 'prism-excluded': 0, error: 0 };
  for (const r of rows) c[r.kind]++;
  return c;
}
