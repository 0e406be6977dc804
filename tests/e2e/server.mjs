// Static server for dist/ (sirv: correct application/wasm type). `node server.mjs PORT` serves
// until killed; startServer() is used by the offline test, which stops it mid-test.
import { createServer } from 'node:http';
import { fileURLToPath } from 'node:url';
import sirv from 'sirv';

export const DIST = fileURLToPath(new URL('../../dist/', import.meta.url));

export function startServer(port = 0, host = '127.0.0.1') {
  const handler = sirv(DIST, { dev: true, etag: true });
  const server = createServer((req, res) => handler(req, res, () => { res.statusCode = 404; res.end('not found'); }));
  return new Promise((resolve, reject) => {
    server.once('error', reject);
    server.listen(port, host, () => resolve(server));
  });
}

if (process.argv[1] && fileURLToPath(import.meta.url) === process.argv[1]) {
  const port = Number(process.argv[2] ?? 8080);
  const s = await startServer(port);
  console.log(`serving ${DIST} on http://127.0.0.1:${s.address().port}/`);
}
