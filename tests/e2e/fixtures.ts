import { test as base, expect, type Page } from '@playwright/test';
import { readFileSync, existsSync, mkdirSync } from 'node:fs';
import { fileURLToPath } from 'node:url';

export const ROOT = fileURLToPath(new URL('../../', import.meta.url));
/** shared/: $SHIELDPOSE_SHARED, else beside the repository (as CI lays it out), else /work/shared */
export const SHARED = process.env.SHIELDPOSE_SHARED?.replace(/\/?$/, '/') ?? (existsSync(`${ROOT}../shared/drives`) ? `${ROOT}../shared/` : '/work/shared/');
export const EXAMPLE = `${SHARED}drives/paper_example/`;
export const SHOTS = `${ROOT}test-results/screenshots/`;
mkdirSync(SHOTS, { recursive: true });

const dts = `${ROOT}web/pkg/shieldpose.d.ts`;
/** The chunked Pipeline class of the wasm core (lands on main with the pipeline work). */
export const HAS_PIPELINE = process.env.E2E_ASSUME_PIPELINE === "1" || existsSync(dts) && /class Pipeline\b/.test(readFileSync(dts, 'utf8'));
export const NO_PIPELINE_REASON = 'the wasm core in web/pkg has no Pipeline class yet (chunked pipeline not merged from main): nothing can be solved';

/** Every request of every page is recorded; none may leave the page's own origin. */
export const test = base.extend<{ requests: string[] }>({
  requests: [
    async ({ context }, use) => {
      const seen: string[] = [];
      const csp: string[] = [];
      context.on('request', (r) => seen.push(r.url()));
      context.on('console', (m) => { if (/Content Security Policy/i.test(m.text())) csp.push(m.text()); });
      await use(seen);
      expect(csp, 'CSP violations').toEqual([]);
      const foreign = seen.filter((u) => {
        if (/^(blob|data|file|about|chrome-extension):/.test(u)) return false;
        return new URL(u).host !== `127.0.0.1:${process.env.E2E_PORT ?? 4178}` && !/^http:\/\/127\.0\.0\.1:\d+\//.test(u);
      });
      expect(foreign, 'requests to another origin').toEqual([]);
    },
    { auto: true },
  ],
});
export { expect };

export async function ready(page: Page) {
  await page.waitForFunction(() => document.body.dataset.ready === '1');
}

/** Switches the UI to Chinese and waits until the page is drawn in it (the Chinese texts are a
 * chunk of their own: the page is drawn again once it has arrived). */
export async function toZh(page: Page) {
  await page.getByLabel('Language').selectOption('zh');
  await expect(page.locator('html')).toHaveAttribute('lang', 'zh-Hans');
}

export async function tab(page: Page, name: string) {
  await page.getByRole('tab', { name, exact: true }).click();
}

/** Scrolls the results' plot card into view and waits for its plots: they are a chunk of their
 * own, loaded and drawn when the card comes near the viewport (web/src/plot-loader.ts). */
export async function showPlots(page: Page) {
  await page.locator('.plots').scrollIntoViewIfNeeded();
  await page.locator('.plots figure.plot').first().waitFor();
}

/** Imports the example (or given) files through the labelled inputs and solves. */
export async function importAndSolve(page: Page, files: { project?: string; ts: string; incl: string; axis?: string; rings?: string }) {
  if (files.project) {
    await tab(page, 'Project');
    await page.getByLabel('Project file', { exact: true }).setInputFiles(files.project);
    await expect(page.getByRole('tabpanel', { name: 'Project' }).getByText(/^Imported /)).toBeVisible();
  }
  await tab(page, 'Logs');
  await page.getByLabel('Total station log', { exact: true }).setInputFiles(files.ts);
  await page.getByLabel('Inclinometer log', { exact: true }).setInputFiles(files.incl);
  if (files.axis) await page.getByLabel('Design axis', { exact: true }).setInputFiles(files.axis);
  if (files.rings) await page.getByLabel('Rings file', { exact: true }).setInputFiles(files.rings);
  await page.getByRole('button', { name: 'Solve', exact: true }).click();
  await expect(page.getByRole('status')).toContainText(/Solved \d+ cycles/, { timeout: 60_000 });
}

export function parseCsv(text: string): { header: string[]; rows: string[][] } {
  const lines = text.split('\n').filter((l) => l.length);
  return { header: lines[0].split(','), rows: lines.slice(1).map((l) => l.split(',')) };
}

/** Compares a results CSV with expected.csv with the tolerances of drives/README.md. */
export function compareResults(actual: string, expected: string) {
  const a = parseCsv(actual), e = parseCsv(expected);
  expect(a.header.slice(0, e.header.length)).toEqual(e.header);
  expect(a.rows.length).toBe(e.rows.length);
  const tol = (col: string, ev: number): [number, 'abs' | 'rel'] => {
    if (/^sd_/.test(col)) return [0.01, 'rel'];
    if (/^(tail|head)_/.test(col) || /^chainage_/.test(col)) return [1e-6, 'abs'];
    if (/^[hv]dev_/.test(col)) return [1e-3, 'abs'];
    if (/_deg$/.test(col)) return [1e-7, 'abs'];
    if (/^sd_/.test(col)) return [0.01, 'rel'];
    if (col === 'sigma0') return [1e-4, 'rel'];
    return [0, 'abs'];
  };
  const exact = new Set(['cycle', 'time', 'status', 'prisms', 'excluded', 'incl_samples', 'incl_rejected', 'flagged', 'alarm']);
  e.rows.forEach((er, i) => {
    const ar = a.rows[i];
    e.header.forEach((col, j) => {
      const ev = er[j], av = ar[a.header.indexOf(col)];
      if (exact.has(col) || ev === '') {
        if (col === 'status' && ev.startsWith('error: ')) expect(av.startsWith('error: ')).toBe(true);
        else expect(av, `cycle ${er[0]} ${col}`).toBe(ev);
        return;
      }
      const [t, kind] = tol(col, Number(ev));
      const decimals = (av.split('.')[1] ?? '').length;
      const widen = 0.5 * 10 ** -decimals;
      const diff = Math.abs(Number(av) - Number(ev));
      const lim = kind === 'abs' ? t + widen : t * Math.abs(Number(ev)) + widen;
      expect(diff, `cycle ${er[0]} ${col}: ${av} vs ${ev}`).toBeLessThanOrEqual(lim);
    });
  });
}
