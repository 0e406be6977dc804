// The Project tab: the form (calibration survey, total station, robust estimate, outliers, alarm
// tolerance) with its validation and the derived shield frame; importing a project file.
import { h, clear } from './dom';
import { t, fmt, coreMessage, failureText } from './i18n';
import { failureOf } from './core-error';
import { parseProject, validateProject, deriveFrame, isPolar, defaults, ProjectFileError, type Issue } from './project';
import { afterProjectImport } from './state';
import { store } from './store';
import { S, app, saveProject, announce, keepFocus, panels, setSubtitle } from './app';
import { dropUndo, clearResults, useExample, renderLogs } from './main';
import { steeringFieldset } from './steering-settings';

// ---------------------------------------------------------------- project

export function numInput(id: string, label: string, value: number, set: (v: number) => void, help?: string) {
  const input = h('input', {
    id, type: 'text', inputmode: 'decimal', autocomplete: 'off', spellcheck: 'false', 'aria-describedby': help ? `err-${id} help-${id}` : `err-${id}`,
    value: Number.isFinite(value) ? String(value) : '',
    oninput: (e: Event) => {
      const s = (e.target as HTMLInputElement).value.trim().replace(',', '.');
      set(s === '' ? NaN : Number(s));
      S.touched.add(id);
      projectChanged();
    },
  });
  return h('div', { class: 'field' }, h('label', { for: id }, label), input, h('span', { class: 'err', id: `err-${id}` }),
    help ? h('span', { class: 'help', id: `help-${id}` }, help) : null);
}

export function vecInputs(id: string, legend: string, v: number[], names = ['X', 'Y', 'Z']) {
  return h('fieldset', { class: 'vec' }, h('legend', {}, legend),
    ...[0, 1, 2].map((i) => numInput(`${id}.${i}`, names[i], v[i], (x) => (v[i] = x))));
}

export function select<T extends string | number>(id: string, label: string, value: T, options: [T, string][], set: (v: T) => void) {
  const sel = h('select', { id, onchange: (e: Event) => {
    const raw = (e.target as HTMLSelectElement).value;
    const opt = options.find((o) => String(o[0]) === raw);
    if (opt) set(opt[0]);
    projectChanged();
  } }, ...options.map(([v, l]) => h('option', { value: String(v) }, l)));
  sel.value = String(value);
  return h('div', { class: 'field' }, h('label', { for: id }, label), sel);
}

export function projectChanged(rerender = false) {
  saveProject();
  if (rerender) renderProject();
  else updateValidation();
  setSubtitle();
}

export let validationBox: HTMLElement | null = null;
export let derivedBox: HTMLElement | null = null;

/** A problem's text: the core's message in the UI language. */
export function issueText(i: Issue) {
  return coreMessage(i.msg);
}

/** Is this problem shown? Only for fields typed into, until a Solve or an import asks for all
 * (a fresh form is not a wall of red). A problem of a list (prisms) shows once one of its fields was typed. */
export function shown(i: Issue): boolean {
  if (S.showAllErrors) return true;
  for (const f of S.touched) if (f === i.field || f.startsWith(i.field + '.')) return true;
  return false;
}

export function updateValidation(): Issue[] {
  const all = validateProject(S.project);
  const issues = all.filter(shown);
  for (const el of panels.project.querySelectorAll<HTMLElement>('.err')) el.textContent = '';
  for (const el of panels.project.querySelectorAll('[aria-invalid]')) el.removeAttribute('aria-invalid');
  for (const i of issues) {
    const err = document.getElementById(`err-${i.field}`);
    if (err) err.textContent = issueText(i);
    document.getElementById(i.field)?.setAttribute('aria-invalid', 'true');
  }
  if (validationBox) {
    if (all.length && !issues.length) {
      validationBox.className = 'note info';
      clear(validationBox, t('project.start.hint'));
    } else {
      validationBox.className = issues.length ? 'note error' : 'note ok';
      clear(validationBox, issues.length ? t('project.invalid', { n: issues.length }) : t('project.valid'));
      const orphan = issues.filter((i) => !document.getElementById(`err-${i.field}`));
      if (orphan.length) validationBox.append(h('ul', {}, ...orphan.map((i) => h('li', {}, issueText(i)))));
    }
  }
  if (derivedBox) renderDerived(derivedBox);
  return issues;
}

export function renderDerived(box: HTMLElement) {
  const d = deriveFrame(S.project);
  if (!d) {
    clear(box, h('h3', {}, t('project.derived')), h('p', { class: 'muted' }, t('project.noFrame')));
    return;
  }
  clear(box,
    h('h3', {}, t('project.derived')),
    h('dl', { class: 'kv' },
      h('dt', {}, t('project.length')), h('dd', {}, `${fmt(d.length_m, 5)} m`),
      h('dt', {}, t('project.calPitch')), h('dd', {}, `${fmt(d.pitch_deg, 6)}°`),
      h('dt', {}, t('project.azimuth')), h('dd', {}, `${fmt(d.azimuth_deg, 4)}°`)),
    h('table', { class: 'mini' }, h('caption', {}, t('project.shieldCoords')),
      h('thead', {}, h('tr', {}, h('th', { scope: 'col' }, t('project.prismName')), h('th', { scope: 'col', class: 'num' }, 'x'), h('th', { scope: 'col', class: 'num' }, 'y'), h('th', { scope: 'col', class: 'num' }, 'z'))),
      h('tbody', {}, ...d.prisms.map((p) => h('tr', {}, h('th', { scope: 'row', translate: 'no' }, p.name), ...p.shield_m.map((v) => h('td', { class: 'num' }, fmt(v, 4))))))),
    d.warnings.length ? h('ul', { class: 'warnings' }, ...d.warnings.map((w) => h('li', { class: 'warn' }, coreMessage(w)))) : null);
}

export async function importProjectFile(file: File) {
  let dropped = false;
  try {
    S.project = parseProject(await file.text());
    S.importMsg = () => t('project.imported', { name: file.name });
    S.importErr = false;
    S.showAllErrors = true;
    dropUndo();
    saveProject();
    // the user's project: the example's logs, axis and results must not be used with it
    const r = afterProjectImport({ ts: S.ts, incl: S.incl, axis: S.axis });
    if (r.dropped.length || S.outExample) {
      dropped = r.dropped.length > 0;
      for (const k of r.dropped) {
        S[k] = null;
        void store.set(k, null);
      }
      if (S.outExample) clearResults();
      renderLogs();
    }
  } catch (e) {
    const problem = e instanceof ProjectFileError ? e.problem : null;
    const failure = failureOf(e);
    // the core's problem at its key path (a wrong type, an unknown key: where in the file)
    S.importMsg = () => problem?.key
      ? t('project.importErrorAt', { key: problem.key, msg: coreMessage(problem) })
      : t('project.importError', { msg: problem ? coreMessage(problem) : failureText(failure) });
    S.importErr = true;
  }
  keepFocus(renderProject);
  const said = S.importMsg;
  announce(() => (said ? said() : '') + (dropped ? ' ' + t('example.droppedOnImport') : ''), S.importErr ? 'error' : 'info');
  setSubtitle();
}

export function renderProject() {
  const p = S.project;
  const c = p.calibration;
  const ts = p.total_station;
  const polar = isPolar(ts);
  const fileInput = h('input', { type: 'file', id: 'project-file', accept: '.json,application/json', class: 'file',
    onchange: (e: Event) => {
      const f = (e.target as HTMLInputElement).files?.[0];
      if (f) void importProjectFile(f);
    } });
  validationBox = h('div', { class: 'note' });
  derivedBox = h('div', { class: 'card derived' });
  const prisms = h('fieldset', { class: 'prisms' }, h('legend', {}, t('project.prisms')),
    ...c.prisms.map((pr, i) => h('div', { class: 'prism-row' },
      h('div', { class: 'field name' }, h('label', { for: `calibration.prisms.${i}.name` }, t('project.prismName')),
        h('input', { id: `calibration.prisms.${i}.name`, type: 'text', value: pr.name, 'aria-describedby': `err-calibration.prisms.${i}.name`,
          oninput: (e: Event) => { pr.name = (e.target as HTMLInputElement).value; S.touched.add(`calibration.prisms.${i}.name`); projectChanged(); } }),
        h('span', { class: 'err', id: `err-calibration.prisms.${i}.name` })),
      ...[0, 1, 2].map((k) => numInput(`calibration.prisms.${i}.xyz_m.${k}`, 'XYZ'[k], pr.xyz_m[k], (x) => (pr.xyz_m[k] = x))),
      h('button', { type: 'button', class: 'btn icon', 'aria-label': t('project.removePrism', { name: pr.name || String(i + 1) }),
        onclick: () => { c.prisms.splice(i, 1); projectChanged(true); } }, '×'))),
    h('span', { class: 'err', id: 'err-calibration.prisms' }),
    h('button', { type: 'button', class: 'btn', onclick: () => {
      let n = c.prisms.length + 1;
      while (c.prisms.some((x) => x.name === `P${n}`)) n++;
      c.prisms.push({ name: `P${n}`, xyz_m: [NaN, NaN, NaN] });
      projectChanged(true);
    } }, t('project.addPrism')));

  const tsBox = h('fieldset', {}, h('legend', {}, t('project.ts')),
    h('div', { class: 'radios', role: 'radiogroup' },
      h('label', { class: 'radio' }, h('input', { type: 'radio', name: 'tsmode', value: 'iso', checked: !polar, onchange: () => { p.total_station = { sigma_mm: defaults().sigma_mm }; projectChanged(true); } }), t('project.isotropic')),
      h('label', { class: 'radio' }, h('input', { type: 'radio', name: 'tsmode', value: 'polar', checked: polar, onchange: () => { p.total_station = defaults().polar; projectChanged(true); } }), t('project.polar'))),
    polar
      ? h('div', {}, vecInputs('total_station.station_m', t('project.station'), ts.station_m),
          h('div', { class: 'grid4' },
            numInput('total_station.sigma_hz_arcsec', t('project.sigma_hz'), ts.sigma_hz_arcsec, (v) => (ts.sigma_hz_arcsec = v)),
            numInput('total_station.sigma_v_arcsec', t('project.sigma_v'), ts.sigma_v_arcsec, (v) => (ts.sigma_v_arcsec = v)),
            numInput('total_station.sigma_d_mm', t('project.sigma_d'), ts.sigma_d_mm, (v) => (ts.sigma_d_mm = v)),
            numInput('total_station.sigma_d_ppm', t('project.sigma_ppm'), ts.sigma_d_ppm, (v) => (ts.sigma_d_ppm = v))))
      : numInput('total_station.sigma_mm', t('project.sigma_mm'), ts.sigma_mm ?? defaults().sigma_mm, (v) => ((ts as { sigma_mm: number }).sigma_mm = v)));

  const inc = p.inclinometer;
  const robust = h('fieldset', {}, h('legend', {}, t('project.robust')),
    h('div', { class: 'btnrow' },
      h('button', { type: 'button', class: 'btn', onclick: () => { const d = defaults(); p.inclinometer = { ...p.inclinometer, ...d.paper_inclinometer }; p.outliers = d.paper_outliers; projectChanged(true); } }, t('project.paperValues')),
      h('button', { type: 'button', class: 'btn secondary', onclick: () => { const d = defaults(); p.inclinometer = { ...p.inclinometer, ...d.inclinometer }; p.outliers = d.outliers; projectChanged(true); } }, t('project.defaults'))),
    h('div', { class: 'grid4' },
      numInput('inclinometer.k0', t('project.k0'), inc.k0, (v) => (inc.k0 = v), t('project.help.k0')),
      numInput('inclinometer.k1', t('project.k1'), inc.k1, (v) => (inc.k1 = v), t('project.help.k1')),
      select('inclinometer.start', t('project.start'), inc.start, [['median', t('project.start.median')], ['mean', t('project.start.mean')]], (v) => (inc.start = v)),
      select('inclinometer.covariance', t('project.covariance'), inc.covariance, [['m-sandwich', t('project.cov.m')], ['paper', t('project.cov.paper')]], (v) => (inc.covariance = v)),
      numInput('inclinometer.min_samples', t('project.minSamples'), inc.min_samples, (v) => (inc.min_samples = v)),
      numInput('cycles.max_gap_s', t('project.maxGap'), p.cycles.max_gap_s, (v) => (p.cycles.max_gap_s = v)),
      numInput('cycles.margin_s', t('project.margin'), p.cycles.margin_s, (v) => (p.cycles.margin_s = v)),
      numInput('outliers.alpha', t('project.alpha'), p.outliers.alpha, (v) => (p.outliers.alpha = v), t('project.help.alpha')),
      numInput('design_axis.tolerance_mm', t('project.tolerance'), p.design_axis?.tolerance_mm ?? defaults().tolerance_mm,
        (v) => (p.design_axis = { ...(p.design_axis ?? {}), tolerance_mm: v }), t('project.help.tolerance')),
      select('model', t('project.model'), p.model, [[2, t('project.model2')], [1, t('project.model1')]], (v) => (p.model = v))),
    h('label', { class: 'check' }, h('input', { type: 'checkbox', id: 'outliers.exclude', checked: p.outliers.exclude, onchange: (e: Event) => { p.outliers.exclude = (e.target as HTMLInputElement).checked; projectChanged(); } }), t('project.exclude')));

  clear(panels.project,
    h('div', { class: 'cols' },
      h('div', { class: 'col' },
        h('div', { class: 'card' },
          h('h2', {}, t('project.import')),
          h('div', { class: 'filepick' }, h('label', { for: 'project-file', class: 'btn' }, t('project.file')), fileInput),
          S.importMsg ? h('p', { class: S.importErr ? 'note error' : 'note ok' }, S.importMsg()) : null,
          h('div', { class: 'btnrow' }, h('button', { type: 'button', class: 'btn secondary', onclick: () => void useExample(true) }, t('action.loadExample')))),
        h('div', { class: 'card' },
          h('div', { class: 'field wide' }, h('label', { for: 'name' }, t('project.name')),
            h('input', { id: 'name', type: 'text', value: p.name ?? '', oninput: (e: Event) => { p.name = (e.target as HTMLInputElement).value; projectChanged(); } })),
          h('h2', {}, t('project.calibration')),
          vecInputs('calibration.tail_m', t('project.tail'), c.tail_m),
          vecInputs('calibration.head_m', t('project.head'), c.head_m),
          prisms,
          h('fieldset', { class: 'vec' }, h('legend', {}, t('project.inclCal')),
            numInput('calibration.omega_p_deg', t('project.omega_p'), c.omega_p_deg, (v) => (c.omega_p_deg = v)),
            numInput('calibration.omega_s_deg', t('project.omega_s'), c.omega_s_deg, (v) => (c.omega_s_deg = v)),
            numInput('calibration.theta_deg', t('project.theta'), c.theta_deg, (v) => (c.theta_deg = v))))),
      h('div', { class: 'col' },
        validationBox,
        derivedBox,
        h('div', { class: 'card' }, tsBox, robust, steeringFieldset(p, numInput)))));
  updateValidation();
}
