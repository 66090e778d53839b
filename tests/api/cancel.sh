#!/usr/bin/env bash
# cancel.sh — cancellation and admission: a streaming client that disconnects cancels its
# run (and how promptly: the client measures disconnect → run end from the run's finished_s);
# DELETE cancels a running run, a queued run (it never starts) and a waiting POST (which
# then answers 499); a full queue answers 429 with Retry-After; connections per client and
# the idle timeout are enforced.
. "$(dirname "$0")/common.bash"
start_daemon --workers 1 --queue 1
M=$(curl -s --max-time 10 "$URL/v1/models" | jq -r '.models[0].name')
RATE=$(curl -s --max-time 10 "$URL/v1/models/$M" | jq -r '.default_sample_rate_hz')
DUR=$(jq -n --argjson r "$RATE" '4000000 / $r')

# disconnect cancels (5 times; the latency is printed)
for i in 1 2 3 4 5; do
  if "$CLIENT" -p "$PORT" -m "$M" -d "$DUR" -k 2000 -t 30 >"$TMP/k.out" 2>&1; then
    ok "disconnect $i cancels the run: $(grep '^{' "$TMP/k.out" | jq -r '"\(.id) \(.state), disconnect to end \(.disconnect_to_end_ms) ms"')"
  else
    bad "disconnect $i: $(cat "$TMP/k.out")"
  fi
done
check "the server logs the cancel latency" grep -q 'state=canceled.*cancel_latency_ms=' "$LOG"

# DELETE a running run; DELETE a queued one; 429 when the queue (1) is full
LONG=$(long_body 30)
expect_status "async run A" 202 POST '/v1/runs?wait=false' "$LONG"
A=$(jq -r .id "$TMP/body")
check "202 names the run and its Location" test "$(header Location)" = "/v1/runs/$A"
check "A runs" wait_state "$A" running
expect_status "async run B (queued)" 202 POST '/v1/runs?wait=false' "$LONG"
B=$(jq -r .id "$TMP/body")
expect_status "run C over a full queue" 429 POST '/v1/runs?wait=false' "$LONG"
check "429 says busy" jq -e '.error.code == "busy"' "$TMP/body"
check "429 carries Retry-After" grep -qi '^Retry-After: [0-9]' "$TMP/headers"
expect_status "a waiting POST over a full queue" 429 POST /v1/runs "$LONG"
expect_status "a stream over a full queue" 429 POST /v1/runs "$LONG" -H 'Accept: application/x-ndjson'
check "B is queued" bash -c "curl -s '$URL/v1/runs/$B' | jq -e '.state == \"queued\"'"
expect_status "DELETE queued B" 202 DELETE "/v1/runs/$B"
expect_status "DELETE running A" 202 DELETE "/v1/runs/$A"
check "A ends canceled" wait_state "$A" canceled
check "A's error is canceled" bash -c "curl -s '$URL/v1/runs/$A' | jq -e '.error.code == \"canceled\"'"
check "B ends canceled without starting" wait_state "$B" canceled
check "B never started" bash -c "curl -s '$URL/v1/runs/$B' | jq -e '.started_s == null'"
expect_status "the queue has room again" 200 POST /v1/runs "{\"model\":\"$M\",\"output\":{\"duration_s\":1}}"

# a POST waiting for its result answers 499 when its run is canceled (ids are sequential:
# the next run after the last one answered is r-<last+1>)
LAST=$(header X-Run-Id)
NEXT=r-$(( ${LAST#r-} + 1 ))
(for _ in $(seq 1 100); do
   [ "$(curl -s --max-time 2 "$URL/v1/runs/$NEXT" | jq -r .state)" = running ] && break; sleep 0.05
 done
 curl -s --max-time 5 -X DELETE "$URL/v1/runs/$NEXT" >/dev/null) &
DEL=$!
code=$(http POST /v1/runs "$LONG")
wait "$DEL"
check "waiting POST answered 499 after DELETE (got $code)" test "$code" = 499
check "499 body says canceled" jq -e '.error.code == "canceled"' "$TMP/body"
check "429s are counted" bash -c "curl -s '$URL/metrics' | grep -q 'status=\"429\"'"
stop_daemon; rc=$?
check "SIGTERM exits 0" test "$rc" = 0

# connections per client, idle timeout
start_daemon --max-conn-per-client 3 --timeout 1
exec 3<>"/dev/tcp/127.0.0.1/$PORT" 4<>"/dev/tcp/127.0.0.1/$PORT" 5<>"/dev/tcp/127.0.0.1/$PORT"
sleep 0.2
code=$(curl -s --max-time 5 -o /dev/null -w '%{http_code}' "$URL/healthz")
# On loopback every client is 127.0.0.1, so the per-address limit does not apply there (each
# connection counts alone, bounded by --request-timeout; tests/api/connections.sh).
check "3 idle loopback connections do not lock a 4th out (got '$code')" test "$code" = 200
exec 3>&- 4>&- 5>&-
sleep 0.3
expect_status "after closing them, a connection works" 200 GET /healthz
exec 6<>"/dev/tcp/127.0.0.1/$PORT"
printf 'POST /v1/runs HTTP/1.1\r\nHost: x\r\n' >&6  # an unfinished request
start=$(date +%s.%N)
timeout 10 cat <&6 >/dev/null
took=$(since "$start")
exec 6>&-
check "an idle half-sent request is closed by --timeout 1 (after ${took}s)" less_than "$took" 5
stop_daemon; rc=$?
check "SIGTERM exits 0" test "$rc" = 0
check "no sanitizer report" bash -c "! grep -q 'Sanitizer' $TMP/*.log"
finish
