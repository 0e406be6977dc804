// The project form's view against the real core (web/pkg, `make wasm`): defaults, checks and the
// derived frame all come from crate/src/pipeline/project_form.rs; the expected values here are
// formats.md's defaults, the paper's numbers and first-principles geometry.
import { describe, it, expect, beforeAll } from 'vitest';
import { readFileSync } from 'node:fs';
import init, * as wasm from '../pkg/shieldpose.js';
import { setCore } from '../src/core';
import { coreMessage, loadLang } from '../src/i18n';
import { PAPER } from './shared';
import { parseProject, serializeProject, validateProject, deriveFrame, emptyProject, defaults, fieldOf, ProjectFileError, type Project } from '../src/project';

const text = readFileSync(`${PAPER}project.json`, 'utf8');

beforeAll(async () => {
  await init({ module_or_path: readFileSync(new URL('../pkg/shieldpose_bg.wasm', import.meta.url)) });
  setCore(wasm);
});

const codes = (p: Project) => validateProject(p).map((i) => `${i.field}:${i.msg.code}`);

describe('project file', () => {
  it('reads the paper example, and what it writes reads back the same', () => {
    const p = parseProject(text);
    expect(p.calibration.prisms.map((x) => x.name)).toEqual(['P1', 'P2', 'P3']);
    const orig = JSON.parse(text);
    expect(p.calibration).toEqual(orig.calibration);
    expect(parseProject(serializeProject(p))).toEqual(p);
  });
  it('fills the formats.md defaults of a minimal file', () => {
    const p = parseProject(JSON.stringify({ calibration: JSON.parse(text).calibration }));
    expect(p.inclinometer).toEqual({ k0: 1.5, k1: 3, start: 'median', covariance: 'm-sandwich', min_samples: 5 });
    expect(p.cycles).toEqual({ max_gap_s: 120, margin_s: 0 });
    expect(p.outliers).toEqual({ alpha: 0.001, exclude: true });
    expect(p.model).toBe(2);
    const d = defaults();
    expect([d.tolerance_mm, d.sigma_mm]).toEqual([50, 1]);
    expect(d.paper_inclinometer).toMatchObject({ start: 'mean', covariance: 'paper', k0: 1.5, k1: 3 });
  });
  it('refuses what the core refuses: an unknown key, not JSON', () => {
    expect(() => parseProject(JSON.stringify({ ...JSON.parse(text), oultiers: {} }))).toThrow(/unknown field `oultiers`/);
    try {
      parseProject('{');
      expect.unreachable();
    } catch (e) {
      expect(e).toBeInstanceOf(ProjectFileError);
      expect((e as ProjectFileError).problem.code).toBe('project.syntax');
    }
  });
});

describe('validation (the core checks, at the form fields)', () => {
  it('accepts the paper example', () => {
    expect(validateProject(parseProject(text))).toEqual([]);
  });
  it('maps key paths to field ids', () => {
    expect(fieldOf('calibration.prisms[1].xyz_m[0]')).toBe('calibration.prisms.1.xyz_m.0');
  });
  it('locates every problem by field', () => {
    const p: Project = parseProject(text);
    p.calibration.tail_m[1] = NaN;
    p.calibration.prisms[2].name = 'P1';
    p.inclinometer.k1 = 1;
    p.outliers.alpha = 1.5;
    (p.total_station as { sigma_mm: number }).sigma_mm = 0;
    expect(codes(p)).toEqual(expect.arrayContaining([
      'calibration.tail_m.1:project.not-finite',
      'calibration.prisms.2.name:project.duplicate-name',
      'inclinometer.k1:project.k0-not-below-k1',
      'outliers.alpha:project.out-of-range',
      'total_station.sigma_mm:project.out-of-range',
    ]));
    expect(codes(p)).toHaveLength(5);
  });
  it('flags the 15 empty coordinates of a new project, then too few prisms', () => {
    const p = emptyProject();
    const c = codes(p);
    expect(c).toHaveLength(15);
    expect(c.every((x) => x.endsWith(':project.not-finite'))).toBe(true);
    p.calibration.prisms = [p.calibration.prisms[0]];
    expect(codes(p)).toContain('calibration.prisms:project.too-few-prisms');
  });
  it('checks the polar precision fields', () => {
    const p = parseProject(text);
    p.total_station = { station_m: [1, 2, NaN], sigma_hz_arcsec: 1, sigma_v_arcsec: -1, sigma_d_mm: 1, sigma_d_ppm: 1.5 };
    expect(validateProject(p).map((i) => i.field)).toEqual(['total_station.station_m.2', 'total_station.sigma_v_arcsec']);
  });
  it('has one rule with the core: |theta| < 90 and a vertical axis within 1e-9 are refused', () => {
    // The app once allowed |theta| <= 180 and an axis 1e-10 off the vertical (threshold 1e-12).
    const p = parseProject(text);
    p.calibration.theta_deg = 120;
    expect(codes(p)).toEqual(['calibration.theta_deg:project.out-of-range']);
    const q = parseProject(text);
    const t = q.calibration.tail_m;
    q.calibration.head_m = [t[0] + 1e-10, t[1], t[2] + 7];
    expect(codes(q)).toEqual(['calibration.head_m:project.vertical-shield']);
    expect(deriveFrame(q)).toBeNull();
  });
  it('speaks the UI language through the core catalogue', async () => {
    // the hot module's Chinese texts come with the Chinese chunk, as in the app
    await loadLang('zh');
    const p = parseProject(text);
    p.outliers.alpha = 1.5;
    const [i] = validateProject(p);
    expect(coreMessage(i.msg, 'en')).toBe('must be between 0 and 1 (exclusive) (got 1.5)');
    expect(coreMessage(i.msg, 'zh')).toBe('必须介于 0 与 1 之间（不含端点）（实际为 1.5）');
  });
});

describe('derived shield frame', () => {
  it('gives the paper numbers: L = 6.88006 m, beta = 0.058295°, gamma0 = 90.2249°', () => {
    const d = deriveFrame(parseProject(text))!;
    expect(d.length_m).toBeCloseTo(6.88006, 5);
    expect(d.pitch_deg).toBeCloseTo(0.058295, 6);
    expect(d.azimuth_deg).toBeCloseTo(90.2249, 4);
    expect(d.warnings).toEqual([]);
    // the prisms sit above the axis
    for (const p of d.prisms) expect(p.shield_m[2]).toBeGreaterThan(2);
  });
  it('warns about nearly collinear prisms and a short baseline', () => {
    const p = parseProject(text);
    p.calibration.prisms = [
      { name: 'A', xyz_m: [28176.0, 23358.0, -6.1] },
      { name: 'B', xyz_m: [28176.2, 23358.2, -6.1] },
      { name: 'C', xyz_m: [28176.4, 23358.4, -6.1001] },
    ];
    const w = deriveFrame(p)!.warnings.map((x) => x.code);
    expect(w).toEqual(['calibration.collinear', 'calibration.short-baseline']);
    // largest spacing A–C: 0.4·√2 m
    const b = deriveFrame(p)!.warnings[1].params!.baseline as number;
    expect(b).toBeCloseTo(0.4 * Math.SQRT2, 3);
  });
  it('is null while coordinates are missing', () => {
    expect(deriveFrame(emptyProject())).toBeNull();
  });
});

describe('format 1.1 keys the form does not edit', () => {
  it('are kept through parse and serialize', () => {
    const text = JSON.stringify({
      calibration: {
        tail_m: [0, 0, 0], head_m: [0, 6, 0], omega_p_deg: 0.1, omega_s_deg: 0.1, theta_deg: 0.1,
        prisms: [{ name: 'P1', xyz_m: [1, 2, 3] }, { name: 'P2', xyz_m: [2, 3, 4] }],
      },
      import: { total_station: { columns: { x: 'Northing', y: 'Easting', z: 'Elevation' }, length_unit: 'ft' } },
      cycles: { order: ['P2', 'P1'], split: 'order' },
      inclinometer: { range_deg: 10 },
      design_axis: { tolerance_mm: 40, linear_unit: 'usft' },
      steering: { ring_length_m: 1.2 },
    });
    const back = JSON.parse(serializeProject(parseProject(text)));
    expect(back.import.total_station.length_unit).toBe('ft');
    expect(back.cycles).toEqual({ max_gap_s: 120, margin_s: 0, order: ['P2', 'P1'], split: 'order' });
    expect(back.inclinometer.range_deg).toBe(10);
    expect(back.inclinometer.k0).toBe(1.5);
    expect(back.design_axis).toEqual({ tolerance_mm: 40, linear_unit: 'usft' });
    expect(back.steering).toEqual({ ring_length_m: 1.2 });
  });
});
