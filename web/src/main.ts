import './style.css';
import iconUrl from '../../static/icons/icon.svg?url';
import { h, clear, download } from './dom';
import { t, setLang, getLang, detectLang, fmt, coreText, type Key, type Lang } from './i18n';
import {
  emptyProject, parseProject, serializeProject, validateProject, deriveFrame, isPolar,
  DEFAULT_INCLINOMETER, DEFAULT_OUTLIERS, DEFAULT_POLAR, PAPER_INCLINOMETER, PAPER_OUTLIERS,
  type Project, type Issue, type Vec3,
} from './project';
import {
  parseStderr, rejectedByReason, statusCounts,
  type CycleRow, type StderrSummary,
} from './csv';
import { sortCycles, toggleSort, type SortKey, type SortState } from './table';
import {
  EXAMPLE_NAMES, isExampleFile, afterProjectImport, afterLogChoice, latestCycle, age, filterRows, downloadStem,
  readUi, chooseSelected, type FilterMode, type UiState,
} from './state';
import { displayTime, formatInstant, parseLogTime, runZone } from './timefmt';
import { Engine, CancelledError } from './engine';
import type { Progress } from './pipeline';
import { storedOf, type CycleDetail, type RunSummary, type StoredOutput } from './results';
import { store } from './store';
import { loadExample } from './example';
import { drawPlots, destroyPlots, setSelected, type AxisPlots, type PlotText } from './plots';
import { DEFAULT_TOLERANCE_MM, type Report } from './viz';
import { renderGuidance } from './guidance';
import { renderCloud } from './cloud';

type Tab = 'project' | 'logs' | 'results' | 'export';
const TABS: Tab[] = ['project', 'logs', 'results', 'export'];

interface Saved {
  /** Blobs (strings from an older app are read too) */
  output: StoredOutput;
  tsName: string;
  inclName: string;
  /** the run used the built-in example's logs */
  example?: boolean;
}

/** What "New project" and "Load paper example" set aside, for Undo. */
interface Snapshot {
  project: string;
  ts: File | null;
  incl: File | null;
  axis: File | null;
  out: RunSummary | null;
  saved: Saved | null;
  outExample: boolean;
  failed: string | null;
}

type Theme = 'auto' | 'light' | 'dark' | 'contrast';

const S = {
  project: emptyProject() as Project,
  ts: null as File | null,
  incl: null as File | null,
  axis: null as File | null,
  out: null as RunSummary | null,
  report: null as Report | null,
  rows: [] as CycleRow[],
  /** first row shown when the results table is paged (long runs) */
  page: 0,
  stderr: null as StderrSummary | null,
  sort: { key: 'cycle', dir: 'asc' } as SortState,
  filter: 'all' as FilterMode,
  selected: null as string | null,
  /** the guidance follows the latest cycle (until another cycle is chosen) */
  follow: true,
  /** the shown results come from the built-in example's logs */
  outExample: false,
  /** what made the last run fail (its results were removed) */
  failed: null as string | null,
  /** the project fields typed into since the form was (re)started; only those show errors … */
  touched: new Set<string>(),
  /** … until a Solve or an import asks for all of them */
  showAllErrors: false,
  undo: null as Snapshot | null,
  undoMsg: '' as string,
  theme: 'auto' as Theme,
  tab: 'project' as Tab,
  running: false,
  message: '' as string,
  messageKind: 'info' as 'info' | 'error',
  importMsg: '' as string,
  importErr: false,
  runId: 0,
};

const engine = new Engine();
const app = document.getElementById('app')!;
const live = h('div', { class: 'live', 'aria-live': 'polite', role: 'status' });
/** the Undo button of the last destructive action, beside the status line */
const undoBar = h('div', { class: 'undo-bar', hidden: true });
let urls: string[] = [];
/** the results record last written to IndexedDB (for Undo) */
let lastSaved: Saved | null = null;

// ---------------------------------------------------------------- persistence

let saveTimer: ReturnType<typeof setTimeout> | null = null;
function saveProject() {
  if (saveTimer) clearTimeout(saveTimer);
  saveTimer = setTimeout(() => void store.set('project', serializeProject(S.project)), 250);
}

function setOutput(out: RunSummary | null, example = false) {
  S.out = out;
  S.outExample = !!out && example;
  S.report = out ? { axis: out.axis, cycles: out.cycles, byCycle: out.byCycle } : null;
  S.rows = out ? out.rows : [];
  S.page = 0;
  S.stderr = out ? parseStderr(out.stderrText) : null;
  S.selected = out ? chooseSelected(S.rows, S.selected, S.follow) : S.selected;
  if (out) S.failed = null;
}

function announce(msg: string, kind: 'info' | 'error' = 'info') {
  S.message = msg;
  S.messageKind = kind;
  live.textContent = msg;
  live.className = `live ${kind}`;
}

// ---------------------------------------------------------------- UI state over reloads

function saveUi() {
  const ui: UiState = { tab: S.tab, selected: S.selected, follow: S.follow, filter: S.filter };
  try { localStorage.setItem('shieldpose.ui', JSON.stringify(ui)); } catch { /* storage blocked */ }
}

function applyTheme() {
  if (S.theme === 'auto') delete document.documentElement.dataset.theme;
  else document.documentElement.dataset.theme = S.theme;
}

function changeTheme(th: Theme) {
  S.theme = th;
  try { localStorage.setItem('shieldpose.theme', th); } catch { /* storage blocked */ }
  applyTheme();
  renderPlots(true);
}

/** Runs a re-render and gives the focus back to the element with the same id (a file input, a
 * button) that had it: a redrawn panel must not throw the keyboard user back to the page top. */
function keepFocus(f: () => void, fallbackId?: string) {
  const a = document.activeElement as HTMLElement | null;
  const id = a && a !== document.body ? a.id : '';
  f();
  const target = (id && document.getElementById(id)) || (fallbackId ? document.getElementById(fallbackId) : null);
  if (target && document.activeElement !== target) target.focus();
}

// ---------------------------------------------------------------- undo of destructive actions

function snapshot(): Snapshot {
  return {
    project: serializeProject(S.project), ts: S.ts, incl: S.incl, axis: S.axis,
    out: S.out, saved: lastSaved, outExample: S.outExample, failed: S.failed,
  };
}

function offerUndo(snap: Snapshot, msg: string) {
  S.undo = snap;
  S.undoMsg = msg;
  announce(msg);
  renderUndo();
}

function dropUndo() {
  if (!S.undo) return;
  S.undo = null;
  renderUndo();
}

function renderUndo() {
  if (!S.undo) {
    undoBar.hidden = true;
    undoBar.replaceChildren();
    return;
  }
  undoBar.hidden = false;
  undoBar.replaceChildren(h('button', { type: 'button', class: 'btn undo', id: 'undo', 'aria-describedby': 'status-line', onclick: () => void undo() }, t('action.undo')));
}

async function undo() {
  const u = S.undo;
  if (!u) return;
  S.undo = null;
  if (S.running) cancelRun();
  try { S.project = parseProject(u.project); } catch { S.project = emptyProject(); }
  S.ts = u.ts;
  S.incl = u.incl;
  S.axis = u.axis;
  S.failed = u.failed;
  S.showAllErrors = true;
  setOutput(u.out, u.outExample);
  lastSaved = u.saved;
  void store.set('project', u.project);
  void store.set('ts', u.ts);
  void store.set('incl', u.incl);
  void store.set('axis', u.axis);
  void store.set('results', u.saved);
  announce(t('undo.restored'));
  render();
  saveUi();
  tabButtons[S.tab].focus();
}

// ---------------------------------------------------------------- skeleton

const panels: Record<Tab, HTMLElement> = {} as Record<Tab, HTMLElement>;
const tabButtons: Record<Tab, HTMLButtonElement> = {} as Record<Tab, HTMLButtonElement>;

function selectTab(tab: Tab, focus = false) {
  S.tab = tab;
  for (const k of TABS) {
    const on = k === tab;
    tabButtons[k].setAttribute('aria-selected', String(on));
    tabButtons[k].tabIndex = on ? 0 : -1;
    panels[k].hidden = !on;
  }
  if (focus) tabButtons[tab].focus();
  saveUi();
  if (tab === 'results') renderPlots();
  else {
    destroyPlots();
    drawnBox = null;
  }
}

function render() {
  document.documentElement.lang = getLang() === 'zh' ? 'zh-Hans' : 'en';
  document.title = `${t('app.title')} — ${t('app.subtitle')}`;
  const langSel = h('select', { id: 'lang', 'aria-label': t('lang.label'), onchange: (e: Event) => changeLang((e.target as HTMLSelectElement).value as Lang) },
    h('option', { value: 'en' }, 'English'), h('option', { value: 'zh' }, '简体中文'));
  langSel.value = getLang();
  const themeSel = h('select', { id: 'theme', 'aria-label': t('theme.label'), onchange: (e: Event) => changeTheme((e.target as HTMLSelectElement).value as Theme) },
    ...(['auto', 'light', 'dark', 'contrast'] as const).map((k) => h('option', { value: k }, t(`theme.${k}` as Key))));
  themeSel.value = S.theme;
  const header = h('header', { class: 'top' },
    h('div', { class: 'brand' }, h('img', { src: iconUrl, alt: '', width: 36, height: 36 }),
      h('div', {}, h('h1', {}, t('app.title')), h('span', { class: 'sub' }, S.project.name || t('app.subtitle')))),
    h('div', { class: 'top-actions' },
      h('button', { type: 'button', class: 'btn', id: 'new-project', onclick: newProject }, t('action.newProject')),
      h('button', { type: 'button', class: 'btn', id: 'print', onclick: printResults }, t('action.print')),
      themeSel,
      langSel));
  const tablist = h('div', { role: 'tablist', class: 'tabs', 'aria-label': t('app.title') });
  for (const k of TABS) {
    const b = h('button', { type: 'button', role: 'tab', id: `tab-${k}`, 'aria-controls': `panel-${k}`, class: 'tab', onclick: () => selectTab(k) }, t(`tab.${k}` as Key));
    b.addEventListener('keydown', (e) => {
      const i = TABS.indexOf(k);
      let j = -1;
      if (e.key === 'ArrowRight') j = (i + 1) % TABS.length;
      else if (e.key === 'ArrowLeft') j = (i + TABS.length - 1) % TABS.length;
      else if (e.key === 'Home') j = 0;
      else if (e.key === 'End') j = TABS.length - 1;
      if (j >= 0) {
        e.preventDefault();
        selectTab(TABS[j], true);
      }
    });
    tabButtons[k] = b;
    tablist.append(b);
    panels[k] = h('section', { role: 'tabpanel', id: `panel-${k}`, 'aria-labelledby': `tab-${k}`, class: 'panel', tabindex: 0 });
  }
  live.id = 'status-line';
  clear(app, header, tablist, h('div', { class: 'statusbar' }, live, undoBar), h('main', {}, ...TABS.map((k) => panels[k])));
  live.textContent = S.message;
  renderUndo();
  renderProject();
  renderLogs();
  renderResults();
  renderExport();
  renderHeader();
  selectTab(S.tab);
}

/** Print: the results (guidance, table, plots) on paper; the print stylesheet hides the controls. */
function printResults() {
  if (S.out && S.tab !== 'results') selectTab('results');
  // the plots are drawn in the next frame: print after it
  requestAnimationFrame(() => requestAnimationFrame(() => window.print()));
}

function changeLang(l: Lang) {
  setLang(l);
  try {
    localStorage.setItem('shieldpose.lang', l);
  } catch {
    /* storage blocked */
  }
  void store.set('lang', l);
  render();
  document.getElementById('lang')?.focus();
}

// ---------------------------------------------------------------- project

function numInput(id: string, label: string, value: number, set: (v: number) => void, help?: string) {
  const input = h('input', {
    id, type: 'text', inputmode: 'decimal', autocomplete: 'off', spellcheck: 'false', 'aria-describedby': help ? `err-${id} help-${id}` : `err-${id}`,
    value: Number.isFinite(value) ? String(value) : '',
    oninput: (e: Event) => {
      const s = (e.target as HTMLInputElement).value.trim().replace(',', '.');
      set(s === '' ? NaN : Number(s));
      S.touched.add(id);
      projectChanged();
    },
  });
  return h('div', { class: 'field' }, h('label', { for: id }, label), input, h('span', { class: 'err', id: `err-${id}` }),
    help ? h('span', { class: 'help', id: `help-${id}` }, help) : null);
}

function vecInputs(id: string, legend: string, v: Vec3, names = ['X', 'Y', 'Z']) {
  return h('fieldset', { class: 'vec' }, h('legend', {}, legend),
    ...[0, 1, 2].map((i) => numInput(`${id}.${i}`, names[i], v[i], (x) => (v[i] = x))));
}

function select<T extends string | number>(id: string, label: string, value: T, options: [T, string][], set: (v: T) => void) {
  const sel = h('select', { id, onchange: (e: Event) => {
    const raw = (e.target as HTMLSelectElement).value;
    const opt = options.find((o) => String(o[0]) === raw);
    if (opt) set(opt[0]);
    projectChanged();
  } }, ...options.map(([v, l]) => h('option', { value: String(v) }, l)));
  sel.value = String(value);
  return h('div', { class: 'field' }, h('label', { for: id }, label), sel);
}

function projectChanged(rerender = false) {
  saveProject();
  if (rerender) renderProject();
  else updateValidation();
  const sub = app.querySelector('.brand .sub');
  if (sub) sub.textContent = S.project.name || t('app.subtitle');
}

let validationBox: HTMLElement | null = null;
let derivedBox: HTMLElement | null = null;

function issueText(i: Issue) {
  return t(i.key as Key, i.args);
}

/** Is this problem shown? Only for fields typed into, until a Solve or an import asks for all
 * (a fresh form is not a wall of red). A problem of a list (prisms) shows once one of its fields was typed. */
function shown(i: Issue): boolean {
  if (S.showAllErrors) return true;
  for (const f of S.touched) if (f === i.field || f.startsWith(i.field + '.')) return true;
  return false;
}

function updateValidation(): Issue[] {
  const all = validateProject(S.project);
  const issues = all.filter(shown);
  for (const el of panels.project.querySelectorAll<HTMLElement>('.err')) el.textContent = '';
  for (const el of panels.project.querySelectorAll('[aria-invalid]')) el.removeAttribute('aria-invalid');
  for (const i of issues) {
    const err = document.getElementById(`err-${i.field}`);
    if (err) err.textContent = issueText(i);
    document.getElementById(i.field)?.setAttribute('aria-invalid', 'true');
  }
  if (validationBox) {
    if (all.length && !issues.length) {
      validationBox.className = 'note info';
      clear(validationBox, t('project.start.hint'));
    } else {
      validationBox.className = issues.length ? 'note error' : 'note ok';
      clear(validationBox, issues.length ? t('project.invalid', { n: issues.length }) : t('project.valid'));
      const orphan = issues.filter((i) => !document.getElementById(`err-${i.field}`));
      if (orphan.length) validationBox.append(h('ul', {}, ...orphan.map((i) => h('li', {}, issueText(i)))));
    }
  }
  if (derivedBox) renderDerived(derivedBox);
  return issues;
}

function renderDerived(box: HTMLElement) {
  const d = deriveFrame(S.project);
  if (!d) {
    clear(box, h('h3', {}, t('project.derived')), h('p', { class: 'muted' }, t('project.noFrame')));
    return;
  }
  clear(box,
    h('h3', {}, t('project.derived')),
    h('dl', { class: 'kv' },
      h('dt', {}, t('project.length')), h('dd', {}, `${fmt(d.length_m, 5)} m`),
      h('dt', {}, t('project.calPitch')), h('dd', {}, `${fmt(d.pitch_deg, 6)}°`),
      h('dt', {}, t('project.azimuth')), h('dd', {}, `${fmt(d.azimuth_deg, 4)}°`)),
    h('table', { class: 'mini' }, h('caption', {}, t('project.shieldCoords')),
      h('thead', {}, h('tr', {}, h('th', { scope: 'col' }, t('project.prismName')), h('th', { scope: 'col', class: 'num' }, 'x'), h('th', { scope: 'col', class: 'num' }, 'y'), h('th', { scope: 'col', class: 'num' }, 'z'))),
      h('tbody', {}, ...d.prisms.map((p) => h('tr', {}, h('th', { scope: 'row' }, p.name), ...p.shield_m.map((v) => h('td', { class: 'num' }, fmt(v, 4))))))),
    d.warnings.length ? h('ul', { class: 'warnings' }, ...d.warnings.map((w) => h('li', { class: 'warn' }, issueText(w)))) : null);
}

async function importProjectFile(file: File) {
  let dropped = false;
  try {
    S.project = parseProject(await file.text());
    S.importMsg = t('project.imported', { name: file.name });
    S.importErr = false;
    S.showAllErrors = true;
    dropUndo();
    saveProject();
    // the user's project: the example's logs, axis and results must not be used with it
    const r = afterProjectImport({ ts: S.ts, incl: S.incl, axis: S.axis });
    if (r.dropped.length || S.outExample) {
      dropped = r.dropped.length > 0;
      for (const k of r.dropped) {
        S[k] = null;
        void store.set(k, null);
      }
      if (S.outExample) clearResults();
      renderLogs();
    }
  } catch (e) {
    S.importMsg = t('project.importError', { msg: coreText((e as Error).message) });
    S.importErr = true;
  }
  keepFocus(renderProject);
  announce(S.importMsg + (dropped ? ' ' + t('example.droppedOnImport') : ''), S.importErr ? 'error' : 'info');
  const sub = app.querySelector('.brand .sub');
  if (sub) sub.textContent = S.project.name || t('app.subtitle');
}

function renderProject() {
  const p = S.project;
  const c = p.calibration;
  const ts = p.total_station;
  const polar = isPolar(ts);
  const fileInput = h('input', { type: 'file', id: 'project-file', accept: '.json,application/json', class: 'file',
    onchange: (e: Event) => {
      const f = (e.target as HTMLInputElement).files?.[0];
      if (f) void importProjectFile(f);
    } });
  validationBox = h('div', { class: 'note' });
  derivedBox = h('div', { class: 'card derived' });
  const prisms = h('fieldset', { class: 'prisms' }, h('legend', {}, t('project.prisms')),
    ...c.prisms.map((pr, i) => h('div', { class: 'prism-row' },
      h('div', { class: 'field name' }, h('label', { for: `calibration.prisms.${i}.name` }, t('project.prismName')),
        h('input', { id: `calibration.prisms.${i}.name`, type: 'text', value: pr.name, 'aria-describedby': `err-calibration.prisms.${i}.name`,
          oninput: (e: Event) => { pr.name = (e.target as HTMLInputElement).value; S.touched.add(`calibration.prisms.${i}.name`); projectChanged(); } }),
        h('span', { class: 'err', id: `err-calibration.prisms.${i}.name` })),
      ...[0, 1, 2].map((k) => numInput(`calibration.prisms.${i}.xyz_m.${k}`, 'XYZ'[k], pr.xyz_m[k], (x) => (pr.xyz_m[k] = x))),
      h('button', { type: 'button', class: 'btn icon', 'aria-label': t('project.removePrism', { name: pr.name || String(i + 1) }),
        onclick: () => { c.prisms.splice(i, 1); projectChanged(true); } }, '×'))),
    h('span', { class: 'err', id: 'err-calibration.prisms' }),
    h('button', { type: 'button', class: 'btn', onclick: () => {
      let n = c.prisms.length + 1;
      while (c.prisms.some((x) => x.name === `P${n}`)) n++;
      c.prisms.push({ name: `P${n}`, xyz_m: [NaN, NaN, NaN] });
      projectChanged(true);
    } }, t('project.addPrism')));

  const tsBox = h('fieldset', {}, h('legend', {}, t('project.ts')),
    h('div', { class: 'radios', role: 'radiogroup' },
      h('label', { class: 'radio' }, h('input', { type: 'radio', name: 'tsmode', value: 'iso', checked: !polar, onchange: () => { p.total_station = { sigma_mm: 1 }; projectChanged(true); } }), t('project.isotropic')),
      h('label', { class: 'radio' }, h('input', { type: 'radio', name: 'tsmode', value: 'polar', checked: polar, onchange: () => { p.total_station = { ...DEFAULT_POLAR, station_m: [...DEFAULT_POLAR.station_m] as Vec3 }; projectChanged(true); } }), t('project.polar'))),
    polar
      ? h('div', {}, vecInputs('total_station.station_m', t('project.station'), ts.station_m),
          h('div', { class: 'grid4' },
            numInput('total_station.sigma_hz_arcsec', t('project.sigma_hz'), ts.sigma_hz_arcsec, (v) => (ts.sigma_hz_arcsec = v)),
            numInput('total_station.sigma_v_arcsec', t('project.sigma_v'), ts.sigma_v_arcsec, (v) => (ts.sigma_v_arcsec = v)),
            numInput('total_station.sigma_d_mm', t('project.sigma_d'), ts.sigma_d_mm, (v) => (ts.sigma_d_mm = v)),
            numInput('total_station.sigma_d_ppm', t('project.sigma_ppm'), ts.sigma_d_ppm, (v) => (ts.sigma_d_ppm = v))))
      : numInput('total_station.sigma_mm', t('project.sigma_mm'), ts.sigma_mm, (v) => ((ts as { sigma_mm: number }).sigma_mm = v)));

  const inc = p.inclinometer;
  const robust = h('fieldset', {}, h('legend', {}, t('project.robust')),
    h('div', { class: 'btnrow' },
      h('button', { type: 'button', class: 'btn', onclick: () => { p.inclinometer = { ...PAPER_INCLINOMETER }; p.outliers = { ...PAPER_OUTLIERS }; projectChanged(true); } }, t('project.paperValues')),
      h('button', { type: 'button', class: 'btn secondary', onclick: () => { p.inclinometer = { ...DEFAULT_INCLINOMETER }; p.outliers = { ...DEFAULT_OUTLIERS }; projectChanged(true); } }, t('project.defaults'))),
    h('div', { class: 'grid4' },
      numInput('inclinometer.k0', t('project.k0'), inc.k0, (v) => (inc.k0 = v), t('project.help.k0')),
      numInput('inclinometer.k1', t('project.k1'), inc.k1, (v) => (inc.k1 = v), t('project.help.k1')),
      select('inclinometer.start', t('project.start'), inc.start, [['median', t('project.start.median')], ['mean', t('project.start.mean')]], (v) => (inc.start = v)),
      select('inclinometer.covariance', t('project.covariance'), inc.covariance, [['m-sandwich', t('project.cov.m')], ['paper', t('project.cov.paper')]], (v) => (inc.covariance = v)),
      numInput('inclinometer.min_samples', t('project.minSamples'), inc.min_samples, (v) => (inc.min_samples = v)),
      numInput('cycles.max_gap_s', t('project.maxGap'), p.cycles.max_gap_s, (v) => (p.cycles.max_gap_s = v)),
      numInput('cycles.margin_s', t('project.margin'), p.cycles.margin_s, (v) => (p.cycles.margin_s = v)),
      numInput('outliers.alpha', t('project.alpha'), p.outliers.alpha, (v) => (p.outliers.alpha = v), t('project.help.alpha')),
      numInput('design_axis.tolerance_mm', t('project.tolerance'), p.design_axis?.tolerance_mm ?? DEFAULT_TOLERANCE_MM,
        (v) => (p.design_axis = { ...(p.design_axis ?? {}), tolerance_mm: v }), t('project.help.tolerance')),
      select('model', t('project.model'), p.model, [[2, t('project.model2')], [1, t('project.model1')]], (v) => (p.model = v))),
    h('label', { class: 'check' }, h('input', { type: 'checkbox', id: 'outliers.exclude', checked: p.outliers.exclude, onchange: (e: Event) => { p.outliers.exclude = (e.target as HTMLInputElement).checked; projectChanged(); } }), t('project.exclude')));

  clear(panels.project,
    h('div', { class: 'cols' },
      h('div', { class: 'col' },
        h('div', { class: 'card' },
          h('h2', {}, t('project.import')),
          h('div', { class: 'filepick' }, h('label', { for: 'project-file', class: 'btn' }, t('project.file')), fileInput),
          S.importMsg ? h('p', { class: S.importErr ? 'note error' : 'note ok' }, S.importMsg) : null,
          h('div', { class: 'btnrow' }, h('button', { type: 'button', class: 'btn secondary', onclick: () => void useExample(true) }, t('action.loadExample')))),
        h('div', { class: 'card' },
          h('div', { class: 'field wide' }, h('label', { for: 'name' }, t('project.name')),
            h('input', { id: 'name', type: 'text', value: p.name ?? '', oninput: (e: Event) => { p.name = (e.target as HTMLInputElement).value; projectChanged(); } })),
          h('h2', {}, t('project.calibration')),
          vecInputs('calibration.tail_m', t('project.tail'), c.tail_m),
          vecInputs('calibration.head_m', t('project.head'), c.head_m),
          prisms,
          h('fieldset', { class: 'vec' }, h('legend', {}, t('project.inclCal')),
            numInput('calibration.omega_p_deg', t('project.omega_p'), c.omega_p_deg, (v) => (c.omega_p_deg = v)),
            numInput('calibration.omega_s_deg', t('project.omega_s'), c.omega_s_deg, (v) => (c.omega_s_deg = v)),
            numInput('calibration.theta_deg', t('project.theta'), c.theta_deg, (v) => (c.theta_deg = v))))),
      h('div', { class: 'col' },
        validationBox,
        derivedBox,
        h('div', { class: 'card' }, tsBox, robust))));
  updateValidation();
}

// ---------------------------------------------------------------- logs

let progressEl: HTMLProgressElement | null = null;
let progressText: HTMLElement | null = null;

function fileZone(id: string, label: string, current: File | null, set: (f: File) => void, accept = '.csv,.txt,text/csv,text/plain') {
  const input = h('input', { type: 'file', id, class: 'file', accept,
    onchange: (e: Event) => {
      const f = (e.target as HTMLInputElement).files?.[0];
      if (f) set(f);
    } });
  const zone = h('div', { class: 'drop' },
    h('label', { for: id, class: 'btn' }, label),
    input,
    current ? h('span', { class: 'fname' }, h('span', { translate: 'no' }, current.name), ` (${(current.size / 1024).toFixed(1)} KiB)`) : h('span', { class: 'fname' }, t('logs.none')),
    h('span', { class: 'hint' }, t('logs.drop')));
  zone.addEventListener('dragover', (e) => { e.preventDefault(); zone.classList.add('over'); });
  zone.addEventListener('dragleave', () => zone.classList.remove('over'));
  zone.addEventListener('drop', (e) => {
    e.preventDefault();
    zone.classList.remove('over');
    const f = e.dataTransfer?.files?.[0];
    if (f) set(f);
  });
  return zone;
}

function setLog(which: 'ts' | 'incl' | 'axis', f: File | null) {
  if (engine.busy) {
    engine.cancel();
    S.running = false;
    announce(t('logs.cancelled'));
  }
  dropUndo();
  const r = afterLogChoice({ ts: S.ts, incl: S.incl, axis: S.axis }, which, f);
  S.ts = r.inputs.ts;
  S.incl = r.inputs.incl;
  S.axis = r.inputs.axis;
  void store.set(which, f);
  if (r.droppedAxis) {
    void store.set('axis', null);
    announce(t('example.droppedAxis'));
  }
  // the file input that was used keeps the focus (or, after "Remove design axis", the axis input)
  keepFocus(renderLogs, which === 'axis' && !f ? 'axis-file' : undefined);
}

function renderLogs() {
  progressEl = h('progress', { max: 1, value: 0, 'aria-label': t('logs.solve') });
  progressText = h('span', { class: 'ptext' });
  const running = S.running;
  const summary = S.stderr ? renderSummary(S.stderr) : null;
  clear(panels.logs,
    h('div', { class: 'card' },
      h('div', { class: 'drops' },
        fileZone('ts-file', t('logs.ts'), S.ts, (f) => setLog('ts', f)),
        fileZone('incl-file', t('logs.incl'), S.incl, (f) => setLog('incl', f))),
      h('div', { class: 'drops axis' },
        fileZone('axis-file', t('logs.axis'), S.axis, (f) => setLog('axis', f), '.xml,.csv,.txt,application/xml,text/xml,text/csv'),
        S.axis ? h('div', { class: 'btnrow' }, h('button', { type: 'button', class: 'btn secondary', onclick: () => setLog('axis', null) }, t('logs.axisRemove'))) : h('p', { class: 'muted' }, t('logs.axisHint'))),
      h('div', { class: 'btnrow' },
        h('button', { type: 'button', class: 'btn primary', id: 'solve', onclick: () => void solve() }, t('logs.solve')),
        running ? h('button', { type: 'button', class: 'btn danger', onclick: cancelRun }, t('logs.cancel')) : null),
      h('div', { class: 'progress', hidden: !running }, progressEl, progressText),
      engine.mode === 'main-thread' ? h('p', { class: 'muted', title: engine.fallbackReason }, t('logs.engineMain'), h('span', { class: 'why' }, ` (${engine.fallbackReason})`)) : null),
    summary);
}

function renderSummary(s: StderrSummary) {
  const counts = statusCounts(S.rows);
  const byReason = rejectedByReason(s.rejected);
  return h('div', { class: 'card' },
    h('h2', {}, t('logs.summary')),
    h('div', { class: 'scroll' }, h('table', { class: 'mini', 'aria-label': t('logs.summary') },
      h('thead', {}, h('tr', {}, ...(['logs.file', 'logs.read', 'logs.accepted', 'logs.rejected', 'logs.outside'] as Key[]).map((k, i) => h('th', { scope: 'col', class: i ? 'num' : null }, t(k))))),
      h('tbody', {}, ...s.files.map((f) => h('tr', {}, h('th', { scope: 'row', translate: 'no' }, f.path), h('td', { class: 'num' }, String(f.read)), h('td', { class: 'num' }, String(f.accepted)), h('td', { class: 'num' }, String(f.rejected)), h('td', { class: 'num' }, f.outside === null ? '—' : String(f.outside))))))),
    h('h3', {}, t('logs.cycles')),
    h('p', { class: 'chips' }, h('strong', {}, String(S.rows.length)), ' ',
      ...(['ok', 'prisms-only', 'prism-excluded', 'error'] as const).map((k) => h('span', { class: `chip ${k}` }, `${t(`status.${k}` as Key)}: ${counts[k]}`))),
    s.cycleErrors.length ? h('div', {}, h('h3', {}, t('logs.cycleErrors')), h('ul', {}, ...s.cycleErrors.map((c) => h('li', {}, t('err.cycle', { c: c.cycle, reason: coreText(c.reason) }))))) : null,
    h('h3', {}, t('logs.byReason')),
    byReason.length === 0 ? h('p', { class: 'muted' }, t('logs.noRejected')) :
      h('div', { class: 'scroll' }, h('table', { class: 'mini', 'aria-label': t('logs.byReason') },
        h('thead', {}, h('tr', {}, ...(['logs.file', 'logs.column', 'logs.reason', 'logs.count'] as Key[]).map((k) => h('th', { scope: 'col', class: k === 'logs.count' ? 'num' : null }, t(k))))),
        h('tbody', {}, ...byReason.map((r) => h('tr', {}, h('td', { translate: 'no' }, r.path), h('td', { translate: 'no' }, r.column), h('td', {}, coreText(r.kind)), h('td', { class: 'num' }, String(r.count))))))),
    s.rejected.length ? h('div', {}, h('h3', {}, t('logs.rejectedRows')),
      h('div', { class: 'scroll' }, h('table', { class: 'mini', 'aria-label': t('logs.rejectedRows') },
        h('thead', {}, h('tr', {}, ...(['logs.file', 'logs.line', 'logs.column', 'logs.reason'] as Key[]).map((k) => h('th', { scope: 'col', class: k === 'logs.line' ? 'num' : null }, t(k))))),
        h('tbody', {}, ...s.rejected.map((r) => h('tr', { class: 'rejected' }, h('td', { translate: 'no' }, r.path), h('td', { class: 'num' }, String(r.line)), h('td', { translate: 'no' }, r.column), h('td', {}, coreText(r.reason)))))))) : null,
    s.other.length ? h('pre', { class: 'other' }, s.other.map((l) => coreText(l)).join('\n')) : null);
}

function showProgress(p: Progress) {
  if (!progressEl || !progressText) return;
  const frac = p.totalBytes > 0 ? p.bytes / p.totalBytes : 0;
  if (p.phase === 'solve') {
    progressEl.removeAttribute('value');
    progressText.textContent = t('logs.solving');
  } else {
    progressEl.value = frac;
    progressText.textContent = t('logs.reading', {
      phase: t(`logs.phase.${p.phase}` as Key), pct: (frac * 100).toFixed(0),
      rows: Math.round(p.rowsPerSec).toLocaleString('en-US'), mb: p.mbPerSec.toFixed(1),
    }) + (p.cycleCount ? ' — ' + t('logs.cyclesProgress', { n: p.cyclesSolved ?? 0, m: p.cycleCount }) : '');
  }
}

async function solve(opts: { quiet?: boolean; showResults?: boolean; example?: boolean } = {}) {
  const issues = validateProject(S.project);
  if (issues.length) {
    S.showAllErrors = true;
    announce(t('logs.needProject'), 'error');
    selectTab('project');
    renderProject();
    return;
  }
  if (!S.ts || !S.incl) {
    announce(t('logs.needFiles'), 'error');
    return;
  }
  if (!opts.example) dropUndo();
  const example = isExampleFile(S.ts) || isExampleFile(S.incl);
  const id = ++S.runId;
  S.running = true;
  keepFocus(renderLogs);
  const hideNote = panels.logs.querySelector<HTMLElement>('.progress');
  if (hideNote) hideNote.hidden = false;
  try {
    const out = await engine.run(
      { projectJson: serializeProject(S.project), ts: S.ts, tsName: S.ts.name, incl: S.incl, inclName: S.incl.name, axis: S.axis, axisName: S.axis?.name },
      (p) => { if (id === S.runId) showProgress(p); },
    );
    if (id !== S.runId) return;
    setOutput(out, example);
    const saved: Saved = { output: storedOf(out), tsName: S.ts.name, inclName: S.incl.name, example };
    S.running = false;
    if (!opts.example || !S.undo) announce(opts.quiet ? t('example.loaded') : t('logs.done', { n: out.cyclesSolved, s: (out.elapsedMs / 1000).toFixed(2) }));
    keepFocus(renderLogs);
    renderHeader();
    await nextTask();
    if (id !== S.runId) return;
    renderResults();
    await nextTask();
    if (id !== S.runId) return;
    renderExport();
    lastSaved = saved;
    void store.set('results', saved);
    if (opts.showResults) selectTab('results');
    markFirstResult();
  } catch (e) {
    if (id !== S.runId) return;
    S.running = false;
    if (e instanceof CancelledError) announce(t('logs.cancelled'));
    else {
      // a failed run leaves no results of an earlier run on screen under the new inputs
      const msg = coreText((e as Error).message);
      clearResults(msg);
      announce(t('logs.failedCleared', { msg }), 'error');
    }
    keepFocus(renderLogs);
  }
}

/** Removes the shown and stored results (a failed run, or the example's results under the
 * user's project); `failed` says why on the Results tab. */
function clearResults(failed: string | null = null) {
  setOutput(null);
  S.failed = failed;
  lastSaved = null;
  void store.set('results', null);
  renderResults();
  renderExport();
  renderHeader();
}

/** the header's project name and the example badge (without redrawing the page) */
function renderHeader() {
  const sub = app.querySelector('.brand .sub');
  if (sub) sub.textContent = S.project.name || t('app.subtitle');
  const brand = app.querySelector('.brand h1');
  brand?.querySelector('.badge.example')?.remove();
  if (S.outExample && brand) brand.append(' ', h('span', { class: 'badge example' }, t('example.badge')));
}

/** lets the event loop run between the steps of showing a long run */
const nextTask = () => new Promise<void>((r) => setTimeout(r, 0));

let firstResultMarked = false;
/** performance.mark('shieldpose:first-result') once, when a results table is first in the DOM
 * (measured by the e2e tests; docs/performance.md) */
function markFirstResult() {
  if (firstResultMarked || !S.rows.length) return;
  firstResultMarked = true;
  try { performance.mark('shieldpose:first-result'); } catch { /* no User Timing */ }
}

function cancelRun() {
  S.runId++;
  engine.cancel();
  S.running = false;
  announce(t('logs.cancelled'));
  renderLogs();
}

// ---------------------------------------------------------------- results

const COLS: { key: SortKey | null; label: Key; cls?: string }[] = [
  { key: 'cycle', label: 'results.cycle' },
  { key: 'time', label: 'results.time', cls: 'c-time' },
  { key: 'status', label: 'results.status' },
  { key: 'pitch', label: 'results.pitch', cls: 'num' },
  { key: 'roll', label: 'results.roll', cls: 'num' },
  { key: 'yaw', label: 'results.yaw', cls: 'num' },
  { key: 'sigma0', label: 'results.sigma0', cls: 'num' },
  { key: 'flagged', label: 'results.flagged', cls: 'num' },
  { key: 'tail', label: 'results.tail', cls: 'num' },
  { key: 'head', label: 'results.head', cls: 'num' },
  { key: 'sdTail', label: 'results.sdTail', cls: 'num' },
  { key: 'sdHead', label: 'results.sdHead', cls: 'num' },
  { key: 'prisms', label: 'results.prisms', cls: 'num' },
  { key: null, label: 'results.incl', cls: 'num' },
];

let plotBox: HTMLElement | null = null;

/** the column header of the time: the log's zone, when all ISO times share one */
function timeLabel(): string {
  const z = runZone(S.rows.map((r) => r.time));
  return z && !z.mixed ? t('results.timeZone', { zone: z.zone }) : t('results.time');
}

function sortHeader(c: (typeof COLS)[number]) {
  const label = c.key === 'time' ? timeLabel() : t(c.label);
  if (!c.key) return h('th', { scope: 'col', class: c.cls }, label);
  const on = S.sort.key === c.key;
  return h('th', { scope: 'col', class: c.cls, 'aria-sort': on ? (S.sort.dir === 'asc' ? 'ascending' : 'descending') : 'none' },
    h('button', { type: 'button', class: 'sort', id: `sort-${c.key}`, onclick: () => { S.sort = toggleSort(S.sort, c.key!); S.page = 0; keepFocus(rerenderTable); } },
      label, h('span', { class: 'arrow', 'aria-hidden': 'true' }, on ? (S.sort.dir === 'asc' ? '▲' : '▼') : '↕')));
}

function axisCells(r: CycleRow) {
  const n = (k: string, d: number) => {
    const v = r.raw[k];
    return v === undefined || v === '' ? '' : Number(v).toFixed(d);
  };
  const pair = (a: string, b: string) => h('span', { class: 'stack' }, h('span', {}, n(a, 1)), h('span', {}, n(b, 1)));
  return [
    h('td', { class: 'num' }, h('span', { class: 'stack' }, h('span', {}, n('chainage_tail_m', 3)), h('span', {}, n('chainage_head_m', 3)))),
    h('td', { class: 'num' }, pair('hdev_tail_mm', 'vdev_tail_mm')),
    h('td', { class: 'num' }, pair('hdev_head_mm', 'vdev_head_mm')),
    h('td', { class: 'num' }, r.raw.alarm === '1' ? h('span', { class: 'chip error' }, t('results.alarmOn')) : r.raw.alarm === '0' ? '0' : ''),
  ];
}

function chip(kind: string, status: string) {
  const text = kind === 'error' ? coreText(status) : t(`status.${kind}` as Key);
  return h('span', { class: `chip ${kind}`, title: text }, text);
}

const stack = (v: [number, number, number] | null, d: number) => (v ? h('span', { class: 'stack' }, ...v.map((x) => h('span', {}, fmt(x, d)))) : '');

/** the table's time: ISO-like in the log's zone (the zone in the header; after the time when
 * the run mixes zones) */
function cellTime(s: string, mixed: boolean) {
  return displayTime(s, mixed);
}

/** Tables longer than this are shown a page at a time. */
const PAGE_ABOVE = 2000;
const PAGE_ROWS = 250;
let shownRows: CycleRow[] = [];

function cycleRow(r: CycleRow, axis: boolean, mixed: boolean, stop: boolean) {
  // one tab stop for the whole table (roving tabindex): the arrow keys move between the cycles
  return h('tr', { class: `${r.kind}${r.cycle === S.selected ? ' selected' : ''}`, 'data-cycle': r.cycle },
    h('td', {}, h('button', { type: 'button', class: 'cyc', tabindex: stop ? 0 : -1, 'aria-pressed': String(r.cycle === S.selected), onclick: () => selectCycle(r.cycle) }, r.cycle)),
    h('td', { title: r.time, class: 'c-time' }, cellTime(r.time, mixed)),
    h('td', {}, chip(r.kind, r.status), r.excluded ? h('span', { class: 'excl' }, ` −${r.excluded}`) : null),
    h('td', { class: 'num' }, fmt(r.pitch, 5)),
    h('td', { class: 'num' }, fmt(r.roll, 5)),
    h('td', { class: 'num' }, fmt(r.yaw, 5)),
    h('td', { class: 'num' }, fmt(r.sigma0, 3)),
    h('td', { class: `num${(r.flagged ?? 0) > 0 ? ' hot' : ''}` }, r.flagged === null ? '' : String(r.flagged)),
    ...(axis ? axisCells(r) : []),
    h('td', { class: 'num' }, stack(r.tail, 4)),
    h('td', { class: 'num' }, stack(r.head, 4)),
    h('td', { class: 'num' }, stack(r.sdTail, 2)),
    h('td', { class: 'num' }, stack(r.sdHead, 2)),
    h('td', { class: 'num' }, r.prisms === null ? '' : String(r.prisms)),
    h('td', { class: 'num' }, r.inclSamples === null ? '' : String(r.inclSamples) + (r.inclRejected !== null ? ` (−${r.inclRejected})` : '')));
}

/** The results table card (sorted, filtered, and paged when long). */
/** Arrow keys, Home/End and Page Up/Down move the focus between the cycle buttons of the table. */
function tableKeys(e: KeyboardEvent) {
  const btn = (e.target as HTMLElement).closest?.('button.cyc') as HTMLButtonElement | null;
  if (!btn) return;
  const all = [...panels.results.querySelectorAll<HTMLButtonElement>('table.results tbody button.cyc')];
  const i = all.indexOf(btn);
  let j = -1;
  if (e.key === 'ArrowDown') j = i + 1;
  else if (e.key === 'ArrowUp') j = i - 1;
  else if (e.key === 'Home') j = 0;
  else if (e.key === 'End') j = all.length - 1;
  else if (e.key === 'PageDown') j = i + 10;
  else if (e.key === 'PageUp') j = i - 10;
  else return;
  e.preventDefault();
  j = Math.max(0, Math.min(all.length - 1, j));
  for (const b of all) b.tabIndex = -1;
  all[j].tabIndex = 0;
  all[j].focus();
  all[j].scrollIntoView({ block: 'nearest' });
}

function renderTableCard() {
  const shown = sortCycles(filterRows(S.rows, S.filter), S.sort);
  shownRows = shown;
  const paged = shown.length > PAGE_ABOVE;
  if (!paged || S.page >= shown.length || S.page < 0) S.page = 0;
  const from = paged ? S.page : 0;
  const to = paged ? Math.min(shown.length, from + PAGE_ROWS) : shown.length;
  const axis = S.rows.some((r) => 'alarm' in r.raw);
  const axisHead = axis ? (['results.chainage', 'results.devTail', 'results.devHead', 'results.alarm'] as Key[]).map((k) => h('th', { scope: 'col', class: 'num' }, t(k))) : [];
  const head = h('tr', {}, ...COLS.slice(0, 8).map(sortHeader), ...axisHead, ...COLS.slice(8).map(sortHeader));
  const body = h('tbody', { onkeydown: tableKeys as EventListener });
  const mixed = runZone(S.rows.map((r) => r.time))?.mixed ?? false;
  const stopAt = shown.slice(from, to).some((r) => r.cycle === S.selected) ? S.selected : shown[from]?.cycle;
  for (let i = from; i < to; i++) body.append(cycleRow(shown[i], axis, mixed, shown[i].cycle === stopAt));
  const goPage = (p: number) => {
    S.page = Math.max(0, Math.min(p, Math.floor((shown.length - 1) / PAGE_ROWS) * PAGE_ROWS));
    rerenderTable();
    panels.results.querySelector<HTMLElement>('.tablewrap')?.scrollTo({ top: 0 });
  };
  const pager = () => h('nav', { class: 'pager btnrow', 'aria-label': t('results.pages') },
    h('button', { type: 'button', class: 'btn secondary', disabled: from === 0, onclick: () => goPage(0) }, t('results.pageFirst')),
    h('button', { type: 'button', class: 'btn secondary', disabled: from === 0, onclick: () => goPage(from - PAGE_ROWS) }, t('results.pagePrev')),
    h('span', { class: 'muted', 'aria-live': 'polite' }, t('results.rowsOf', { a: from + 1, b: to, n: shown.length })),
    h('button', { type: 'button', class: 'btn secondary', disabled: to >= shown.length, onclick: () => goPage(from + PAGE_ROWS) }, t('results.pageNext')),
    h('button', { type: 'button', class: 'btn secondary', disabled: to >= shown.length, onclick: () => goPage(shown.length) }, t('results.pageLast')));
  return h('div', { class: 'card table-card' },
    h('div', { class: 'toolbar' },
      filterSelect(),
      h('span', { class: 'muted' }, t('results.shown', { n: shown.length, m: S.rows.length }))),
    paged ? pager() : null,
    h('div', { class: 'scroll tablewrap' }, h('table', { class: 'results', 'aria-label': t('results.table'), 'aria-describedby': 'table-nav' }, h('thead', {}, head), body)),
    h('p', { class: 'sr-only', id: 'table-nav' }, t('results.cycleNav')),
    paged ? pager() : null);
}

function filterSelect() {
  const sel = h('select', { id: 'filter', onchange: (e: Event) => { S.filter = (e.target as HTMLSelectElement).value as FilterMode; S.page = 0; saveUi(); keepFocus(rerenderTable); } },
    ...(['all', 'problem', 'alarm'] as const).map((k) => h('option', { value: k }, t(`results.filter.${k}` as Key))));
  sel.value = S.filter;
  return h('div', { class: 'field inline' }, h('label', { for: 'filter' }, t('results.filter')), sel);
}

/** only the table (sorting, filtering, paging): the plots stay */
function rerenderTable() {
  const card = panels.results.querySelector('.table-card');
  if (card) card.replaceWith(renderTableCard());
  else renderResults();
}

function renderResults() {
  if (!S.out) {
    clear(panels.results, S.failed ? h('p', { class: 'card note error' }, t('results.failed', { msg: S.failed })) : h('p', { class: 'card muted' }, t('results.none')));
    return;
  }
  plotBox = h('div', { class: 'plots' });
  clear(panels.results,
    S.outExample ? h('p', { class: 'note example' }, h('span', { class: 'badge example' }, t('example.badge')), ' ', t('example.note')) : null,
    h('div', { class: 'guide-slot' }, renderGuidanceBox()),
    renderTableCard(),
    h('div', { class: 'residual-slot' }, renderResidualBox()),
    h('div', { class: 'card' }, plotBox));
  if (S.tab === 'results') renderPlots();
}

function selectCycle(c: string, focus = true, follow = c === latestCycle(S.rows)?.cycle) {
  S.selected = c;
  S.follow = follow;
  saveUi();
  // a long table shows the page of the selected cycle
  if (shownRows.length > PAGE_ABOVE && !panels.results.querySelector(`table.results tr[data-cycle="${CSS.escape(c)}"]`)) {
    const i = shownRows.findIndex((r) => r.cycle === c);
    if (i >= 0) {
      S.page = Math.floor(i / PAGE_ROWS) * PAGE_ROWS;
      rerenderTable();
    }
  }
  // update in place: the table keeps its scroll position and the plots are not rebuilt
  for (const tr of panels.results.querySelectorAll<HTMLTableRowElement>('table.results tbody tr')) {
    const on = tr.dataset.cycle === c;
    tr.classList.toggle('selected', on);
    tr.querySelector('button.cyc')?.setAttribute('aria-pressed', String(on));
  }
  panels.results.querySelector('.residual-slot')?.replaceChildren(renderResidualBox());
  panels.results.querySelector('.guide-slot')?.replaceChildren(renderGuidanceBox());
  setSelected(S.rows.find((r) => r.cycle === c)?.t ?? null, c);
  const btn = panels.results.querySelector<HTMLButtonElement>(`tr[data-cycle="${CSS.escape(c)}"] button.cyc`);
  if (btn) {
    for (const b of panels.results.querySelectorAll<HTMLButtonElement>('table.results tbody button.cyc')) b.tabIndex = -1;
    btn.tabIndex = 0;
  }
  if (focus) btn?.focus();
  else if (btn) {
    // bring the row into view inside the table's own scroller only (the page stays put)
    const wrap = panels.results.querySelector<HTMLElement>('.tablewrap');
    if (wrap) {
      const r = btn.getBoundingClientRect(), w = wrap.getBoundingClientRect();
      if (r.top < w.top + 48 || r.bottom > w.bottom) wrap.scrollTop += r.top - w.top - w.height / 2;
    }
  }
}

/** one cycle's residuals and samples: held for small runs, else fetched from the worker */
function cycleDetail(c: string): CycleDetail | Promise<CycleDetail | null> | null {
  const out = S.out;
  if (!out) return null;
  const d = out.details.get(c);
  if (d) return d;
  return engine.detail(out.key, c, out.files).then((x) => {
    if (x && S.out === out) {
      // a few recent cycles stay (a long run's details are not all kept here)
      if (out.details.size >= 64 && out.rows.length > 2000) out.details.delete(out.details.keys().next().value!);
      out.details.set(c, x);
    }
    return x;
  });
}

function renderResidualBox() {
  const c = S.selected;
  if (!c) return h('div', { class: 'card muted' }, t('results.selectCycle'));
  const d = cycleDetail(c);
  if (d instanceof Promise) {
    const out = S.out;
    const wait = h('div', { class: 'card residuals', 'aria-busy': 'true' }, h('h2', {}, t('results.residuals', { c })));
    d.then((x) => {
      if (S.out !== out || S.selected !== c || !wait.isConnected) return;
      wait.replaceWith(residualCard(c, x));
    }, () => { /* the worker was replaced (a new run): the next selection asks again */ });
    return wait;
  }
  return residualCard(c, d);
}

/** an observation of the residuals CSV: the inclinometer's in words, a prism's as name.axis
 * (the name is data, not translated) */
function obsText(o: string) {
  const m = /^incl\.(pitch|roll)$/.exec(o);
  if (m) return t(m[1] === 'pitch' ? 'obs.inclPitch' : 'obs.inclRoll');
  return h('span', { translate: 'no' }, o);
}

function residualCard(c: string, d: CycleDetail | null) {
  const rows = d?.residuals ?? [];
  const box = h('div', { class: 'card residuals' }, h('h2', {}, t('results.residuals', { c })));
  if (!rows.length) box.append(h('p', { class: 'muted' }, t('results.noResiduals')));
  else box.append(h('div', { class: 'scroll' }, h('table', { class: 'mini', 'aria-label': t('results.residualsTable') },
    h('thead', {}, h('tr', {}, ...(['results.observation', 'results.unit', 'results.residual', 'results.w', 'results.redundancy', 'results.flagged'] as Key[]).map((k, i) => h('th', { scope: 'col', class: i >= 2 && i <= 4 ? 'num' : null }, t(k))))),
    h('tbody', {}, ...rows.map((r) => h('tr', { class: r.flagged ? 'flagged' : '' },
      h('th', { scope: 'row' }, obsText(r.observation)), h('td', {}, r.unit === 'deg' ? '°' : r.unit),
      h('td', { class: 'num' }, fmt(r.residual, r.unit === 'deg' ? 8 : 3)),
      h('td', { class: 'num' }, fmt(r.w, 3)),
      h('td', { class: 'num' }, fmt(r.redundancy, 4)),
      h('td', {}, r.excluded ? h('span', { class: 'chip error' }, t('results.excludedObs')) : r.flagged ? h('span', { class: 'chip prism-excluded' }, t('results.flaggedObs')) : '')))))));
  const info = report()?.byCycle.get(c);
  if (info?.robust) box.append(renderCloud(c, { ...info.robust, samples: d?.samples ?? null, weights: d?.weights ?? null }));
  else if (info && info.status !== 'prisms-only' && !info.status.startsWith('error')) box.append(renderCloud(c, null));
  return box;
}

function report(): Report | null {
  return S.report;
}

/** The alarm tolerance of the run (the core's report), null when no design axis was used. */
function tolerance(rep: Report | null): number | null {
  if (!rep) return null;
  if (rep.axis) return rep.axis.tolerance_mm;
  // an older core without the design_axis summary: the cycles still tell
  return rep.cycles.some((c) => c.axis) ? S.project.design_axis?.tolerance_mm ?? DEFAULT_TOLERANCE_MM : null;
}

function renderGuidanceBox() {
  const rep = report();
  const info = S.selected ? rep?.byCycle.get(S.selected) ?? null : null;
  const card = renderGuidance(info, tolerance(rep));
  card.querySelector('.guide-head')?.after(guideBar());
  return card;
}

/** The guidance's time line: the selected cycle's time, the "Latest" button and the age of the
 * last cycle (in the log's zone, against the device clock). */
function guideBar() {
  const last = latestCycle(S.rows);
  const sel = S.rows.find((r) => r.cycle === S.selected) ?? null;
  const when = (r: CycleRow) => {
    const p = parseLogTime(r.time);
    return p && r.t !== null ? formatInstant(r.t, p.offsetMin) : r.time;
  };
  const a = age(last?.t ?? null, Date.now() / 1000);
  const ageText = !a ? t('age.future') : a.d + a.h + a.m === 0 ? t('age.now')
    : t('age.ago', { d: [a.d ? t('age.d', { n: a.d }) : '', a.h ? t('age.h', { n: a.h }) : '', a.d ? '' : t('age.m', { n: a.m })].filter(Boolean).join(' ') });
  const onLatest = !!last && S.selected === last.cycle;
  return h('div', { class: 'guide-bar' },
    h('button', { type: 'button', class: `btn ${onLatest ? 'secondary' : 'primary'}`, id: 'latest', 'aria-pressed': String(S.follow && onLatest), title: t('guide.latestLabel'),
      onclick: () => { if (last) selectCycle(last.cycle, false, true); document.getElementById('latest')?.focus(); } }, t('guide.latest')),
    h('div', { class: 'guide-times' },
      sel ? h('span', { class: 'sel-time' }, t('guide.time', { time: when(sel) })) : null,
      last && last.t !== null && parseLogTime(last.time) ? h('span', { class: 'muted last-cycle' }, t('guide.lastCycle', { c: last.cycle, time: when(last), age: ageText })) : null,
      h('span', { class: 'muted' }, S.follow && onLatest ? t('guide.following') : t('guide.notFollowing'))));
}

function axisPlots(): AxisPlots | null {
  const rep = report();
  const tol = tolerance(rep);
  if (!rep || tol === null) return null;
  return {
    cycles: rep.cycles.flatMap((c) => (c.axis ? [c.axis] : [])),
    tolerance_mm: tol,
    labels: {
      h: t('results.plotDevH'), v: t('results.plotDevV'), legend: t('results.devLegend', { tol: String(tol) }),
      summary: (w, n, a) => t('results.devSummary', { w: t(w === 'h' ? 'results.devSummaryH' : 'results.devSummaryV'), n, tol: String(tol), a: a.length ? a.join(', ') : t('results.devNone') }),
    },
  };
}

/** Every text of the plots in the UI language, and the log's zone for the time axis. */
function plotText(): PlotText {
  const z = runZone(S.rows.map((r) => r.time));
  return {
    angles: t('results.plotAngles'), yaw: t('results.plotYaw'), pos: t('results.plotPos'),
    pitch: t('plot.pitch'), roll: t('plot.roll'), yawS: t('plot.yaw'),
    tailD: (a) => t('plot.tailD', { a }), headD: (a) => t('plot.headD', { a }), right: t('plot.right'),
    time: z ? t('plot.time', { zone: z.zone }) : t('plot.seconds'), offsetMin: z?.offsetMin ?? 0,
    chainage: t('plot.chainage'), tail: t('plot.tail'), head: t('plot.head'), mm: t('plot.mm'),
    summary: (title, n, a, b, ranges) => t('plot.summary', { title, n, a, b, ranges: ranges.map((r) => t('plot.range', r)).join('; ') }),
    canvas: (title) => t('plot.canvas', { title }),
    instant: (v) => (z ? formatInstant(v, z.offsetMin) : `${fmt(v, 1)} s`),
  };
}

let plotRaf = 0;
/** the plot container last drawn into, and at what width: a tap on the selected tab or a
 * resize of a few pixels does not rebuild the plots */
let drawnBox: HTMLElement | null = null;
function renderPlots(force = false) {
  cancelAnimationFrame(plotRaf);
  plotRaf = requestAnimationFrame(() => {
    if (!plotBox || S.tab !== 'results' || !S.rows.length) return;
    if (!force && drawnBox === plotBox && Math.abs(app.clientWidth - lastW) <= 20) return;
    drawnBox = plotBox;
    lastW = app.clientWidth;
    const sel = S.rows.find((r) => r.cycle === S.selected)?.t ?? null;
    drawPlots(plotBox, S.rows, plotText(), sel, (c) => selectCycle(c, false), axisPlots(), S.selected);
  });
}
let lastW = 0;
new ResizeObserver(() => {
  if (Math.abs(app.clientWidth - lastW) > 20) renderPlots(true);
}).observe(app);

// ---------------------------------------------------------------- export

function renderExport() {
  for (const u of urls) URL.revokeObjectURL(u);
  urls = [];
  const link = (label: Key, text: string | Blob, name: string, mime: string) => {
    const u = typeof text === 'string' ? download(text, mime) : URL.createObjectURL(text);
    urls.push(u);
    return h('a', { class: 'btn', href: u, download: name }, t(label));
  };
  const out = S.out;
  // the project's name (or paper-example) and the run's time span: shifts do not collide
  const stem = downloadStem(S.project.name, S.rows, S.outExample);
  const base = downloadStem(S.project.name, [], false);
  clear(panels.export,
    h('div', { class: 'card' },
      h('h2', {}, t('tab.export')),
      out && S.outExample ? h('p', { class: 'note example' }, h('span', { class: 'badge example' }, t('example.badge')), ' ', t('example.note')) : null,
      out
        ? h('div', { class: 'btncol' },
            link('export.results', out.files.resultsCsv, `${stem}.results.csv`, 'text/csv'),
            link('export.residuals', out.files.residualsCsv, `${stem}.residuals.csv`, 'text/csv'),
            out.files.reportHtml !== undefined
              ? link('export.report', out.files.reportHtml, `${stem}.report.html`, 'text/html')
              : link('export.report', out.files.json, `${stem}.report.json`, 'application/json'),
            out.files.reportHtml !== undefined ? link('export.json', out.files.json, `${stem}.results.json`, 'application/json') : null,
            link('export.messages', out.stderrText, `${stem}.messages.txt`, 'text/plain'))
        : h('p', { class: 'muted' }, S.failed ? t('results.failed', { msg: S.failed }) : t('export.noResults')),
      h('div', { class: 'btncol' },
        link('export.project', serializeProject(S.project), `${base}.project.json`, 'application/json'),
        location.protocol.startsWith('http') ? h('a', { class: 'btn secondary', href: './shieldpose-offline.html', download: 'shieldpose-offline.html' }, t('export.offline')) : null)),
    h('div', { class: 'card' },
      h('h2', {}, t('export.data')),
      h('p', { class: 'muted' }, t('export.storage')),
      h('button', { type: 'button', class: 'btn danger', onclick: () => void clearAll() }, t('export.clear'))));
}

async function clearAll() {
  if (!confirm(t('export.clearConfirm'))) return;
  cancelRun();
  await store.clear();
  try {
    localStorage.removeItem('shieldpose.lang');
    localStorage.removeItem('shieldpose.ui');
  } catch { /* blocked */ }
  S.project = emptyProject();
  S.ts = S.incl = S.axis = null;
  setOutput(null);
  lastSaved = null;
  S.undo = null;
  S.failed = null;
  S.touched.clear();
  S.showAllErrors = false;
  S.importMsg = '';
  render();
  announce(t('export.cleared'));
}

// ---------------------------------------------------------------- lifecycle

/** Is there anything a destructive action would lose? */
function hasWork(): boolean {
  return !!(S.out || S.ts || S.incl || S.axis || S.project.name || S.project.calibration.prisms.some((p) => p.xyz_m.some(Number.isFinite)));
}

/** "New project": a fresh form, no logs, no results, no example banner; Undo brings back what
 * was there (it is set aside in memory, and written back to IndexedDB on Undo). */
function newProject() {
  if (S.running) cancelRun();
  const snap = hasWork() ? snapshot() : null;
  S.project = emptyProject();
  S.ts = S.incl = S.axis = null;
  S.importMsg = '';
  S.failed = null;
  S.touched.clear();
  S.showAllErrors = false;
  setOutput(null);
  lastSaved = null;
  void store.set('project', serializeProject(S.project));
  void store.set('ts', null);
  void store.set('incl', null);
  void store.set('axis', null);
  void store.set('results', null);
  S.tab = 'project';
  S.message = '';
  render();
  if (snap) offerUndo(snap, t('undo.newProject'));
  else announce('');
  saveUi();
  document.getElementById('calibration.tail_m.0')?.focus();
}

async function useExample(solveNow: boolean, offer = true) {
  const snap = offer && hasWork() && !(isExampleFile(S.ts) && isExampleFile(S.incl)) ? snapshot() : null;
  const ex = await loadExample();
  S.project = parseProject(ex.project);
  S.ts = ex.ts;
  S.incl = ex.incl;
  S.axis = ex.axis;
  S.importMsg = '';
  S.failed = null;
  S.follow = true;
  S.selected = null;
  S.touched.clear();
  S.showAllErrors = true;
  void store.set('project', serializeProject(S.project));
  void store.set('ts', ex.ts);
  void store.set('incl', ex.incl);
  void store.set('axis', ex.axis);
  if (snap) {
    // the example's results replace the user's: shown only once solved, Undo brings them back
    setOutput(null);
    offerUndo(snap, t('undo.example'));
  }
  render();
  if (solveNow) await solve({ quiet: true, showResults: true, example: true });
}

async function boot() {
  let stored: string | null = null;
  let ui = readUi(null);
  try {
    stored = localStorage.getItem('shieldpose.lang');
    ui = readUi(localStorage.getItem('shieldpose.ui'));
    const th = localStorage.getItem('shieldpose.theme');
    if (th === 'light' || th === 'dark' || th === 'contrast' || th === 'auto') S.theme = th;
  } catch { /* blocked */ }
  applyTheme();
  stored ??= (await store.get<string>('lang')) ?? null;
  setLang(detectLang(stored, navigator.language));
  void engine.prepare();
  const proj = await store.get<string>('project');
  S.filter = ui.filter;
  S.follow = ui.follow;
  S.selected = ui.selected;
  if (proj === undefined) {
    S.tab = 'results';
    render();
    try {
      await useExample(true, false);
    } catch (e) {
      announce(coreText(String((e as Error).message)), 'error');
    }
  } else {
    try { S.project = parseProject(proj); } catch { S.project = emptyProject(); }
    S.ts = (await store.get<File>('ts')) ?? null;
    S.incl = (await store.get<File>('incl')) ?? null;
    S.axis = (await store.get<File>('axis')) ?? null;
    const saved = await store.get<Saved>('results');
    // the tab and the selected cycle are those of before the reload
    S.tab = ui.tab;
    if (saved?.output) {
      try {
        setOutput(await engine.load(saved.output), saved.example ?? (saved.tsName.startsWith(EXAMPLE_NAMES.ts) || saved.inclName === EXAMPLE_NAMES.incl));
        lastSaved = saved;
      } catch (e) {
        if (!(e instanceof CancelledError)) announce(coreText(String((e as Error).message)), 'error');
      }
    }
    render();
    renderHeader();
    markFirstResult();
  }
  document.body.dataset.ready = '1';
}

if (import.meta.env.MODE !== 'singlefile' && 'serviceWorker' in navigator && location.protocol.startsWith('http')) {
  window.addEventListener('load', () => {
    navigator.serviceWorker.register('./sw.js', { scope: './' }).catch(() => { /* not fatal */ });
  });
}

void boot();
