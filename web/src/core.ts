// The wasm core on the main thread, for the calls that must answer while the user types (the
// project check, the message texts). The runs stay in the worker (engine.ts); both use the same
// wasm bytes.
import type * as Wasm from '../pkg/shieldpose.js';

export type CoreModule = typeof Wasm;

/** A parameter of a core message: data (a number or a text) or a nested message. */
export type ParamValue = number | string | CoreMessage | object;

/** A typed core message, `{code, params}` as the core serialises it (crate/src/messages; a
 * rejected row's `code` and `params` in the JSON export). */
export interface CoreMessage { code: string; params?: Record<string, ParamValue> }

let mod: CoreModule | null = null;
let loading: Promise<CoreModule> | null = null;

/** Loads and initialises the core once (the bytes come from `bytes()`). */
export function loadCore(bytes: () => Promise<ArrayBuffer>): Promise<CoreModule> {
  if (mod) return Promise.resolve(mod);
  loading ??= (async () => {
    const m = await import('../pkg/shieldpose.js');
    await m.default({ module_or_path: await bytes() });
    mod = m;
    return m;
  })();
  return loading;
}

/** A core initialised elsewhere (tests). */
export function setCore(m: CoreModule) {
  mod = m;
}

/** The loaded core; the app loads it before its first render. */
export function core(): CoreModule {
  if (!mod) throw new Error('the core is not loaded');
  return mod;
}

export function coreLoaded(): boolean {
  return mod !== null;
}
