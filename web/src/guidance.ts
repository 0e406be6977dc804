// The guidance view of one cycle: the classic TBM crosshair (hand-drawn SVG) with the tolerance
// square, head and tail marks with their σ, the tail→head line, and a large attitude readout.
import { h, s } from './dom';
import { t, fmt } from './i18n';
import { guidanceGeometry, niceCeil, pathOf, planEllipsePoints, signed, type CycleInfo, type Mark } from './viz';

export const HEAD_COLOR = '#1d4ed8';
export const TAIL_COLOR = '#7c3aed';

function errorBars(m: Mark, color: string) {
  const cap = 6;
  const ex = Math.max(m.ex, 0), ey = Math.max(m.ey, 0);
  return s('g', { stroke: color, 'stroke-width': 2.5, 'stroke-linecap': 'round' },
    s('line', { x1: m.x - ex, y1: m.y, x2: m.x + ex, y2: m.y }),
    s('line', { x1: m.x - ex, y1: m.y - cap, x2: m.x - ex, y2: m.y + cap }),
    s('line', { x1: m.x + ex, y1: m.y - cap, x2: m.x + ex, y2: m.y + cap }),
    s('line', { x1: m.x, y1: m.y - ey, x2: m.x, y2: m.y + ey }),
    s('line', { x1: m.x - cap, y1: m.y - ey, x2: m.x + cap, y2: m.y - ey }),
    s('line', { x1: m.x - cap, y1: m.y + ey, x2: m.x + cap, y2: m.y + ey }));
}

/** The accessible summary of the crosshair: every number that it shows. */
export function guidanceLabel(c: CycleInfo, tol: number): string {
  const a = c.axis;
  const parts = [t('guide.aria', { c: c.cycle })];
  const one = (key: 'guide.head' | 'guide.tail', d: NonNullable<CycleInfo['axis']>['head']) =>
    d ? t('guide.ariaMark', { m: t(key), ch: d.chainage_m.toFixed(3), h: signed(d.hdev_mm), v: signed(d.vdev_mm), sh: d.sd_hdev_mm.toFixed(1), sv: d.sd_vdev_mm.toFixed(1) })
      : t('guide.ariaOutside', { m: t(key) });
  if (a) parts.push(one('guide.head', a.head), one('guide.tail', a.tail));
  parts.push(t('guide.ariaTol', { tol: String(tol) }));
  if (a?.alarm) parts.push(t('guide.alarm'));
  return parts.join('; ') + '.';
}

function crosshair(c: CycleInfo, tol: number): SVGElement {
  const a = c.axis!;
  const g = guidanceGeometry(a.tail, a.head, tol);
  const { size, cx, cy, scale } = g;
  const lo = cx - g.half_mm * scale, hi = cx + g.half_mm * scale;
  const alarm = a.alarm === true;
  const svg = s('svg', { viewBox: `0 0 ${size} ${size}`, class: 'guide-svg', role: 'img', 'aria-label': guidanceLabel(c, tol), 'font-family': 'system-ui, sans-serif' });
  svg.append(s('rect', { x: 0, y: 0, width: size, height: size, fill: '#ffffff', class: 'g-bg' }));
  // tolerance square (the alarm criterion: |hdev| or |vdev| above the tolerance)
  svg.append(s('rect', { x: cx - g.tol_px, y: cy - g.tol_px, width: 2 * g.tol_px, height: 2 * g.tol_px, fill: alarm ? '#fee2e2' : '#dcfce7', stroke: alarm ? '#b91c1c' : '#047857', 'stroke-width': 3, class: alarm ? 'g-tol alarm' : 'g-tol' }));
  // grid and axes
  const grid = s('g', { stroke: '#94a3b8', 'stroke-width': 1 });
  for (const v of g.ticks_mm) {
    const p = v * scale;
    grid.append(s('line', { x1: cx + p, y1: lo, x2: cx + p, y2: hi, 'stroke-dasharray': '3 5' }), s('line', { x1: lo, y1: cy - p, x2: hi, y2: cy - p, 'stroke-dasharray': '3 5' }));
  }
  svg.append(grid,
    s('line', { x1: lo, y1: cy, x2: hi, y2: cy, stroke: '#0f172a', 'stroke-width': 2, class: 'g-axis' }),
    s('line', { x1: cx, y1: lo, x2: cx, y2: hi, stroke: '#0f172a', 'stroke-width': 2, class: 'g-axis' }));
  const lab = s('g', { 'font-size': 14, fill: '#334155', class: 'g-muted' });
  for (const v of g.ticks_mm) {
    const p = v * scale, txt = signed(v, Number.isInteger(v) ? 0 : 1);
    lab.append(s('text', { x: cx + p, y: size - 24, 'text-anchor': 'middle' }, txt));
    lab.append(s('text', { x: lo - 4, y: cy - p + 5, 'text-anchor': 'end' }, txt));
  }
  lab.append(s('text', { x: hi, y: cy - 8, 'text-anchor': 'end', 'font-weight': 700, fill: '#0f172a', class: 'g-ink' }, t('guide.axisH')));
  lab.append(s('text', { x: cx + 8, y: lo + 4, 'font-weight': 700, fill: '#0f172a', class: 'g-ink' }, t('guide.axisV')));
  lab.append(s('text', { x: cx + g.tol_px - 4, y: cy + g.tol_px - 6, 'text-anchor': 'end', fill: alarm ? '#b91c1c' : '#047857', 'font-weight': 700 }, `±${tol} mm`));
  lab.append(s('text', { x: size / 2, y: size - 4, 'text-anchor': 'middle', 'font-size': 13 }, t('guide.units')));
  svg.append(lab);
  const { tail, head } = g;
  if (tail && head) {
    svg.append(s('line', { x1: tail.x, y1: tail.y, x2: head.x, y2: head.y, stroke: '#0f172a', 'stroke-width': 3, class: 'g-axis' }));
  }
  if (tail) {
    const r = 11;
    svg.append(errorBars(tail, TAIL_COLOR),
      s('path', { d: `M${tail.x} ${tail.y - r}L${tail.x + r} ${tail.y}L${tail.x} ${tail.y + r}L${tail.x - r} ${tail.y}Z`, fill: TAIL_COLOR, stroke: '#fff', 'stroke-width': 2 }));
  }
  if (head) {
    svg.append(errorBars(head, HEAD_COLOR), s('circle', { cx: head.x, cy: head.y, r: 10, fill: HEAD_COLOR, stroke: '#fff', 'stroke-width': 2 }));
  }
  // labels beside the marks, on the side away from the other mark
  const label = (m: Mark, other: Mark | null, text: string, color: string) => {
    const dx = other ? (m.x >= other.x ? 1 : -1) : 1;
    const dy = other ? (m.y >= other.y ? 1 : -1) : -1;
    const x = Math.max(60, Math.min(size - 60, m.x + dx * 16));
    const y = Math.max(22, Math.min(size - 40, m.y + dy * 22 + (dy > 0 ? 6 : 0)));
    return s('text', { x, y, 'text-anchor': dx > 0 ? 'start' : 'end', 'font-size': 20, 'font-weight': 800, fill: color, stroke: '#fff', 'stroke-width': 4, 'paint-order': 'stroke', class: 'g-halo' },
      text + (m.offScale ? ' ⇥' : ''));
  };
  if (tail) svg.append(label(tail, head, t('guide.tail'), TAIL_COLOR));
  if (head) svg.append(label(head, tail, t('guide.head'), HEAD_COLOR));
  return svg;
}

function attitude(c: CycleInfo) {
  const big = (key: 'guide.roll' | 'guide.pitch' | 'guide.yaw', v: number | null) =>
    h('div', { class: 'att' }, h('span', { class: 'att-k' }, t(key)), h('span', { class: 'att-v' }, v === null ? '—' : `${fmt(v, 3)}°`));
  return h('div', { class: 'attitude' }, big('guide.roll', c.roll), big('guide.pitch', c.pitch), big('guide.yaw', c.yaw));
}

function devTable(c: CycleInfo) {
  const a = c.axis!;
  const row = (key: 'guide.head' | 'guide.tail', d: typeof a.head) =>
    h('tr', {},
      h('th', { scope: 'row' }, h('span', { class: `mk ${key === 'guide.head' ? 'mk-head' : 'mk-tail'}`, 'aria-hidden': 'true' }, key === 'guide.head' ? '●' : '◆'), ' ', t(key)),
      ...(d
        ? [h('td', { class: 'num' }, signed(d.hdev_mm), h('small', {}, ` ±${d.sd_hdev_mm.toFixed(1)}`)),
           h('td', { class: 'num' }, signed(d.vdev_mm), h('small', {}, ` ±${d.sd_vdev_mm.toFixed(1)}`)),
           h('td', { class: 'num' }, d.chainage_m.toFixed(3))]
        : [h('td', { colspan: 3, class: 'muted' }, t('guide.outside'))]));
  return h('table', { class: 'devs' },
    h('thead', {}, h('tr', {}, h('td', {}), h('th', { scope: 'col', class: 'num' }, t('guide.colH')), h('th', { scope: 'col', class: 'num' }, t('guide.colV')), h('th', { scope: 'col', class: 'num' }, t('guide.colCh')))),
    h('tbody', {}, row('guide.head', a.head), row('guide.tail', a.tail)));
}

/** The standard ellipses of tail and head in plan (north up, east right) around their points,
 * exaggerated by a stated factor (formats.md 1.1; `solved.ellipses`), with a text alternative. */
export function planPanel(c: CycleInfo): HTMLElement {
  const q = c.quality;
  const box = h('div', { class: 'plan-ellipses' }, h('h3', {}, t('quality.planTitle')));
  if (!q || !q.tail || !q.head || !q.tailXY || !q.headXY) {
    box.append(h('p', { class: 'muted' }, t('quality.planNone')));
    return box;
  }
  const W = 360, H = 220, M = 56;
  const [tn, te] = q.tailXY, [hn, he] = q.headXY;
  const dn = hn - tn, de = he - te;
  // positions: px per m so that tail and head fit; ellipses: the largest semi-axis 40 px
  const pos = Math.min((W - 2 * M) / Math.max(Math.abs(de), 1e-9), (H - 2 * M) / Math.max(Math.abs(dn), 1e-9));
  const barMm = niceCeil(Math.max(q.tail.a_mm, q.head.a_mm));
  const pxPerMm = 40 / barMm;
  const k = (pxPerMm * 1000) / pos;
  const at = (n: number, e: number): [number, number] => [W / 2 + (e - (te + de / 2)) * pos, H / 2 - (n - (tn + dn / 2)) * pos];
  const T = at(tn, te), Hd = at(hn, he);
  // a point's label beyond its ellipse, below when the point is the lower one
  const labelY = (y: number, below: boolean, r: number) => Math.max(14, Math.min(H - 6, below ? y + r + 16 : y - r - 6));
  const item = (key: 'guide.tail' | 'guide.head', e: NonNullable<typeof q.tail>) =>
    t('quality.planItem', { m: t(key), a: e.a_mm.toFixed(2), b: e.b_mm.toFixed(2), az: e.azimuth_deg.toFixed(1) });
  const label = t('quality.planAria', { c: c.cycle, list: [item('guide.tail', q.tail), item('guide.head', q.head)].join('; ') });
  const svg = s('svg', { viewBox: `0 0 ${W} ${H}`, class: 'plan-svg', role: 'img', 'aria-label': label, 'font-family': 'system-ui, sans-serif' },
    s('rect', { x: 0, y: 0, width: W, height: H, fill: '#ffffff', class: 'g-bg' }),
    s('line', { x1: T[0], y1: T[1], x2: Hd[0], y2: Hd[1], stroke: '#0f172a', 'stroke-width': 2, class: 'g-axis' }),
    s('path', { d: pathOf(planEllipsePoints(T, q.tail.a_mm * pxPerMm, q.tail.b_mm * pxPerMm, q.tail.azimuth_deg)), fill: 'none', stroke: TAIL_COLOR, 'stroke-width': 2.5, class: 'ell-tail' }),
    s('path', { d: pathOf(planEllipsePoints(Hd, q.head.a_mm * pxPerMm, q.head.b_mm * pxPerMm, q.head.azimuth_deg)), fill: 'none', stroke: HEAD_COLOR, 'stroke-width': 2.5, class: 'ell-head' }),
    s('circle', { cx: T[0], cy: T[1], r: 4, fill: TAIL_COLOR }),
    s('circle', { cx: Hd[0], cy: Hd[1], r: 4, fill: HEAD_COLOR }),
    // north arrow and the ellipses' scale bar
    s('g', { stroke: '#0f172a', 'stroke-width': 2, class: 'g-axis' },
      s('line', { x1: 20, y1: 46, x2: 20, y2: 14 }), s('path', { d: 'M14 22L20 12L26 22', fill: 'none' }),
      s('line', { x1: W - 56, y1: H - 16, x2: W - 16, y2: H - 16 }), s('line', { x1: W - 56, y1: H - 21, x2: W - 56, y2: H - 11 }), s('line', { x1: W - 16, y1: H - 21, x2: W - 16, y2: H - 11 })),
    s('g', { 'font-size': 14, fill: '#0f172a', class: 'g-ink' },
      s('text', { x: 30, y: 24 }, t('quality.north')),
      s('text', { x: W - 36, y: H - 26, 'text-anchor': 'middle' }, `${barMm} mm`),
      s('text', { x: T[0], y: labelY(T[1], T[1] >= Hd[1], q.tail.a_mm * pxPerMm), 'text-anchor': 'middle', fill: TAIL_COLOR, 'font-weight': 700 }, t('guide.tail')),
      s('text', { x: Hd[0], y: labelY(Hd[1], Hd[1] > T[1], q.head.a_mm * pxPerMm), 'text-anchor': 'middle', fill: HEAD_COLOR, 'font-weight': 700 }, t('guide.head'))));
  box.append(svg,
    h('p', { class: 'legend muted plan-scale' }, t('quality.planScale', { k: k >= 10 ? String(Math.round(k)) : k.toPrecision(2), mm: String(barMm) })),
    h('ul', { class: 'plan-text' }, h('li', {}, item('guide.tail', q.tail)), h('li', {}, item('guide.head', q.head))));
  return box;
}

/** The guidance card of one cycle (or a note when there is nothing to show). */
export function renderGuidance(c: CycleInfo | null, tol: number | null): HTMLElement {
  const box = h('section', { class: 'card guidance', 'aria-labelledby': 'guide-title' });
  if (!c) {
    box.append(h('h2', { id: 'guide-title' }, t('guide.title')), h('p', { class: 'muted' }, t('results.selectCycle')));
    return box;
  }
  const alarm = c.axis?.alarm === true;
  box.append(h('div', { class: 'guide-head' },
    h('h2', { id: 'guide-title' }, t('guide.titleCycle', { c: c.cycle })),
    alarm ? h('span', { class: 'alarm-badge' }, t('guide.alarm')) : null));
  if (tol === null || !c.axis) {
    box.append(h('div', { class: 'guide-body noaxis' },
      h('div', { class: 'guide-side' }, attitude(c),
        h('p', { class: 'note' }, tol === null ? t('guide.noAxis') : t('guide.noAxisCycle')))), planPanel(c));
    return box;
  }
  box.append(h('div', { class: 'guide-body' },
    h('div', { class: 'guide-plot' }, crosshair(c, tol)),
    h('div', { class: 'guide-side' }, attitude(c), devTable(c),
      h('p', { class: 'legend muted' }, t('guide.legend', { tol: String(tol) })))), planPanel(c));
  return box;
}
