// The Export tab: downloads named by project and time span, the project file, the offline app,
// and clearing the data kept on this device.
import { h, clear, download } from './dom';
import { t, failureText, getLang, type Key } from './i18n';
import { failureOf } from './core-error';
import { cold } from './cold';
import { emptyProject, serializeProject } from './project';
import { downloadStem } from './state';
import { store } from './store';
import { S, setOutput, announce, panels } from './app';
import type { CsvFiles, RunInput } from './pipeline';
import { render, cancelRun } from './main';

// ---------------------------------------------------------------- export

/** the Blob URLs of the current download links (revoked when the links are redrawn) */
export let urls: string[] = [];

export function renderExport() {
  for (const u of urls) URL.revokeObjectURL(u);
  urls = [];
  const link = (label: Key, text: string | Blob, name: string, mime: string) => {
    const u = typeof text === 'string' ? download(text, mime) : URL.createObjectURL(text);
    urls.push(u);
    return h('a', { class: 'btn', href: u, download: name }, t(label));
  };
  const out = S.out;
  // the project's name (or paper-example) and the run's time span: shifts do not collide
  const stem = downloadStem(S.project.name, S.rows, S.outExample);
  const base = downloadStem(S.project.name, [], false);
  clear(panels.export,
    h('div', { class: 'card' },
      h('h2', {}, t('tab.export')),
      out && S.outExample ? h('p', { class: 'note example' }, h('span', { class: 'badge example' }, t('example.badge')), ' ', t('example.note')) : null,
      out
        ? h('div', { class: 'btncol' },
            // a saved run of an older app has its CSVs; else they are made on request (cold module)
            out.files.resultsCsv ? link('export.results', out.files.resultsCsv, `${stem}.results.csv`, 'text/csv')
              : out.inputs ? onRequest('export.results', 'export.csvMaking', 'export.csvFailed', () => csvOf(out.inputs!).then((f) => f.resultsCsv), `${stem}.results.csv`) : null,
            out.files.residualsCsv ? link('export.residuals', out.files.residualsCsv, `${stem}.residuals.csv`, 'text/csv')
              : out.inputs ? onRequest('export.residuals', 'export.csvMaking', 'export.csvFailed', () => csvOf(out.inputs!).then((f) => f.residualsCsv), `${stem}.residuals.csv`) : null,
            // a saved run of an older app has its report; else it is made on request (cold module)
            out.files.reportHtml !== undefined ? link('export.report', out.files.reportHtml, `${stem}.report.html`, 'text/html')
              : out.inputs ? onRequest('export.report', 'export.reportMaking', 'export.reportFailed', () => cold.report(out.inputs!, getLang()), `${stem}.report.html`) : null,
            out.inputs ? onRequest('export.json', 'export.jsonMaking', 'export.jsonFailed', () => cold.json(out.inputs!), `${stem}.results.json`) : null,
            link('export.messages', out.stderrText, `${stem}.messages.txt`, 'text/plain'))
        : h('p', { class: 'muted' }, S.failed ? t('results.failed', { msg: failureText(S.failed) }) : t('export.noResults')),
      h('div', { class: 'btncol' },
        link('export.project', serializeProject(S.project), `${base}.project.json`, 'application/json'),
        location.protocol.startsWith('http') ? h('a', { class: 'btn secondary', href: './shieldpose-offline.html', download: 'shieldpose-offline.html' }, t('export.offline')) : null)),
    h('div', { class: 'card' },
      h('h2', {}, t('export.data')),
      h('p', { class: 'muted' }, t('export.storage')),
      h('button', { type: 'button', class: 'btn danger', onclick: () => void clearAll() }, t('export.clear'))));
}

/** The two CSVs of a run's inputs, made once by one run for both downloads (kept while the inputs
 * are those of the run shown; a failure is not kept). */
const csvs = new WeakMap<RunInput, Promise<CsvFiles>>();
function csvOf(input: RunInput): Promise<CsvFiles> {
  let p = csvs.get(input);
  if (!p) {
    p = cold.csv(input);
    csvs.set(input, p);
    p.catch(() => csvs.delete(input));
  }
  return p;
}

/** The results and residuals CSVs (the app shows the typed results; writing the CSV text was
 * 15–20 % of a run's solving), the JSON export (as large as all other downloads together: 190 MB
 * for a 100 MB log) and the HTML report are made when asked for, by the cold module (cold.ts,
 * loaded on first need) running the run's inputs again in its worker (a few seconds). */
function onRequest(label: Key, making: Key, failed: Key, make: () => Promise<Blob>, name: string) {
  const b = h('button', { type: 'button', class: 'btn' }, t(label)) as HTMLButtonElement;
  b.onclick = async () => {
    b.disabled = true;
    b.setAttribute('aria-busy', 'true');
    b.textContent = t(making);
    try {
      const blob = await make();
      const u = URL.createObjectURL(blob);
      const a = h('a', { href: u, download: name, hidden: true });
      document.body.append(a);
      a.click();
      a.remove();
      setTimeout(() => URL.revokeObjectURL(u), 60_000);
    } catch (e) {
      announce(() => t(failed, { msg: failureText(failureOf(e)) }), 'error');
    } finally {
      b.disabled = false;
      b.removeAttribute('aria-busy');
      b.textContent = t(label);
    }
  };
  return b;
}

export async function clearAll() {
  if (!confirm(t('export.clearConfirm'))) return;
  cancelRun();
  await store.clear();
  try {
    localStorage.removeItem('shieldpose.lang');
    localStorage.removeItem('shieldpose.ui');
  } catch { /* blocked */ }
  S.project = emptyProject();
  S.ts = S.incl = S.axis = S.rings = null;
  setOutput(null);
  S.lastSaved = null;
  S.undo = null;
  S.failed = null;
  S.touched.clear();
  S.showAllErrors = false;
  S.importMsg = null;
  render();
  announce(() => t('export.cleared'));
}
