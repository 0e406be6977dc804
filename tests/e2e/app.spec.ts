import { readFileSync, writeFileSync, mkdtempSync, existsSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { test, expect, ready, tab, showPlots, importAndSolve, compareResults, parseCsv, EXAMPLE, SHARED, SHOTS, ROOT, HAS_PIPELINE, NO_PIPELINE_REASON, toZh } from './fixtures';

const files = { project: `${EXAMPLE}project.json`, ts: `${EXAMPLE}ts.csv`, incl: `${EXAMPLE}incl.csv` };

test('first start shows the app, tabs and screenshots at 1024x768 and 390x844', async ({ page }) => {
  for (const [w, hgt] of [[1024, 768], [390, 844]]) {
    await page.setViewportSize({ width: w, height: hgt });
    await page.goto('./');
    await ready(page);
    await expect(page.getByRole('tablist')).toBeVisible();
    await expect(page.getByRole('tab')).toHaveCount(4);
    await expect(page.getByRole('button', { name: 'New project', exact: true })).toBeVisible();
    // the tab is kept over reloads (the loop left the Export tab open)
    await tab(page, 'Results');
    if (HAS_PIPELINE) await expect(page.getByRole('table', { name: 'Cycle results', exact: true }).locator('tbody tr')).toHaveCount(60);
    for (const name of ['Results', 'Project', 'Logs', 'Export']) {
      await tab(page, name);
      await expect(page.getByRole('tabpanel')).toBeVisible();
      await page.waitForTimeout(150);
      await page.screenshot({ path: `${SHOTS}${w}x${hgt}-${name.toLowerCase()}.png`, fullPage: name !== 'Results' });
      // touch targets: every visible button, link, tab and input box is at least 44 px high
      const small = await page.evaluate(() => {
        const out: string[] = [];
        for (const el of document.querySelectorAll<HTMLElement>('button, a.btn, [role=tab], input:not([type=file]):not([type=checkbox]):not([type=radio]), select, label.check, label.radio')) {
          const r = el.getBoundingClientRect();
          if (r.width === 0 || el.closest('[hidden]') || el.closest('.u-legend')) continue;
          if (r.height < 43.5) out.push(`${el.tagName} "${(el.textContent ?? '').trim().slice(0, 20)}" ${r.height}`);
        }
        return out;
      });
      expect(small, `${name} at ${w}x${hgt}`).toEqual([]);
    }
    // no horizontal page scroll in either orientation
    expect(await page.evaluate(() => document.documentElement.scrollWidth <= window.innerWidth + 1)).toBe(true);
  }
});

test('project form validates and derives the shield frame', async ({ page }) => {
  await page.goto('./');
  await ready(page);
  await page.getByRole('button', { name: 'New project', exact: true }).click();
  await tab(page, 'Project');
  await page.getByLabel('Project file', { exact: true }).setInputFiles(files.project);
  await expect(page.locator('.derived')).toContainText('6.88006 m');
  await expect(page.locator('.derived')).toContainText('0.058295');
  await expect(page.locator('.derived')).toContainText('90.2249');
  await page.locator('#calibration\\.tail_m\\.0').fill('abc');
  // the core's message (crate/src/messages), at the core's key path calibration.tail_m[0]
  await expect(page.locator('#err-calibration\\.tail_m\\.0')).toHaveText('must be a finite number');
  await page.getByRole('button', { name: 'Paper values', exact: true }).click();
  await expect(page.locator('#inclinometer\\.start')).toHaveValue('mean');
  await expect(page.locator('#inclinometer\\.covariance')).toHaveValue('paper');
});

test('a value the core refuses is refused in the form, at the core key path, in the UI language', async ({ page }) => {
  await page.goto('./');
  await ready(page);
  await page.getByRole('button', { name: 'New project', exact: true }).click();
  await tab(page, 'Project');
  await page.getByLabel('Project file', { exact: true }).setInputFiles(files.project);
  await expect(page.locator('.derived')).toContainText('6.88006 m');
  // |theta| < 90 is the core's rule (project_check.rs); the app once allowed up to 180.
  const theta = page.locator('#calibration\\.theta_deg');
  await theta.fill('120');
  await expect(theta).toHaveAttribute('aria-invalid', 'true');
  await expect(page.locator('#err-calibration\\.theta_deg')).toHaveText('must be between -90 and 90 degrees (exclusive) (got 120)');
  await toZh(page);
  await expect(page.locator('#err-calibration\\.theta_deg')).toHaveText('必须介于 -90° 与 90° 之间（不含端点）（实际为 120）');
  await page.getByLabel('语言').selectOption('en');
  await theta.fill('0.1');
  await expect(theta).not.toHaveAttribute('aria-invalid', 'true');
  await expect(page.locator('#err-calibration\\.theta_deg')).toHaveText('');
});

test('language switch to Simplified Chinese is remembered', async ({ page }) => {
  await page.goto('./');
  await ready(page);
  await toZh(page);
  await expect(page.getByRole('tab', { name: '结果' })).toBeVisible();
  await page.reload();
  await ready(page);
  await expect(page.getByRole('tab', { name: '结果' })).toBeVisible();
  await page.screenshot({ path: `${SHOTS}1024x768-zh.png` });
  await page.setViewportSize({ width: 390, height: 844 });
  await page.getByRole('tab', { name: '项目' }).click();
  await page.screenshot({ path: `${SHOTS}390x844-zh-project.png` });
  await page.getByRole('tab', { name: '日志' }).click();
  await page.screenshot({ path: `${SHOTS}390x844-zh-logs.png`, fullPage: true });
  await page.setViewportSize({ width: 1024, height: 768 });
  await page.getByLabel('语言').selectOption('en');
  await expect(page.getByRole('tab', { name: 'Results' })).toBeVisible();
});

test('import the example through the labelled inputs, solve, download results CSV = expected.csv', async ({ page }) => {
  test.skip(!HAS_PIPELINE, NO_PIPELINE_REASON);
  await page.goto('./');
  await ready(page);
  await page.getByRole('button', { name: 'New project', exact: true }).click();
  await importAndSolve(page, files);
  // import summary: counts and the located rejected rows
  await expect(page.getByRole('table', { name: 'Import summary', exact: true })).toContainText('17868');
  const rej = page.getByRole('table', { name: 'Rejected rows', exact: true });
  await expect(rej).toContainText('69');
  await expect(rej).toContainText('4325');
  await expect(rej).toContainText('12350');
  await tab(page, 'Results');
  const table = page.getByRole('table', { name: 'Cycle results', exact: true });
  await expect(table.locator('tbody tr')).toHaveCount(60);
  await page.getByLabel('Show cycles').selectOption('problem');
  await expect(table.locator('tbody tr')).toHaveCount(2); // 32 prism-excluded, 47 prisms-only
  await table.locator('tbody tr[data-cycle="32"] button').click();
  await expect(page.getByRole('table', { name: 'Residuals', exact: true }).locator('tr.flagged')).not.toHaveCount(0);
  await page.screenshot({ path: `${SHOTS}1024x768-results-cycle32.png`, fullPage: true });
  await tab(page, 'Export');
  const [dl] = await Promise.all([page.waitForEvent('download'), page.getByRole('button', { name: 'Download results CSV', exact: true }).click()]);
  const text = readFileSync((await dl.path())!, 'utf8');
  expect(text.includes('\r')).toBe(false);
  expect(text.charCodeAt(0)).not.toBe(0xfeff);
  compareResults(text, readFileSync(`${EXAMPLE}expected.csv`, 'utf8'));
  const [dl2] = await Promise.all([page.waitForEvent('download'), page.getByRole('button', { name: 'Download residuals CSV', exact: true }).click()]);
  const res = readFileSync((await dl2.path())!, 'utf8');
  expect(res.split('\n').filter(Boolean).length).toBe(readFileSync(`${EXAMPLE}expected_residuals.csv`, 'utf8').split('\n').filter(Boolean).length);
  const [dl4] = await Promise.all([page.waitForEvent('download'), page.getByRole('link', { name: 'Download log messages', exact: true }).click()]);
  expect(readFileSync((await dl4.path())!, 'utf8')).toBe(readFileSync(`${EXAMPLE}expected_stderr.txt`, 'utf8'));
  const [dl3] = await Promise.all([page.waitForEvent('download'), page.getByRole('button', { name: 'Download report', exact: true }).click()]); // made on request by the cold module
  const report = readFileSync((await dl3.path())!, 'utf8');
  // the core's HTML report when it has one, else its JSON
  if (dl3.suggestedFilename().endsWith('.html')) expect(report).toMatch(/^<!DOCTYPE html>/i);
  else expect(() => JSON.parse(report)).not.toThrow();
});

test('a log with a bad row shows the located error and still solves', async ({ page }) => {
  test.skip(!HAS_PIPELINE, NO_PIPELINE_REASON);
  const dir = mkdtempSync(join(tmpdir(), 'sp-'));
  const lines = readFileSync(`${EXAMPLE}ts.csv`, 'utf8').split('\n');
  // line 5 of the new file: an unparsable x
  lines.splice(4, 0, '2025-09-16T07:45:18.90Z,P1,abc,23360.7382,-6.1241');
  const bad = join(dir, 'ts-bad.csv');
  writeFileSync(bad, lines.join('\n'));
  await page.goto('./');
  await ready(page);
  await importAndSolve(page, { ts: bad, incl: files.incl });
  const rej = page.getByRole('table', { name: 'Rejected rows', exact: true });
  await expect(rej.getByRole('row', { name: /^ts-bad\.csv 5 x / })).toHaveCount(1);
  await expect(rej.getByRole('row', { name: /^ts-bad\.csv 70 point / })).toHaveCount(1);
  await expect(page.getByRole('table', { name: 'Import summary', exact: true }).getByRole('row', { name: 'ts-bad.csv 181 179 2 —' })).toHaveCount(1);
  await tab(page, 'Results');
  await expect(page.getByRole('table', { name: 'Cycle results', exact: true }).locator('tbody tr')).toHaveCount(60);
});

test('project and last results survive a reload; Clear all data empties them', async ({ page }) => {
  test.skip(!HAS_PIPELINE, NO_PIPELINE_REASON);
  await page.goto('./');
  await ready(page);
  await expect(page.getByRole('table', { name: 'Cycle results', exact: true }).locator('tbody tr')).toHaveCount(60);
  await tab(page, 'Project');
  await page.getByLabel('Project name').fill('Reload test');
  await page.waitForTimeout(500);
  await page.reload();
  await ready(page);
  // the tab is kept over a reload
  await expect(page.getByRole('tab', { name: 'Project', exact: true })).toHaveAttribute('aria-selected', 'true');
  await expect(page.getByLabel('Project name')).toHaveValue('Reload test');
  await tab(page, 'Results');
  await expect(page.getByRole('table', { name: 'Cycle results', exact: true }).locator('tbody tr')).toHaveCount(60);
  await tab(page, 'Export');
  page.once('dialog', (d) => d.accept());
  await page.getByRole('button', { name: 'Clear all data', exact: true }).click();
  await expect(page.getByRole('status')).toContainText('All data cleared.');
});

test('progress is reported, Cancel stops a long run, and a new Solve still works', async ({ page }) => {
  test.skip(!HAS_PIPELINE, NO_PIPELINE_REASON);
  // a long inclinometer log: the example plus 3.6 million samples after the last cycle (long
  // enough that the run is still going when Cancel is clicked, even on a fast machine)
  const dir = mkdtempSync(join(tmpdir(), 'sp-'));
  const big = join(dir, 'incl-long.csv');
  const start = Date.parse('2025-09-16T09:00:00Z');
  const parts = [readFileSync(files.incl, 'utf8')];
  for (let b = 0; b < 36; b++) {
    let chunk = '';
    for (let i = 0; i < 100_000; i++) chunk += `${new Date(start + (b * 100_000 + i) * 100).toISOString()},0.55,0.50\n`;
    parts.push(chunk);
  }
  writeFileSync(big, parts.join(''));
  await page.goto('./');
  await ready(page);
  await tab(page, 'Logs');
  await page.getByLabel('Inclinometer log', { exact: true }).setInputFiles(big);
  await page.getByRole('button', { name: 'Solve', exact: true }).click();
  await expect(page.locator('.ptext')).toContainText(/rows\/s, [\d.]+ MB\/s/);
  // the UI answers while the worker reads (how fast is measured by `make bench-web`, not asserted)
  await page.evaluate(() => new Promise((r) => setTimeout(r, 10)));
  await page.getByRole('button', { name: 'Cancel', exact: true }).click();
  await expect(page.getByRole('status')).toHaveText('Cancelled.');
  await expect(page.getByRole('button', { name: 'Cancel', exact: true })).toHaveCount(0);
  // a new run on the fresh worker
  await page.getByLabel('Inclinometer log', { exact: true }).setInputFiles(files.incl);
  await page.getByRole('button', { name: 'Solve', exact: true }).click();
  await expect(page.getByRole('status')).toContainText(/Solved 60 cycles/, { timeout: 60_000 });
});

test('solving again while a run is in progress cancels the old run', async ({ page }) => {
  test.skip(!HAS_PIPELINE, NO_PIPELINE_REASON);
  await page.goto('./');
  await ready(page);
  await tab(page, 'Logs');
  const solve = page.getByRole('button', { name: 'Solve', exact: true });
  await solve.click();
  await solve.click();
  await expect(page.getByRole('status')).toContainText(/Solved 60 cycles/, { timeout: 60_000 });
  await tab(page, 'Results');
  await expect(page.getByRole('table', { name: 'Cycle results', exact: true }).locator('tbody tr')).toHaveCount(60);
});

test('tabs follow the WAI-ARIA pattern and the results table sorts', async ({ page }) => {
  test.skip(!HAS_PIPELINE, NO_PIPELINE_REASON);
  await page.goto('./');
  await ready(page);
  const results = page.getByRole('tab', { name: 'Results', exact: true });
  await expect(results).toHaveAttribute('aria-selected', 'true');
  await results.focus();
  await page.keyboard.press('ArrowRight');
  await expect(page.getByRole('tab', { name: 'Export', exact: true })).toBeFocused();
  await expect(page.getByRole('tabpanel', { name: 'Export' })).toBeVisible();
  await page.keyboard.press('Home');
  await expect(page.getByRole('tabpanel', { name: 'Project' })).toBeVisible();
  await tab(page, 'Results');
  const table = page.getByRole('table', { name: 'Cycle results', exact: true });
  await table.getByRole('button', { name: /^Yaw/ }).click();
  await expect(table.getByRole('columnheader', { name: /^Yaw/ })).toHaveAttribute('aria-sort', 'ascending');
  // the Yaw column wherever it is (the design-axis columns come before it when there is an axis)
  const col = 1 + (await table.locator('thead th').allTextContents()).findIndex((x) => x.startsWith('Yaw'));
  const yaws = await table.locator(`tbody tr td:nth-child(${col})`).allTextContents();
  const nums = yaws.map(Number);
  expect(nums).toEqual([...nums].sort((a, b) => a - b));
  await table.getByRole('button', { name: /^Yaw/ }).click();
  await expect(table.getByRole('columnheader', { name: /^Yaw/ })).toHaveAttribute('aria-sort', 'descending');
});

test('logs can be dropped onto the drop zones', async ({ page }) => {
  await page.goto('./');
  await ready(page);
  await page.getByRole('button', { name: 'New project', exact: true }).click();
  await tab(page, 'Logs');
  const ts = readFileSync(files.ts, 'utf8');
  const dt = await page.evaluateHandle((text) => {
    const d = new DataTransfer();
    d.items.add(new File([text], 'dropped-ts.csv', { type: 'text/csv' }));
    return d;
  }, ts);
  await page.locator('.drop').first().dispatchEvent('drop', { dataTransfer: dt });
  await expect(page.locator('.drop').first()).toContainText('dropped-ts.csv');
});

test('a tap on a plot selects that cycle and shows its residuals', async ({ page }) => {
  test.skip(!HAS_PIPELINE, NO_PIPELINE_REASON);
  await page.goto('./');
  await ready(page);
  await tab(page, 'Results');
  await showPlots(page);
  const over = page.locator('.plot .u-over').first();
  await over.scrollIntoViewIfNeeded();
  const box = (await over.boundingBox())!;
  await page.mouse.move(box.x + 3, box.y + box.height / 2);
  await page.mouse.click(box.x + 3, box.y + box.height / 2);
  await expect(page.getByRole('heading', { name: 'Residuals of cycle 1' })).toBeVisible();
  await expect(page.locator('tr[data-cycle="1"] button.cyc')).toHaveAttribute('aria-pressed', 'true');
});

test('design_axis drive with its LandXML axis: deviations and alarms match expected.csv', async ({ page }) => {
  test.skip(!HAS_PIPELINE, NO_PIPELINE_REASON);
  const D = `${SHARED}drives/design_axis/`;
  await page.goto('./');
  await ready(page);
  await page.getByRole('button', { name: 'New project', exact: true }).click();
  await importAndSolve(page, { project: `${D}project.json`, ts: `${D}ts.csv`, incl: `${D}incl.csv`, axis: `${D}axis.xml` });
  await tab(page, 'Results');
  await page.getByLabel('Show cycles').selectOption('alarm');
  await expect(page.getByRole('table', { name: 'Cycle results', exact: true }).locator('tbody tr')).toHaveCount(7);
  await expect(page.getByRole('table', { name: 'Cycle results', exact: true }).getByText('alarm', { exact: true })).toHaveCount(7);
  await page.screenshot({ path: `${SHOTS}1024x768-results-axis.png` });
  await tab(page, 'Export');
  const [dl] = await Promise.all([page.waitForEvent('download'), page.getByRole('button', { name: 'Download results CSV', exact: true }).click()]);
  compareResults(readFileSync((await dl.path())!, 'utf8'), readFileSync(`${D}expected.csv`, 'utf8'));
});

test('design axis: deviation plots along chainage, guidance view and inclinometer cloud of a selected cycle', async ({ page }) => {
  test.skip(!HAS_PIPELINE, NO_PIPELINE_REASON);
  const D = `${SHARED}drives/design_axis/`;
  const exp = parseCsv(readFileSync(`${D}expected.csv`, 'utf8'));
  const col = (row: string[], name: string) => row[exp.header.indexOf(name)];
  await page.goto('./');
  await ready(page);
  await page.getByRole('button', { name: 'New project', exact: true }).click();
  await importAndSolve(page, { project: `${D}project.json`, ts: `${D}ts.csv`, incl: `${D}incl.csv`, axis: `${D}axis.xml` });
  await tab(page, 'Results');
  await showPlots(page);
  for (const name of ['Horizontal deviation along chainage (mm)', 'Vertical deviation along chainage (mm)']) {
    const fig = page.getByRole('figure', { name, exact: true });
    await expect(fig).toBeVisible();
    await expect(fig.locator('canvas')).toHaveCount(1);
    // the text alternative names the tolerance and every alarm cycle
    await expect(fig.locator('.sr-only')).toHaveText(/tolerance ±50 mm; alarm cycles: 19, 20, 21, 22, 23, 28, 29\.$/);
  }
  const numOf = (s: string) => Number(s.replace('−', '-'));
  for (const c of ['19', '4']) {
    await page.getByRole('table', { name: 'Cycle results', exact: true }).locator(`tbody tr[data-cycle="${c}"] button.cyc`).click();
    const guide = page.getByRole('img', { name: new RegExp(`^Guidance of cycle ${c};`) });
    await expect(guide).toBeVisible();
    const label = (await guide.getAttribute('aria-label'))!;
    const row = exp.rows.find((r) => r[0] === c)!;
    for (const m of ['head', 'tail'] as const) {
      const re = new RegExp(`${m === 'head' ? 'Head' : 'Tail'} at chainage ([\\d.]+) m: horizontal ([+−]?[\\d.]+) mm, vertical ([+−]?[\\d.]+) mm`);
      const g = re.exec(label);
      expect(g, label).not.toBeNull();
      expect(Math.abs(Number(g![1]) - Number(col(row, `chainage_${m}_m`)))).toBeLessThanOrEqual(0.0005 + 1e-6);
      expect(Math.abs(numOf(g![2]) - Number(col(row, `hdev_${m}_mm`)))).toBeLessThanOrEqual(0.05 + 1e-3);
      expect(Math.abs(numOf(g![3]) - Number(col(row, `vdev_${m}_mm`)))).toBeLessThanOrEqual(0.05 + 1e-3);
    }
    expect(label).toContain('tolerance ±50 mm');
    const alarm = col(row, 'alarm') === '1';
    expect(label.endsWith('; ALARM.')).toBe(alarm);
    const card = page.locator('.guidance');
    await expect(card.getByRole('heading', { name: `Guidance — cycle ${c}` })).toBeVisible();
    await expect(card.locator('.alarm-badge')).toHaveCount(alarm ? 1 : 0);
    // the large attitude readout
    await expect(card.locator('.att-v').nth(1)).toHaveText(`${Number(col(row, 'pitch_deg')).toFixed(3)}°`);
    await expect(card.locator('.att-v').nth(0)).toHaveText(`${Number(col(row, 'roll_deg')).toFixed(3)}°`);
    await expect(card.locator('.att-v').nth(2)).toHaveText(`${Number(col(row, 'yaw_deg')).toFixed(3)}°`);
    // the inclinometer cloud: the robust estimate and its ellipse, with samples when the core kept them
    const cloud = page.getByRole('img', { name: new RegExp(`^Inclinometer (samples|estimate) of cycle ${c}:`) });
    await expect(cloud).toBeVisible();
    if (/estimate of cycle/.test((await cloud.getAttribute('aria-label'))!)) await expect(page.getByText('Samples not kept for this cycle.')).toBeVisible();
  }
  await page.getByRole('table', { name: 'Cycle results', exact: true }).locator('tbody tr[data-cycle="21"] button.cyc').click();
  for (const [w, hgt] of [[1024, 768], [390, 844]]) {
    await page.setViewportSize({ width: w, height: hgt });
    await page.waitForTimeout(300);
    await page.locator('.guidance').scrollIntoViewIfNeeded();
    await page.screenshot({ path: `${SHOTS}${w}x${hgt}-guidance.png` });
    await page.getByRole('figure', { name: 'Horizontal deviation along chainage (mm)', exact: true }).scrollIntoViewIfNeeded();
    await page.screenshot({ path: `${SHOTS}${w}x${hgt}-deviation.png` });
    await page.locator('.cloudbox').scrollIntoViewIfNeeded();
    await page.screenshot({ path: `${SHOTS}${w}x${hgt}-cloud.png` });
    await page.screenshot({ path: `${SHOTS}${w}x${hgt}-results-axis-full.png`, fullPage: true });
    expect(await page.evaluate(() => document.documentElement.scrollWidth <= window.innerWidth + 1)).toBe(true);
  }
});

test('the first-start example: guidance view with its design axis, or the note that none is loaded', async ({ page }) => {
  test.skip(!HAS_PIPELINE, NO_PIPELINE_REASON);
  await page.goto('./');
  await ready(page);
  await expect(page.getByRole('table', { name: 'Cycle results', exact: true }).locator('tbody tr')).toHaveCount(60);
  const card = page.locator('.guidance');
  await expect(card.locator('.att-v')).toHaveCount(3);
  if (existsSync(`${ROOT}static/example/axis.xml`)) {
    await expect(card.getByRole('img', { name: /^Guidance of cycle \d+;/ })).toBeVisible();
    await showPlots(page);
    await expect(page.getByRole('figure', { name: 'Horizontal deviation along chainage (mm)', exact: true })).toBeVisible();
  } else {
    await expect(card).toContainText('No design axis loaded');
    await showPlots(page);
    await expect(page.getByRole('figure', { name: 'Horizontal deviation along chainage (mm)', exact: true })).toHaveCount(0);
  }
  await page.screenshot({ path: `${SHOTS}1024x768-example-guidance.png` });
});

test('inclinometer cloud: kept samples coloured by weight, with the estimate and its 95 % ellipse', async ({ page }) => {
  test.skip(!HAS_PIPELINE, NO_PIPELINE_REASON);
  await page.goto('./');
  await ready(page);
  await expect(page.getByRole('table', { name: 'Cycle results', exact: true }).locator('tbody tr')).toHaveCount(60);
  await page.waitForTimeout(300);
  // the core keeps every sample of the example (keepSamples) in its typed results; cycle 5 of
  // expected.csv has incl_samples 111 and incl_rejected 5 (weight 0); the cloud is also there
  // after a reload (the typed results saved in IndexedDB)
  await page.reload();
  await ready(page);
  await page.getByRole('table', { name: 'Cycle results', exact: true }).locator('tbody tr[data-cycle="5"] button.cyc').click();
  const cloud = page.getByRole('img', { name: /^Inclinometer samples of cycle 5: 111 samples, \d+ full weight, \d+ down-weighted, 5 rejected; estimate pitch [\d.-]+°, roll [\d.-]+°; 95 % ellipse semi-axes [\d.]+″ and [\d.]+″$/ });
  await expect(cloud).toBeVisible();
  const label = (await cloud.getAttribute('aria-label')) ?? '';
  const [, full, down] = /(\d+) full weight, (\d+) down-weighted/.exec(label)!.map(Number);
  expect(full + down + 5).toBe(111);
  // the rejected samples are drawn as crosses, the others as circles
  await expect(cloud.locator('circle')).toHaveCount(106);
  await expect(page.getByText('Samples not kept for this cycle.')).toHaveCount(0);
  for (const [w, hgt] of [[1024, 768], [390, 844]]) {
    await page.setViewportSize({ width: w, height: hgt });
    await cloud.scrollIntoViewIfNeeded();
    await page.screenshot({ path: `${SHOTS}${w}x${hgt}-cloud-samples.png` });
  }
});

test('a run over two workers (reader + solver) and over one (?workers=1) give the same downloads and rejected rows', async ({ page }) => {
  test.skip(!HAS_PIPELINE, NO_PIPELINE_REASON);
  const axisFiles = { project: `${SHARED}drives/design_axis/project.json`, ts: `${SHARED}drives/design_axis/ts.csv`, incl: `${SHARED}drives/design_axis/incl.csv`, axis: `${SHARED}drives/design_axis/axis.xml` };
  const got: Record<number, { workers: number; csv: string; rejected: string; steer: string }[]> = {};
  for (const workers of [2, 1]) {
    await page.goto(workers === 1 ? './?workers=1' : './');
    await ready(page);
    got[workers] = [];
    for (const f of [files, axisFiles]) {
      await page.getByRole('button', { name: 'New project', exact: true }).click();
      await importAndSolve(page, f);
      const w = await page.evaluate(() => (performance.getEntriesByName('shieldpose:run-timings').at(-1) as PerformanceMark | undefined)?.detail?.workers as number);
      const rejected = (await page.getByRole('table', { name: 'Import summary', exact: true }).textContent()) ?? '';
      await tab(page, 'Results');
      // the latest cycle's guidance, with its steering (computed on request) when there is an axis
      const steer = f === axisFiles ? ((await page.locator('section.steering').first().textContent()) ?? '') : '';
      await tab(page, 'Export');
      const [dl] = await Promise.all([page.waitForEvent('download'), page.getByRole('button', { name: 'Download results CSV', exact: true }).click()]);
      got[workers].push({ workers: w, csv: readFileSync((await dl.path())!, 'utf8'), rejected, steer });
    }
  }
  expect(got[2].map((r) => r.workers)).toEqual([2, 2]);
  expect(got[1].map((r) => r.workers)).toEqual([1, 1]);
  compareResults(got[2][0].csv, readFileSync(`${EXAMPLE}expected.csv`, 'utf8'));
  for (const k of [0, 1]) {
    expect(got[2][k].csv).toBe(got[1][k].csv);
    expect(got[2][k].rejected).toBe(got[1][k].rejected);
    expect(got[2][k].steer).toBe(got[1][k].steer);
  }
  expect(got[2][0].rejected).toContain('17868');
  expect(got[2][1].steer).toMatch(/\d/);
});
