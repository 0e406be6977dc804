import { describe, it, expect } from 'vitest';
import { runCsvExport, runJsonExport, runPipeline, wasmFactory, CancelledError, KEEP_SAMPLES, READS_AHEAD, type PipelineLike, type Progress } from '../src/pipeline';
import { tableFromCsv } from './table-from-csv';
import type { ResultTable, RunMessages } from '../pkg/shieldpose.js';

const enc = (s: string) => new TextEncoder().encode(s);

class MockPipeline implements PipelineLike {
  calls: string[] = [];
  ts = '';
  incl = '';
  freed = false;
  constructor(public project: string, public tsName: string, public inclName: string) {}
  pushTotalStation(c: Uint8Array) { this.calls.push(`ts:${c.length}`); this.ts += new TextDecoder().decode(c); }
  endTotalStation() { this.calls.push('endTs'); }
  pushInclinometer(c: Uint8Array) { this.calls.push(`incl:${c.length}`); this.incl += new TextDecoder().decode(c); }
  finish() { this.calls.push('finish'); }
  resultsCsvBytes() { return enc('cycle,time,status\n1,1,ok\n'); }
  residualsCsvBytes() { return enc('cycle,observation\n'); }
  table(): ResultTable { return tableFromCsv('cycle,time,status\n1,1,ok\n'); }
  messages(): RunMessages { return { files: [{ path: this.tsName, rowsRead: 2, accepted: 2, rejected: 0, outsideAnyCycle: null, timeKind: null }], rejected: [], cycleErrors: [], warnings: [] }; }
  stderrText() { return `${this.tsName}: 2 rows read, 2 accepted, 0 rejected\n`; }
  cyclesSolved() { return 1; }
  free() { this.freed = true; }
}

const tsText = 'time,point,x,y,z\n' + 'a,P1,1,2,3\n'.repeat(50);
const inclText = 'time,pitch,roll\n' + '1,0.1,0.2\n'.repeat(300);

describe('runPipeline', () => {
  it('asks a core that can keep the inclinometer samples to keep them (for the typed results only), before the first inclinometer chunk', async () => {
    class Keeping extends MockPipeline {
      keepSamples(n: number) { this.calls.push(`keep:${n}`); }
      samplesInJson(on: boolean) { this.calls.push(`inJson:${on}`); }
    }
    let made: Keeping | null = null;
    const input = { projectJson: '{}', ts: new Blob([tsText]), tsName: 't', incl: new Blob([inclText]), inclName: 'i' };
    await runPipeline((p, a, b) => (made = new Keeping(p, a, b)), input, () => {}, { chunkBytes: 100 });
    const m = made as unknown as Keeping;
    expect(m.calls.filter((c) => c.startsWith('keep:'))).toEqual([`keep:${KEEP_SAMPLES}`]);
    expect(m.calls.indexOf(`keep:${KEEP_SAMPLES}`)).toBeLessThan(m.calls.findIndex((c) => c.startsWith('incl:')));
    expect(m.calls.indexOf('inJson:false')).toBeLessThan(m.calls.findIndex((c) => c.startsWith('incl:')));
    await runPipeline((p, a, b) => (made = new Keeping(p, a, b)), { ...input, keepSamples: 1000 }, () => {}, { chunkBytes: 100 });
    expect((made as unknown as Keeping).calls[0]).toBe('keep:1000');
    // a core without the method runs as before
    let plain: MockPipeline | null = null;
    await runPipeline((p, a, b) => (plain = new MockPipeline(p, a, b)), input, () => {}, { chunkBytes: 100 });
    expect((plain as unknown as MockPipeline).calls.some((c) => c.startsWith('keep'))).toBe(false);
  });

  it('pushes both files in chunks, in order, and returns the typed results (no CSV text: made on request)', async () => {
    let made: MockPipeline | null = null;
    const progress: Progress[] = [];
    const out = await runPipeline(
      (p, a, b) => (made = new MockPipeline(p, a, b)),
      { projectJson: '{"x":1}', ts: new Blob([tsText]), tsName: 'ts.csv', incl: new Blob([inclText]), inclName: 'incl.csv' },
      (p) => progress.push(p),
      { chunkBytes: 100, progressEveryMs: 0 },
    );
    const m = made as unknown as MockPipeline;
    expect(m.project).toBe('{"x":1}');
    expect(m.ts).toBe(tsText);
    expect(m.incl).toBe(inclText);
    const endAt = m.calls.indexOf('endTs');
    expect(m.calls.slice(0, endAt).every((c) => c.startsWith('ts:'))).toBe(true);
    expect(m.calls.slice(endAt + 1, -1).every((c) => c.startsWith('incl:'))).toBe(true);
    expect(m.calls.at(-1)).toBe('finish');
    expect(m.calls.filter((c) => c.startsWith('ts:')).length).toBe(Math.ceil(tsText.length / 100));
    expect(out.stderrText).toBe('ts.csv: 2 rows read, 2 accepted, 0 rejected\n');
    expect(out.files).toEqual({});
    expect(out.table.cycle).toEqual(['1']);
    expect(out.messages.files[0].path).toBe('ts.csv');
    expect(out.cyclesSolved).toBe(1);
    expect(m.freed).toBe(true);
    const last = progress.filter((p) => p.phase === 'incl').at(-1)!;
    expect(last.bytes).toBe(tsText.length + inclText.length);
    expect(last.rows).toBe(51 + 301);
    expect(progress.at(-1)!.phase).toBe('solve');
    expect(progress.every((p) => p.rowsPerSec >= 0 && p.mbPerSec >= 0)).toBe(true);
  });

  it('keeps READS_AHEAD chunk reads in flight, and pushes the chunks in file order whatever order the reads end in', async () => {
    // a Blob whose slices' reads end after a delay that does not follow their order
    let pending = 0, most = 0;
    const slow = (b: Blob): Blob => ({
      size: b.size,
      slice: (a?: number, z?: number) => ({
        arrayBuffer: () => {
          most = Math.max(most, ++pending);
          const delay = ((a ?? 0) / 100) % 3 === 0 ? 8 : 1;
          return new Promise<ArrayBuffer>((r) => setTimeout(() => { pending--; r(b.slice(a, z).arrayBuffer()); }, delay));
        },
      }),
    }) as unknown as Blob;
    let made: MockPipeline | null = null;
    await runPipeline((p, a, b) => (made = new MockPipeline(p, a, b)), { projectJson: '{}', ts: slow(new Blob([tsText])), tsName: 't', incl: slow(new Blob([inclText])), inclName: 'i' }, () => {}, { chunkBytes: 100 });
    const m = made as unknown as MockPipeline;
    expect(m.ts).toBe(tsText);
    expect(m.incl).toBe(inclText);
    expect(most).toBe(READS_AHEAD);
    expect(pending).toBe(0);
  });

  it('reads a Blob that streams as it streams: its pieces cut at the multiples of chunkBytes, where progress (and the drain) come, and the rows from the core when it counts them', async () => {
    // a Blob whose stream gives pieces of sizes that do not follow the chunks
    const sizes = [37, 250, 3, 1, 99, 100, 501];
    const streamed = (text: string): Blob => {
      const b = enc(text);
      return {
        size: b.length,
        stream: () => {
          let at = 0, k = 0;
          return new ReadableStream<Uint8Array>({
            pull(c) {
              if (at >= b.length) return c.close();
              const n = sizes[k++ % sizes.length];
              c.enqueue(b.slice(at, at + n));
              at += n;
            },
          });
        },
      } as unknown as Blob;
    };
    class Counting extends MockPipeline {
      rowsRead() { return (this.ts.match(/\n/g)?.length ?? 0) * 10 + (this.incl.match(/\n/g)?.length ?? 0); }
    }
    const progress: Progress[] = [];
    let made: Counting | null = null;
    await runPipeline((p, a, b) => (made = new Counting(p, a, b)), { projectJson: '{}', ts: streamed(tsText), tsName: 't', incl: streamed(inclText), inclName: 'i' },
      (p) => progress.push(p), { chunkBytes: 100, progressEveryMs: 0 });
    const m = made as unknown as Counting;
    expect(m.ts).toBe(tsText);
    expect(m.incl).toBe(inclText);
    const pieces = m.calls.filter((c) => c.startsWith('incl:')).map((c) => Number(c.slice(5)));
    expect(Math.max(...pieces)).toBeLessThanOrEqual(100);
    expect(pieces.length).toBeGreaterThan(Math.ceil(inclText.length / 100));
    // one report per chunk of the file (and the phase's end), at the chunks' ends
    const incl = progress.filter((p) => p.phase === 'incl').map((p) => p.bytes - tsText.length);
    const ends = Array.from({ length: Math.ceil(inclText.length / 100) }, (_, k) => Math.min(100 * (k + 1), inclText.length));
    expect(incl).toEqual([...ends, inclText.length]);
    expect(progress.filter((p) => p.phase === 'incl').at(-1)!.rows).toBe(51 * 10 + 301);
  });

  it('stops between chunks when cancelled, and frees the pipeline', async () => {
    let n = 0;
    let made: MockPipeline | null = null;
    const run = runPipeline(
      (p, a, b) => (made = new MockPipeline(p, a, b)),
      { projectJson: '{}', ts: new Blob([tsText]), tsName: 't', incl: new Blob([inclText]), inclName: 'i' },
      () => {},
      { chunkBytes: 50, isCancelled: () => ++n > 3, between: () => Promise.resolve() },
    );
    await expect(run).rejects.toBeInstanceOf(CancelledError);
    expect((made as unknown as MockPipeline).calls).not.toContain('finish');
    expect((made as unknown as MockPipeline).freed).toBe(true);
  });

  it('passes errors of the core through', async () => {
    const bad = () => {
      const m = new MockPipeline('', '', '');
      m.finish = () => { throw new Error('ts.csv: no header'); };
      return m;
    };
    await expect(runPipeline(bad, { projectJson: '{}', ts: new Blob(['a']), tsName: 't', incl: new Blob(['b']), inclName: 'i' }, () => {})).rejects.toThrow('ts.csv: no header');
  });

  it('explains a core without Pipeline', () => {
    expect(() => wasmFactory(undefined)).toThrow(/no Pipeline class/);
    expect(typeof wasmFactory(MockPipeline)).toBe('function');
  });
});

describe('JSON export on request', () => {
  it('runs the inputs again with only the JSON on and puts the cycle objects, taken as they come, between head and tail', async () => {
    class J extends MockPipeline {
      jsonOnly = false;
      pending = '';
      setJsonOnly() { this.jsonOnly = true; this.calls.push('jsonOnly'); }
      pushInclinometer(c: Uint8Array) { super.pushInclinometer(c); this.pending += `{c${this.calls.length}}`; }
      takeJsonCycles() { const b = enc(this.pending); this.pending = ''; return b; }
      jsonHead() { return enc('{"cycles": ['); }
      jsonTail() { return enc(']}'); }
    }
    let made: J | null = null;
    const input = { projectJson: '{}', ts: new Blob([tsText]), tsName: 't', incl: new Blob([inclText]), inclName: 'i' };
    const b = await runJsonExport((p, a, c) => (made = new J(p, a, c)), input, () => {}, { chunkBytes: 1000 });
    const m = made as unknown as J;
    expect(m.jsonOnly).toBe(true);
    expect(m.calls.indexOf('jsonOnly')).toBeLessThan(m.calls.findIndex((c) => c.startsWith('ts:')));
    const pushes = m.calls.map((c, i) => (c.startsWith('incl:') ? `{c${i + 1}}` : '')).join('');
    expect(await b.text()).toBe(`{"cycles": [${pushes}]}`);
    expect(b.type).toBe('application/json');
    expect(m.freed).toBe(true);
    // a core without it says so
    await expect(runJsonExport((p, a, c) => new MockPipeline(p, a, c), input)).rejects.toThrow(/cannot make the JSON export/);
  });
});

describe('CSVs on request', () => {
  it('the run asks the core for no CSV text', async () => {
    const args: unknown[][] = [];
    class O extends MockPipeline {
      setOutputs(...a: unknown[]) { args.push(a); }
    }
    await runPipeline((p, a, c) => new O(p, a, c), { projectJson: '{}', ts: new Blob([tsText]), tsName: 't', incl: new Blob([inclText]), inclName: 'i' }, () => {});
    expect(args).toEqual([[false, false, false]]);
  });

  it('runs the inputs again with only the CSVs on and takes their bytes as they come, headers first', async () => {
    class C extends MockPipeline {
      res = '';
      resid = '';
      setCsvOnly() { this.calls.push('csvOnly'); }
      endTotalStation() { super.endTotalStation(); this.res += 'H1\n'; this.resid += 'H2\n'; }
      pushInclinometer(c: Uint8Array) { super.pushInclinometer(c); this.res += `r${this.calls.length}\n`; this.resid += `s${this.calls.length}\n`; }
      finish() { super.finish(); this.res += 'last\n'; }
      takeResultsCsvBytes() { const b = enc(this.res); this.res = ''; return b; }
      takeResidualsCsvBytes() { const b = enc(this.resid); this.resid = ''; return b; }
    }
    let made: C | null = null;
    const input = { projectJson: '{}', ts: new Blob([tsText]), tsName: 't', incl: new Blob([inclText]), inclName: 'i' };
    const f = await runCsvExport((p, a, c) => (made = new C(p, a, c)), input, { chunkBytes: 1000 });
    const m = made as unknown as C;
    expect(m.calls.indexOf('csvOnly')).toBeLessThan(m.calls.findIndex((c) => c.startsWith('ts:')));
    const pushes = m.calls.map((c, i) => (c.startsWith('incl:') ? i + 1 : 0)).filter((i) => i);
    expect(pushes.length).toBe(Math.ceil(inclText.length / 1000));
    expect(await f.resultsCsv.text()).toBe(`H1\n${pushes.map((i) => `r${i}\n`).join('')}last\n`);
    expect(await f.residualsCsv.text()).toBe(`H2\n${pushes.map((i) => `s${i}\n`).join('')}`);
    expect(f.resultsCsv.type).toBe('text/csv');
    expect(m.freed).toBe(true);
    await expect(runCsvExport((p, a, c) => new MockPipeline(p, a, c), input)).rejects.toThrow(/cannot make the CSV files/);
  });
});

describe('design axis', () => {
  it('is handed to the core before the logs', async () => {
    const calls: string[] = [];
    class P extends MockPipeline {
      setDesignAxis(name: string, bytes: Uint8Array) { calls.push(`axis:${name}:${bytes.length}`); }
      pushTotalStation(c: Uint8Array) { calls.push('ts'); super.pushTotalStation(c); }
    }
    await runPipeline((a, b, c) => new P(a, b, c), { projectJson: '{}', ts: new Blob(['t']), tsName: 't', incl: new Blob(['i']), inclName: 'i', axis: new Blob(['<xml/>']), axisName: 'axis.xml' }, () => {});
    expect(calls).toEqual(['axis:axis.xml:6', 'ts']);
  });
});
