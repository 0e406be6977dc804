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
  /** inclinometer: the sensor's axes adapted to the shield's (formats.md: first the swap, then
   * the signs); null: not given (the core's default, +1 and no swap) */
  pitchSign: 1 | -1 | null;
  rollSign: 1 | -1 | null;
  swapAxes: boolean | null;
  /** a Nivel log's sensor node ('': the first in the file) */
  node: string;
  /** keys the pickers do not edit, kept as given */
  extra: Record<string, unknown>;
}

const sign = (v: unknown): 1 | -1 | null => (v === 1 || v === -1 ? v : null);

/** A stored or preset mapping as picked values (the roles come from the core's reading). */
export function fromMapping(m: Record<string, unknown>): Cand {
  const time = (m.time ?? {}) as Record<string, string>;
  const known = ['format', 'columns', 'header', 'skip_lines', 'delimiter', 'decimal', 'length_unit', 'angle_unit', 'time'];
  // a sign, swap or node the pickers cannot show (not ±1, not a boolean, not a text) stays as
  // given: the core says what is wrong with it
  const pickable: Record<string, (v: unknown) => boolean> = {
    pitch_sign: (v) => sign(v) !== null, roll_sign: (v) => sign(v) !== null,
    swap_axes: (v) => typeof v === 'boolean', node: (v) => typeof v === 'string',
  };
  const extra: Record<string, unknown> = {};
  for (const [k, v] of Object.entries(m)) if (!known.includes(k) && !pickable[k]?.(v)) extra[k] = v;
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
    pitchSign: sign(m.pitch_sign),
    rollSign: sign(m.roll_sign),
    swapAxes: typeof m.swap_axes === 'boolean' ? m.swap_axes : null,
    node: typeof m.node === 'string' ? m.node : '',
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
  if (which === 'incl') {
    if (c.pitchSign !== null) m.pitch_sign = c.pitchSign;
    if (c.rollSign !== null) m.roll_sign = c.rollSign;
    if (c.swapAxes !== null) m.swap_axes = c.swapAxes;
    if (c.node.trim()) m.node = c.node.trim();
  }
  return { ...m, ...c.extra };
}

