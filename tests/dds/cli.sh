#!/usr/bin/env bash
# `steerlab run MODEL --dds`: the result document and the streamed CSV equal the in-process
# run byte for byte; bad input exits 2 with the validation message; paced runs work.
source "$(dirname "$0")/common.bash"
export STEERLAB_DDS_DOMAIN=$DDS_DOMAIN
start_daemon --workers 2
for m in pull eps; do
  timeout 60 "$STEERLAB" run "$m" --dds --json >"$TMP/dds.json" 2>"$TMP/err"; rc=$?
  "$STEERLAB" run "$m" --json >"$TMP/local.json"
  [ $rc = 0 ] && cmp -s "$TMP/dds.json" "$TMP/local.json" && ok "$m --dds --json equals the local run" ||
    bad "$m --dds: exit $rc $(head -c 300 "$TMP/err")"
done
timeout 60 "$STEERLAB" run pull --dds --preset paper_fit --json >"$TMP/dds.json" 2>"$TMP/err"; rc=$?
"$STEERLAB" run pull --preset paper_fit --json >"$TMP/local.json"
[ $rc = 0 ] && cmp -s "$TMP/dds.json" "$TMP/local.json" && jq -e '.preset == "paper_fit"' "$TMP/dds.json" >/dev/null &&
  ok "pull --dds --preset paper_fit (RunRequest.preset) equals the local run and names the preset" ||
  bad "--dds --preset: exit $rc $(head -c 300 "$TMP/err")"
timeout 60 "$STEERLAB" run eps --dds --duration 2 --csv "$TMP/dds.csv" >/dev/null 2>"$TMP/err"
"$STEERLAB" run eps --duration 2 --csv "$TMP/local.csv" >/dev/null
cmp -s "$TMP/dds.csv" "$TMP/local.csv" && ok "eps --dds --csv equals the local CSV ($(wc -l <"$TMP/dds.csv") lines)" || bad "CSV differs: $(head -c 300 "$TMP/err")"
timeout 30 "$STEERLAB" run pull --dds --set speed_kph=1e5 >/dev/null 2>"$TMP/err"; rc=$?
[ $rc = 2 ] && grep -q 'speed_kph = 100000' "$TMP/err" && ok "bad input exits 2: $(cat "$TMP/err")" || bad "bad input: exit $rc $(cat "$TMP/err")"
t0=$(date +%s.%N)
timeout 60 "$STEERLAB" run stability --dds --duration 1 --pace 2 >/dev/null 2>"$TMP/err"; rc=$?
t1=$(date +%s.%N)
w=$(echo "$t1 - $t0" | bc)
[ $rc = 0 ] && awk -v w="$w" 'BEGIN { exit !(w >= 0.5) }' && ok "--pace 2: 1 s of frames took $w s" || bad "paced CLI run: exit $rc wall $w $(cat "$TMP/err")"
stop_daemon || bad "steerlabd exit status $?"
finish
