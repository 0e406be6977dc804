// Issue 14 (app part): "Check the calibration" on simulated drives whose project has the wrong
// installation (project 0.1° each; truth θ 0.35°, ω_p 0.15°, ω_s 0.05°: docs/calibration.md
// "Simulated truth"). The drives and the expected check come from the native CLI (`shieldpose
// simulate`, `shieldpose calibrate --json`): an independent path (files read by the CLI, the
// project as written by the simulator) to the app's (the project re-serialised by the app, the
// logs fed in chunks to the wasm core in the worker). The app's estimates must equal the CLI's,
// its verdict must say inconsistent, "Use" must put the core's `written` values into the project
// (and Undo take them out), and a step of the installation must show in the drift plot.
import { execFileSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import type { Page } from '@playwright/test';
import { test, expect, ready, tab, ROOT, SHOTS, HAS_PIPELINE, NO_PIPELINE_REASON, toZh } from './fixtures';
import { axeSerious, latinInZh } from './checks';

const CLI = join(process.env.CARGO_TARGET_DIR ?? `${ROOT}target`, 'release', 'shieldpose');
const PARAMS = ['omega_p_deg', 'omega_s_deg', 'theta_deg'] as const;
const WRONG = ['--true-theta-deg', '0.35', '--true-omega-p-deg', '0.15', '--true-omega-s-deg', '0.05'];

interface Check {
  consistent: boolean;
  cycles_used: number;
  cycles_rejected: number;
  sigma0: number;
  parameters: Record<string, { project: number; estimate: number; sd: number; consistent: boolean; weak: boolean }>;
  written: Record<string, number> & { fixed: string[] };
  drift: { windows: { parameters: unknown }[]; step: { after_cycle: string; significant: boolean } | null };
}

/** A drive made by the CLI and the CLI's check of it. */
function drive(dir: string, name: string, extra: string[], wander = '25', cycles = '500'): { d: string; check: Check } {
  const d = join(dir, name);
  execFileSync(CLI, ['simulate', '--out', d, '--cycles', cycles, '--prisms', '5', '--attitude-wander', wander, '--rate-hz', '1', '--no-axis', '--seed', '7', ...WRONG, ...extra], { stdio: 'pipe' });
  const json = join(d, 'check.json');
  execFileSync(CLI, ['calibrate', '--project', join(d, 'project.json'), '--total-station', join(d, 'ts.csv'), '--inclinometer', join(d, 'incl.csv'), '--json', json], { stdio: 'pipe' });
  return { d, check: JSON.parse(readFileSync(json, 'utf8')) as Check };
}

async function load(page: Page, d: string) {
  await page.goto('./');
  await ready(page);
  await page.getByRole('button', { name: 'New project', exact: true }).click();
  await tab(page, 'Project');
  await page.getByLabel('Project file', { exact: true }).setInputFiles(join(d, 'project.json'));
  await expect(page.getByRole('tabpanel', { name: 'Project' }).getByText(/^Imported /)).toBeVisible();
  await tab(page, 'Logs');
  await page.getByLabel('Total station log', { exact: true }).setInputFiles(join(d, 'ts.csv'));
  await page.getByLabel('Inclinometer log', { exact: true }).setInputFiles(join(d, 'incl.csv'));
  await page.getByRole('button', { name: 'Check the calibration', exact: true }).click();
  await expect(page.getByRole('status')).toContainText(/Calibration checked: \d+ cycles used/, { timeout: 120_000 });
}

const card = (page: Page) => page.locator('#calibration-card');
const row = (page: Page, p: string) => card(page).getByRole('table', { name: 'Installation parameters', exact: true }).locator(`tr[data-param="${p}"]`);

async function noSidewaysScroll(page: Page, what: string) {
  for (const [w, hgt] of [[390, 844], [820, 1180], [1024, 768]]) {
    await page.setViewportSize({ width: w, height: hgt });
    // the card redraws its plots at the new width 150 ms after the resize (replacing its
    // element): wait past that, and retry an action that met the replacement
    await page.waitForTimeout(400);
    await expect(async () => {
      await card(page).scrollIntoViewIfNeeded({ timeout: 2000 });
      await page.screenshot({ path: `${SHOTS}${w}x${hgt}-calibration-${what}.png`, fullPage: true });
      await card(page).screenshot({ path: `${SHOTS}${w}x${hgt}-calibration-${what}-card.png`, timeout: 2000 });
    }).toPass({ timeout: 15_000 });
    expect(await page.evaluate(() => document.documentElement.scrollWidth <= window.innerWidth), `${what} at ${w}x${hgt}`).toBe(true);
  }
  await page.setViewportSize({ width: 1024, height: 768 });
}

test.describe(() => {
// axe-core is injected as an inline script: this test's context bypasses the app's CSP for it
// (the step test below runs under the CSP and checks that the view causes no violation)
test.use({ bypassCSP: true });
test('a wrong installation: the app\'s estimate equals the CLI\'s, the verdict says so, Use stores it (with Undo)', async ({ page }) => {
  test.skip(!HAS_PIPELINE, NO_PIPELINE_REASON);
  test.skip(!existsSync(CLI), `no native CLI at ${CLI} (cargo build --release --bin shieldpose)`);
  test.setTimeout(240_000);
  const dir = mkdtempSync(join(tmpdir(), 'sp-cal-'));
  try {
    const { d, check } = drive(dir, 'wrong', []);
    // the CLI found the wrong installation (the precondition of what the app must show)
    expect(check.consistent).toBe(false);
    expect(PARAMS.every((p) => !check.parameters[p].weak)).toBe(true);
    await load(page, d);
    for (const p of PARAMS) {
      const cli = check.parameters[p];
      const est = row(page, p).locator('td.estimate');
      await expect(est).toHaveText(cli.estimate.toFixed(4));
      const v = Number(await est.getAttribute('data-value'));
      expect(Math.abs(v - cli.estimate), `${p}: app ${v} vs CLI ${cli.estimate}`).toBeLessThanOrEqual(1e-9 * Math.abs(cli.estimate));
      await expect(row(page, p).locator('td').nth(2)).toHaveText(cli.sd.toFixed(5));
      await expect(row(page, p).locator('.chip').first()).toHaveText(cli.consistent ? 'consistent' : 'differs');
    }
    // θ: the truth is 0.35°, the project's 0.1°
    expect(Math.abs(check.parameters.theta_deg.estimate - 0.35)).toBeLessThan(3 * check.parameters.theta_deg.sd);
    await expect(card(page).locator('.cal-stats .used dd')).toHaveText(String(check.cycles_used));
    await expect(card(page).locator('.cal-stats .rejected dd')).toHaveText(String(check.cycles_rejected));
    await expect(card(page).locator('.cal-stats .sigma0 dd')).toHaveText(check.sigma0.toFixed(3));
    await expect(card(page).locator('.verdict-text')).toHaveText(/^The project’s calibration does not agree with the drive \(α = 0\.001\): ω_p differs by \+0\.\d{4}°/);
    await expect(card(page).locator('.verdict')).toContainText(/move the tail by up to [\d.]+ mm and the head by up to [\d.]+ mm/);
    // one panel per free parameter, one point per window that was adjusted
    const windows = check.drift.windows.filter((w) => w.parameters).length;
    for (const p of PARAMS) await expect(card(page).locator(`svg.drift-plot[data-param="${p}"] circle.pt`)).toHaveCount(windows);
    await expect(card(page).getByRole('img', { name: /^θ \(deg\) in \d+ windows from / })).toBeVisible();
    // keyboard: the windows' table opens from its summary
    await card(page).locator('details.cal-windows summary').focus();
    await page.keyboard.press('Enter');
    await expect(card(page).getByRole('table', { name: 'Drift windows', exact: true }).locator('tbody tr')).toHaveCount(check.drift.windows.length);
    expect(await axeSerious(page), 'axe on the Logs tab with the check').toEqual([]);
    await noSidewaysScroll(page, 'en');

    await toZh(page);
    await expect(card(page).locator('.verdict-text')).toHaveText(/^项目的标定与掘进数据不一致（α = 0\.001）/);
    expect(await latinInZh(page), 'zh Logs tab with the check').toEqual([]);
    await noSidewaysScroll(page, 'zh');
    await page.getByLabel('语言').selectOption('en');

    // Use: the core's `written` values go into the project; Undo takes them out
    await card(page).getByRole('button', { name: 'Use the estimated calibration', exact: true }).click();
    await expect(page.getByRole('status')).toContainText('The estimated calibration is now in the project');
    await expect(card(page).getByRole('button', { name: 'Use the estimated calibration', exact: true })).toBeDisabled();
    await tab(page, 'Project');
    const theta = page.getByLabel('θ (deg)', { exact: true });
    const omegaP = page.getByLabel('ω_p (deg)', { exact: true });
    expect(Math.abs(Number(await theta.inputValue()) - check.written.theta_deg)).toBeLessThan(1e-12);
    expect(Math.abs(Number(await omegaP.inputValue()) - check.written.omega_p_deg)).toBeLessThan(1e-12);
    expect(Number(await theta.inputValue())).not.toBe(0.1);
    await page.getByRole('button', { name: 'Undo', exact: true }).click();
    await expect(theta).toHaveValue('0.1');
    await expect(omegaP).toHaveValue('0.1');
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
});
});

test('a knocked sensor: the drift check finds the CLI\'s step and the plot shows it', async ({ page }) => {
  test.skip(!HAS_PIPELINE, NO_PIPELINE_REASON);
  test.skip(!existsSync(CLI), `no native CLI at ${CLI} (cargo build --release --bin shieldpose)`);
  test.setTimeout(240_000);
  const dir = mkdtempSync(join(tmpdir(), 'sp-cal-step-'));
  try {
    const { d, check } = drive(dir, 'step', ['--step-at-cycle', '301', '--step-omega-p-deg', '0.05']);
    const step = check.drift.step!;
    expect(step.significant).toBe(true);
    await load(page, d);
    await expect(card(page).locator('.verdict')).toContainText(`The installation changed after cycle ${step.after_cycle} (`);
    await expect(card(page).locator('svg.drift-plot[data-param="omega_p_deg"] line.step')).toHaveCount(1);
    await expect(card(page).getByRole('img', { name: new RegExp(`^ω_p \\(deg\\) in .* Step after cycle ${step.after_cycle}\\.$`) })).toBeVisible();
    await noSidewaysScroll(page, 'step');
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
});

test('a drive that hardly varies its attitude: θ is weak, the app says so, and Use keeps the project\'s θ', async ({ page }) => {
  test.skip(!HAS_PIPELINE, NO_PIPELINE_REASON);
  test.skip(!existsSync(CLI), `no native CLI at ${CLI} (cargo build --release --bin shieldpose)`);
  test.setTimeout(240_000);
  const dir = mkdtempSync(join(tmpdir(), 'sp-cal-weak-'));
  try {
    // the simulator's default wander (±0.15°): θ is not determined (docs/calibration.md)
    const { d, check } = drive(dir, 'weak', [], '1', '300');
    expect(check.parameters.theta_deg.weak).toBe(true);
    expect(check.written.fixed).toEqual(['theta_deg']);
    await load(page, d);
    await expect(row(page, 'theta_deg').locator('.chip.weak')).toHaveText('weakly determined');
    await expect(row(page, 'omega_p_deg').locator('.chip.weak')).toHaveCount(0);
    await expect(card(page).locator('.verdict')).toContainText(/θ is weakly determined \(σ [\d.]+° > 0\.05°\): over the drive the pitch varies by only [\d.]+°/);
    await expect(card(page)).toContainText('θ: the project’s value is kept (weakly determined).');
    await card(page).getByRole('button', { name: 'Use the estimated calibration', exact: true }).click();
    await tab(page, 'Project');
    await expect(page.getByLabel('θ (deg)', { exact: true })).toHaveValue('0.1');
    const omegaP = Number(await page.getByLabel('ω_p (deg)', { exact: true }).inputValue());
    expect(Math.abs(omegaP - check.written.omega_p_deg)).toBeLessThan(1e-12);
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
});

test('Cancel stops a check in the worker; the next check runs', async ({ page }) => {
  test.skip(!HAS_PIPELINE, NO_PIPELINE_REASON);
  test.skip(!existsSync(CLI), `no native CLI at ${CLI} (cargo build --release --bin shieldpose)`);
  test.setTimeout(240_000);
  const dir = mkdtempSync(join(tmpdir(), 'sp-cal-cancel-'));
  try {
    // a longer drive at 10 Hz: reading it takes long enough to be cancelled
    const d = join(dir, 'long');
    execFileSync(CLI, ['simulate', '--out', d, '--cycles', '3000', '--prisms', '5', '--no-axis', '--seed', '3'], { stdio: 'pipe' });
    await page.goto('./');
    await ready(page);
    await page.getByRole('button', { name: 'New project', exact: true }).click();
    await tab(page, 'Project');
    await page.getByLabel('Project file', { exact: true }).setInputFiles(join(d, 'project.json'));
    await expect(page.getByRole('tabpanel', { name: 'Project' }).getByText(/^Imported /)).toBeVisible();
    await tab(page, 'Logs');
    await page.getByLabel('Total station log', { exact: true }).setInputFiles(join(d, 'ts.csv'));
    await page.getByLabel('Inclinometer log', { exact: true }).setInputFiles(join(d, 'incl.csv'));
    await page.getByRole('button', { name: 'Check the calibration', exact: true }).click();
    await expect(card(page).getByRole('progressbar', { name: 'Progress of the calibration check' })).toBeVisible();
    await expect(card(page).getByRole('button', { name: 'Check the calibration', exact: true })).toBeDisabled();
    await card(page).getByRole('button', { name: 'Cancel the check', exact: true }).click();
    await expect(page.getByRole('status')).toHaveText('Calibration check cancelled.');
    await expect(card(page).locator('.cal-params')).toHaveCount(0);
    // the worker was re-created: the next check runs to its end
    await card(page).getByRole('button', { name: 'Check the calibration', exact: true }).click();
    await expect(page.getByRole('status')).toContainText(/Calibration checked: \d+ cycles used/, { timeout: 180_000 });
    await expect(card(page).locator('.cal-params tbody tr')).toHaveCount(3);
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
});
