// Bundle budget: JS + CSS + wasm of dist/ (the served app), gzip, at most 350 KB.
import { readdirSync, readFileSync, statSync } from 'node:fs';
import { join } from 'node:path';
import { gzipSync } from 'node:zlib';

const dir = process.argv[2] ?? '../dist';
const limit = 350 * 1000;
let total = 0;
const rows = [];
const walk = (d) => {
  for (const f of readdirSync(d)) {
    const p = join(d, f);
    if (statSync(p).isDirectory()) walk(p);
    else if (/\.(js|css|wasm)$/.test(f)) {
      const g = gzipSync(readFileSync(p), { level: 9 }).length;
      total += g;
      rows.push(`${(g / 1000).toFixed(1).padStart(8)} KB  ${p}`);
    }
  }
};
walk(dir);
console.log(rows.join('\n'));
console.log(`bundle (js+css+wasm, gzip): ${(total / 1000).toFixed(1)} KB of ${limit / 1000} KB`);
if (total > limit) {
  console.error('bundle budget exceeded');
  process.exit(1);
}
