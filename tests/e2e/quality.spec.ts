// Issue 11 (app part): the selected cycle's residual view shows the MDB and external reliability
// of each observation as in the residuals CSV download, the global test and the unchecked warning;
// the guidance view draws the tail/head standard ellipses in plan with a text alternative.
import { readFileSync } from 'node:fs';
import type { Page } from '@playwright/test';
import { test, expect, ready, tab, parseCsv, EXAMPLE, SHOTS, HAS_PIPELINE, NO_PIPELINE_REASON, toZh } from './fixtures';

const CYCLE = '5';
const OBS = 'P1.x';

/** the MDB cell of one observation in the residual table named `name` */
const mdbCell = (page: Page, name: string) =>
  page.getByRole('table', { name, exact: true }).locator('tbody tr').filter({ has: page.getByRole('rowheader', { name: OBS, exact: true }) }).locator('td.mdb');

test('residual view: MDB equals the residuals CSV, global test and ellipses shown, in en and zh', async ({ page }) => {
  test.skip(!HAS_PIPELINE, NO_PIPELINE_REASON);
  await page.goto('./');
  await ready(page);
  // the first-start paper example
  await tab(page, 'Results');
  const table = page.getByRole('table', { name: 'Cycle results', exact: true });
  await expect(table.locator('tbody tr')).toHaveCount(60);
  await tab(page, 'Export');
  const [dl] = await Promise.all([page.waitForEvent('download'), page.getByRole('button', { name: 'Download residuals CSV', exact: true }).click()]);
  const csv = parseCsv(readFileSync((await dl.path())!, 'utf8'));
  const col = (n: string) => csv.header.indexOf(n);
  expect(col('mdb')).toBe(col('flagged') + 1);
  const row = csv.rows.find((r) => r[col('cycle')] === CYCLE && r[col('observation')] === OBS)!;
  expect(row).toBeTruthy();
  const mdb = Number(row[col('mdb')]);
  expect(mdb).toBeGreaterThan(0);
  const unchecked = csv.rows.filter((r) => r[col('cycle')] === CYCLE && r[col('redundancy')] !== '' && Number(r[col('redundancy')]) < 0.01).length;

  await tab(page, 'Results');
  await table.locator(`tbody tr[data-cycle="${CYCLE}"] button`).click();
  await expect(mdbCell(page, 'Residuals')).toHaveText(mdb.toFixed(2));
  const box = page.locator('.card.residuals');
  await expect(box.locator('.global-test')).toContainText(/Global test: σ0² = [\d.]+, bounds \[[\d.]+, [\d.]+\] \(redundancy \d+\): (passed|failed)/);
  // δ0 = Φ⁻¹(1 − α/2) + Φ⁻¹(0.80) and c = Φ⁻¹(1 − α/2): their difference is Φ⁻¹(0.80) = 0.841621
  const legend = (await box.locator('.mdb-legend').textContent()) ?? '';
  const m = /\|w\| > ([\d.]+)\).*δ0 = ([\d.]+)/.exec(legend);
  expect(m, legend).not.toBeNull();
  expect(Math.abs(Number(m![2]) - Number(m![1]) - 0.841621)).toBeLessThan(1e-3);
  // α itself: the paper example's project has outliers.alpha 0.001, and c = Φ⁻¹(1 − α/2) = 3.291 (normal table)
  const project = JSON.parse(readFileSync(`${EXAMPLE}project.json`, 'utf8')) as { outliers?: { alpha?: number } };
  const alpha = project.outliers?.alpha ?? 0.001;
  expect(legend).toContain(`at significance α = ${alpha} `);
  if (alpha === 0.001) expect(Math.abs(Number(m![1]) - 3.291)).toBeLessThan(1e-3);
  if (unchecked) await expect(box.getByRole('note')).toContainText(`Warning: ${unchecked} observation(s)`);
  else await expect(box.locator('.unchecked')).toHaveCount(0);
  const plan = page.locator('.guidance').getByRole('img', { name: new RegExp(`^Standard ellipses in plan of cycle ${CYCLE}: Tail: semi-axes [\\d.]+ mm`) });
  await expect(plan).toBeVisible();
  await expect(plan.locator('path.ell-tail')).toHaveCount(1);
  await expect(page.locator('.plan-scale')).toContainText(/Ellipses drawn ×[\d.]+: scale bar [\d.]+ mm/);
  for (const [w, hgt] of [[1024, 768], [390, 844]]) {
    await page.setViewportSize({ width: w, height: hgt });
    await page.waitForTimeout(200);
    await page.screenshot({ path: `${SHOTS}${w}x${hgt}-quality-en.png`, fullPage: true });
    expect(await page.evaluate(() => document.documentElement.scrollWidth <= window.innerWidth + 1)).toBe(true);
  }

  await page.setViewportSize({ width: 1024, height: 768 });
  await toZh(page);
  await expect(mdbCell(page, '残差')).toHaveText(mdb.toFixed(2));
  await expect(box.locator('.global-test')).toContainText(/整体检验：σ0² = [\d.]+，界限/);
  await expect(page.locator('.guidance').getByRole('img', { name: new RegExp(`^周期 ${CYCLE} 的平面标准误差椭圆`) })).toBeVisible();
  for (const [w, hgt] of [[1024, 768], [390, 844]]) {
    await page.setViewportSize({ width: w, height: hgt });
    await page.waitForTimeout(200);
    await page.screenshot({ path: `${SHOTS}${w}x${hgt}-quality-zh.png`, fullPage: true });
    expect(await page.evaluate(() => document.documentElement.scrollWidth <= window.innerWidth + 1)).toBe(true);
  }
  await page.getByLabel('语言').selectOption('en');
});
