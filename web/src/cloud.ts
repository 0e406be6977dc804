// The inclinometer point cloud of one cycle (the paper's Fig. 6): the samples coloured by their
// robust weight, the robust estimate and its 95 % confidence ellipse (from D0_deg2). SVG, equal
// scales on both axes so that the ellipse keeps its shape.
import { h, s } from './dom';
import { t } from './i18n';
import { confidenceEllipse, niceTicks, tickDecimals, weightClass, weightColor, weightCounts, WEIGHT_COLORS, type RobustInfo } from './viz';

const W = 460, H = 380, L = 84, R = 14, T = 14, B = 54;

export function renderCloud(cycle: string, r: RobustInfo | null): HTMLElement {
  const box = h('div', { class: 'cloudbox' }, h('h3', {}, t('results.samples', { c: cycle })));
  if (!r) {
    box.append(h('p', { class: 'muted' }, t('cloud.noRobust')));
    return box;
  }
  const ell = confidenceEllipse(r.estimate, r.D0);
  const samples = r.samples ?? [];
  const weights = r.weights ?? samples.map(() => 1);
  // bounds: samples, ellipse and estimate; the same scale on both axes
  let x0 = Infinity, x1 = -Infinity, y0 = Infinity, y1 = -Infinity;
  for (const [x, y] of [...samples, ...ell.points, r.estimate]) {
    x0 = Math.min(x0, x); x1 = Math.max(x1, x);
    y0 = Math.min(y0, y); y1 = Math.max(y1, y);
  }
  const pw = W - L - R, ph = H - T - B;
  const span = Math.max((x1 - x0) / pw, (y1 - y0) / ph, 1e-9) * 1.08;
  const mx = (x0 + x1) / 2, my = (y0 + y1) / 2;
  const lo = [mx - (span * pw) / 2, my - (span * ph) / 2], hi = [mx + (span * pw) / 2, my + (span * ph) / 2];
  const sx = (v: number) => L + (v - lo[0]) / span, sy = (v: number) => T + ph - (v - lo[1]) / span;
  const n = weightCounts(weights);
  const label = r.samples
    ? t('cloud.aria', { c: cycle, n: samples.length, full: n.full, down: n.down, rej: n.rejected, p: r.estimate[0].toFixed(5), r: r.estimate[1].toFixed(5), a: (ell.semi[0] * 3600).toFixed(2), b: (ell.semi[1] * 3600).toFixed(2) })
    : t('cloud.ariaNoSamples', { c: cycle, p: r.estimate[0].toFixed(5), r: r.estimate[1].toFixed(5), a: (ell.semi[0] * 3600).toFixed(2), b: (ell.semi[1] * 3600).toFixed(2) });
  const svg = s('svg', { viewBox: `0 0 ${W} ${H}`, class: 'cloud-svg', role: 'img', 'aria-label': label, 'font-family': 'system-ui, sans-serif', 'font-size': 15 });
  svg.append(s('rect', { x: L, y: T, width: pw, height: ph, fill: '#fff', stroke: '#94a3b8', class: 'g-bg' }));
  const xt = niceTicks(lo[0], hi[0], 4), yt = niceTicks(lo[1], hi[1], 4);
  const dx = tickDecimals(xt), dy = tickDecimals(yt);
  const axes = s('g', { fill: '#334155', class: 'g-muted' });
  for (const v of xt) axes.append(s('line', { x1: sx(v), x2: sx(v), y1: T, y2: T + ph, stroke: '#e2e8f0' }), s('text', { x: sx(v), y: T + ph + 17, 'text-anchor': 'middle' }, v.toFixed(dx)));
  for (const v of yt) axes.append(s('line', { x1: L, x2: L + pw, y1: sy(v), y2: sy(v), stroke: '#e2e8f0' }), s('text', { x: L - 5, y: sy(v) + 4, 'text-anchor': 'end' }, v.toFixed(dy)));
  axes.append(s('text', { x: L + pw / 2, y: H - 14, 'text-anchor': 'middle', 'font-weight': 600 }, t('cloud.x')));
  axes.append(s('text', { x: 14, y: T + ph / 2, 'text-anchor': 'middle', 'font-weight': 600, transform: `rotate(-90 14 ${T + ph / 2})` }, t('cloud.y')));
  svg.append(axes);
  // full-weight samples first, rejected last (on top)
  const order = samples.map((_, i) => i).sort((a, b) => weights[b] - weights[a]);
  const pts = s('g', {});
  for (const i of order) {
    const [x, y] = samples[i], w = weights[i], k = weightClass(w), X = sx(x), Y = sy(y);
    if (k === 'rejected') pts.append(s('path', { d: `M${X - 5} ${Y - 5}L${X + 5} ${Y + 5}M${X - 5} ${Y + 5}L${X + 5} ${Y - 5}`, stroke: WEIGHT_COLORS.rejected, 'stroke-width': 2.5 }));
    else pts.append(s('circle', { cx: X, cy: Y, r: k === 'full' ? 3.5 : 4.5, fill: weightColor(w), stroke: k === 'down' ? '#0f172a' : 'none', 'stroke-width': 0.8, 'fill-opacity': k === 'full' ? 0.75 : 1 }));
  }
  svg.append(pts);
  svg.append(s('path', { d: 'M' + ell.points.map(([x, y]) => `${sx(x).toFixed(2)} ${sy(y).toFixed(2)}`).join('L') + 'Z', fill: 'rgba(245,158,11,0.18)', stroke: '#b45309', 'stroke-width': 2.5 }));
  const ex = sx(r.estimate[0]), ey = sy(r.estimate[1]);
  svg.append(s('path', { d: `M${ex - 9} ${ey}H${ex + 9}M${ex} ${ey - 9}V${ey + 9}`, stroke: '#0f172a', 'stroke-width': 3 }));
  box.append(svg);
  // colours through the CSSOM (the CSP allows no style attributes)
  const sw = (color: string, shape: 'dot' | 'x' | 'ring' | 'plus') => {
    const el = h('span', { class: `sw sw-${shape}`, 'aria-hidden': 'true' });
    el.style.setProperty('--c', color);
    return el;
  };
  box.append(h('p', { class: 'cloud-legend' },
    r.samples ? h('span', {}, sw(WEIGHT_COLORS.full, 'dot'), t('cloud.full', { n: n.full })) : null,
    r.samples ? h('span', {}, sw(weightColor(0.5), 'dot'), t('cloud.down', { n: n.down })) : null,
    r.samples ? h('span', {}, sw(WEIGHT_COLORS.rejected, 'x'), t('cloud.rejected', { n: n.rejected })) : null,
    h('span', {}, sw('#0f172a', 'plus'), t('cloud.estimate', { p: r.estimate[0].toFixed(5), r: r.estimate[1].toFixed(5) })),
    h('span', {}, sw('#b45309', 'ring'), t('cloud.ellipse', { a: (ell.semi[0] * 3600).toFixed(2), b: (ell.semi[1] * 3600).toFixed(2) }))));
  if (!r.samples) box.append(h('p', { class: 'note' }, t('cloud.notKept')));
  return box;
}
