// The Results tab: guidance (latest cycle, age), the cycle table (filters, sorting, paging, one tab
// stop with arrow keys), the residuals and inclinometer cloud of the selected cycle, and the plots.
import { h, clear } from './dom';
import { t, fmt, errorStatus, failureText, type Key } from './i18n';
import type { CoreMessage } from './core';
import { type AxisRow, type CycleRow } from './cycles';
import { sortCycles, toggleSort, type SortKey } from './table';
import { latestCycle, age, filterRows, type FilterMode } from './state';
import { formatInstant, parseLogTime, runZone } from './timefmt';
import { type CycleDetail } from './results';
import type { AxisPlots, PlotText } from './plots';
import { loadPlots, plotsModule, plotsNow, prefetchPlots, setSelected } from './plot-loader';
import { type Report } from './viz';
import { defaults } from './project';
import { renderGuidance } from './guidance';
import { renderCloud } from './cloud';
import { attachSteering, renderRingCard } from './view-steering';
import { S, engine, app, live, saveUi, keepFocus, panels } from './app';

// ---------------------------------------------------------------- results

export const COLS: { key: SortKey | null; label: Key; cls?: string }[] = [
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

export let plotBox: HTMLElement | null = null;

/** the column header of the time: the log's zone, when all ISO times share one */
export function timeLabel(): string {
  const z = rowsZone();
  return z && !z.mixed ? t('results.timeZone', { zone: z.zone }) : t('results.time');
}

export function sortHeader(c: (typeof COLS)[number]) {
  const label = c.key === 'time' ? timeLabel() : t(c.label);
  if (!c.key) return h('th', { scope: 'col', class: c.cls }, label);
  const on = S.sort.key === c.key;
  return h('th', { scope: 'col', class: c.cls, 'aria-sort': on ? (S.sort.dir === 'asc' ? 'ascending' : 'descending') : 'none' },
    h('button', { type: 'button', class: 'sort', id: `sort-${c.key}`, onclick: () => { S.sort = toggleSort(S.sort, c.key!); S.page = 0; keepFocus(rerenderTable); } },
      label, h('span', { class: 'arrow', 'aria-hidden': 'true' }, on ? (S.sort.dir === 'asc' ? '▲' : '▼') : '↕')));
}

export function axisCells(r: CycleRow) {
  const n = (k: Exclude<keyof AxisRow, 'alarm'>, d: number) => {
    const v = r.axis?.[k];
    return v === undefined || v === null ? '' : v.toFixed(d);
  };
  const pair = (a: Exclude<keyof AxisRow, 'alarm'>, b: Exclude<keyof AxisRow, 'alarm'>) => h('span', { class: 'stack' }, h('span', {}, n(a, 1)), h('span', {}, n(b, 1)));
  return [
    h('td', { class: 'num' }, h('span', { class: 'stack' }, h('span', {}, n('chainage_tail_m', 3)), h('span', {}, n('chainage_head_m', 3)))),
    h('td', { class: 'num' }, pair('hdev_tail_mm', 'vdev_tail_mm')),
    h('td', { class: 'num' }, pair('hdev_head_mm', 'vdev_head_mm')),
    h('td', { class: 'num' }, r.axis?.alarm === true ? h('span', { class: 'chip error' }, t('results.alarmOn')) : r.axis?.alarm === false ? '0' : ''),
  ];
}

export function chip(kind: string, status: string, reason: CoreMessage | null = null) {
  const text = kind === 'error' ? errorStatus(status, reason) : t(`status.${kind}` as Key);
  return h('span', { class: `chip ${kind}`, title: text }, text);
}

export const stack = (v: [number, number, number] | null, d: number) => (v ? h('span', { class: 'stack' }, ...v.map((x) => h('span', {}, fmt(x, d)))) : '');

/** the table's time: ISO-like in the log's zone (the zone in the header; after the time when
 * the run mixes zones) */
export function cellTime(s: string, mixed: boolean) {
  const p = parseLogTime(s);
  if (!p) return s;
  // date above the time: a narrow column on portrait screens
  return h('span', { class: 'stack' }, h('span', { class: 'date' }, p.date), ' ', h('span', {}, mixed ? `${p.time} ${p.zone}` : p.time));
}

/** Tables longer than this are shown a page at a time. */
export const PAGE_ABOVE = 2000;
export const PAGE_ROWS = 250;
/** rows built per main-thread task */
const ROWS_PER_TASK = 50;
export let shownRows: CycleRow[] = [];

export function cycleRow(r: CycleRow, axis: boolean, mixed: boolean, stop: boolean) {
  // one tab stop for the whole table (roving tabindex): the arrow keys move between the cycles
  return h('tr', { class: `${r.kind}${r.cycle === S.selected ? ' selected' : ''}`, 'data-cycle': r.cycle },
    h('td', {}, h('button', { type: 'button', class: 'cyc', tabindex: stop ? 0 : -1, 'aria-pressed': String(r.cycle === S.selected), onclick: () => selectCycle(r.cycle) }, r.cycle)),
    h('td', { title: r.time, class: 'c-time', translate: 'no' }, cellTime(r.time, mixed)),
    h('td', {}, chip(r.kind, r.status, r.reason), r.excluded ? h('span', { class: 'excl' }, ` −${r.excluded}`) : null),
    // with a design axis its columns come right after the status: what a crew steers by
    ...(axis ? axisCells(r) : []),
    h('td', { class: 'num' }, fmt(r.pitch, 5)),
    h('td', { class: 'num' }, fmt(r.roll, 5)),
    h('td', { class: 'num' }, fmt(r.yaw, 5)),
    h('td', { class: 'num' }, fmt(r.sigma0, 3)),
    h('td', { class: `num${(r.flagged ?? 0) > 0 ? ' hot' : ''}` }, r.flagged === null ? '' : String(r.flagged)),
    h('td', { class: 'num' }, stack(r.tail, 4)),
    h('td', { class: 'num' }, stack(r.head, 4)),
    h('td', { class: 'num' }, stack(r.sdTail, 2)),
    h('td', { class: 'num' }, stack(r.sdHead, 2)),
    h('td', { class: 'num' }, r.prisms === null ? '' : String(r.prisms)),
    h('td', { class: 'num' }, r.inclSamples === null ? '' : String(r.inclSamples) + (r.inclRejected !== null ? ` (−${r.inclRejected})` : '')));
}

/** The results table card (sorted, filtered, and paged when long). */
/** Arrow keys, Home/End and Page Up/Down move the focus between the cycle buttons of the table. */
export function tableKeys(e: KeyboardEvent) {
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

/** The zone of the shown run's times (one scan of its rows, kept while the rows are the same). */
let zoneCache: { rows: readonly CycleRow[]; zone: ReturnType<typeof runZone> } | null = null;
function rowsZone() {
  if (zoneCache?.rows !== S.rows) zoneCache = { rows: S.rows, zone: runZone(S.rows.map((r) => r.time)) };
  return zoneCache.zone;
}

export function renderTableCard() {
  const shown = sortCycles(filterRows(S.rows, S.filter), S.sort);
  shownRows = shown;
  const paged = shown.length > PAGE_ABOVE;
  if (!paged || S.page >= shown.length || S.page < 0) S.page = 0;
  const from = paged ? S.page : 0;
  const to = paged ? Math.min(shown.length, from + PAGE_ROWS) : shown.length;
  const axis = S.rows.some((r) => r.axis !== null);
  const axisHead = axis ? (['results.chainage', 'results.devTail', 'results.devHead', 'results.alarm'] as Key[]).map((k) => h('th', { scope: 'col', class: 'num' }, t(k))) : [];
  const head = h('tr', {}, ...COLS.slice(0, 3).map(sortHeader), ...axisHead, ...COLS.slice(3).map(sortHeader));
  const body = h('tbody', { onkeydown: tableKeys as EventListener });
  const mixed = rowsZone()?.mixed ?? false;
  const stopAt = shown.slice(from, to).some((r) => r.cycle === S.selected) ? S.selected : shown[from]?.cycle;
  // a page's rows in slices, each in its own task: a tablet's main thread is never blocked long
  const slice = (a: number) => {
    if (a > from && !body.isConnected) return; // the table was redrawn meanwhile
    const b = Math.min(to, a + ROWS_PER_TASK);
    for (let i = a; i < b; i++) body.append(cycleRow(shown[i], axis, mixed, shown[i].cycle === stopAt));
    if (b < to) setTimeout(() => slice(b), 0);
  };
  slice(from);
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

export function filterSelect() {
  const sel = h('select', { id: 'filter', onchange: (e: Event) => { S.filter = (e.target as HTMLSelectElement).value as FilterMode; S.page = 0; saveUi(); keepFocus(rerenderTable); } },
    ...(['all', 'problem', 'alarm'] as const).map((k) => h('option', { value: k }, t(`results.filter.${k}` as Key))));
  sel.value = S.filter;
  return h('div', { class: 'field inline' }, h('label', { for: 'filter' }, t('results.filter')), sel);
}

/** only the table (sorting, filtering, paging): the plots stay */
export function rerenderTable() {
  const card = panels.results.querySelector('.table-card');
  if (card) card.replaceWith(renderTableCard());
  else renderResults();
}

export function renderResults() {
  if (!S.out) {
    clear(panels.results, S.failed ? h('p', { class: 'card note error' }, t('results.failed', { msg: failureText(S.failed) })) : h('p', { class: 'card muted' }, t('results.none')));
    return;
  }
  plotBox = h('div', { class: 'plots' });
  const m = (name: string, f: () => Node) => {
    const t0 = performance.now();
    const n = f();
    performance.measure(`shieldpose:${name}`, { start: t0, end: performance.now() });
    return n;
  };
  clear(panels.results,
    S.outExample ? h('p', { class: 'note example' }, h('span', { class: 'badge example' }, t('example.badge')), ' ', t('example.note')) : null,
    h('div', { class: 'guide-slot' }, m('guidance', renderGuidanceBox)),
    m('table', renderTableCard),
    h('div', { class: 'residual-slot' }, m('residuals', renderResidualBox)),
    h('div', { class: 'card' }, plotBox),
    renderRingCard(S.out.rings, tolerance(report())));
  if (S.tab === 'results') renderPlots();
}

export function selectCycle(c: string, focus = true, follow = c === latestCycle(S.rows)?.cycle) {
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
export function cycleDetail(c: string): CycleDetail | Promise<CycleDetail | null> | null {
  const out = S.out;
  if (!out) return null;
  const d = out.details.get(c);
  if (d) return d;
  return engine.detail(out.key, c, out.table).then((x) => {
    if (x && S.out === out) {
      // a few recent cycles stay (a long run's details are not all kept here)
      if (out.details.size >= 64 && out.rows.length > 2000) out.details.delete(out.details.keys().next().value!);
      out.details.set(c, x);
    }
    return x;
  });
}

export function renderResidualBox() {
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
export function obsText(o: string) {
  const m = /^incl\.(pitch|roll)$/.exec(o);
  if (m) return t(m[1] === 'pitch' ? 'obs.inclPitch' : 'obs.inclRoll');
  return h('span', { translate: 'no' }, o);
}

/** redundancy numbers below this: the observation is hardly checked by the others (formats.md
 * 1.1 "HTML report"; crate/src/reliability.rs WARN_REDUNDANCY) */
export const WARN_REDUNDANCY = 0.01;

/** decimals of an observation's residual and MDB in the residual table */
export const obsDecimals = (unit: string) => (unit === 'deg' ? 8 : 3);
export const mdbDecimals = (unit: string) => (unit === 'deg' ? 5 : 2);

function globalLine(c: string) {
  const g = report()?.byCycle.get(c)?.quality?.global;
  if (!g) return null;
  return h('p', { class: `global-test ${g.passed ? 'passed' : 'failed'}` },
    t('quality.global', { s2: fmt(g.sigma0_sq, 3), lo: fmt(g.lower, 3), hi: fmt(g.upper, 3), r: String(g.redundancy) }), ' ',
    h('span', { class: `chip ${g.passed ? 'ok' : 'error'}` }, t(g.passed ? 'quality.passed' : 'quality.failed')));
}

export function residualCard(c: string, d: CycleDetail | null) {
  const rows = d?.residuals ?? [];
  const box = h('div', { class: 'card residuals' }, h('h2', {}, t('results.residuals', { c })));
  const gl = globalLine(c);
  if (gl) box.append(gl);
  const unchecked = rows.filter((r) => !r.excluded && r.redundancy !== null && r.redundancy < WARN_REDUNDANCY);
  if (unchecked.length) {
    box.append(h('p', { class: 'note error unchecked', role: 'note' }, t('quality.unchecked', { n: String(unchecked.length), r: String(WARN_REDUNDANCY) }), ' ',
      ...unchecked.flatMap((r, i) => [i ? t('quality.sep') : '', obsText(r.observation)])));
  }
  const heads: [Key, boolean][] = [['results.observation', false], ['results.unit', false], ['results.residual', true], ['results.w', true], ['results.redundancy', true],
    ['quality.mdb', true], ['quality.extTail', true], ['quality.extHead', true], ['results.flagged', false]];
  if (!rows.length) box.append(h('p', { class: 'muted' }, t('results.noResiduals')));
  else box.append(h('div', { class: 'scroll' }, h('table', { class: 'mini', 'aria-label': t('results.residualsTable') },
    h('thead', {}, h('tr', {}, ...heads.map(([k, num]) => h('th', { scope: 'col', class: num ? 'num' : null }, t(k))))),
    h('tbody', {}, ...rows.map((r) => h('tr', { class: r.flagged ? 'flagged' : '' },
      h('th', { scope: 'row' }, obsText(r.observation)), h('td', {}, r.unit === 'deg' ? '°' : r.unit),
      h('td', { class: 'num' }, fmt(r.residual, obsDecimals(r.unit))),
      h('td', { class: 'num' }, fmt(r.w, 3)),
      h('td', { class: `num${unchecked.includes(r) ? ' low-r' : ''}` }, fmt(r.redundancy, 4)),
      h('td', { class: 'num mdb' }, fmt(r.mdb, mdbDecimals(r.unit))),
      h('td', { class: 'num' }, fmt(r.extTail, 2)),
      h('td', { class: 'num' }, fmt(r.extHead, 2)),
      h('td', {}, r.excluded ? h('span', { class: 'chip error' }, t('results.excludedObs')) : r.flagged ? h('span', { class: 'chip prism-excluded' }, t('results.flaggedObs'))
        : unchecked.includes(r) ? h('span', { class: 'chip prism-excluded' }, t('quality.uncheckedChip')) : '')))))));
  const q = report()?.byCycle.get(c)?.quality;
  if (rows.length && q && q.critical !== null && q.delta0 !== null) box.append(h('p', { class: 'legend muted mdb-legend' }, t('quality.legend', { c: fmt(q.critical, 3), d0: fmt(q.delta0, 4), alpha: q.alpha === null ? '—' : String(q.alpha) })));
  const info = report()?.byCycle.get(c);
  if (info?.robust) box.append(renderCloud(c, { ...info.robust, samples: d?.samples ?? null, weights: d?.weights ?? null }));
  else if (info && info.status !== 'prisms-only' && !info.status.startsWith('error')) box.append(renderCloud(c, null));
  return box;
}

export function report(): Report | null {
  return S.report;
}

/** The alarm tolerance of the run (the core's report), null when no design axis was used. */
export function tolerance(rep: Report | null): number | null {
  if (!rep) return null;
  if (rep.axis) return rep.axis.tolerance_mm;
  // an older core without the design_axis summary: the cycles still tell
  return rep.cycles.some((c) => c.axis) ? S.project.design_axis?.tolerance_mm ?? defaults().tolerance_mm : null;
}

export function renderGuidanceBox() {
  const rep = report();
  const info = S.selected ? rep?.byCycle.get(S.selected) ?? null : null;
  const card = renderGuidance(info, tolerance(rep));
  card.querySelector('.guide-head')?.after(guideBar());
  attachSteering(card, info, tolerance(rep));
  return card;
}

/** The guidance's time line: the selected cycle's time, the "Latest" button and the age of the
 * last cycle (in the log's zone, against the device clock). */
export function guideBar() {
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

export function axisPlots(): AxisPlots | null {
  const rep = report();
  const tol = tolerance(rep);
  if (!rep || tol === null) return null;
  return {
    cycles: rep.cycles.flatMap((c) => (c.axis ? [c.axis] : [])),
    tolerance_mm: tol,
    labels: {
      h: t('results.plotDevH'), v: t('results.plotDevV'), legend: t('results.devLegend', { tol: String(tol) }),
      summary: (w, n, a) => t('results.devSummary', { w: t(w === 'h' ? 'results.devSummaryH' : 'results.devSummaryV'), n, tol: String(tol), a: a.length ? a.join(', ') : t('results.devNone') }),
      steer: t('steer.plotLegend'),
    },
    horizon_m: (S.project.steering?.ring_length_m ?? 1.5) * (S.project.steering?.ahead_rings ?? 5),
  };
}

/** Every text of the plots in the UI language, and the log's zone for the time axis. */
export function plotText(): PlotText {
  const z = rowsZone();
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

export let plotRaf = 0;
/** the plot container last drawn into, and at what width: a tap on the selected tab or a
 * resize of a few pixels does not rebuild the plots */
export let drawnBox: HTMLElement | null = null;
export function renderPlots(force = false) {
  cancelAnimationFrame(plotRaf);
  plotRaf = requestAnimationFrame(() => drawPlotsNow(force));
}

/** renderPlots' drawing, in this task. */
function drawPlotsNow(force: boolean) {
  if (!plotBox || S.tab !== 'results' || !S.rows.length) return;
  const plots = plotsModule();
  if (!plots) {
    whenNear(plotBox);
    return;
  }
  if (!force && drawnBox === plotBox && Math.abs(app.clientWidth - lastW) <= 20) return;
  drawnBox = plotBox;
  lastW = app.clientWidth;
  const sel = S.rows.find((r) => r.cycle === S.selected)?.t ?? null;
  plots.drawPlots(plotBox, S.rows, plotText(), sel, (c) => selectCycle(c, false), axisPlots(), S.selected);
}

// The browser's own print (Ctrl+P, the menu): it cannot wait for the plots' chunk, so the chunk is
// fetched at idle once results are shown (whenNear) and the plots are drawn here at once. (The
// Print button loads and draws them before it prints: main.ts printResults.)
window.addEventListener('beforeprint', () => {
  if (plotBox && plotsNow() && drawnBox !== plotBox) drawPlotsNow(true);
});

let nearBox: IntersectionObserver | null = null;
/** Loads the plots' chunk (plot-loader.ts) when the plot card comes within 300 px of the
 * viewport, then draws. */
function whenNear(box: HTMLElement) {
  if ('requestIdleCallback' in window) requestIdleCallback(() => prefetchPlots());
  else setTimeout(() => prefetchPlots(), 200);
  nearBox?.disconnect();
  nearBox = new IntersectionObserver((entries) => {
    if (!entries.some((e) => e.isIntersecting)) return;
    nearBox?.disconnect();
    nearBox = null;
    void loadPlots().then(() => renderPlots(true), () => { /* the next render tries again */ });
  }, { rootMargin: '300px 0px' });
  nearBox.observe(box);
}

/** The plots drawn whether seen or not (before printing): loads their chunk, then draws in the
 * next frame. */
export async function ensurePlots() {
  await loadPlots().catch(() => { /* printed without plots */ });
  renderPlots(true);
}
export let lastW = 0;
new ResizeObserver(() => {
  if (Math.abs(app.clientWidth - lastW) > 20) renderPlots(true);
}).observe(app);

/** the plots are to be drawn anew next time (they were destroyed) */
export function forgetPlots() {
  drawnBox = null;
}
