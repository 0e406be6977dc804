import type { Server } from 'node:http';
import { test, expect, ready, tab, importAndSolve, EXAMPLE, ROOT, HAS_PIPELINE } from './fixtures';
// @ts-expect-error plain ESM helper
import { startServer } from './server.mjs';

test('offline: after the service worker cached the app, a reload without network still solves', async ({ page, context }) => {
  const server: Server = await startServer(0);
  const port = (server.address() as { port: number }).port;
  try {
    await page.goto(`http://127.0.0.1:${port}/`);
    await ready(page);
    await page.evaluate(async () => {
      await navigator.serviceWorker.ready;
      if (!navigator.serviceWorker.controller) await new Promise((r) => navigator.serviceWorker.addEventListener('controllerchange', r, { once: true }));
    });
  } finally {
    await new Promise((r) => server.close(r));
    server.closeAllConnections?.();
  }
  await context.setOffline(true);
  await page.reload();
  await ready(page);
  await expect(page.getByRole('tab', { name: 'Results', exact: true })).toBeVisible();
  if (HAS_PIPELINE) {
    await importAndSolve(page, { ts: `${EXAMPLE}ts.csv`, incl: `${EXAMPLE}incl.csv` });
    await tab(page, 'Results');
    await expect(page.getByRole('table', { name: 'Cycle results', exact: true }).locator('tbody tr')).toHaveCount(60);
  } else {
    // the wasm itself still loads offline (from the precache)
    const ok = await page.evaluate(async () => {
      const u = [...performance.getEntriesByType('resource')].map((e) => e.name).find((n) => n.endsWith('.wasm'));
      if (!u) return false;
      return WebAssembly.validate(await (await fetch(u)).arrayBuffer());
    });
    expect(ok).toBe(true);
  }
  await context.setOffline(false);
});

test('file:// single-file build opens, imports and solves', async ({ page }) => {
  const errors: string[] = [];
  page.on('pageerror', (e) => errors.push(e.message));
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  await page.goto(`file://${ROOT}dist/shieldpose-offline.html`);
  await ready(page);
  await expect(page.getByRole('tablist')).toBeVisible();
  if (HAS_PIPELINE) {
    await expect(page.getByRole('table', { name: 'Cycle results', exact: true }).locator('tbody tr')).toHaveCount(60);
    await importAndSolve(page, { project: `${EXAMPLE}project.json`, ts: `${EXAMPLE}ts.csv`, incl: `${EXAMPLE}incl.csv` });
    await tab(page, 'Results');
    await expect(page.getByRole('table', { name: 'Cycle results', exact: true }).locator('tbody tr')).toHaveCount(60);
    await expect(page.getByText('Running on the main thread')).toHaveCount(0);
    // the run went over the two workers (reader and solver, web/src/jobs.ts), from file:// too
    expect(await page.evaluate(() => (performance.getEntriesByName('shieldpose:run-timings').at(-1) as PerformanceMark | undefined)?.detail?.workers)).toBe(2);
  } else {
    // the core loads in the worker from the inlined bytes; only the missing Pipeline stops it
    await expect(page.getByRole('status')).toContainText('no Pipeline class');
  }
  expect(errors.filter((e) => !/Pipeline/.test(e))).toEqual([]);
});
