// How fast a Chromium worker reads a picked file (docs/performance.md "Round 2 session 5"): the
// app's old way (Blob.slice().arrayBuffer(), 1 or 4 MiB, n in flight), Blob.stream() and
// FileReaderSync, each with `ms` of busy work per MiB read (the core's push: ≈ 4.5 ms/MiB on the
// 104 MB drive), three times each. `node web/scripts/blob-read.mjs FILE [ms] [modes]`, Chromium
// at CHROMIUM (default /usr/bin/chromium). Prints per mode the total and the time waiting for data.
import { mkdtempSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { chromium } from 'playwright';

const [file, msArg, modesArg] = process.argv.slice(2);
if (!file) throw new Error('usage: node web/scripts/blob-read.mjs FILE [ms per MiB] [mode,...]');
const worker = `
const MiB = 1 << 20;
let spin = 0;
function busy(n) { const ms = spin * (n / MiB); const t = performance.now(); while (performance.now() - t < ms); }
async function slices(blob, chunk, ahead) {
  const reads = []; let next = 0, wait = 0;
  const fill = () => { for (; reads.length < ahead && next < blob.size; next += chunk) reads.push(blob.slice(next, next + chunk).arrayBuffer()); };
  fill();
  while (reads.length) { const w = performance.now(); const b = await reads.shift(); wait += performance.now() - w; fill(); busy(b.byteLength); }
  return { wait };
}
async function stream(blob) {
  const r = blob.stream().getReader(); let wait = 0, pieces = 0;
  for (;;) { const w = performance.now(); const { done, value } = await r.read(); wait += performance.now() - w; if (done) break; pieces++; busy(value.length); }
  return { wait, pieces };
}
function sync(blob, chunk) {
  const fr = new FileReaderSync(); let wait = 0;
  for (let o = 0; o < blob.size; o += chunk) { const w = performance.now(); const b = fr.readAsArrayBuffer(blob.slice(o, o + chunk)); wait += performance.now() - w; busy(b.byteLength); }
  return { wait };
}
onmessage = async (e) => {
  const { blob, mode, ms } = e.data; spin = ms;
  const t0 = performance.now();
  const r = mode === 'slices1x4' ? await slices(blob, MiB, 4) : mode === 'slices4x4' ? await slices(blob, 4 * MiB, 4)
    : mode === 'stream' ? await stream(blob) : mode === 'sync1' ? sync(blob, MiB) : sync(blob, 4 * MiB);
  postMessage({ mode, total: performance.now() - t0, ...r });
};`;
const dir = mkdtempSync(join(tmpdir(), 'blob-read-'));
writeFileSync(join(dir, 'page.html'), `<!doctype html><input type=file id=f><script>
const w = new Worker(URL.createObjectURL(new Blob([${JSON.stringify(worker)}], { type: 'text/javascript' })));
window.run = (mode, ms) => new Promise((res) => { w.onmessage = (e) => res(e.data); w.postMessage({ blob: document.getElementById('f').files[0], mode, ms }); });
</script>`);
const browser = await chromium.launch({ executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium', args: ['--headless', '--no-sandbox'] });
const page = await browser.newPage();
await page.goto(`file://${join(dir, 'page.html')}`);
await page.setInputFiles('#f', file);
const modes = (modesArg ?? 'slices1x4,slices4x4,stream,sync1,sync4').split(',');
const ms = Number(msArg ?? 0);
for (let rep = 0; rep < 3; rep++) {
  for (const m of modes) {
    const r = await page.evaluate(([m, ms]) => window.run(m, ms), [m, ms]);
    console.log(`${m.padEnd(10)} ${ms} ms/MiB: total ${r.total.toFixed(0)} ms, waiting ${r.wait.toFixed(0)} ms${r.pieces ? `, ${r.pieces} pieces` : ''}`);
  }
}
await browser.close();
