// The app in the field (issue 12): no stale state, portrait tablets, one time display, full
// zh-CN, keyboard, axe-core, themes, print, editable tolerance, download names. Each test fails
// on the app before issue 12.
import { readFileSync, writeFileSync, mkdtempSync, existsSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { test, expect, ready, tab, showPlots, importAndSolve, parseCsv, EXAMPLE, SHARED, SHOTS, ROOT, HAS_PIPELINE, NO_PIPELINE_REASON, toZh } from './fixtures';
import { latinInZh, layoutProblems, axeSerious } from './checks';

const D = `${SHARED}drives/design_axis/`;
const HAS_EXAMPLE_AXIS = existsSync(`${ROOT}static/example/axis.xml`);
const table = (page: import('@playwright/test').Page) => page.getByRole('table', { name: 'Cycle results', exact: true });

test.beforeEach(() => {
  test.skip(!HAS_PIPELINE, NO_PIPELINE_REASON);
});

test('importing a project after the example drops its logs and axis: the user\'s drive is never solved against the example\'s axis', async ({ page }) => {
  test.skip(!HAS_EXAMPLE_AXIS, 'this build has no example axis');
  await page.goto('./');
  await ready(page);
  await expect(table(page).locator('tbody tr')).toHaveCount(60);
  await expect(table(page).getByRole('columnheader', { name: /^Chainage/ })).toHaveCount(1);
  await tab(page, 'Logs');
  await expect(page.locator('.drop').nth(2)).toContainText('paper-example-axis.xml');
  await tab(page, 'Project');
  await page.getByLabel('Project file', { exact: true }).setInputFiles(`${D}project.json`);
  await expect(page.getByRole('status')).toContainText("The example's logs and design axis were removed");
  await tab(page, 'Logs');
  for (let i = 0; i < 3; i++) await expect(page.locator('.drop').nth(i).locator('.fname')).toHaveText('No file');
  // the example's results are gone too (they do not belong to this project)
  await tab(page, 'Results');
  await expect(table(page)).toHaveCount(0);
  await tab(page, 'Logs');
  await page.getByLabel('Total station log', { exact: true }).setInputFiles(`${D}ts.csv`);
  await page.getByLabel('Inclinometer log', { exact: true }).setInputFiles(`${D}incl.csv`);
  await page.getByRole('button', { name: 'Solve', exact: true }).click();
  await expect(page.getByRole('status')).toContainText(/Solved 60 cycles/, { timeout: 60_000 });
  await tab(page, 'Results');
  // no axis: no chainage/deviation columns, the guidance says so, no example badge
  await expect(table(page).getByRole('columnheader', { name: /^Chainage/ })).toHaveCount(0);
  await expect(page.locator('.guidance')).toContainText('No design axis loaded');
  await expect(page.locator('.badge.example')).toHaveCount(0);
  await tab(page, 'Export');
  const [dl] = await Promise.all([page.waitForEvent('download'), page.getByRole('button', { name: 'Download results CSV', exact: true }).click()]);
  const got = parseCsv(readFileSync((await dl.path())!, 'utf8'));
  expect(got.header).not.toContain('chainage_tail_m');
  // the attitude equals the drive's expected results (axis columns aside)
  const exp = parseCsv(readFileSync(`${D}expected.csv`, 'utf8'));
  const yaw = (t: { header: string[]; rows: string[][] }, i: number) => Number(t.rows[i][t.header.indexOf('yaw_deg')]);
  for (const i of [0, 30, 59]) expect(Math.abs(yaw(got, i) - yaw(exp, i))).toBeLessThan(1e-7);
});

test('the example\'s results carry an "Example data" badge and file names that say so', async ({ page }) => {
  await page.goto('./');
  await ready(page);
  await expect(table(page).locator('tbody tr')).toHaveCount(60);
  await expect(page.locator('.brand .badge.example')).toHaveText('Example data');
  await expect(page.getByRole('tabpanel', { name: 'Results' }).locator('.note.example')).toContainText('Example data');
  await tab(page, 'Logs');
  await expect(page.locator('.drop').first()).toContainText('paper-example-ts.csv');
  await tab(page, 'Export');
  const [dl] = await Promise.all([page.waitForEvent('download'), page.getByRole('button', { name: 'Download results CSV', exact: true }).click()]);
  // the example's time span: first and last cycle of expected.csv
  expect(dl.suggestedFilename()).toBe('paper-example_20250916T074518-20250916T081454.results.csv');
  // the user's run is not badged
  await page.getByRole('button', { name: 'New project', exact: true }).click();
  await importAndSolve(page, { project: `${EXAMPLE}project.json`, ts: `${EXAMPLE}ts.csv`, incl: `${EXAMPLE}incl.csv` });
  await expect(page.locator('.badge.example')).toHaveCount(0);
});

test('download names carry the project and the time span (shifts do not collide)', async ({ page }) => {
  await page.goto('./');
  await ready(page);
  await page.getByRole('button', { name: 'New project', exact: true }).click();
  await importAndSolve(page, { project: `${D}project.json`, ts: `${D}ts.csv`, incl: `${D}incl.csv`, axis: `${D}axis.xml` });
  await tab(page, 'Export');
  const names: string[] = [];
  for (const l of ['Download results CSV', 'Download residuals CSV', 'Download report', 'Download log messages']) {
    // the CSVs and the report are made on request (buttons: the cold module runs the inputs again)
    const el = l === 'Download log messages' ? page.getByRole('link', { name: l, exact: true }) : page.getByRole('button', { name: l, exact: true });
    const [dl] = await Promise.all([page.waitForEvent('download'), el.click()]);
    names.push(dl.suggestedFilename());
  }
  // the project's name made file-safe (':' and blanks → '_', at most 60 characters), then the first
  // and last cycle time of expected.csv in its zone (+02:00)
  const name = JSON.parse(readFileSync(`${D}project.json`, 'utf8')).name as string;
  const stem = name.replace(/[:\s]+/g, '_').slice(0, 60);
  const exp = parseCsv(readFileSync(`${D}expected.csv`, 'utf8'));
  const span = [exp.rows[0][1], exp.rows[exp.rows.length - 1][1]].map((s) => s.slice(0, 19).replace(/[-:]/g, '')).join('-');
  expect(span).toBe('20251103T150518-20251103T152938');
  for (const n of names) expect([`${stem}_${span}.results.csv`, `${stem}_${span}.residuals.csv`, `${stem}_${span}.report.html`, `${stem}_${span}.report.json`, `${stem}_${span}.messages.txt`]).toContain(n);
  expect(new Set(names).size).toBe(4);
});

test('a failed run clears the old results and says what failed', async ({ page }) => {
  const dir = mkdtempSync(join(tmpdir(), 'sp-'));
  const bad = join(dir, 'axis.xml');
  writeFileSync(bad, '<LandXML><Alignments><Alignment name="x"></Alignments>');
  await page.goto('./');
  await ready(page);
  await expect(table(page).locator('tbody tr')).toHaveCount(60);
  await tab(page, 'Logs');
  await page.getByLabel('Design axis', { exact: true }).setInputFiles(bad);
  await page.getByRole('button', { name: 'Solve', exact: true }).click();
  await expect(page.getByRole('status')).toContainText('The run failed:');
  await expect(page.getByRole('status')).toContainText('The previous results were removed.');
  await tab(page, 'Results');
  await expect(table(page)).toHaveCount(0);
  await expect(page.getByRole('tabpanel', { name: 'Results' })).toContainText('No results: the last run failed');
  await tab(page, 'Export');
  await expect(page.getByRole('button', { name: 'Download results CSV', exact: true })).toHaveCount(0);
  // and after a reload the old results do not come back
  await page.reload();
  await ready(page);
  await tab(page, 'Results');
  await expect(table(page)).toHaveCount(0);
});

test('New project: no example banner, no red fields before typing, and Undo brings everything back', async ({ page }) => {
  await page.goto('./');
  await ready(page);
  await expect(table(page).locator('tbody tr')).toHaveCount(60);
  await expect(page.getByRole('status')).toHaveText('Paper example loaded and solved.');
  await page.getByRole('button', { name: 'New project', exact: true }).click();
  await expect(page.getByRole('status')).not.toContainText('example');
  await expect(page.locator('[aria-invalid="true"]')).toHaveCount(0);
  const errs = await page.locator('.panel .err').allTextContents();
  expect(errs.filter((e) => e.trim())).toEqual([]);
  await expect(page.locator('.note.error')).toHaveCount(0);
  await page.screenshot({ path: `${SHOTS}1024x768-new-project.png` });
  // typing a bad value shows that field's error only
  await page.locator('#calibration\\.tail_m\\.0').fill('abc');
  await expect(page.locator('[aria-invalid="true"]')).toHaveCount(1);
  // Undo: the example's project, logs and results again
  await page.getByRole('button', { name: 'Undo', exact: true }).click();
  await expect(page.getByRole('status')).toHaveText('The previous project, logs and results are back.');
  await tab(page, 'Results');
  await expect(table(page).locator('tbody tr')).toHaveCount(60);
  await page.reload();
  await ready(page);
  await tab(page, 'Results');
  await expect(table(page).locator('tbody tr')).toHaveCount(60);
});

test('Load paper example over the user\'s project can be undone', async ({ page }) => {
  await page.goto('./');
  await ready(page);
  await page.getByRole('button', { name: 'New project', exact: true }).click();
  await importAndSolve(page, { project: `${D}project.json`, ts: `${D}ts.csv`, incl: `${D}incl.csv`, axis: `${D}axis.xml` });
  await tab(page, 'Project');
  await page.getByRole('button', { name: 'Load paper example', exact: true }).click();
  await expect(page.getByRole('button', { name: 'Undo', exact: true })).toBeVisible();
  await expect(page.locator('.brand .badge.example')).toBeVisible();
  await page.getByRole('button', { name: 'Undo', exact: true }).click();
  await tab(page, 'Project');
  await expect(page.getByLabel('Project name')).toHaveValue(/^Design-axis example/);
  await tab(page, 'Logs');
  await expect(page.locator('.drop').nth(2)).toContainText('axis.xml');
  await expect(page.locator('.drop').nth(2)).not.toContainText('paper-example');
  await tab(page, 'Results');
  await expect(page.locator('.brand .badge.example')).toHaveCount(0);
  await expect(table(page).getByRole('columnheader', { name: /^Chainage/ })).toHaveCount(1);
});

test('guidance follows the latest cycle, shows its age, has a Latest button; selection and tab survive a reload', async ({ page }) => {
  await page.goto('./');
  await ready(page);
  await expect(table(page).locator('tbody tr')).toHaveCount(60);
  const card = page.locator('.guidance');
  await expect(card.getByRole('heading', { name: 'Guidance — cycle 60' })).toBeVisible();
  // the last cycle of expected.csv: 2025-09-16T08:14:54.25Z, shown in its zone, 24-hour
  await expect(card.locator('.last-cycle')).toContainText('Last cycle 60: 2025-09-16 08:14:54.25 UTC');
  await expect(card.locator('.last-cycle')).toContainText(/\d+ d( \d+ h)? ago/);
  await table(page).locator('tbody tr[data-cycle="32"] button.cyc').click();
  await expect(card.getByRole('heading', { name: 'Guidance — cycle 32' })).toBeVisible();
  await expect(card).toContainText('Showing an earlier cycle.');
  await page.reload();
  await ready(page);
  await expect(page.locator('tr[data-cycle="32"] button.cyc')).toHaveAttribute('aria-pressed', 'true');
  await expect(page.locator('.guidance').getByRole('heading', { name: 'Guidance — cycle 32' })).toBeVisible();
  await page.getByRole('button', { name: 'Latest', exact: true }).click();
  await expect(page.locator('.guidance').getByRole('heading', { name: 'Guidance — cycle 60' })).toBeVisible();
  await expect(page.locator('.guidance')).toContainText('Following the latest cycle.');
  await expect(page.getByRole('button', { name: 'Latest', exact: true })).toBeFocused();
  await tab(page, 'Logs');
  await page.reload();
  await ready(page);
  await expect(page.getByRole('tab', { name: 'Logs', exact: true })).toHaveAttribute('aria-selected', 'true');
});

test('filters are named for what they list: "Not ok or flagged" and "Alarm"', async ({ page }) => {
  const exp = parseCsv(readFileSync(`${D}expected.csv`, 'utf8'));
  const col = (r: string[], n: string) => r[exp.header.indexOf(n)];
  await page.goto('./');
  await ready(page);
  await page.getByRole('button', { name: 'New project', exact: true }).click();
  await importAndSolve(page, { project: `${D}project.json`, ts: `${D}ts.csv`, incl: `${D}incl.csv`, axis: `${D}axis.xml` });
  await tab(page, 'Results');
  await page.getByLabel('Show cycles').selectOption('alarm');
  const alarms = exp.rows.filter((r) => col(r, 'alarm') === '1').map((r) => r[0]);
  expect(alarms.length).toBeGreaterThan(0);
  await expect(table(page).locator('tbody tr')).toHaveCount(alarms.length);
  expect(await table(page).locator('tbody tr').evaluateAll((trs) => trs.map((tr) => (tr as HTMLElement).dataset.cycle))).toEqual(alarms);
  await page.getByLabel('Show cycles').selectOption('problem');
  const problems = exp.rows.filter((r) => col(r, 'status') !== 'ok' || Number(col(r, 'flagged') || 0) > 0).map((r) => r[0]);
  await expect(table(page).locator('tbody tr')).toHaveCount(problems.length);
  // the filter survives a reload
  await page.reload();
  await ready(page);
  await expect(page.getByLabel('Show cycles')).toHaveValue('problem');
});

test('alarm tolerance editable in the form: the alarms follow it', async ({ page }) => {
  const exp = parseCsv(readFileSync(`${D}expected.csv`, 'utf8'));
  const col = (r: string[], n: string) => Number(r[exp.header.indexOf(n)]);
  // an independent count: a cycle is an alarm when any |deviation| of head or tail exceeds 20 mm
  const over20 = exp.rows.filter((r) => ['hdev_tail_mm', 'vdev_tail_mm', 'hdev_head_mm', 'vdev_head_mm'].some((k) => Math.abs(col(r, k)) > 20)).length;
  await page.goto('./');
  await ready(page);
  await page.getByRole('button', { name: 'New project', exact: true }).click();
  await importAndSolve(page, { project: `${D}project.json`, ts: `${D}ts.csv`, incl: `${D}incl.csv`, axis: `${D}axis.xml` });
  await tab(page, 'Project');
  const tol = page.getByLabel('Alarm tolerance (mm)');
  await expect(tol).toHaveValue('50');
  await expect(tol).toHaveAccessibleDescription(/more than this far from the design axis/);
  await expect(page.getByLabel('k0', { exact: true })).toHaveAccessibleDescription(/Huber weights/);
  await expect(page.getByLabel('α', { exact: true })).toHaveAccessibleDescription(/w-test/);
  await tol.fill('20');
  await tab(page, 'Logs');
  await page.getByRole('button', { name: 'Solve', exact: true }).click();
  await expect(page.getByRole('status')).toContainText(/Solved 60 cycles/, { timeout: 60_000 });
  await tab(page, 'Results');
  await page.getByLabel('Show cycles').selectOption('alarm');
  expect(over20).toBeGreaterThan(7);
  await expect(table(page).locator('tbody tr')).toHaveCount(over20);
});

test('one time display: the log zone (+02:00), 24-hour, in the table, guidance and plots, whatever the device zone', async ({ browser }) => {
  const ctx = await browser.newContext({ baseURL: test.info().project.use.baseURL, locale: 'en-US', timezoneId: 'America/New_York', viewport: { width: 1024, height: 768 } });
  const page = await ctx.newPage();
  await page.goto('./');
  await ready(page);
  await page.getByRole('button', { name: 'New project', exact: true }).click();
  await importAndSolve(page, { project: `${D}project.json`, ts: `${D}ts.csv`, incl: `${D}incl.csv`, axis: `${D}axis.xml` });
  await tab(page, 'Results');
  await expect(table(page).getByRole('columnheader', { name: /^Time \(UTC\+02:00\)/ })).toBeVisible();
  // the first cycle at 2025-11-03T15:05:18.45+02:00 (expected.csv), not 08:05 AM New York
  await expect(table(page).locator('tr[data-cycle="1"] td.c-time')).toHaveText('2025-11-03 15:05:18.45');
  await table(page).locator('tr[data-cycle="1"] button.cyc').click();
  await expect(page.locator('.guidance .sel-time')).toHaveText('Time: 2025-11-03 15:05:18.45 UTC+02:00');
  // the time plots: axis title and the legend's time of the hovered cycle in the log zone
  await showPlots(page);
  const fig = page.getByRole('figure', { name: 'Pitch and roll (°)', exact: true });
  await fig.scrollIntoViewIfNeeded();
  await expect(fig.locator('.u-legend')).toContainText('time (UTC+02:00)');
  const over = fig.locator('.u-over');
  const box = (await over.boundingBox())!;
  await page.mouse.move(box.x + 2, box.y + box.height / 2);
  const legendTime = (await fig.locator('.u-legend .u-series').first().locator('.u-value').textContent())!;
  expect(legendTime).toMatch(/^2025-11-03 15:0\d:\d\d(\.\d+)? UTC\+02:00$/);
  expect(legendTime).not.toMatch(/AM|PM/);
  await expect(fig.locator('canvas').first()).toHaveAttribute('aria-label', 'Plot: Pitch and roll (°)');
  await expect(fig.locator('.sr-only')).toContainText('60 cycles from 2025-11-03 15:05:18.45 UTC+02:00 to 2025-11-03 15:29:38.05 UTC+02:00');
  // zh: the same times
  await toZh(page);
  await expect(page.getByRole('table', { name: '周期结果', exact: true }).getByRole('columnheader', { name: /^时间（UTC\+02:00）/ })).toBeVisible();
  await expect(page.getByRole('figure', { name: '俯仰与横滚 (°)', exact: true }).locator('.u-legend')).toContainText('时间（UTC+02:00）');
  await ctx.close();
});

const VIEWPORTS: [number, number][] = [[768, 1024], [800, 1280], [820, 1180], [834, 1194], [390, 844], [1024, 768], [1180, 820]];

test('portrait tablets, phones and landscape: no sideways scrolling, readouts fully visible, in en and zh (screenshots)', async ({ page }) => {
  test.setTimeout(300_000);
  await page.goto('./');
  await ready(page);
  await page.getByRole('button', { name: 'New project', exact: true }).click();
  await importAndSolve(page, { project: `${D}project.json`, ts: `${D}ts.csv`, incl: `${D}incl.csv`, axis: `${D}axis.xml` });
  await tab(page, 'Results');
  await table(page).locator('tbody tr[data-cycle="21"] button.cyc').click();
  for (const lang of ['en', 'zh'] as const) {
    if (lang === 'zh') await toZh(page);
    const tabs = lang === 'en' ? ['Results', 'Project', 'Logs', 'Export'] : ['结果', '项目', '日志', '导出'];
    for (const [w, hgt] of VIEWPORTS) {
      await page.setViewportSize({ width: w, height: hgt });
      for (const name of tabs) {
        await page.getByRole('tab', { name, exact: true }).click();
        await page.waitForTimeout(250);
        expect(await layoutProblems(page), `${lang} ${name} at ${w}x${hgt}`).toEqual([]);
        await page.screenshot({ path: `${SHOTS}field-${lang}-${w}x${hgt}-${tabs.indexOf(name)}.png` });
      }
    }
  }
});

test('the user\'s font size is respected (no root font-size override)', async ({ browser }) => {
  // the injected style below is inline: this context bypasses the app's CSP for it
  const ctx = await browser.newContext({ baseURL: test.info().project.use.baseURL, locale: 'en-US', bypassCSP: true });
  const page = await ctx.newPage();
  await page.goto('./');
  await ready(page);
  const rootRules = await page.evaluate(() => {
    const out: string[] = [];
    for (const sh of document.styleSheets) {
      for (const r of sh.cssRules) {
        const walk = (rule: CSSRule) => {
          if (rule instanceof CSSStyleRule && /(^|,)\s*(:root|html)(\[[^\]]*\])?(:not\([^)]*\))?\s*(,|$)/.test(rule.selectorText) && rule.style.fontSize) out.push(`${rule.selectorText} { font-size: ${rule.style.fontSize} }`);
          if ('cssRules' in rule) for (const c of (rule as CSSGroupingRule).cssRules) walk(c);
        };
        walk(r);
      }
    }
    return out;
  });
  expect(rootRules).toEqual([]);
  // a larger default text size (as a user's browser setting does) scales the app's text
  const base = await page.locator('.tab').first().evaluate((e) => parseFloat(getComputedStyle(e).fontSize));
  await page.addStyleTag({ content: 'html { font-size: 24px !important; }' });
  const big = await page.locator('.tab').first().evaluate((e) => parseFloat(getComputedStyle(e).fontSize));
  expect(big / base).toBeCloseTo(1.5, 1);
  await ctx.close();
});

test('zh-CN: no Latin UI text outside numbers, units and file names, on every screen', async ({ page }) => {
  await page.goto('./');
  await ready(page);
  await toZh(page);
  await expect(page.getByRole('table', { name: '周期结果', exact: true }).locator('tbody tr')).toHaveCount(60);
  for (const name of ['结果', '项目', '日志', '导出']) {
    await page.getByRole('tab', { name, exact: true }).click();
    await page.waitForTimeout(200);
    expect(await latinInZh(page), `zh ${name}`).toEqual([]);
  }
  // a bad row: the core's message in Chinese
  const dir = mkdtempSync(join(tmpdir(), 'sp-'));
  const lines = readFileSync(`${EXAMPLE}ts.csv`, 'utf8').split('\n');
  lines.splice(4, 0, '2025-09-16T07:45:18.90Z,P1,abc,23360.7382,-6.1241');
  const bad = join(dir, 'ts-bad.csv');
  writeFileSync(bad, lines.join('\n'));
  await page.getByRole('tab', { name: '日志', exact: true }).click();
  await page.getByLabel('全站仪日志', { exact: true }).setInputFiles(bad);
  await page.getByLabel('倾斜仪日志', { exact: true }).setInputFiles(`${EXAMPLE}incl.csv`);
  await page.getByRole('button', { name: '解算', exact: true }).click();
  await expect(page.getByRole('status')).toContainText(/已解算 60 个周期/, { timeout: 60_000 });
  await expect(page.getByRole('table', { name: '拒绝的行', exact: true })).toContainText("无法解析的数字 'abc'");
  await expect(page.getByRole('table', { name: '拒绝的行', exact: true })).toContainText("未知棱镜 'P9'");
  for (const name of ['日志', '结果', '项目', '导出']) {
    await page.getByRole('tab', { name, exact: true }).click();
    await page.waitForTimeout(200);
    expect(await latinInZh(page), `zh ${name} after a run`).toEqual([]);
  }
  // with a design axis: the deviation plots and the guidance
  await page.getByRole('tab', { name: '日志', exact: true }).click();
  await page.getByLabel('设计轴线', { exact: true }).setInputFiles(`${D}axis.xml`);
  await page.getByRole('tab', { name: '项目', exact: true }).click();
  await page.getByLabel('项目文件', { exact: true }).setInputFiles(`${D}project.json`);
  await page.getByRole('tab', { name: '日志', exact: true }).click();
  await page.getByLabel('全站仪日志', { exact: true }).setInputFiles(`${D}ts.csv`);
  await page.getByLabel('倾斜仪日志', { exact: true }).setInputFiles(`${D}incl.csv`);
  await page.getByLabel('设计轴线', { exact: true }).setInputFiles(`${D}axis.xml`);
  await page.getByRole('button', { name: '解算', exact: true }).click();
  await expect(page.getByRole('status')).toContainText(/已解算 60 个周期/, { timeout: 60_000 });
  await page.getByRole('tab', { name: '结果', exact: true }).click();
  await showPlots(page);
  await expect(page.getByRole('figure', { name: '沿里程的水平偏差 (mm)', exact: true })).toBeVisible();
  expect(await latinInZh(page), 'zh results with a design axis').toEqual([]);
});

test('keyboard: focus stays after file choice, import and Solve; the table is one tab stop with arrow keys', async ({ page }) => {
  await page.goto('./');
  await ready(page);
  await expect(table(page).locator('tbody tr')).toHaveCount(60);
  await tab(page, 'Project');
  await page.locator('#project-file').focus();
  await page.locator('#project-file').setInputFiles(`${EXAMPLE}project.json`);
  await expect(page.getByRole('tabpanel', { name: 'Project' }).getByText(/^Imported /)).toBeVisible();
  await expect(page.locator('#project-file')).toBeFocused();
  await tab(page, 'Logs');
  await page.locator('#ts-file').focus();
  await page.locator('#ts-file').setInputFiles(`${EXAMPLE}ts.csv`);
  await expect(page.locator('.drop').first()).toContainText('ts.csv');
  await expect(page.locator('#ts-file')).toBeFocused();
  await page.locator('#incl-file').focus();
  await page.locator('#incl-file').setInputFiles(`${EXAMPLE}incl.csv`);
  await expect(page.locator('#incl-file')).toBeFocused();
  await page.locator('#solve').focus();
  await page.keyboard.press('Enter');
  await expect(page.getByRole('status')).toContainText(/Solved 60 cycles/, { timeout: 60_000 });
  await expect(page.locator('#solve')).toBeFocused();
  // the results table: one tab stop, arrows move, Enter selects, Tab leaves
  await tab(page, 'Results');
  const stops = await table(page).locator('tbody button.cyc[tabindex="0"]').count();
  expect(stops).toBe(1);
  await table(page).locator('tbody button.cyc[tabindex="0"]').focus();
  const start = Number(await page.evaluate(() => (document.activeElement as HTMLElement).textContent));
  await page.keyboard.press('Home');
  await expect(table(page).locator('tr[data-cycle="1"] button.cyc')).toBeFocused();
  await page.keyboard.press('ArrowDown');
  await page.keyboard.press('ArrowDown');
  await expect(table(page).locator('tr[data-cycle="3"] button.cyc')).toBeFocused();
  await page.keyboard.press('Enter');
  await expect(page.locator('.guidance').getByRole('heading', { name: 'Guidance — cycle 3' })).toBeVisible();
  expect(start).toBe(60);
  await page.keyboard.press('Tab');
  const inTable = await page.evaluate(() => !!document.activeElement?.closest('table.results tbody'));
  expect(inTable).toBe(false);
  // every canvas has a text alternative
  await showPlots(page);
  expect(await page.locator('canvas').count()).toBeGreaterThan(0);
  const bare = await page.locator('canvas:not([aria-label])').count();
  expect(bare).toBe(0);
});

test('axe-core: no serious or critical violations on each screen, in en and zh, light, dark and high contrast', async ({ browser }) => {
  test.setTimeout(240_000);
  // axe-core is injected as an inline script: this context bypasses the app's CSP for it
  const ctx = await browser.newContext({ baseURL: test.info().project.use.baseURL, locale: 'en-US', bypassCSP: true, viewport: { width: 1024, height: 768 } });
  const page = await ctx.newPage();
  await page.goto('./');
  await ready(page);
  await expect(table(page).locator('tbody tr')).toHaveCount(60);
  for (const theme of ['light', 'dark', 'contrast']) {
    await page.getByLabel(/^(Theme|主题)$/).selectOption(theme);
    for (const lang of ['en', 'zh'] as const) {
      await page.getByLabel(/^(Language|语言)$/).selectOption(lang);
      const tabs = lang === 'en' ? ['Results', 'Project', 'Logs', 'Export'] : ['结果', '项目', '日志', '导出'];
      for (const name of tabs) {
        await page.getByRole('tab', { name, exact: true }).click();
        await page.waitForTimeout(200);
        expect(await axeSerious(page), `${theme} ${lang} ${name}`).toEqual([]);
      }
    }
  }
  await ctx.close();
});

test('themes: dark follows the system, a switch overrides it and is remembered; high contrast; print layout and Print button', async ({ page }) => {
  await page.emulateMedia({ colorScheme: 'dark' });
  await page.goto('./');
  await ready(page);
  const bg = () => page.evaluate(() => getComputedStyle(document.documentElement).backgroundColor);
  expect(await bg()).toBe('rgb(11, 18, 32)');
  await page.getByLabel('Theme').selectOption('light');
  expect(await bg()).toBe('rgb(241, 245, 249)');
  await page.reload();
  await ready(page);
  expect(await bg()).toBe('rgb(241, 245, 249)');
  await page.getByLabel('Theme').selectOption('contrast');
  expect(await bg()).toBe('rgb(255, 255, 255)');
  expect(await page.evaluate(() => getComputedStyle(document.body).color)).toBe('rgb(0, 0, 0)');
  await page.screenshot({ path: `${SHOTS}1024x768-contrast.png` });
  await page.getByLabel('Theme').selectOption('dark');
  await expect(table(page).locator('tbody tr')).toHaveCount(60);
  await page.screenshot({ path: `${SHOTS}1024x768-dark.png` });
  // Print: the results tab, controls hidden
  await tab(page, 'Logs');
  await page.evaluate(() => { (window as unknown as { printed: number }).printed = 0; window.print = () => { (window as unknown as { printed: number }).printed++; }; });
  await page.getByRole('button', { name: 'Print', exact: true }).click();
  await expect.poll(() => page.evaluate(() => (window as unknown as { printed: number }).printed)).toBe(1);
  await expect(page.getByRole('tab', { name: 'Results', exact: true })).toHaveAttribute('aria-selected', 'true');
  await page.emulateMedia({ media: 'print', colorScheme: 'dark' });
  await expect(page.getByRole('tablist')).toBeHidden();
  await expect(page.getByRole('button', { name: 'Print', exact: true })).toBeHidden();
  await expect(table(page)).toBeVisible();
  expect(await bg()).toBe('rgb(255, 255, 255)');
  await page.pdf?.({ path: `${SHOTS}print.pdf` }).catch(() => undefined);
});
