// `make bench-report` (also part of `make bench-web`): the HTML report of a long run (issue 11:
// "a report of 86 400 cycles stays under 40 MB and opens in a browser in under 3 s") and the
// printed report at A4. Prints `[perf]` lines and appends them to test-results/bench-web.json;
// asserts NO time (a loaded machine must not fail a correct change). The size limit is asserted
// by crate/tests/report.rs (long run), not here; this prints it beside the browser's timings.
//
// 1. A 30-day drive (`simulate --cycles 86400`, 1 Hz inclinometer to keep the files small; the
//    report does not depend on the sampling rate) solved by the CLI with `--report` and the
//    design axis; the report opened in Chromium from file://, timed by the page's own Navigation
//    Timing (responseEnd, domContentLoaded, load) and Paint Timing (first-contentful-paint), and
//    for comparison the same browser opening an empty page.
// 2. The design_axis drive's report in en and zh with print media emulated at A4 width
//    (210 mm = 794 CSS px): full-page screenshots of what goes on paper (headless Chromium does
//    not paginate a screenshot, so the `@page` margin boxes are not in it), and, where
//    Chromium's `page.pdf` works, the PDF's pages rendered by Ghostscript.
import { execFileSync } from 'node:child_process';
import { appendFileSync, existsSync, mkdirSync, mkdtempSync, rmSync, statSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { test, expect, ROOT, SHARED, SHOTS } from './fixtures';

const CLI = join(process.env.CARGO_TARGET_DIR ?? `${ROOT}target`, 'release', 'shieldpose');
const CYCLES = Number(process.env.E2E_REPORT_CYCLES ?? 86400);
const RECORD = `${ROOT}test-results/bench-web.json`;
mkdirSync(`${ROOT}test-results`, { recursive: true });

function note(name: string, value: string, num?: number, unit?: string) {
  test.info().annotations.push({ type: name, description: value });
  console.log(`[perf] ${name}: ${value}`);
  appendFileSync(RECORD, JSON.stringify({ at: new Date().toISOString(), name, value, ...(num !== undefined ? { num, unit } : {}) }) + '\n');
}

/** The page's own timings (ms from navigation start). */
async function pageTimings(page: import('@playwright/test').Page) {
  return page.evaluate(() => {
    const n = performance.getEntriesByType('navigation')[0] as PerformanceNavigationTiming;
    const fcp = performance.getEntriesByName('first-contentful-paint')[0];
    return { responseEnd: n.responseEnd, dcl: n.domContentLoadedEventEnd, load: n.loadEventEnd, fcp: fcp ? fcp.startTime : NaN, nodes: document.getElementsByTagName('*').length };
  });
}

test('bench: the report of an 86 400-cycle run: size and time to open in Chromium', async ({ page }) => {
  test.skip(!existsSync(CLI), `no native CLI at ${CLI} (cargo build --release --bin shieldpose)`);
  test.setTimeout(600_000);
  const dir = mkdtempSync(join(tmpdir(), 'sp-report-'));
  try {
    const d = join(dir, 'drive');
    execFileSync(CLI, ['simulate', '--out', d, '--cycles', String(CYCLES), '--seed', '1', '--rate-hz', '1', '--blunders', '100', '--bad-rows', '60', '--dropouts', '0.01'], { stdio: 'pipe' });
    const report = join(dir, 'report.html');
    const c0 = Date.now();
    execFileSync(CLI, ['solve', '--project', join(d, 'project.json'), '--total-station', join(d, 'ts.csv'), '--inclinometer', join(d, 'incl.csv'),
      '--design-axis', join(d, 'axis.xml'), '--out', join(dir, 'R.csv'), '--report', report], { stdio: 'pipe', maxBuffer: 1 << 28 });
    note(`CLI solve with --report, ${CYCLES} cycles`, `${((Date.now() - c0) / 1000).toFixed(1)} s`);
    const bytes = statSync(report).size;
    note(`report size, ${CYCLES} cycles`, `${(bytes / 1e6).toFixed(2)} MB (limit 40 MB)`, bytes / 1e6, 'MB');
    expect(bytes).toBeGreaterThan(0);

    const empty = join(dir, 'empty.html');
    writeFileSync(empty, '<!doctype html><meta charset="utf-8"><title>empty</title><p>empty</p>');
    for (let run = 1; run <= 3; run++) {
      await page.goto('about:blank');
      let t = Date.now();
      await page.goto(`file://${empty}`, { waitUntil: 'load' });
      const e = await pageTimings(page);
      const emptyWall = Date.now() - t;
      t = Date.now();
      await page.goto(`file://${report}`, { waitUntil: 'load', timeout: 300_000 });
      const wall = Date.now() - t;
      const r = await pageTimings(page);
      note(`report open, run ${run}`, `load ${r.load.toFixed(0)} ms (DOMContentLoaded ${r.dcl.toFixed(0)} ms, first contentful paint ${r.fcp.toFixed(0)} ms, bytes read by ${r.responseEnd.toFixed(0)} ms; goto→load ${wall} ms wall; ${r.nodes} elements) — empty page: load ${e.load.toFixed(0)} ms, ${emptyWall} ms wall`, r.load, 'ms');
    }
    // what the reader sees first
    await page.setViewportSize({ width: 1024, height: 768 });
    await page.screenshot({ path: `${SHOTS}report-86400-top.png` });
    const summarised = await page.evaluate(() => document.body.innerText.includes('100 cycles') || document.body.innerText.includes('per 100'));
    note('report of the long run says it is summarised', String(summarised));
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
});

test('bench: the printed report at A4 (en and zh), for looking at', async ({ page }) => {
  test.skip(!existsSync(CLI), `no native CLI at ${CLI} (cargo build --release --bin shieldpose)`);
  test.setTimeout(300_000);
  const dir = mkdtempSync(join(tmpdir(), 'sp-print-'));
  const dr = `${SHARED}drives/design_axis/`;
  try {
    for (const lang of ['en', 'zh']) {
      const report = join(dir, `report-${lang}.html`);
      execFileSync(CLI, ['solve', '--project', `${dr}project.json`, '--total-station', `${dr}ts.csv`, '--inclinometer', `${dr}incl.csv`,
        '--design-axis', `${dr}axis.xml`, '--out', join(dir, 'R.csv'), '--report', report, '--lang', lang], { stdio: 'pipe' });
      // A4 portrait at 96 dpi: 210 mm = 794 px
      await page.setViewportSize({ width: 794, height: 1123 });
      await page.emulateMedia({ media: 'print' });
      await page.goto(`file://${report}`, { waitUntil: 'load' });
      await page.screenshot({ path: `${SHOTS}report-print-a4-${lang}.png`, fullPage: true });
      const wide = await page.evaluate(() => [...document.querySelectorAll('table, svg, pre')].filter((e) => e.getBoundingClientRect().right > document.documentElement.clientWidth + 1).map((e) => `${e.tagName.toLowerCase()}.${e.getAttribute('class') ?? ''}`));
      note(`printed report (${lang}): elements wider than A4 portrait`, wide.length ? wide.join(', ') : 'none');
      try {
        const pdf = join(dir, `report-${lang}.pdf`);
        await page.pdf({ path: pdf, format: 'A4', preferCSSPageSize: true, printBackground: true });
        execFileSync('gs', ['-q', '-dNOPAUSE', '-dBATCH', '-sDEVICE=png16m', '-r60', '-dFirstPage=1', '-dLastPage=12', `-sOutputFile=${SHOTS}report-pdf-${lang}-%02d.png`, pdf], { stdio: 'pipe' });
        note(`printed report (${lang}): PDF`, `${(statSync(pdf).size / 1e3).toFixed(0)} kB, pages rendered to ${SHOTS}report-pdf-${lang}-NN.png`);
      } catch (e) {
        note(`printed report (${lang}): PDF`, `not made here (${String((e as Error).message).split('\n')[0]})`);
      }
      await page.emulateMedia({ media: 'screen' });
    }
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
});
