// Boot and lifecycle of the app: the page skeleton (header, tabs, status line with Undo), themes,
// Solve, New project / Load paper example with Undo, and the start (stored state or the example).
// The views are view-*.ts, the shared state app.ts.
import './style.css';
import iconUrl from '../../static/icons/icon.svg?url';
import { h, clear } from './dom';
import { t, setLang, loadLang, getLang, detectLang, failureText, type Key, type Lang } from './i18n';
import { failureOf, type Failure } from './core-error';
import { emptyProject, parseProject, serializeProject, validateProject } from './project';
import { EXAMPLE_NAMES, isExampleFile, readUi } from './state';
import { CancelledError, OldSavedRunError, loadWasmBytes } from './engine';
import { loadCore } from './core';
import { storedOf } from './results';
import { store } from './store';
import { loadExample } from './example';
import { destroyPlots } from './plot-loader';
import { type Tab, TABS, type Saved, type Snapshot, type Theme, S, engine, app, live, undoBar, setOutput, announce, saveUi, applyTheme, keepFocus, panels, tabButtons, setSubtitle, watchSystemTheme } from './app';
import { renderResults, renderPlots, forgetPlots, ensurePlots } from './view-results';

// ---------------------------------------------------------------- undo of destructive actions

/** Runs a step of showing a run, as a `shieldpose:NAME` performance measure (`make bench-web`
 * prints the long ones). */
function timed(name: string, f: () => void) {
  const t0 = performance.now();
  f();
  performance.measure(`shieldpose:${name}`, { start: t0, end: performance.now() });
}

export function snapshot(): Snapshot {
  return {
    project: serializeProject(S.project), ts: S.ts, incl: S.incl, axis: S.axis, rings: S.rings,
    out: S.out, saved: S.lastSaved, outExample: S.outExample, failed: S.failed,
  };
}

export function offerUndo(snap: Snapshot, msg: () => string) {
  S.undo = snap;
  announce(msg);
  renderUndo();
}

export function dropUndo() {
  if (!S.undo) return;
  S.undo = null;
  renderUndo();
}

export function renderUndo() {
  if (!S.undo) {
    undoBar.hidden = true;
    undoBar.replaceChildren();
    return;
  }
  undoBar.hidden = false;
  undoBar.replaceChildren(h('button', { type: 'button', class: 'btn undo', id: 'undo', 'aria-describedby': 'status-line', onclick: () => void undo() }, t('action.undo')));
}

export async function undo() {
  const u = S.undo;
  if (!u) return;
  S.undo = null;
  if (S.running) cancelRun();
  try { S.project = parseProject(u.project); } catch { S.project = emptyProject(); }
  S.ts = u.ts;
  S.incl = u.incl;
  S.axis = u.axis;
  S.rings = u.rings;
  S.failed = u.failed;
  S.showAllErrors = true;
  setOutput(u.out, u.outExample);
  S.lastSaved = u.saved;
  void store.set('project', u.project);
  void store.set('ts', u.ts);
  void store.set('incl', u.incl);
  void store.set('axis', u.axis);
  void store.set('rings', u.rings);
  void store.set('results', u.saved);
  announce(() => t('undo.restored'));
  render();
  saveUi();
  tabButtons[S.tab].focus();
}

/** A tab's view as a chunk of its own (not part of the first page load unless its tab is the
 * first screen): loaded when the tab is shown, or by a render while it is the current tab, and
 * drawn when it arrives; the tab's panel is empty until then. */
function lazyTab<M>(tab: Tab, load: () => Promise<M>, draw: (m: M) => void) {
  let view: M | null = null;
  let loading: Promise<M> | null = null;
  const ensure = (): Promise<M> => (loading ??= load().then((m) => {
    view = m;
    draw(m);
    return m;
  }, (e: unknown) => {
    // tried again the next time the tab is shown
    loading = null;
    throw e;
  }));
  return {
    /** loads the view when it is not there yet (and draws it then) */
    show() {
      if (!view) void ensure().catch(() => { /* the next showing tries again */ });
    },
    /** draws the view at once once it is there; else loads it while its tab is the current one */
    render() {
      if (view) draw(view);
      else if (S.tab === tab) void ensure().catch(() => { /* the next showing tries again */ });
    },
    /** the view's module when it is there */
    now: (): M | null => view,
    /** the view's module, loaded (and drawn) first when it is not there yet */
    loaded: ensure,
  };
}

/** The Logs tab (view-logs.ts: the file zones, Solve with its progress, the import summary). */
const logsTab = lazyTab('logs', () => import('./view-logs'), (m) => m.renderLogs());

/** Draws the Logs tab (when its chunk is there: lazyTab). */
export function renderLogs() {
  logsTab.render();
}

/** The Project tab's form (view-project.ts with its steering settings). */
const projectTab = lazyTab('project', () => import('./view-project'), (m) => m.renderProject());
/** The Export tab (view-export.ts). */
const exportTab = lazyTab('export', () => import('./view-export'), (m) => m.renderExport());

/** Draws the Project tab (when its chunk is there: lazyTab). */
export function renderProject() {
  projectTab.render();
}
/** Draws the Export tab (when its chunk is there: lazyTab). */
export function renderExport() {
  exportTab.render();
}

export function selectTab(tab: Tab, focus = false) {
  S.tab = tab;
  for (const k of TABS) {
    const on = k === tab;
    tabButtons[k].setAttribute('aria-selected', String(on));
    tabButtons[k].tabIndex = on ? 0 : -1;
    panels[k].hidden = !on;
  }
  if (focus) tabButtons[tab].focus();
  saveUi();
  // the project download is built from the project as it is now (edited, or a mapping stored)
  if (tab === 'export') renderExport();
  if (tab === 'logs') void logsTab.loaded().then((m) => m.loadLogParts()).catch(() => { /* the next showing tries again */ });
  if (tab === 'project') projectTab.show();
  if (tab === 'results') renderPlots();
  else {
    destroyPlots();
    forgetPlots();
  }
}

export function render() {
  document.documentElement.lang = getLang() === 'zh' ? 'zh-Hans' : 'en';
  document.title = `${t('app.title')} — ${t('app.subtitle')}`;
  const langSel = h('select', { id: 'lang', 'aria-label': t('lang.label'), onchange: (e: Event) => void changeLang((e.target as HTMLSelectElement).value as Lang) },
    h('option', { value: 'en' }, 'English'), h('option', { value: 'zh' }, '简体中文'));
  langSel.value = getLang();
  const themeSel = h('select', { id: 'theme', 'aria-label': t('theme.label'), onchange: (e: Event) => changeTheme((e.target as HTMLSelectElement).value as Theme) },
    ...(['auto', 'light', 'dark', 'contrast'] as const).map((k) => h('option', { value: k }, t(`theme.${k}` as Key))));
  themeSel.value = S.theme;
  const header = h('header', { class: 'top' },
    h('div', { class: 'brand' }, h('img', { src: iconUrl, alt: '', width: 36, height: 36 }),
      h('div', {}, h('h1', {}, t('app.title')), h('span', { class: 'sub', translate: S.project.name ? 'no' : null }, S.project.name || t('app.subtitle')))),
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
  live.textContent = S.message();
  renderUndo();
  renderProject();
  renderLogs();
  renderResults();
  renderExport();
  renderHeader();
  selectTab(S.tab);
}

/** Print: the results (guidance, table, plots) on paper; the print stylesheet hides the controls. */
export function printResults() {
  if (S.out && S.tab !== 'results') selectTab('results');
  // the plots (a chunk of their own, drawn once scrolled to) are drawn in the next frame: print after it
  void ensurePlots().then(() => requestAnimationFrame(() => requestAnimationFrame(() => window.print())));
}

export async function changeLang(l: Lang) {
  // Chinese texts are a chunk of their own (i18n-zh.ts); without them, English
  await loadLang(l).catch(() => { /* English texts */ });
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


export function changeTheme(th: Theme) {
  S.theme = th;
  try { localStorage.setItem('shieldpose.theme', th); } catch { /* storage blocked */ }
  applyTheme();
  renderPlots(true);
}

export async function solve(opts: { quiet?: boolean; showResults?: boolean; example?: boolean } = {}) {
  const issues = validateProject(S.project);
  if (issues.length) {
    S.showAllErrors = true;
    announce(() => t('logs.needProject'), 'error');
    selectTab('project');
    renderProject();
    return;
  }
  if (!S.ts || !S.incl) {
    announce(() => t('logs.needFiles'), 'error');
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
      { projectJson: serializeProject(S.project), ts: S.ts, tsName: S.ts.name, incl: S.incl, inclName: S.incl.name, axis: S.axis, axisName: S.axis?.name, ...(S.axis && S.rings ? { rings: S.rings, ringsName: S.rings.name } : {}), lang: getLang() },
      (p) => { if (id === S.runId) logsTab.now()?.showProgress(p); },
    );
    if (id !== S.runId) return;
    timed('setOutput', () => setOutput(out, example));
    const saved: Saved = { output: storedOf(out), tsName: S.ts.name, inclName: S.incl.name, example };
    S.running = false;
    if (!opts.example || !S.undo) announce(() => (opts.quiet ? t('example.loaded') : t('logs.done', { n: out.cyclesSolved, s: (out.elapsedMs / 1000).toFixed(2) })));
    timed('renderLogs', () => keepFocus(renderLogs));
    timed('renderHeader', renderHeader);
    await nextTask();
    if (id !== S.runId) return;
    timed('renderResults', renderResults);
    await nextTask();
    if (id !== S.runId) return;
    timed('renderExport', renderExport);
    S.lastSaved = saved;
    timed('store', () => void store.set('results', saved));
    if (opts.showResults) selectTab('results');
    markFirstResult();
  } catch (e) {
    if (id !== S.runId) return;
    S.running = false;
    if (e instanceof CancelledError) announce(() => t('logs.cancelled'));
    else {
      // a failed run leaves no results of an earlier run on screen under the new inputs
      const f = failureOf(e);
      clearResults(f);
      announce(() => t('logs.failedCleared', { msg: failureText(f) }), 'error');
    }
    keepFocus(renderLogs);
  }
}

/** Removes the shown and stored results (a failed run, or the example's results under the
 * user's project); `failed` says why on the Results tab. */
export function clearResults(failed: Failure | null = null) {
  setOutput(null);
  S.failed = failed;
  S.lastSaved = null;
  void store.set('results', null);
  renderResults();
  renderExport();
  renderHeader();
}

/** the header's project name and the example badge (without redrawing the page) */
export function renderHeader() {
  setSubtitle();
  const brand = app.querySelector('.brand h1');
  brand?.querySelector('.badge.example')?.remove();
  if (S.outExample && brand) brand.append(' ', h('span', { class: 'badge example' }, t('example.badge')));
}

/** lets the event loop run between the steps of showing a long run */
export const nextTask = () => new Promise<void>((r) => setTimeout(r, 0));

export let firstResultMarked = false;
/** performance.mark('shieldpose:first-result') once, when a results table is first in the DOM
 * (measured by the e2e tests; docs/performance.md) */
export function markFirstResult() {
  if (firstResultMarked || !S.rows.length) return;
  firstResultMarked = true;
  try { performance.mark('shieldpose:first-result'); } catch { /* no User Timing */ }
}

export function cancelRun() {
  S.runId++;
  engine.cancel();
  S.running = false;
  announce(() => t('logs.cancelled'));
  renderLogs();
}

// ---------------------------------------------------------------- lifecycle

/** Is there anything a destructive action would lose? */
export function hasWork(): boolean {
  return !!(S.out || S.ts || S.incl || S.axis || S.rings || S.project.name || S.project.calibration.prisms.some((p) => p.xyz_m.some(Number.isFinite)));
}

/** "New project": a fresh form, no logs, no results, no example banner; Undo brings back what
 * was there (it is set aside in memory, and written back to IndexedDB on Undo). */
export function newProject() {
  if (S.running) cancelRun();
  const snap = hasWork() ? snapshot() : null;
  S.project = emptyProject();
  S.ts = S.incl = S.axis = S.rings = null;
  S.importMsg = null;
  S.failed = null;
  S.touched.clear();
  S.showAllErrors = false;
  setOutput(null);
  S.lastSaved = null;
  void store.set('project', serializeProject(S.project));
  void store.set('ts', null);
  void store.set('incl', null);
  void store.set('axis', null);
  void store.set('rings', null);
  void store.set('results', null);
  S.tab = 'project';
  S.message = () => '';
  render();
  if (snap) offerUndo(snap, () => t('undo.newProject'));
  else announce('');
  saveUi();
  document.getElementById('calibration.tail_m.0')?.focus();
}

export async function useExample(solveNow: boolean, offer = true) {
  const snap = offer && hasWork() && !(isExampleFile(S.ts) && isExampleFile(S.incl)) ? snapshot() : null;
  const ex = await loadExample();
  S.project = parseProject(ex.project);
  S.ts = ex.ts;
  S.incl = ex.incl;
  S.axis = ex.axis;
  S.rings = null;
  S.importMsg = null;
  S.failed = null;
  S.follow = true;
  S.selected = null;
  S.touched.clear();
  S.showAllErrors = true;
  void store.set('project', serializeProject(S.project));
  void store.set('ts', ex.ts);
  void store.set('incl', ex.incl);
  void store.set('axis', ex.axis);
  void store.set('rings', null);
  if (snap) {
    // the example's results replace the user's: shown only once solved, Undo brings them back
    setOutput(null);
    offerUndo(snap, () => t('undo.example'));
  }
  render();
  if (solveNow) await solve({ quiet: true, showResults: true, example: true });
}

export async function boot() {
  let stored: string | null = null;
  let ui = readUi(null);
  try {
    stored = localStorage.getItem('shieldpose.lang');
    ui = readUi(localStorage.getItem('shieldpose.ui'));
    const th = localStorage.getItem('shieldpose.theme');
    if (th === 'light' || th === 'dark' || th === 'contrast' || th === 'auto') S.theme = th;
  } catch { /* blocked */ }
  applyTheme();
  watchSystemTheme(() => renderPlots(true));
  stored ??= (await store.get<string>('lang')) ?? null;
  const lang = detectLang(stored, navigator.language);
  await loadLang(lang).catch(() => { /* English texts */ });
  setLang(lang);
  void engine.prepare();
  // the project form's defaults, checks and frame, and the core's message texts
  await loadCore(loadWasmBytes);
  S.project = emptyProject();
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
      announce(() => failureText(failureOf(e)), 'error');
    }
  } else {
    try { S.project = parseProject(proj); } catch { S.project = emptyProject(); }
    S.ts = (await store.get<File>('ts')) ?? null;
    S.incl = (await store.get<File>('incl')) ?? null;
    S.axis = (await store.get<File>('axis')) ?? null;
    S.rings = (await store.get<File>('rings')) ?? null;
    const saved = await store.get<Saved>('results');
    // the tab and the selected cycle are those of before the reload
    S.tab = ui.tab;
    if (saved?.output) {
      try {
        setOutput(await engine.load(saved.output), saved.example ?? (saved.tsName.startsWith(EXAMPLE_NAMES.ts) || saved.inclName === EXAMPLE_NAMES.incl));
        S.lastSaved = saved;
      } catch (e) {
        if (e instanceof OldSavedRunError) announce(() => t('results.oldSaved'));
        else if (!(e instanceof CancelledError)) announce(() => failureText(failureOf(e)), 'error');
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
