// A run over two workers (src/jobs.ts) against the real core (web/pkg, `make wasm`): the reader's
// jobs crossing a Node MessageChannel as transferred ArrayBuffers give the solver the outputs of
// the one-worker run (runPipeline) byte for byte, on the three shared drives; the reader never
// has more than MAX_IN_FLIGHT messages unacknowledged; a reader failure is the run's error.
import { describe, it, expect, beforeAll } from 'vitest';
import { readFileSync } from 'node:fs';
import { MessageChannel } from 'node:worker_threads';
import init, { Pipeline } from '../pkg/shieldpose.js';
// the design axis is read by the cold module (web/pkg-cold) into the bytes the hot one takes
import initCold, { designAxisGeometry } from '../pkg-cold/shieldpose_cold.js';
import { runPipeline, wasmFactory, type RunInput } from '../src/pipeline';
import { MAX_IN_FLIGHT, runReader, runSolver, type Port, type ToReader, type ToSolver } from '../src/jobs';
import type { RunOutput } from '../src/results';
import { SHARED } from './shared';

beforeAll(async () => {
  await init({ module_or_path: readFileSync(new URL('../pkg/shieldpose_bg.wasm', import.meta.url)) });
  await initCold({ module_or_path: readFileSync(new URL('../pkg-cold/shieldpose_cold_bg.wasm', import.meta.url)) });
});

const file = (d: string, f: string) => readFileSync(`${SHARED}drives/${d}/${f}`);

function input(d: string, axis: boolean, incl?: Uint8Array): RunInput {
  return {
    projectJson: file(d, 'project.json').toString('utf8'),
    ts: new Blob([file(d, 'ts.csv')]), tsName: 'ts.csv',
    incl: new Blob([(incl ?? file(d, 'incl.csv')) as Uint8Array<ArrayBuffer>]), inclName: 'incl.csv',
    ...(axis ? { axis: new Blob([file(d, 'axis.xml')]), axisName: 'axis.xml', axisGeometry: designAxisGeometry(file(d, 'project.json').toString('utf8'), 'axis.xml', file(d, 'axis.xml')) } : {}),
    lang: 'en',
  };
}

/** Node's ports, typed as the browser's (the same postMessage/onmessage). */
function channel() {
  const c = new MessageChannel();
  return [c.port1 as unknown as Port<ToReader, ToSolver>, c.port2 as unknown as Port<ToSolver, ToReader>, c] as const;
}

async function both(inp: RunInput, chunkBytes: number): Promise<RunOutput> {
  const [r, s, c] = channel();
  const factory = wasmFactory(Pipeline);
  try {
    const [, out] = await Promise.all([runReader(factory, inp, r, () => {}, { chunkBytes }), runSolver(factory, inp, s)]);
    return out;
  } finally {
    c.port1.close();
    c.port2.close();
  }
}

function same(got: RunOutput, want: RunOutput) {
  // the CSVs are made on request (csv-export.test.ts; crate/tests/job_codec.rs checks the split
  // run's CSVs against the one run's), the report by the cold module
  expect(got.files).toEqual({});
  expect(want.files).toEqual({});
  expect(got.stderrText).toBe(want.stderrText);
  expect(got.messages).toEqual(want.messages);
  expect(got.table).toEqual(want.table);
  expect(got.steering).toEqual(want.steering);
  for (const c of got.table.cycle) expect(got.steerOf?.(c)).toEqual(want.steerOf?.(c));
  expect(got.rings).toEqual(want.rings);
  expect(got.cyclesSolved).toBe(want.cyclesSolved);
}

describe('a run over two workers', () => {
  for (const [d, axis] of [['paper_example', false], ['mixed_formats', false], ['design_axis', true]] as const) {
    it(`gives the one-worker run's outputs: ${d}`, async () => {
      const want = await runPipeline(wasmFactory(Pipeline), input(d, axis), () => {}, { chunkBytes: 1 << 16 });
      for (const chunk of [1 << 16, 4099]) same(await both(input(d, axis), chunk), want);
      // the run is the drive's: its expected results CSV's cycles, its stderr's rejected rows
      const expected = file(d, 'expected.csv').toString('utf8').trim().split('\n').length - 1;
      expect(want.cyclesSolved).toBe(expected);
      expect(want.stderrText).toBe(file(d, 'expected_stderr.txt').toString('utf8'));
      if (axis) {
        // the steering of every solved cycle (the Rust test steering_log.rs compares the rows
        // with the per-cycle collector's bit for bit, steering.spec.ts with the CLI's CSV)
        const solved = want.table.cycle.filter((_, i) => want.table.statusCode[i] !== 3);
        expect(solved.length).toBeGreaterThan(10);
        for (const c of solved) expect(want.steerOf!(c)?.length).toBe(5);
        expect(want.steerOf!('no such cycle')).toBeUndefined();
      }
    });
  }

  it('keeps at most MAX_IN_FLIGHT messages unacknowledged, and reports the solver\'s count', async () => {
    const inp = input('paper_example', false);
    const factory = wasmFactory(Pipeline);
    const [r, s, c] = channel();
    // the solver acknowledges each message only after a delay; the reader's side is counted
    let posted = 0;
    let took = 0;
    let most = 0;
    const slow: Port<ToSolver, ToReader> = {
      postMessage: (m, t) => void setTimeout(() => s.postMessage(m, t), 5),
      set onmessage(f) {
        s.onmessage = f;
      },
      get onmessage() {
        return s.onmessage;
      },
    };
    const reader: Port<ToReader, ToSolver> = {
      postMessage: (m, t) => {
        if (m.type === 'jobs') most = Math.max(most, ++posted - took);
        r.postMessage(m, t);
      },
      set onmessage(f) {
        r.onmessage = f && ((e) => {
          took++;
          f(e);
        });
      },
      get onmessage() {
        return r.onmessage;
      },
    };
    const counts: number[] = [];
    const [, out] = await Promise.all([
      runReader(factory, inp, reader, (p) => counts.push(p.cyclesSolved ?? -1), { chunkBytes: 2048, progressEveryMs: 0 }),
      runSolver(factory, inp, slow),
    ]);
    c.port1.close();
    c.port2.close();
    expect(posted).toBeGreaterThan(2 * MAX_IN_FLIGHT);
    expect(most).toBe(MAX_IN_FLIGHT);
    expect(Math.max(...counts)).toBeGreaterThan(0);
    expect(Math.max(...counts)).toBeLessThanOrEqual(out.cyclesSolved);
    expect(counts).toEqual([...counts].sort((a, b) => a - b));
  });

  it('makes a reader failure the run\'s error, in both workers', async () => {
    // an inclinometer log without its required columns: the reader stops at its header
    const inp = input('paper_example', false, new TextEncoder().encode('when,a,b\n1,2,3\n'));
    const [r, s, c] = channel();
    const factory = wasmFactory(Pipeline);
    const [rr, sr] = await Promise.allSettled([runReader(factory, inp, r, () => {}), runSolver(factory, inp, s)]);
    c.port1.close();
    c.port2.close();
    expect(rr.status).toBe('rejected');
    expect(sr.status).toBe('rejected');
    const msg = (x: PromiseSettledResult<unknown>) => ((x as PromiseRejectedResult).reason as Error).message;
    expect(msg(sr)).toBe(msg(rr));
    expect(msg(rr)).toMatch(/^incl\.csv:1: header has no 'time' column/);
  });
});
