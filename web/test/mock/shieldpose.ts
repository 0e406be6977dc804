// A stand-in for web/pkg/shieldpose.js with the chunked Pipeline API, answering with the paper
// example's expected files whatever it is fed. Only for looking at the UI before the real
// Pipeline exists: `npm run build:mock` (never part of make web-build).
import results from '../../../../shared/drives/paper_example/expected.csv?raw';
import residuals from '../../../../shared/drives/paper_example/expected_residuals.csv?raw';
import stderr from '../../../../shared/drives/paper_example/expected_stderr.txt?raw';
import { tableFromCsv } from '../table-from-csv';

const enc = (s: string) => new TextEncoder().encode(s);

export default async function init(_: unknown) {
  return {};
}

export class Pipeline {
  private n = 0;
  constructor(projectJson: string, private tsName: string, private inclName: string) {
    JSON.parse(projectJson);
  }
  pushTotalStation(c: Uint8Array) { this.n += c.length; }
  endTotalStation() {}
  pushInclinometer(c: Uint8Array) { this.n += c.length; }
  finish() {
    const t0 = Date.now();
    while (Date.now() - t0 < 300) { /* pretend to work */ }
  }
  resultsCsvBytes() { return enc(results); }
  residualsCsvBytes() { return enc(residuals); }
  table() { return tableFromCsv(results, residuals); }
  messages() { return { files: [], rejected: [], cycleErrors: [], warnings: [] }; }
  stderrText() { return stderr.replaceAll('ts.csv', this.tsName).replaceAll('incl.csv', this.inclName); }
  jsonBytes() { return enc(JSON.stringify({ mock: true, bytes: this.n })); }
  cyclesSolved() { return 60; }
  free() {}
}
