# Web app (web/, static/, tests/e2e/). Included by the root Makefile; paths are relative to the
# repository root. Needs web/pkg and web/pkg-cold from `make wasm` (wasm-pack --target web output).
.PHONY: web-setup web-build serve web-test web-unit web-e2e web-clean web-cli bench-web bench-report

WEB_NPM_STAMP := web/node_modules/.package-lock.json
WEB_PORT ?= 8080

# npm ci only when the lock file is newer than the installed tree (idempotent).
web-setup: $(WEB_NPM_STAMP) tests/e2e/node_modules

$(WEB_NPM_STAMP): web/package-lock.json web/package.json
	cd web && npm ci --no-audit --no-fund
	@touch $(WEB_NPM_STAMP)

# Playwright loads the specs from tests/e2e: let them resolve web/'s dev dependencies.
tests/e2e/node_modules:
	ln -sfn ../../web/node_modules tests/e2e/node_modules

# web/pkg comes from the root Makefile's `wasm` target (after web-setup, so that its wasm-opt from
# the npm binaryen package is there); rebuilt when the crate changes.
WEB_CRATE_SOURCES := $(shell find crate/src -name '*.rs' 2>/dev/null) crate/Cargo.toml Cargo.lock
web/pkg/shieldpose_bg.wasm: $(WEB_CRATE_SOURCES) | web-setup
	$(MAKE) wasm
	@touch web/pkg/shieldpose_bg.wasm web/pkg/shieldpose.js web/pkg-cold/shieldpose_cold_bg.wasm
web/pkg/shieldpose.js: web/pkg/shieldpose_bg.wasm
# the cold module comes from the same `make wasm` (rebuilt here only when it is missing or older)
web/pkg-cold/shieldpose_cold_bg.wasm: $(WEB_CRATE_SOURCES) | web-setup
	$(MAKE) wasm
	@touch web/pkg/shieldpose_bg.wasm web/pkg/shieldpose.js web/pkg-cold/shieldpose_cold_bg.wasm

# dist/ (the PWA) and dist/shieldpose-offline.html (single file, both wasm modules inlined); checks
# the bundle budget (web/scripts/budget.mjs, gzip): the first page load (JS+CSS+hot wasm) <= 355 KB,
# issue 12's target 330 KB not met (354.7 KB); everything with the lazily loaded cold module
# (web/pkg-cold: report, JSON export, axis readers, calibration, import preview) and the app's
# lazily loaded chunks <= 935 KB (docs/performance.md "the lazy module", "Round 2 session 4: the
# first load", "Round 2 session 5: the first load").
web-build: web-setup web/pkg/shieldpose_bg.wasm web/pkg/shieldpose.js web/pkg-cold/shieldpose_cold_bg.wasm
	@bash -euo pipefail -c 'cd web && NO_COLOR=1 npm run --silent build'

serve: web-build
	@echo "ShieldPose: http://127.0.0.1:$(WEB_PORT)/"
	cd web && ./node_modules/.bin/sirv ../dist --host 127.0.0.1 --port $(WEB_PORT)

web-unit: web-setup
	@bash -euo pipefail -c 'cd web && NO_COLOR=1 ./node_modules/.bin/vitest run'

# The native CLI: tests/e2e/large.spec.ts compares the app's downloads with its output.
web-cli:
	$(CARGO) build --release -p shieldpose --bin shieldpose

web-e2e: web-build web-cli
	@bash -euo pipefail -c 'cd web && NO_COLOR=1 ./node_modules/.bin/playwright test -c ../tests/e2e/playwright.config.ts'

# Vitest unit tests, then Playwright (Debian chromium, /usr/bin/chromium) against dist/.
web-test: web-build web-cli
	@bash -euo pipefail -c 'cd web && NO_COLOR=1 ./node_modules/.bin/vitest run && NO_COLOR=1 ./node_modules/.bin/playwright test -c ../tests/e2e/playwright.config.ts'

# The browser timings (tests/e2e/perf.bench.ts): a 100 MB inclinometer log (22000 cycles) and the
# first result at first start. Prints `[perf]` lines and appends them to test-results/bench-web.json;
# asserts no time. E2E_BIG_DIR=/tmp/big reuses a simulated drive, E2E_BENCH_REPEAT=n runs n times,
# E2E_BENCH_WORKERS=2 only the two-worker run (docs/performance.md "the run's flow").
bench-web: web-build web-cli
	@bash -euo pipefail -c 'cd web && NO_COLOR=1 ./node_modules/.bin/playwright test -c ../tests/e2e/playwright.bench.config.ts'

# The HTML report of an 86 400-cycle run (its size, the time Chromium takes to open it) and the
# printed report at A4 in en and zh (screenshots under test-results/screenshots/); tests/e2e/report.bench.ts.
# Prints `[perf]` lines (also into test-results/bench-web.json); asserts no time.
bench-report: web-setup web-cli
	@bash -euo pipefail -c 'cd web && NO_COLOR=1 ./node_modules/.bin/playwright test -c ../tests/e2e/playwright.bench.config.ts report.bench.ts'

web-clean:
	rm -rf dist dist-single test-results
