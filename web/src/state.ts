// The app's state rules that do not touch the DOM (unit-tested in test/state.test.ts): which cycle
// the guidance follows, the age of the last cycle, the table's filters, the names of downloads,
// which files belong to the built-in example, and what survives a reload.
import type { CycleRow } from './cycles';
import { fileStamp, parseLogTime } from './timefmt';

/** File names of the built-in example's logs and axis: they say so, and they are how the app
 * recognises the example's files later (also after a reload, from IndexedDB). */
export const EXAMPLE_PREFIX = 'paper-example-';
export const EXAMPLE_NAMES = { ts: `${EXAMPLE_PREFIX}ts.csv`, incl: `${EXAMPLE_PREFIX}incl.csv`, axis: `${EXAMPLE_PREFIX}axis.xml` } as const;

export function isExampleFile(f: { name: string } | null | undefined): boolean {
  return !!f && f.name.startsWith(EXAMPLE_PREFIX);
}

export interface Inputs<F> { ts: F | null; incl: F | null; axis: F | null }

/** What importing the user's own project leaves of the inputs: the example's logs and axis are
 * dropped (the user's drive is never solved against the example's axis or logs). Returns the new
 * inputs and which were dropped. */
export function afterProjectImport<F extends { name: string }>(i: Inputs<F>): { inputs: Inputs<F>; dropped: (keyof Inputs<F>)[] } {
  const dropped = (['ts', 'incl', 'axis'] as const).filter((k) => isExampleFile(i[k]));
  const inputs = { ...i };
  for (const k of dropped) inputs[k] = null;
  return { inputs, dropped };
}

/** What choosing one of the user's logs leaves: the example's design axis does not describe the
 * user's drive, so it goes; the example's other log stays (it can be replaced next). */
export function afterLogChoice<F extends { name: string }>(i: Inputs<F>, which: 'ts' | 'incl' | 'axis', f: F | null): { inputs: Inputs<F>; droppedAxis: boolean } {
  const inputs = { ...i, [which]: f };
  const droppedAxis = which !== 'axis' && f !== null && !isExampleFile(f) && isExampleFile(i.axis);
  if (droppedAxis) inputs.axis = null;
  return { inputs, droppedAxis };
}

/** The latest cycle: the greatest time (ties and time-less rows by file order). */
export function latestCycle(rows: readonly CycleRow[]): CycleRow | null {
  let best: CycleRow | null = null;
  for (const r of rows) {
    if (!best) best = r;
    else if (r.t !== null && (best.t === null || r.t >= best.t)) best = r;
    else if (r.t === null && best.t === null) best = r;
  }
  return best;
}

/** The age of an instant, rounded down: `{ d, h, m }`; null for a time in the future or unknown. */
export function age(thenS: number | null, nowS: number): { d: number; h: number; m: number } | null {
  if (thenS === null || !Number.isFinite(thenS)) return null;
  const s = nowS - thenS;
  if (s < 0) return null;
  const min = Math.floor(s / 60);
  return { d: Math.floor(min / 1440), h: Math.floor((min % 1440) / 60), m: min % 60 };
}

/** Which cycles the results table lists. */
export type FilterMode = 'all' | 'problem' | 'alarm';

/** A cycle whose status is not ok or that has flagged observations. */
export function isProblem(r: CycleRow): boolean {
  return r.kind !== 'ok' || (r.flagged ?? 0) > 0;
}
/** A cycle outside the design-axis tolerance (the core's alarm column). */
export function isAlarm(r: CycleRow): boolean {
  return r.axis?.alarm === true;
}

export function filterRows(rows: readonly CycleRow[], mode: FilterMode): CycleRow[] {
  if (mode === 'problem') return rows.filter(isProblem);
  if (mode === 'alarm') return rows.filter(isAlarm);
  return rows.slice();
}

/** The stem of every download of a run: the project's name (or `paper-example` for the
 * example's data) and the run's time span in the log's zone, e.g.
 * `Line_2_20251103T150518-20251103T162012`. Safe in any file system. */
export function downloadStem(projectName: string | undefined, rows: readonly CycleRow[], example: boolean): string {
  const name = (example ? 'paper-example' : (projectName || 'shieldpose')).normalize('NFC')
    .replace(/[\\/:*?"<>|\u0000-\u001f]+/g, '_').replace(/\s+/g, '_').replace(/_+/g, '_').replace(/^[._]+|[._]+$/g, '').slice(0, 60) || 'shieldpose';
  let lo: CycleRow | null = null, hi: CycleRow | null = null;
  for (const r of rows) {
    if (r.t === null) continue;
    if (!lo || r.t < lo.t!) lo = r;
    if (!hi || r.t > hi.t!) hi = r;
  }
  if (!lo || !hi) return name;
  const a = fileStamp(lo.time), b = fileStamp(hi.time);
  if (!a) return name;
  return a === b ? `${name}_${a}` : `${name}_${a}-${b}`;
}

/** What is kept over a reload beside the project and the files: the tab, the selected cycle,
 * whether the guidance follows the latest cycle, and the table filter. */
export interface UiState {
  tab: 'project' | 'logs' | 'results' | 'export';
  selected: string | null;
  follow: boolean;
  filter: FilterMode;
}

export const DEFAULT_UI: UiState = { tab: 'results', selected: null, follow: true, filter: 'all' };

export function readUi(text: string | null | undefined): UiState {
  if (!text) return { ...DEFAULT_UI };
  try {
    const o = JSON.parse(text) as Partial<UiState>;
    return {
      tab: (['project', 'logs', 'results', 'export'] as const).includes(o.tab as UiState['tab']) ? (o.tab as UiState['tab']) : DEFAULT_UI.tab,
      selected: typeof o.selected === 'string' ? o.selected : null,
      follow: typeof o.follow === 'boolean' ? o.follow : true,
      filter: (['all', 'problem', 'alarm'] as const).includes(o.filter as FilterMode) ? (o.filter as FilterMode) : 'all',
    };
  } catch {
    return { ...DEFAULT_UI };
  }
}

/** The cycle to show after a run or a reload: the latest when following, else the kept one if
 * it is still there, else the latest. */
export function chooseSelected(rows: readonly CycleRow[], kept: string | null, follow: boolean): string | null {
  if (!follow && kept !== null && rows.some((r) => r.cycle === kept)) return kept;
  return latestCycle(rows)?.cycle ?? null;
}

/** The log zone of the last cycle's time, for the "last cycle" line. */
export function lastCycleZone(r: CycleRow | null): string | null {
  return r ? parseLogTime(r.time)?.zone ?? null : null;
}
