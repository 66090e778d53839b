#!/usr/bin/env bash
# models.sh — every model that GET /v1/models lists (so models that land later are covered
# without editing this file) runs with its defaults through POST /v1/runs: 200, the result
# document echoes every parameter at its default and reports every metric of its table; and
# the same run streamed as NDJSON delivers exactly sl_frame_count(default duration, default
# rate) frames, in order, checked by the test client.
. "$(dirname "$0")/common.bash"
start_daemon
curl -s --max-time 10 "$URL/v1/models" >"$TMP/models"
N=$(jq '.models | length' "$TMP/models")
check "at least one model is registered" test "$N" -ge 1
for i in $(seq 0 $((N - 1))); do
  jq -c ".models[$i]" "$TMP/models" >"$TMP/m.json"
  M=$(jq -r .name "$TMP/m.json")
  code=$(http POST /v1/runs "{\"model\":\"$M\"}")
  if [ "$code" != 200 ]; then bad "$M defaults: status $code: $(head -c 300 "$TMP/body")"; continue; fi
  ok "$M defaults: 200"
  check "$M: every parameter echoed at its default" jq -e --slurpfile m "$TMP/m.json" '
    . as $r | $m[0].params | all(.[]; $r.params[.name] == .default)' "$TMP/body" >/dev/null
  check "$M: every metric of the table reported" jq -e --slurpfile m "$TMP/m.json" '
    . as $r | ($m[0].metrics | map(.name)) == ($r.metrics | keys_unsorted)' "$TMP/body" >/dev/null
  check "$M: at least one metric is a number" jq -e '[.metrics[] | numbers] | length > 0' "$TMP/body"
  # floor(duration * rate + 1e-9) + 1, as sl_frame_count
  want=$(jq -r '((.default_duration_s * .default_sample_rate_hz + 1e-9) | floor) + 1' "$TMP/m.json")
  d=$(jq -r .default_duration_s "$TMP/m.json")
  if "$CLIENT" -p "$PORT" -m "$M" -d "$d" -x "$want" -t 120 >"$TMP/c.out" 2>&1; then
    ok "$M: NDJSON stream of defaults delivers exactly $want frames in order"
  else
    bad "$M: stream check: $(cat "$TMP/c.out")"
  fi
done
stop_daemon; rc=$?
check "SIGTERM exits 0" test "$rc" = 0
check "no sanitizer report" bash -c "! grep -q 'Sanitizer' '$LOG'"
finish
