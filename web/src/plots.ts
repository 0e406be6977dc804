import uPlot from 'uplot';
import 'uplot/dist/uPlot.min.css';
import type { CycleRow } from './csv';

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

/** Moves the selected-cycle marker without rebuilding the plots. */
export function setSelectedTime(t: number | null) {
  selT = t;
  for (const u of live) u.redraw(false, false);
}

export function destroyPlots() {
  while (live.length) live.pop()!.destroy();
}

export function drawPlots(container: HTMLElement, rows: CycleRow[], labels: { angles: string; yaw: string; pos: string }, selectedT: number | null, onPick?: (cycle: string) => void) {
  const width = Math.max(280, container.clientWidth - 8);
  destroyPlots();
  container.replaceChildren();
  selT = selectedT;
  if (rows.length === 0) return;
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

/** A scatter of (pitch, roll) samples on a canvas, with weight-0 samples in red. */
export function drawSamples(canvas: HTMLCanvasElement, pts: { x: number; y: number; bad: boolean }[]) {
  const ctx = canvas.getContext('2d');
  if (!ctx || pts.length === 0) return;
  const W = canvas.width, H = canvas.height, pad = 36;
  const xs = pts.map((p) => p.x), ys = pts.map((p) => p.y);
  const [x0, x1] = [Math.min(...xs), Math.max(...xs)];
  const [y0, y1] = [Math.min(...ys), Math.max(...ys)];
  const sx = (v: number) => pad + ((v - x0) / (x1 - x0 || 1)) * (W - 2 * pad);
  const sy = (v: number) => H - pad - ((v - y0) / (y1 - y0 || 1)) * (H - 2 * pad);
  ctx.clearRect(0, 0, W, H);
  ctx.strokeStyle = '#94a3b8';
  ctx.strokeRect(pad, pad, W - 2 * pad, H - 2 * pad);
  ctx.fillStyle = '#334155';
  ctx.font = '12px sans-serif';
  ctx.fillText(`pitch ${x0.toFixed(4)} … ${x1.toFixed(4)}°`, pad, H - 10);
  ctx.save();
  ctx.translate(12, H - pad);
  ctx.rotate(-Math.PI / 2);
  ctx.fillText(`roll ${y0.toFixed(4)} … ${y1.toFixed(4)}°`, 0, 0);
  ctx.restore();
  for (const p of pts) {
    ctx.fillStyle = p.bad ? '#dc2626' : '#1d4ed8';
    ctx.beginPath();
    ctx.arc(sx(p.x), sy(p.y), p.bad ? 4 : 3, 0, 2 * Math.PI);
    ctx.fill();
  }
}
