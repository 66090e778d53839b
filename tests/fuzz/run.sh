#!/usr/bin/env bash
# run.sh — builds the libFuzzer harnesses (clang, -DSL_FUZZ=ON, in BUILD, default build/fuzz)
# and runs each for SECONDS (default 60) on its corpus (tests/fuzz/corpus/<name>, in the
# repo; new inputs found go to BUILD/corpus/<name>, not the repo). Any crash, leak, sanitizer
# report or timeout (over 5 s for one input) fails the run and leaves the input in BUILD;
# add it to the corpus as a regression input. Prints executions per harness.
#   tests/fuzz/run.sh [SECONDS] [BUILD]
set -euo pipefail
SRC=$(cd "$(dirname "$0")/../.." && pwd)
SECS=${1:-60}
BUILD=${2:-$SRC/build/fuzz}
CC=clang CXX=clang++ cmake -S "$SRC" -B "$BUILD" -DSL_FUZZ=ON -DSL_WERROR=OFF \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$BUILD" -j"$(nproc)" >/dev/null
fails=0
for src in "$SRC"/tests/fuzz/fuzz_*.c; do
  name=$(basename "$src" .c)
  corpus=${name#fuzz_}
  mkdir -p "$BUILD/corpus/$corpus" "$BUILD/artifacts/$corpus"
  log=$BUILD/$name.log
  if ASAN_OPTIONS=detect_leaks=1 "$BUILD/tests/fuzz/$name" -max_total_time="$SECS" -timeout=5 \
      -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 \
      -artifact_prefix="$BUILD/artifacts/$corpus/" \
      "$BUILD/corpus/$corpus" "$SRC/tests/fuzz/corpus/$corpus" >"$log" 2>&1; then
    execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
    echo "fuzz: $name ok: ${execs:-?} executions in ${SECS} s"
  else
    echo "fuzz: $name FAILED (log $log, inputs in $BUILD/artifacts/$corpus):"
    tail -30 "$log"
    fails=$((fails + 1))
  fi
done
echo "fuzz: $(ls "$SRC"/tests/fuzz/fuzz_*.c | wc -l) harnesses, $fails failed"
[ "$fails" = 0 ]
