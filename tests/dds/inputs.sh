#!/usr/bin/env bash
# inputs.sh — input tables in RunRequest (issue 20): a recorded input sent over DDS
# (RunRequest.inputs, `steerlab-bench run --input NAME=FILE.csv`) gives the same run as the
# same table over HTTP ("inputs" in POST /v1/runs): the RunResult document equals HTTP's byte
# for byte and every frame equals HTTP's series. Checked for eps driven by
# sw_angle_deg and stability driven by kingpin_torque_nm, linear and held; the table
# changes the result (it is not ignored); a bad table is rejected over DDS with HTTP's message;
# `steerlab run --dds --input` equals the in-process run when the CLI has --input.
source "$(dirname "$0")/common.bash"
start_daemon --workers 2

# A CSV of one input: header, then time_s,value rows (the values as text, so both interfaces
# parse the same digits). $1 file, $2 awk expression of t, $3 rows, $4 step.
mk_csv() {
  awk -v rows="$3" -v dt="$4" 'BEGIN { print "time_s,value"; pi = atan2(0, -1)
    for (i = 0; i < rows; i++) { t = i * dt; printf "%.4f,%.6f\n", t, '"$2"' } }' >"$1"
}
# The POST /v1/runs body with the CSV's table: $1 model $2 input $3 csv $4 interp $5 series.
body() {
  awk -F, -v m="$1" -v n="$2" -v ip="$4" -v se="$5" 'NR > 1 { t = t sep $1; v = v sep $2; sep = "," }
    END { printf "{\"model\":\"%s\",\"inputs\":{\"%s\":{\"t\":[%s],\"v\":[%s]%s}},", m, n, t, v,
                 ip == "" ? "" : ",\"interp\":\"" ip "\""
          printf "\"output\":{\"duration_s\":2,\"sample_rate_hz\":100%s}}", se ? ",\"series\":true" : "" }' "$3"
}
post() { curl -s --max-time 60 -o "$2" -w '%{http_code}' -H 'Content-Type: application/json' --data-binary @"$1" "$URL/v1/runs"; }

mk_csv "$TMP/eps.csv" '(t < 0.3 ? 0 : 40 * sin(2 * pi * 0.8 * (t - 0.3)))' 41 0.05
mk_csv "$TMP/stab.csv" '(t < 0.2 ? 0 : (t < 0.6 ? 15 : -5))' 41 0.05

for c in "eps sw_angle_deg $TMP/eps.csv" "stability kingpin_torque_nm $TMP/stab.csv"; do
  set -- $c
  m=$1 in=$2 csv=$3
  for ip in "" hold; do
    tag="$m/$in${ip:+ ($ip)}"
    hold=${ip:+--hold}
    if bench run "$m" --input "$in=$csv" $hold --duration 2 --rate 100 --id "in-$m$ip" \
        --result-json "$TMP/dds.json" --csv "$TMP/dds.csv" --timeout 90; then
      ok "$tag: done over DDS, $(field frames) frames"
    else
      bad "$tag: bench exit $?: $(head -c 400 "$TMP/out") $(head -c 300 "$TMP/err")"
      continue
    fi
    body "$m" "$in" "$csv" "$ip" 0 >"$TMP/body.json"
    code=$(post "$TMP/body.json" "$TMP/http.json")
    # The bench writes the document with a newline, HTTP's body has none.
    [ "$code" = 200 ] && cmp -s "$TMP/dds.json" <(cat "$TMP/http.json"; echo) &&
      ok "$tag: RunResult.document equals POST /v1/runs byte for byte" ||
      bad "$tag: HTTP $code, documents differ: $(diff <(jq -S . "$TMP/dds.json") <(jq -S . "$TMP/http.json") 2>&1 | head -6)"
    body "$m" "$in" "$csv" "$ip" 1 >"$TMP/body.json"
    code=$(post "$TMP/body.json" "$TMP/series.json")
    jq -r '[.series.t, (.channels[].name as $c | .series[$c])] | transpose[] | @csv' "$TMP/series.json" >"$TMP/http.csv"
    # Numerically, field by field: both sides print 17 significant digits of the same doubles.
    if [ "$code" = 200 ] && awk -F, 'NR == FNR { if (FNR > 1) a[FNR - 1] = $0; next }
        { split(a[FNR], x, ","); if (NF != length(x)) exit 1; for (j = 1; j <= NF; j++) if (x[j] + 0 != $j + 0) exit 1; n++ }
        END { exit !(n == length(a) && n > 0) }' "$TMP/dds.csv" "$TMP/http.csv"; then
      ok "$tag: all $(($(wc -l <"$TMP/dds.csv") - 1)) frames equal HTTP's series"
    else
      bad "$tag: frames differ from HTTP's series (HTTP $code, $(wc -l <"$TMP/http.csv") vs $(wc -l <"$TMP/dds.csv") lines)"
    fi
    cp "$TMP/dds.csv" "$TMP/frames-$m$ip.csv"
  done
  # The table is used: the frames without it (the built-in input), with it linear and with it
  # held all differ (stability's step metrics are null under a table, so frames, not metrics).
  bench run "$m" --duration 2 --rate 100 --id "in-$m-none" --csv "$TMP/none.csv"
  ! cmp -s "$TMP/none.csv" "$TMP/frames-$m.csv" && ! cmp -s "$TMP/frames-$m.csv" "$TMP/frames-${m}hold.csv" &&
    ok "$m: the table changes the frames (none, linear and hold all differ)" ||
    bad "$m: frames do not depend on the table"
done

# A bad table: rejected over DDS with the message HTTP gives.
printf 'time_s,value\n0,0\n0.5,900\n1,0\n' >"$TMP/bad.csv"
bench run eps --input sw_angle_deg="$TMP/bad.csv" --duration 2 --rate 100 --id in-bad --timeout 30
rc=$?
dmsg=$(sed -n 's/^steerlab-bench: in-bad-0 rejected: //p' "$TMP/err")
body eps sw_angle_deg "$TMP/bad.csv" "" 0 >"$TMP/body.json"
code=$(post "$TMP/body.json" "$TMP/http.json")
hmsg=$(jq -r .error.message "$TMP/http.json")
[ "$rc" = 2 ] && [ -n "$dmsg" ] && [ "$dmsg" = "$hmsg" ] &&
  ok "an out-of-range table is rejected (HTTP $code), same message: $dmsg" ||
  bad "bad table: exit $rc, DDS '$dmsg' vs HTTP $code '$hmsg'"
# Times that do not increase are refused by the bench's reader (the CLI's, clients/cli/
# input_csv.c) before any request, naming the file and line, as `steerlab run --input` does.
printf 'time_s,value\n0,0\n0.5,10\n0.5,20\n' >"$TMP/bad.csv"
bench run eps --input sw_angle_deg="$TMP/bad.csv" --id in-bad2 --timeout 30
rc=$?
[ "$rc" = 2 ] && grep -qF "bad.csv:4: column 1: time 0.5 is not above 0.5 of line 3" "$TMP/err" &&
  ok "a table whose times do not increase is refused before any request, naming the line" ||
  bad "bad times: exit $rc $(cat "$TMP/err")"
bench run eps --input no_such_input="$TMP/eps.csv" --id in-bad3 --timeout 30
[ $? = 2 ] && grep -q 'sw_angle_deg' "$TMP/err" && ok "an unknown input is rejected, naming the model's inputs" ||
  bad "unknown input: $(cat "$TMP/err")"

# The CLI over DDS sends its tables too (once `steerlab run` has --input).
export STEERLAB_DDS_DOMAIN=$DDS_DOMAIN
if "$STEERLAB" run --help 2>&1 | grep -q -- '--input'; then
  timeout 60 "$STEERLAB" run eps --duration 2 --rate 100 --input sw_angle_deg="$TMP/eps.csv" --dds --json >"$TMP/cli-dds.json" 2>"$TMP/err"; rc=$?
  "$STEERLAB" run eps --duration 2 --rate 100 --input sw_angle_deg="$TMP/eps.csv" --json >"$TMP/cli.json" 2>&1
  [ $rc = 0 ] && cmp -s "$TMP/cli-dds.json" "$TMP/cli.json" && ok "steerlab run --dds --input equals the in-process run" ||
    bad "CLI --dds --input: exit $rc $(head -c 300 "$TMP/err")"
else
  echo "skip - steerlab run has no --input yet (clients/cli): CLI over DDS not checked"
fi
stop_daemon || bad "steerlabd exit status $?"
finish
