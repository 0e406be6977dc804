// The embedded paper example (shared/drives/paper_example). The web build fetches it from
// static/example/ (precached by the service worker); the single-file build inlines it. Its design
// axis (static/example/axis.xml, LandXML) is fetched (web) or inlined (single file) when the file
// exists at build time; without it the example runs without an axis. The files are named `paper-example-…`
// (state.ts EXAMPLE_NAMES): the user sees they are the example's, and the app recognises them.
// The axis read into the hot module's bytes (static/example/axis.spax, design_axis::encoding;
// checked against axis.xml by crate/tests/axis_encoding.rs) comes along, so that the first
// start solves the example without loading the cold module (cold.ts).
import { EXAMPLE_NAMES } from './state';
import { rememberAxisGeometry } from './cold';

export interface Example { project: string; ts: File; incl: File; axis: File | null }

/** the example axis as the hot module's bytes, when the build has it */
const GEOMETRY_URL = Object.values(import.meta.glob<string>('../../static/example/axis.spax', { query: '?url', import: 'default', eager: true }))[0];

async function withGeometry(ex: Example): Promise<Example> {
  if (!ex.axis || !GEOMETRY_URL) return ex;
  try {
    const g = GEOMETRY_URL.startsWith('data:')
      ? Uint8Array.from(atob(GEOMETRY_URL.slice(GEOMETRY_URL.indexOf(',') + 1)), (c) => c.charCodeAt(0))
      : new Uint8Array(await (await fetch(GEOMETRY_URL)).arrayBuffer());
    rememberAxisGeometry(ex.axis, ex.project, g);
  } catch {
    /* the cold module reads the axis instead */
  }
  return ex;
}

/** is there an example axis at build time (the web build fetches it, the single file inlines it) */
const HAS_AXIS = Object.keys(import.meta.glob('../../static/example/axis.xml')).length > 0;

/** The example's design axis, or null when this build has none. */
export function exampleAxis(text: string | undefined): File | null {
  return typeof text === 'string' && text.trim() ? new File([text], EXAMPLE_NAMES.axis, { type: 'application/xml' }) : null;
}

export async function loadExample(): Promise<Example> {
  if (import.meta.env.MODE === 'singlefile') {
    const m = await import('./example-inline');
    return withGeometry({ project: m.project, ts: new File([m.ts], EXAMPLE_NAMES.ts, { type: 'text/csv' }), incl: new File([m.incl], EXAMPLE_NAMES.incl, { type: 'text/csv' }), axis: exampleAxis(m.axis) });
  }
  const get = async (name: string) => {
    const r = await fetch(`./example/${name}`);
    if (!r.ok) throw new Error(`example/${name}: HTTP ${r.status}`);
    return r.blob();
  };
  const [p, ts, incl, axis] = await Promise.all([get('project.json'), get('ts.csv'), get('incl.csv'), HAS_AXIS ? get('axis.xml') : null]);
  return withGeometry({ project: await p.text(), ts: new File([ts], EXAMPLE_NAMES.ts, { type: 'text/csv' }), incl: new File([incl], EXAMPLE_NAMES.incl, { type: 'text/csv' }), axis: axis ? exampleAxis(await axis.text()) : null });
}
