// The embedded paper example (shared/drives/paper_example). The web build fetches it from
// static/example/ (precached by the service worker); the single-file build inlines it.
export interface Example { project: string; ts: File; incl: File }

export async function loadExample(): Promise<Example> {
  if (import.meta.env.MODE === 'singlefile') {
    const m = await import('./example-inline');
    return { project: m.project, ts: new File([m.ts], 'ts.csv', { type: 'text/csv' }), incl: new File([m.incl], 'incl.csv', { type: 'text/csv' }) };
  }
  const get = async (name: string) => {
    const r = await fetch(`./example/${name}`);
    if (!r.ok) throw new Error(`example/${name}: HTTP ${r.status}`);
    return r.blob();
  };
  const [p, ts, incl] = await Promise.all([get('project.json'), get('ts.csv'), get('incl.csv')]);
  return { project: await p.text(), ts: new File([ts], 'ts.csv', { type: 'text/csv' }), incl: new File([incl], 'incl.csv', { type: 'text/csv' }) };
}
