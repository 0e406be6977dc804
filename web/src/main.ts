import './style.css';
import iconUrl from '../../static/icons/icon.svg?url';
import { h, clear, download } from './dom';
import { t, setLang, getLang, detectLang, fmt, type Key, type Lang } from './i18n';
import {
  emptyProject, parseProject, serializeProject, validateProject, deriveFrame, isPolar,
  DEFAULT_INCLINOMETER, DEFAULT_OUTLIERS, DEFAULT_POLAR, PAPER_INCLINOMETER, PAPER_OUTLIERS,
  type Project, type Issue, type Vec3,
} from './project';
import {
  parseStderr, rejectedByReason, statusCounts,
  type CycleRow, type StderrSummary,
} from './csv';
import { sortCycles, filterCycles, toggleSort, type SortKey, type SortState } from './table';
import { Engine, CancelledError } from './engine';
import type { Progress } from './pipeline';
import { storedOf, type CycleDetail, type RunSummary, type StoredOutput } from './results';
import { store } from './store';
import { loadExample } from './example';
import { drawPlots, destroyPlots, setSelected, type AxisPlots } from './plots';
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
}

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
  nonOkOnly: false,
  selected: null as string | null,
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
let urls: string[] = [];

// ---------------------------------------------------------------- persistence

let saveTimer: ReturnType<typeof setTimeout> | null = null;
function saveProject() {
  if (saveTimer) clearTimeout(saveTimer);
  saveTimer = setTimeout(() => void store.set('project', serializeProject(S.project)), 250);
}

function setOutput(out: RunSummary | null) {
  S.out = out;
  S.report = out ? { axis: out.axis, cycles: out.cycles, byCycle: out.byCycle } : null;
  S.rows = out ? out.rows : [];
  S.page = 0;
  S.stderr = out ? parseStderr(out.stderrText) : null;
  if (S.selected && !S.rows.some((r) => r.cycle === S.selected)) S.selected = null;
  if (!S.selected) S.selected = S.rows.find((r) => r.kind !== 'ok')?.cycle ?? S.rows[0]?.cycle ?? null;
}

function announce(msg: string, kind: 'info' | 'error' = 'info') {
  S.message = msg;
  S.messageKind = kind;
  live.textContent = msg;
  live.className = `live ${kind}`;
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
  const header = h('header', { class: 'top' },
    h('div', { class: 'brand' }, h('img', { src: iconUrl, alt: '', width: 36, height: 36 }),
      h('div', {}, h('h1', {}, t('app.title')), h('span', { class: 'sub' }, S.project.name || t('app.subtitle')))),
    h('div', { class: 'top-actions' },
      h('button', { type: 'button', class: 'btn', onclick: newProject }, t('action.newProject')),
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
  clear(app, header, tablist, live, h('main', {}, ...TABS.map((k) => panels[k])));
  live.textContent = S.message;
  renderProject();
  renderLogs();
  renderResults();
  renderExport();
  selectTab(S.tab);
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

function numInput(id: string, label: string, value: number, set: (v: number) => void, extra: Record<string, string> = {}) {
  const input = h('input', {
    id, type: 'text', inputmode: 'decimal', autocomplete: 'off', spellcheck: 'false', 'aria-describedby': `err-${id}`,
    value: Number.isFinite(value) ? String(value) : '', ...extra,
    oninput: (e: Event) => {
      const s = (e.target as HTMLInputElement).value.trim().replace(',', '.');
      set(s === '' ? NaN : Number(s));
      projectChanged();
    },
  });
  return h('div', { class: 'field' }, h('label', { for: id }, label), input, h('span', { class: 'err', id: `err-${id}` }));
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

function updateValidation(): Issue[] {
  const issues = validateProject(S.project);
  for (const el of panels.project.querySelectorAll<HTMLElement>('.err')) el.textContent = '';
  for (const el of panels.project.querySelectorAll('[aria-invalid]')) el.removeAttribute('aria-invalid');
  for (const i of issues) {
    const err = document.getElementById(`err-${i.field}`);
    if (err) err.textContent = issueText(i);
    document.getElementById(i.field)?.setAttribute('aria-invalid', 'true');
  }
  if (validationBox) {
    validationBox.className = issues.length ? 'note error' : 'note ok';
    clear(validationBox, issues.length ? t('project.invalid', { n: issues.length }) : t('project.valid'));
    const orphan = issues.filter((i) => !document.getElementById(`err-${i.field}`));
    if (orphan.length) validationBox.append(h('ul', {}, ...orphan.map((i) => h('li', {}, issueText(i)))));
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
  try {
    S.project = parseProject(await file.text());
    S.importMsg = t('project.imported', { name: file.name });
    S.importErr = false;
    saveProject();
  } catch (e) {
    S.importMsg = t('project.importError', { msg: (e as Error).message });
    S.importErr = true;
  }
  renderProject();
  announce(S.importMsg, S.importErr ? 'error' : 'info');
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
          oninput: (e: Event) => { pr.name = (e.target as HTMLInputElement).value; projectChanged(); } }),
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
      numInput('inclinometer.k0', t('project.k0'), inc.k0, (v) => (inc.k0 = v)),
      numInput('inclinometer.k1', t('project.k1'), inc.k1, (v) => (inc.k1 = v)),
      select('inclinometer.start', t('project.start'), inc.start, [['median', t('project.start.median')], ['mean', t('project.start.mean')]], (v) => (inc.start = v)),
      select('inclinometer.covariance', t('project.covariance'), inc.covariance, [['m-sandwich', t('project.cov.m')], ['paper', t('project.cov.paper')]], (v) => (inc.covariance = v)),
      numInput('inclinometer.min_samples', t('project.minSamples'), inc.min_samples, (v) => (inc.min_samples = v)),
      numInput('cycles.max_gap_s', t('project.maxGap'), p.cycles.max_gap_s, (v) => (p.cycles.max_gap_s = v)),
      numInput('cycles.margin_s', t('project.margin'), p.cycles.margin_s, (v) => (p.cycles.margin_s = v)),
      numInput('outliers.alpha', t('project.alpha'), p.outliers.alpha, (v) => (p.outliers.alpha = v)),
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
    h('span', { class: 'fname' }, current ? `${current.name} (${(current.size / 1024).toFixed(1)} KiB)` : t('logs.none')),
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
    announce(t('logs.cancelled'));
  }
  S[which] = f;
  void store.set(which, f);
  renderLogs();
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
      h('tbody', {}, ...s.files.map((f) => h('tr', {}, h('th', { scope: 'row' }, f.path), h('td', { class: 'num' }, String(f.read)), h('td', { class: 'num' }, String(f.accepted)), h('td', { class: 'num' }, String(f.rejected)), h('td', { class: 'num' }, f.outside === null ? '—' : String(f.outside))))))),
    h('h3', {}, t('logs.cycles')),
    h('p', { class: 'chips' }, h('strong', {}, String(S.rows.length)), ' ',
      ...(['ok', 'prisms-only', 'prism-excluded', 'error'] as const).map((k) => h('span', { class: `chip ${k}` }, `${t(`status.${k}` as Key)}: ${counts[k]}`))),
    s.cycleErrors.length ? h('div', {}, h('h3', {}, t('logs.cycleErrors')), h('ul', {}, ...s.cycleErrors.map((c) => h('li', {}, `cycle ${c.cycle}: ${c.reason}`)))) : null,
    h('h3', {}, t('logs.byReason')),
    byReason.length === 0 ? h('p', { class: 'muted' }, t('logs.noRejected')) :
      h('div', { class: 'scroll' }, h('table', { class: 'mini', 'aria-label': t('logs.byReason') },
        h('thead', {}, h('tr', {}, ...(['logs.file', 'logs.column', 'logs.reason', 'logs.count'] as Key[]).map((k) => h('th', { scope: 'col', class: k === 'logs.count' ? 'num' : null }, t(k))))),
        h('tbody', {}, ...byReason.map((r) => h('tr', {}, h('td', {}, r.path), h('td', {}, r.column), h('td', {}, r.kind), h('td', { class: 'num' }, String(r.count))))))),
    s.rejected.length ? h('div', {}, h('h3', {}, t('logs.rejectedRows')),
      h('div', { class: 'scroll' }, h('table', { class: 'mini', 'aria-label': t('logs.rejectedRows') },
        h('thead', {}, h('tr', {}, ...(['logs.file', 'logs.line', 'logs.column', 'logs.reason'] as Key[]).map((k) => h('th', { scope: 'col', class: k === 'logs.line' ? 'num' : null }, t(k))))),
        h('tbody', {}, ...s.rejected.map((r) => h('tr', { class: 'rejected' }, h('td', {}, r.path), h('td', { class: 'num' }, String(r.line)), h('td', {}, r.column), h('td', {}, r.reason))))))) : null,
    s.other.length ? h('pre', { class: 'other' }, s.other.join('\n')) : null);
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

async function solve(opts: { quiet?: boolean; showResults?: boolean } = {}) {
  const issues = validateProject(S.project);
  if (issues.length) {
    announce(t('logs.needProject'), 'error');
    selectTab('project');
    return;
  }
  if (!S.ts || !S.incl) {
    announce(t('logs.needFiles'), 'error');
    return;
  }
  const id = ++S.runId;
  S.running = true;
  renderLogs();
  const hideNote = panels.logs.querySelector<HTMLElement>('.progress');
  if (hideNote) hideNote.hidden = false;
  try {
    const out = await engine.run(
      { projectJson: serializeProject(S.project), ts: S.ts, tsName: S.ts.name, incl: S.incl, inclName: S.incl.name, axis: S.axis, axisName: S.axis?.name, lang: getLang() },
      (p) => { if (id === S.runId) showProgress(p); },
    );
    if (id !== S.runId) return;
    setOutput(out);
    const saved: Saved = { output: storedOf(out), tsName: S.ts.name, inclName: S.incl.name };
    S.running = false;
    announce(opts.quiet ? t('example.loaded') : t('logs.done', { n: out.cyclesSolved, s: (out.elapsedMs / 1000).toFixed(2) }));
    renderLogs();
    await nextTask();
    if (id !== S.runId) return;
    renderResults();
    await nextTask();
    if (id !== S.runId) return;
    renderExport();
    void store.set('results', saved);
    if (opts.showResults) selectTab('results');
    markFirstResult();
  } catch (e) {
    if (id !== S.runId) return;
    S.running = false;
    if (e instanceof CancelledError) announce(t('logs.cancelled'));
    else announce(t('logs.failed', { msg: (e as Error).message }), 'error');
    renderLogs();
  }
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

function sortHeader(c: (typeof COLS)[number]) {
  if (!c.key) return h('th', { scope: 'col', class: c.cls }, t(c.label));
  const on = S.sort.key === c.key;
  return h('th', { scope: 'col', class: c.cls, 'aria-sort': on ? (S.sort.dir === 'asc' ? 'ascending' : 'descending') : 'none' },
    h('button', { type: 'button', class: 'sort', onclick: () => { S.sort = toggleSort(S.sort, c.key!); S.page = 0; rerenderTable(); } },
      t(c.label), h('span', { class: 'arrow', 'aria-hidden': 'true' }, on ? (S.sort.dir === 'asc' ? '▲' : '▼') : '↕')));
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
  return h('span', { class: `chip ${kind}`, title: status }, kind === 'error' ? status : t(`status.${kind}` as Key));
}

const stack = (v: [number, number, number] | null, d: number) => (v ? h('span', { class: 'stack' }, ...v.map((x) => h('span', {}, fmt(x, d)))) : '');

function shortTime(s: string) {
  const m = /[T ](\d\d:\d\d:\d\d(?:\.\d+)?)/.exec(s);
  return m ? m[1] : s;
}

/** Tables longer than this are shown a page at a time. */
const PAGE_ABOVE = 2000;
const PAGE_ROWS = 250;
let shownRows: CycleRow[] = [];

function cycleRow(r: CycleRow, axis: boolean) {
  return h('tr', { class: `${r.kind}${r.cycle === S.selected ? ' selected' : ''}`, 'data-cycle': r.cycle },
    h('td', {}, h('button', { type: 'button', class: 'cyc', 'aria-pressed': String(r.cycle === S.selected), onclick: () => selectCycle(r.cycle) }, r.cycle)),
    h('td', { title: r.time, class: 'c-time' }, shortTime(r.time)),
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
function renderTableCard() {
  const shown = sortCycles(filterCycles(S.rows, { nonOkOnly: S.nonOkOnly }), S.sort);
  shownRows = shown;
  const paged = shown.length > PAGE_ABOVE;
  if (!paged || S.page >= shown.length || S.page < 0) S.page = 0;
  const from = paged ? S.page : 0;
  const to = paged ? Math.min(shown.length, from + PAGE_ROWS) : shown.length;
  const axis = S.rows.some((r) => 'alarm' in r.raw);
  const axisHead = axis ? (['results.chainage', 'results.devTail', 'results.devHead', 'results.alarm'] as Key[]).map((k) => h('th', { scope: 'col', class: 'num' }, t(k))) : [];
  const head = h('tr', {}, ...COLS.slice(0, 8).map(sortHeader), ...axisHead, ...COLS.slice(8).map(sortHeader));
  const body = h('tbody', {});
  for (let i = from; i < to; i++) body.append(cycleRow(shown[i], axis));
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
      h('label', { class: 'check' }, h('input', { type: 'checkbox', id: 'nonok', checked: S.nonOkOnly, onchange: (e: Event) => { S.nonOkOnly = (e.target as HTMLInputElement).checked; S.page = 0; rerenderTable(); } }), t('results.nonOk')),
      h('span', { class: 'muted' }, t('results.shown', { n: shown.length, m: S.rows.length }))),
    paged ? pager() : null,
    h('div', { class: 'scroll tablewrap' }, h('table', { class: 'results', 'aria-label': t('results.table') }, h('thead', {}, head), body)),
    paged ? pager() : null);
}

/** only the table (sorting, filtering, paging): the plots stay */
function rerenderTable() {
  const card = panels.results.querySelector('.table-card');
  if (card) card.replaceWith(renderTableCard());
  else renderResults();
}

function renderResults() {
  if (!S.out) {
    clear(panels.results, h('p', { class: 'card muted' }, t('results.none')));
    return;
  }
  plotBox = h('div', { class: 'plots' });
  clear(panels.results,
    h('div', { class: 'guide-slot' }, renderGuidanceBox()),
    renderTableCard(),
    h('div', { class: 'residual-slot' }, renderResidualBox()),
    h('div', { class: 'card' }, plotBox));
  if (S.tab === 'results') renderPlots();
}

function selectCycle(c: string, focus = true) {
  S.selected = c;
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

function residualCard(c: string, d: CycleDetail | null) {
  const rows = d?.residuals ?? [];
  const box = h('div', { class: 'card residuals' }, h('h2', {}, t('results.residuals', { c })));
  if (!rows.length) box.append(h('p', { class: 'muted' }, t('results.noResiduals')));
  else box.append(h('div', { class: 'scroll' }, h('table', { class: 'mini', 'aria-label': t('results.residualsTable') },
    h('thead', {}, h('tr', {}, ...(['results.observation', 'results.unit', 'results.residual', 'results.w', 'results.redundancy', 'results.flagged'] as Key[]).map((k, i) => h('th', { scope: 'col', class: i >= 2 && i <= 4 ? 'num' : null }, t(k))))),
    h('tbody', {}, ...rows.map((r) => h('tr', { class: r.flagged ? 'flagged' : '' },
      h('th', { scope: 'row' }, r.observation), h('td', {}, r.unit),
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
  return renderGuidance(info, tolerance(rep));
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
    drawPlots(plotBox, S.rows, { angles: t('results.plotAngles'), yaw: t('results.plotYaw'), pos: t('results.plotPos') }, sel, (c) => selectCycle(c, false), axisPlots(), S.selected);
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
  const base = (S.project.name || 'shieldpose').replace(/[^\w.-]+/g, '_').slice(0, 40);
  clear(panels.export,
    h('div', { class: 'card' },
      h('h2', {}, t('tab.export')),
      out
        ? h('div', { class: 'btncol' },
            link('export.results', out.files.resultsCsv, 'results.csv', 'text/csv'),
            link('export.residuals', out.files.residualsCsv, 'residuals.csv', 'text/csv'),
            out.files.reportHtml !== undefined
              ? link('export.report', out.files.reportHtml, 'report.html', 'text/html')
              : link('export.report', out.files.json, 'report.json', 'application/json'),
            out.files.reportHtml !== undefined ? link('export.json', out.files.json, 'results.json', 'application/json') : null,
            link('export.messages', out.stderrText, 'messages.txt', 'text/plain'))
        : h('p', { class: 'muted' }, t('export.noResults')),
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
  try { localStorage.removeItem('shieldpose.lang'); } catch { /* blocked */ }
  S.project = emptyProject();
  S.ts = S.incl = S.axis = null;
  setOutput(null);
  S.importMsg = '';
  render();
  announce(t('export.cleared'));
}

// ---------------------------------------------------------------- lifecycle

function newProject() {
  if (S.running) cancelRun();
  S.project = emptyProject();
  S.ts = S.incl = S.axis = null;
  S.importMsg = '';
  setOutput(null);
  void store.set('project', serializeProject(S.project));
  void store.set('ts', null);
  void store.set('incl', null);
  void store.set('axis', null);
  void store.set('results', null);
  S.tab = 'project';
  render();
  document.getElementById('calibration.tail_m.0')?.focus();
}

async function useExample(solveNow: boolean) {
  const ex = await loadExample();
  S.project = parseProject(ex.project);
  S.ts = ex.ts;
  S.incl = ex.incl;
  S.axis = ex.axis;
  S.importMsg = '';
  void store.set('project', serializeProject(S.project));
  void store.set('ts', ex.ts);
  void store.set('incl', ex.incl);
  void store.set('axis', ex.axis);
  render();
  if (solveNow) await solve({ quiet: true, showResults: true });
}

async function boot() {
  let stored: string | null = null;
  try { stored = localStorage.getItem('shieldpose.lang'); } catch { /* blocked */ }
  stored ??= (await store.get<string>('lang')) ?? null;
  setLang(detectLang(stored, navigator.language));
  void engine.prepare();
  const proj = await store.get<string>('project');
  if (proj === undefined) {
    S.tab = 'results';
    render();
    try {
      await useExample(true);
    } catch (e) {
      announce(String((e as Error).message), 'error');
    }
  } else {
    try { S.project = parseProject(proj); } catch { S.project = emptyProject(); }
    S.ts = (await store.get<File>('ts')) ?? null;
    S.incl = (await store.get<File>('incl')) ?? null;
    S.axis = (await store.get<File>('axis')) ?? null;
    const saved = await store.get<Saved>('results');
    if (saved?.output) {
      try {
        setOutput(await engine.load(saved.output));
        S.tab = 'results';
      } catch (e) {
        if (!(e instanceof CancelledError)) announce(String((e as Error).message), 'error');
      }
    }
    render();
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
