// Writes the app icons (static/icons/*.png, *.svg) without any image library: a TBM cutter
// head (ring with spokes) on a dark blue square. Run once; the outputs are committed.
import { deflateSync } from 'node:zlib';
import { writeFileSync, mkdirSync } from 'node:fs';

const out = new URL('../../static/icons/', import.meta.url);
mkdirSync(out, { recursive: true });

function crc32(buf) {
  let c, crc = 0xffffffff;
  for (let n = 0; n < buf.length; n++) {
    c = (crc ^ buf[n]) & 0xff;
    for (let k = 0; k < 8; k++) c = c & 1 ? 0xedb88320 ^ (c >>> 1) : c >>> 1;
    crc = (crc >>> 8) ^ c;
  }
  return (crc ^ 0xffffffff) >>> 0;
}
function chunk(type, data) {
  const len = Buffer.alloc(4); len.writeUInt32BE(data.length);
  const td = Buffer.concat([Buffer.from(type), data]);
  const crc = Buffer.alloc(4); crc.writeUInt32BE(crc32(td));
  return Buffer.concat([len, td, crc]);
}
function png(size, maskable) {
  const raw = Buffer.alloc(size * (size * 4 + 1));
  const c = size / 2;
  const scale = maskable ? 0.62 : 0.8;
  for (let y = 0; y < size; y++) {
    raw[y * (size * 4 + 1)] = 0;
    for (let x = 0; x < size; x++) {
      const dx = (x + 0.5 - c) / (c * scale), dy = (y + 0.5 - c) / (c * scale);
      const r = Math.hypot(dx, dy), a = Math.atan2(dy, dx);
      let col = [0x0b, 0x2e, 0x4f, 255];
      const ring = r > 0.78 && r < 1.0;
      const spoke = r < 0.8 && r > 0.18 && Math.abs(Math.sin(3 * a)) < 0.09 / Math.max(r, 0.2);
      const hub = r < 0.22;
      if (ring || spoke || hub) col = [0xf5, 0x9e, 0x0b, 255];
      raw.set(col, y * (size * 4 + 1) + 1 + x * 4);
    }
  }
  const ihdr = Buffer.alloc(13);
  ihdr.writeUInt32BE(size, 0); ihdr.writeUInt32BE(size, 4);
  ihdr[8] = 8; ihdr[9] = 6; ihdr[10] = 0; ihdr[11] = 0; ihdr[12] = 0;
  return Buffer.concat([
    Buffer.from([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a]),
    chunk('IHDR', ihdr), chunk('IDAT', deflateSync(raw, { level: 9 })), chunk('IEND', Buffer.alloc(0)),
  ]);
}
writeFileSync(new URL('icon-192.png', out), png(192, false));
writeFileSync(new URL('icon-512.png', out), png(512, false));
writeFileSync(new URL('icon-maskable-512.png', out), png(512, true));
writeFileSync(new URL('icon.svg', out), `<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 100 100">
<rect width="100" height="100" fill="#0b2e4f"/>
<circle cx="50" cy="50" r="36" fill="none" stroke="#f59e0b" stroke-width="9"/>
<g stroke="#f59e0b" stroke-width="6" stroke-linecap="round">
<line x1="50" y1="50" x2="50" y2="18"/><line x1="50" y1="50" x2="77.7" y2="66"/><line x1="50" y1="50" x2="22.3" y2="66"/>
<line x1="50" y1="50" x2="50" y2="82"/><line x1="50" y1="50" x2="77.7" y2="34"/><line x1="50" y1="50" x2="22.3" y2="34"/>
</g><circle cx="50" cy="50" r="9" fill="#f59e0b"/></svg>
`);
console.log('icons written');
