// Performance of the app (issue 4): a 100 MB inclinometer log solved in the browser with
// progress, a responsive page and downloads byte-identical to the native CLI; and the time to
// the first result on the example at first start. Measured numbers go to the test's annotations
// and to stdout (docs/performance.md, "App (issue 4)").
import { execFileSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, rmSync, statSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { test, expect, ready, tab, ROOT, HAS_PIPELINE, NO_PIPELINE_REASON } from './fixtures';

const CLI = join(process.env.CARGO_TARGET_DIR ?? `${ROOT}target`, 'release', 'shieldpose');
const CYCLES = Number(process.env.E2E_BIG_CYCLES ?? 22000);

function note(name: string, value: string) {
  test.info().annotations.push({ type: name, description: value });
  console.log(`[perf] ${name}: ${value}`);
}

test('a 100 MB inclinometer log: progress, a responsive page, and results equal to the CLI', async ({ page }) => {
  test.skip(!HAS_PIPELINE, NO_PIPELINE_REASON);
  test.skip(!existsSync(CLI), `no native CLI at ${CLI} (cargo build --release --bin shieldpose)`);
  test.setTimeout(300_000);
  const dir = mkdtempSync(join(tmpdir(), 'sp-big-'));
  try {
    const d = join(dir, 'drive');
    execFileSync(CLI, ['simulate', '--out', d, '--cycles', String(CYCLES), '--seed', '11', '--blunders', '5', '--dropouts', '0.01', '--bad-rows', '5'], { stdio: 'pipe' });
    const incl = join(d, 'incl.csv');
    const inclBytes = statSync(incl).size;
    expect(inclBytes, 'incl.csv ≥ 100 MB').toBeGreaterThanOrEqual(100e6);
    const R = join(dir, 'R.csv'), RES = join(dir, 'RES.csv');
    execFileSync(CLI, ['solve', '--project', join(d, 'project.json'), '--total-station', join(d, 'ts.csv'), '--inclinometer', incl,
      '--out', R, '--residuals', RES, '--design-axis', join(d, 'axis.xml')], { stdio: 'pipe' });

    await page.goto('./');
    await ready(page);
    await page.getByRole('button', { name: 'New project', exact: true }).click();
    await tab(page, 'Project');
    await page.getByLabel('Project file', { exact: true }).setInputFiles(join(d, 'project.json'));
    await expect(page.getByRole('tabpanel', { name: 'Project' }).getByText(/^Imported /)).toBeVisible();
    await tab(page, 'Logs');
    await page.getByLabel('Total station log', { exact: true }).setInputFiles(join(d, 'ts.csv'));
    await page.getByLabel('Inclinometer log', { exact: true }).setInputFiles(incl);
    await page.getByLabel('Design axis', { exact: true }).setInputFiles(join(d, 'axis.xml'));

    // main-thread responsiveness, measured in the page: a setTimeout(0) ping loop records how
    // late each ping runs (any long task on the main thread shows up as a late ping)
    await page.evaluate(() => {
      const w = window as unknown as { __lag: { pings: [number, number][]; stop: boolean } };
      w.__lag = { pings: [], stop: false };
      let last = performance.now();
      const ping = () => {
        const now = performance.now();
        w.__lag.pings.push([now, now - last]);
        last = now;
        if (!w.__lag.stop) setTimeout(ping, 0);
      };
      setTimeout(ping, 0);
    });
    const t0 = Date.now();
    await page.evaluate(() => performance.mark('shieldpose:solve-click'));
    await page.getByRole('button', { name: 'Solve', exact: true }).click();
    await expect(page.locator('.ptext')).toContainText(/[\d,]+ rows\/s, [\d.]+ MB\/s/);
    // round trips from the test while the worker reads: each must come back promptly too
    let maxRoundTrip = 0;
    let lastProgress = '';
    const status = page.getByRole('status');
    while (!/Solved \d+ cycles/.test((await status.textContent()) ?? '')) {
      expect(Date.now() - t0, 'the run finishes within 180 s').toBeLessThan(180_000);
      const s = Date.now();
      await page.evaluate(() => new Promise((r) => setTimeout(r, 0)));
      maxRoundTrip = Math.max(maxRoundTrip, Date.now() - s);
      const p = (await page.locator('.ptext').textContent().catch(() => '')) ?? '';
      if (/MB\/s/.test(p)) lastProgress = p;
      await page.waitForTimeout(100);
    }
    const wall = Date.now() - t0;
    // keep pinging for ~3 s after the run is done: showing the results (table, plots, download
    // links, IndexedDB) must not block the page either
    await page.waitForTimeout(3000);
    const roundTrip = Date.now();
    await page.evaluate(() => new Promise((r) => setTimeout(r, 0)));
    const afterRoundTrip = Date.now() - roundTrip;
    // split at the mark the app sets when the worker's output arrives: pings that ended before
    // it measure the run (reading and solving in the worker), later ones the rendering of the
    // results on the main thread
    const lag = await page.evaluate(() => {
      const w = window as unknown as { __lag: { pings: [number, number][]; stop: boolean } };
      w.__lag.stop = true;
      const start = performance.getEntriesByName('shieldpose:run-output').at(-1)!.startTime;
      const click = performance.getEntriesByName('shieldpose:solve-click').at(-1)?.startTime ?? 0;
      const run = w.__lag.pings.filter(([t]) => t > click && t <= start);
      const after = w.__lag.pings.filter(([t]) => t > start);
      const max = (a: [number, number][]) => a.reduce((m, [, l]) => Math.max(m, l), 0);
      const end = w.__lag.pings.at(-1)?.[0] ?? start;
      return { n: run.length, max: max(run), after: max(after), nAfter: after.length, afterMs: end - start, runMs: start - click };
    });
    const statusText = (await status.textContent()) ?? '';
    const secs = Number(/in ([\d.]+) s/.exec(statusText)?.[1]);
    const total = inclBytes + statSync(join(d, 'ts.csv')).size;
    note('incl.csv', `${(inclBytes / 1e6).toFixed(1)} MB, ${CYCLES} cycles`);
    note('import+solve (worker)', `${secs} s = ${(total / 1e6 / secs).toFixed(1)} MB/s over ${(total / 1e6).toFixed(1)} MB (wall ${(wall / 1000).toFixed(1)} s from the click to "Solved")`);
    note('last progress text', lastProgress);
    note('main-thread max delay during the run', `${lag.max.toFixed(1)} ms over ${lag.n} pings in ${(lag.runMs / 1000).toFixed(1)} s; max test round trip ${maxRoundTrip} ms`);
    note('main-thread max delay after the output arrived (table, plots, Blob URLs, IndexedDB)', `${lag.after.toFixed(1)} ms over ${lag.nAfter} pings in ${(lag.afterMs / 1000).toFixed(1)} s; test round trip ${afterRoundTrip} ms`);
    expect(lag.n).toBeGreaterThan(100);
    expect(lag.max, 'longest main-thread stall while the worker runs (ms)').toBeLessThan(200);
    expect(lag.afterMs, 'pinged for ≥ 3 s after the output arrived').toBeGreaterThanOrEqual(2900);
    expect(lag.nAfter).toBeGreaterThan(100);
    expect(lag.after, 'longest main-thread stall after the output arrived (ms)').toBeLessThan(200);

    await tab(page, 'Results');
    const table = page.getByRole('table', { name: 'Cycle results', exact: true });
    await expect(table).toBeVisible();
    // a long run is shown a page at a time
    await expect(table.locator('tbody tr')).toHaveCount(250);
    await expect(page.getByText(`rows 1–250 of ${CYCLES}`, { exact: true }).first()).toBeVisible();
    await page.getByRole('button', { name: 'Next rows', exact: true }).first().click();
    await expect(page.getByText(`rows 251–500 of ${CYCLES}`, { exact: true }).first()).toBeVisible();
    // a cycle's residuals come from the worker on selection
    const first = table.locator('tbody tr button.cyc').first();
    const cyc = (await first.textContent())!;
    await first.click();
    await expect(page.locator('.card.residuals:not([aria-busy])')).toContainText(/Residuals|No residuals/);
    await expect(page.locator('.card.residuals:not([aria-busy])').getByRole('table', { name: 'Residuals', exact: true }).or(page.getByText('No residuals for this cycle.'))).toBeVisible();
    note('selected cycle (residuals from the worker)', cyc);
    await tab(page, 'Export');
    for (const [label, file] of [['Download results CSV', R], ['Download residuals CSV', RES]] as const) {
      const [dl] = await Promise.all([page.waitForEvent('download'), page.getByRole('link', { name: label, exact: true }).click()]);
      const got = readFileSync((await dl.path())!);
      const want = readFileSync(file);
      note(label, `${got.length} bytes`);
      expect(got.length, `${label}: size`).toBe(want.length);
      expect(got.equals(want), `${label}: byte-identical to the CLI`).toBe(true);
    }
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
});

test('first result on the example ≤ 1.5 s after navigation', async ({ browser }) => {
  test.skip(!HAS_PIPELINE, NO_PIPELINE_REASON);
  const times: number[] = [];
  for (let i = 0; i < 3; i++) {
    // a fresh context each time: empty storage, so the example is solved at first start
    const ctx = await browser.newContext({ baseURL: test.info().project.use.baseURL, locale: 'en-US' });
    const page = await ctx.newPage();
    await page.goto('./');
    await expect(page.getByRole('table', { name: 'Cycle results', exact: true }).locator('tbody tr')).toHaveCount(60);
    const ms = await page.evaluate(() => performance.getEntriesByName('shieldpose:first-result')[0]?.startTime ?? NaN);
    expect(ms, 'the app marks shieldpose:first-result').not.toBeNaN();
    times.push(ms);
    await ctx.close();
  }
  note('first result (ms after navigation start)', times.map((x) => x.toFixed(0)).join(', '));
  expect(Math.min(...times)).toBeLessThanOrEqual(1500);
  expect(times.filter((x) => x <= 1500).length, 'at least 2 of 3 runs within 1.5 s').toBeGreaterThanOrEqual(2);
});
