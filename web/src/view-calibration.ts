// "Check the calibration" (issue 14): a card on the Logs tab. It runs the core's calibration
// check of the project and the two logs in the cold module's worker (cold.calibrate), then shows the table
// of the installation parameters (project, estimate, σ, difference, w-test), the adjustment's
// figures, the correlations, the verdict in plain words, the warnings, and the drift check as a
// plot over time (one panel per free parameter, a step shows). "Use the estimated calibration"
// stores the core's `written` values in the project, with Undo like the other destructive
// actions. Texts: i18n-calibration.ts; data and helpers: calibration.ts.
import './calibration.css';
import { h, s } from './dom';
import { failureText } from './i18n';
import { failureOf, type Failure } from './core-error';
import { tc, type CalKey } from './i18n-calibration';
import { PARAMS, driftSeries, inconsistentParams, stepInstant, weakParams, writtenValues, type CalibrationCheckJson, type CalibrationProgress, type Param } from './calibration';
import { CancelledError } from './pipeline';
import { serializeProject } from './project';
import { parseLogTime, tickLabel, displayTime } from './timefmt';
import { S, announce, keepFocus, panels, saveProject } from './app';
import { cold } from './cold';
import { offerUndo, snapshot, renderProject } from './main';

const SYMBOL: Record<Param, string> = { omega_p_deg: 'ω_p', omega_s_deg: 'ω_s', theta_deg: 'θ' };

type CalState =
  | { status: 'idle' }
  | { status: 'busy'; progress: CalibrationProgress | null }
  | { status: 'failed'; failure: Failure }
  | {
      status: 'done';
      check: CalibrationCheckJson;
      /** the inputs it was made with: the logs, and the project's text then */
      ts: File; incl: File; project: string;
      /** the project's text after "Use", while it is unchanged */
      applied: string | null;
    };

let state: CalState = { status: 'idle' };
let progressEl: HTMLProgressElement | null = null;
let progressText: HTMLElement | null = null;

const CARD_ID = 'calibration-card';

/** The drift plots' width in px: the card's width when drawn (SVG text stays at its size). */
const plotWidth = () => Math.max(280, Math.min(900, (document.getElementById(CARD_ID)?.clientWidth || panels.logs.clientWidth || 640) - 30));
let drawnWidth = 0;
let resizeTimer: ReturnType<typeof setTimeout> | null = null;
// a rotated tablet or a resized window redraws the plots at their new width
if (typeof window !== 'undefined') window.addEventListener('resize', () => {
  if (resizeTimer) clearTimeout(resizeTimer);
  resizeTimer = setTimeout(() => {
    if (state.status === 'done' && Math.abs(plotWidth() - drawnWidth) > 24) redraw();
  }, 150);
});

/** Redraws the card in place (the rest of the Logs tab stays), keeping the focus. */
function redraw(fallbackId?: string) {
  const old = document.getElementById(CARD_ID);
  if (!old) return;
  keepFocus(() => old.replaceWith(calibrationCard()), fallbackId);
}

const f = (v: number, d: number) => (Number.isFinite(v) ? v.toFixed(d) : '—');
const signed = (v: number, d: number) => (v > 0 ? '+' : '') + f(v, d);

async function runCheck() {
  if (!S.ts || !S.incl || state.status === 'busy') return;
  const ts = S.ts, incl = S.incl, project = serializeProject(S.project);
  state = { status: 'busy', progress: null };
  redraw('cal-cancel');
  announce(() => tc('cal.busy'));
  try {
    const r = await cold.calibrate({ projectJson: project, ts, tsName: ts.name, incl, inclName: incl.name }, showProgress);
    state = { status: 'done', check: r.check, ts, incl, project, applied: null };
    const n = r.check.cycles_used;
    announce(() => tc('cal.done', { n }));
  } catch (e) {
    if (e instanceof CancelledError) {
      state = { status: 'idle' };
      announce(() => tc('cal.cancelled'));
    } else {
      const failure = failureOf(e);
      state = { status: 'failed', failure };
      announce(() => tc('cal.failed', { msg: failureText(failure) }), 'error');
    }
  }
  redraw('cal-run');
}

function showProgress(p: CalibrationProgress) {
  if (state.status === 'busy') state.progress = p;
  if (!progressEl || !progressText) return;
  if (p.phase === 'adjust') {
    progressEl.removeAttribute('value');
    progressText.textContent = tc('cal.adjusting', { n: p.cycles });
  } else {
    progressEl.value = p.totalBytes > 0 ? p.bytes / p.totalBytes : 0;
    progressText.textContent = tc('cal.reading', { pct: (100 * progressEl.value).toFixed(0), n: p.cycles });
  }
}

function cancelCheck() {
  cold.cancelCalibration();
}

/** "Use the estimated calibration": the core's `written` values into the project, with Undo. */
function useEstimate() {
  if (state.status !== 'done') return;
  const cal = S.project.calibration;
  const { values, changed } = writtenValues(state.check, { omega_p_deg: cal.omega_p_deg, omega_s_deg: cal.omega_s_deg, theta_deg: cal.theta_deg });
  if (!changed.length) return;
  const snap = snapshot();
  cal.omega_p_deg = values.omega_p_deg;
  cal.omega_s_deg = values.omega_s_deg;
  cal.theta_deg = values.theta_deg;
  saveProject();
  state.applied = serializeProject(S.project);
  renderProject();
  const v = { p: values.omega_p_deg.toFixed(4), s: values.omega_s_deg.toFixed(4), t: values.theta_deg.toFixed(4) };
  offerUndo(snap, () => tc('cal.used.msg', v));
  redraw('undo');
}

/** The card (built afresh from the module's state on every render of the Logs tab). */
export function calibrationCard(): HTMLElement {
  progressEl = progressText = null;
  const busy = state.status === 'busy';
  const canRun = !!(S.ts && S.incl) && !busy && !S.running;
  const body: (Node | null)[] = [];
  if (busy) {
    progressEl = h('progress', { max: 1, 'aria-label': tc('cal.progress') });
    progressText = h('span', { class: 'ptext' }, tc('cal.busy'));
    body.push(h('div', { class: 'progress', role: 'group', 'aria-busy': 'true' }, progressEl, progressText));
    if (state.status === 'busy' && state.progress) queueMicrotask(() => state.status === 'busy' && state.progress && showProgress(state.progress));
  } else if (state.status === 'failed') {
    body.push(h('p', { class: 'note error', role: 'alert' }, tc('cal.failed', { msg: failureText(state.failure) })));
  } else if (state.status === 'done') {
    body.push(...resultView(state));
  }
  return h('div', { class: 'card calibration', id: CARD_ID },
    h('h2', {}, tc('cal.title')),
    h('p', { class: 'muted' }, tc('cal.intro')),
    h('div', { class: 'btnrow' },
      h('button', { type: 'button', class: 'btn', id: 'cal-run', disabled: !canRun, onclick: () => void runCheck() }, tc('cal.run')),
      busy ? h('button', { type: 'button', class: 'btn danger', id: 'cal-cancel', onclick: cancelCheck }, tc('cal.cancel')) : null),
    !S.ts || !S.incl ? h('p', { class: 'muted' }, tc('cal.needFiles')) : null,
    ...body);
}

function resultView(st: Extract<CalState, { status: 'done' }>): Node[] {
  const c = st.check;
  const current = serializeProject(S.project);
  const sameLogs = S.ts === st.ts && S.incl === st.incl;
  const fresh = sameLogs && current === st.project;
  const applied = sameLogs && st.applied !== null && current === st.applied;
  const out: Node[] = [];
  if (!fresh && !applied) out.push(h('p', { class: 'note info', role: 'note' }, tc('cal.other')));
  out.push(verdict(c), paramTable(c), statsList(c), corrTable(c));
  out.push(useRow(c, fresh, applied));
  out.push(driftView(c));
  return out;
}

function verdict(c: CalibrationCheckJson): HTMLElement {
  const alpha = String(c.alpha);
  const bad = inconsistentParams(c);
  const items: HTMLElement[] = [];
  if (!bad.length) items.push(h('p', { class: 'note ok verdict-text' }, tc('cal.ok', { alpha })));
  else {
    const list = bad.map((p) => {
      const q = c.parameters[p];
      return tc('cal.badItem', { name: SYMBOL[p], d: signed(q.estimate - q.project, 4), k: f(Math.abs(q.w), 1) });
    }).join(tc('cal.sep'));
    items.push(h('p', { class: 'note error verdict-text' }, tc('cal.bad', { alpha, list })));
    items.push(h('p', {}, tc('cal.effect', { tail: f(c.effect_mm.tail, 1), head: f(c.effect_mm.head, 1) })));
  }
  for (const p of weakParams(c)) {
    items.push(h('p', { class: 'note info', role: 'note' }, tc('cal.weak', {
      name: SYMBOL[p], sd: f(c.parameters[p].sd, 3), lim: String(c.weak_sd_deg),
      pitch: f(c.attitude_range_deg.pitch, 2), roll: f(c.attitude_range_deg.roll, 2),
    })));
  }
  const step = c.drift.step;
  if (step?.significant) {
    items.push(h('p', { class: 'note error', role: 'note' }, tc('cal.step', { c: step.after_cycle, time: displayTime(step.after_time, true), t: f(step.t, 1), crit: f(step.critical, 1) })));
  } else if (step) {
    items.push(h('p', { class: 'muted' }, tc('cal.noStep', { c: step.after_cycle, t: f(step.t, 1), crit: f(step.critical, 1) })));
  }
  if (c.rejected_cycles.length) {
    const ids = c.rejected_cycles.slice(0, 30).join(', ') + (c.rejected_cycles.length > 30 ? ', …' : '');
    items.push(h('p', { class: 'muted' }, tc('cal.rejected', { n: c.rejected_cycles.length, list: ids })));
  }
  return h('section', { class: 'verdict', 'aria-labelledby': 'cal-verdict-h' }, h('h3', { id: 'cal-verdict-h' }, tc('cal.verdict')), ...items);
}

function paramTable(c: CalibrationCheckJson): HTMLElement {
  const col = (k: CalKey, num = true) => h('th', { scope: 'col', class: num ? 'num' : null }, tc(k));
  const head = [col('cal.param', false), col('cal.project'), col('cal.estimate'), col('cal.sd'),
    h('th', { scope: 'col' }, tc('cal.test', { c: f(c.critical_value, 2) })), col('cal.w'), col('cal.diff')];
  const rows = PARAMS.map((p) => {
    const q = c.parameters[p];
    return h('tr', { 'data-param': p },
      h('th', { scope: 'row' }, tc(`cal.${p}` as CalKey)),
      h('td', { class: 'num', 'data-value': String(q.project) }, f(q.project, 4)),
      h('td', { class: 'num estimate', 'data-value': String(q.estimate) }, f(q.estimate, 4)),
      h('td', { class: 'num', 'data-value': String(q.sd) }, f(q.sd, 5)),
      h('td', { class: 'test' }, h('span', { class: 'chips' },
        h('span', { class: `chip ${q.consistent ? 'ok' : 'error'}` }, tc(q.consistent ? 'cal.consistent' : 'cal.differs')),
        q.weak ? h('span', { class: 'chip weak' }, tc('cal.weakChip')) : null)),
      h('td', { class: `num${q.consistent ? '' : ' hot'}` }, f(q.w, 2)),
      h('td', { class: 'num' }, signed(q.estimate - q.project, 4)));
  });
  return h('div', { class: 'scroll' }, h('table', { class: 'mini cal-params', 'aria-label': tc('cal.table') },
    h('caption', {}, tc('cal.table')), h('thead', {}, h('tr', {}, ...head)), h('tbody', {}, ...rows)));
}

function statsList(c: CalibrationCheckJson): HTMLElement {
  const item = (k: CalKey, v: string, cls?: string) => h('div', { class: cls ?? null }, h('dt', {}, tc(k)), h('dd', {}, v));
  return h('section', { 'aria-labelledby': 'cal-stats-h' }, h('h3', { id: 'cal-stats-h' }, tc('cal.stats')),
    h('dl', { class: 'cal-stats' },
      item('cal.sigma0', f(c.sigma0, 3), 'sigma0'),
      item('cal.used', String(c.cycles_used), 'used'),
      item('cal.rejectedN', String(c.cycles_rejected), 'rejected'),
      item('cal.eligible', String(c.cycles_eligible)),
      item('cal.redundancy', String(c.redundancy)),
      item('cal.alpha', String(c.alpha), 'alpha'),
      item('cal.critical', f(c.critical_value, 3)),
      item('cal.effectTail', f(c.effect_mm.tail, 1), 'effect-tail'),
      item('cal.effectHead', f(c.effect_mm.head, 1), 'effect-head'),
      item('cal.range', `${f(c.attitude_range_deg.pitch, 2)} / ${f(c.attitude_range_deg.roll, 2)}`)));
}

function corrTable(c: CalibrationCheckJson): HTMLElement {
  return h('div', { class: 'scroll' }, h('table', { class: 'mini cal-corr', 'aria-label': tc('cal.corr') },
    h('caption', {}, tc('cal.corr')),
    h('thead', {}, h('tr', {}, h('td', {}), ...PARAMS.map((p) => h('th', { scope: 'col', class: 'num' }, SYMBOL[p])))),
    h('tbody', {}, ...PARAMS.map((p, i) => h('tr', {}, h('th', { scope: 'row' }, SYMBOL[p]), ...PARAMS.map((_, j) => h('td', { class: 'num' }, f(c.correlation[i]?.[j] ?? NaN, 2))))))));
}

function useRow(c: CalibrationCheckJson, fresh: boolean, applied: boolean): HTMLElement {
  const cal = S.project.calibration;
  const { values, changed } = writtenValues(c, { omega_p_deg: cal.omega_p_deg, omega_s_deg: cal.omega_s_deg, theta_deg: cal.theta_deg });
  const notes: HTMLElement[] = [];
  if (applied) notes.push(h('p', { class: 'note ok' }, tc('cal.used.msg', { p: f(cal.omega_p_deg, 4), s: f(cal.omega_s_deg, 4), t: f(cal.theta_deg, 4) })));
  else if (fresh && changed.length) notes.push(h('p', { class: 'muted', id: 'cal-use-hint' }, tc('cal.useHint', { list: changed.map((p) => `${SYMBOL[p]} = ${f(values[p], 4)}°`).join(', ') })));
  else if (fresh) notes.push(h('p', { class: 'muted', id: 'cal-use-hint' }, tc('cal.useNothing')));
  if (fresh && c.written.fixed.length) notes.push(h('p', { class: 'muted' }, tc('cal.useKept', { list: c.written.fixed.map((p) => SYMBOL[p]).join(', ') })));
  return h('div', { class: 'cal-use' },
    h('div', { class: 'btnrow' }, h('button', { type: 'button', class: 'btn primary', id: 'cal-use', disabled: !fresh || !changed.length, 'aria-describedby': fresh ? 'cal-use-hint' : null, onclick: useEstimate }, tc('cal.use'))),
    ...notes);
}

// ---------------------------------------------------------------- the drift plot

function driftView(c: CalibrationCheckJson): HTMLElement {
  const d = c.drift;
  const title = h('h3', { id: 'cal-drift-h' }, tc('cal.drift', { n: d.window_cycles }));
  if (d.windows.length < 2) return h('section', { class: 'drift', 'aria-labelledby': 'cal-drift-h' }, title, h('p', { class: 'muted' }, tc('cal.driftNone')));
  const width = plotWidth();
  drawnWidth = width;
  const panelsOut: Node[] = [];
  for (const p of PARAMS) {
    if (d.fixed.includes(p)) panelsOut.push(h('p', { class: 'muted' }, tc('cal.driftFixed', { name: SYMBOL[p] })));
    else panelsOut.push(driftPanel(c, p, width));
  }
  return h('section', { class: 'drift', 'aria-labelledby': 'cal-drift-h' }, title,
    h('p', { class: 'muted' }, tc('cal.driftNote')), ...panelsOut, windowsTable(c));
}

function niceTicks(lo: number, hi: number, n = 4): number[] {
  const span = hi - lo || Math.abs(hi) || 1;
  const raw = span / n;
  const mag = 10 ** Math.floor(Math.log10(raw));
  const step = [1, 2, 5, 10].map((k) => k * mag).find((k) => k >= raw) ?? 10 * mag;
  const out: number[] = [];
  for (let v = Math.ceil(lo / step) * step; v <= hi + step * 1e-9; v += step) out.push(Math.abs(v) < step * 1e-9 ? 0 : v);
  return out;
}

function decimalsOf(ticks: number[]): number {
  if (ticks.length < 2) return 3;
  const step = Math.abs(ticks[1] - ticks[0]);
  return Math.min(6, Math.max(0, -Math.floor(Math.log10(step))));
}

function driftPanel(c: CalibrationCheckJson, p: Param, width: number): HTMLElement {
  const pts = driftSeries(c, p);
  const all = c.parameters[p].estimate, proj = c.parameters[p].project;
  const stepT = c.drift.step?.significant ? stepInstant(c) : null;
  const H = 190, L = 64, R = 12, T = 14, B = 38;
  const firstIso = parseLogTime(c.drift.windows[0]?.first_time ?? '');
  const offsetMin = firstIso?.offsetMin ?? 0;
  const t0 = Math.min(...pts.map((q) => q.t0)), t1 = Math.max(...pts.map((q) => q.t1));
  const ys = pts.flatMap((q) => [q.estimate - 2 * q.sd, q.estimate + 2 * q.sd]).concat([all, proj]).filter(Number.isFinite);
  let y0 = Math.min(...ys), y1 = Math.max(...ys);
  const pad = (y1 - y0) * 0.08 || 0.001;
  y0 -= pad; y1 += pad;
  const X = (t: number) => L + ((t - t0) / (t1 - t0 || 1)) * (width - L - R);
  const Y = (v: number) => T + (1 - (v - y0) / (y1 - y0)) * (H - T - B);
  const g: SVGElement[] = [];
  const yt = niceTicks(y0, y1);
  const dec = decimalsOf(yt);
  for (const v of yt) {
    g.push(s('line', { x1: L, x2: width - R, y1: Y(v), y2: Y(v), class: 'grid' }));
    g.push(s('text', { x: L - 6, y: Y(v) + 4, 'text-anchor': 'end', class: 'tick' }, v.toFixed(dec)));
  }
  const span = t1 - t0;
  const xt = niceTimeTicks(t0, t1, width < 500 ? 3 : 5);
  for (const v of xt) {
    g.push(s('line', { x1: X(v), x2: X(v), y1: H - B, y2: H - B + 5, class: 'axis' }));
    g.push(s('text', { x: X(v), y: H - B + 18, 'text-anchor': 'middle', class: 'tick' }, firstIso ? tickLabel(v, offsetMin, span) : String(Math.round(v))));
  }
  g.push(s('line', { x1: L, x2: width - R, y1: H - B, y2: H - B, class: 'axis' }));
  g.push(s('line', { x1: L, x2: L, y1: T, y2: H - B, class: 'axis' }));
  g.push(s('text', { x: (L + width - R) / 2, y: H - 4, 'text-anchor': 'middle', class: 'axis-title' }, firstIso ? tc('cal.time', { zone: firstIso.zone }) : tc('cal.timeS')));
  g.push(s('line', { x1: L, x2: width - R, y1: Y(proj), y2: Y(proj), class: 'project' }));
  g.push(s('line', { x1: L, x2: width - R, y1: Y(all), y2: Y(all), class: 'whole' }));
  for (const q of pts) {
    const xm = (X(q.t0) + X(q.t1)) / 2;
    g.push(s('line', { x1: X(q.t0), x2: X(q.t1), y1: Y(q.estimate), y2: Y(q.estimate), class: 'win' }));
    g.push(s('line', { x1: xm, x2: xm, y1: Y(q.estimate - 2 * q.sd), y2: Y(q.estimate + 2 * q.sd), class: 'bar' }));
    g.push(s('circle', { cx: xm, cy: Y(q.estimate), r: 3.5, class: 'pt' }));
  }
  if (stepT !== null && stepT >= t0 && stepT <= t1) {
    g.push(s('line', { x1: X(stepT), x2: X(stepT), y1: T, y2: H - B, class: 'step' }));
    g.push(s('text', { x: X(stepT) + 4, y: T + 10, class: 'step-label' }, tc('cal.stepLabel')));
  }
  const name = tc(`cal.${p}` as CalKey);
  const when = (t: number) => (firstIso ? tickLabel(t, offsetMin, span) : String(Math.round(t)));
  const est = pts.map((q) => q.estimate);
  const label = tc('cal.driftAria', {
    name, n: pts.length, from: when(t0), to: when(t1), lo: f(Math.min(...est), 4), hi: f(Math.max(...est), 4), all: f(all, 4),
    step: stepT !== null && c.drift.step ? tc('cal.driftAriaStep', { c: c.drift.step.after_cycle }) : '',
  });
  const svg = s('svg', { viewBox: `0 0 ${width} ${H}`, width: '100%', role: 'img', 'aria-label': label, class: 'drift-plot', 'data-param': p }, ...g);
  return h('figure', { class: 'drift-panel' }, h('figcaption', {}, name), svg);
}

/** Ticks on a time axis: round steps of seconds, minutes, hours or days. */
function niceTimeTicks(t0: number, t1: number, n: number): number[] {
  const span = t1 - t0;
  if (!(span > 0)) return [t0];
  const steps = [1, 2, 5, 10, 15, 30, 60, 120, 300, 600, 900, 1800, 3600, 7200, 10800, 21600, 43200, 86400, 172800, 604800];
  const step = steps.find((k) => span / k <= n) ?? Math.ceil(span / n / 86400) * 86400;
  const out: number[] = [];
  for (let v = Math.ceil(t0 / step) * step; v <= t1; v += step) out.push(v);
  return out;
}

function windowsTable(c: CalibrationCheckJson): HTMLElement {
  const free = PARAMS.filter((p) => !c.drift.fixed.includes(p));
  return h('details', { class: 'cal-windows' },
    h('summary', {}, tc('cal.showWindows')),
    h('div', { class: 'scroll' }, h('table', { class: 'mini', 'aria-label': tc('cal.windows') },
      h('thead', {}, h('tr', {},
        h('th', { scope: 'col' }, tc('cal.cycles')), h('th', { scope: 'col' }, tc('cal.from')), h('th', { scope: 'col' }, tc('cal.to')),
        h('th', { scope: 'col', class: 'num' }, 'σ0'), ...free.map((p) => h('th', { scope: 'col', class: 'num' }, `${SYMBOL[p]} ± σ`)))),
      h('tbody', {}, ...c.drift.windows.map((w) => h('tr', {},
        h('th', { scope: 'row', translate: 'no' }, `${w.first_cycle}–${w.last_cycle} (${w.cycles})`),
        h('td', {}, displayTime(w.first_time)), h('td', {}, displayTime(w.last_time)),
        h('td', { class: 'num' }, w.sigma0 === null ? '—' : f(w.sigma0, 2)),
        ...free.map((p) => h('td', { class: 'num' }, w.parameters ? `${f(w.parameters[p].estimate, 4)} ± ${f(w.parameters[p].sd, 4)}` : '—'))))))));
}
