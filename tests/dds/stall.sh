#!/usr/bin/env bash
# A FrameBatch reader that stops reading mid-run (and never resumes). Its keep-all history (8
# batches here) fills and it stops acknowledging; the daemon's frame writer fills (64 batches
# per run) and writes block 200 ms and time out; the worker retries each write until
# --stream-stall (2 s here) has passed, then the run ends with io_error and the worker is
# free. Cyclone keeps accepting some data for the stalled reader in bursts, so the run first
# slows down and fails only once one write has been blocked for the whole budget. A run of
# another client meanwhile shares the writer and is held back too: this test records what
# happens to it (done, or io_error — never a hang) and checks that the daemon serves DDS and
# HTTP normally once the stalled reader is gone.
source "$(dirname "$0")/common.bash"
start_daemon --workers 2 --stream-stall 2
timeout -k 5 60 "$BENCH" --domain "$DDS_DOMAIN" run stability --duration 600 --rate 1000 --id stalled \
  --reader-depth 8 --stall-after 2 --stall-for 50 --timeout 55 >"$TMP/s" 2>&1 &
s=$!
PIDS+=("$s")
sleep 1
t0=$(date +%s.%N)
timeout -k 5 60 "$BENCH" --domain "$DDS_DOMAIN" run stability --duration 10 --rate 1000 --id other --timeout 45 >"$TMP/o" 2>&1
ro=$?
t1=$(date +%s.%N)
# The stalled run must fail on its own (the stalled reader is still there).
for i in $(seq 1 450); do grep -q 'job id=r-1 .*state=' "$LOG" && break; sleep 0.1; done
t2=$(date +%s.%N)
grep -q '^stalled after_batches' "$TMP/s" && ok "reader stalled after $(field after_batches "$TMP/s") batches" || bad "bench did not stall: $(head -c 300 "$TMP/s")"
grep -q 'job id=r-1 model=stability state=failed .*code=io_error' "$LOG" &&
  ok "stalled reader's run failed with io_error while the reader still stalled ($(echo "$t2 - $t0 + 1" | bc) s after it stalled); worker released" ||
  bad "stalled run did not fail: $(grep 'r-1' "$LOG" | tail -2)"
# SIGTERM: the bench leaves cleanly (deletes its participant), so the daemon drops the
# stalled reader at once instead of after its lease (10 s).
kill -TERM "$s" 2>/dev/null; wait "$s" 2>/dev/null
grep -q '^stopped by signal' "$TMP/s" && ok "stalled bench left on SIGTERM" || bad "stalled bench did not stop cleanly: $(tail -c 300 "$TMP/s")"
sleep 0.5
bench status --timeout 2
grep -q 'request=stalled-0 .*state=failed .*error=io_error message="FrameBatch writes of stalled-0 were blocked for 2 s' "$TMP/out" &&
  ok "its RunStatus says so: failed, io_error, 'FrameBatch writes … blocked for 2 s'" || bad "RunStatus of stalled-0: $(grep stalled-0 "$TMP/out")"
other_state=$(field state "$TMP/o")
echo "info - other client's run meanwhile: exit $ro state=$other_state wall_s=$(echo "$t1 - $t0" | bc) max_gap_ms=$(field max_gap_ms "$TMP/o") $(grep -o 'error=[a-z_]*' "$TMP/o" | head -1)"
case "$other_state" in
  2) [ $ro = 0 ] && ok "other client's run completed intact (held back while the reader stalled)" || bad "other run done but faulty: $(head -c 400 "$TMP/o")" ;;
  3) grep -q io_error "$TMP/o" && ok "other client's run failed with io_error within its stall budget (no hang)" || bad "other run failed otherwise: $(head -c 400 "$TMP/o")" ;;
  *) bad "other client's run neither done nor io_error: exit $ro $(head -c 400 "$TMP/o")" ;;
esac
bench run eps --id after && ok "a run after the stalled reader left is done and continuous" || bad "run after stall: $(head -c 400 "$TMP/out")"
[ "$(curl -s --max-time 10 -o /dev/null -w '%{http_code}' "$URL/healthz")" = 200 ] && ok "HTTP /healthz 200" || bad "healthz"
stop_daemon || bad "steerlabd exit status $?"
finish
