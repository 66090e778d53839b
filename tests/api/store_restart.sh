#!/usr/bin/env bash
# store_restart.sh — the result store across restarts: runs and sweeps finished before a
# SIGTERM are listed and fetched by the next daemon on the same --data folder, with the same
# metrics; ids never repeat; listings filter and page by cursor; DELETE removes stored
# results; --no-store answers 503 on the store's routes.
. "$(dirname "$0")/common.bash"
unset STEERLABD_NO_STORE # the suite runs other tests without a store (tests/CMakeLists.txt)
D=$TMP/data
start_daemon --data "$D"
code=$(http GET /v1/runs)
if [ "$code" = 404 ] || [ "$code" = 405 ]; then echo "SKIP: no result store in this steerlabd"; exit 77; fi

expect_status "a stability run" 200 POST /v1/runs '{"model":"stability","params":{"speed_kph":80}}'
R1=$(header X-Run-Id); cp "$TMP/body" "$TMP/r1.json"
expect_status "a pull run" 200 POST /v1/runs '{"model":"pull"}'
R2=$(header X-Run-Id); cp "$TMP/body" "$TMP/r2.json"
expect_status "a failing request is not stored" 422 POST /v1/runs '{"model":"pull","params":{"speed_kph":-5}}'
spec='{"model":"stability","design":{"type":"grid","factors":{"speed_kph":[40,60,80]}}}'
expect_status "a sweep" 202 POST /v1/sweeps "$spec"
S1=$(jq -r .id "$TMP/body")
st=$(wait_sweep "$S1")
check "the sweep finished ($st)" test "$st" = done
curl -s --max-time 5 "$URL/v1/sweeps/$S1" >"$TMP/s1.json"

expect_status "listing before the restart" 200 GET /v1/runs
check "both runs listed, newest first" test "$(jq -r '[.runs[].id] | join(" ")' "$TMP/body")" = "$R2 $R1"
check "the daemon stopped cleanly" stop_daemon

start_daemon --data "$D"
expect_status "listing after the restart" 200 GET /v1/runs
check "both runs still listed" test "$(jq -r '[.runs[].id] | join(" ")' "$TMP/body")" = "$R2 $R1"
expect_status "$R1 after the restart" 200 GET "/v1/runs/$R1"
check "$R1 is done and stored" jq -e '.state == "done" and .stored == true' "$TMP/body"
check "$R1 has the same metrics as answered" \
  test "$(jq -cS .metrics "$TMP/body")" = "$(jq -cS .metrics "$TMP/r1.json")"
check "$R1 keeps its canonical request" jq -e '.request.model == "stability" and .request.params.speed_kph == 80' "$TMP/body"
expect_status "model filter" 200 GET "/v1/runs?model=pull"
check "only the pull run" test "$(jq -r '[.runs[].id] | join(" ")' "$TMP/body")" = "$R2"
expect_status "state filter" 200 GET "/v1/runs?state=failed"
check "no failed runs" jq -e '.runs == []' "$TMP/body"
now=$(date +%s)
expect_status "time filter" 200 GET "/v1/runs?until=$((now - 3600))"
check "nothing older than an hour" jq -e '.runs == []' "$TMP/body"

expect_status "a run after the restart" 200 POST /v1/runs '{"model":"chain"}'
R3=$(header X-Run-Id)
check "a new id ($R3), never one used before ($R1 $R2)" test "$R3" != "$R1" -a "$R3" != "$R2"
# pages of one: every run exactly once, newest first
ids=""; cursor=""
for _ in 1 2 3 4 5; do
  http GET "/v1/runs?limit=1${cursor:+&cursor=$cursor}" >/dev/null
  ids="$ids $(jq -r '.runs[].id' "$TMP/body")"
  cursor=$(jq -r '.next_cursor // empty' "$TMP/body")
  [ -n "$cursor" ] || break
done
check "pages of one give $R3 $R2 $R1 (got$ids)" test "$ids" = " $R3 $R2 $R1"
expect_status "a bad cursor" 400 GET "/v1/runs?cursor=zz"
expect_status "a bad limit" 422 GET "/v1/runs?limit=0"

expect_status "sweep listing after the restart" 200 GET /v1/sweeps
check "the sweep is listed as done" jq -e --arg s "$S1" '.sweeps[0].id == $s and .sweeps[0].state == "done"' "$TMP/body"
expect_status "$S1 after the restart" 200 GET "/v1/sweeps/$S1"
check "every case stored" jq -e '.cases_stored == 3 and (.cases | length) == 3' "$TMP/body"
check "the stored document has the analyses the live sweep had" \
  test "$(jq -cS .document.analyses "$TMP/body")" = "$(jq -cS .analyses "$TMP/s1.json")"

expect_status "DELETE a stored run" 200 DELETE "/v1/runs/$R1"
expect_status "it is gone" 404 GET "/v1/runs/$R1"
expect_status "DELETE a stored sweep" 200 DELETE "/v1/sweeps/$S1"
expect_status "the sweep is gone" 404 GET "/v1/sweeps/$S1"
check "the daemon stopped cleanly" stop_daemon

start_daemon --no-store
expect_status "--no-store: no listing" 503 GET /v1/runs
check "the daemon stopped cleanly" stop_daemon
[ "$FAILS" -eq 0 ] || { echo "$FAILS failure(s)"; exit 1; }
echo "all passed"
