#!/usr/bin/env bash
# Every class of bad RunRequest gets a RunStatus "rejected" carrying the validation message
# HTTP gives for the same request (compared with POST /v1/runs on the same daemon); nothing
# crashes, and a good run afterwards is unaffected.
source "$(dirname "$0")/common.bash"
start_daemon --workers 2 --max-samples 100000
# case: description | bench args | the equivalent HTTP body (empty: no HTTP twin)
cases=(
  "unknown model|nosuch|{\"model\":\"nosuch\"}"
  "unknown parameter|stability --set no_such_param=1|{\"model\":\"stability\",\"params\":{\"no_such_param\":1}}"
  "value above max|stability --set speed_kph=1e9|{\"model\":\"stability\",\"params\":{\"speed_kph\":1e9}}"
  "value below min|stability --set speed_kph=-5|{\"model\":\"stability\",\"params\":{\"speed_kph\":-5}}"
  "text for a number|stability --set speed_kph=fast|"
  "NaN value|stability --set speed_kph=nan|"
  "unknown channel|stability --channels no_such_channel|{\"model\":\"stability\",\"output\":{\"channels\":[\"no_such_channel\"]}}"
  "negative duration|stability --duration -1|{\"model\":\"stability\",\"output\":{\"duration_s\":-1}}"
  "negative rate|stability --rate -5|{\"model\":\"stability\",\"output\":{\"sample_rate_hz\":-5}}"
  "too many frames|stability --duration 1000 --rate 1000|{\"model\":\"stability\",\"output\":{\"duration_s\":1000,\"sample_rate_hz\":1000}}"
  "bad pace|stability --pace -1|"
  "duplicate parameter|stability --set speed_kph=50 --set speed_kph=60|"
)
for c in "${cases[@]}"; do
  IFS='|' read -r what args body <<<"$c"
  # shellcheck disable=SC2086
  bench run $args --timeout 20; rc=$?
  state=$(field state)
  msg=$(sed -n 's/^steerlab-bench: [^ ]* rejected: //p' "$TMP/err" | head -1)
  if [ $rc = 2 ] && [ "$state" = 5 ] && [ -n "$msg" ]; then
    ok "$what: rejected ($msg)"
  else
    bad "$what: exit $rc state=$state: $(head -c 300 "$TMP/out") $(head -c 300 "$TMP/err")"
    continue
  fi
  if [ -n "$body" ]; then
    hmsg=$(curl -s --max-time 20 -X POST -H 'Content-Type: application/json' --data-binary "$body" "$URL/v1/runs" | jq -r '.error.message')
    [ "$hmsg" = "$msg" ] && ok "$what: same message as HTTP" || bad "$what: DDS '$msg' vs HTTP '$hmsg'"
  fi
done
kill -0 "$PID" && ok "steerlabd still running" || bad "steerlabd died"
bench run pull --timeout 30 && ok "a good run afterwards is done and continuous" || bad "good run after bad ones: $(cat "$TMP/out" "$TMP/err" | head -c 400)"
stop_daemon || bad "steerlabd exit status $?"
finish
