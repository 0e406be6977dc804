import { describe, it, expect, beforeAll } from 'vitest';
import { DICTS, t, setLang, loadLang, addTexts, detectLang, fmt, type Key } from '../src/i18n';
import { ZH } from '../src/i18n-zh';
import { IMPORT_EN, IMPORT_ZH } from '../src/i18n-import';

// first: the Chinese base texts are a chunk of their own (i18n-zh.ts), there once loaded
it('gives the Chinese texts once loadLang has loaded them, English before', async () => {
  expect(t('tab.logs', undefined, 'zh')).toBe('Logs');
  expect(DICTS.zh['tab.logs']).toBeUndefined();
  await loadLang('en');
  expect(t('tab.logs', undefined, 'zh')).toBe('Logs');
  await loadLang('zh');
  expect(t('tab.logs', undefined, 'zh')).toBe('日志');
  // every base text arrived
  for (const [k, v] of Object.entries(ZH)) expect(DICTS.zh[k as Key]).toBe(v);
  // the import preview's texts come with its chunk (view-logs-parts.ts calls addTexts)
  expect(t('imp.close', undefined, 'en')).toBe('imp.close');
  addTexts({ en: IMPORT_EN, zh: IMPORT_ZH });
  expect(t('imp.close', undefined, 'en')).toBe('Close the preview');
  expect(t('imp.close', undefined, 'zh')).toBe('关闭预览');
});

describe('i18n', () => {
  beforeAll(async () => {
    await loadLang('zh');
    addTexts({ en: IMPORT_EN, zh: IMPORT_ZH });
  });
  it('has every key in both languages, with the same placeholders', () => {
    const en = Object.keys(DICTS.en) as Key[];
    expect(Object.keys(DICTS.zh).sort()).toEqual([...en].sort());
    for (const k of en) {
      const ph = (s: string) => (s.match(/\{\w+\}/g) ?? []).sort();
      expect(ph(DICTS.zh[k]), k).toEqual(ph(DICTS.en[k]));
      expect(DICTS.zh[k].length, k).toBeGreaterThan(0);
    }
  });
  it('keeps the exact English accessible names', () => {
    setLang('en');
    expect(t('project.file')).toBe('Project file');
    expect(t('logs.ts')).toBe('Total station log');
    expect(t('logs.incl')).toBe('Inclinometer log');
    expect(t('logs.solve')).toBe('Solve');
    expect(t('results.table')).toBe('Cycle results');
    expect(t('export.results')).toBe('Download results CSV');
    expect(t('export.residuals')).toBe('Download residuals CSV');
    expect(t('export.report')).toBe('Download report');
    expect(t('action.newProject')).toBe('New project');
    expect(t('export.clear')).toBe('Clear all data');
  });
  it('interpolates and switches', () => {
    setLang('zh');
    expect(t('logs.done', { n: 60, s: '0.50' })).toBe('已解算 60 个周期，用时 0.50 秒。');
    setLang('en');
    expect(t('logs.done', { n: 60, s: '0.50' })).toBe('Solved 60 cycles in 0.50 s.');
    expect(t('results.residuals', { c: '32' }, 'zh')).toBe('周期 32 的残差');
  });
  it('detects the language: stored first, then the browser', () => {
    expect(detectLang('zh', 'en-US')).toBe('zh');
    expect(detectLang(null, 'zh-CN')).toBe('zh');
    expect(detectLang(null, 'de-DE')).toBe('en');
    expect(detectLang('xx', undefined)).toBe('en');
  });
  it('formats numbers with a decimal point whatever the language', () => {
    expect(fmt(1.23456, 3)).toBe('1.235');
    expect(fmt(null, 3)).toBe('');
    expect(fmt(NaN, 2)).toBe('');
  });
});
