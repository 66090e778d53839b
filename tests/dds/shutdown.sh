#!/usr/bin/env bash
# Daemon shutdown while clients wait: SIGTERM with a 1 s grace during a long run. The run is
# canceled, its client gets the final RunStatus (canceled) and the closing batch, the daemon
# exits 0, and a client still waiting afterwards sees the daemon's writers lose liveliness
# (daemon_left) instead of waiting for its timeout.
source "$(dirname "$0")/common.bash"
start_daemon --workers 2 --grace 1
timeout -k 5 60 "$BENCH" --domain "$DDS_DOMAIN" run stability --duration 3000 --rate 1000 --id longrun --timeout 40 >"$TMP/l" 2>&1 &
l=$!
sleep 1.5
t0=$(date +%s)
stop_daemon; rc=$?
[ $rc = 0 ] && ok "steerlabd exit 0 after SIGTERM" || bad "steerlabd exit $rc"
wait $l; rl=$?
t1=$(date +%s)
st=$(field state "$TMP/l")
if [ "$st" = 4 ] && grep -q 'last=1' "$TMP/l"; then ok "waiting client got canceled + closing batch ($(field frames "$TMP/l") frames, no gap: gaps=$(field gaps "$TMP/l"))"
elif [ "$(field daemon_left "$TMP/l")" = 1 ]; then ok "waiting client saw the daemon leave (state=$st)"
else bad "client after shutdown: exit $rl $(head -c 500 "$TMP/l")"; fi
[ $((t1 - t0)) -le 15 ] && ok "client done $((t1 - t0)) s after SIGTERM" || bad "client took $((t1 - t0)) s"
# Liveliness: a fresh daemon, a client whose request is queued behind nothing — kill -9 the
# daemon mid-run: the client must notice through liveliness (lease), not a timeout.
start_daemon --workers 1
timeout -k 5 60 "$BENCH" --domain "$DDS_DOMAIN" run stability --duration 3000 --rate 1000 --id killed --timeout 40 >"$TMP/k" 2>&1 &
k=$!
sleep 1.5
kill -KILL "$PID"
t0=$(date +%s)
wait $k
t1=$(date +%s)
[ "$(field daemon_left "$TMP/k")" = 1 ] && ok "after kill -9 the client saw liveliness lost in $((t1 - t0)) s" ||
  bad "client after kill -9: $(head -c 400 "$TMP/k")"
finish
