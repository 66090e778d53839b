#!/usr/bin/env bash
# A `pull` sweep over DDS: the SweepRequest carries the same spec document as POST /v1/sweeps;
# every case arrives as a SweepCaseResult, SweepProgress ends "done", and each case's
# pull_distance_m equals the in-process `steerlab sweep` of the same spec (same lib executor).
# A bad spec is rejected with the spec parser's message.
source "$(dirname "$0")/common.bash"
start_daemon --workers 2
cat >"$TMP/pull.json" <<'JSON'
{"model":"pull","design":{"type":"oat","factors":{"speed_kph":{"min":40,"max":120,"steps":5},"bank_angle_deg":[0,0.5,1]}},
 "metrics":["pull_distance_m","holding_torque_nm"]}
JSON
if bench sweep "$TMP/pull.json" --csv "$TMP/dds.csv" --id pull-oat --timeout 90; then
  ok "pull sweep done: $(field total) cases, $(field cases_received) received"
else
  bad "pull sweep: exit $?: $(cat "$TMP/out" "$TMP/err" | head -c 400)"
fi
"$STEERLAB" sweep "$TMP/pull.json" --json >"$TMP/cli.json"
want=$(jq '.cases | length' "$TMP/cli.json")
[ "$(field total)" = "$want" ] && [ "$(field cases_received)" = "$want" ] && ok "$want cases as in steerlab sweep" ||
  bad "cases: DDS total=$(field total) received=$(field cases_received), CLI $want"
# case → pull_distance_m, from both, sorted by case.
col=$(head -1 "$TMP/dds.csv" | tr ',' '\n' | grep -n -x pull_distance_m | cut -d: -f1)
tail -n +2 "$TMP/dds.csv" | awk -F, -v c="$col" '{printf "%d %.12g\n", $1, $c}' | sort -n >"$TMP/a"
jq -r '.cases[] | "\(.case) \(.metrics.pull_distance_m)"' "$TMP/cli.json" | awk '{printf "%d %.12g\n", $1, $2}' | sort -n >"$TMP/b"
cmp -s "$TMP/a" "$TMP/b" && ok "pull_distance_m of every case equals steerlab sweep" ||
  bad "metrics differ: $(diff "$TMP/a" "$TMP/b" | head -4)"
echo '{"model":"pull","design":{"type":"oat","factors":{"no_such":[1,2]}}}' >"$TMP/bad.json"
bench sweep "$TMP/bad.json" --id bad-sweep --timeout 20; rc=$?
msg=$(sed -n 's/^steerlab-bench: sweep [^ ]* rejected: //p' "$TMP/err")
hmsg=$(curl -s --max-time 20 -X POST -H 'Content-Type: application/json' --data-binary @"$TMP/bad.json" "$URL/v1/sweeps" | jq -r '.error.message')
[ $rc = 2 ] && [ -n "$msg" ] && ok "bad spec rejected: $msg" || bad "bad spec: exit $rc: $(cat "$TMP/out" "$TMP/err" | head -c 300)"
[ "$msg" = "$hmsg" ] && ok "same message as POST /v1/sweeps" || bad "DDS '$msg' vs HTTP '$hmsg'"
stop_daemon || bad "steerlabd exit status $?"
finish
