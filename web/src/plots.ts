import uPlot from 'uplot';
import 'uplot/dist/uPlot.min.css';
import type { CycleRow } from './cycles';
import { deviationData, type CycleAxis } from './viz';
import { HEAD_COLOR, TAIL_COLOR } from './guidance';
import { tickLabel } from './timefmt';
import type { SteerCurve } from './steering';

/** Every text of the plots (legends, axis titles, the text alternative) in the UI language, and
 * the log's zone for the time axis (24-hour, never the device zone). */
export interface PlotText {
  angles: string; yaw: string; pos: string;
  pitch: string; roll: string; yawS: string;
  tailD: (axis: string) => string; headD: (axis: string) => string; right: string;
  /** the time axis title, e.g. "time (UTC+02:00)" */
  time: string;
  offsetMin: number;
  chainage: string; tail: string; head: string; mm: string;
  summary: (title: string, n: number, a: string, b: string, ranges: { s: string; lo: string; hi: string }[]) => string;
  canvas: (title: string) => string;
  /** an instant (or plain seconds) as shown in the legend and the text alternative */
  instant: (v: number) => string;
}

/** colours of the current theme (CSS custom properties) for what uPlot draws on its canvas */
function themeColors() {
  const cs = getComputedStyle(document.documentElement);
  const v = (k: string, d: string) => cs.getPropertyValue(k).trim() || d;
  return { ink: v('--ink', '#0f172a'), grid: v('--plot-grid', 'rgba(0,0,0,0.12)') };
}

/** names the canvas (role img + label) and links it to the figure's text summary */
function labelCanvas(box: HTMLElement, label: string, summaryId: string) {
  for (const c of box.querySelectorAll('canvas')) {
    c.setAttribute('role', 'img');
    c.setAttribute('aria-label', label);
    c.setAttribute('aria-describedby', summaryId);
  }
}
let figSeq = 0;

const COLORS = ['#1d4ed8', '#dc2626', '#059669', '#7c3aed', '#d97706', '#0891b2'];

export interface PlotSpec {
  title: string;
  series: { label: string; values: (number | null)[]; scale?: string }[];
}

export function plotSpecs(rows: CycleRow[], labels: Pick<PlotText, 'angles' | 'yaw' | 'pos'> & Partial<PlotText>): { x: number[]; cycles: string[]; isTime: boolean; specs: PlotSpec[] } {
  const withT = rows.filter((r) => r.t !== null).sort((a, b) => a.t! - b.t!);
  const isoTime = withT.some((r) => /[T ]/.test(r.time));
  const x = withT.map((r) => r.t!);
  const first = withT.find((r) => r.tail && r.head);
  const tailD = labels.tailD ?? ((a: string) => `tail Δ${a}`);
  const headD = labels.headD ?? ((a: string) => `head Δ${a}`);
  const d = (v: [number, number, number] | null, ref: [number, number, number] | null | undefined, i: number) =>
    v && ref ? (v[i] - ref[i]) * 1000 : null;
  return {
    x,
    cycles: withT.map((r) => r.cycle),
    isTime: isoTime,
    specs: [
      { title: labels.angles, series: [{ label: labels.pitch ?? 'pitch', values: withT.map((r) => r.pitch) }, { label: labels.roll ?? 'roll', values: withT.map((r) => r.roll) }] },
      { title: labels.yaw, series: [{ label: labels.yawS ?? 'yaw', values: withT.map((r) => r.yaw) }] },
      {
        title: labels.pos,
        series: [
          { label: tailD('X'), values: withT.map((r) => d(r.tail, first?.tail, 0)) },
          { label: `${tailD('Y')} →`, values: withT.map((r) => d(r.tail, first?.tail, 1)), scale: 'y2' },
          { label: tailD('Z'), values: withT.map((r) => d(r.tail, first?.tail, 2)) },
          { label: headD('X'), values: withT.map((r) => d(r.head, first?.head, 0)) },
          { label: `${headD('Y')} →`, values: withT.map((r) => d(r.head, first?.head, 1)), scale: 'y2' },
          { label: headD('Z'), values: withT.map((r) => d(r.head, first?.head, 2)) },
        ],
      },
    ],
  };
}

const live: uPlot[] = [];
let selT: number | null = null;
let selCycle: string | null = null;

/** Moves the selected-cycle markers without rebuilding the plots. */
export function setSelected(t: number | null, cycle: string | null) {
  selT = t;
  selCycle = cycle;
  for (const u of live) u.redraw(false, false);
}

export function destroyPlots() {
  while (live.length) live.pop()!.destroy();
  devLive.length = 0;
}

/** the deviation plots, for the steering curves */
const devLive: { u: uPlot; which: 'h' | 'v' }[] = [];
let selSteer: SteerCurve | null = null;

/** The selected cycle's prognosis and correction curve (dashed) in the deviation plots;
 * null removes them. */
export function setSteerCurve(c: SteerCurve | null) {
  selSteer = c;
  for (const { u } of devLive) u.redraw(false, false);
}

/** Draws the steering curves of one plane: the correction curve dashed (amber), the
 * prognosis dotted (head colour), both from the head's present position. */
function drawSteer(u: uPlot, which: 'h' | 'v') {
  const c = selSteer;
  if (!c) {
    const fig = u.root.parentElement;
    if (fig) delete fig.dataset.steerCycle;
    return;
  }
  const y0 = which === 'h' ? c.head.dev_mm.h : c.head.dev_mm.v;
  if (y0 === null) return;
  const ctx = u.ctx;
  const line = (pts: [number, number | null][], color: string, dash: number[]) => {
    ctx.strokeStyle = color;
    ctx.lineWidth = 2.5 * devicePixelRatio;
    ctx.setLineDash(dash.map((d) => d * devicePixelRatio));
    ctx.beginPath();
    let on = false;
    for (const [x, y] of pts) {
      if (y === null) { on = false; continue; }
      const px = u.valToPos(x, 'x', true), py = u.valToPos(y, 'y', true);
      if (on) ctx.lineTo(px, py); else ctx.moveTo(px, py);
      on = true;
    }
    ctx.stroke();
  };
  // what is drawn, for tests and tools: the cycle and the correction curve's deviations (mm)
  const fig = u.root.parentElement;
  if (fig) {
    fig.dataset.steerCycle = c.cycle;
    fig.dataset.steerCorr = c.correction.map((p) => String(which === 'h' ? p.h : p.v)).join(' ');
    fig.dataset.steerProg = c.prognosis.map((p) => String(which === 'h' ? p.h : p.v)).join(' ');
  }
  ctx.save();
  ctx.beginPath();
  ctx.rect(u.bbox.left, u.bbox.top, u.bbox.width, u.bbox.height);
  ctx.clip();
  line([[c.head.chainage_m, y0], ...c.prognosis.map((p): [number, number | null] => [p.chainage_m, which === 'h' ? p.h : p.v])], HEAD_COLOR, [2, 4]);
  line([[c.head.chainage_m, y0], ...c.correction.map((p): [number, number | null] => [p.chainage_m, which === 'h' ? p.h : p.v])], '#b45309', [10, 6]);
  ctx.restore();
}

export interface AxisPlots {
  cycles: CycleAxis[];
  tolerance_mm: number;
  labels: { h: string; v: string; legend: string; summary: (which: 'h' | 'v', n: number, alarms: string[]) => string; steer?: string };
  /** the steering horizon (m): the chainage axis reaches this far beyond the last cycle */
  horizon_m?: number;
}

/** Deviation along chainage (tail and head) with the ±tolerance band shaded, alarm cycles ringed
 * in red and the selected cycle's shield (tail to head chainage) shaded in amber. */
function drawDeviation(container: HTMLElement, width: number, a: AxisPlots, which: 'h' | 'v', text: PlotText, onPick?: (cycle: string) => void) {
  const d = deviationData(a.cycles, which, a.tolerance_mm);
  if (d.x.length === 0) return;
  const box = document.createElement('figure');
  box.className = 'plot dev';
  box.dataset.which = which;
  const cap = document.createElement('figcaption');
  cap.textContent = which === 'h' ? a.labels.h : a.labels.v;
  const legend = document.createElement('p');
  legend.className = 'dev-legend';
  legend.textContent = a.labels.legend;
  const alarms = [...new Set(d.alarmIdx.map((i) => d.cycleAt[i]))];
  const summary = document.createElement('p');
  summary.className = 'sr-only';
  summary.id = `plot-sum-${++figSeq}`;
  summary.textContent = a.labels.summary(which, new Set(d.cycleAt).size, alarms);
  box.append(cap, legend, summary);
  const col = themeColors();
  container.append(box);
  const chOf = (c: string | null) => {
    const ax = a.cycles.find((x) => x.cycle === c);
    return ax ? [ax.tail?.chainage_m, ax.head?.chainage_m].filter((v): v is number => v !== undefined) : [];
  };
  const opts: uPlot.Options = {
    width,
    height: 220,
    // the chainage axis reaches the steering horizon beyond the last cycle (auto-ranging only:
    // a zoom keeps what the user chose)
    // (and a 2 % margin on the left, so that the first cycle is not on the frame)
    scales: { x: { time: false, range: (_u, min, max) => {
      if (min !== d.x[0] || max !== d.x[d.x.length - 1] || !a.horizon_m) return [min, max];
      const hi = max + a.horizon_m;
      return [min - 0.02 * (hi - min), hi];
    } }, y: { range: () => d.range } },
    legend: { show: true },
    cursor: { drag: { x: true, y: false } },
    series: [
      { label: text.chainage, value: (_u, v) => (v === null || v === undefined ? '—' : v.toFixed(3)) },
      { label: text.tail, stroke: TAIL_COLOR, width: 2, dash: [6, 4], spanGaps: true, points: { show: true, size: 6, fill: TAIL_COLOR }, value: (_u, v) => (v === null || v === undefined ? '—' : v.toFixed(1)) },
      { label: text.head, stroke: HEAD_COLOR, width: 2, spanGaps: true, points: { show: true, size: 6, fill: HEAD_COLOR }, value: (_u, v) => (v === null || v === undefined ? '—' : v.toFixed(1)) },
    ],
    axes: [{ label: text.chainage, size: 44, stroke: col.ink, grid: { stroke: col.grid } }, { size: 56, label: text.mm, stroke: col.ink, grid: { stroke: col.grid } }],
    hooks: {
      drawAxes: [
        (u: uPlot) => {
          const ctx = u.ctx;
          const yTop = u.valToPos(d.band[1], 'y', true), yBot = u.valToPos(d.band[0], 'y', true);
          ctx.save();
          ctx.fillStyle = 'rgba(4,120,87,0.13)';
          ctx.fillRect(u.bbox.left, yTop, u.bbox.width, yBot - yTop);
          ctx.strokeStyle = '#047857';
          ctx.lineWidth = 1.5 * devicePixelRatio;
          ctx.setLineDash([8 * devicePixelRatio, 4 * devicePixelRatio]);
          for (const y of [yTop, yBot]) {
            ctx.beginPath();
            ctx.moveTo(u.bbox.left, y);
            ctx.lineTo(u.bbox.left + u.bbox.width, y);
            ctx.stroke();
          }
          ctx.setLineDash([]);
          ctx.strokeStyle = '#64748b';
          ctx.lineWidth = 1 * devicePixelRatio;
          const y0 = u.valToPos(0, 'y', true);
          ctx.beginPath();
          ctx.moveTo(u.bbox.left, y0);
          ctx.lineTo(u.bbox.left + u.bbox.width, y0);
          ctx.stroke();
          // the selected cycle: its shield from tail to head chainage
          const ch = chOf(selCycle);
          if (ch.length) {
            const xs = ch.map((c) => u.valToPos(c, 'x', true));
            const xa = Math.min(...xs), xb = Math.max(...xs);
            ctx.fillStyle = 'rgba(245,158,11,0.28)';
            ctx.fillRect(xa - 2 * devicePixelRatio, u.bbox.top, xb - xa + 4 * devicePixelRatio, u.bbox.height);
            ctx.strokeStyle = '#b45309';
            ctx.lineWidth = 2 * devicePixelRatio;
            for (const x of xs) {
              ctx.beginPath();
              ctx.moveTo(x, u.bbox.top);
              ctx.lineTo(x, u.bbox.top + u.bbox.height);
              ctx.stroke();
            }
          }
          ctx.restore();
        },
      ],
      draw: [
        (u: uPlot) => {
          const ctx = u.ctx;
          ctx.save();
          ctx.strokeStyle = '#dc2626';
          ctx.lineWidth = 2.5 * devicePixelRatio;
          for (const i of d.alarmIdx) {
            const v = d.head[i] ?? d.tail[i];
            if (v === null) continue;
            const x = u.valToPos(d.x[i], 'x', true), y = u.valToPos(v, 'y', true);
            ctx.beginPath();
            ctx.arc(x, y, 7 * devicePixelRatio, 0, 2 * Math.PI);
            ctx.stroke();
          }
          ctx.restore();
          drawSteer(u, which);
        },
      ],
    },
  };
  if (a.labels.steer) {
    const sl = document.createElement('p');
    sl.className = 'dev-legend steer-legend';
    sl.textContent = a.labels.steer;
    box.insertBefore(sl, summary);
  }
  const u = new uPlot(opts, [d.x, d.tail, d.head] as uPlot.AlignedData, box);
  devLive.push({ u, which });
  labelCanvas(box, text.canvas(cap.textContent ?? ''), summary.id);
  if (onPick) {
    u.over.addEventListener('click', () => {
      const i = u.cursor.idx;
      if (i !== null && i !== undefined && d.cycleAt[i] !== undefined) onPick(d.cycleAt[i]);
    });
  }
  live.push(u);
}

export function drawPlots(container: HTMLElement, rows: CycleRow[], labels: PlotText, selectedT: number | null, onPick?: (cycle: string) => void, axis?: AxisPlots | null, selectedCycle: string | null = null) {
  const width = Math.max(280, container.clientWidth - 8);
  destroyPlots();
  container.replaceChildren();
  selT = selectedT;
  selCycle = selectedCycle;
  if (rows.length === 0) return;
  if (axis && axis.cycles.length) {
    drawDeviation(container, width, axis, 'h', labels, onPick);
    drawDeviation(container, width, axis, 'v', labels, onPick);
  }
  const { x, cycles, isTime, specs } = plotSpecs(rows, labels);
  const col = themeColors();
  const span = x.length ? x[x.length - 1] - x[0] : 0;
  const off = labels.offsetMin;
  // uPlot picks "nice" time ticks from the Date's local fields: a Date shifted so that its local
  // fields are the log zone's wall clock (the labels themselves come from tickLabel, 24-hour)
  const tzDate = (ts: number) => {
    const d = new Date((ts + off * 60) * 1000);
    return new Date(d.getTime() + d.getTimezoneOffset() * 60000);
  };
  for (const spec of specs) {
    const box = document.createElement('figure');
    box.className = 'plot';
    const cap = document.createElement('figcaption');
    cap.textContent = spec.title;
    const summary = document.createElement('p');
    summary.className = 'sr-only';
    summary.id = `plot-sum-${++figSeq}`;
    const ranges = spec.series.map((s) => {
      const v = s.values.filter((q): q is number => q !== null && Number.isFinite(q));
      const dec = spec.title === labels.pos ? 1 : 4;
      return { s: s.label.replace(/ →$/, ''), lo: v.length ? Math.min(...v).toFixed(dec) : '—', hi: v.length ? Math.max(...v).toFixed(dec) : '—' };
    });
    summary.textContent = labels.summary(spec.title, x.length, x.length ? labels.instant(x[0]) : '—', x.length ? labels.instant(x[x.length - 1]) : '—', ranges);
    box.append(cap, summary);
    container.append(box);
    const axisStyle = { stroke: col.ink, grid: { stroke: col.grid }, ticks: { stroke: col.grid } };
    const opts: uPlot.Options = {
      width,
      height: 200,
      ...(isTime ? { tzDate } : {}),
      scales: { x: { time: isTime }, y: {}, y2: {} },
      legend: { show: true },
      cursor: { drag: { x: true, y: false } },
      series: [
        { label: labels.time, value: (_u: uPlot, v: number | null) => (v === null || v === undefined ? '—' : labels.instant(v)) },
        ...spec.series.map((s, i) => ({ label: s.label, stroke: COLORS[i % COLORS.length], width: 1.5, points: { show: true, size: 4 }, spanGaps: false, scale: s.scale ?? 'y' })),
      ],
      axes: [
        { ...axisStyle, label: labels.time, ...(isTime ? { values: (_u: uPlot, splits: number[]) => splits.map((v) => tickLabel(v, off, span)) } : {}) },
        { ...axisStyle, size: 64, scale: 'y' },
        ...(spec.series.some((s) => s.scale === 'y2') ? [{ ...axisStyle, side: 1, scale: 'y2', size: 64, grid: { show: false } }] : []),
      ],
      hooks: {
        draw: [
          (u: uPlot) => {
            if (selT === null) return;
            const px = u.valToPos(selT, 'x', true);
            const ctx = u.ctx;
            ctx.save();
            ctx.strokeStyle = '#f59e0b';
            ctx.lineWidth = 2;
            ctx.beginPath();
            ctx.moveTo(px, u.bbox.top);
            ctx.lineTo(px, u.bbox.top + u.bbox.height);
            ctx.stroke();
            ctx.restore();
          },
        ],
      },
    };
    const data = [x, ...spec.series.map((s) => s.values)] as uPlot.AlignedData;
    const u = new uPlot(opts, data, box);
    labelCanvas(box, labels.canvas(spec.title), summary.id);
    if (onPick) {
      // a tap on a plot selects the nearest cycle
      u.over.addEventListener('click', () => {
        const i = u.cursor.idx;
        if (i !== null && i !== undefined && cycles[i] !== undefined) onPick(cycles[i]);
      });
    }
    live.push(u);
  }
}
