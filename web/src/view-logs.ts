// The Logs tab: the three file zones, Solve / Cancel with progress, and the import summary
// (rows read / accepted / rejected, reasons, failed cycles) in the UI language.
import { h, clear } from './dom';
import { t, coreMessage, type Key } from './i18n';
import { rejectedByReason, statusCounts } from './cycles';
import type { RunMessages } from './results';
import { afterLogChoice } from './state';
import type { Progress } from './pipeline';
import { store } from './store';
import { S, engine, announce, keepFocus, panels } from './app';
import { dropUndo, solve, cancelRun } from './main';
import { axisInfoView, startAxisInfo } from './axis-info';
import { serializeProject } from './project';

// ---------------------------------------------------------------- the parts loaded on first need

type Parts = typeof import('./view-logs-parts');
let parts: Parts | null = null;
let partsLoading: Promise<void> | null = null;

/** Loads the import preview and the calibration check (view-logs-parts.ts, a chunk of its own:
 * not part of the first page load) and puts them in the Logs tab; called when the tab is shown. */
export function loadLogParts(): Promise<void> {
  partsLoading ??= import('./view-logs-parts').then((m) => {
    parts = m;
    for (const el of panels.logs.querySelectorAll<HTMLElement>('.lazy-part')) el.replaceWith(part(el.dataset.part === 'import' ? 'import' : 'calibration'));
  }, (e: unknown) => {
    // tried again the next time the tab is shown
    partsLoading = null;
    throw e;
  });
  return partsLoading;
}

/** A part, or its empty place until its chunk is there. */
function part(name: 'import' | 'calibration'): HTMLElement {
  if (parts) return name === 'import' ? parts.importSection() : parts.calibrationCard();
  return h('div', { class: 'lazy-part', 'data-part': name, 'aria-busy': 'true' });
}

// ---------------------------------------------------------------- logs

export let progressEl: HTMLProgressElement | null = null;
export let progressText: HTMLElement | null = null;

export function fileZone(id: string, label: string, current: File | null, set: (f: File) => void, accept = '.csv,.txt,text/csv,text/plain') {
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

/** A new input file: a run in progress is cancelled (it read the old one), Undo is dropped. */
function beforeNewInput() {
  if (engine.busy) {
    engine.cancel();
    S.running = false;
    announce(() => t('logs.cancelled'));
  }
  dropUndo();
}

export function setLog(which: 'ts' | 'incl' | 'axis', f: File | null) {
  beforeNewInput();
  const r = afterLogChoice({ ts: S.ts, incl: S.incl, axis: S.axis }, which, f);
  S.ts = r.inputs.ts;
  S.incl = r.inputs.incl;
  S.axis = r.inputs.axis;
  void store.set(which, f);
  // an axis file: the cold module (which reads it for the run) loads now, says what it holds and
  // reads it ahead of the run
  if (which === 'axis' && f) {
    startAxisInfo(f, serializeProject(S.project));
  }
  if (r.droppedAxis) {
    void store.set('axis', null);
    announce(() => t('example.droppedAxis'));
  }
  // the file input that was used keeps the focus (or, after "Remove design axis", the axis input)
  keepFocus(renderLogs, which === 'axis' && !f ? 'axis-file' : undefined);
}

/** The rings file (docs/steering.md "Ring table"): read by the core with the design axis when
 * the logs are solved; `null` removes it. */
export function setRings(f: File | null) {
  beforeNewInput();
  S.rings = f;
  void store.set('rings', f);
  keepFocus(renderLogs, f ? undefined : 'rings-file');
}

export function renderLogs() {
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
        S.axis ? h('div', { class: 'btnrow' }, h('button', { type: 'button', class: 'btn secondary', onclick: () => setLog('axis', null) }, t('logs.axisRemove'))) : h('p', { class: 'muted' }, t('logs.axisHint')),
        axisInfoView(S.axis, serializeProject(S.project)),
        fileZone('rings-file', t('logs.rings'), S.rings, (f) => setRings(f)),
        S.rings
          ? h('div', { class: 'btnrow' }, h('button', { type: 'button', class: 'btn secondary', onclick: () => setRings(null) }, t('logs.ringsRemove')))
          : null,
        // a rings file is read only with a design axis (as the CLI's --rings needs --design-axis)
        S.rings && !S.axis
          ? h('p', { class: 'note info', id: 'rings-hint' }, t('logs.ringsNeedAxis'))
          : h('p', { class: 'muted', id: 'rings-hint' }, t('logs.ringsHint'), ' ', h('code', { translate: 'no' }, 'ring,chainage_m'))),
      h('div', { class: 'btnrow' },
        h('button', { type: 'button', class: 'btn primary', id: 'solve', onclick: () => void solve() }, t('logs.solve')),
        running ? h('button', { type: 'button', class: 'btn danger', onclick: cancelRun }, t('logs.cancel')) : null),
      h('div', { class: 'progress', hidden: !running }, progressEl, progressText),
      engine.mode === 'main-thread' ? h('p', { class: 'muted', title: engine.fallbackReason }, t('logs.engineMain'), h('span', { class: 'why', translate: 'no' }, ` (${engine.fallbackReason})`)) : null),
    part('import'),
    summary,
    part('calibration'));
  if (!parts && S.tab === 'logs') void loadLogParts().catch(() => { /* the next showing tries again */ });
}

export function renderSummary(s: RunMessages) {
  const counts = statusCounts(S.rows);
  const byReason = rejectedByReason(s.rejected);
  return h('div', { class: 'card' },
    h('h2', {}, t('logs.summary')),
    h('div', { class: 'scroll' }, h('table', { class: 'mini', 'aria-label': t('logs.summary') },
      h('thead', {}, h('tr', {}, ...(['logs.file', 'logs.read', 'logs.accepted', 'logs.rejected', 'logs.outside'] as Key[]).map((k, i) => h('th', { scope: 'col', class: i ? 'num' : null }, t(k))))),
      h('tbody', {}, ...s.files.map((f) => h('tr', {}, h('th', { scope: 'row', translate: 'no' }, f.path), h('td', { class: 'num' }, String(f.rowsRead)), h('td', { class: 'num' }, String(f.accepted)), h('td', { class: 'num' }, String(f.rejected)), h('td', { class: 'num' }, f.outsideAnyCycle === null ? '—' : String(f.outsideAnyCycle))))))),
    h('h3', {}, t('logs.cycles')),
    h('p', { class: 'chips' }, h('strong', {}, String(S.rows.length)), ' ',
      ...(['ok', 'prisms-only', 'prism-excluded', 'error'] as const).map((k) => h('span', { class: `chip ${k}` }, `${t(`status.${k}` as Key)}: ${counts[k]}`))),
    s.cycleErrors.length ? h('div', {}, h('h3', {}, t('logs.cycleErrors')), h('ul', {}, ...s.cycleErrors.map((c) => h('li', {}, t('err.cycle', { c: c.cycle, reason: coreMessage(c) }))))) : null,
    h('h3', {}, t('logs.byReason')),
    byReason.length === 0 ? h('p', { class: 'muted' }, t('logs.noRejected')) :
      h('div', { class: 'scroll' }, h('table', { class: 'mini', 'aria-label': t('logs.byReason') },
        h('thead', {}, h('tr', {}, ...(['logs.file', 'logs.column', 'logs.reason', 'logs.count'] as Key[]).map((k) => h('th', { scope: 'col', class: k === 'logs.count' ? 'num' : null }, t(k))))),
        h('tbody', {}, ...byReason.map((r) => h('tr', {}, h('td', { translate: 'no' }, r.path), h('td', { translate: 'no' }, r.column), h('td', {}, coreMessage(r)), h('td', { class: 'num' }, String(r.count))))))),
    s.rejected.length ? h('div', {}, h('h3', {}, t('logs.rejectedRows')),
      h('div', { class: 'scroll' }, h('table', { class: 'mini', 'aria-label': t('logs.rejectedRows') },
        h('thead', {}, h('tr', {}, ...(['logs.file', 'logs.line', 'logs.column', 'logs.reason'] as Key[]).map((k) => h('th', { scope: 'col', class: k === 'logs.line' ? 'num' : null }, t(k))))),
        h('tbody', {}, ...s.rejected.map((r) => h('tr', { class: 'rejected', 'data-code': r.code }, h('td', { translate: 'no' }, r.file), h('td', { class: 'num' }, String(r.line)), h('td', { translate: 'no' }, r.column), h('td', {}, coreMessage(r)))))))) : null,
    s.warnings.length ? h('pre', { class: 'other' }, s.warnings.map((w) => (typeof w === 'string' ? w : coreMessage(w))).join('\n')) : null);
}

export function showProgress(p: Progress) {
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

