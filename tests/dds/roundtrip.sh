#!/usr/bin/env bash
# Round trip of every registered model over DDS: a RunRequest with the model's defaults, its
# FrameBatch stream checked for continuity (seq, frame indices, t_n = n/rate, closing batch,
# count = floor(duration*rate)+1), and the RunResult document compared byte for byte with
# `steerlab run MODEL --json` in-process — the same lib path, so the same document.
source "$(dirname "$0")/common.bash"
start_daemon --workers 2
for m in $("$STEERLAB" models --json | jq -r '.models[].name'); do
  if bench run "$m" --id "rt-$m" --result-json "$TMP/$m.dds.json" --csv "$TMP/$m.csv" --timeout 90; then
    ok "$m: done over DDS, $(field frames) frames in $(field batches) batches, no gap"
  else
    bad "$m: bench exit $?: $(head -c 400 "$TMP/out") $(head -c 300 "$TMP/err")"
    continue
  fi
  "$STEERLAB" run "$m" --json >"$TMP/$m.cli.json" 2>/dev/null
  if cmp -s "$TMP/$m.dds.json" "$TMP/$m.cli.json"; then
    ok "$m: RunResult.document equals steerlab run --json"
  else
    bad "$m: documents differ: $(diff <(jq -S . "$TMP/$m.dds.json") <(jq -S . "$TMP/$m.cli.json") | head -5)"
  fi
  # The CSV has one line per frame plus the header.
  lines=$(($(wc -l <"$TMP/$m.csv") - 1))
  [ "$lines" = "$(field frames)" ] && ok "$m: CSV has $lines frames" ||
    bad "$m: CSV has $lines frames, bench counted $(field frames)"
done
# A subset of channels at another rate: only those values arrive, at the new times.
if bench run eps --duration 1 --rate 50 --channels "$("$STEERLAB" describe eps --json | jq -r '.channels[0].name')" \
    --csv "$TMP/sub.csv" && [ "$(field frames)" = 51 ] && [ "$(head -1 "$TMP/sub.csv" | tr ',' '\n' | wc -l)" = 2 ]; then
  ok "eps: channel subset at 50 Hz: 51 frames of one channel"
else
  bad "eps channel subset: $(cat "$TMP/out" "$TMP/err" | head -c 400)"
fi
stop_daemon || bad "steerlabd exit status $?"
finish
