// The report JSON's shape is the core's; if a cycle there carries inclinometer samples
// (pitch/roll pairs, optionally with weights), they are shown as a point cloud.
export interface SamplePoint { x: number; y: number; bad: boolean }

let cacheText = '';
let cacheJson: unknown = null;

function parse(text: string): unknown {
  if (text !== cacheText) {
    cacheText = text;
    try { cacheJson = JSON.parse(text); } catch { cacheJson = null; }
  }
  return cacheJson;
}

function cyclesOf(j: any): any[] {
  if (!j || typeof j !== 'object') return [];
  for (const k of ['cycles', 'results']) if (Array.isArray(j[k])) return j[k];
  return [];
}

function toPoints(v: unknown): SamplePoint[] | null {
  if (!Array.isArray(v) || v.length === 0) return null;
  const out: SamplePoint[] = [];
  for (const s of v) {
    if (Array.isArray(s) && s.length >= 2 && s.every((x) => typeof x === 'number')) {
      // [pitch, roll] or [time, pitch, roll]
      out.push(s.length >= 3 ? { x: s[1], y: s[2], bad: false } : { x: s[0], y: s[1], bad: false });
    } else if (s && typeof s === 'object') {
      const o = s as Record<string, unknown>;
      const x = (o.pitch ?? o.pitch_deg ?? o.omega_p ?? o.omega_p_deg) as number;
      const y = (o.roll ?? o.roll_deg ?? o.omega_s ?? o.omega_s_deg) as number;
      if (typeof x !== 'number' || typeof y !== 'number') return null;
      const w = (o.weight ?? o.w) as number | undefined;
      out.push({ x, y, bad: w === 0 || o.rejected === true });
    } else return null;
  }
  return out;
}

export function findSamples(jsonText: string, cycle: string): SamplePoint[] | null {
  const c = cyclesOf(parse(jsonText)).find((x) => x && String(x.cycle ?? x.id) === cycle);
  if (!c) return null;
  for (const k of Object.keys(c)) {
    if (/sample/i.test(k)) {
      const pts = toPoints(c[k]);
      if (pts) return pts;
    }
    if (c[k] && typeof c[k] === 'object' && !Array.isArray(c[k])) {
      for (const k2 of Object.keys(c[k])) if (/sample/i.test(k2)) {
        const pts = toPoints(c[k][k2]);
        if (pts) return pts;
      }
    }
  }
  return null;
}
