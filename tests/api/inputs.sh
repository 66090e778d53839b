#!/usr/bin/env bash
# inputs.sh — input tables over HTTP (issue 20): GET /v1/models/{name} lists the input
# channels; POST /v1/runs with "inputs" drives eps by a recorded steering-wheel angle and
# stability by a held kingpin torque; the frames follow the table (linear interpolation
# recomputed here), equal `steerlab run --params` of the same request to the last digit, and
# also stream; the result store keys on the tables (a different table is a miss, the same a
# hit); bad tables are refused naming the input, its point and the rule.
. "$(dirname "$0")/common.bash"
STEERLAB=${STEERLAB:?}
unset STEERLABD_NO_STORE # the cache key must include the tables
start_daemon --data "$TMP/data"

curl -s --max-time 10 "$URL/v1/models/eps" >"$TMP/eps.json"
check "eps lists its input channels" \
  jq -e '[.inputs[].name] == ["sw_angle_deg","sw_torque_nm","speed_kph"]' "$TMP/eps.json"
check "an input row has unit, range, interp and doc" \
  jq -e '.inputs[0] | .unit == "deg" and .min == -720 and .max == 720 and .interp == "linear" and (.doc | length > 10)' "$TMP/eps.json"
curl -s --max-time 10 "$URL/v1/models/pull" >"$TMP/pull.json"
check "pull has no inputs" jq -e '.inputs == []' "$TMP/pull.json"

# A recorded-looking steering-wheel angle: a 0.5 Hz sine of 50° sampled at 100 Hz (2 s), and
# frames at 250 Hz, between the samples.
jq -cn '[range(0; 201)] | map(. / 100) as $t |
  {model: "eps",
   inputs: {sw_angle_deg: {t: $t, v: ($t | map(50 * ((2 * 3.141592653589793 * 0.5 * .) | sin)))}},
   output: {duration_s: 2, sample_rate_hz: 250, series: true,
            channels: ["sw_angle_deg", "sw_torque_nm", "rack_position_mm"]}}' >"$TMP/eps_req.json"
expect_status "eps driven by a recorded angle" 200 POST /v1/runs "@$TMP/eps_req.json"
cp "$TMP/body" "$TMP/eps_http.json"
check "the answer was a store miss" test "$(header X-SteerLab-Cache)" = miss
check "the result names the table that drove it (interp, points, time span)" \
  jq -e '.inputs == {sw_angle_deg: {interp: "linear", points: 201, t_first_s: 0, t_last_s: 2}}' "$TMP/eps_http.json"
# the frames' angle is the table's linear interpolation, recomputed here
if python3 - "$TMP/eps_req.json" "$TMP/eps_http.json" >"$TMP/interp.out" 2>&1 <<'EOF'
import json, sys, bisect
req = json.load(open(sys.argv[1])); res = json.load(open(sys.argv[2]))
t, v = req["inputs"]["sw_angle_deg"]["t"], req["inputs"]["sw_angle_deg"]["v"]
worst = 0.0
for tk, got in zip(res["series"]["t"], res["series"]["sw_angle_deg"]):
    j = min(max(bisect.bisect_right(t, tk) - 1, 0), len(t) - 2)
    want = v[j] + (v[j + 1] - v[j]) / (t[j + 1] - t[j]) * (tk - t[j])
    worst = max(worst, abs(got - want))
print("largest |frame - interpolation| = %.3g deg over %d frames" % (worst, len(res["series"]["t"])))
sys.exit(0 if worst < 1e-9 and len(res["series"]["t"]) == 501 else 1)
EOF
then ok "every frame's sw_angle_deg is the interpolated table: $(cat "$TMP/interp.out")"
else bad "frames against the table: $(cat "$TMP/interp.out")"; fi
"$STEERLAB" run eps --params "$TMP/eps_req.json" --json --series --quiet >"$TMP/eps_cli.json"
check "steerlab run --params gives the same series" \
  jq -e --slurpfile h "$TMP/eps_http.json" '.series == $h[0].series and .metrics == $h[0].metrics' "$TMP/eps_cli.json"

expect_status "the same request again" 200 POST /v1/runs "@$TMP/eps_req.json"
check "is a store hit" test "$(header X-SteerLab-Cache)" = hit
jq -c '.inputs.sw_angle_deg.v[100] += 1' "$TMP/eps_req.json" >"$TMP/eps_req2.json"
expect_status "one table value changed" 200 POST /v1/runs "@$TMP/eps_req2.json"
check "is a miss (the tables are in the cache key)" test "$(header X-SteerLab-Cache)" = miss
check "and its frames differ" bash -c "! jq -e --slurpfile h '$TMP/eps_http.json' '.series == \$h[0].series' '$TMP/body'"

# stability: a held kingpin torque staircase; the step-response metrics do not apply
req='{"model":"stability","inputs":{"kingpin_torque_nm":{"t":[0,0.5,1.5],"v":[0,20,-5],"interp":"hold"}},"output":{"duration_s":3,"sample_rate_hz":100,"series":true}}'
expect_status "stability driven by a held kingpin torque" 200 POST /v1/runs "$req"
cp "$TMP/body" "$TMP/st_http.json"
check "its step-response metrics are null (no step to measure)" \
  jq -e '.metrics.yaw_rate_overshoot_pct == null and (.metrics.critical_speed_kph | type == "number")' "$TMP/st_http.json"
check "at rest until the first step at 0.5 s" \
  jq -e '[.series.t, .series.yaw_rate_deg_per_s] | transpose | map(select(.[0] <= 0.5)) | all(.[1] == 0)' "$TMP/st_http.json"
check "moving after it" jq -e '.series.yaw_rate_deg_per_s[60] != 0' "$TMP/st_http.json"
echo "$req" >"$TMP/st_req.json"
"$STEERLAB" run stability --params "$TMP/st_req.json" --json --series --quiet >"$TMP/st_cli.json"
check "steerlab run --params gives the same series" \
  jq -e --slurpfile h "$TMP/st_http.json" '.series == $h[0].series' "$TMP/st_cli.json"

# the stream carries the same frames
curl -s --max-time 60 -H 'Accept: application/x-ndjson' -H 'Content-Type: application/json' \
  --data-binary "$(jq -c '.output.series = false' "$TMP/st_req.json")" "$URL/v1/runs" >"$TMP/st.ndjson"
check "the NDJSON stream has the same yaw rates" bash -c "
  jq -c 'select(.type == \"frames\") | .values[] | .[1]' '$TMP/st.ndjson' >'$TMP/a'
  jq -c '.series.yaw_rate_deg_per_s[]' '$TMP/st_http.json' >'$TMP/b'
  cmp -s '$TMP/a' '$TMP/b'"

# a sweep under a recorded input: every case runs with the same tables
spec='{"model":"eps","inputs":{"sw_angle_deg":{"t":[0,0.5,1,1.5],"v":[0,30,-30,0]}},"design":{"type":"grid","factors":{"rack_friction_n":[100,400]}},"metrics":["peak_driver_torque_nm"],"output":{"duration_s":2}}'
expect_status "a sweep with input tables" 202 POST /v1/sweeps "$spec"
sid=$(jq -r .id "$TMP/body")
st=$(wait_sweep "$sid")
curl -s --max-time 10 "$URL/v1/sweeps/$sid" >"$TMP/sw.json"
check "the sweep finished" test "$st" = done
for f in 100 400; do
  expect_status "the run of case rack_friction_n = $f" 200 POST /v1/runs \
    "$(jq -c --argjson f "$f" 'del(.design, .metrics) | .params = {rack_friction_n: $f}' <<<"$spec")"
  want=$(jq .metrics.peak_driver_torque_nm "$TMP/body")
  check "sweep case rack_friction_n = $f has the run's metric ($want)" jq -e --argjson f "$f" --argjson w "$want" \
    '[.cases[] | select(.params.rack_friction_n == $f) | .metrics.peak_driver_torque_nm] == [$w]' "$TMP/sw.json"
done
expect_status "a sweep with a bad table" 422 POST /v1/sweeps \
  '{"model":"eps","inputs":{"speed_kph":{"t":[0,1],"v":[0,900]}},"design":{"type":"grid","factors":{"rack_friction_n":[100,400]}}}'

# refusals: the input, its point and the rule
refuse() { # refuse DESCRIPTION STATUS BODY JQ
  expect_status "$1" "$2" POST /v1/runs "$3" &&
    check "$1: $4" jq -e "$4" "$TMP/body"
}
refuse "an unknown input" 400 '{"model":"eps","inputs":{"angle":{"t":[0],"v":[0]}}}' \
  '.error.param == "inputs" and (.error.message | test("no input .angle. .its inputs: sw_angle_deg, sw_torque_nm, speed_kph"))'
refuse "times not increasing" 422 '{"model":"eps","inputs":{"sw_angle_deg":{"t":[0,1,1],"v":[0,1,2]}}}' \
  '.error.param == "inputs.sw_angle_deg" and (.error.message | test("point 2"))'
refuse "a value out of range" 422 '{"model":"eps","inputs":{"speed_kph":{"t":[0,1],"v":[0,400]}}}' \
  '.error.param == "inputs.speed_kph" and (.error.message | test("outside 0 to 250"))'
refuse "a negative time" 422 '{"model":"stability","inputs":{"kingpin_torque_nm":{"t":[-1,0],"v":[0,1]}}}' \
  '.error.param == "inputs.kingpin_torque_nm"'
refuse "angle and torque together" 400 '{"model":"eps","inputs":{"sw_angle_deg":{"t":[0],"v":[0]},"sw_torque_nm":{"t":[0],"v":[0]}}}' \
  '.error.message | test("exclude each other")'
refuse "t and v of different lengths" 400 '{"model":"eps","inputs":{"speed_kph":{"t":[0,1],"v":[0]}}}' \
  '.error.message | test("2 times and 1 values")'
refuse "a string among the values" 400 '{"model":"eps","inputs":{"speed_kph":{"t":[0,1],"v":[0,"9"]}}}' \
  '.error.param == "inputs.speed_kph"'
refuse "an unknown interpolation" 422 '{"model":"eps","inputs":{"speed_kph":{"t":[0],"v":[0],"interp":"cubic"}}}' \
  '.error.message | test("linear.*hold")'
refuse "inputs on a model without inputs" 400 '{"model":"pull","inputs":{"speed_kph":{"t":[0],"v":[80]}}}' \
  '.error.message | test("takes no inputs")'
jq -cn '[range(0; 100001)] | {model: "eps", inputs: {speed_kph: {t: ., v: map(0)}}}' >"$TMP/big.json"
refuse "a table of more points than a JSON array may hold" 422 "@$TMP/big.json" \
  '.error.message | test("100000")'

stop_daemon; rc=$?
check "SIGTERM exits 0" test "$rc" = 0
check "no sanitizer report" bash -c "! grep -q 'Sanitizer' '$LOG'"
finish
