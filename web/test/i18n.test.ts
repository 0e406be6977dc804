import { describe, it, expect } from 'vitest';
import { DICTS, t, setLang, detectLang, fmt, type Key } from '../src/i18n';

describe('i18n', () => {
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

import { coreText } from '../src/i18n';
describe('core messages in zh (one place, typed reasons pending)', () => {
  it('translates the paper example\'s rejection reasons and keeps the data', () => {
    expect(coreText("unknown prism 'P9'", 'zh')).toBe("未知棱镜 'P9'");
    expect(coreText("non-finite value 'NaN'", 'zh')).toBe("非有限数值 'NaN'");
    expect(coreText('time 2025-09-16T08:05:08.1Z is earlier than the previous accepted row', 'zh')).toBe('时间 2025-09-16T08:05:08.1Z 早于上一条已接受的行');
    expect(coreText("unparsable number 'abc'", 'zh')).toBe("无法解析的数字 'abc'");
  });
  it('nested messages and cycle statuses', () => {
    expect(coreText('error: 1 prism(s) and no usable inclinometer samples', 'zh')).toBe('错误：1 个棱镜且没有可用的倾斜仪样本');
    expect(coreText("axis.xml:3: invalid XML: unexpected end", 'zh')).toBe('axis.xml:3：无效的 XML：unexpected end');
    expect(coreText('Gauss-Newton did not converge in 0 iterations', 'zh')).toBe('高斯-牛顿迭代 0 次未收敛');
  });
  it('English stays as the core wrote it; unknown text passes through', () => {
    expect(coreText("unknown prism 'P9'", 'en')).toBe("unknown prism 'P9'");
    expect(coreText('something new', 'zh')).toBe('something new');
  });
});
