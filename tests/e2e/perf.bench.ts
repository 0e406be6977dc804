// `make bench-web` (tests/e2e/playwright.bench.config.ts): the browser timings of the app — a
// 100 MB inclinometer log solved in the browser (throughput, main-thread stalls, peak JS heap)
// and the time to the first result on the example at first start. Numbers are printed as
// `[perf] …` lines and recorded in test-results/bench-web.json; NO time is asserted (a loaded
// machine must not fail a correct change). The functional checks of a long run (paging,
// downloads byte-identical to the CLI) are in large.spec.ts, part of `make web-test`.
import { execFileSync } from 'node:child_process';
import { appendFileSync, existsSync, mkdirSync, mkdtempSync, readFileSync, rmSync, statSync } from 'node:fs';
import { loadavg, tmpdir } from 'node:os';
import { join } from 'node:path';
import { test, expect, ready, tab, ROOT, HAS_PIPELINE, NO_PIPELINE_REASON } from './fixtures';

const CLI = join(process.env.CARGO_TARGET_DIR ?? `${ROOT}target`, 'release', 'shieldpose');
const CYCLES = Number(process.env.E2E_BIG_CYCLES ?? 22000);
/** the app's run over two workers (reader + solver, the default) and over one (`?workers=1`) */
const WORKERS = (process.env.E2E_BENCH_WORKERS ?? '2,1').split(',').map(Number);
/** runs per worker count (the machine is shared: a few runs show the spread) */
const REPEAT = Math.max(1, Number(process.env.E2E_BENCH_REPEAT ?? 1));
/** an existing drive of `simulate` (project.json, ts.csv, incl.csv, axis.xml) instead of a new one */
const BIG_DIR = process.env.E2E_BIG_DIR;
const load = () => `load average ${loadavg().map((x) => x.toFixed(2)).join(', ')} (uptime)`;

const RECORD = `${ROOT}test-results/bench-web.json`;
mkdirSync(`${ROOT}test-results`, { recursive: true });

/** prints a measured number and appends it (one JSON object a line) to test-results/bench-web.json */
function note(name: string, value: string, num?: number, unit?: string) {
  test.info().annotations.push({ type: name, description: value });
  console.log(`[perf] ${name}: ${value}`);
  appendFileSync(RECORD, JSON.stringify({ at: new Date().toISOString(), name, value, ...(num !== undefined ? { num, unit } : {}) }) + '\n');
}

const t2 = (t: Record<string, number> | undefined) => t?.workers === 2;

test('bench: a 100 MB inclinometer log imported and solved in the browser', async ({ browser }) => {
  test.skip(!HAS_PIPELINE, NO_PIPELINE_REASON);
  test.skip(!existsSync(CLI), `no native CLI at ${CLI} (cargo build --release --bin shieldpose)`);
  test.setTimeout(300_000);
  const dir = mkdtempSync(join(tmpdir(), 'sp-big-'));
  try {
    const d = BIG_DIR ?? join(dir, 'drive');
    if (!BIG_DIR) execFileSync(CLI, ['simulate', '--out', d, '--cycles', String(CYCLES), '--seed', '11', '--blunders', '5', '--dropouts', '0.01', '--bad-rows', '5'], { stdio: 'pipe' });
    const incl = join(d, 'incl.csv');
    const inclBytes = statSync(incl).size;
    expect(inclBytes, 'incl.csv ≥ 100 MB').toBeGreaterThanOrEqual(100e6);
    const R = join(dir, 'R.csv'), RES = join(dir, 'RES.csv');
    const c0 = Date.now();
    execFileSync(CLI, ['solve', '--project', join(d, 'project.json'), '--total-station', join(d, 'ts.csv'), '--inclinometer', incl,
      '--out', R, '--residuals', RES, '--design-axis', join(d, 'axis.xml')], { stdio: 'pipe' });
    const cliS = (Date.now() - c0) / 1000;
    note('native CLI solve (same files, reference)', `${cliS.toFixed(1)} s = ${((inclBytes + statSync(join(d, 'ts.csv')).size) / 1e6 / cliS).toFixed(1)} MB/s; ${load()}`, (inclBytes + statSync(join(d, 'ts.csv')).size) / 1e6 / cliS, 'MB/s');
    for (const workers of WORKERS.flatMap((w) => Array<number>(REPEAT).fill(w))) {
    const ctx = await browser.newContext({ baseURL: test.info().project.use.baseURL, locale: 'en-US', viewport: { width: 1024, height: 768 } });
    const page = await ctx.newPage();
    note('run', `${workers} worker(s)${workers === 1 ? ' (?workers=1)' : ''}; ${load()}`);
    await page.goto(workers === 1 ? './?workers=1' : './');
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
      const w = window as unknown as { __lag: { pings: [number, number][]; stop: boolean; heap: number; long: [number, number][] } };
      w.__lag = { pings: [], stop: false, heap: 0, long: [] };
      // the moment the status line says "Solved" (the end of the wall time, in the page's clock)
      const live = document.querySelector('[role=status]')!;
      new MutationObserver(() => {
        if (/Solved \d+ cycles/.test(live.textContent ?? '') && !performance.getEntriesByName('bench:solved').length) performance.mark('bench:solved');
      }).observe(live, { childList: true, characterData: true, subtree: true });
      // Chromium's long tasks (> 50 ms on the main thread): [start, duration]
      try {
        new PerformanceObserver((l) => { for (const e of l.getEntries()) w.__lag.long.push([e.startTime, e.duration]); }).observe({ type: 'longtask', buffered: true });
      } catch { /* no long-task API */ }
      let last = performance.now();
      const ping = () => {
        const now = performance.now();
        // peak main-thread JS heap (Chromium's performance.memory; the worker's heap is not in it)
        w.__lag.heap = Math.max(w.__lag.heap, (performance as unknown as { memory?: { usedJSHeapSize: number } }).memory?.usedJSHeapSize ?? 0);
        w.__lag.pings.push([now, now - last]);
        last = now;
        if (!w.__lag.stop) setTimeout(ping, 0);
      };
      setTimeout(ping, 0);
    });
    const t0 = Date.now();
    await page.evaluate(() => {
      performance.mark('shieldpose:solve-click');
      // the click event itself (Playwright's click comes some ms after the mark above)
      document.addEventListener('click', (e) => {
        if ((e.target as HTMLElement | null)?.closest?.('#solve') && !performance.getEntriesByName('bench:click').length) performance.mark('bench:click');
      }, { capture: true });
    });
    await page.getByRole('button', { name: 'Solve', exact: true }).click();
    await expect(page.locator('.ptext')).toContainText(/[\d,]+ rows\/s, [\d.]+ MB\/s/);
    // round trips from the test while the worker reads: each must come back promptly too
    let maxRoundTrip = 0;
    let lastProgress = '';
    const status = page.getByRole('status');
    while (!/Solved \d+ cycles/.test((await status.textContent()) ?? '')) {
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
    // split at the mark the app sets when the worker's last message arrives: pings that ended before
    // it measure the run (reading and solving in the worker), later ones the rendering of the
    // results on the main thread
    const lag = await page.evaluate(() => {
      const w = window as unknown as { __lag: { pings: [number, number][]; stop: boolean } };
      w.__lag.stop = true;
      // (the parts arrive while the run goes: the run ends with its last message)
      const start = (performance.getEntriesByName('shieldpose:run-done').at(-1) ?? performance.getEntriesByName('shieldpose:run-output').at(-1)!).startTime;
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
    const heap = await page.evaluate(() => (window as unknown as { __lag: { heap: number } }).__lag.heap);
    const timings = await page.evaluate(() => (performance.getEntriesByName('shieldpose:run-timings').at(-1) as PerformanceMark | undefined)?.detail as Record<string, number> | undefined);
    const long = await page.evaluate(() => {
      const w = window as unknown as { __lag: { long: [number, number][] } };
      const click = performance.getEntriesByName('shieldpose:solve-click').at(-1)?.startTime ?? 0;
      const l = w.__lag.long.filter(([t]) => t >= click);
      // the app's steps of showing the run (performance.measure 'shieldpose:…') and its parts' arrivals
      const steps = performance.getEntriesByType('measure').filter((e) => e.name.startsWith('shieldpose:') && e.name !== 'shieldpose:part' && e.startTime >= click)
        .map((e) => `${e.name.slice(11)} ${e.duration.toFixed(0)} ms @${(e.startTime - click).toFixed(0)}`);
      const partEntries = performance.getEntriesByName('shieldpose:part').filter((e) => e.startTime >= click);
      const parts = partEntries.map((e) => (e.startTime - click).toFixed(0));
      const partMs = partEntries.map((e) => e.duration);
      return { n: l.length, over100: l.filter(([, d]) => d > 100).length, max: l.reduce((m, [, d]) => Math.max(m, d), 0),
        list: l.map(([t, d]) => `${d.toFixed(0)} ms @${(t - click).toFixed(0)}`).join(', '), steps: steps.join(', '), parts: `${parts.length} parts from @${parts[0]} to @${parts.at(-1)}`
          + (partMs.some((d) => d > 0) ? `, each made into rows in max ${Math.max(...partMs).toFixed(1)} ms, ${partMs.reduce((a, b) => a + b, 0).toFixed(0)} ms in all` : '') };
    });
    // the run's flow in the page's clock, from the click: when the workers started (their own
    // clocks, as epoch ms, mapped onto the page's), when the solver had solved the last cycle,
    // when the result parts and the final message arrived, when the status said "Solved"
    const flow = await page.evaluate(() => {
      const click = (performance.getEntriesByName('bench:click').at(-1) ?? performance.getEntriesByName('shieldpose:solve-click').at(-1))?.startTime ?? 0;
      const at = (n: string) => performance.getEntriesByName(n).filter((e) => e.startTime >= click).map((e) => e.startTime - click);
      const t = (performance.getEntriesByName('shieldpose:run-timings').at(-1) as PerformanceMark | undefined)?.detail as Record<string, number> | undefined;
      const rel = (abs: number | undefined) => (typeof abs === 'number' ? abs - performance.timeOrigin - click : NaN);
      const parts = at('shieldpose:part');
      return { posted: at('shieldpose:run-posted')[0] ?? NaN, start: rel(t?.startAt), reader: rel(t?.reader_startAt), solved: rel(t?.solvedAt), done: at('shieldpose:run-done')[0] ?? NaN,
        shown: at('bench:solved')[0] ?? NaN, n: parts.length, first: parts[0] ?? NaN, last: parts.at(-1) ?? NaN };
    });
    const ms = (x: number) => (Number.isFinite(x) ? `${x.toFixed(0)}` : 'n/a');
    const vsEnd = (x: number) => (Number.isFinite(x) && Number.isFinite(flow.solved) ? `${x - flow.solved >= 0 ? '+' : ''}${(x - flow.solved).toFixed(0)}` : 'n/a');
    note('run flow (ms after the click event; [±ms] against the solver\'s end)', `posted to the workers @${ms(flow.posted)}, solver worker start @${ms(flow.start)}${t2(timings) ? `, reader start @${ms(flow.reader)}` : ''}, solver end @${ms(flow.solved)}; `
      + `${flow.n} parts, first @${ms(flow.first)} [${vsEnd(flow.first)}], last @${ms(flow.last)} [${vsEnd(flow.last)}]; final message @${ms(flow.done)} [${vsEnd(flow.done)}]; "Solved" shown @${ms(flow.shown)} [${vsEnd(flow.shown)}]`,
      flow.shown - flow.solved, 'ms');
    note('incl.csv', `${(inclBytes / 1e6).toFixed(1)} MB, ${CYCLES} cycles`, inclBytes / 1e6, 'MB');
    note('import+solve (worker)', `${secs} s = ${(total / 1e6 / secs).toFixed(1)} MB/s over ${(total / 1e6).toFixed(1)} MB`, total / 1e6 / secs, 'MB/s');
    // the page's own clock (click mark to the status line's change); the test's polled time as a check
    const shownS = Number.isFinite(flow.shown) ? flow.shown / 1000 : wall / 1000;
    note('import+solve (click to "Solved", wall)', `${shownS.toFixed(2)} s = ${(total / 1e6 / shownS).toFixed(1)} MB/s (polled by the test: ${(wall / 1000).toFixed(1)} s)`, total / 1e6 / shownS, 'MB/s');
    note('last progress text', lastProgress);
    note('main-thread max delay during the run', `${lag.max.toFixed(1)} ms over ${lag.n} pings in ${(lag.runMs / 1000).toFixed(1)} s; max test round trip ${maxRoundTrip} ms`, lag.max, 'ms');
    note('main-thread max delay after the output arrived (table, plots, Blob URLs, IndexedDB)', `${lag.after.toFixed(1)} ms over ${lag.nAfter} pings in ${(lag.afterMs / 1000).toFixed(1)} s; test round trip ${afterRoundTrip} ms`, lag.after, 'ms');
    if (timings) note('worker time split (ms)', Object.entries(timings).filter(([k]) => !k.endsWith('At')).map(([k, v]) => `${k} ${Math.round(v)}`).join(', '));
    note('main-thread long tasks from the click on (PerformanceObserver longtask, > 50 ms)', `${long.n} long tasks, ${long.over100} over 100 ms, longest ${long.max.toFixed(0)} ms`, long.max, 'ms');
    note('long tasks (duration @ ms after the click)', long.list);
    note('showing the run (main-thread steps, duration @ ms after the click)', `${long.steps}; ${long.parts}`);
    note('peak main-thread JS heap (performance.memory.usedJSHeapSize, sampled per ping)', `${(heap / 1e6).toFixed(1)} MB`, heap / 1e6, 'MB');
    if (timings) {
      // CPU work per worker: the performance.now() sums inside each worker (load-independent
      // only as far as the worker was not descheduled; quote with the load)
      const t = timings;
      const solver = (t.push ?? 0) + (t.finish ?? 0) + (t.outputs ?? 0) + (t.prepare ?? 0);
      const reader = t.workers === 2 ? (t.reader_push ?? 0) + (t.reader_finish ?? 0) : NaN;
      note('busy per worker (ms)', t.workers === 2
        ? `reader ${Math.round(reader)} (push ${Math.round(t.reader_push)}, Blob wait ${Math.round(t.reader_wait)}, blocked by the solver ${Math.round(t.reader_blocked)}), solver ${Math.round(solver)} (jobs ${Math.round(t.push)}, idle waiting for jobs ${Math.round(t.idle ?? 0)}, outputs ${Math.round(t.outputs)}, parts ${Math.round(t.prepare ?? 0)})`
        : `one worker ${Math.round(solver)} (push ${Math.round(t.push)}, Blob wait ${Math.round(t.wait)}, finish ${Math.round(t.finish)}, outputs ${Math.round(t.outputs)}, parts ${Math.round(t.prepare ?? 0)})`);
    }
    await ctx.close();
    }

  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
});

test('bench: first result on the example after navigation', async ({ browser }) => {
  test.skip(!HAS_PIPELINE, NO_PIPELINE_REASON);
  const times: number[] = [];
  for (let i = 0; i < 3; i++) {
    // a fresh context each time: empty storage, so the example is solved at first start
    const ctx = await browser.newContext({ baseURL: test.info().project.use.baseURL, locale: 'en-US' });
    const page = await ctx.newPage();
    await page.goto('./');
    await expect(page.getByRole('table', { name: 'Cycle results', exact: true }).locator('tbody tr')).toHaveCount(60);
    const ms = await page.evaluate(() => performance.getEntriesByName('shieldpose:first-result')[0]?.startTime ?? NaN);
    times.push(ms);
    await ctx.close();
  }
  note('first result (ms after navigation start, 3 fresh contexts)', times.map((x) => x.toFixed(0)).join(', '), Math.min(...times), 'ms');
});
