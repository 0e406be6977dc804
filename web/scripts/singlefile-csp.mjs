// After the single-file build: hash its inline script(s) and style(s) into a strict CSP and
// write dist/shieldpose-offline.html.
import { readFileSync, writeFileSync, rmSync } from 'node:fs';
import { dirname } from 'node:path';
import { createHash } from 'node:crypto';

const [src, dst] = process.argv.slice(2);
let html = readFileSync(src, 'utf8');
const hashes = (tag) => {
  const re = new RegExp(`<${tag}(?![^>]*\\bsrc=)[^>]*>([\\s\\S]*?)</${tag}>`, 'g');
  const out = [];
  for (const m of html.matchAll(re)) out.push(`'sha256-${createHash('sha256').update(m[1], 'utf8').digest('base64')}'`);
  return out;
};
const scripts = hashes('script');
const styles = hashes('style');
if (/<script[^>]*\bsrc=|<link[^>]*rel="stylesheet"/.test(html)) throw new Error('single-file build still references external files');
const csp = [
  "default-src 'none'",
  `script-src ${scripts.join(' ')} 'wasm-unsafe-eval'`,
  "worker-src blob: data:",
  `style-src ${styles.join(' ') || "'none'"}`,
  "img-src data: blob:",
  "connect-src 'none'",
  "object-src 'none'",
  "base-uri 'none'",
  "form-action 'none'",
  "frame-src 'none'",
].join('; ');
if (!html.includes('__CSP__')) throw new Error('CSP placeholder missing');
html = html.replace('__CSP__', csp);
// the icons of the web build are not there: drop the links
html = html.replace(/\s*<link rel="(icon|apple-touch-icon)"[^>]*>/g, '');
writeFileSync(dst, html);
rmSync(dirname(src), { recursive: true, force: true });
console.log(`${dst}: ${(html.length / 1024).toFixed(0)} KiB, ${scripts.length} script(s), ${styles.length} style(s) hashed`);
