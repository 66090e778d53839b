#!/usr/bin/env bash
# connections.sh — issue 15 finding 4: trickling clients cannot lock others out.
#   1. 128 loopback connections trickle a header byte every 0.5 s (never finishing): a normal
#      client and /healthz are still answered (the per-client limit no longer counts every
#      loopback client as one), and each trickler is cut once --request-timeout has passed
#      (not before), although it kept sending within the idle --timeout.
#   2. The table full of tricklers (--max-connections 32): newcomers evict the oldest
#      still-arriving request, so /healthz and a run are answered.
#   3. The table full of long streams (nothing to evict): /healthz is answered from the
#      reserve, any other request there gets 503.
# Bounded: each trickler phase at most 20 s, every curl has --max-time.
. "$(dirname "$0")/common.bash"
TRICKLE="python3 $(dirname "$0")/trickle.py"

# wait_file FILE: until it exists (bounded, 20 s).
wait_file() { for _ in $(seq 1 400); do [ -s "$1" ] && return 0; sleep 0.05; done; return 1; }

# -- 1. 128 tricklers, default connection limits, a 2 s request deadline
start_daemon --request-timeout 2 --timeout 30
$TRICKLE "$PORT" 128 0.5 20 "$TMP/ready1" "$TMP/out1" &
tp=$!
check "128 trickling connections opened" wait_file "$TMP/ready1"
check "... all 128 accepted" test "$(cat "$TMP/ready1")" = 128
expect_status "/healthz beside 128 tricklers" 200 GET /healthz
expect_status "a run beside 128 tricklers" 200 POST /v1/runs '{"model":"pull"}'
wait "$tp"
check "every trickler was cut" jq -e '.open_at_end == 0 and (.cut_after_s | length) == 128' "$TMP/out1"
check "... not before the 2 s deadline" jq -e '[.cut_after_s[] | select(. < 1.9)] | length == 0' "$TMP/out1"
check "... and at most 12 s after it" jq -e '[.cut_after_s[] | select(. > 14)] | length == 0' "$TMP/out1"
check "the cut is logged" grep -q 'msg=connections_cut reason=request_timeout' "$LOG"
expect_status "/healthz after the tricklers" 200 GET /healthz
stop_daemon

# -- 2. a full table of tricklers: the oldest arriving request gives way
start_daemon --max-connections 32 --request-timeout 10
$TRICKLE "$PORT" 128 0.5 4 "$TMP/ready2" "$TMP/out2" &
tp=$!
check "128 tricklers against 32 slots" wait_file "$TMP/ready2"
expect_status "/healthz with the table full of tricklers" 200 GET /healthz
expect_status "a run with the table full of tricklers" 200 POST /v1/runs '{"model":"pull"}'
wait "$tp"
# Within 4 s, long before their 10 s deadline: all but the table's 32 gave way to newcomers.
check "the oldest tricklers were evicted" jq -e '(.cut_after_s | length) >= 128 - 32 and .open_at_end <= 32' "$TMP/out2"
stop_daemon

# -- 3. a table full of streams: the reserve answers /healthz only
start_daemon --max-connections 4 --workers 4
body=$(long_body 30)
for i in 1 2 3 4; do
  curl -s -N --max-time 30 -H 'Accept: application/x-ndjson' -H 'Content-Type: application/json' \
    --data-binary "$body" "$URL/v1/runs" >"$TMP/stream$i" &
  PIDS+=("$!")
done
for i in 1 2 3 4; do check "stream $i started" wait_file "$TMP/stream$i"; done
expect_status "/healthz from the reserve" 200 GET /healthz
expect_status "another route from the reserve: 503" 503 GET /v1/models
stop_daemon
finish
