// The plots (plots.ts with uPlot: ≈ 21 KB gzip, the largest part of the app's JS) are a chunk of
// their own, not part of the first page load: the plot card is below the guidance and the cycle
// table, so view-results.ts loads the chunk when the card comes near the viewport (or before
// printing) and draws then. The calls that other views make before it is there are kept here:
// the selected cycle is passed at drawing, the steering curve is handed over on load.
// Precached by the service worker, inlined in the single-file build (docs/performance.md
// "Round 2 session 4: the first load").
import type { SteerCurve } from './steering';

type Plots = typeof import('./plots');
let mod: Plots | null = null;
let loading: Promise<Plots> | null = null;
let steer: SteerCurve | null = null;

/** The plots' module once loaded, else null. */
export function plotsModule(): Plots | null {
  return mod;
}

/** Loads the plots' chunk (once; a failed load is tried again on the next call). */
export function loadPlots(): Promise<Plots> {
  loading ??= import('./plots').then((m) => {
    mod = m;
    m.setSteerCurve(steer);
    return m;
  }, (e: unknown) => {
    loading = null;
    throw e;
  });
  return loading;
}

/** the chunk fetched ahead (at idle once results are shown), not yet in use */
let fetched: Plots | null = null;

/** Fetches the chunk without drawing anything, so that the browser's own print (Ctrl+P, which
 * cannot wait for a fetch) can draw the plots at once in `beforeprint` (view-results.ts). */
export function prefetchPlots() {
  if (mod || fetched) return;
  import('./plots').then((m) => { fetched = m; }, () => { /* loaded on need instead */ });
}

/** The plots' module at once if it is there (loaded, or fetched ahead), else null. */
export function plotsNow(): Plots | null {
  if (!mod && fetched) {
    mod = fetched;
    mod.setSteerCurve(steer);
    loading ??= Promise.resolve(mod);
  }
  return mod;
}

/** plots.ts `setSelected` (nothing is drawn before the chunk is there). */
export function setSelected(t: number | null, cycle: string | null) {
  mod?.setSelected(t, cycle);
}

/** plots.ts `destroyPlots`. */
export function destroyPlots() {
  mod?.destroyPlots();
}

/** plots.ts `setSteerCurve`, remembered until the chunk is there. */
export function setSteerCurve(c: SteerCurve | null) {
  steer = c;
  mod?.setSteerCurve(c);
}
