#!/usr/bin/env bash
# Paced mode (RunRequest.pace): frames published at pace × wall clock on the writer that
# offers the 100 ms deadline. A run that keeps up takes duration/pace of wall time with a
# small lag; a run whose model cannot keep up misses the reader's requested deadline and
# reports its lag in RunStatus.
source "$(dirname "$0")/common.bash"
start_daemon --workers 2
bench run stability --duration 2 --rate 100 --pace 1 --paced-reader --timeout 30
wall=$(field wall_s); lag=$(field lag_s)
echo "info - on time: wall_s=$wall lag_s=${lag:-0} max_gap_ms=$(field max_gap_ms) deadline_missed=$(field deadline_missed)"
[ "$(field ok)" = 1 ] && ok "paced run done and continuous" || bad "paced run: $(head -c 300 "$TMP/out")"
awk -v w="$wall" 'BEGIN { exit !(w >= 1.95 && w <= 2.5) }' && ok "2 s of frames took $wall s of wall time at pace 1" || bad "wall $wall s for 2 s at pace 1"
awk -v g="$(field max_gap_ms)" 'BEGIN { exit !(g < 100) }' && ok "batches at most $(field max_gap_ms) ms apart (deadline 100 ms)" || bad "gap $(field max_gap_ms) ms"
bench run stability --duration 1 --rate 100 --pace 4 --paced-reader --timeout 30
awk -v w="$(field wall_s)" 'BEGIN { exit !(w >= 0.24 && w <= 0.6) }' && ok "pace 4: 1 s of frames in $(field wall_s) s" || bad "pace 4 wall $(field wall_s)"
# Far too fast a pace for the model: it falls behind, the deadline lapses.
bench run nibble --duration 200 --pace 1000 --paced-reader --timeout 60
echo "info - behind: wall_s=$(field wall_s) lag_s=$(field lag_s) max_gap_ms=$(field max_gap_ms) deadline_missed=$(field deadline_missed)"
[ "$(field deadline_missed)" -ge 1 ] 2>/dev/null && ok "model behind: $(field deadline_missed) requested-deadline misses" || bad "no deadline miss: $(head -c 400 "$TMP/out")"
awk -v l="$(field lag_s)" 'BEGIN { exit !(l > 0.1) }' && ok "RunStatus lag_s = $(field lag_s) s" || bad "lag $(field lag_s)"
[ "$(field ok)" = 1 ] && ok "the late run still delivers every frame in order" || bad "late run: $(head -c 300 "$TMP/out")"
grep -q 'msg=dds_paced_deadline_missed' "$LOG" && ok "daemon logged the offered-deadline misses" || bad "no offered deadline miss in the log"
stop_daemon || bad "steerlabd exit status $?"
finish
