// The result parts on their way to the main thread (src/parts.ts): cut while the run goes, in
// cycle order, and assembled into the rows and plot cycles. Against a synthetic results CSV (the
// cycles and numbers the rows must carry) and against the real core (web/pkg, `make wasm`):
// the parts taken while the shared drives are read equal the finished run's table.
import { describe, it, expect, beforeAll } from 'vitest';
import { readFileSync } from 'node:fs';
import { MessageChannel } from 'node:worker_threads';
import init, { Pipeline } from '../pkg/shieldpose.js';
import initCold, { designAxisGeometry } from '../pkg-cold/shieldpose_cold.js';
import { runPipeline, wasmFactory, type PipelineLike, type RunInput } from '../src/pipeline';
import { runReader, runSolver, type Port, type ToReader, type ToSolver } from '../src/jobs';
import { infosOfTable, packTable, rowsOfTable, unpackTable, type ResultTable, type RunOutput } from '../src/results';
import { assemble, Assembly, joinTable, PartOrderError, PartStream, prepare, sliceTable, transferables, PART_ROWS, PRELOAD_CYCLES, type RunPart } from '../src/parts';
import { tableFromCsv } from './table-from-csv';
import { SHARED } from './shared';

// ------------------------------------------------------------------ a long synthetic run

const N = 2613;
const csv = 'cycle,time,status,prisms,pitch_deg,roll_deg\n'
  + Array.from({ length: N }, (_, i) => `C${i + 1},${100 + i},${i % 97 === 5 ? 'prisms-only' : 'ok'},4,${(i * 0.001).toFixed(3)},${(-i * 0.002).toFixed(3)}`).join('\n') + '\n';
const long = tableFromCsv(csv);

/** A core whose cycles are solved `steps` at a time: tablePart sees only the cycles solved. */
function growing(t: ResultTable) {
  let solved = 0;
  return {
    source: {
      cyclesSolved: () => solved,
      tablePart: (from: number, max: number) => sliceTable(t, from, Math.min(max, solved - from)),
    },
    solve(n: number) {
      solved = Math.min(t.n, solved + n);
    },
  };
}

const empty: Omit<RunOutput, 'table'> = {
  messages: { files: [], rejected: [], cycleErrors: [], warnings: [] }, files: { resultsCsv: new Blob([]), residualsCsv: new Blob([]) }, stderrText: '', cyclesSolved: N, elapsedMs: 1,
};

describe('parts while the run goes', () => {
  it('sends nothing up to PRELOAD_CYCLES, then every whole part of PART_ROWS in cycle order, then the rest at the end', () => {
    const posted: [number, number, number][] = [];
    const g = growing(long);
    const s = new PartStream((p) => posted.push([p.table.from, p.table.n, g.source.cyclesSolved()]));
    for (let k = 0; g.source.cyclesSolved() < N; k++) {
      g.solve(137 + (k % 5) * 61);
      s.take(g.source, false);
      if (g.source.cyclesSolved() <= PRELOAD_CYCLES) expect(posted).toEqual([]);
    }
    const before = posted.length;
    s.take(g.source, true);
    // 2613 = whole parts + the rest: the whole ones while the run went, the rest at its end
    const whole = Math.floor(N / PART_ROWS);
    expect(before).toBe(whole);
    expect(posted.map(([f, n]) => [f, n])).toEqual([...Array.from({ length: whole }, (_, i) => [i * PART_ROWS, PART_ROWS]), [whole * PART_ROWS, N % PART_ROWS]]);
    expect(N % PART_ROWS).toBeGreaterThan(0);
    // a part is only sent once all its cycles are solved
    for (const [f, n, solved] of posted) expect(f + n).toBeLessThanOrEqual(solved);
    expect(s.sent).toBe(N);
    // nothing is left for the end of the run
    expect([...prepare('k', { ...empty, table: long }, new Blob([]), s.sent).parts]).toEqual([]);
  });

  it('assembles the streamed parts into the CSV\'s cycles, in order, with their numbers', () => {
    const a = new Assembly();
    const g = growing(long);
    const s = new PartStream((p) => a.add(p));
    while (g.source.cyclesSolved() < N) {
      g.solve(450);
      s.take(g.source, false);
    }
    s.take(g.source, true);
    const lines = csv.trim().split('\n').slice(1).map((l) => l.split(','));
    expect(a.rows.map((r) => r.cycle)).toEqual(lines.map((l) => l[0]));
    expect(a.rows.map((r) => r.index)).toEqual(lines.map((_, i) => i));
    expect(a.rows.map((r) => r.pitch)).toEqual(lines.map((l) => Number(l[4])));
    expect(a.rows.map((r) => r.kind)).toEqual(lines.map((l) => l[2]));
    expect(a.cycles.map((c) => c.roll)).toEqual(lines.map((l) => Number(l[5])));
    expect(a.byCycle.get('C2613')?.pitch).toBe(2.612);
    expect(a.details.size).toBe(0); // a long run keeps its detail in the worker
    // the same as the parts of the whole table cut at the end
    const whole = assemble(prepare('k', { ...empty, table: long }, new Blob([])).head, prepare('k', { ...empty, table: long }, new Blob([])).parts);
    expect(a.rows).toEqual(whole.rows);
    expect(a.cycles).toEqual(whole.cycles);
  });

  it('refuses a part that does not continue the cycles taken', () => {
    const a = new Assembly();
    a.add({ table: sliceTable(long, 0, 10) });
    expect(() => a.add({ table: sliceTable(long, 20, 10) })).toThrow(PartOrderError);
    expect(() => a.add({ table: sliceTable(long, 0, 10) })).toThrow(PartOrderError);
    a.add({ table: sliceTable(long, 10, 10) });
    expect(a.rows.map((r) => r.cycle)).toEqual(long.cycle.slice(0, 20));
  });

  it('gives a part buffers of its own (transferring them leaves the table whole)', () => {
    const p = sliceTable(long, 100, 50);
    const bufs = transferables(p);
    expect(new Set(bufs).size).toBe(bufs.length);
    expect(bufs.length).toBe(2 + Object.keys(p.numbers).length);
    const { port1, port2 } = new MessageChannel();
    port1.postMessage(p, bufs);
    port1.close();
    port2.close();
    expect(p.numbers.pitch_deg.length).toBe(0); // transferred away
    expect(long.numbers.pitch_deg[100]).toBe(0.1);
    expect(long.numbers.pitch_deg.length).toBe(N);
  });

  it('a small run sends its parts at the end with every cycle\'s detail', () => {
    const small = tableFromCsv(csv.split('\n').slice(0, 1201).join('\n') + '\n');
    const g = growing(small);
    const posted: RunPart[] = [];
    const s = new PartStream((p) => posted.push(p));
    g.solve(1200);
    s.take(g.source, false);
    s.take(g.source, true);
    expect(posted).toEqual([]);
    const parts = [...prepare('k', { ...empty, table: small }, new Blob([]), s.sent).parts];
    expect(parts.map((p) => p.table.n)).toEqual(Array.from({ length: Math.ceil(1200 / PART_ROWS) }, (_, i) => Math.min(PART_ROWS, 1200 - i * PART_ROWS)));
    expect(parts.map((p) => p.table.from)).toEqual(parts.map((_, i) => i * PART_ROWS));
    expect(parts.every((p) => p.details?.length === p.table.n)).toBe(true);
  });
});

// ------------------------------------------------------------------ the real core

beforeAll(async () => {
  await init({ module_or_path: readFileSync(new URL('../pkg/shieldpose_bg.wasm', import.meta.url)) });
  await initCold({ module_or_path: readFileSync(new URL('../pkg-cold/shieldpose_cold_bg.wasm', import.meta.url)) });
});

const file = (d: string, f: string) => readFileSync(`${SHARED}drives/${d}/${f}`);

function input(d: string, axis: boolean): RunInput {
  return {
    projectJson: file(d, 'project.json').toString('utf8'),
    ts: new Blob([file(d, 'ts.csv')]), tsName: 'ts.csv', incl: new Blob([file(d, 'incl.csv')]), inclName: 'incl.csv',
    ...(axis ? { axis: new Blob([file(d, 'axis.xml')]), axisName: 'axis.xml', axisGeometry: designAxisGeometry(file(d, 'project.json').toString('utf8'), 'axis.xml', file(d, 'axis.xml')) } : {}),
    lang: 'en',
  };
}

/** Parts of 7 cycles from the 10th on, and whether each was sent before the run's end. */
function recorder() {
  const a = new Assembly();
  const during: boolean[] = [];
  let ended = false;
  const s = new PartStream((p) => {
    during.push(!ended);
    a.add(p);
  }, { rows: 7, after: 10 });
  return { a, during, onCycles: (p: PipelineLike, end: boolean) => { ended ||= end; s.take(p, end); } };
}

describe('parts from the core while it reads (web/pkg tablePart)', () => {
  for (const [d, axis] of [['paper_example', false], ['design_axis', true]] as const) {
    it(`one worker and two: the parts are the finished table's rows and cycles: ${d}`, async () => {
      const expected = file(d, 'expected.csv').toString('utf8').trim().split('\n').slice(1).map((l) => l.split(',')[0]);
      const one = recorder();
      const out = await runPipeline(wasmFactory(Pipeline), input(d, axis), () => {}, { chunkBytes: 4099, onCycles: one.onCycles });
      const two = recorder();
      const c = new MessageChannel();
      const factory = wasmFactory(Pipeline);
      const [, out2] = await Promise.all([
        runReader(factory, input(d, axis), c.port1 as unknown as Port<ToReader, ToSolver>, () => {}, { chunkBytes: 4099 }),
        runSolver(factory, input(d, axis), c.port2 as unknown as Port<ToSolver, ToReader>, { onCycles: two.onCycles }),
      ]);
      c.port1.close();
      c.port2.close();
      for (const [r, o] of [[one, out], [two, out2]] as const) {
        expect(r.a.rows.map((x) => x.cycle)).toEqual(expected);
        expect(r.a.rows).toEqual(rowsOfTable(o.table));
        expect(r.a.cycles).toEqual(infosOfTable(o.table));
        // most parts went while the logs were still being read
        expect(r.during.filter(Boolean).length).toBeGreaterThan(r.during.length / 2);
        expect(r.a.rows.some((x) => x.axis !== null)).toBe(axis);
      }
    });
  }

  for (const [d, axis] of [['mixed_formats', false], ['design_axis', true]] as const) {
    it(`the parts sent joined with tableRest are the core's table(): ${d}`, async () => {
      const want = await runPipeline(wasmFactory(Pipeline), input(d, axis), () => {}, { chunkBytes: 4099 });
      const s1 = new PartStream(() => {}, { rows: 9, after: 5, keep: true });
      const one = await runPipeline(wasmFactory(Pipeline), input(d, axis), () => {}, { chunkBytes: 4099, onCycles: (p, end) => s1.take(p, end), table: (p) => s1.table(p) });
      const s2 = new PartStream(() => {}, { rows: 9, after: 5, keep: true });
      const c = new MessageChannel();
      const factory = wasmFactory(Pipeline);
      const [, two] = await Promise.all([
        runReader(factory, input(d, axis), c.port1 as unknown as Port<ToReader, ToSolver>, () => {}, { chunkBytes: 4099 }),
        runSolver(factory, input(d, axis), c.port2 as unknown as Port<ToSolver, ToReader>, { onCycles: (p, end) => s2.take(p, end), table: (p) => s2.table(p) }),
      ]);
      c.port1.close();
      c.port2.close();
      expect(s1.sent).toBe(want.table.n);
      expect(s2.sent).toBe(want.table.n);
      expect(one.table).toEqual(want.table);
      expect(two.table).toEqual(want.table);
      // the packed table of a reload is the same too
      expect(await unpackTable(packTable(one.table))).toEqual(want.table);
    });
  }

  it('joinTable refuses parts that miss or repeat cycles', async () => {
    const p = new Pipeline(file('paper_example', 'project.json').toString('utf8'), 'ts.csv', 'incl.csv');
    try {
      p.pushTotalStation(file('paper_example', 'ts.csv'));
      p.endTotalStation();
      p.pushInclinometer(file('paper_example', 'incl.csv'));
      p.finish();
      const rest = p.tableRest();
      const [a, b, c] = [p.tablePart(0, 20), p.tablePart(20, 20), p.tablePart(40, 100)];
      expect(joinTable([a, b, c], rest)).toEqual(p.table());
      expect(() => joinTable([a, c], rest)).toThrow(PartOrderError);
      expect(() => joinTable([a, a, b, c], rest)).toThrow(PartOrderError);
      expect(() => joinTable([a, b], rest)).toThrow(/40 cycles, the table 60/);
    } finally {
      p.free();
    }
  });

  it('tablePart is the table\'s slice, clamped at its end', async () => {
    const p = new Pipeline(file('design_axis', 'project.json').toString('utf8'), 'ts.csv', 'incl.csv');
    try {
      const inp = input('design_axis', true);
      p.setDesignAxisGeometry('axis.xml', inp.axisGeometry!);
      p.pushTotalStation(file('design_axis', 'ts.csv'));
      p.endTotalStation();
      p.pushInclinometer(file('design_axis', 'incl.csv'));
      p.finish();
      const t = p.table();
      for (const [from, max] of [[0, 7], [55, 100], [t.n, 5]]) {
        const got = p.tablePart(from, max), want = sliceTable(t, from, max);
        expect(got).toEqual(want);
      }
      expect(p.tablePart(0, 1).hasAxis).toBe(true);
    } finally {
      p.free();
    }
  });
});
