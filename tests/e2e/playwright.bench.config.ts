// `make bench-web`: the browser timings (tests/e2e/perf.bench.ts). They print and record numbers
// (test-results/bench-web.json) and assert none: a loaded machine must not fail a correct change.
import { defineConfig } from '@playwright/test';
import base from './playwright.config';

export default defineConfig({
  ...base,
  testMatch: '**/*.bench.ts',
  timeout: 600_000,
});
