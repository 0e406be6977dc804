// The Export tab: downloads named by project and time span, the project file, the offline app,
// and clearing the data kept on this device.
import { h, clear, download } from './dom';
import { t, failureText, type Key } from './i18n';
import { failureOf } from './core-error';
import { emptyProject, serializeProject } from './project';
import { downloadStem } from './state';
import { store } from './store';
import { S, setOutput, announce, panels, engine } from './app';
import { render, cancelRun } from './main';
import type { RunInput } from './pipeline';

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
            link('export.results', out.files.resultsCsv, `${stem}.results.csv`, 'text/csv'),
            link('export.residuals', out.files.residualsCsv, `${stem}.residuals.csv`, 'text/csv'),
            out.files.reportHtml !== undefined ? link('export.report', out.files.reportHtml, `${stem}.report.html`, 'text/html') : null,
            out.inputs ? jsonButton(out.inputs, `${stem}.results.json`) : null,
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

/** The JSON export is as large as all other downloads together (190 MB for a 100 MB log): it is
 * made when asked for, by running the run's inputs again in the worker (a few seconds). */
function jsonButton(input: RunInput, name: string) {
  const b = h('button', { type: 'button', class: 'btn' }, t('export.json')) as HTMLButtonElement;
  b.onclick = async () => {
    b.disabled = true;
    b.setAttribute('aria-busy', 'true');
    b.textContent = t('export.jsonMaking');
    try {
      const blob = await engine.json(input);
      const u = URL.createObjectURL(blob);
      const a = h('a', { href: u, download: name, hidden: true });
      document.body.append(a);
      a.click();
      a.remove();
      setTimeout(() => URL.revokeObjectURL(u), 60_000);
    } catch (e) {
      announce(() => t('export.jsonFailed', { msg: failureText(failureOf(e)) }), 'error');
    } finally {
      b.disabled = false;
      b.removeAttribute('aria-busy');
      b.textContent = t('export.json');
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
  S.ts = S.incl = S.axis = null;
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
