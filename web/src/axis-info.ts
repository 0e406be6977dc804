// What a chosen design-axis file holds, before a run (issue 12's leftovers): choosing the file
// starts loading the cold module at once and reads the file once, for this summary and for the
// run (cold.ts readAxisFile); the core's `designAxisRead` (crate/src/wasm/design_axis.rs,
// crate/src/design_axis/mod.rs AxisInfo) says which alignment it read, the chainages it covers,
// its unit and warnings — or why the file cannot be read, in the UI language (the core's typed
// message). No rule here: the reading is the core's, this module only shows it.
import { h } from './dom';
import { t, coreMessage, failureText } from './i18n';
import { failureOf, type Failure } from './core-error';
import { readAxisFile, unitKey } from './cold';
import type { CoreMessage } from './core';

/** crate/src/design_axis/mod.rs AxisInfo. */
export interface AxisInfo {
  source: 'landxml' | 'point-table';
  name: string;
  alignments: string[];
  unit: string;
  start_chainage_m: number;
  end_chainage_m: number;
  profile_m: [number, number] | null;
  warnings: string[];
  warning_messages: CoreMessage[];
}

type Read = { info: AxisInfo } | { failure: Failure };

/** Read results by file and the project's `design_axis.linear_unit` (cold.ts unitKey). */
const reads = new WeakMap<File, Map<string, Read>>();

const ID = 'axis-info';

/** The axis file as the core reads it with the project's unit: one read for this summary and the
 * run (cold.ts readAxisFile; cached per file and unit). */
export async function readAxisInfo(f: File, projectJson: string): Promise<Read> {
  const key = unitKey(projectJson);
  const known = reads.get(f)?.get(key);
  if (known) return known;
  let r: Read;
  try {
    r = { info: (await readAxisFile(f, projectJson, f.name)).info };
  } catch (e) {
    r = { failure: failureOf(e) };
  }
  let byUnit = reads.get(f);
  if (!byUnit) reads.set(f, (byUnit = new Map()));
  byUnit.set(key, r);
  return r;
}

const km = (m: number) => m.toFixed(3);

/** Files whose reading was started here (a user's choice: the stored example's axis at start is
 * not read, so that the first page load stays without the cold module). */
const started = new WeakSet<File>();

/** The user chose `f`: loads the cold module now and reads the file; the summary (if shown)
 * is swapped in place once read. */
export function startAxisInfo(f: File, projectJson: string) {
  started.add(f);
  void readAxisInfo(f, projectJson).then((r) => {
    const el = document.getElementById(ID);
    if (el && el.dataset.file === f.name) el.replaceWith(render(r, f.name));
  });
}

/** The summary of `f` when its reading was started (a placeholder until it is read). */
export function axisInfoView(f: File | null, projectJson: string): HTMLElement | null {
  if (!f || !started.has(f)) return null;
  const known = reads.get(f)?.get(unitKey(projectJson));
  if (known) return render(known, f.name);
  // read again with another unit (the project changed)
  startAxisInfo(f, projectJson);
  return h('p', { id: ID, class: 'muted axis-info', 'data-file': f.name, 'aria-live': 'polite' }, t('axisInfo.reading'));
}

function render(r: Read, file: string): HTMLElement {
  if ('failure' in r) {
    return h('div', { id: ID, class: 'note error axis-info', 'data-file': file, 'aria-live': 'polite' }, t('axisInfo.failed'), h('p', { class: 'why' }, failureText(r.failure)));
  }
  const i = r.info;
  const range = { from: km(i.start_chainage_m), to: km(i.end_chainage_m) };
  const what = i.source === 'landxml'
    ? t('axisInfo.landxml', { name: i.name, ...range, unit: i.unit })
    : t('axisInfo.table', { ...range, unit: i.unit });
  const profile = i.profile_m ? t('axisInfo.profile', { from: km(i.profile_m[0]), to: km(i.profile_m[1]) }) : t('axisInfo.planOnly');
  const others = i.alignments.filter((a) => a !== i.name);
  return h('div', { id: ID, class: 'axis-info', 'data-file': file, 'aria-live': 'polite' },
    // (the English texts carry the space between the sentences; Chinese needs none)
    h('p', {}, what, profile),
    others.length ? h('p', { class: 'muted' }, t('axisInfo.others', { n: others.length }), h('span', { translate: 'no' }, others.join(', '))) : null,
    i.warning_messages.length ? h('ul', { class: 'axis-warnings' }, ...i.warning_messages.map((w) => h('li', {}, coreMessage(w)))) : null);
}
