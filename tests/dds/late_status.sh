#!/usr/bin/env bash
# RunStatus is transient-local, keep-last 1 per request: a status reader that joins after
# runs ended still sees where each one stands (done, rejected, canceled). Disposing a
# RunRequest cancels its run.
source "$(dirname "$0")/common.bash"
start_daemon --workers 2
bench run pull --id late-ok && ok "a run done before the reader joins" || bad "run: $(head -c 300 "$TMP/out")"
bench run pull --id late-bad --set speed_kph=1e6; [ $? = 2 ] && ok "a rejected run" || bad "rejected run: $(head -c 300 "$TMP/out")"
# Long by construction: paced at real time, 600 s of frames cannot end before the dispose.
bench run stability --duration 600 --rate 100 --pace 1 --id late-cancel --cancel-after 0.5 --timeout 30
[ "$(field state)" = 4 ] && ok "disposing the RunRequest canceled the run after $(field frames) frames, its batches closed (last=$(field last))" ||
  bad "cancel: $(head -c 300 "$TMP/out") $(head -c 300 "$TMP/err")"
[ "$(field last)" = 1 ] && [ "$(field gaps)" = 0 ] && ok "canceled run's frames continuous up to the closing batch" || bad "canceled run frames: $(head -c 300 "$TMP/out")"
sleep 0.5
bench status --timeout 3
for want in "late-ok-0 .*state=done" "late-bad-0 .*state=rejected" "late-cancel-0 .*state=canceled"; do
  grep -q "request=$want" "$TMP/out" && ok "late reader sees ${want%% *} ${want##*=}" || bad "late reader misses $want: $(cat "$TMP/out" | head -c 500)"
done
grep -q 'late-bad-0 .*message="speed_kph = 1e+06' "$TMP/out" && ok "late reader sees the rejection message" || bad "no message for late-bad-0"
stop_daemon || bad "steerlabd exit status $?"
finish
