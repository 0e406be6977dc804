// The app's shared state and DOM roots: the state object S, the engine, the panels, the status
// line, and the small helpers every view uses (persistence, announcements, focus keeping, UI state).
import { h } from './dom';
import { t } from './i18n';
import { serializeProject, type Project } from './project';
import type { CycleRow } from './cycles';
import { type SortState } from './table';
import { chooseSelected, type FilterMode, type UiState } from './state';
import { Engine } from './engine';
import { type RunMessages, type RunSummary, type StoredOutput } from './results';
import { store } from './store';
import { type Report } from './viz';
import type { Failure } from './core-error';

export type Tab = 'project' | 'logs' | 'results' | 'export';
export const TABS: Tab[] = ['project', 'logs', 'results', 'export'];

export interface Saved {
  /** Blobs (strings from an older app are read too) */
  output: StoredOutput;
  tsName: string;
  inclName: string;
  /** the run used the built-in example's logs */
  example?: boolean;
}

/** What "New project" and "Load paper example" set aside, for Undo. */
export interface Snapshot {
  project: string;
  ts: File | null;
  incl: File | null;
  axis: File | null;
  rings: File | null;
  out: RunSummary | null;
  saved: Saved | null;
  outExample: boolean;
  failed: Failure | null;
}

export type Theme = 'auto' | 'light' | 'dark' | 'contrast';

export const S = {
  /** set by boot() once the core (which gives the defaults) is loaded */
  project: null as unknown as Project,
  ts: null as File | null,
  incl: null as File | null,
  axis: null as File | null,
  /** the rings file (docs/steering.md "Ring table"; used with a design axis) */
  rings: null as File | null,
  out: null as RunSummary | null,
  report: null as Report | null,
  rows: [] as CycleRow[],
  /** first row shown when the results table is paged (long runs) */
  page: 0,
  stderr: null as RunMessages | null,
  sort: { key: 'cycle', dir: 'asc' } as SortState,
  filter: 'all' as FilterMode,
  selected: null as string | null,
  /** the guidance follows the latest cycle (until another cycle is chosen) */
  follow: true,
  /** the shown results come from the built-in example's logs */
  outExample: false,
  /** what made the last run fail (its results were removed) */
  failed: null as Failure | null,
  /** the project fields typed into since the form was (re)started; only those show errors … */
  touched: new Set<string>(),
  /** … until a Solve or an import asks for all of them */
  showAllErrors: false,
  undo: null as Snapshot | null,
  /** the results record last written to IndexedDB (for Undo) */
  lastSaved: null as Saved | null,
  theme: 'auto' as Theme,
  tab: 'project' as Tab,
  running: false,
  message: (() => '') as () => string,
  messageKind: 'info' as 'info' | 'error',
  importMsg: null as (() => string) | null,
  importErr: false,
  runId: 0,
};

export const engine = new Engine();
export const app = document.getElementById('app')!;
export const live = h('div', { class: 'live', 'aria-live': 'polite', role: 'status' });
/** the Undo button of the last destructive action, beside the status line */
export const undoBar = h('div', { class: 'undo-bar', hidden: true });

// ---------------------------------------------------------------- persistence

export let saveTimer: ReturnType<typeof setTimeout> | null = null;
export function saveProject() {
  if (saveTimer) clearTimeout(saveTimer);
  saveTimer = setTimeout(() => void store.set('project', serializeProject(S.project)), 250);
}

export function setOutput(out: RunSummary | null, example = false) {
  S.out = out;
  S.outExample = !!out && example;
  S.report = out ? { axis: out.axis, cycles: out.cycles, byCycle: out.byCycle } : null;
  S.rows = out ? out.rows : [];
  S.page = 0;
  S.stderr = out ? out.messages : null;
  S.selected = out ? chooseSelected(S.rows, S.selected, S.follow) : S.selected;
  if (out) S.failed = null;
}

/** Says something on the status line. The text is a function, called again when the language
 * changes (the status line never stays in the language it was first said in). */
export function announce(msg: string | (() => string), kind: 'info' | 'error' = 'info') {
  S.message = typeof msg === 'string' ? () => msg : msg;
  S.messageKind = kind;
  live.textContent = S.message();
  live.className = `live ${kind}`;
}

// ---------------------------------------------------------------- UI state over reloads

export function saveUi() {
  const ui: UiState = { tab: S.tab, selected: S.selected, follow: S.follow, filter: S.filter };
  try { localStorage.setItem('shieldpose.ui', JSON.stringify(ui)); } catch { /* storage blocked */ }
}

const darkMq = typeof matchMedia === 'function' ? matchMedia('(prefers-color-scheme: dark)') : null;
const contrastMq = typeof matchMedia === 'function' ? matchMedia('(prefers-contrast: more)') : null;

/** The theme in effect: the chosen one, or for Auto the system's (prefers-contrast: more → high
 * contrast, prefers-color-scheme: dark → dark). */
export function applyTheme() {
  const th = S.theme !== 'auto' ? S.theme : contrastMq?.matches ? 'contrast' : darkMq?.matches ? 'dark' : 'light';
  document.documentElement.dataset.theme = th;
}

/** follows the system's preference while the theme is Auto */
export function watchSystemTheme(redraw: () => void) {
  for (const mq of [darkMq, contrastMq]) mq?.addEventListener('change', () => {
    if (S.theme !== 'auto') return;
    applyTheme();
    redraw();
  });
}


/** Runs a re-render and gives the focus back to the element with the same id (a file input, a
 * button) that had it: a redrawn panel must not throw the keyboard user back to the page top. */
export function keepFocus(f: () => void, fallbackId?: string) {
  const a = document.activeElement as HTMLElement | null;
  const id = a && a !== document.body ? a.id : '';
  f();
  const target = (id && document.getElementById(id)) || (fallbackId ? document.getElementById(fallbackId) : null);
  if (target && document.activeElement !== target) target.focus();
}

// ---------------------------------------------------------------- skeleton

export const panels: Record<Tab, HTMLElement> = {} as Record<Tab, HTMLElement>;
export const tabButtons: Record<Tab, HTMLButtonElement> = {} as Record<Tab, HTMLButtonElement>;


/** the header's second line: the project's name (data: not translated) or the app's subtitle */
export function setSubtitle() {
  const sub = app.querySelector('.brand .sub');
  if (!sub) return;
  sub.textContent = S.project.name || t('app.subtitle');
  if (S.project.name) sub.setAttribute('translate', 'no');
  else sub.removeAttribute('translate');
}
