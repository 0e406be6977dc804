import { describe, it, expect } from 'vitest';
import { readFileSync } from 'node:fs';
import { PAPER } from './shared';
import { parseProject, serializeProject, validateProject, deriveFrame, emptyProject, type Project } from '../src/project';

const text = readFileSync(`${PAPER}project.json`, 'utf8');

describe('project file', () => {
  it('reads the paper example and writes it back equivalently', () => {
    const p = parseProject(text);
    expect(p.calibration.prisms.map((x) => x.name)).toEqual(['P1', 'P2', 'P3']);
    expect(JSON.parse(serializeProject(p))).toEqual(JSON.parse(text));
  });
  it('fills defaults of a minimal file', () => {
    const p = parseProject(JSON.stringify({ calibration: JSON.parse(text).calibration }));
    expect(p.inclinometer).toEqual({ k0: 1.5, k1: 3, start: 'median', covariance: 'm-sandwich', min_samples: 5 });
    expect(p.cycles).toEqual({ max_gap_s: 120, margin_s: 0 });
    expect(p.total_station).toEqual({ sigma_mm: 1 });
    expect(p.model).toBe(2);
  });
  it('leaves key checks to the core (one implementation) but refuses non-JSON', () => {
    // A typo'd key is kept and reported by the core's project check when the run starts.
    const p = parseProject(JSON.stringify({ ...JSON.parse(text), oultiers: {} })) as unknown as Record<string, unknown>;
    expect(p.oultiers).toEqual({});
    expect(() => parseProject('{')).toThrow(/not valid JSON/);
  });
});

describe('validation', () => {
  it('accepts the paper example', () => {
    expect(validateProject(parseProject(text))).toEqual([]);
  });
  it('locates every problem by field', () => {
    const p: Project = parseProject(text);
    p.calibration.tail_m[1] = NaN;
    p.calibration.prisms[2].name = 'P1';
    p.inclinometer.k1 = 1;
    p.inclinometer.min_samples = 2.5;
    p.outliers.alpha = 1.5;
    (p.total_station as { sigma_mm: number }).sigma_mm = 0;
    const fields = validateProject(p).map((i) => `${i.field}:${i.key}`);
    expect(fields).toEqual(expect.arrayContaining([
      'calibration.tail_m.1:v.number',
      'calibration.prisms.2.name:v.dupName',
      'inclinometer.k1:v.k1',
      'inclinometer.min_samples:v.integer1',
      'outliers.alpha:v.alpha',
      'total_station.sigma_mm:v.positive',
    ]));
  });
  it('flags an empty form and too few prisms', () => {
    const p = emptyProject();
    expect(validateProject(p).length).toBeGreaterThan(0);
    p.calibration.prisms = [p.calibration.prisms[0]];
    expect(validateProject(p).some((i) => i.key === 'v.twoPrisms')).toBe(true);
  });
  it('checks the polar precision fields', () => {
    const p = parseProject(text);
    p.total_station = { station_m: [1, 2, NaN], sigma_hz_arcsec: 1, sigma_v_arcsec: -1, sigma_d_mm: 1, sigma_d_ppm: 1.5 };
    expect(validateProject(p).map((i) => i.field)).toEqual(['total_station.station_m.2', 'total_station.sigma_v_arcsec']);
  });
});

describe('derived shield frame', () => {
  it('gives the paper numbers: L = 6.88006 m, beta = 0.058295°, gamma0 = 90.2249°', () => {
    const d = deriveFrame(parseProject(text))!;
    expect(d.length_m).toBeCloseTo(6.88006, 5);
    expect(d.pitch_deg).toBeCloseTo(0.058295, 6);
    expect(d.azimuth_deg).toBeCloseTo(90.2249, 4);
    expect(d.warnings).toEqual([]);
    // the head is (L, 0, 0) in shield coordinates by construction; prisms sit above the axis
    for (const p of d.prisms) expect(p.shield_m[2]).toBeGreaterThan(2);
  });
  it('warns about nearly collinear prisms and a short baseline', () => {
    const p = parseProject(text);
    p.calibration.prisms = [
      { name: 'A', xyz_m: [28176.0, 23358.0, -6.1] },
      { name: 'B', xyz_m: [28176.2, 23358.2, -6.1] },
      { name: 'C', xyz_m: [28176.4, 23358.4, -6.1001] },
    ];
    const keys = deriveFrame(p)!.warnings.map((w) => w.key);
    expect(keys).toContain('w.collinear');
    expect(keys).toContain('w.shortBaseline');
  });
  it('is null while coordinates are missing', () => {
    expect(deriveFrame(emptyProject())).toBeNull();
  });
});

describe('format 1.1 keys the form does not edit', () => {
  it('are kept through parse and serialize (the core checks them)', () => {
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
