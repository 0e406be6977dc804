// The import preview of each log (issue 9; formats.md "Import mapping"), in the Logs tab: the
// first rows as a table with a role picker above each column (pre-filled from the core's name
// guesses, or the project's stored mapping), unit, time-format and reading pickers, presets,
// and the core's own count of how many of the first 1 000 rows read cleanly with the first
// problems. "Use this mapping" stores the candidate in the project's `import` section, which the
// CLI reads the same way. Every rule is the core's (previewLog); this module only assembles
// the picked values into the mapping object of formats.md.
import { h } from './dom';
import { t, coreMessage, failureText, getLang, type Key } from './i18n';
import { failureOf, type Failure } from './core-error';
import { coreLoaded, type CoreMessage } from './core';
import { serializeProject } from './project';
import { S, announce, saveProject } from './app';
import { importPresets, logHead, previewLog, type LogKey, type Preset, type Preview, type PreviewProblem } from './import-core';
import { ROLES, fromMapping, toMapping, type Cand, type Which } from './import-mapping';

type Axes = 'north_east' | 'east_north';

const KEY: Record<Which, LogKey> = { ts: 'total_station', incl: 'inclinometer' };
const LOG_NAME: Record<Which, Key> = { ts: 'logs.ts', incl: 'logs.incl' };
const LENGTH_UNITS = ['m', 'mm', 'ft', 'usft'];
const ANGLE_UNITS = ['deg', 'gon', 'rad', 'mrad', 'urad', 'dms'];
const TIME_FORMATS = ['auto', 'unix_s', 'unix_ms', '%Y-%m-%d %H:%M:%S%.f', '%d.%m.%Y %H:%M:%S%.f', '%d/%m/%Y %H:%M:%S%.f', '%m/%d/%Y %H:%M:%S%.f', '%H:%M:%S%.f', '%H %M %S'];
const SHOWN_PROBLEMS = 8;

interface LogState {
  open: boolean;
  file: Blob | null;
  fileId: string;
  bytes: Uint8Array | null;
  cand: Cand | null;
  preview: Preview | null;
  axes: Axes;
  preset: string;
  error: Failure | null;
  seq: number;
}

const state: Record<Which, LogState> = {
  ts: { open: false, file: null, fileId: '', bytes: null, cand: null, preview: null, axes: 'north_east', preset: '', error: null, seq: 0 },
  incl: { open: false, file: null, fileId: '', bytes: null, cand: null, preview: null, axes: 'north_east', preset: '', error: null, seq: 0 },
};
let presets: Preset[] = [];

type ImportSection = Partial<Record<LogKey, Record<string, unknown>>>;
const importOf = (): ImportSection => ((S.project as unknown as { import?: ImportSection }).import ?? {});

function fileId(f: File | null): string {
  return f ? `${f.name}|${f.size}|${f.lastModified}` : '';
}

/** The project file as it would be stored with `mapping` as `import.<log>`. */
function projectWith(which: Which, mapping: Record<string, unknown> | undefined): string {
  const p = JSON.parse(serializeProject(S.project)) as Record<string, unknown>;
  const imp = { ...((p.import as ImportSection | undefined) ?? {}) };
  if (mapping) imp[KEY[which]] = mapping;
  else delete imp[KEY[which]];
  p.import = imp;
  return JSON.stringify(p);
}

function currentMapping(which: Which): Record<string, unknown> {
  const s = state[which];
  return toMapping(which, s.cand!, s.preview?.inspection.columns.map((c) => c.name) ?? []);
}

async function open(which: Which) {
  const s = state[which];
  const f = which === 'ts' ? S.ts : S.incl;
  if (!f) return;
  s.open = true;
  s.error = null;
  s.file = f;
  s.fileId = fileId(f);
  s.preview = null;
  document.getElementById(id(which, 'open'))?.setAttribute('aria-expanded', 'true');
  rerender(which);
  const seq = ++s.seq;
  try {
    if (!presets.length) presets = await importPresets();
    s.bytes = await logHead(f);
    const stored = importOf()[KEY[which]];
    s.cand = fromMapping(stored ?? {});
    const first = await previewLog(s.bytes, fileName(s), KEY[which], projectWith(which, stored), s.axes);
    if (seq !== s.seq) return;
    const mapped = first.inspection.columns.map((c) => c.role ?? '');
    s.cand.roles = !stored && first.guess.some(Boolean) ? first.guess.map((g) => g ?? '') : mapped;
    s.preview = first;
    await refresh(which, seq);
  } catch (e) {
    s.error = failureOf(e);
    rerender(which);
  }
}

/** Reads the log again with the picked values (the core's count and problems). */
async function refresh(which: Which, seq = ++state[which].seq) {
  const s = state[which];
  if (!s.bytes || !s.cand) return;
  try {
    const m = currentMapping(which);
    const p = await previewLog(s.bytes, fileName(s), KEY[which], projectWith(which, m), s.axes);
    if (seq !== s.seq) return;
    const cols = p.inspection.columns;
    if (cols.length !== s.cand.roles.length) {
      // another header or delimiter: the roles start again from the names (or the mapping)
      s.cand.roles = p.guess.some(Boolean) ? p.guess.map((g) => g ?? '') : cols.map((c) => c.role ?? '');
      s.preview = p;
      return refresh(which, seq);
    }
    s.preview = p;
    s.error = null;
  } catch (e) {
    s.error = failureOf(e);
  }
  rerender(which);
}

function change(which: Which, f: (c: Cand) => void) {
  const s = state[which];
  if (!s.cand) return;
  f(s.cand);
  s.preset = '';
  void refresh(which);
}

function applyPreset(which: Which, id: string) {
  const s = state[which];
  const p = presets.find((x) => x.id === id);
  if (!p || !s.bytes) return;
  s.preset = id;
  s.cand = fromMapping(p.mapping);
  const seq = ++s.seq;
  // the preset's columns: as the core resolves them
  void previewLog(s.bytes, fileName(s), KEY[which], projectWith(which, p.mapping), s.axes).then((r) => {
    if (seq !== s.seq || !s.cand) return;
    s.cand.roles = r.inspection.columns.map((c) => c.role ?? '');
    s.preview = r;
    return refresh(which, seq);
  });
}

function useMapping(which: Which) {
  const s = state[which];
  if (!s.cand) return;
  const proj = S.project as unknown as { import?: ImportSection };
  proj.import = { ...(proj.import ?? {}), [KEY[which]]: currentMapping(which) };
  saveProject();
  announce(() => t('imp.used', { log: t(LOG_NAME[which]), key: KEY[which] }));
  rerender(which);
}

function removeMapping(which: Which) {
  const proj = S.project as unknown as { import?: ImportSection };
  if (!proj.import) return;
  const rest = { ...proj.import };
  delete rest[KEY[which]];
  if (Object.keys(rest).length) proj.import = rest;
  else delete proj.import;
  saveProject();
  announce(() => t('imp.removed', { log: t(LOG_NAME[which]) }));
  void open(which);
}

/** A mapping problem in the UI language: the core's typed message (`mapping.*`). */
function mappingText(m: Preview['mapping_errors'][number]): string {
  return m.message && coreLoaded() ? coreMessage(m.message) : m.reason;
}

/** The chosen log's name: the core's messages name it (`FILE:LINE: …`). */
const fileName = (s: { file: Blob | null }) => (s.file as File | null)?.name ?? '';

/** A rejected row's reason in the UI language: the core's catalogue renders `{code, params}`. */
export function problemText(p: PreviewProblem): string {
  return coreLoaded() ? coreMessage({ code: p.code, params: p.params }) : p.reason;
}

function rerender(which: Which) {
  const el = document.getElementById(`imp-${which}`);
  if (!el) return;
  const a = document.activeElement as HTMLElement | null;
  const id = a && el.contains(a) ? a.id : '';
  el.replaceWith(card(which));
  if (id) document.getElementById(id)?.focus();
}

const id = (which: Which, k: string) => `imp-${which}-${k}`;

function selectField(which: Which, k: string, label: string, value: string, options: [string, string][], set: (v: string) => void, noTranslate = false, help?: string) {
  const sel = h('select', { id: id(which, k), translate: noTranslate ? 'no' : null, 'aria-describedby': help ? id(which, `${k}-help`) : null, onchange: (e: Event) => set((e.target as HTMLSelectElement).value) },
    ...options.map(([v, l]) => h('option', { value: v }, l)));
  sel.value = value;
  return h('div', { class: `field f-${k}` }, h('label', { for: id(which, k) }, label), sel,
    help ? h('span', { class: 'help', id: id(which, `${k}-help`) }, help) : null);
}

/** The inclinometer's axes (formats.md "Import mapping": first the swap, then the signs) and a
 * Nivel log's node. */
function sensorFields(which: Which, c: Cand) {
  if (which !== 'incl') return [];
  const signs: [string, string][] = [['1', t('imp.sign.plus')], ['-1', t('imp.sign.minus')]];
  const toSign = (v: string): 1 | -1 => (v === '-1' ? -1 : 1);
  return [
    h('label', { class: 'check f-swap' }, h('input', { type: 'checkbox', id: id(which, 'swap'), checked: c.swapAxes ?? false, onchange: (e: Event) => change(which, (x) => { x.swapAxes = (e.target as HTMLInputElement).checked; }) }), t('imp.swapAxes')),
    selectField(which, 'pitchsign', t('imp.pitchSign'), String(c.pitchSign ?? 1), signs, (v) => change(which, (x) => { x.pitchSign = toSign(v); }), false, t('imp.sign.help')),
    selectField(which, 'rollsign', t('imp.rollSign'), String(c.rollSign ?? 1), signs, (v) => change(which, (x) => { x.rollSign = toSign(v); })),
    c.format === 'nivel' ? textField(which, 'node', t('imp.node'), c.node, (v) => change(which, (x) => { x.node = v; }), t('imp.node.help')) : null,
  ];
}

function textField(which: Which, k: string, label: string, value: string, set: (v: string) => void, help?: string, list?: string) {
  return h('div', { class: `field f-${k}` }, h('label', { for: id(which, k) }, label),
    h('input', { id: id(which, k), type: 'text', value, autocomplete: 'off', spellcheck: 'false', list: list ?? null, translate: 'no',
      'aria-describedby': help ? id(which, `${k}-help`) : null,
      onchange: (e: Event) => set((e.target as HTMLInputElement).value) }),
    help ? h('span', { class: 'help', id: id(which, `${k}-help`) }, help) : null);
}

function readText(which: Which, r: Preview['rows'][number]): string {
  const v = r.read;
  if (!v) return r.problem ? problemText(r.problem) : '';
  if (which === 'ts' && v.xyz_m) return `${v.point ?? ''}  ${v.xyz_m.map((x) => x.toFixed(4)).join(', ')} m  ${v.time}`;
  if (v.reading_deg) return `${v.reading_deg.map((x) => x.toFixed(6)).join(', ')}°  ${v.time}`;
  return v.time;
}

function card(which: Which): HTMLElement {
  const s = state[which];
  const logName = t(LOG_NAME[which]);
  const root = h('div', { class: 'card import-preview', id: `imp-${which}`, role: 'region', 'aria-label': t('imp.title', { log: logName }), hidden: !s.open });
  if (!s.open) return root;
  root.append(h('h2', {}, t('imp.title', { log: logName }), ' ', h('span', { class: 'fname', translate: 'no' }, (s.file as File | null)?.name ?? '')));
  const c = s.cand, p = s.preview;
  if (s.error) root.append(h('p', { class: 'note error' }, failureText(s.error)));
  if (!c || !p) {
    root.append(h('p', { class: 'muted' }, t('imp.loading')));
    return root;
  }
  const lang = getLang();
  const mine = presets.filter((x) => x.log === KEY[which]);
  const controls = h('div', { class: 'grid4 import-controls' },
    selectField(which, 'preset', t('imp.preset'), s.preset, [['', t('imp.preset.none')], ...mine.map((x) => [x.id, lang === 'zh' ? x.name.zh : x.name.en] as [string, string])], (v) => applyPreset(which, v), true),
    which === 'incl' ? selectField(which, 'format', t('imp.format'), c.format, [['csv', t('imp.format.csv')], ['nivel', t('imp.format.nivel')]], (v) => change(which, (x) => {
      x.format = v as Cand['format'];
      x.header = v !== 'nivel';
      // a node is a Nivel log's only
      if (v !== 'nivel') x.node = '';
      x.angle = v === 'nivel' ? 'mrad' : 'deg';
    }), true) : null,
    which === 'ts' ? selectField(which, 'axes', t('imp.axes'), s.axes, [['north_east', t('imp.axes.ne')], ['east_north', t('imp.axes.en')]], (v) => {
      s.axes = v as Axes;
      if (!s.bytes || !s.cand) return;
      const seq = ++s.seq;
      // the guesses under the other reading of X and Y
      void previewLog(s.bytes, fileName(s), KEY[which], projectWith(which, currentMapping(which)), s.axes).then((r) => {
        if (seq !== s.seq || !s.cand) return;
        if (r.guess.some(Boolean)) s.cand.roles = r.guess.map((g) => g ?? '');
        return refresh(which, seq);
      });
    }) : null,
    c.format === 'csv' ? h('label', { class: 'check' }, h('input', { type: 'checkbox', id: id(which, 'header'), checked: c.header, onchange: (e: Event) => change(which, (x) => { x.header = (e.target as HTMLInputElement).checked; }) }), t('imp.header')) : null,
    textField(which, 'skip', t('imp.skip'), String(c.skip), (v) => change(which, (x) => { x.skip = Math.max(0, Math.floor(Number(v) || 0)); })),
    c.format === 'csv' ? selectField(which, 'delimiter', t('imp.delimiter'), c.delimiter, [['auto', t('imp.delim.auto')], [',', t('imp.delim.comma')], [';', t('imp.delim.semicolon')], ['\t', t('imp.delim.tab')], ['whitespace', t('imp.delim.ws')]], (v) => change(which, (x) => { x.delimiter = v; })) : null,
    c.format === 'csv' ? selectField(which, 'decimal', t('imp.decimal'), c.decimal, [['auto', t('imp.dec.auto')], ['.', t('imp.dec.dot')], [',', t('imp.dec.comma')]], (v) => change(which, (x) => { x.decimal = v; })) : null,
    which === 'ts' ? selectField(which, 'length', t('imp.lengthUnit'), c.length, LENGTH_UNITS.map((u) => [u, u]), (v) => change(which, (x) => { x.length = v; }), true) : null,
    selectField(which, 'angle', t('imp.angleUnit'), c.angle, ANGLE_UNITS.map((u) => [u, u]), (v) => change(which, (x) => { x.angle = v; }), true),
    ...sensorFields(which, c),
    textField(which, 'timefmt', t('imp.timeFormat'), c.timeFormat, (v) => change(which, (x) => { x.timeFormat = v; }), t('imp.timeFormat.help'), id(which, 'timefmts')),
    h('datalist', { id: id(which, 'timefmts') }, ...TIME_FORMATS.map((f) => h('option', { value: f }))),
    textField(which, 'zone', t('imp.zone'), c.zone, (v) => change(which, (x) => { x.zone = v; }), t('imp.zone.help')),
    textField(which, 'date', t('imp.date'), c.date, (v) => change(which, (x) => { x.date = v; }), t('imp.date.help')));
  root.append(controls);

  // the core's count and problems
  const status = h('div', { class: 'import-status', 'aria-live': 'polite' });
  if (p.mapping_errors.length) status.append(h('div', { class: 'note error' }, t('imp.mappingErrors'), h('ul', {}, ...p.mapping_errors.map((m) => h('li', { 'data-code': m.code }, h('span', { translate: 'no' }, m.key), `: ${mappingText(m)}`)))));
  if (p.failure) status.append(h('div', { class: 'note error' }, `${t('imp.failure')} ${t(`fail.${p.failure.code}` as Key)}`, h('p', { class: 'why' }, p.failure.detail ? coreMessage(p.failure.detail) : p.failure.message)));
  status.append(h('p', { class: 'import-count' }, p.rows_read ? t('imp.count', { clean: p.rows_clean, read: p.rows_read, max: 1000 }) : t('imp.countNone')));
  if (!p.project_used && !p.mapping_errors.length) status.append(h('p', { class: 'muted' }, t('imp.projectLenient')));
  if (p.problems.length && !p.failure) {
    status.append(h('h3', {}, t('imp.problems')), h('ul', { class: 'import-problems' },
      ...p.problems.slice(0, SHOWN_PROBLEMS).map((x) => h('li', { 'data-code': x.code }, t('imp.problem', { line: x.line, column: x.column, reason: problemText(x) })))));
  }
  if (which === 'ts' && !p.failure && !p.mapping_errors.length) {
    const o = p.inspection.measuring_order;
    status.append(h('p', { class: 'import-order' }, o ? t('imp.order', { order: '' }) : t('imp.noOrder'), o ? h('span', { translate: 'no' }, o.join(' → ')) : null));
  }
  root.append(status);

  // the table: a role picker above each column
  const cols = p.inspection.columns;
  const rolesOf = ROLES[which];
  const roleSel = (i: number) => {
    const name = cols[i].name;
    const sel = h('select', { id: id(which, `role-${i + 1}`), 'aria-label': `${t('imp.role', { n: i + 1 })}${name ? ` '${name}'` : ''}`,
      onchange: (e: Event) => change(which, (x) => { x.roles[i] = (e.target as HTMLSelectElement).value; }) },
    h('option', { value: '' }, t('imp.role.none')), ...rolesOf.map((r) => h('option', { value: r }, t(`imp.role.${r}` as Key))));
    sel.value = c.roles[i] ?? '';
    return sel;
  };
  const rows = p.inspection.first_rows;
  const readBy = new Map(p.rows.map((r) => [r.line, r]));
  const table = h('table', { class: 'mini import-table', 'aria-label': t('imp.table', { n: rows.length, file: fileName(s) }) },
    h('thead', {},
      c.format === 'csv' ? h('tr', { class: 'roles' }, h('td', {}), ...cols.map((_, i) => h('th', { scope: 'col' }, roleSel(i))), h('td', {})) : null,
      h('tr', {}, h('th', { scope: 'col', class: 'num' }, t('imp.line')),
        ...cols.map((col, i) => h('th', { scope: 'col', translate: 'no' }, col.name ?? `${i + 1}`)),
        h('th', { scope: 'col' }, t('imp.readAs')))),
    h('tbody', { translate: 'no' }, ...rows.map((r) => {
      const rd = readBy.get(r.line);
      return h('tr', { class: rd?.problem ? 'rejected' : null },
        h('th', { scope: 'row', class: 'num' }, String(r.line)),
        ...cols.map((_, i) => h('td', {}, r.fields?.[i] ?? (i === 0 ? r.problem ?? '' : ''))),
        h('td', { class: 'readas' }, rd ? readText(which, rd) : ''));
    })));
  root.append(h('div', { class: 'scroll' }, table));
  const stored = !!importOf()[KEY[which]];
  root.append(h('div', { class: 'btnrow' },
    h('button', { type: 'button', class: 'btn primary', id: id(which, 'use'), disabled: p.mapping_errors.length > 0, onclick: () => useMapping(which) }, t('imp.use')),
    stored ? h('button', { type: 'button', class: 'btn secondary', id: id(which, 'remove'), onclick: () => removeMapping(which) }, t('imp.reset')) : null,
    h('button', { type: 'button', class: 'btn secondary', id: id(which, 'close'), onclick: () => { s.open = false; rerender(which); document.getElementById(id(which, 'open'))?.setAttribute('aria-expanded', 'false'); document.getElementById(id(which, 'open'))?.focus(); } }, t('imp.close'))));
  if (stored) root.append(h('p', { class: 'muted' }, t('imp.stored')));
  return root;
}

/** The Logs tab's import section: an open button per chosen log and its preview. */
export function importSection(): HTMLElement {
  const out = h('div', { class: 'imports' });
  const buttons = h('div', { class: 'btnrow' });
  for (const which of ['ts', 'incl'] as const) {
    const f = which === 'ts' ? S.ts : S.incl;
    const s = state[which];
    if (s.open && fileId(f) !== s.fileId) {
      // another file: the preview starts again
      s.open = false;
      s.cand = null;
      s.preview = null;
    }
    if (f) buttons.append(h('button', { type: 'button', class: 'btn', id: id(which, 'open'), 'aria-expanded': String(s.open), 'aria-controls': `imp-${which}`, onclick: () => void open(which) }, t('imp.open', { log: t(LOG_NAME[which]) })));
  }
  out.append(buttons, card('ts'), card('incl'));
  return out;
}
