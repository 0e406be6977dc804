// Steering in the results view (docs/steering.md), shown only with a design axis: target arrows
// on the guidance crosshair (where to steer during the next ring, horizontal and vertical), the
// prognosis and correction table as their text alternative, the selected cycle's dashed
// correction curve and prognosis in the deviation-along-chainage plots, and the ring table.
// Every number is the core's (the wasm `SteeringRow`s, the `--steering` CSV's values).
import { h, s } from './dom';
import { t, fmt } from './i18n';
import { guidanceGeometry, signed, type CycleInfo } from './viz';
import { setSteerCurve } from './plot-loader';
import { steerCurve, type RingRecord, type SteeringRow } from './steering';
import { S, engine } from './app';
import { cycleDetail } from './view-results';

const ARROW = '#b45309';

/** mm/m per m → arrow length in px of the 400 px crosshair */
function arrowLen(v: number): number {
  return Math.max(18, Math.min(110, 18 + Math.abs(v) * 30));
}

const n = (v: number | null, d: number) => (v === null ? '—' : fmt(v, d));
const sn = (v: number | null, d: number) => (v === null ? '—' : signed(v, d));

/** The target arrows from the head mark: the first ring's steering, right/left and up/down. */
function arrows(c: CycleInfo, tol: number, first: SteeringRow): SVGElement | null {
  const a = c.axis;
  if (!a?.head) return null;
  const g = guidanceGeometry(a.tail, a.head, tol);
  const m = g.head!;
  const ring = first.ahead_m;
  const out = s('g', { class: 'steer-arrows', 'data-cycle': c.cycle, 'data-ring-m': String(ring) });
  const one = (plane: 'h' | 'v', v: number | null) => {
    if (v === null) return;
    const len = arrowLen(v);
    const sign = v === 0 ? 0 : v > 0 ? 1 : -1;
    const [dx, dy] = plane === 'h' ? [sign * len, 0] : [0, -sign * len];
    const x2 = m.x + dx, y2 = m.y + dy;
    const ang = Math.atan2(dy, dx);
    const head = (k: number) => `${x2 - 12 * Math.cos(ang + k)} ${y2 - 12 * Math.sin(ang + k)}`;
    const perRing = v * ring;
    const label = `${fmt(Math.abs(perRing), 1)}`;
    const lx = plane === 'h' ? x2 + sign * 6 : x2 + 10;
    const ly = plane === 'h' ? y2 - 10 : y2 + (sign > 0 ? -6 : 18);
    out.append(s('g', { class: `steer-arrow steer-${plane}`, 'data-steer-mm-per-m': String(v), 'data-per-ring-mm-per-m': String(perRing) },
      sign === 0 ? s('circle', { cx: m.x, cy: m.y, r: 16, fill: 'none', stroke: ARROW, 'stroke-width': 3 })
        : s('path', { d: `M${m.x} ${m.y}L${x2} ${y2}M${head(0.45)}L${x2} ${y2}L${head(-0.45)}`, fill: 'none', stroke: ARROW, 'stroke-width': 4, 'stroke-linecap': 'round', 'stroke-linejoin': 'round' }),
      s('text', { x: lx, y: ly, 'text-anchor': plane === 'h' ? (sign >= 0 ? 'start' : 'end') : 'start', 'font-size': 17, 'font-weight': 800, fill: ARROW, stroke: '#fff', 'stroke-width': 4, 'paint-order': 'stroke', class: 'g-halo' }, label)));
  };
  one('h', first.steer_h_mm_per_m);
  one('v', first.steer_v_mm_per_m);
  return out;
}

/** The steering panel: the text of the arrows, the rejoin, and per ring the prognosis (±σ) and
 * the correction curve. */
function panel(c: CycleInfo, rows: SteeringRow[]): HTMLElement {
  const first = rows[0];
  const ring = first.ahead_m;
  const dir = (plane: 'h' | 'v', v: number | null) => {
    if (v === null) return t('steer.none');
    const key = plane === 'h' ? (v > 0 ? 'steer.right' : v < 0 ? 'steer.left' : 'steer.hold') : v > 0 ? 'steer.up' : v < 0 ? 'steer.down' : 'steer.hold';
    return t(key, { r: fmt(Math.abs(v * ring), 2), m: fmt(Math.abs(v), 2), ring: fmt(ring, 2) });
  };
  const feas = first.feasible === null ? '' : first.feasible ? t('steer.feasible') : t('steer.infeasible');
  const rejoin = first.rejoin_m === null ? t('steer.noRejoin') : t('steer.rejoin', { m: fmt(first.rejoin_m, 1), k: String(first.rejoin_rings ?? '—') });
  const body = rows.map((r, i) => h('tr', { 'data-ahead-m': String(r.ahead_m) },
    h('th', { scope: 'row' }, String(i + 1)),
    h('td', { class: 'num' }, fmt(r.ahead_m, 2)),
    h('td', { class: 'num prog-h', 'data-v': String(r.hdev_head_mm) }, sn(r.hdev_head_mm, 1), h('small', {}, r.sd_hdev_head_mm === null ? '' : ` ±${fmt(r.sd_hdev_head_mm, 1)}`)),
    h('td', { class: 'num prog-v', 'data-v': String(r.vdev_head_mm) }, sn(r.vdev_head_mm, 1), h('small', {}, r.sd_vdev_head_mm === null ? '' : ` ±${fmt(r.sd_vdev_head_mm, 1)}`)),
    h('td', { class: 'num corr-h', 'data-v': String(r.corr_hdev_head_mm) }, sn(r.corr_hdev_head_mm, 1)),
    h('td', { class: 'num corr-v', 'data-v': String(r.corr_vdev_head_mm) }, sn(r.corr_vdev_head_mm, 1)),
    h('td', { class: 'num steer-h', 'data-v': String(r.steer_h_mm_per_m) }, sn(r.steer_h_mm_per_m, 2)),
    h('td', { class: 'num steer-v', 'data-v': String(r.steer_v_mm_per_m) }, sn(r.steer_v_mm_per_m, 2))));
  return h('section', { class: 'steering', 'aria-labelledby': 'steer-title', 'data-cycle': c.cycle },
    h('h3', { id: 'steer-title' }, t('steer.title')),
    h('ul', { class: 'steer-text' },
      h('li', { class: 'steer-h-text' }, dir('h', first.steer_h_mm_per_m)),
      h('li', { class: 'steer-v-text' }, dir('v', first.steer_v_mm_per_m)),
      h('li', {}, rejoin, feas ? ` ${feas}` : '')),
    h('p', { class: 'legend muted' }, t('steer.legend')),
    h('div', { class: 'steer-wrap', tabindex: '0', role: 'region', 'aria-label': t('steer.tableLabel') },
      h('table', { class: 'steer-table' },
        h('caption', { class: 'sr-only' }, t('steer.tableLabel')),
        h('thead', {}, h('tr', {},
          h('th', { scope: 'col' }, t('steer.k')), h('th', { scope: 'col', class: 'num' }, t('steer.ahead')),
          h('th', { scope: 'col', class: 'num' }, t('steer.progH')), h('th', { scope: 'col', class: 'num' }, t('steer.progV')),
          h('th', { scope: 'col', class: 'num' }, t('steer.corrH')), h('th', { scope: 'col', class: 'num' }, t('steer.corrV')),
          h('th', { scope: 'col', class: 'num' }, t('steer.steerH')), h('th', { scope: 'col', class: 'num' }, t('steer.steerV')))),
        h('tbody', {}, ...body))));
}

/** Adds the steering of the selected cycle to its guidance card (arrows on the crosshair, the
 * panel) and its curves to the deviation plots; nothing without a design axis or steering. */
export function attachSteering(card: HTMLElement, c: CycleInfo | null, tol: number | null) {
  setSteerCurve(null);
  if (!c || tol === null || !c.axis?.head) return;
  const show = (rows: SteeringRow[] | undefined) => {
    if (!rows?.length || S.selected !== c.cycle) return;
    const svg = card.querySelector('svg.guide-svg');
    const g = arrows(c, tol, rows[0]);
    if (svg && g) svg.append(g);
    card.querySelector('.guide-side')?.append(panel(c, rows));
    const head = c.axis!.head!;
    setSteerCurve(steerCurve(c.cycle, { chainage_m: head.chainage_m, hdev_mm: head.hdev_mm, vdev_mm: head.vdev_mm }, rows));
  };
  // the detail of a saved run has no steering: the core makes it again from the run's inputs
  // (a read of its logs, once per run), shown when it is ready
  const out = S.out;
  const orAsk = (rows: SteeringRow[] | undefined) => {
    if (rows?.length || !out) return show(rows);
    const note = h('p', { class: 'muted steer-wait', 'aria-live': 'polite' }, t('steer.computing'));
    const later = setTimeout(() => { if (S.selected === c.cycle) card.querySelector('.guide-side')?.append(note); }, 150);
    void engine.steering(out.key, c.cycle)
      .then((r) => { if (S.out === out) show(r); }, () => { /* the worker was replaced: the next selection asks again */ })
      .finally(() => {
        clearTimeout(later);
        note.remove();
      });
  };
  const d = cycleDetail(c.cycle);
  if (d instanceof Promise) void d.then((x) => orAsk(x?.steering));
  else orAsk(d?.steering);
}

/** The ring table card (docs/steering.md "Ring table"), or null when the run knew no rings. */
export function renderRingCard(rings: RingRecord[] | null | undefined, tol: number | null): HTMLElement | null {
  if (!rings || tol === null) return null;
  const over = (a: number | null, b: number | null) => ([a, b].some((v) => v !== null && Math.abs(v) > tol) ? 'num over' : 'num');
  const rows = rings.filter((r) => r.cycles > 0);
  return h('section', { class: 'card rings', 'aria-labelledby': 'rings-title' },
    h('h2', { id: 'rings-title' }, t('rings.title', { n: rows.length })),
    h('p', { class: 'legend muted' }, t('rings.legend', { tol: String(tol) })),
    rows.length === 0 ? h('p', { class: 'muted' }, t('rings.none')) :
      h('div', { class: 'rings-wrap', tabindex: '0', role: 'region', 'aria-labelledby': 'rings-title' },
        h('table', { class: 'rings-table' },
          h('thead', {}, h('tr', {},
            h('th', { scope: 'col' }, t('rings.ring')), h('th', { scope: 'col', class: 'num' }, t('rings.chainage')),
            h('th', { scope: 'col', class: 'num' }, t('rings.cycles')),
            h('th', { scope: 'col', class: 'num' }, t('rings.tail')), h('th', { scope: 'col', class: 'num' }, t('rings.head')),
            h('th', { scope: 'col', class: 'num' }, t('rings.alarms')), h('th', { scope: 'col', class: 'num' }, t('rings.prog')),
            h('th', { scope: 'col', class: 'num' }, t('rings.rejoin')))),
          h('tbody', {}, ...rows.map((r) => h('tr', { class: r.alarms > 0 ? 'alarm' : '', 'data-ring': r.ring },
            h('th', { scope: 'row' }, r.ring),
            h('td', { class: 'num' }, n(r.chainage_m, 2)),
            h('td', { class: 'num' }, String(r.cycles)),
            h('td', { class: over(r.hdev_tail_mm, r.vdev_tail_mm) }, `${sn(r.hdev_tail_mm, 0)} / ${sn(r.vdev_tail_mm, 0)}`),
            h('td', { class: over(r.hdev_head_mm, r.vdev_head_mm) }, `${sn(r.hdev_head_mm, 0)} / ${sn(r.vdev_head_mm, 0)}`),
            h('td', { class: 'num' }, String(r.alarms)),
            h('td', { class: 'num' }, `${sn(r.prog_hdev_head_mm, 0)} / ${sn(r.prog_vdev_head_mm, 0)}`),
            h('td', { class: 'num' }, r.rejoin_m === null ? '—' : `${fmt(r.rejoin_m, 1)}${r.feasible === false ? ' !' : ''}`)))))));
}
