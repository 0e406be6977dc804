# ShieldPose build and test entry points. Every recipe installs what it needs, idempotently.
SHELL := /bin/bash
.SHELLFLAGS := -euo pipefail -c
.DEFAULT_GOAL := help

CARGO ?= cargo
export NO_COLOR := 1
# Version of the wasm-bindgen crate in Cargo.lock: the CLI must be exactly this version.
WASM_BINDGEN_VERSION = $(shell awk '/^name = "wasm-bindgen"$$/ {getline; gsub(/version = |"/, ""); print; exit}' Cargo.lock)
WASM_TARGET := wasm32-unknown-unknown
WASM_OUT := target/$(WASM_TARGET)/wasm/shieldpose.wasm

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

## Rust side: wasm target and the wasm-bindgen CLI of exactly the locked version.
setup-rust: Cargo.lock
	@rustup target list --installed | grep -qx $(WASM_TARGET) || rustup target add $(WASM_TARGET)
	@if [ "$$(wasm-bindgen --version 2>/dev/null | awk '{print $$2}')" != "$(WASM_BINDGEN_VERSION)" ]; then \
	  echo "installing wasm-bindgen-cli $(WASM_BINDGEN_VERSION) (about 4 min)"; \
	  $(CARGO) install wasm-bindgen-cli --version $(WASM_BINDGEN_VERSION) --force; \
	fi

## Debian's chromium for the browser tests (never a test tool's own browser download).
setup-browser:
	@if [ ! -x /usr/bin/chromium ]; then \
	  echo "installing Debian's chromium (about 70 s)"; \
	  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null; \
	fi

setup: setup-rust setup-browser $(if $(wildcard web/web.mk),web-setup)

## The wasm module for the browser (web/pkg) and for Node (target/wasm-node).
wasm: setup-rust
	$(CARGO) build --lib --profile wasm --target $(WASM_TARGET) --no-default-features -p shieldpose
	wasm-bindgen --target web --out-dir web/pkg $(WASM_OUT)
	@if [ -x web/node_modules/.bin/wasm-opt ]; then \
	  web/node_modules/.bin/wasm-opt -Oz --enable-bulk-memory --enable-nontrapping-float-to-int --enable-sign-ext --enable-mutable-globals \
	    web/pkg/shieldpose_bg.wasm -o web/pkg/shieldpose_bg.wasm; fi

# The Node build adds the `bench` feature (the `benchmarkCycle` export); the web one has no such export.
wasm-node: setup-rust
	$(CARGO) build --lib --profile wasm --target $(WASM_TARGET) --no-default-features --features bench -p shieldpose
	wasm-bindgen --target nodejs --out-dir target/wasm-node $(WASM_OUT)

test-rust:
	$(CARGO) test --workspace

## Formatting and lints: part of `make test` (CI fails on an unformatted file or a warning).
lint:
	$(CARGO) fmt --all --check
	cd fuzz && $(CARGO) fmt --check
	$(CARGO) clippy --workspace --all-targets -- -D warnings

test-wasm: setup-rust wasm-node
	$(CARGO) test -p shieldpose --target $(WASM_TARGET) --no-default-features --test wasm --test drives_wasm --test wasm_inspect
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
