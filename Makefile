# ShieldPose build and test entry points. Every recipe installs what it needs, idempotently.
SHELL := /bin/bash
.SHELLFLAGS := -euo pipefail -c
.DEFAULT_GOAL := help

CARGO ?= cargo
export NO_COLOR := 1
# Version of the wasm-bindgen crate in Cargo.lock: the CLI must be exactly this version.
WASM_BINDGEN_VERSION = $(shell awk '/^name = "wasm-bindgen"$$/ {getline; gsub(/version = |"/, ""); print; exit}' Cargo.lock)
WASM_TARGET := wasm32-unknown-unknown

.PHONY: help setup setup-rust setup-browser test test-rust test-wasm lint bench wasm wasm-node

help:
	@echo "make serve   build the app and serve it on http://127.0.0.1:8080/"
	@echo "make test    run every test suite (installs what is missing)"
	@echo "make setup   install the toolchain pieces (wasm target, wasm-bindgen CLI, npm, chromium)"
	@echo "make bench   criterion benchmarks and the wasm benchmark under Node"
	@echo "make bench-month  end-to-end throughput and peak RSS on a simulated 30-day drive"
	@echo "make bench-web    browser timings (100 MB log, first result): printed and recorded, not asserted"
	@echo "make fuzz    run each cargo-fuzz target for FUZZ_SECONDS (default 60)"

Cargo.lock:
	$(CARGO) generate-lockfile

## Rust side: wasm target, the wasm-bindgen CLI of exactly the locked version, and wasm-pack
## (which then finds that wasm-bindgen on PATH and downloads nothing: see WASM_PACK below).
setup-rust: Cargo.lock
	@rustup target list --installed | grep -qx $(WASM_TARGET) || rustup target add $(WASM_TARGET)
	@if [ "$$(wasm-bindgen --version 2>/dev/null | awk '{print $$2}')" != "$(WASM_BINDGEN_VERSION)" ]; then \
	  echo "installing wasm-bindgen-cli $(WASM_BINDGEN_VERSION) (about 4 min)"; \
	  $(CARGO) install wasm-bindgen-cli --version $(WASM_BINDGEN_VERSION) --force; \
	fi
	@if ! wasm-pack --version >/dev/null 2>&1; then \
	  echo "installing wasm-pack (about 4 min)"; \
	  $(CARGO) install wasm-pack --locked; \
	fi

## Debian's chromium for the browser tests (never a test tool's own browser download).
setup-browser:
	@if [ ! -x /usr/bin/chromium ]; then \
	  echo "installing Debian's chromium (about 70 s)"; \
	  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null; \
	fi

setup: setup-rust setup-browser $(if $(wildcard web/web.mk),web-setup)

## The wasm module for the browser (web/pkg) and for Node (target/wasm-node), built by wasm-pack
## offline: `--mode no-install` makes it use the wasm-bindgen on PATH (installed above, the
## version of Cargo.lock) and never download one; `--no-opt` (and `wasm-opt = false` in
## crate/Cargo.toml) skips its binaryen download: wasm-opt comes from npm's binaryen
## (web/node_modules). Its own cache stays in target/ (WASM_PACK_CACHE). The `wasm` profile
## (Cargo.toml) builds the crate at opt-level 2 (dependencies at "z") and panics aborting.
WASM_PACK = WASM_PACK_CACHE=$(CURDIR)/target/wasm-pack-cache wasm-pack
WASM_PACK_BUILD = $(WASM_PACK) build crate --mode no-install --no-opt --no-pack --profile wasm --out-name shieldpose
WASM_OPT_FLAGS = -Oz --enable-bulk-memory --enable-nontrapping-float-to-int --enable-sign-ext --enable-mutable-globals --enable-simd

# The production module: no `dev-tools` feature (no `simulate`, no `benchmarkCycle`).
# Two modules from the same crate (docs/performance.md "the lazy module"): the hot one (web/pkg,
# loaded at start: a run) and the cold one (web/pkg-cold, loaded on first need: report, JSON
# export, axis readers, calibration check).
wasm: setup-rust
	$(WASM_PACK_BUILD) --target web --out-dir ../web/pkg -- --no-default-features --features hot
	$(WASM_PACK) build crate --mode no-install --no-opt --no-pack --profile wasm --out-name shieldpose_cold --target web --out-dir ../web/pkg-cold -- --no-default-features --features cold
	@rm -f web/pkg/.gitignore web/pkg-cold/.gitignore
	@if [ -x web/node_modules/.bin/wasm-opt ]; then \
	  web/node_modules/.bin/wasm-opt $(WASM_OPT_FLAGS) web/pkg/shieldpose_bg.wasm -o web/pkg/shieldpose_bg.wasm; \
	  web/node_modules/.bin/wasm-opt $(WASM_OPT_FLAGS) web/pkg-cold/shieldpose_cold_bg.wasm -o web/pkg-cold/shieldpose_cold_bg.wasm; fi

# The Node module of the tests and benchmarks (tests/*.mjs): with the `dev-tools` feature.
wasm-node: setup-rust
	$(WASM_PACK_BUILD) --target nodejs --out-dir ../target/wasm-node -- --no-default-features --features dev-tools
	@rm -f target/wasm-node/.gitignore

test-rust:
	$(CARGO) test --workspace

## Formatting and lints: part of `make test` (CI fails on an unformatted file or a warning).
lint:
	$(CARGO) fmt --all --check
	cd fuzz && $(CARGO) fmt --check
	$(CARGO) clippy --workspace --all-targets -- -D warnings

# wasm-bindgen-test under Node (the runner from PATH, as wasm-bindgen).
test-wasm: setup-rust wasm-node
	$(WASM_PACK) test --node --mode no-install crate --no-default-features --features dev-tools --test wasm --test drives_wasm --test wasm_inspect --test wasm_project --test wasm_split --test reader_lines
	$(WASM_PACK) test --node --mode no-install crate --no-default-features --features hot --test wasm_split --test wasm_project
	$(WASM_PACK) test --node --mode no-install crate --no-default-features --features cold --test wasm_split --test wasm_inspect
	$(CARGO) build --release -p shieldpose --bin shieldpose
	node --test tests/wasm_native.test.mjs
	node --test tests/wasm_native_pipeline.test.mjs

test: setup-rust lint test-rust test-wasm $(if $(wildcard web/web.mk),setup-browser web-test)

## A simulated 30-day drive through `shieldpose solve`: MB/s, peak RSS, csv-parse baseline.
bench-month: wasm-node
	tests/bench_month.sh

bench: wasm-node
	$(CARGO) bench -p shieldpose
	node tests/bench_wasm.mjs

-include web/web.mk
-include fuzz/fuzz.mk
