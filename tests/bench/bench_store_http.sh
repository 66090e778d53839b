#!/usr/bin/env bash
# bench_store_http.sh STEERLABD [daemon flags...] — POST /v1/runs throughput of steerlabd with
# and without its result store: distinct stability requests (no cache hits) from 2 clients;
# prints runs/s metrics-only (default output) and with 10 channels x 10,001 frames, and the
# data folder size. Run it twice: plain, then with --no-store. Prints figures, asserts nothing.
set -u
D=$1; shift
T=$(mktemp -d)
"$D" --listen 127.0.0.1:0 --port-file "$T/port" --no-dds --log-level warn --data "$T/data" "$@" 2>"$T/log" &
P=$!
for _ in $(seq 1 100); do [ -s "$T/port" ] && break; sleep 0.05; done
U=http://127.0.0.1:$(cat "$T/port")/v1/runs
run() { # run N OUTPUT
  local n=$1 out=$2
  seq 1 "$n" | awk -v o="$out" '{printf "{\"model\":\"stability\",\"params\":{\"speed_kph\":%.4f},\"output\":%s}\n", 20 + $1 / 1000, o}' >"$T/reqs"
  local t0=$(date +%s.%N)
  xargs -P2 -d '\n' -I{} curl -s -o /dev/null --max-time 60 -H 'Content-Type: application/json' --data-binary {} "$U" <"$T/reqs"
  local t1=$(date +%s.%N)
  echo "$n $(echo "$n / ($t1 - $t0)" | bc -l)"
}
read n r < <(run 400 '{}'); printf '  metrics only (stability defaults): %.0f runs/s (%d runs)\n' "$r" "$n"
read n r < <(run 100 '{"duration_s":10,"sample_rate_hz":1000}'); printf '  10 x 10,001 frames: %.1f runs/s (%d runs)\n' "$r" "$n"
kill -TERM $P; wait $P 2>/dev/null
du -sh "$T" | cut -f1 | sed 's/^/  data folder: /'
rm -rf "$T"
