#!/usr/bin/env bash
# store_series.sh — a streamed run's frames, stored, read back with GET /v1/runs/{id}/series
# as JSON, NDJSON and CSV equal the streamed ones number for number (jq compares doubles;
# both sides print the shortest exact form, so equal text means equal bits); channel subset,
# time range and decimation select exactly the frames they name.
. "$(dirname "$0")/common.bash"
unset STEERLABD_NO_STORE # the suite runs other tests without a store (tests/CMakeLists.txt)
start_daemon --data "$TMP/data"
code=$(http GET /v1/runs)
if [ "$code" = 404 ] || [ "$code" = 405 ]; then echo "SKIP: no result store in this steerlabd"; exit 77; fi
req='{"model":"stability","output":{"duration_s":3,"sample_rate_hz":500}}'
curl -s --max-time 60 -D "$TMP/sh" -H 'Accept: application/x-ndjson' -H 'Content-Type: application/json' \
  --data-binary "$req" "$URL/v1/runs" >"$TMP/stream"
R=$(grep -i '^X-Run-Id:' "$TMP/sh" | cut -d' ' -f2 | tr -d '\r')
check "the streamed run has an id ($R)" test -n "$R"
jq -c 'select(.type == "frames") | .t[]' "$TMP/stream" >"$TMP/st_t"
jq -c 'select(.type == "frames") | .values[]' "$TMP/stream" >"$TMP/st_v"
check "1501 frames streamed" test "$(wc -l <"$TMP/st_t")" = 1501
expect_status "the stored series (JSON)" 200 GET "/v1/runs/$R/series"
jq -c '.series.t[]' "$TMP/body" >"$TMP/js_t"
jq -c '.series as $s | [.series | keys_unsorted[] | select(. != "t")] as $ch |
       range(0; $s.t | length) as $k | [$ch[] | $s[.][$k]]' "$TMP/body" >"$TMP/js_v"
check "JSON t equals the streamed t" cmp -s "$TMP/st_t" "$TMP/js_t"
check "JSON values equal the streamed values" cmp -s "$TMP/st_v" "$TMP/js_v"
expect_status "the stored series (NDJSON)" 200 GET "/v1/runs/$R/series" "" -H 'Accept: application/x-ndjson'
jq -c 'select(.type == "frames") | .t[]' "$TMP/body" >"$TMP/nd_t"
jq -c 'select(.type == "frames") | .values[]' "$TMP/body" >"$TMP/nd_v"
check "NDJSON equals the stream" cmp -s "$TMP/st_v" "$TMP/nd_v"
check "NDJSON t equals the stream" cmp -s "$TMP/st_t" "$TMP/nd_t"
expect_status "the stored series (CSV)" 200 GET "/v1/runs/$R/series?format=csv"
tail -n +2 "$TMP/body" | cut -d, -f1 | jq -c . >"$TMP/csv_t"
check "CSV t equals the stream" cmp -s "$TMP/st_t" "$TMP/csv_t"
tail -n +2 "$TMP/body" | cut -d, -f2- | sed 's/^/[/; s/$/]/' | jq -c . >"$TMP/csv_v"
check "CSV values equal the stream" cmp -s "$TMP/st_v" "$TMP/csv_v"
# a subset: the second channel, t in [1, 2], every 10th frame
CH=$(jq -r 'select(.type == "header") | .channels[1].name' "$TMP/stream")
expect_status "a subset" 200 GET "/v1/runs/$R/series?channels=$CH&from=1&to=2&every=10"
jq -c '.series.t[]' "$TMP/body" >"$TMP/sub_t"
awk 'NR >= 501 && NR <= 1001 && (NR - 501) % 10 == 0' "$TMP/st_t" >"$TMP/want_t"
check "the subset's frames are t = 1, 1.02, … 2" cmp -s "$TMP/want_t" "$TMP/sub_t"
jq -c --arg c "$CH" '.series[$c][]' "$TMP/body" >"$TMP/sub_v"
awk 'NR >= 501 && NR <= 1001 && (NR - 501) % 10 == 0' "$TMP/st_v" | jq -c '.[1]' >"$TMP/want_v"
check "with the second channel's values" cmp -s "$TMP/want_v" "$TMP/sub_v"
expect_status "an unknown channel" 404 GET "/v1/runs/$R/series?channels=nope"
expect_status "an unknown run" 404 GET "/v1/runs/r-999999/series"
check "the daemon stopped cleanly" stop_daemon
[ "$FAILS" -eq 0 ] || { echo "$FAILS failure(s)"; exit 1; }
echo "all passed"
