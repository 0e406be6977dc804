// The import preview's inclinometer pickers (issue 12): swap X/Y, pitch and roll sign, a Nivel
// log's node. Each is named and touch-sized; the core's reading of the first row follows the
// picks (first the swap, then the signs: formats.md "Import mapping"; the expected values are the
// file's own numbers swapped and negated here), and "Use this mapping" stores exactly what was
// picked in the project (import.inclinometer), in en and in zh.
import { readFileSync, writeFileSync, mkdtempSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { test, expect, ready, tab, EXAMPLE, SHOTS, HAS_PIPELINE, NO_PIPELINE_REASON, toZh } from './fixtures';
import { latinInZh } from './checks';
import type { Locator, Page } from '@playwright/test';

test.beforeEach(() => {
  test.skip(!HAS_PIPELINE, NO_PIPELINE_REASON);
});

async function storedImport(page: Page): Promise<Record<string, unknown>> {
  await tab(page, 'Export');
  const [dl] = await Promise.all([page.waitForEvent('download'), page.getByRole('link', { name: 'Download project JSON', exact: true }).click()]);
  return JSON.parse(readFileSync((await dl.path())!, 'utf8')).import?.inclinometer;
}

async function touchSized(l: Locator) {
  const b = await l.boundingBox();
  expect(b, 'visible').not.toBeNull();
  expect(b!.height).toBeGreaterThanOrEqual(44);
}

test('swap and signs: the first row is read swapped then signed, and the mapping stores the picks', async ({ page }) => {
  const row = readFileSync(`${EXAMPLE}incl.csv`, 'utf8').split('\n').filter((l) => l && !l.startsWith('#'))[1].split(',');
  const [pitch, roll] = [Number(row[1]), Number(row[2])];
  await page.goto('./');
  await ready(page);
  await tab(page, 'Logs');
  await page.getByLabel('Inclinometer log', { exact: true }).setInputFiles(`${EXAMPLE}incl.csv`);
  await page.getByRole('button', { name: 'Preview import of Inclinometer log', exact: true }).click();
  const prev = page.getByRole('region', { name: 'Import preview: Inclinometer log' });
  const readAs = prev.locator('tbody tr').first().locator('td.readas');
  await expect(readAs).toHaveText(new RegExp(`^${pitch.toFixed(6)}, ${roll.toFixed(6)}°`));

  const swap = prev.getByLabel("Swap the sensor's X and Y (pitch ↔ roll)", { exact: true });
  const ps = prev.getByLabel('Pitch sign', { exact: true });
  const rs = prev.getByLabel('Roll sign', { exact: true });
  await expect(ps).toHaveAccessibleDescription(/first the swap, then the signs/);
  // the label is the checkbox's touch target
  await touchSized(prev.locator('label.f-swap'));
  await touchSized(ps);
  await touchSized(rs);
  // keyboard: Space toggles the swap
  await swap.focus();
  await page.keyboard.press('Space');
  await expect(readAs).toHaveText(new RegExp(`^${roll.toFixed(6)}, ${pitch.toFixed(6)}°`));
  await ps.selectOption({ label: '−1 (reversed)' });
  await expect(readAs).toHaveText(new RegExp(`^${(-roll).toFixed(6)}, ${pitch.toFixed(6)}°`));
  await rs.selectOption({ label: '−1 (reversed)' });
  await expect(readAs).toHaveText(new RegExp(`^${(-roll).toFixed(6)}, ${(-pitch).toFixed(6)}°`));
  await page.screenshot({ path: `${SHOTS}import-sensor-1024.png`, fullPage: true });
  await prev.getByRole('button', { name: 'Use this mapping', exact: true }).click();
  await expect(page.getByRole('status')).toContainText('is stored in the project (import.inclinometer)');
  // the columns as the role pickers show them (guessed from the header names), and the picks
  expect(await storedImport(page)).toEqual({ columns: { time: 'time', pitch: 'pitch', roll: 'roll' }, swap_axes: true, pitch_sign: -1, roll_sign: -1 });

  // the stored picks come back in the preview, also in zh; no Latin UI text there
  await tab(page, 'Logs');
  await page.getByRole('button', { name: 'Preview import of Inclinometer log', exact: true }).click();
  await expect(prev.getByLabel('Pitch sign', { exact: true })).toHaveValue('-1');
  await expect(prev.getByLabel("Swap the sensor's X and Y (pitch ↔ roll)", { exact: true })).toBeChecked();
  await toZh(page);
  const zh = page.getByRole('region', { name: '导入预览：倾斜仪日志' });
  await expect(zh.getByLabel('横滚符号', { exact: true })).toHaveValue('-1');
  await expect(zh.getByLabel('交换传感器的 X 与 Y（俯仰 ↔ 横滚）', { exact: true })).toBeChecked();
  expect(await latinInZh(page)).toEqual([]);
  await page.setViewportSize({ width: 390, height: 844 });
  expect(await page.evaluate(() => document.documentElement.scrollWidth <= innerWidth)).toBe(true);
  await page.screenshot({ path: `${SHOTS}import-sensor-zh-390.png`, fullPage: true });
});

test("a Nivel log's node: the picked node's readings are read, and the mapping stores it", async ({ page }) => {
  // two sensors on one line each; node C1N2's X/Y differ from C1N1's
  const lines = [];
  for (let i = 0; i < 30; i++) {
    const t = `2025-09-16T07:45:${String(i).padStart(2, '0')}.0Z`;
    lines.push(`${t} C1N1 X:+0.339 Y:-1.575 T:+10.5`, `${t} C1N2 X:+2.000 Y:-4.000 T:+10.6`);
  }
  const f = join(mkdtempSync(join(tmpdir(), 'sp-nivel-')), 'nivel.log');
  writeFileSync(f, lines.join('\n') + '\n');
  const deg = (mrad: number) => ((mrad * 1e-3 * 180) / Math.PI).toFixed(6);
  await page.goto('./');
  await ready(page);
  await tab(page, 'Logs');
  await page.getByLabel('Inclinometer log', { exact: true }).setInputFiles(f);
  await page.getByRole('button', { name: 'Preview import of Inclinometer log', exact: true }).click();
  const prev = page.getByRole('region', { name: 'Import preview: Inclinometer log' });
  await prev.getByLabel('File format', { exact: true }).selectOption({ label: 'Leica Nivel210/220 responses' });
  const readAs = prev.locator('tbody tr').first().locator('td.readas');
  // default: the first node in the file
  await expect(readAs).toHaveText(new RegExp(`^${deg(0.339)}, ${deg(-1.575)}°`));
  const node = prev.getByLabel('Sensor node', { exact: true });
  await expect(node).toHaveAccessibleDescription(/the first node in the file/);
  await touchSized(node);
  await node.fill('C1N2');
  await node.press('Tab');
  await expect(readAs).toHaveText(new RegExp(`^${deg(2)}, ${deg(-4)}°`));
  await prev.getByRole('button', { name: 'Use this mapping', exact: true }).click();
  await expect(page.getByRole('status')).toContainText('is stored in the project (import.inclinometer)');
  expect(await storedImport(page)).toEqual({ format: 'nivel', node: 'C1N2' });
});
