// Steering in the app (issue 13, docs/steering.md): on the shared design-axis drive the
// guidance crosshair carries the target arrows, the steering panel the prognosis and the
// correction per ring, the deviation plots the selected cycle's dashed correction curve, and
// the results a ring table (the log has no ring column: a project-free check of its absence).
// Every number is compared with the native CLI's `solve --steering` CSV of the same drive (run
// here, independent of the app code). Screenshots at 390x844, 768x1024, 1024x768, en and zh.
import { execFileSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, statSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import type { Page } from '@playwright/test';
import { test, expect, ready, tab, showPlots, importAndSolve, parseCsv, SHARED, SHOTS, ROOT, HAS_PIPELINE, NO_PIPELINE_REASON, toZh } from './fixtures';

const D = `${SHARED}drives/design_axis/`;
const target = process.env.CARGO_TARGET_DIR ?? `${ROOT}target`;
// the newer of the release and debug builds (a stale release binary may predate this code)
const CLI = [join(target, 'release', 'shieldpose'), join(target, 'debug', 'shieldpose')]
  .filter((p) => existsSync(p)).sort((a, b) => statSync(b).mtimeMs - statSync(a).mtimeMs)[0] ?? '';

function cliSteering() {
  const d = mkdtempSync(join(tmpdir(), 'steer-e2e-'));
  execFileSync(CLI, ['solve', '--project', `${D}project.json`, '--total-station', `${D}ts.csv`, '--inclinometer', `${D}incl.csv`,
    '--design-axis', `${D}axis.xml`, '--out', join(d, 'results.csv'), '--steering', join(d, 'steer.csv')], { stdio: 'pipe' });
  const t = parseCsv(readFileSync(join(d, 'steer.csv'), 'utf8'));
  const col = (name: string) => t.header.indexOf(name);
  return { rows: t.rows, col };
}

const num = (s: string | null | undefined) => (s === null || s === undefined || s === '' || s === 'null' ? null : Number(s));

/** A CSV field as the ring table shows it: signed, `d` decimals, `—` for an empty field
 * (written here from the CSV's text, not through the app's formatting). */
const sgn = (v: string, d = 0) => {
  if (v === '') return '—';
  const a = Math.abs(Number(v)).toFixed(d);
  return Number(a) === 0 ? a : `${Number(v) > 0 ? '+' : '−'}${a}`;
};

/** A fresh page (`query`: the URL's), a new project, and the design-axis drive (its files, or
 * `files` instead) imported and solved. */
async function solveDrive(page: Page, files: { ts?: string; rings?: string } = {}, query = '') {
  await page.goto(`./${query}`);
  await ready(page);
  await page.getByRole('button', { name: 'New project', exact: true }).click();
  await importAndSolve(page, { project: `${D}project.json`, ts: `${D}ts.csv`, incl: `${D}incl.csv`, axis: `${D}axis.xml`, ...files });
}

/** The guidance card of cycle `c` (selected) shows the CLI's steering rows `mine`: the arrows
 * on the crosshair and the per-ring panel. */
async function expectSteering(page: Page, cli: ReturnType<typeof cliSteering>, c: string) {
  const mine = cli.rows.filter((r) => r[0] === c);
  expect(mine.length).toBe(5);
  const card = page.locator('.guidance');
  // the arrows on the crosshair: the first ring's steering, as the CLI gives it
  const arrows = card.locator('svg.guide-svg g.steer-arrows');
  await expect(arrows).toHaveCount(1);
  await expect(arrows).toHaveAttribute('data-cycle', c);
  for (const [plane, name] of [['h', 'steer_h_mm_per_m'], ['v', 'steer_v_mm_per_m']] as const) {
    const g = arrows.locator(`g.steer-${plane}`);
    await expect(g).toHaveCount(1);
    expect(num(await g.getAttribute('data-steer-mm-per-m'))).toBe(num(mine[0][cli.col(name)]));
    const perRing = num(mine[0][cli.col(name)])! * num(mine[0][cli.col('ahead_m')])!;
    await expect(g.locator('text')).toHaveText(Math.abs(perRing).toFixed(1));
  }
  // the panel: one row per ring ahead with the prognosis and the correction curve
  const table = card.getByRole('region', { name: 'Prognosis and correction curve per ring ahead' }).locator('tbody tr');
  await expect(table).toHaveCount(5);
  for (let k = 0; k < 5; k++) {
    const tr = table.nth(k);
    await expect(tr).toHaveAttribute('data-ahead-m', String(num(mine[k][cli.col('ahead_m')])));
    for (const [cls, name] of [['prog-h', 'hdev_head_mm'], ['prog-v', 'vdev_head_mm'], ['corr-h', 'corr_hdev_head_mm'], ['corr-v', 'corr_vdev_head_mm'], ['steer-h', 'steer_h_mm_per_m'], ['steer-v', 'steer_v_mm_per_m']]) {
      const td = tr.locator(`td.${cls}`);
      const want = num(mine[k][cli.col(name)]);
      expect(num(await td.getAttribute('data-v')), `cycle ${c} ring ${k + 1} ${name}`).toBe(want);
      // what the user reads: the CLI's number rounded
      const shown = Number((await td.evaluate((e) => e.firstChild?.textContent ?? '')).replace('−', '-').replace('+', ''));
      expect(Math.abs(shown - want!)).toBeLessThanOrEqual(cls.startsWith('steer') ? 0.005 + 1e-9 : 0.05 + 1e-9);
    }
  }
  return mine;
}

test('steering: target arrows, per-ring prognosis and correction, dashed curve equal the CLI steering CSV', async ({ page }) => {
  test.skip(!HAS_PIPELINE, NO_PIPELINE_REASON);
  test.skip(!CLI, `no native CLI in ${target} (cargo build --bin shieldpose)`);
  const cli = cliSteering();
  await solveDrive(page);
  await tab(page, 'Results');
  await showPlots(page);
  for (const c of ['19', '4', '45']) {
    await page.getByRole('table', { name: 'Cycle results', exact: true }).locator(`tbody tr[data-cycle="${c}"] button.cyc`).click();
    const mine = await expectSteering(page, cli, c);
    await expect(page.locator('.guidance .steer-text li').first()).toHaveText(/^Steer (right|left) [\d.]+ mm\/m over the next 1\.50 m ring/);
    // the dashed curve and the prognosis in both deviation plots: the selected cycle's numbers
    for (const [name, corr, prog] of [['Horizontal deviation along chainage (mm)', 'corr_hdev_head_mm', 'hdev_head_mm'], ['Vertical deviation along chainage (mm)', 'corr_vdev_head_mm', 'vdev_head_mm']]) {
      const fig = page.getByRole('figure', { name, exact: true });
      await expect(fig).toHaveAttribute('data-steer-cycle', c);
      await expect(fig.locator('.steer-legend')).toHaveText(/amber dashed, the correction curve/);
      const drawn = (await fig.getAttribute('data-steer-corr'))!.split(' ').map(num);
      expect(drawn).toEqual(mine.map((r) => num(r[cli.col(corr)])));
      const progDrawn = (await fig.getAttribute('data-steer-prog'))!.split(' ').map(num);
      expect(progDrawn).toEqual(mine.filter((r) => r[cli.col(prog)] !== '').map((r) => num(r[cli.col(prog)])));
    }
  }
  // no rings known: no ring table
  await expect(page.locator('section.rings')).toHaveCount(0);
  // keyboard: the steering table's region takes the focus (it scrolls on a narrow screen)
  await page.locator('.steer-wrap').focus();
  await expect(page.locator('.steer-wrap')).toBeFocused();

  for (const lang of ['en', 'zh']) {
    if (lang === 'zh') await toZh(page);
    for (const [w, hgt] of [[390, 844], [768, 1024], [1024, 768]]) {
      await page.setViewportSize({ width: w, height: hgt });
      await page.waitForTimeout(300);
      await page.locator('.guidance').scrollIntoViewIfNeeded();
      await page.screenshot({ path: `${SHOTS}${w}x${hgt}-steering-${lang}.png` });
      await page.locator('figure.plot.dev').first().scrollIntoViewIfNeeded();
      await page.screenshot({ path: `${SHOTS}${w}x${hgt}-steering-plot-${lang}.png` });
      expect(await page.evaluate(() => document.documentElement.scrollWidth <= window.innerWidth + 1)).toBe(true);
    }
    if (lang === 'zh') {
      await expect(page.locator('.steering h3')).toHaveText('纠偏：后续各环');
      await expect(page.locator('.steer-text li').first()).toHaveText(/^下一环（1\.50 m）向(左|右)纠偏/);
    }
  }
});

test('steering of a saved run: after a reload the core makes it again from the saved logs, the CLI\'s numbers', async ({ page }) => {
  test.skip(!HAS_PIPELINE, NO_PIPELINE_REASON);
  test.skip(!CLI, `no native CLI in ${target} (cargo build --bin shieldpose)`);
  const cli = cliSteering();
  await solveDrive(page);
  await tab(page, 'Results');
  const cycles = page.getByRole('table', { name: 'Cycle results', exact: true });
  await cycles.locator('tbody tr[data-cycle="19"] button.cyc').click();
  await expectSteering(page, cli, '19');
  // the run is stored without its steering log (each cycle's covariance); after a reload the
  // same rows come back, for the kept cycle and for another one
  await page.reload();
  await ready(page);
  await tab(page, 'Results');
  await expect(cycles.locator('tbody tr.selected')).toHaveAttribute('data-cycle', '19');
  await expectSteering(page, cli, '19');
  await cycles.locator('tbody tr[data-cycle="45"] button.cyc').click();
  await expectSteering(page, cli, '45');
  await expect(page.locator('.steer-wait')).toHaveCount(0);
});

test('steering settings in the project view reach the run: ring length and rings ahead', async ({ page }) => {
  test.skip(!HAS_PIPELINE, NO_PIPELINE_REASON);
  await solveDrive(page);
  await tab(page, 'Project');
  const ring = page.getByLabel('Ring length (m)', { exact: true });
  await expect(ring).toBeVisible();
  await expect(page.locator('#help-steering\\.ring_length_m')).toContainText('Length of one lining ring');
  await ring.fill('1.2');
  await page.getByLabel('Rings ahead (k)', { exact: true }).fill('3');
  await page.screenshot({ path: `${SHOTS}1024x768-steering-settings.png` });
  await tab(page, 'Logs');
  await page.getByRole('button', { name: 'Solve', exact: true }).click();
  await expect(page.getByRole('status')).toContainText(/Solved \d+ cycles/, { timeout: 60_000 });
  await tab(page, 'Results');
  await page.getByRole('table', { name: 'Cycle results', exact: true }).locator('tbody tr[data-cycle="4"] button.cyc').click();
  const rows = page.locator('.guidance .steer-table tbody tr');
  await expect(rows).toHaveCount(3);
  await expect(rows.nth(2)).toHaveAttribute('data-ahead-m', '3.6');
});

/** The Results tab's ring card against rows of the CLI's `--ring-table` CSV (`header`): one table
 * row per ring, each column as the app shows it. */
async function expectRingCard(page: Page, header: string[], rows: string[][]) {
  const col = (name: string) => header.indexOf(name);
  const card = page.locator('section.rings');
  await expect(card.getByRole('heading', { name: `Rings (${rows.length})` })).toBeVisible();
  const trs = card.locator('tbody tr');
  await expect(trs).toHaveCount(rows.length);
  for (let k = 0; k < rows.length; k++) {
    const r = rows[k];
    const tr = trs.nth(k);
    await expect(tr.locator('th')).toHaveText(r[col('ring')]);
    const tds = tr.locator('td');
    await expect(tds.nth(0)).toHaveText(Number(r[col('chainage_m')]).toFixed(2));
    await expect(tds.nth(1)).toHaveText(r[col('cycles')]);
    await expect(tds.nth(2)).toHaveText(`${sgn(r[col('hdev_tail_mm')])} / ${sgn(r[col('vdev_tail_mm')])}`);
    await expect(tds.nth(3)).toHaveText(`${sgn(r[col('hdev_head_mm')])} / ${sgn(r[col('vdev_head_mm')])}`);
    await expect(tds.nth(4)).toHaveText(r[col('alarms')]);
    await expect(tds.nth(5)).toHaveText(`${sgn(r[col('prog_hdev_head_mm')])} / ${sgn(r[col('prog_vdev_head_mm')])}`);
  }
}

test('ring table: a log with a ring column gives the CLI\'s --ring-table, keyboard-reachable', async ({ page }) => {
  test.skip(!HAS_PIPELINE, NO_PIPELINE_REASON);
  test.skip(!CLI, `no native CLI in ${target} (cargo build --bin shieldpose)`);
  // the drive's log with a `ring` column: a new ring every 4 cycles (3 prisms a cycle), written
  // only where it changes
  const d = mkdtempSync(join(tmpdir(), 'rings-e2e-'));
  const lines = readFileSync(`${D}ts.csv`, 'utf8').split('\n');
  let row = -1, last = '';
  const out = lines.map((l) => {
    if (l.startsWith('#') || l.trim() === '') return l;
    if (row < 0) {
      row = 0;
      return `${l},ring`;
    }
    const i = row++;
    const r = `R${100 + Math.floor(Math.floor(i / 3) / 4)}`;
    const f = r === last ? '' : r;
    last = r;
    return `${l},${f}`;
  });
  const ts = join(d, 'ts_ring.csv');
  writeFileSync(ts, out.join('\n'));
  execFileSync(CLI, ['solve', '--project', `${D}project.json`, '--total-station', ts, '--inclinometer', `${D}incl.csv`,
    '--design-axis', `${D}axis.xml`, '--out', join(d, 'results.csv'), '--ring-table', join(d, 'rings.csv')], { stdio: 'pipe' });
  const want = parseCsv(readFileSync(join(d, 'rings.csv'), 'utf8'));
  expect(want.rows.length).toBe(15);
  await solveDrive(page, { ts });
  await tab(page, 'Results');
  await expectRingCard(page, want.header, want.rows);
  const card = page.locator('section.rings');
  await card.locator('.rings-wrap').focus();
  await expect(card.locator('.rings-wrap')).toBeFocused();
  for (const lang of ['en', 'zh']) {
    if (lang === 'zh') await toZh(page);
    for (const [w, hgt] of [[390, 844], [768, 1024], [1024, 768]]) {
      await page.setViewportSize({ width: w, height: hgt });
      await page.waitForTimeout(200);
      await page.locator('section.rings').scrollIntoViewIfNeeded();
      await page.screenshot({ path: `${SHOTS}${w}x${hgt}-rings-${lang}.png` });
      expect(await page.evaluate(() => document.documentElement.scrollWidth <= window.innerWidth + 1)).toBe(true);
    }
  }
  await expect(page.locator('section.rings h2')).toHaveText('管片环（15）');
});

test('a rings file in the app: the ring table is the CLI\'s --rings --ring-table, over one and two workers, kept over a reload; a bad row stops the run with its line', async ({ page }) => {
  test.skip(!HAS_PIPELINE, NO_PIPELINE_REASON);
  test.skip(!CLI, `no native CLI in ${target} (cargo build --bin shieldpose)`);
  const d = mkdtempSync(join(tmpdir(), 'ringsfile-e2e-'));
  // the drive's tail chainages (expected.csv), rings every 1.5 m over them, as a site's file
  // might be written: `;` delimiter, a comment line, ring numbers as text
  const exp = parseCsv(readFileSync(`${D}expected.csv`, 'utf8'));
  const tails = exp.rows.map((r) => Number(r[exp.header.indexOf('chainage_tail_m')])).filter(Number.isFinite);
  const lo = Math.floor(Math.min(...tails)) - 1.5, hi = Math.max(...tails) + 1.5;
  const lines = ['# rings as built', 'Ring;chainage_m'];
  for (let k = 0, c = lo; c <= hi; k++, c += 1.5) lines.push(`R${500 + k};${c.toFixed(3)}`);
  const rings = join(d, 'rings.csv');
  writeFileSync(rings, `${lines.join('\n')}\n`);
  execFileSync(CLI, ['solve', '--project', `${D}project.json`, '--total-station', `${D}ts.csv`, '--inclinometer', `${D}incl.csv`,
    '--design-axis', `${D}axis.xml`, '--rings', rings, '--out', join(d, 'results.csv'), '--ring-table', join(d, 'table.csv')], { stdio: 'pipe' });
  const want = parseCsv(readFileSync(join(d, 'table.csv'), 'utf8'));
  const col = (name: string) => want.header.indexOf(name);
  // the app lists the rings with cycles
  const built = want.rows.filter((r) => Number(r[col('cycles')]) > 0);
  expect(built.length).toBeGreaterThan(3);
  expect(built.length).toBeLessThan(want.rows.length);
  const expectTable = () => expectRingCard(page, want.header, built);
  for (const q of ['', '?workers=1']) {
    await solveDrive(page, { rings }, q);
    await tab(page, 'Results');
    await expectTable();
  }
  // the file stays chosen over a reload, the stored run keeps its table
  await page.reload();
  await ready(page);
  await tab(page, 'Logs');
  await expect(page.locator('.drop', { has: page.locator('#rings-file') }).locator('.fname')).toContainText('rings.csv');
  await tab(page, 'Results');
  await expectTable();
  // without the axis the file is not used, and the Logs tab says so
  await tab(page, 'Logs');
  await page.getByRole('button', { name: 'Remove design axis', exact: true }).click();
  await expect(page.locator('#rings-hint')).toHaveText('The rings file is used only with a design axis: choose one to get the ring table.');
  // a bad row: the run stops, naming the file, line and column (typed: in Chinese too)
  const bad = join(d, 'bad-rings.csv');
  writeFileSync(bad, 'ring,chainage_m\nR1,2100.0\nR2,21O1.5\n');
  await page.getByLabel('Design axis', { exact: true }).setInputFiles(`${D}axis.xml`);
  await page.getByLabel('Rings file', { exact: true }).setInputFiles(bad);
  await page.getByRole('button', { name: 'Solve', exact: true }).click();
  await expect(page.getByRole('status')).toContainText("bad-rings.csv:3:chainage_m: unparsable number '21O1.5'");
  await toZh(page);
  await page.getByRole('button', { name: '解算', exact: true }).click();
  await expect(page.getByRole('status')).toContainText('bad-rings.csv:3:chainage_m');
  await expect(page.getByRole('status')).not.toContainText('unparsable');
});
