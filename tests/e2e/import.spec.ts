// The import preview (issue 9) on a real sample: the Ulyxes robotic-total-station export
// (crate/tests/data/real/logs/ulyxes_monitoring.csv: `ID;Y;X;Z;date time`, no header, Y east,
// X north, local time). The roles are picked by hand, the core's clean count is checked against
// a count made here from the file's text, "Use this mapping" stores exactly the mapping of the
// core's `ulyxes` preset (which crate/tests/preview.rs reads with the CLI to the same counts),
// and the run reads the log through it. Also at 390x844 and 820x1180, in en and zh, axe-clean.
import { readFileSync, writeFileSync, mkdtempSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { test, expect, ready, tab, EXAMPLE, SHOTS, ROOT, HAS_PIPELINE, NO_PIPELINE_REASON } from './fixtures';
import { layoutProblems, axeSerious, latinInZh, AXE_PATH } from './checks';

const ULYXES = `${ROOT}crate/tests/data/real/logs/ulyxes_monitoring.csv`;
const PRESETS = JSON.parse(readFileSync(`${ROOT}crate/src/pipeline/presets.json`, 'utf8')) as { id: string; mapping: unknown }[];
const PRISMS = ['0', '2', '4'];

/** axe-core evaluated in the page (not an inline script tag: the app's CSP stays on). */
async function axe(page: import('@playwright/test').Page): Promise<string[]> {
  if (!(await page.evaluate(() => 'axe' in window))) await page.evaluate(readFileSync(AXE_PATH, 'utf8'));
  return axeSerious(page);
}

test.beforeEach(() => {
  test.skip(!HAS_PIPELINE, NO_PIPELINE_REASON);
});

/** The paper example's project with its prisms named as three of the bridge's points. */
function projectFile(): string {
  const p = JSON.parse(readFileSync(`${EXAMPLE}project.json`, 'utf8'));
  PRISMS.forEach((n, i) => (p.calibration.prisms[i].name = n));
  // the epochs are ~5 minutes apart
  p.cycles = { ...(p.cycles ?? {}), max_gap_s: 600 };
  p.name = 'Ulyxes bridge';
  const dir = mkdtempSync(join(tmpdir(), 'shieldpose-import-'));
  const f = join(dir, 'ulyxes.project.json');
  writeFileSync(f, JSON.stringify(p, null, 2));
  return f;
}

test('a real total-station export: roles picked over the first rows, the core counts clean rows, Use this mapping stores it, the run reads it', async ({ page }) => {
  const lines = readFileSync(ULYXES, 'utf8').split('\n').filter((l) => l.length);
  const point = (l: string) => l.split(';')[0];
  const clean = lines.filter((l) => PRISMS.includes(point(l))).length;
  const firstOther = lines.findIndex((l) => !PRISMS.includes(point(l)));
  // one epoch measures every point once, in file order; the file starts with a whole epoch
  const epoch: string[] = [];
  for (const l of lines) { if (epoch.includes(point(l))) break; epoch.push(point(l)); }

  await page.goto('./');
  await ready(page);
  await tab(page, 'Project');
  await page.getByLabel('Project file', { exact: true }).setInputFiles(projectFile());
  await expect(page.getByRole('tabpanel', { name: 'Project' }).getByText(/^Imported /)).toBeVisible();
  await tab(page, 'Logs');
  await page.getByLabel('Total station log', { exact: true }).setInputFiles(ULYXES);
  await page.getByLabel('Inclinometer log', { exact: true }).setInputFiles(`${EXAMPLE}incl.csv`);
  await page.getByRole('button', { name: 'Preview import of Total station log', exact: true }).click();
  const prev = page.getByRole('region', { name: 'Import preview: Total station log' });
  // read with the default mapping, the first data line is taken for the header: nothing reads
  await expect(prev.locator('.note.error')).toContainText('a mapped or required column is not in the header');
  // the core's typed error names the chosen file (the preview passes its name to the core)
  await expect(prev.locator('.note.error .why')).toHaveText(/^ulyxes_monitoring\.csv:1: header has no '\w+' column \(its columns: /);
  await prev.getByLabel('The first line is a header').uncheck();
  const table = prev.getByRole('table');
  await expect(table.locator('tbody tr')).toHaveCount(20);
  await expect(table.locator('tbody tr').first().locator('td').first()).toHaveText('0');
  for (const [n, role] of [[1, 'point'], [2, 'y (easting)'], [3, 'x (northing)'], [4, 'z (height)'], [5, 'time (or date, then time)']] as const) {
    await prev.getByLabel(`Role of column ${n}`, { exact: true }).selectOption({ label: role });
  }
  await prev.getByLabel('Delimiter').selectOption({ label: 'semicolon ;' });
  await prev.getByLabel('Time zone of the log').fill('+02:00');
  await prev.getByLabel('Time zone of the log').press('Tab');
  // the core's count over the first 1 000 rows (the file has 690) equals the text's own
  await expect(prev.locator('.import-count')).toHaveText(`${clean} of ${lines.length} rows read cleanly (the first 1000 rows of the file).`);
  await expect(prev.locator('.import-problems li').first()).toHaveText(`Line ${firstOther + 1}, column 1: unknown prism '${point(lines[firstOther])}'`);
  await expect(prev.locator('.import-order')).toContainText(epoch.join(' → '));
  // the first row as read: x is the file's X (3rd field), y its Y (2nd), time in +02:00
  const f0 = lines[0].split(';');
  await expect(table.locator('tbody tr').first().locator('td.readas')).toHaveText(`0  ${Number(f0[2]).toFixed(4)}, ${Number(f0[1]).toFixed(4)}, ${Number(f0[3]).toFixed(4)} m  ${f0[4]}`);
  await page.screenshot({ path: `${SHOTS}import-ts-1024.png`, fullPage: true });
  await prev.getByRole('button', { name: 'Use this mapping', exact: true }).click();
  await expect(page.getByRole('status')).toContainText('is stored in the project (import.total_station)');

  // the inclinometer log with the default mapping: its first 1 000 rows read cleanly
  await page.getByRole('button', { name: 'Preview import of Inclinometer log', exact: true }).click();
  const incl = page.getByRole('region', { name: 'Import preview: Inclinometer log' });
  await expect(incl.locator('.import-count')).toHaveText('1000 of 1000 rows read cleanly (the first 1000 rows of the file).');

  // narrow screens, both languages: no sideways page scroll, axe-clean
  for (const lang of ['en', 'zh'] as const) {
    if (lang === 'zh') {
      await page.getByLabel('Language').selectOption('zh');
      // the page is drawn again in Chinese once the Chinese chunk is there
      await expect(page.locator('html')).toHaveAttribute('lang', 'zh-Hans');
    }
    for (const [w, hgt] of [[390, 844], [820, 1180]] as const) {
      await page.setViewportSize({ width: w, height: hgt });
      await page.locator(lang === 'en' ? '#imp-ts-open' : '#imp-ts-open').scrollIntoViewIfNeeded();
      expect(await layoutProblems(page), `${lang} ${w}x${hgt}`).toEqual([]);
      expect(await page.evaluate(() => document.documentElement.scrollWidth <= innerWidth)).toBe(true);
      expect(await axe(page), `${lang} ${w}x${hgt}`).toEqual([]);
      await page.screenshot({ path: `${SHOTS}import-${lang}-${w}x${hgt}.png`, fullPage: true });
    }
    if (lang === 'zh') {
      // the previews stay open over the language change, in Chinese
      await expect(page.getByRole('region', { name: '导入预览：全站仪日志' }).locator('.import-count')).toHaveText(`${lines.length} 行中有 ${clean} 行读取无误（文件的前 1000 行）。`);
      await expect(page.getByRole('region', { name: '导入预览：全站仪日志' }).locator('.import-problems li').first()).toHaveText(`第 ${firstOther + 1} 行，第 1 列：未知棱镜 '${point(lines[firstOther])}'`);
      expect(await latinInZh(page)).toEqual([]);
      await page.getByLabel('语言').selectOption('en');
    }
  }
  await page.setViewportSize({ width: 1024, height: 768 });

  // solve: the run reads the log through the stored mapping
  await page.getByRole('button', { name: 'Solve', exact: true }).click();
  await expect(page.getByRole('status')).toContainText(/Solved \d+ cycles/, { timeout: 60_000 });
  const summary = page.getByRole('table', { name: 'Import summary', exact: true });
  const row = summary.getByRole('row').filter({ hasText: 'ulyxes_monitoring.csv' });
  await expect(row.locator('td').nth(0)).toHaveText(String(lines.length));
  await expect(row.locator('td').nth(1)).toHaveText(String(clean));
  await expect(row.locator('td').nth(2)).toHaveText(String(lines.length - clean));

  // the stored project's import section is the core's ulyxes preset (read by the CLI in
  // crate/tests/preview.rs to the same counts)
  await tab(page, 'Export');
  const [dl] = await Promise.all([page.waitForEvent('download'), page.getByRole('link', { name: 'Download project JSON', exact: true }).click()]);
  const stored = JSON.parse(readFileSync((await dl.path())!, 'utf8'));
  expect(stored.import.total_station).toEqual(PRESETS.find((p) => p.id === 'ulyxes')!.mapping);
  expect(stored.import.inclinometer).toBeUndefined();
});

test('a preset maps a real datalogger export: the Nivel220 CSV (hour, minute, second, X, Y in mrad) reads cleanly and is stored as the preset', async ({ page }) => {
  const NIVEL = `${ROOT}crate/tests/data/real/logs/nivel220_170322_head1500.out`;
  const lines = readFileSync(NIVEL, 'utf8').split('\n').filter((l) => l.length);
  await page.goto('./');
  await ready(page);
  await tab(page, 'Logs');
  await page.getByLabel('Inclinometer log', { exact: true }).setInputFiles(NIVEL);
  await page.getByRole('button', { name: 'Preview import of Inclinometer log', exact: true }).click();
  const prev = page.getByRole('region', { name: 'Import preview: Inclinometer log' });
  await expect(prev.locator('.import-count')).toBeVisible();
  await prev.getByLabel('Mapping preset').selectOption({ label: 'Leica Nivel220 datalogger CSV (hour, minute, second, X mrad, Y mrad, T)' });
  // the preset's roles over the columns, as the core resolves them
  for (const [n, role] of [[1, 'time'], [2, 'time'], [3, 'time'], [4, 'pitch'], [5, 'roll'], [6, '']] as const) {
    await expect(prev.getByLabel(`Role of column ${n}`, { exact: true })).toHaveValue(role);
  }
  await expect(prev.locator('.import-count')).toHaveText(`1000 of 1000 rows read cleanly (the first 1000 rows of the file).`);
  expect(lines.length).toBeGreaterThan(1000);
  // 10,28,09,0.339,-1.575,10.5: mrad to degrees, on the day of the preset
  const f = lines[0].split(',');
  const deg = (m: string) => ((Number(m) * 1e-3 * 180) / Math.PI).toFixed(6);
  await expect(prev.locator('tbody tr').first().locator('td.readas')).toHaveText(`${deg(f[3])}, ${deg(f[4])}°  2017-03-22T${f[0]}:${f[1]}:${f[2]}.000Z`);
  await prev.getByRole('button', { name: 'Use this mapping', exact: true }).click();
  await expect(page.getByRole('status')).toContainText('is stored in the project (import.inclinometer)');
  await tab(page, 'Export');
  const [dl] = await Promise.all([page.waitForEvent('download'), page.getByRole('link', { name: 'Download project JSON', exact: true }).click()]);
  const stored = JSON.parse(readFileSync((await dl.path())!, 'utf8'));
  expect(stored.import.inclinometer).toEqual(PRESETS.find((p) => p.id === 'nivel220-datalogger')!.mapping);
});
