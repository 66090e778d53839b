#!/usr/bin/env bash
# protocol.sh — issue 15 finding 10, the HTTP parts:
#   1. Content-Length -1, 2^64 and garbage: answered 400/413 with Connection: close and the
#      connection closed, before any handler runs; the daemon keeps serving. libmicrohttpd
#      0.9.75 (Debian 12) answers these from its own header parser, before any application
#      callback, and repeats its header block once (docs/security.md, "Known limits"): the
#      test reports the repeat as a note, and fails on anything else.
#   2. During a shutdown (SIGTERM with a run still going) a new connection gets 503 at once,
#      /healthz says "stopping", and nothing hangs.
. "$(dirname "$0")/common.bash"

# raw REQUEST: sends bytes on a fresh connection, prints everything until the server closes
# (at most 5 s), then "closed=1" or "closed=0".
raw() {
  python3 - "$PORT" "$1" <<'PY'
import socket, sys, time
s = socket.create_connection(("127.0.0.1", int(sys.argv[1])), timeout=5)
s.sendall(sys.argv[2].encode().decode("unicode_escape").encode("latin-1"))
data, closed, end = b"", 0, time.monotonic() + 5
while time.monotonic() < end:
    try:
        x = s.recv(65536)
    except socket.timeout:
        break
    if not x:
        closed = 1
        break
    data += x
sys.stdout.write(data.decode("latin-1") + "\nclosed=%d\n" % closed)
PY
}

start_daemon
for cl in -1 18446744073709551616 99999999999999999999999 12x; do
  want=400
  [ "$cl" = -1 ] || [ "$cl" = 12x ] || want=413
  out=$(raw "POST /v1/runs HTTP/1.1\r\nHost: 127.0.0.1:$PORT\r\nContent-Type: application/json\r\nContent-Length: $cl\r\n\r\n{}")
  first=$(head -1 <<<"$out" | tr -d '\r')
  check "Content-Length: $cl → $want first" test "$first" = "HTTP/1.1 $want $(sed -n 's/^HTTP\/1.1 [0-9]* //p' <<<"$first")"
  check "... status is $want" grep -q "^HTTP/1.1 $want " <<<"$first"
  check "... with Connection: close" grep -qi '^Connection: close' <<<"$out"
  check "... and the connection closed" grep -q '^closed=1$' <<<"$out"
  n=$(grep -c '^HTTP/1.1 ' <<<"$out")
  [ "$n" -gt 1 ] && echo "note - Content-Length: $cl: libmicrohttpd repeated its header block ($n status lines; known 0.9.75 behaviour, docs/security.md)"
done
check "no handler ran for them (no request log line for POST)" bash -c "! grep -q 'msg=request method=POST' '$LOG'"
expect_status "the daemon still serves" 200 GET /healthz
stop_daemon

# -- 2. during a shutdown: 503 for new work while a run is still going. A hanging request
# would wait for the exit, which the 60 s grace holds off: answers must come well before it.
start_daemon --grace 60
long=$(long_body 120)
curl -s -N --max-time 90 -D "$TMP/sheaders" -H 'Accept: application/x-ndjson' \
  -H 'Content-Type: application/json' --data-binary "$long" "$URL/v1/runs" >"$TMP/stream" &
PIDS+=("$!")
for _ in $(seq 1 400); do [ -s "$TMP/stream" ] && break; sleep 0.05; done
run=$(grep -i '^X-Run-Id:' "$TMP/sheaders" | cut -d' ' -f2 | tr -d '\r')
kill -TERM "$PID"
for _ in $(seq 1 200); do grep -q 'msg=stopping' "$LOG" && break; sleep 0.05; done
t0=$(date +%s.%N)
expect_status "POST /v1/runs while stopping" 503 POST /v1/runs '{"model":"pull"}'
check "GET /healthz while stopping: 503" test "$(http GET /healthz)" = 503
check "... says stopping" jq -e '.status == "stopping"' "$TMP/body"
expect_status "POST /v1/sweeps while stopping" 503 POST /v1/sweeps '{"model":"pull","cases":[{}]}'
check "... all answered long before the grace ends (under 30 s)" less_than "$(since "$t0")" 30
check "reads are still served while stopping" test "$(http GET /v1/models)" = 200
check "the run was still going" test "$(http GET "/v1/runs/$run")" = 200
# End the run, so the daemon exits now instead of at the end of its grace.
curl -s --max-time 10 -X DELETE "$URL/v1/runs/$run" >/dev/null
wait_daemon
check "the daemon exits 0 after the stop" test $? = 0
finish
