#!/usr/bin/env bash
# Paced mode (RunRequest.pace): frames published at pace × wall clock on the writer that
# offers the 100 ms deadline. A paced run cannot be early: it takes at least duration/pace of
# wall time on any build (asserted); how close to that it stays, its lag and its longest gap
# between batches depend on the machine's load and are printed, not asserted (benchmarks
# measure, tests assert). A run whose model cannot keep up — nibble at pace 1000, whose 200 s
# need ~4 s in a Release build and longer in any other, i.e. ~50× slower than the pace asks —
# misses the reader's requested deadline and reports its lag in RunStatus.
source "$(dirname "$0")/common.bash"
start_daemon --workers 2
bench run stability --duration 2 --rate 100 --pace 1 --paced-reader --timeout 30
wall=$(field wall_s); lag=$(field lag_s)
echo "info - on time: wall_s=$wall lag_s=${lag:-0} max_gap_ms=$(field max_gap_ms) deadline_missed=$(field deadline_missed)"
[ "$(field ok)" = 1 ] && ok "paced run done and continuous" || bad "paced run: $(head -c 300 "$TMP/out")"
awk -v w="$wall" 'BEGIN { exit !(w >= 1.95) }' && ok "2 s of frames took $wall s (>= 2 s) of wall time at pace 1" || bad "wall $wall s for 2 s at pace 1: not paced"
bench run stability --duration 1 --rate 100 --pace 4 --paced-reader --timeout 30
echo "info - pace 4: wall_s=$(field wall_s) max_gap_ms=$(field max_gap_ms)"
[ "$(field ok)" = 1 ] && awk -v w="$(field wall_s)" 'BEGIN { exit !(w >= 0.24) }' && ok "pace 4: 1 s of frames in $(field wall_s) s (>= 0.25 s)" || bad "pace 4: $(head -c 300 "$TMP/out")"
# Far too fast a pace for the model: it falls behind, the deadline lapses.
bench run nibble --duration 200 --pace 1000 --paced-reader --timeout 120
echo "info - behind: wall_s=$(field wall_s) lag_s=$(field lag_s) max_gap_ms=$(field max_gap_ms) deadline_missed=$(field deadline_missed)"
[ "$(field deadline_missed)" -ge 1 ] 2>/dev/null && ok "model behind: $(field deadline_missed) requested-deadline misses" || bad "no deadline miss: $(head -c 400 "$TMP/out")"
awk -v l="$(field lag_s)" 'BEGIN { exit !(l > 0.1) }' && ok "RunStatus lag_s = $(field lag_s) s" || bad "lag $(field lag_s)"
[ "$(field ok)" = 1 ] && ok "the late run still delivers every frame in order" || bad "late run: $(head -c 300 "$TMP/out")"
grep -q 'msg=dds_paced_deadline_missed' "$LOG" && ok "daemon logged the offered-deadline misses" || bad "no offered deadline miss in the log"
stop_daemon || bad "steerlabd exit status $?"
finish
