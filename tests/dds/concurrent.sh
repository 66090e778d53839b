#!/usr/bin/env bash
# 10 concurrent requests from 2 participants (two bench processes, 5 runs each, written at
# once): every run done, with its own frames only — no lost, duplicated or crossed batches
# (each bench checks seq, frame indices, t_n = n/rate and the frame count per request id),
# and the two clients' runs of different models and rates are told apart.
source "$(dirname "$0")/common.bash"
start_daemon --workers 2 --queue 16
timeout -k 5 120 "$BENCH" --domain "$DDS_DOMAIN" run eps --count 5 --id ca --timeout 90 >"$TMP/a" 2>&1 &
a=$!
timeout -k 5 120 "$BENCH" --domain "$DDS_DOMAIN" run stability --duration 20 --rate 500 --count 5 --id cb --timeout 90 >"$TMP/b" 2>&1 &
b=$!
wait $a; ra=$?
wait $b; rb=$?
for x in a b; do
  f=$TMP/$x
  ok_runs=$(field ok "$f")
  if [ "$ok_runs" = 5 ]; then ok "participant $x: 5 of 5 runs done and continuous"
  else bad "participant $x: $ok_runs of 5 ok: $(head -c 600 "$f")"; fi
  faults=$(grep '^request=' "$f" | grep -c -v 'gaps=0 dups=0 misplaced=0 bad_times=0')
  [ "$faults" = 0 ] && ok "participant $x: no gap, duplicate, misplaced batch or wrong time" ||
    bad "participant $x: $faults runs with continuity faults"
done
[ $ra = 0 ] && [ $rb = 0 ] && ok "both benches exit 0" || bad "bench exits $ra $rb"
# Crossed frames would show as wrong counts: eps runs deliver 801 frames, stability 10001.
[ "$(grep -c 'frames=801 expected=801' "$TMP/a")" = 5 ] && ok "eps runs: 801 frames each" || bad "eps frame counts: $(grep -o 'frames=[0-9]*' "$TMP/a" | tr '\n' ' ')"
[ "$(grep -c 'frames=10001 expected=10001' "$TMP/b")" = 5 ] && ok "stability runs: 10001 frames each" || bad "stability frame counts: $(grep -o 'frames=[0-9]*' "$TMP/b" | tr '\n' ' ')"
# The runs went through the daemon's one job registry and pool: HTTP's /metrics counts them.
n=$(curl -s --max-time 10 "$URL/metrics" | awk '/^steerlab_run_duration_seconds_count/ {print $2}')
[ "${n:-0}" -ge 10 ] 2>/dev/null && ok "HTTP /metrics counts the $n DDS runs (one registry, one pool)" ||
  bad "HTTP /metrics run count '${n:-}' < 10"
stop_daemon || bad "steerlabd exit status $?"
finish
