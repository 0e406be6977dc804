import type { CycleRow } from './cycles';

export type SortKey =
  | 'cycle' | 'time' | 'status' | 'prisms' | 'pitch' | 'roll' | 'yaw' | 'sigma0' | 'flagged'
  | 'tail' | 'head' | 'sdTail' | 'sdHead';

export interface SortState {
  key: SortKey;
  dir: 'asc' | 'desc';
}

const STATUS_ORDER = { error: 0, 'prism-excluded': 1, 'prisms-only': 2, ok: 3 } as const;

const norm3 = (v: [number, number, number] | null) => (v ? Math.hypot(v[0], v[1], v[2]) : null);

function keyValue(r: CycleRow, key: SortKey): number | string | null {
  switch (key) {
    case 'cycle': {
      const n = Number(r.cycle);
      return Number.isFinite(n) ? n : r.cycle;
    }
    case 'time': return r.t ?? r.time;
    case 'status': return STATUS_ORDER[r.kind];
    case 'prisms': return r.prisms;
    case 'pitch': return r.pitch;
    case 'roll': return r.roll;
    case 'yaw': return r.yaw;
    case 'sigma0': return r.sigma0;
    case 'flagged': return r.flagged;
    case 'tail': return r.tail ? r.tail[0] : null;
    case 'head': return r.head ? r.head[0] : null;
    case 'sdTail': return norm3(r.sdTail);
    case 'sdHead': return norm3(r.sdHead);
  }
}

/** Stable sort; empty values (error cycles) always go last, whatever the direction. */
export function sortCycles(rows: readonly CycleRow[], s: SortState): CycleRow[] {
  const sign = s.dir === 'asc' ? 1 : -1;
  return rows
    .map((r) => ({ r, v: keyValue(r, s.key) }))
    .sort((a, b) => {
      if (a.v === null && b.v === null) return a.r.index - b.r.index;
      if (a.v === null) return 1;
      if (b.v === null) return -1;
      let c: number;
      if (typeof a.v === 'number' && typeof b.v === 'number') c = a.v - b.v;
      else c = String(a.v).localeCompare(String(b.v), undefined, { numeric: true });
      return c !== 0 ? sign * c : a.r.index - b.r.index;
    })
    .map((x) => x.r);
}

// Filters: state.ts (filterRows).

export function toggleSort(s: SortState, key: SortKey): SortState {
  return s.key === key ? { key, dir: s.dir === 'asc' ? 'desc' : 'asc' } : { key, dir: 'asc' };
}
