#!/usr/bin/env bash
# store_kill.sh — kill -9 in mid-sweep, then a restart on the same --data folder: every case
# finished before the kill is stored, the sweep is marked "interrupted" with its spec, and the
# documented way to resume (POST the stored spec again) finishes with the analyses of an
# uninterrupted sweep, and the stored cases' metrics equal the rerun's exactly. Bounded: 60
# cases of about 50 ms each on one worker, 30 s deadlines.
. "$(dirname "$0")/common.bash"
unset STEERLABD_NO_STORE # the suite runs other tests without a store (tests/CMakeLists.txt)
D=$TMP/data
start_daemon --data "$D" --workers 1
code=$(http GET /v1/sweeps)
if [ "$code" = 404 ] || [ "$code" = 405 ]; then echo "SKIP: no result store in this steerlabd"; exit 77; fi
# 60 cases of a 60-s stability run each (about 50 ms of work per case) on one worker
spec=$(jq -cn '{model: "stability", design: {type: "grid", factors: {speed_kph: [range(20; 140; 2)]}},
                output: {duration_s: 60, sample_rate_hz: 1000}}')
expect_status "a slow sweep" 202 POST /v1/sweeps "$spec"
S=$(jq -r .id "$TMP/body")
done_n=0
for _ in $(seq 1 300); do
  done_n=$(curl -s --max-time 5 "$URL/v1/sweeps/$S" | jq -r .progress.done)
  [ "$done_n" -ge 4 ] && break; sleep 0.1
done
check "some cases finished before the kill ($done_n)" test "$done_n" -ge 4
kill -KILL "$PID"; wait "$PID" 2>/dev/null

start_daemon --data "$D" --workers 2
expect_status "$S after kill -9 and a restart" 200 GET "/v1/sweeps/$S"
cp "$TMP/body" "$TMP/after"
check "marked interrupted" jq -e '.state == "interrupted"' "$TMP/after"
n=$(jq '.cases_stored' "$TMP/after")
check "the finished cases are stored ($n >= $done_n, < 60)" test "$n" -ge "$done_n" -a "$n" -lt 60
check "each stored case is ok with its metrics" jq -e '.cases_stored as $n | [.cases[] | select(.status == "ok" and (.metrics | length) > 0)] | length == $n' "$TMP/after"
expect_status "listed as interrupted" 200 GET "/v1/sweeps?state=interrupted"
check "$S is listed" jq -e --arg s "$S" '[.sweeps[].id] | index($s) != null' "$TMP/body"
# Resume: POST the stored spec again (docs/store.md)
jq -c .spec "$TMP/after" >"$TMP/spec"
expect_status "resubmitting the stored spec" 202 POST /v1/sweeps "$(cat "$TMP/spec")"
S2=$(jq -r .id "$TMP/body")
check "a new sweep id ($S2 after $S)" test "$S2" != "$S"
for _ in $(seq 1 300); do
  st=$(curl -s --max-time 5 "$URL/v1/sweeps/$S2" | jq -r .sweep.state)
  [ "$st" = done ] && break; sleep 0.1
done
check "the resumed sweep finished ($st)" test "$st" = done
curl -s --max-time 5 "$URL/v1/sweeps/$S2" >"$TMP/resumed"
# the same spec once more, uninterrupted: the analyses agree exactly
expect_status "an uninterrupted sweep" 202 POST /v1/sweeps "$(cat "$TMP/spec")"
S3=$(jq -r .id "$TMP/body")
for _ in $(seq 1 300); do
  st=$(curl -s --max-time 5 "$URL/v1/sweeps/$S3" | jq -r .sweep.state)
  [ "$st" = done ] && break; sleep 0.1
done
check "the resumed sweep's analyses equal the uninterrupted one's" \
  test "$(jq -cS .analyses "$TMP/resumed")" = "$(curl -s --max-time 5 "$URL/v1/sweeps/$S3" | jq -cS .analyses)"
# the stored interrupted cases agree with the finished sweep's cases, metric for metric
jq -c '.cases[] | [.case, .metrics]' "$TMP/after" >"$TMP/stored_cases"
curl -s --max-time 5 "$URL/v1/sweeps/$S2" | jq -c --slurpfile sc "$TMP/after" \
  '.cases[] | select(.case as $c | $sc[0].cases | map(.case) | index($c) != null) | [.case, ([.metrics[]])]' >"$TMP/live_cases"
check "the stored cases' metrics equal the rerun's" cmp -s "$TMP/stored_cases" "$TMP/live_cases"
check "the daemon stopped cleanly" stop_daemon
[ "$FAILS" -eq 0 ] || { echo "$FAILS failure(s)"; exit 1; }
echo "all passed"
