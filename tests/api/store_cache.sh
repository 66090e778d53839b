#!/usr/bin/env bash
# store_cache.sh — an identical run request is answered from the store: the same bytes as the
# first answer with X-SteerLab-Cache: hit, also after a restart; ?fresh=1 runs the model again;
# a different parameter or output option misses. Prints both latencies (not asserted).
. "$(dirname "$0")/common.bash"
unset STEERLABD_NO_STORE # the suite runs other tests without a store (tests/CMakeLists.txt)
D=$TMP/data
start_daemon --data "$D"
code=$(http GET /v1/runs)
if [ "$code" = 404 ] || [ "$code" = 405 ]; then echo "SKIP: no result store in this steerlabd"; exit 77; fi
req='{"model":"stability","params":{"speed_kph":90},"output":{"series":true,"duration_s":2,"sample_rate_hz":200}}'
expect_status "first run" 200 POST /v1/runs "$req"
cp "$TMP/body" "$TMP/first"
check "the first answer is a miss" test "$(header X-SteerLab-Cache)" = miss
expect_status "the same request" 200 POST /v1/runs "$req"
check "the second answer is a hit" test "$(header X-SteerLab-Cache)" = hit
check "with the same bytes" cmp -s "$TMP/first" "$TMP/body"
# latency, printed (not asserted): curl's time_total of a fresh run and of a hit, best of 5
best() { sort -n | head -1; }
fresh=$(for _ in 1 2 3 4 5; do curl -s -o /dev/null -w '%{time_total}\n' --max-time 60 \
  -H 'Content-Type: application/json' --data-binary "$req" "$URL/v1/runs?fresh=1"; done | best)
hit=$(for _ in 1 2 3 4 5; do curl -s -o /dev/null -w '%{time_total}\n' --max-time 60 \
  -H 'Content-Type: application/json' --data-binary "$req" "$URL/v1/runs"; done | best)
echo "# POST /v1/runs (stability, 401 frames with the series): fresh run ${fresh} s, cache hit ${hit} s"
# the same request written differently (key order, a default spelled out) is the same run
req2='{"output":{"sample_rate_hz":200,"duration_s":2,"series":true},"params":{"speed_kph":90},"model":"stability"}'
expect_status "the same request, keys reordered" 200 POST /v1/runs "$req2"
check "is a hit too" test "$(header X-SteerLab-Cache)" = hit
check "with the same bytes" cmp -s "$TMP/first" "$TMP/body"
expect_status "another speed" 200 POST /v1/runs '{"model":"stability","params":{"speed_kph":91},"output":{"series":true,"duration_s":2,"sample_rate_hz":200}}'
check "misses" test "$(header X-SteerLab-Cache)" = miss
expect_status "no series this time" 200 POST /v1/runs '{"model":"stability","params":{"speed_kph":90},"output":{"duration_s":2,"sample_rate_hz":200}}'
check "misses (output options are part of the key)" test "$(header X-SteerLab-Cache)" = miss
expect_status "?fresh=1" 200 POST "/v1/runs?fresh=1" "$req"
check "runs again (miss)" test "$(header X-SteerLab-Cache)" = miss
check "and gives the same bytes (the models are deterministic)" cmp -s "$TMP/first" "$TMP/body"
check "the daemon stopped cleanly" stop_daemon
start_daemon --data "$D"
expect_status "after a restart" 200 POST /v1/runs "$req"
check "still a hit" test "$(header X-SteerLab-Cache)" = hit
check "with the same bytes" cmp -s "$TMP/first" "$TMP/body"
check "the daemon stopped cleanly" stop_daemon
[ "$FAILS" -eq 0 ] || { echo "$FAILS failure(s)"; exit 1; }
echo "all passed"
