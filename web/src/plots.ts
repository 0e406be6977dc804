import uPlot from 'uplot';
import 'uplot/dist/uPlot.min.css';
import type { CycleRow } from './csv';
import { deviationData, type CycleAxis } from './viz';
import { HEAD_COLOR, TAIL_COLOR } from './guidance';

const COLORS = ['#1d4ed8', '#dc2626', '#059669', '#7c3aed', '#d97706', '#0891b2'];

export interface PlotSpec {
  title: string;
  series: { label: string; values: (number | null)[]; scale?: string }[];
}

export function plotSpecs(rows: CycleRow[], labels: { angles: string; yaw: string; pos: string }): { x: number[]; cycles: string[]; isTime: boolean; specs: PlotSpec[] } {
  const withT = rows.filter((r) => r.t !== null).sort((a, b) => a.t! - b.t!);
  const isoTime = withT.some((r) => /[T ]/.test(r.time));
  const x = withT.map((r) => r.t!);
  const first = withT.find((r) => r.tail && r.head);
  const d = (v: [number, number, number] | null, ref: [number, number, number] | null | undefined, i: number) =>
    v && ref ? (v[i] - ref[i]) * 1000 : null;
  return {
    x,
    cycles: withT.map((r) => r.cycle),
    isTime: isoTime,
    specs: [
      { title: labels.angles, series: [{ label: 'pitch', values: withT.map((r) => r.pitch) }, { label: 'roll', values: withT.map((r) => r.roll) }] },
      { title: labels.yaw, series: [{ label: 'yaw', values: withT.map((r) => r.yaw) }] },
      {
        title: labels.pos,
        series: [
          { label: 'tail ΔX', values: withT.map((r) => d(r.tail, first?.tail, 0)) },
          { label: 'tail ΔY →', values: withT.map((r) => d(r.tail, first?.tail, 1)), scale: 'y2' },
          { label: 'tail ΔZ', values: withT.map((r) => d(r.tail, first?.tail, 2)) },
          { label: 'head ΔX', values: withT.map((r) => d(r.head, first?.head, 0)) },
          { label: 'head ΔY →', values: withT.map((r) => d(r.head, first?.head, 1)), scale: 'y2' },
          { label: 'head ΔZ', values: withT.map((r) => d(r.head, first?.head, 2)) },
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
}

export interface AxisPlots {
  cycles: CycleAxis[];
  tolerance_mm: number;
  labels: { h: string; v: string; legend: string; summary: (which: 'h' | 'v', n: number, alarms: string[]) => string };
}

/** Deviation along chainage (tail and head) with the ±tolerance band shaded, alarm cycles ringed
 * in red and the selected cycle's shield (tail to head chainage) shaded in amber. */
function drawDeviation(container: HTMLElement, width: number, a: AxisPlots, which: 'h' | 'v', onPick?: (cycle: string) => void) {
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
  summary.textContent = a.labels.summary(which, new Set(d.cycleAt).size, alarms);
  box.append(cap, legend, summary);
  container.append(box);
  const chOf = (c: string | null) => {
    const ax = a.cycles.find((x) => x.cycle === c);
    return ax ? [ax.tail?.chainage_m, ax.head?.chainage_m].filter((v): v is number => v !== undefined) : [];
  };
  const opts: uPlot.Options = {
    width,
    height: 220,
    scales: { x: { time: false }, y: { range: () => d.range } },
    legend: { show: true },
    cursor: { drag: { x: true, y: false } },
    series: [
      { label: 'chainage (m)', value: (_u, v) => (v === null || v === undefined ? '—' : v.toFixed(3)) },
      { label: 'tail', stroke: TAIL_COLOR, width: 2, dash: [6, 4], spanGaps: true, points: { show: true, size: 6, fill: TAIL_COLOR }, value: (_u, v) => (v === null || v === undefined ? '—' : v.toFixed(1)) },
      { label: 'head', stroke: HEAD_COLOR, width: 2, spanGaps: true, points: { show: true, size: 6, fill: HEAD_COLOR }, value: (_u, v) => (v === null || v === undefined ? '—' : v.toFixed(1)) },
    ],
    axes: [{ label: 'chainage (m)', size: 44 }, { size: 56, label: 'mm' }],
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
        },
      ],
    },
  };
  const u = new uPlot(opts, [d.x, d.tail, d.head] as uPlot.AlignedData, box);
  if (onPick) {
    u.over.addEventListener('click', () => {
      const i = u.cursor.idx;
      if (i !== null && i !== undefined && d.cycleAt[i] !== undefined) onPick(d.cycleAt[i]);
    });
  }
  live.push(u);
}

export function drawPlots(container: HTMLElement, rows: CycleRow[], labels: { angles: string; yaw: string; pos: string }, selectedT: number | null, onPick?: (cycle: string) => void, axis?: AxisPlots | null, selectedCycle: string | null = null) {
  const width = Math.max(280, container.clientWidth - 8);
  destroyPlots();
  container.replaceChildren();
  selT = selectedT;
  selCycle = selectedCycle;
  if (rows.length === 0) return;
  if (axis && axis.cycles.length) {
    drawDeviation(container, width, axis, 'h', onPick);
    drawDeviation(container, width, axis, 'v', onPick);
  }
  const { x, cycles, isTime, specs } = plotSpecs(rows, labels);
  for (const spec of specs) {
    const box = document.createElement('figure');
    box.className = 'plot';
    const cap = document.createElement('figcaption');
    cap.textContent = spec.title;
    box.append(cap);
    container.append(box);
    const opts: uPlot.Options = {
      width,
      height: 200,
      scales: { x: { time: isTime }, y: {}, y2: {} },
      legend: { show: true },
      cursor: { drag: { x: true, y: false } },
      series: [
        { label: isTime ? 'time' : 't (s)' },
        ...spec.series.map((s, i) => ({ label: s.label, stroke: COLORS[i % COLORS.length], width: 1.5, points: { show: true, size: 4 }, spanGaps: false, scale: s.scale ?? 'y' })),
      ],
      axes: [{}, { size: 64, scale: 'y' }, ...(spec.series.some((s) => s.scale === 'y2') ? [{ side: 1, scale: 'y2', size: 64, grid: { show: false } }] : [])],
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
