// The per-cycle rows the views read (built from the core's typed results in results.ts), the
// status kinds and the counts the Logs view shows. No parsing here: the core hands numbers and
// typed messages over (crate/src/wasm/typed.rs).
import type { RejectedRow } from '../pkg/shieldpose.js';
import type { CoreMessage } from './core';

export type StatusKind = 'ok' | 'prisms-only' | 'prism-excluded' | 'error';

export function statusKind(status: string): StatusKind {
  if (status === 'ok') return 'ok';
  if (status === 'prisms-only') return 'prisms-only';
  if (status === 'prism-excluded') return 'prism-excluded';
  return 'error';
}

/** A cycle's design-axis fields (formats.md "Results CSV"); null where the CSV field is empty. */
export interface AxisRow {
  chainage_tail_m: number | null;
  hdev_tail_mm: number | null;
  vdev_tail_mm: number | null;
  chainage_head_m: number | null;
  hdev_head_mm: number | null;
  vdev_head_mm: number | null;
  alarm: boolean | null;
}

export interface CycleRow {
  cycle: string;
  time: string;
  /** time as epoch seconds (ISO) or the plain number of seconds */
  t: number | null;
  status: string;
  kind: StatusKind;
  /** a failed cycle's typed reason (the core's `cycle.*` message), null when solved */
  reason: CoreMessage | null;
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
  /** the design-axis fields; null when the run had no design axis */
  axis: AxisRow | null;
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
   * null where r < 1e-6 and for excluded prisms */
  mdb: number | null;
  extTail: number | null;
  extHead: number | null;
}

export interface ReasonCount {
  path: string;
  column: string;
  /** the core's reason code */
  code: string;
  /** the reason's English text with its values left out (…) */
  kind: string;
  /** the reason's parameters with the row's values left out (…): the group's message */
  params: Record<string, string>;
  count: number;
}

/** The parameters a group of rejected rows keeps (as the report's groups, report/sections.rs). */
const GROUP_KEEP = new Set(['field', 'kind', 'log']);

/** The reason's text with each parameter value replaced by `…`. */
export function reasonKind(r: RejectedRow): string {
  let s = r.text;
  for (const v of Object.values(r.params)) if (v !== '') s = s.split(v).join('…');
  return s;
}

/** Rejected rows grouped by file, column and reason code. */
export function rejectedByReason(rows: RejectedRow[]): ReasonCount[] {
  const m = new Map<string, ReasonCount>();
  for (const r of rows) {
    const key = `${r.file}\u0000${r.column}\u0000${r.code}`;
    const c = m.get(key);
    if (c) c.count++;
    else {
      const params = Object.fromEntries(Object.entries(r.params).map(([k, v]) => [k, GROUP_KEEP.has(k) ? v : '…']));
      m.set(key, { path: r.file, column: r.column, code: r.code, kind: reasonKind(r), params, count: 1 });
    }
  }
  return [...m.values()];
}

export function statusCounts(rows: CycleRow[]): Record<StatusKind, number> {
  const c: Record<StatusKind, number> = { ok: 0, 'prisms-only': 0, 'prism-excluded': 0, error: 0 };
  for (const r of rows) c[r.kind]++;
  return c;
}
