// Page checks shared by the field specs: Latin text in the Chinese UI, layout overflow, axe-core.
import { createRequire } from 'node:module';
import { expect, type Page } from '@playwright/test';

const require = createRequire(import.meta.url);
/** axe-core from web/node_modules (npm registry; injected as a script, nothing downloaded at test time) */
export const AXE_PATH: string = require.resolve('axe-core/axe.min.js');

/** Text of the UI (visible text nodes, aria-label, title, alt) that contains Latin letters
 * after removing what is allowed: numbers, units, symbols of the method (k0, k1, w, X/Y/Z …),
 * format names and data (elements marked translate="no": file names, column names, prism names). */
export async function latinInZh(page: Page, data: string[] = []): Promise<string[]> {
  // `data`: text the test put into its input files (column names of a log): data inside a message
  return page.evaluate((data) => {
    const ALLOWED = [
      'chainage,x,y,z', 'ShieldPose', 'LandXML', 'JSON', 'CSV', 'XML', 'UTF-8', 'UTC', 'English', 'Huber', 'KiB', 'MB',
      'ppm', 'mm', 'k0', 'k1', 'σ0', 'ω_p', 'ω_s', 'γ0', 'ΔX', 'ΔY', 'ΔZ',
    ];
    const SINGLE = new Set(['m', 's', 'w', 'X', 'Y', 'Z', 'x', 'y', 'z', 'L', 'M', 'T']);
    const clean = (s: string) => {
      let r = s;
      for (const a of [...ALLOWED, ...data]) r = r.split(a).join(' ');
      // file names (data inside a core message: "incl.csv:1：…") and XML element names (the
      // LandXML format's words, like the format's own name: "<Profile>")
      r = r.replace(/[\w.\-]+\.(?:csv|xml|json|txt)\b/gi, ' ').replace(/<\/?[A-Za-z]+>/g, ' ');
      // numbers (also 1e-5, 2025-09-16T07:45:18Z-like stamps are data in quotes or file names)
      r = r.replace(/\d{4}-\d\d-\d\d[T ]\d\d:\d\d(?::\d\d(?:\.\d+)?)?(?:Z|[+-]\d\d:?\d\d)?/g, ' ');
      r = r.replace(/'[^']*'/g, ' ').replace(/"[^"]*"/g, ' ').replace(/\bP\d+\b/g, ' ');
      r = r.replace(/[+\-−]?\d+(?:[.,]\d+)?(?:e[+-]?\d+)?/gi, ' ');
      return r.split(/[^A-Za-z]+/).filter((w) => w && !SINGLE.has(w));
    };
    const out: string[] = [];
    const skip = (el: Element | null) => !el || !!el.closest('[translate="no"], [hidden], script, style, noscript');
    const visible = (el: Element) => {
      const cs = getComputedStyle(el);
      if (cs.display === 'none' || cs.visibility === 'hidden') return false;
      const r = el.getBoundingClientRect();
      return r.width > 0 || r.height > 0 || el.closest('.sr-only') !== null;
    };
    const w = document.createTreeWalker(document.body, NodeFilter.SHOW_TEXT);
    for (let n = w.nextNode(); n; n = w.nextNode()) {
      const el = n.parentElement;
      if (skip(el) || !visible(el!)) continue;
      const words = clean(n.textContent ?? '');
      if (words.length) out.push(`${el!.tagName.toLowerCase()}.${el!.className}: "${(n.textContent ?? '').trim().slice(0, 80)}" → ${words.join(' ')}`);
    }
    for (const el of document.querySelectorAll('[aria-label], [title], img[alt]')) {
      if (skip(el)) continue;
      for (const a of ['aria-label', 'title', 'alt']) {
        const v = el.getAttribute(a);
        if (!v) continue;
        const words = clean(v);
        if (words.length) out.push(`${el.tagName.toLowerCase()}[${a}]: "${v.slice(0, 80)}" → ${words.join(' ')}`);
      }
    }
    document.title && clean(document.title).length && out.push(`title: ${document.title}`);
    return out;
  }, data);
}

/** No sideways scrolling of the page, and every attitude readout's text fully visible. */
export async function layoutProblems(page: Page): Promise<string[]> {
  return page.evaluate(() => {
    const out: string[] = [];
    const W = window.innerWidth;
    if (document.documentElement.scrollWidth > W) out.push(`page scrollWidth ${document.documentElement.scrollWidth} > innerWidth ${W}`);
    for (const el of document.querySelectorAll<HTMLElement>('.att-v, .att-k, .alarm-badge, .guide-head h2')) {
      if (el.closest('[hidden]')) continue;
      const r = el.getBoundingClientRect();
      if (r.width === 0) continue;
      if (el.scrollWidth > el.clientWidth + 1) out.push(`${el.className} "${el.textContent}" clipped: scrollWidth ${el.scrollWidth} > ${el.clientWidth}`);
      const p = el.parentElement!.getBoundingClientRect();
      if (r.right > p.right + 1 || r.left < p.left - 1) out.push(`${el.className} "${el.textContent}" overflows its box (${r.left.toFixed(0)}–${r.right.toFixed(0)} vs ${p.left.toFixed(0)}–${p.right.toFixed(0)})`);
      if (r.right > W + 0.5 || r.left < -0.5) out.push(`${el.className} "${el.textContent}" outside the viewport`);
    }
    return out;
  });
}

/** axe-core on the page: the serious and critical violations (id: target …). */
export async function axeSerious(page: Page): Promise<string[]> {
  if (!(await page.evaluate(() => 'axe' in window))) await page.addScriptTag({ path: AXE_PATH });
  const res = await page.evaluate(async () => {
    // @ts-expect-error injected
    const r = await window.axe.run(document, { resultTypes: ['violations'] });
    return (r.violations as { id: string; impact: string; nodes: { target: string[]; failureSummary: string }[] }[])
      .filter((v) => v.impact === 'serious' || v.impact === 'critical')
      .map((v) => `${v.id} (${v.impact}): ${v.nodes.slice(0, 4).map((n) => n.target.join(' ')).join(' | ')} — ${v.nodes[0]?.failureSummary?.split('\n').slice(0, 2).join(' ')}`);
  });
  return res;
}

export async function noLayoutProblems(page: Page, what: string) {
  expect(await layoutProblems(page), what).toEqual([]);
}
