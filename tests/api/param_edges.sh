#!/usr/bin/env bash
# param_edges.sh — no in-range input gives 500 (issue 15, findings 6 and 1): every model's
# every parameter at min, max and the doubles next to them, every choice, and the output
# options' edges, through the daemon (param_edges.py says what each answer must be). Every
# answer must be strict UTF-8 JSON. Bounded: about 2,100 short runs (0.5 s of model time, 4 s
# for returnability), each with max_wall_s = 2, two at a time on two workers.
. "$(dirname "$0")/common.bash"
command -v python3 >/dev/null || { echo "FAIL: python3 is needed"; exit 1; }
start_daemon --workers 2 --queue 64
if python3 "$(dirname "$0")/param_edges.py" "$URL"; then ok "every edge answered as it must"
else bad "some edges answered wrongly (FAIL lines above)"; fi
check "the daemon stopped cleanly" stop_daemon
[ "$FAILS" -eq 0 ] || { echo "$FAILS failure(s)"; exit 1; }
echo "all passed"
