## Fuzzing (cargo-fuzz, nightly): included from the root Makefile.
##   make fuzz                          every target for FUZZ_SECONDS (default 60) each
##   make fuzz FUZZ_TARGETS=design_axis FUZZ_SECONDS=300
## New inputs go to fuzz/corpus/<target>/ (not committed), seeds are in fuzz/seeds/<target>/,
## crashes land in fuzz/artifacts/<target>/. A fixed crash input goes into
## fuzz/regressions/<target>/, which `cargo test` (crate/tests/fuzz_regressions.rs) replays.
CARGO ?= cargo
FUZZ_SECONDS ?= 60
FUZZ_RSS_MB ?= 2048
# No single allocation of more than this (issue 8: no input may allocate more than 200 MB).
FUZZ_MALLOC_MB ?= 200
FUZZ_TARGETS ?= total_station_log inclinometer_log project_json design_axis
FUZZ_TOOLCHAIN ?= nightly

.PHONY: fuzz fuzz-setup

fuzz-setup:
	@rustup toolchain list | grep -q '^$(FUZZ_TOOLCHAIN)' || rustup toolchain install $(FUZZ_TOOLCHAIN) --profile minimal
	@$(CARGO) fuzz --version >/dev/null 2>&1 || $(CARGO) install cargo-fuzz --locked

fuzz: fuzz-setup
	@cd fuzz && for t in $(FUZZ_TARGETS); do \
	  mkdir -p corpus/$$t; \
	  echo "== fuzz $$t for $(FUZZ_SECONDS) s"; \
	  $(CARGO) +$(FUZZ_TOOLCHAIN) fuzz run --debug-assertions $$t corpus/$$t seeds/$$t -- \
	    -max_total_time=$(FUZZ_SECONDS) -rss_limit_mb=$(FUZZ_RSS_MB) -malloc_limit_mb=$(FUZZ_MALLOC_MB) -timeout=2 -print_final_stats=1 || exit 1; \
	done
