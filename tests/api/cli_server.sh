#!/usr/bin/env bash
# cli_server.sh — `steerlab … --server URL` prints and writes what the same command prints and
# writes without it: the model list, a model's description (JSON), a run's table, its --json
# document and its --csv file; a daemon's refusal exits 2 with the daemon's message.
source "$(dirname "$0")/common.bash"
STEERLAB=${STEERLAB:?}
start_daemon --max-samples 1000
cmp_out() { # cmp_out DESCRIPTION ARGS...: the command with and without --server, stdout equal
  local what=$1; shift
  "$STEERLAB" "$@" >"$TMP/local" 2>"$TMP/local.err"; local a=$?
  "$STEERLAB" "$@" --server "$URL" >"$TMP/remote" 2>"$TMP/remote.err"; local b=$?
  check "$what: exit $a locally, $b with --server" test "$a" = 0 -a "$b" = 0
  check "$what: the same output" cmp -s "$TMP/local" "$TMP/remote"
}
cmp_out "models" models
cmp_out "models --json" models --json
cmp_out "describe --json" describe pull --json
cmp_out "run table" run stability --duration 1 --rate 20
cmp_out "run table with series" run stability --duration 1 --rate 20 --series --channels yaw_rate_deg_per_s
cmp_out "run --json --series" run pull --json --series
"$STEERLAB" run eps --duration 0.5 --rate 100 --csv "$TMP/l.csv" >/dev/null
"$STEERLAB" run eps --duration 0.5 --rate 100 --csv "$TMP/r.csv" --server "$URL" >/dev/null
check "run --csv: the same file" cmp -s "$TMP/l.csv" "$TMP/r.csv"
# The daemon's own limit (1,000 frames): refused there, exit 2 with its message.
"$STEERLAB" run stability --duration 100 --rate 100 --server "$URL" >/dev/null 2>"$TMP/err"; rc=$?
check "a run over the daemon's frame limit exits 2 (got $rc)" test "$rc" = 2
check "and prints the daemon's message" grep -q "1000" "$TMP/err"
finish
