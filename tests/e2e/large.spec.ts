// A long simulated drive (above the paging threshold of 2000 cycles) solved in the browser: the
// table is paged, a cycle's residuals come from the worker on selection, and the downloads are
// byte-identical to the native CLI's output of the same files. No time is asserted here: the
// timings of the 100 MB log are `make bench-web` (perf.bench.ts).
import { execFileSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { test, expect, ready, tab, ROOT, HAS_PIPELINE, NO_PIPELINE_REASON } from './fixtures';

const CLI = join(process.env.CARGO_TARGET_DIR ?? `${ROOT}target`, 'release', 'shieldpose');
const CYCLES = Number(process.env.E2E_LARGE_CYCLES ?? 2600);

test('a long drive: paged table, residuals on selection, downloads byte-identical to the CLI', async ({ page }) => {
  test.skip(!HAS_PIPELINE, NO_PIPELINE_REASON);
  test.skip(!existsSync(CLI), `no native CLI at ${CLI} (cargo build --release --bin shieldpose)`);
  test.setTimeout(300_000);
  const dir = mkdtempSync(join(tmpdir(), 'sp-large-'));
  try {
    const d = join(dir, 'drive');
    execFileSync(CLI, ['simulate', '--out', d, '--cycles', String(CYCLES), '--seed', '11', '--blunders', '5', '--dropouts', '0.01', '--bad-rows', '5'], { stdio: 'pipe' });
    const R = join(dir, 'R.csv'), RES = join(dir, 'RES.csv'), JS = join(dir, 'R.json');
    execFileSync(CLI, ['solve', '--project', join(d, 'project.json'), '--total-station', join(d, 'ts.csv'), '--inclinometer', join(d, 'incl.csv'),
      '--out', R, '--residuals', RES, '--json', JS, '--design-axis', join(d, 'axis.xml')], { stdio: 'pipe' });
    await page.goto('./');
    await ready(page);
    await page.getByRole('button', { name: 'New project', exact: true }).click();
    await tab(page, 'Project');
    await page.getByLabel('Project file', { exact: true }).setInputFiles(join(d, 'project.json'));
    await expect(page.getByRole('tabpanel', { name: 'Project' }).getByText(/^Imported /)).toBeVisible();
    await tab(page, 'Logs');
    await page.getByLabel('Total station log', { exact: true }).setInputFiles(join(d, 'ts.csv'));
    await page.getByLabel('Inclinometer log', { exact: true }).setInputFiles(join(d, 'incl.csv'));
    await page.getByLabel('Design axis', { exact: true }).setInputFiles(join(d, 'axis.xml'));
    await page.getByRole('button', { name: 'Solve', exact: true }).click();
    await expect(page.getByRole('status')).toContainText(/Solved \d+ cycles/, { timeout: 240_000 });
    await tab(page, 'Results');
    const table = page.getByRole('table', { name: 'Cycle results', exact: true });
    await expect(table).toBeVisible();
    await expect(table.locator('tbody tr')).toHaveCount(250);
    await expect(page.getByText(`rows 1–250 of ${CYCLES}`, { exact: true }).first()).toBeVisible();
    await page.getByRole('button', { name: 'Next rows', exact: true }).first().click();
    await expect(page.getByText(`rows 251–500 of ${CYCLES}`, { exact: true }).first()).toBeVisible();
    const first = table.locator('tbody tr button.cyc').first();
    await first.click();
    await expect(page.locator('.card.residuals:not([aria-busy])').getByRole('table', { name: 'Residuals', exact: true }).or(page.getByText('No residuals for this cycle.'))).toBeVisible();
    await tab(page, 'Export');
    // the CSVs are made on request (the same run again in the cold module's worker, both at once)
    for (const [label, file] of [['Download results CSV', R], ['Download residuals CSV', RES]] as const) {
      const [dl] = await Promise.all([page.waitForEvent('download', { timeout: 120_000 }), page.getByRole('button', { name: label, exact: true }).click()]);
      const got = readFileSync((await dl.path())!);
      const want = readFileSync(file);
      expect(got.length, `${label}: size`).toBe(want.length);
      expect(got.equals(want), `${label}: byte-identical to the CLI`).toBe(true);
    }
    // the JSON export is made on request (the same run again in the worker): the CLI's --json file
    const [dl] = await Promise.all([page.waitForEvent('download', { timeout: 120_000 }), page.getByRole('button', { name: 'Download results JSON', exact: true }).click()]);
    const got = JSON.parse(readFileSync((await dl.path())!, 'utf8'));
    // the CLI names the files by the paths it was given, the app by their names
    const want = JSON.parse(readFileSync(JS, 'utf8').replaceAll(`${d}/`, ''));
    expect(got.cycles.length).toBe(CYCLES);
    expect(got).toEqual(want);
    expect(dl.suggestedFilename()).toMatch(/\.results\.json$/);
    // the stored run (the worker's table, joined from the parts it sent while the run went)
    // comes back after a reload: the same rows, and a cycle's residuals from the stored table
    const res = readFileSync(RES, 'utf8').split('\n').filter((l) => l.startsWith('1,')).length;
    await page.reload();
    await ready(page);
    await tab(page, 'Results');
    await expect(page.getByText(`rows 1–250 of ${CYCLES}`, { exact: true }).first()).toBeVisible();
    await table.locator('tbody tr button.cyc').first().click();
    await expect(page.locator('.card.residuals:not([aria-busy])').getByRole('table', { name: 'Residuals', exact: true }).locator('tbody tr')).toHaveCount(res);
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
});
