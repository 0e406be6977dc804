// Every message of the core in Chinese (issue 12: "the core gives typed reasons with parameters;
// the app translates them"): a failed cycle's status, a run that stops, a design-axis warning and
// an import preview that cannot read a log, each crossing as `{code, params}` and shown from the
// core's catalogue, with no Latin UI text outside data (numbers, units, file names, the log's own
// column names). The expected Chinese is written out here from the catalogue's templates and the
// data of the files; the failed cycle and its prism count come from the shared drive's
// expected.csv.
import { readFileSync, writeFileSync, mkdtempSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { test, expect, ready, EXAMPLE, SHARED, SHOTS, HAS_PIPELINE, NO_PIPELINE_REASON, toZh } from './fixtures';
import { latinInZh } from './checks';
import type { Page } from '@playwright/test';

test.beforeEach(() => {
  test.skip(!HAS_PIPELINE, NO_PIPELINE_REASON);
});

const MIXED = `${SHARED}drives/mixed_formats/`;
const AXIS = `${SHARED}drives/design_axis/`;

/** An inclinometer log whose header has none of the columns the default mapping needs. */
const BAD_INCL = 'Datum,Wert\n1,2\n3,4\n';
const BAD_INCL_ZH = "incl-bad.csv:1：表头中没有 'time' 列（现有列：Datum, Wert）";

function temp(name: string, text: string): string {
  const f = join(mkdtempSync(join(tmpdir(), 'sp-msgs-')), name);
  writeFileSync(f, text);
  return f;
}

async function inZh(page: Page) {
  await page.goto('./');
  await ready(page);
  await toZh(page);
  // the first-start example has run
  await expect(page.getByRole('table', { name: '周期结果', exact: true }).locator('tbody tr')).toHaveCount(60);
}

const tabZh = (page: Page, name: string) => page.getByRole('tab', { name, exact: true }).click();

async function importProject(page: Page, file: string) {
  await tabZh(page, '项目');
  await page.getByLabel('项目文件', { exact: true }).setInputFiles(file);
  await expect(page.getByRole('tabpanel', { name: '项目' }).getByText(/^已导入 /)).toBeVisible();
}

async function chooseLogs(page: Page, ts: string, incl: string, axis?: string) {
  await tabZh(page, '日志');
  await page.getByLabel('全站仪日志', { exact: true }).setInputFiles(ts);
  await page.getByLabel('倾斜仪日志', { exact: true }).setInputFiles(incl);
  if (axis) await page.getByLabel('设计轴线', { exact: true }).setInputFiles(axis);
}

/** Every tab in zh: no Latin UI text outside the allowed data. */
async function noLatin(page: Page, what: string, data: string[] = []) {
  for (const name of ['日志', '结果', '项目', '导出']) {
    await tabZh(page, name);
    await page.waitForTimeout(200);
    expect(await latinInZh(page, data), `${what}: ${name}`).toEqual([]);
  }
}

test('zh: a failed cycle of the mixed_formats drive shows its typed reason in Chinese', async ({ page }) => {
  const expected = readFileSync(`${MIXED}expected.csv`, 'utf8').trim().split('\n').slice(1).map((l) => l.split(','));
  const failed = expected.filter((f) => f[2].startsWith('error: '));
  expect(failed.length).toBe(1);
  const [cycle, , status] = failed[0];
  const prisms = /^error: (\d+) prism\(s\) and no usable inclinometer samples$/.exec(status)?.[1];
  expect(prisms).toBeDefined();

  await inZh(page);
  await importProject(page, `${MIXED}project.json`);
  await chooseLogs(page, `${MIXED}ts.csv`, `${MIXED}incl.csv`);
  await page.getByRole('button', { name: '解算', exact: true }).click();
  await expect(page.getByRole('status')).toContainText(`已解算 ${expected.length} 个周期`, { timeout: 60_000 });
  // the Logs view: the cycle that failed, in Chinese
  await expect(page.locator('#panel-logs, [role="tabpanel"]').getByText(`周期 ${cycle}：${prisms} 个棱镜且没有可用的倾斜仪样本`)).toBeVisible();
  await tabZh(page, '结果');
  const row = page.getByRole('table', { name: '周期结果', exact: true }).locator(`tr[data-cycle="${cycle}"]`);
  await expect(row.locator('.chip.error')).toHaveText(`错误：${prisms} 个棱镜且没有可用的倾斜仪样本`);
  await page.screenshot({ path: `${SHOTS}messages-zh-failed-cycle.png`, fullPage: true });
  // "missing field roll": the log's column name is data
  await noLatin(page, 'mixed_formats', ['roll']);
});

test('zh: a run that stops (an inclinometer log without a usable header) says why in Chinese', async ({ page }) => {
  await inZh(page);
  await chooseLogs(page, `${EXAMPLE}ts.csv`, temp('incl-bad.csv', BAD_INCL));
  await page.getByRole('button', { name: '解算', exact: true }).click();
  await expect(page.getByRole('status')).toContainText(`运行失败：${BAD_INCL_ZH} 之前的结果已移除。`, { timeout: 60_000 });
  await tabZh(page, '结果');
  await expect(page.getByRole('tabpanel', { name: '结果' }).getByText(`没有结果：上次运行失败（${BAD_INCL_ZH}）。`)).toBeVisible();
  await page.screenshot({ path: `${SHOTS}messages-zh-run-failed.png`, fullPage: true });
  await noLatin(page, 'run failed', ['Datum', 'Wert']);
});

test('zh: a design-axis warning (a plan-only LandXML axis) is shown in Chinese', async ({ page }) => {
  // the design_axis drive's axis without its <ProfAlign>: the reader warns at the <Profile>'s line
  const xml = readFileSync(`${AXIS}axis.xml`, 'utf8');
  const planOnly = xml.replace(/<ProfAlign[\s\S]*?<\/ProfAlign>\s*/, '');
  expect(planOnly).not.toContain('ProfAlign');
  const line = planOnly.split('\n').findIndex((l) => l.includes('<Profile')) + 1;
  await inZh(page);
  await importProject(page, `${AXIS}project.json`);
  await chooseLogs(page, `${AXIS}ts.csv`, `${AXIS}incl.csv`, temp('axis-plan.xml', planOnly));
  await page.getByRole('button', { name: '解算', exact: true }).click();
  await expect(page.getByRole('status')).toContainText(/已解算 \d+ 个周期/, { timeout: 60_000 });
  await tabZh(page, '日志');
  await expect(page.locator('pre.other')).toHaveText(`axis-plan.xml:${line}：警告：<Profile> 中没有 <ProfAlign>：仅平面轴线（没有竖向偏差）`);
  await page.screenshot({ path: `${SHOTS}messages-zh-axis-warning.png`, fullPage: true });
  await noLatin(page, 'axis warning');
});

test('zh: the import preview of a log it cannot read says why in Chinese', async ({ page }) => {
  await inZh(page);
  await chooseLogs(page, `${EXAMPLE}ts.csv`, temp('incl-bad.csv', BAD_INCL));
  await page.getByRole('button', { name: '预览倾斜仪日志的导入', exact: true }).click();
  const prev = page.getByRole('region', { name: '导入预览：倾斜仪日志' });
  await expect(prev.locator('.note.error')).toContainText('用此映射无法读取该日志：');
  // the preview checks the inclinometer's reading columns first; the chosen file is named
  await expect(prev.locator('.note.error .why')).toHaveText("incl-bad.csv:1：表头中没有 'pitch' 列（现有列：Datum, Wert）");
  await page.screenshot({ path: `${SHOTS}messages-zh-import-preview.png`, fullPage: true });
  await tabZh(page, '日志');
  expect(await latinInZh(page, ['Datum', 'Wert']), 'import preview').toEqual([]);
});

test('zh: a project file that is no JSON says where and what in Chinese (serde\'s syntax code typed)', async ({ page }) => {
  // `{"model": 2` ends inside the object: serde_json's EOF error at line 1, column 11 (the last
  // character), its own text ("EOF while parsing an object") typed and worded in Chinese
  await inZh(page);
  await tabZh(page, '项目');
  await page.getByLabel('项目文件', { exact: true }).setInputFiles(temp('broken.json', '{"model": 2'));
  await expect(page.getByRole('tabpanel', { name: '项目' }).getByText(/^项目文件未加载：/))
    .toHaveText('项目文件未加载：项目文件无法读取：文件在第 1 行第 11 列意外结束（对象未结束）');
  await page.screenshot({ path: `${SHOTS}messages-zh-project-syntax.png`, fullPage: true });
  expect(await latinInZh(page), 'project syntax').toEqual([]);
});

/** The paper example's project file with `edit` applied, as text. */
function exampleProject(edit: (p: Record<string, unknown>) => void): string {
  const p = JSON.parse(readFileSync(`${EXAMPLE}project.json`, 'utf8')) as Record<string, unknown>;
  edit(p);
  return JSON.stringify(p, null, 2);
}

test('zh: an unknown key of the project file is named with the keys the file may have', async ({ page }) => {
  const text = exampleProject((p) => { p.oultiers = { alpha: 0.01 }; });
  // serde_json's position: the end of the key's name, an editor's line and column of the text
  const lines = text.split('\n');
  const line = lines.findIndex((l) => l.includes('"oultiers"')) + 1;
  const column = lines[line - 1].indexOf('"oultiers"') + '"oultiers"'.length;
  // the project file's top-level keys (formats.md "Project file"), in serde's order
  const known = ['format', 'name', 'calibration', 'steering', 'total_station', 'inclinometer', 'cycles', 'outliers', 'design_axis', 'model', 'import'];
  await inZh(page);
  await tabZh(page, '项目');
  await page.getByLabel('项目文件', { exact: true }).setInputFiles(temp('unknown-key.json', text));
  await expect(page.getByRole('tabpanel', { name: '项目' }).getByText(/^项目文件未加载：/)).toHaveText(
    `项目文件未加载：oultiers：项目文件无法读取：第 ${line} 行第 ${column} 列：未知的键 'oultiers'（应为以下之一：${known.map((k) => `'${k}'`).join('、\u200b')}）`);
  await page.screenshot({ path: `${SHOTS}messages-zh-project-unknown-key.png`, fullPage: true });
  // the list of keys wraps (no sideways scrolling)
  expect(await page.evaluate(() => document.documentElement.scrollWidth <= innerWidth)).toBe(true);
  // the key path is the file's own name (data)
  expect(await latinInZh(page, ['oultiers']), 'unknown key').toEqual([]);
});

test('zh: a malformed import block of the project file says where and what type it wants', async ({ page }) => {
  const text = exampleProject((p) => { p.import = { inclinometer: { header: 'yes' } }; });
  const lines = text.split('\n');
  const line = lines.findIndex((l) => l.includes('"header": "yes"')) + 1;
  const column = lines[line - 1].indexOf('"yes"') + '"yes"'.length;
  await inZh(page);
  await tabZh(page, '项目');
  await page.getByLabel('项目文件', { exact: true }).setInputFiles(temp('bad-import.json', text));
  await expect(page.getByRole('tabpanel', { name: '项目' }).getByText(/^项目文件未加载：/)).toHaveText(
    `项目文件未加载：import.inclinometer.header：项目文件无法读取：第 ${line} 行第 ${column} 列：类型不对：字符串 "yes"，应为布尔值`);
  await page.screenshot({ path: `${SHOTS}messages-zh-project-import-block.png`, fullPage: true });
  expect(await latinInZh(page, ['import.inclinometer.header']), 'import block').toEqual([]);
});

test('zh: a design axis that is no well-formed XML says where and what in Chinese', async ({ page }) => {
  // the design_axis drive's axis with one closing tag misspelt: roxmltree's error, typed, at the
  // editor's line and column of that tag
  const xml = readFileSync(`${AXIS}axis.xml`, 'utf8');
  const bad = xml.replace('</Alignments>', '</Alignment>');
  expect(bad).not.toBe(xml);
  const lines = xml.split(/\r\n|\r|\n/);
  const line = lines.findIndex((l) => l.includes('</Alignments>')) + 1;
  const column = lines[line - 1].indexOf('</Alignments>') + 1;
  await inZh(page);
  await importProject(page, `${AXIS}project.json`);
  await chooseLogs(page, `${AXIS}ts.csv`, `${AXIS}incl.csv`, temp('axis-bad.xml', bad));
  const zh = `axis-bad.xml:${line}：无效的 XML：第 ${line} 行第 ${column} 列：应为 'Alignments' 的结束标签，而不是 'Alignment'`;
  // said when the file is chosen (the cold module reads it at once), and by the run
  await expect(page.locator('#axis-info .why')).toHaveText(zh);
  await page.getByRole('button', { name: '解算', exact: true }).click();
  await expect(page.getByRole('status')).toContainText(`运行失败：${zh}`, { timeout: 60_000 });
  await page.screenshot({ path: `${SHOTS}messages-zh-axis-xml.png`, fullPage: true });
  await noLatin(page, 'axis xml');
});
