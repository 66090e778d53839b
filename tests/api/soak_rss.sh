#!/usr/bin/env bash
# soak_rss.sh — memory is bounded by configuration (issue 15, finding 2): many runs asking for
# their series ("series":true, sample_rate_hz for 180,001 frames each: a 16 MB document if it
# were kept) with ?wait=false, kept and never fetched. A kept run holds no series (no route
# could return it: GET /v1/runs/{id} carries metrics only), and the kept runs together stay
# within --kept-bytes, the oldest evicted first — an evicted id answers 410 saying so.
# VmRSS is sampled from /proc every 0.1 s and must stay under its start plus the budget plus a
# margin, and end where it started (a flat line). Bounded: SOAK_RUNS runs (200), at most 90 s.
# Prints the RSS figures (start, peak, end) for the closing note. The budget is given as an
# environment variable, so the same script measures a daemon without it.
. "$(dirname "$0")/common.bash"

RUNS=${SOAK_RUNS:-200}
KEPT=65536            # --kept-bytes: a handful of kept runs
MARGIN_KB=65536       # 64 MiB above the start for allocator slack, threads and the sanitizer
export STEERLABD_KEPT_BYTES=$KEPT
start_daemon --keep-jobs 100000
rss() { awk '/^VmRSS:/ {print $2}' "/proc/$PID/status" 2>/dev/null; }
BODY='{"model":"pull","output":{"series":true,"sample_rate_hz":40000}}'
code=$(http POST /v1/runs "$BODY")
check "a waiting POST of the same request carries its series (200, $(jq '.series.t | length' "$TMP/body" 2>/dev/null) samples)" \
  bash -c "[ '$code' = 200 ] && jq -e '.series.t | length > 100000' '$TMP/body'"
for _ in $(seq 1 5); do http POST '/v1/runs?wait=false' "$BODY" >/dev/null; done
sleep 0.5
START=$(rss)
( while kill -0 "$PID" 2>/dev/null; do rss; sleep 0.1; done ) >"$TMP/rss" &
SAMPLER=$!
# Batches of 20 POSTs per curl process (one process per request would make the test measure
# process start-up on a loaded machine); 429 (queue full) is counted and retried.
BATCH=()
for _ in $(seq 1 20); do BATCH+=(-o /dev/null "$URL/v1/runs?wait=false"); done
t0=$(date +%s.%N) sent=0 busy=0 FIRST= LAST=
while [ "$sent" -lt "$RUNS" ] && less_than "$(since "$t0")" 90; do
  curl -s --max-time 30 -H 'Content-Type: application/json' -d "$BODY" \
    -w '%{http_code} %header{x-run-id}\n' "${BATCH[@]}" >"$TMP/batch"
  while read -r code id; do
    if [ "$code" = 202 ]; then
      sent=$((sent + 1)); LAST=$id; FIRST=${FIRST:-$id}
    elif [ "$code" = 429 ]; then busy=$((busy + 1))
    else bad "POST answered $code"; break 2; fi
  done <"$TMP/batch"
  [ "$busy" -gt 0 ] && sleep 0.05
done
# Batches of 20 with some 429s can overshoot RUNS by up to one batch: at least RUNS, at most
# one batch more.
check "$sent runs accepted within 90 s ($busy times 429 while the queue was full)" \
  test "$sent" -ge "$RUNS" -a "$sent" -lt $((RUNS + 20))
wait_state "$LAST" done >/dev/null
sleep 0.5
END=$(rss)
kill "$SAMPLER" 2>/dev/null; wait "$SAMPLER" 2>/dev/null
PEAK=$(sort -n "$TMP/rss" | tail -1)
echo "RSS figures: start ${START} kB, peak ${PEAK} kB, end ${END} kB ($sent runs of 180001 frames with series, kept-bytes $KEPT, $(since "$t0") s)"
check "peak RSS $PEAK kB stays under start + kept-bytes + margin ($START + $((KEPT / 1024)) + $MARGIN_KB kB)" \
  test "$PEAK" -lt $((START + KEPT / 1024 + MARGIN_KB))
check "RSS ends where it started: end $END kB - start $START kB < $MARGIN_KB kB (a flat line)" \
  test $((END - START)) -lt "$MARGIN_KB"
code=$(http GET "/v1/runs/$LAST")
check "the newest run $LAST is kept (200) with its metrics and no series" \
  bash -c "[ '$code' = 200 ] && jq -e '.result.metrics | length > 0' '$TMP/body' && jq -e '.result.series == null' '$TMP/body'"
code=$(http GET "/v1/runs/$FIRST")
check "the oldest run $FIRST was evicted by the byte budget (410; --keep-jobs would keep it)" test "$code" = 410
check "its answer says it was evicted and names the budget: $(jq -r .error.message "$TMP/body" | head -c 160)" \
  bash -c "jq -e '.error.code == \"evicted\" and (.error.message | test(\"--kept-bytes\"))' '$TMP/body'"
code=$(http GET "/v1/runs/r-999999")
check "an id never issued is still 404 ($code)" test "$code" = 404
stop_daemon; rc=$?
check "the daemon stops cleanly (exit $rc)" test "$rc" = 0
finish
