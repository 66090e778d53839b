#!/usr/bin/env bash
# cli.sh — black-box runs of the built `steerlab` binary: success paths, every error class,
# exit codes (0 ok, 2 bad input with the message on stderr, 1 model failure).
set -u
bin=${STEERLAB:?STEERLAB must point at the steerlab binary}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failures=0
passes=0

# expect CODE STDERR_FRAGMENT -- ARGS...   (fragment "" = don't check stderr)
expect() {
  local code=$1 fragment=$2; shift 3
  "$bin" "$@" >"$tmp/out" 2>"$tmp/err"
  local got=$?
  if [ "$got" -ne "$code" ]; then
    echo "FAIL: steerlab $* exited $got, expected $code"; sed 's/^/  stderr: /' "$tmp/err"
    failures=$((failures + 1)); return
  fi
  if [ -n "$fragment" ] && ! grep -qF -- "$fragment" "$tmp/err"; then
    echo "FAIL: steerlab $*: stderr lacks '$fragment'"; sed 's/^/  stderr: /' "$tmp/err"
    failures=$((failures + 1)); return
  fi
  passes=$((passes + 1))
}

# expect_out FRAGMENT -- ARGS...   (exit 0 and stdout contains FRAGMENT)
expect_out() {
  local fragment=$1; shift 2
  if ! "$bin" "$@" >"$tmp/out" 2>"$tmp/err"; then
    echo "FAIL: steerlab $* failed"; sed 's/^/  stderr: /' "$tmp/err"
    failures=$((failures + 1)); return
  fi
  if ! grep -qF -- "$fragment" "$tmp/out"; then
    echo "FAIL: steerlab $*: stdout lacks '$fragment'"; head -c 400 "$tmp/out"; echo
    failures=$((failures + 1)); return
  fi
  passes=$((passes + 1))
}

# Listing and describing: every registered model, full tables.
expect_out "stability" -- models
expect_out '"params":[' -- models --json
models=$("$bin" models | awk '{print $1}')
for m in $models; do
  expect_out "\"name\":\"$m\"" -- describe "$m" --json
  expect_out "Parameters" -- describe "$m"
  expect_out "\"model\":\"$m\"" -- run "$m" --json
done

# Success paths of run.
expect_out '"metrics":{' -- run stability --json
expect_out '"series":{"t":[0,' -- run stability --json --series --duration 1 --rate 10
expect_out 'stable' -- run stability
expect_out '"speed_kph":100' -- run stability --set speed_kph=100 --json
"$bin" run stability --csv "$tmp/s.csv" --duration 1 --rate 10 >/dev/null 2>&1
lines=$(wc -l <"$tmp/s.csv" 2>/dev/null || echo 0)
if [ "$lines" -eq 12 ]; then passes=$((passes + 1)); else
  echo "FAIL: --csv wrote $lines lines, expected 12 (header + 11 frames)"; failures=$((failures + 1)); fi
echo '{"model":"stability","params":{"speed_kph":60},"output":{"duration_s":2}}' >"$tmp/p.json"
expect_out '"speed_kph":60' -- run stability --params "$tmp/p.json" --json
expect_out '"speed_kph":70' -- run stability --params "$tmp/p.json" --set speed_kph=70 --json

# Bad input: exit 2, the message names the problem.
expect 2 "speed_kph = 'abc' is not a number" -- run stability --set speed_kph=abc
expect 2 "speed_kph = 1e+09" -- run stability --set speed_kph=1e9
expect 2 "out of range" -- run stability --set speed_kph=1e9
expect 2 "unknown parameter 'no_such'" -- run stability --set no_such=1
expect 2 "closest: speed_kph" -- run stability --set speed=1
expect 2 "not of the form NAME=VALUE" -- run stability --set speed_kph
expect 2 "unknown model 'nope'" -- run nope
expect 2 "unknown model" -- describe nope
expect 2 "unknown command" -- frobnicate
expect 2 "unknown option" -- run stability --frob
expect 2 "needs a value" -- run stability --set
expect 2 "duration_s" -- run stability --duration -1
expect 2 "not a number" -- run stability --rate fast
expect 2 "unknown channel" -- run stability --channels nope
expect 2 "limit" -- run stability --duration 1e9 --rate 1000
echo '{"model":"stability","params":{"speed_kph":60,"speed_kph":61}}' >"$tmp/dup.json"
expect 2 "duplicate key" -- run stability --params "$tmp/dup.json"
echo '{"model":"stability",' >"$tmp/bad.json"
expect 2 "malformed JSON" -- run stability --params "$tmp/bad.json"
expect 2 "cannot open" -- run stability --params "$tmp/missing.json"
expect 2 "usage" --
# A per-run limit is bad input too (exit 2), naming the limit.
echo '{"model":"stability","output":{"max_steps":3}}' >"$tmp/steps.json"
expect 2 "max_steps" -- run stability --params "$tmp/steps.json"
expect 2 "cannot write" -- run stability --csv /nonexistent/dir/x.csv

echo "$passes passed, $failures failed"
[ "$failures" -eq 0 ]
