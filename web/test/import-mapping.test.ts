import { describe, it, expect } from 'vitest';
import { readFileSync } from 'node:fs';
import { fromMapping, toMapping } from '../src/import-mapping';

const PRESETS = JSON.parse(readFileSync(new URL('../../crate/src/pipeline/presets.json', import.meta.url), 'utf8')) as { id: string; log: string; mapping: Record<string, unknown> }[];

describe('the picked values as the import mapping object', () => {
  it('names columns by header name, or by 1-based number without a header; a date and a time column are joined', () => {
    const c = fromMapping({});
    c.roles = ['point', 'time', 'time', 'y', 'x', 'z', ''];
    c.timeFormat = '%d.%m.%Y %H:%M:%S%.f';
    c.zone = '+01:00';
    c.length = 'mm';
    const names = ['Pt ID', 'Date', 'Time', 'E', 'N', 'H', 'Code'];
    expect(toMapping('ts', c, names)).toEqual({
      columns: { point: 'Pt ID', time: ['Date', 'Time'], y: 'E', x: 'N', z: 'H' },
      length_unit: 'mm',
      time: { format: '%d.%m.%Y %H:%M:%S%.f', zone: '+01:00' },
    });
    c.header = false;
    c.delimiter = ';';
    expect(toMapping('ts', c, [null, null, null, null, null, null, null]).columns).toEqual({ point: 1, time: [2, 3], y: 4, x: 5, z: 6 });
  });

  it('gives back every preset of the core as it was (picked roles as the core resolved them)', () => {
    const roleOf: Record<string, (r: string[]) => void> = {
      ulyxes: (r) => r.push('point', 'y', 'x', 'z', 'time'),
      'leica-1200-polar': (r) => r.push('point', 'hz', 'v', 'sd', '', '', 'time'),
      'nivel220-datalogger': (r) => r.push('time', 'time', 'time', 'pitch', 'roll', ''),
      nivel: () => {},
      default: () => {},
      'default-incl': () => {},
    };
    for (const p of PRESETS) {
      const c = fromMapping(p.mapping);
      roleOf[p.id](c.roles);
      const names = c.roles.map(() => null);
      expect(toMapping(p.log === 'total_station' ? 'ts' : 'incl', c, names), p.id).toEqual(p.mapping);
    }
  });

  it('an inclinometer mapping has no length unit; signs and swap are kept as given', () => {
    const c = fromMapping({ pitch_sign: -1, swap_axes: true, angle_unit: 'mrad' });
    c.roles = ['time', 'pitch', 'roll'];
    c.length = 'mm';
    expect(toMapping('incl', c, ['t', 'X', 'Y'])).toEqual({ columns: { time: 't', pitch: 'X', roll: 'Y' }, angle_unit: 'mrad', pitch_sign: -1, swap_axes: true });
  });
});

describe("the inclinometer's sensor keys", () => {
  it('picked signs, swap and node go into the mapping; unset ones stay out', () => {
    const c = fromMapping({});
    expect([c.pitchSign, c.rollSign, c.swapAxes, c.node]).toEqual([null, null, null, '']);
    expect(toMapping('incl', c, [])).toEqual({});
    c.swapAxes = true;
    c.rollSign = -1;
    expect(toMapping('incl', c, [])).toEqual({ swap_axes: true, roll_sign: -1 });
    // picked back to +1 / no swap: stored as picked
    c.rollSign = 1;
    c.swapAxes = false;
    c.pitchSign = -1;
    expect(toMapping('incl', c, [])).toEqual({ swap_axes: false, roll_sign: 1, pitch_sign: -1 });
    // never on the total-station log (an inclinometer option there is a core error)
    expect(toMapping('ts', c, [])).toEqual({});
  });
  it('reads them back from a stored mapping; values the pickers cannot show are kept as given', () => {
    const m = { format: 'nivel', node: 'C1N2', pitch_sign: -1, roll_sign: 1, swap_axes: true };
    const c = fromMapping(m);
    expect([c.pitchSign, c.rollSign, c.swapAxes, c.node]).toEqual([-1, 1, true, 'C1N2']);
    expect(toMapping('incl', c, [])).toEqual(m);
    const odd = fromMapping({ pitch_sign: 2, swap_axes: 'yes' });
    expect([odd.pitchSign, odd.swapAxes]).toEqual([null, null]);
    expect(toMapping('incl', odd, [])).toEqual({ pitch_sign: 2, swap_axes: 'yes' });
  });
});
