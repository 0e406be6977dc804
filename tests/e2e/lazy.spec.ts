// The lazily loaded cold module (docs/performance.md "the lazy module"; web/src/cold.ts): the first
// page load fetches exactly the files web/scripts/budget.mjs counts as initial (the hot wasm, no
// cold chunk), the first start solves the example with its design axis without the cold module,
// and the cold module arrives on first need — the report, a design axis of the user's, the import
// preview — with a visible loading state, giving the same results as the CLI's expected files.
import { execFileSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import type { Page } from '@playwright/test';
import { test, expect, ready, tab, showPlots, importAndSolve, parseCsv, ROOT, SHARED, SHOTS } from './fixtures';

// the page's own fetches only (the service worker would precache the cold module in the background)
test.use({ serviceWorkers: 'block' });

const budget = () => JSON.parse(readFileSync(`${ROOT}dist/.vite/budget.json`, 'utf8')) as { initial: string[]; lazy: string[] };
const D = `${SHARED}drives/design_axis/`;
const CLI = join(process.env.CARGO_TARGET_DIR ?? `${ROOT}target`, 'release', 'shieldpose');

/** The app's JS/CSS/wasm files the page fetched, relative to dist/ (the service worker is not there). */
function assets(requests: string[]): string[] {
  return [...new Set(requests.filter((u) => /^http:/.test(u)).map((u) => new URL(u).pathname.replace(/^\//, '')).filter((p) => /\.(js|css|wasm)$/.test(p)))].sort();
}

/** Records every cold-loading status line shown (it can be brief). */
async function watchLoading(page: Page) {
  await page.addInitScript(() => {
    const w = window as unknown as { coldShown: string[] };
    w.coldShown = [];
    new MutationObserver((ms) => {
      for (const m of ms) for (const n of m.addedNodes) if (n instanceof HTMLElement && n.classList.contains('cold-loading')) w.coldShown.push(n.textContent ?? '');
    }).observe(document, { childList: true, subtree: true });
  });
}
const shown = (page: Page) => page.evaluate(() => (window as unknown as { coldShown: string[] }).coldShown);

/** the plots' chunk (plot-loader.ts) */
const isPlotsChunk = (f: string) => /(^|\/)plots-[^/]*\.(js|css)$/.test(f);

test('the first load fetches only the hot module; the report brings the cold one', async ({ page, requests }) => {
  const b = budget();
  expect(b.initial.some((f) => /shieldpose_bg-.*\.wasm$/.test(f))).toBe(true);
  expect(b.lazy.some((f) => /shieldpose_cold_bg-.*\.wasm$/.test(f))).toBe(true);
  await watchLoading(page);
  await page.goto('./');
  await ready(page);
  // the first-start example, solved with its design axis (pre-encoded: no cold module)
  const table = page.getByRole('table', { name: 'Cycle results', exact: true });
  await expect(table.locator('tbody tr')).toHaveCount(60);
  await page.waitForLoadState('networkidle');
  // the plots' chunk is fetched at idle once results are shown (for the browser's own print; it
  // is not needed for them, as the service worker's precache of the lazy files is not)
  expect(assets(requests).filter((f) => !isPlotsChunk(f))).toEqual(b.initial.filter((f) => f !== 'sw.js').sort());
  expect(await page.evaluate(() => document.documentElement.dataset.coldLoaded)).toBeUndefined();
  expect(await shown(page)).toEqual([]);
  // the example ran in a worker whose module is the page's own run chunk (engine.ts coreWorker;
  // no second copy of the run's code or of the glue), not on the main thread
  const run = b.initial.find((f) => /(^|\/)run-[^/]*\.js$/.test(f));
  expect(run).toBeTruthy();
  expect(page.workers().map((w) => new URL(w.url()).pathname.replace(/^\//, ''))).toContain(run);
  await tab(page, 'Logs');
  await expect(page.getByText('Running on the main thread', { exact: false })).toHaveCount(0);
  await tab(page, 'Export');

  // first need: the report (the CSVs too: made on request by the cold module, below). The cold wasm is held back until the loading line has been seen
  // (and photographed at phone width: no sideways scrolling).
  let release: () => void = () => {};
  const held = new Promise<void>((r) => (release = r));
  await page.route(/_cold_bg-.*\.wasm$/, async (route) => {
    await held;
    await route.continue();
  });
  await page.setViewportSize({ width: 390, height: 844 });
  const download = page.waitForEvent('download');
  await page.getByRole('button', { name: 'Download report', exact: true }).click();
  const line = page.locator('.cold-loading');
  await expect(line).toBeVisible();
  await expect(line).toHaveText('Loading the report and design-axis module…');
  await expect(page.getByRole('button', { name: 'Making the report…', exact: true })).toBeDisabled();
  expect(await page.evaluate(() => document.documentElement.scrollWidth <= window.innerWidth)).toBe(true);
  await page.screenshot({ path: `${SHOTS}390x844-cold-loading.png` });
  release();
  const dl = await download;
  await expect(line).toHaveCount(0);
  await page.setViewportSize({ width: 1024, height: 768 });
  expect(dl.suggestedFilename()).toMatch(/\.report\.html$/);
  const html = readFileSync((await dl.path())!, 'utf8');
  expect(html).toMatch(/^<!DOCTYPE html>/i);
  // the example's 60 cycles and its axis are in it
  expect(html).toContain('paper-example-axis.xml');
  expect(await shown(page)).toEqual(['Loading the report and design-axis module…']);
  const after = assets(requests);
  const cold = after.filter((f) => !b.initial.includes(f));
  expect(cold.some((f) => /shieldpose_cold_bg-.*\.wasm$/.test(f))).toBe(true);
  expect(cold.every((f) => b.lazy.includes(f))).toBe(true);
  // the JSON export: the cold module is there already (no second loading line)
  const [dj] = await Promise.all([page.waitForEvent('download'), page.getByRole('button', { name: 'Download results JSON', exact: true }).click()]);
  const json = JSON.parse(readFileSync((await dj.path())!, 'utf8'));
  expect(json.cycles.length).toBe(60);
  // the results CSV of the example with its design axis (the same cold module)
  const [dc] = await Promise.all([page.waitForEvent('download'), page.getByRole('button', { name: 'Download results CSV', exact: true }).click()]);
  const csv = parseCsv(readFileSync((await dc.path())!, 'utf8'));
  const k = csv.header.indexOf('hdev_tail_mm');
  expect(k).toBeGreaterThan(0);
  expect(csv.rows.filter((r) => r[k] !== '').length).toBe(60);
  expect(await shown(page)).toHaveLength(1);
});

test("a design axis of the user's brings the cold module; the deviations are expected.csv's", async ({ page, requests }) => {
  const b = budget();
  await watchLoading(page);
  await page.goto('./');
  await ready(page);
  await expect(page.getByRole('table', { name: 'Cycle results', exact: true }).locator('tbody tr')).toHaveCount(60);
  expect(assets(requests).some((f) => b.lazy.includes(f) && !isPlotsChunk(f))).toBe(false);
  await page.getByRole('button', { name: 'New project', exact: true }).click();
  await importAndSolve(page, { project: `${D}project.json`, ts: `${D}ts.csv`, incl: `${D}incl.csv`, axis: `${D}axis.xml` });
  expect(await shown(page)).toEqual(['Loading the report and design-axis module…']);
  // the chosen axis is read at once and described: the file's <Alignment> (staStart 2000,
  // length 270) and its profile's first and last <PVI> (2000, 2270)
  await expect(page.locator('#axis-info')).toHaveText("LandXML alignment 'DEMO-TBM-AXIS': chainage 2000.000 to 2270.000 m (file unit m). Profile from chainage 2000.000 to 2270.000 m.");
  expect(assets(requests).some((f) => /shieldpose_cold_bg-.*\.wasm$/.test(f))).toBe(true);
  await tab(page, 'Export');
  const [dl] = await Promise.all([page.waitForEvent('download'), page.getByRole('button', { name: 'Download results CSV', exact: true }).click()]);
  const got = parseCsv(readFileSync((await dl.path())!, 'utf8'));
  const want = parseCsv(readFileSync(`${D}expected.csv`, 'utf8'));
  expect(got.header).toEqual(want.header);
  expect(got.rows.length).toBe(want.rows.length);
  for (const name of ['chainage_tail_m', 'hdev_tail_mm', 'vdev_tail_mm', 'hdev_head_mm', 'vdev_head_mm', 'alarm']) {
    const k = want.header.indexOf(name);
    for (let i = 0; i < want.rows.length; i++) {
      const [g, w] = [got.rows[i][k], want.rows[i][k]];
      if (w === '') expect(g).toBe('');
      else expect(Math.abs(Number(g) - Number(w))).toBeLessThanOrEqual(1e-6 * Math.max(1, Math.abs(Number(w))));
    }
  }
  // the report, made by the cold module on request, is the CLI's file byte for byte
  if (existsSync(CLI)) {
    const out = join(mkdtempSync(join(tmpdir(), 'sp-lazy-')), 'report.html');
    execFileSync(CLI, ['solve', '--project', 'project.json', '--total-station', 'ts.csv', '--inclinometer', 'incl.csv', '--design-axis', 'axis.xml',
      '--out', join(out, '..', 'r.csv'), '--residuals', join(out, '..', 'res.csv'), '--report', out], { cwd: D, stdio: 'pipe' });
    const [dr] = await Promise.all([page.waitForEvent('download'), page.getByRole('button', { name: 'Download report', exact: true }).click()]);
    expect(readFileSync((await dr.path())!, 'utf8')).toBe(readFileSync(out, 'utf8'));
  }
});

test("the plots are a chunk of their own: drawn when their card is scrolled to, before the Print button prints, and at the browser's own print", async ({ page, requests }) => {
  const b = budget();
  const isPlots = isPlotsChunk;
  expect(b.lazy.some(isPlots)).toBe(true);
  expect(b.initial.some(isPlots)).toBe(false);
  await page.goto('./');
  await ready(page);
  await expect(page.getByRole('table', { name: 'Cycle results', exact: true }).locator('tbody tr')).toHaveCount(60);
  await page.waitForLoadState('networkidle');
  // the first screen: guidance and table; the plot card is below them, not drawn yet (the chunk
  // is not part of the first load; it is fetched at idle once results are shown, for Ctrl+P)
  await expect(page.locator('.plots figure.plot')).toHaveCount(0);
  await showPlots(page);
  await expect(page.getByRole('figure', { name: 'Pitch and roll (°)', exact: true }).locator('canvas')).toHaveCount(1);
  expect(assets(requests).some(isPlots)).toBe(true);

  // Print on a fresh page (the plots not scrolled to): they are drawn before window.print
  const p2 = await page.context().newPage();
  await p2.goto('./');
  await ready(p2);
  await expect(p2.getByRole('table', { name: 'Cycle results', exact: true }).locator('tbody tr')).toHaveCount(60);
  await p2.evaluate(() => {
    const w = window as unknown as { plotsAtPrint: number };
    w.plotsAtPrint = -1;
    window.print = () => { w.plotsAtPrint = document.querySelectorAll('.plots figure.plot canvas').length; };
  });
  await p2.getByRole('button', { name: 'Print', exact: true }).click();
  await expect.poll(() => p2.evaluate(() => (window as unknown as { plotsAtPrint: number }).plotsAtPrint)).toBeGreaterThan(0);
  await p2.close();

  // the browser's own print (Ctrl+P) on a fresh page, the plots not scrolled to: the chunk came at
  // idle, and `beforeprint` draws them at once (print cannot wait for a fetch)
  const p3 = await page.context().newPage();
  const fetched: string[] = [];
  p3.on('request', (r) => { fetched.push(new URL(r.url()).pathname); });
  await p3.goto('./');
  await ready(p3);
  await expect(p3.getByRole('table', { name: 'Cycle results', exact: true }).locator('tbody tr')).toHaveCount(60);
  await expect(p3.locator('.plots figure.plot')).toHaveCount(0);
  await expect.poll(() => fetched.some(isPlots)).toBe(true);
  await p3.waitForLoadState('networkidle');
  const drawn = await p3.evaluate(async () => {
    window.dispatchEvent(new Event('beforeprint'));
    const figures = document.querySelectorAll('.plots figure.plot canvas').length;
    await new Promise<void>((r) => queueMicrotask(r));
    return figures;
  });
  expect(drawn).toBeGreaterThan(0);
  await p3.close();
});

test('a broken axis file is refused by the cold reader with its line, before the run', async ({ page }) => {
  await page.goto('./');
  await ready(page);
  await expect(page.getByRole('table', { name: 'Cycle results', exact: true }).locator('tbody tr')).toHaveCount(60);
  await tab(page, 'Logs');
  await page.getByLabel('Design axis', { exact: true }).setInputFiles({ name: 'broken.xml', mimeType: 'application/xml', buffer: Buffer.from('<?xml version="1.0"?>\n<LandXML>\n<Alignments>\n</LandXML>\n') });
  await page.getByRole('button', { name: 'Solve', exact: true }).click();
  await expect(page.getByRole('status')).toContainText('broken.xml:', { timeout: 60_000 });
});

test('the Logs, Project and Export tabs are chunks of their own: fetched when the tab is shown, and drawn', async ({ page, requests }) => {
  const isProjectChunk = (f: string) => /(^|\/)view-project-[^/]*\.js$/.test(f);
  const isExportChunk = (f: string) => /(^|\/)view-export-[^/]*\.js$/.test(f);
  const isLogsChunk = (f: string) => /(^|\/)view-logs-[^/]*\.js$/.test(f) && !/view-logs-parts-/.test(f);
  expect(budget().lazy.some(isProjectChunk)).toBe(true);
  expect(budget().lazy.some(isExportChunk)).toBe(true);
  expect(budget().lazy.some(isLogsChunk)).toBe(true);
  await page.goto('./');
  await ready(page);
  await expect(page.getByRole('table', { name: 'Cycle results', exact: true }).locator('tbody tr')).toHaveCount(60);
  await page.waitForLoadState('networkidle');
  expect(assets(requests).some(isProjectChunk)).toBe(false);
  expect(assets(requests).some(isExportChunk)).toBe(false);
  expect(assets(requests).some(isLogsChunk)).toBe(false);
  await tab(page, 'Logs');
  // the example's files listed in their zones, and the run's summary
  await expect(page.getByRole('button', { name: 'Solve', exact: true })).toBeVisible();
  await expect(page.locator('#panel-logs')).toContainText('ts.csv');
  expect(assets(requests).some(isLogsChunk)).toBe(true);
  await tab(page, 'Export');
  await expect(page.getByRole('button', { name: 'Download results CSV', exact: true })).toBeVisible();
  expect(assets(requests).some(isExportChunk)).toBe(true);
  expect(assets(requests).some(isProjectChunk)).toBe(false);
  await tab(page, 'Project');
  // the example's project in the form, with its derived shield frame
  await expect(page.getByLabel('Project file', { exact: true })).toBeAttached();
  await expect(page.locator('.derived')).toContainText('6.88006 m');
  expect(assets(requests).some(isProjectChunk)).toBe(true);
  // a reload with the Project tab current draws it at boot
  await page.reload();
  await ready(page);
  await expect(page.locator('.derived')).toContainText('6.88006 m');
});
