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

# -- 2. during a shutdown: 503 for a new connection, at once
start_daemon --grace 20
long=$(long_body 30)
curl -s -N --max-time 30 -H 'Accept: application/x-ndjson' -H 'Content-Type: application/json' \
  --data-binary "$long" "$URL/v1/runs" >"$TMP/stream" &
PIDS+=("$!")
for _ in $(seq 1 200); do [ -s "$TMP/stream" ] && break; sleep 0.05; done
kill -TERM "$PID"
for _ in $(seq 1 100); do grep -q 'msg=stopping' "$LOG" && break; sleep 0.05; done
t0=$(date +%s.%N)
expect_status "POST /v1/runs while stopping" 503 POST /v1/runs '{"model":"pull"}'
check "... answered at once (under 5 s)" less_than "$(since "$t0")" 5
t0=$(date +%s.%N)
check "GET /healthz while stopping: 503" test "$(http GET /healthz)" = 503
check "... says stopping" jq -e '.status == "stopping"' "$TMP/body"
expect_status "POST /v1/sweeps while stopping" 503 POST /v1/sweeps '{"model":"pull","cases":[{}]}'
check "... both answered at once (under 5 s)" less_than "$(since "$t0")" 5
check "reads are still served while stopping" test "$(http GET /v1/models)" = 200
wait_daemon
check "the daemon exits 0 after the stop" test $? = 0
finish
