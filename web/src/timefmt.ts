// One time display everywhere (table, guidance, plots, file names): the log's own zone, 24-hour,
// ISO-like `YYYY-MM-DD HH:MM:SS[.f]` with the zone shown as `UTC` or `UTC±HH:MM`. The core writes
// ISO times as read (formats.md "Written files"), so the zone comes from the text itself; numeric
// (seconds) times stay numbers. Nothing here depends on the device's zone or locale.

export interface LogTime {
  /** `YYYY-MM-DD` in the log's zone */
  date: string;
  /** `HH:MM:SS[.fraction]` in the log's zone, 24-hour */
  time: string;
  /** offset east of UTC in minutes (0 for `Z` and zone-less times, which formats.md reads as UTC) */
  offsetMin: number;
  /** `UTC` or `UTC+02:00` */
  zone: string;
}

const ISO_RE = /^(\d{4}-\d\d-\d\d)[T ](\d\d:\d\d(?::\d\d(?:[.,]\d+)?)?)\s*(Z|[+-]\d\d(?::?\d\d)?)?$/i;

export function zoneLabel(offsetMin: number): string {
  if (offsetMin === 0) return 'UTC';
  const a = Math.abs(offsetMin);
  return `UTC${offsetMin < 0 ? '−' : '+'}${String(Math.floor(a / 60)).padStart(2, '0')}:${String(a % 60).padStart(2, '0')}`;
}

function offsetOf(z: string | undefined): number {
  if (!z || z.toUpperCase() === 'Z') return 0;
  const m = /^([+-])(\d\d):?(\d\d)?$/.exec(z);
  if (!m) return 0;
  return (m[1] === '-' ? -1 : 1) * (Number(m[2]) * 60 + Number(m[3] ?? 0));
}

/** The parts of an ISO time as the log wrote it; null for numeric or unreadable times. */
export function parseLogTime(text: string): LogTime | null {
  const m = ISO_RE.exec(text.trim());
  if (!m) return null;
  const off = offsetOf(m[3]);
  return { date: m[1], time: m[2].replace(',', '.'), offsetMin: off, zone: zoneLabel(off) };
}

/** The zone shared by every ISO time of a run (the first one's when they differ; null when none is ISO). */
export function runZone(times: readonly string[]): { offsetMin: number; zone: string; mixed: boolean } | null {
  let first: LogTime | null = null;
  let mixed = false;
  // a log repeats its zone: a time of the same length ending in the same zone text as the last
  // one read has its offset (no regex per row)
  let zone = '';
  let len = -1;
  let zoneOffset = 0;
  for (const s of times) {
    if (first && zone !== '' && s.length === len && s.endsWith(zone)) {
      if (zoneOffset !== first.offsetMin) mixed = true;
      continue;
    }
    const m = ISO_RE.exec(s.trim());
    const p = m ? parseLogTime(s) : null;
    if (!p || !m) continue;
    if (!first) first = p;
    else if (p.offsetMin !== first.offsetMin) mixed = true;
    [zone, len, zoneOffset] = [m[3] ?? '', s.length, p.offsetMin];
  }
  return first ? { offsetMin: first.offsetMin, zone: first.zone, mixed } : null;
}

const pad = (n: number, w = 2) => String(n).padStart(w, '0');

/** Wall-clock fields of an instant (epoch seconds) in a fixed offset; no device zone involved. */
export function wallClock(epochS: number, offsetMin: number) {
  const d = new Date(Math.round((epochS + offsetMin * 60) * 1000));
  return { y: d.getUTCFullYear(), mo: d.getUTCMonth() + 1, d: d.getUTCDate(), h: d.getUTCHours(), mi: d.getUTCMinutes(), s: d.getUTCSeconds(), ms: d.getUTCMilliseconds() };
}

/** `YYYY-MM-DD HH:MM:SS` (+ `.f` when the instant has tenths) of an instant in the given offset. */
export function formatInstant(epochS: number, offsetMin: number, withZone = true): string {
  const w = wallClock(epochS, offsetMin);
  const frac = w.ms ? '.' + pad(w.ms, 3).replace(/0+$/, '') : '';
  const s = `${w.y}-${pad(w.mo)}-${pad(w.d)} ${pad(w.h)}:${pad(w.mi)}:${pad(w.s)}${frac}`;
  return withZone ? `${s} ${zoneLabel(offsetMin)}` : s;
}

/** Axis tick labels for a span of instants: `HH:MM:SS`, `HH:MM` or `MM-DD HH:MM` (24-hour, log zone). */
export function tickLabel(epochS: number, offsetMin: number, spanS: number): string {
  const w = wallClock(epochS, offsetMin);
  if (spanS > 2 * 86400) return `${pad(w.mo)}-${pad(w.d)} ${pad(w.h)}:${pad(w.mi)}`;
  if (spanS > 20 * 60) return `${pad(w.h)}:${pad(w.mi)}`;
  return `${pad(w.h)}:${pad(w.mi)}:${pad(w.s)}`;
}

/** A log time as shown in the table: `YYYY-MM-DD HH:MM:SS[.f]` (the zone goes into the column
 * header, or after the time when `withZone`); numeric times as they are. */
export function displayTime(text: string, withZone = false): string {
  const p = parseLogTime(text);
  if (!p) return text;
  return withZone ? `${p.date} ${p.time} ${p.zone}` : `${p.date} ${p.time}`;
}

/** A compact time for file names: `20251103T150518` (in the log's zone, no separators that a
 * file system dislikes). Numeric seconds give `t1234.5`. */
export function fileStamp(text: string): string {
  const p = parseLogTime(text);
  if (!p) return /^[+-]?\d+(\.\d+)?$/.test(text.trim()) ? `t${text.trim()}` : '';
  return `${p.date.replace(/-/g, '')}T${p.time.slice(0, 8).replace(/:/g, '')}`;
}
