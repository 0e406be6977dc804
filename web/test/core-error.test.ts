// Failures from the real core (web/pkg, `make wasm`): a run that stops throws an Error carrying
// the typed message (crate/src/wasm/error.rs); it survives the worker's postMessage as data
// (core-error.ts `wire`/`fromWire`) and the app renders it in zh from the core's catalogue. The
// expected Chinese is written out here from the catalogue's templates and the data of the files.
import { describe, it, expect, beforeAll } from 'vitest';
import { readFileSync } from 'node:fs';
import init, * as wasm from '../pkg/shieldpose.js';
import { setCore } from '../src/core';
import { failureOf, fromWire, messageOf, wire, CoreError } from '../src/core-error';
import { errorStatus, failureText, loadLang } from '../src/i18n';
import { SHARED, PAPER } from './shared';

beforeAll(async () => {
  await init({ module_or_path: readFileSync(new URL('../pkg/shieldpose_bg.wasm', import.meta.url)) });
  setCore(wasm);
  await loadLang('zh');
});

const project = readFileSync(`${PAPER}project.json`, 'utf8');

/** What a run of the paper example's total-station log and `incl` throws. */
function thrown(incl: Uint8Array): unknown {
  const p = new wasm.Pipeline(project, 'ts.csv', 'incl.csv');
  try {
    p.pushTotalStation(readFileSync(`${PAPER}ts.csv`));
    p.endTotalStation();
    p.pushInclinometer(incl);
    p.finish();
  } catch (e) {
    return e;
  } finally {
    p.free();
  }
  return null;
}

describe('failures of the core', () => {
  it('a run that stops throws its typed message, rendered in zh by the catalogue', () => {
    const e = thrown(new Uint8Array());
    expect(e).toBeInstanceOf(Error);
    const f = failureOf(e);
    expect(f.code).toBe('run.no-header');
    expect(f.params).toEqual({ file: 'incl.csv' });
    expect(f.text).toBe('incl.csv: no header line');
    expect(failureText(f, 'zh')).toBe('incl.csv：没有表头行');
    expect(failureText(f, 'en')).toBe('incl.csv: no header line');
  });

  it('keeps the nested data: mixed time kinds name both files and translate the kinds', () => {
    const f = failureOf(thrown(readFileSync(`${SHARED}drives/mixed_formats/incl.csv`)));
    expect(f.code).toBe('run.mixed-time-kinds');
    expect(f.params?.ts_file).toBe('ts.csv');
    expect(f.params?.incl_file).toBe('incl.csv');
    const zh = failureText(f, 'zh');
    expect(zh.endsWith('两个日志必须使用同一种时间')).toBe(true);
    expect(zh).not.toMatch(/uses|times|both/);
  });

  it('crosses postMessage as data (an Error alone loses code and params there)', () => {
    const e = thrown(new Uint8Array());
    // structuredClone is what postMessage does to the worker's message
    const lost = structuredClone(e) as { code?: string };
    expect(lost.code).toBeUndefined();
    const back = fromWire(structuredClone({ type: 'error', id: 1, ...wire(e) }));
    expect(back).toBeInstanceOf(CoreError);
    expect(back.message).toBe('incl.csv: no header line');
    expect(messageOf(failureOf(back))).toEqual({ code: 'run.no-header', params: { file: 'incl.csv' } });
  });

  it('a failure not from the core is its text, as data', () => {
    const f = failureOf(new TypeError('Failed to fetch'));
    expect(f).toEqual({ text: 'Failed to fetch' });
    expect(failureText(f, 'zh')).toBe('Failed to fetch');
    expect(failureOf('cancelled')).toEqual({ text: 'cancelled' });
    expect(fromWire({}, 'no JSON export').message).toBe('no JSON export');
  });

  it("a failed cycle's status from its typed reason", () => {
    const reason = { code: 'cycle.no-usable-inclinometer', params: { prisms: 1 } };
    expect(errorStatus('error: 1 prism(s) and no usable inclinometer samples', reason, 'zh')).toBe('错误：1 个棱镜且没有可用的倾斜仪样本');
    expect(errorStatus('error: 1 prism(s) and no usable inclinometer samples', reason, 'en')).toBe('error: 1 prism(s) and no usable inclinometer samples');
    // a run saved by an older app has no reason: its text as it is
    expect(errorStatus('error: x', null, 'zh')).toBe('error: x');
  });
});
