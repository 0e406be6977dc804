// The picked values of one log's import mapping (view-import.ts) and the `import.<log>` object
// of formats.md "Import mapping" they make. Data assembly only: every rule (which columns the
// names and numbers resolve to, units, patterns, the checks) is the core's, which reads the
// object back (crate/src/pipeline/import.rs).

export type Which = 'ts' | 'incl';

export const ROLES: Record<Which, string[]> = {
  ts: ['time', 'point', 'x', 'y', 'z', 'hz', 'v', 'sd', 'cycle', 'ring', 'station_x', 'station_y', 'station_z'],
  incl: ['time', 'pitch', 'roll', 'ax', 'ay', 'az'],
};

/** The picked values of one log's mapping. */
export interface Cand {
  format: 'csv' | 'nivel';
  header: boolean;
  skip: number;
  delimiter: string;
  decimal: string;
  /** per column: a role or '' */
  roles: string[];
  length: string;
  angle: string;
  timeFormat: string;
  zone: string;
  date: string;
  /** keys the pickers do not edit (signs, swap, node), kept as given */
  extra: Record<string, unknown>;
}

/** A stored or preset mapping as picked values (the roles come from the core's reading). */
export function fromMapping(m: Record<string, unknown>): Cand {
  const time = (m.time ?? {}) as Record<string, string>;
  const known = ['format', 'columns', 'header', 'skip_lines', 'delimiter', 'decimal', 'length_unit', 'angle_unit', 'time'];
  const extra: Record<string, unknown> = {};
  for (const [k, v] of Object.entries(m)) if (!known.includes(k)) extra[k] = v;
  const nivel = m.format === 'nivel';
  return {
    format: nivel ? 'nivel' : 'csv',
    header: m.header === undefined ? !nivel : !!m.header,
    skip: typeof m.skip_lines === 'number' ? m.skip_lines : 0,
    delimiter: typeof m.delimiter === 'string' ? m.delimiter : 'auto',
    decimal: typeof m.decimal === 'string' ? m.decimal : 'auto',
    roles: [],
    length: typeof m.length_unit === 'string' ? m.length_unit : 'm',
    angle: typeof m.angle_unit === 'string' ? m.angle_unit : nivel ? 'mrad' : 'deg',
    timeFormat: time.format ?? 'auto',
    zone: time.zone ?? '',
    date: time.date ?? '',
    extra,
  };
}

/** The picked values as the `import.<log>` object of formats.md. */
export function toMapping(which: Which, c: Cand, names: (string | null)[]): Record<string, unknown> {
  const m: Record<string, unknown> = {};
  if (c.format === 'nivel') m.format = 'nivel';
  if (c.format === 'csv') {
    if (!c.header) m.header = false;
    if (c.delimiter !== 'auto') m.delimiter = c.delimiter;
    if (c.decimal !== 'auto') m.decimal = c.decimal;
  }
  if (c.skip > 0) m.skip_lines = c.skip;
  if (c.format === 'csv') {
    const cols: Record<string, unknown> = {};
    const sel = (i: number) => (c.header && names[i] ? names[i] : i + 1);
    for (const role of ROLES[which]) {
      const idx = c.roles.flatMap((r, i) => (r === role ? [i] : []));
      if (idx.length) cols[role] = role === 'time' && idx.length > 1 ? idx.slice(0, 3).map(sel) : sel(idx[0]);
    }
    if (Object.keys(cols).length) m.columns = cols;
  }
  if (which === 'ts' && c.length !== 'm') m.length_unit = c.length;
  if (c.angle !== (c.format === 'nivel' ? 'mrad' : 'deg')) m.angle_unit = c.angle;
  const time: Record<string, string> = {};
  if (c.timeFormat.trim() && c.timeFormat.trim() !== 'auto') time.format = c.timeFormat.trim();
  if (c.zone.trim()) time.zone = c.zone.trim();
  if (c.date.trim()) time.date = c.date.trim();
  if (Object.keys(time).length) m.time = time;
  return { ...m, ...c.extra };
}

