#!/usr/bin/env bash
# Month-long drive throughput benchmark (run by `make bench-month`).
#
# 1. `shieldpose simulate` writes a 30-day drive (86 400 cycles 30 s apart, 3 prisms, 10 Hz
#    inclinometer ≈ 10 M rows, ≈ 420 MB) into $CARGO_TARGET_DIR/bench-month (kept between runs).
# 2. `shieldpose solve` runs end to end under /usr/bin/time -v: wall time, MB/s of input
#    (ts.csv + incl.csv), peak RSS.
# 3. `examples/parse_baseline.rs` only parses the same two files with the csv crate.
# Targets: >= 150 MB/s, peak RSS <= 150 MB, >= half the csv-parse speed. Misses are printed;
# STRICT=1 makes them a non-zero exit. CYCLES=N picks another drive size. On a shared machine
# the wall time depends on the load: the CPU time (user + sys) is printed too.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
CARGO=${CARGO:-cargo}
TARGET=${CARGO_TARGET_DIR:-$ROOT/target}
CYCLES=${CYCLES:-86400}
DIR=$TARGET/bench-month/c$CYCLES
mkdir -p "$DIR"

if ! /usr/bin/time -v true >/dev/null 2>&1; then
  echo "installing GNU time (Debian package 'time')"
  { apt-get update -qq && apt-get install -y -qq time; } >/dev/null
fi

(cd "$ROOT" && $CARGO build --release -q -p shieldpose --bin shieldpose --example parse_baseline)
BIN=$TARGET/release/shieldpose
BASE=$TARGET/release/examples/parse_baseline

if [ ! -f "$DIR/.complete" ]; then
  echo "simulating $CYCLES cycles into $DIR"
  /usr/bin/time -f "simulate: %e s, peak RSS %M KB" "$BIN" simulate --out "$DIR" --cycles "$CYCLES" --seed 1 \
    --blunders 100 --bad-rows 60 --dropouts 0.01
  touch "$DIR/.complete"
fi

BYTES=$(( $(stat -c %s "$DIR/ts.csv") + $(stat -c %s "$DIR/incl.csv") ))
# Warm the page cache so both runs read from memory.
cat "$DIR/ts.csv" "$DIR/incl.csv" > /dev/null

cd "$DIR"
/usr/bin/time -v "$BIN" solve --project project.json --total-station ts.csv --inclinometer incl.csv \
  --out results.csv --residuals residuals.csv 2> solve.stderr
WALL=$(awk -F': ' '/Elapsed \(wall clock\)/ {n=split($2,a,":"); s=0; for(i=1;i<=n;i++) s=s*60+a[i]; print s}' solve.stderr)
RSS_KB=$(awk -F': ' '/Maximum resident set size/ {print $2}' solve.stderr)
CPU=$(awk -F': ' '/User time|System time/ {s+=$2} END {print s}' solve.stderr)
grep -E "rows read" solve.stderr | sed 's/^/  /'

BASELINE=$("$BASE" ts.csv incl.csv)
echo "$BASELINE" | sed 's/^/  baseline /'
BASE_MBS=$(echo "$BASELINE" | awk '/^total:/ {print $(NF-1)}')

awk -v b="$BYTES" -v w="$WALL" -v cpu="$CPU" -v r="$RSS_KB" -v base="$BASE_MBS" -v strict="${STRICT:-0}" 'BEGIN {
  mbs = b / 1e6 / w; rss = r / 1024; ratio = mbs / base; miss = 0
  printf "input %.1f MB, solve %.2f s wall (%.2f s CPU): %.1f MB/s (%.1f MB/s per CPU second), peak RSS %.1f MB; csv-parse baseline %.1f MB/s (ratio %.2f)\n", b/1e6, w, cpu, mbs, b/1e6/cpu, rss, base, ratio
  if (mbs < 150)   { print "MISS: throughput below 150 MB/s"; miss = 1 }
  if (rss > 150)   { print "MISS: peak RSS above 150 MB"; miss = 1 }
  if (ratio < 0.5) { print "MISS: below half the csv-parse speed"; miss = 1 }
  if (!miss) print "all targets met"
  exit (miss && strict == 1) ? 1 : 0
}'
