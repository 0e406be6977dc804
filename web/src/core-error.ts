// Failures as data. The wasm core throws a JS Error whose `message` is its English text and
// which carries the typed message as `code` and `params` (crate/src/wasm/error.rs); the app
// renders that in its language with the core's catalogue (i18n.ts `failureText`), never by
// reading the English. postMessage keeps only an Error's message, so across the worker a failure
// travels as plain data (`wire`) and becomes an Error again on the main thread (`fromWire`).
import type { CoreMessage, ParamValue } from './core';

/** Why something failed: the core's typed message (`code`, `params`), and its text. A failure
 * that does not come from the core (a browser or app exception) has only its text. */
export interface Failure {
  text: string;
  code?: string;
  params?: Record<string, ParamValue>;
}

/** The failure of a thrown value: typed when it carries the core's `code`. */
export function failureOf(e: unknown): Failure {
  if (e !== null && typeof e === 'object') {
    const x = e as { message?: unknown; text?: unknown; code?: unknown; params?: unknown };
    const text = typeof x.message === 'string' ? x.message : typeof x.text === 'string' ? x.text : String(e);
    if (typeof x.code === 'string' && x.code) {
      const params = x.params !== null && typeof x.params === 'object' ? (x.params as Record<string, ParamValue>) : {};
      return { text, code: x.code, params };
    }
    return { text };
  }
  return { text: String(e) };
}

/** The typed message of a failure, or null when it has only text. */
export function messageOf(f: Failure): CoreMessage | null {
  return f.code ? { code: f.code, params: f.params ?? {} } : null;
}

/** An Error with the core's typed message (a failure re-thrown on the main thread). */
export class CoreError extends Error {
  code?: string;
  params?: Record<string, ParamValue>;
  constructor(f: Failure) {
    super(f.text);
    this.name = 'CoreError';
    if (f.code) {
      this.code = f.code;
      this.params = f.params ?? {};
    }
  }
}

/** A failure as the worker posts it: the text as `message` (what the protocol always had) and
 * the typed message when there is one. */
export interface WireError {
  message: string;
  code?: string;
  params?: Record<string, ParamValue>;
}

export function wire(e: unknown): WireError {
  const f = failureOf(e);
  return f.code ? { message: f.text, code: f.code, params: f.params } : { message: f.text };
}

/** The Error of a posted failure (`fallback`: the text when the worker sent none). */
export function fromWire(m: { message?: string; code?: string; params?: Record<string, ParamValue> }, fallback = ''): CoreError {
  return new CoreError({ text: m.message ?? fallback, ...(m.code ? { code: m.code, params: m.params ?? {} } : {}) });
}
