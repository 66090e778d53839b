# common.bash — sourced by tests/api/*.sh (not a test itself: ctest runs only *.sh).
# Starts steerlabd on 127.0.0.1 with a free port, offers small assertions, and stops every
# daemon it started when the test exits. Each test is bounded: curl calls carry --max-time,
# waits have deadlines, and ctest's TIMEOUT is the last resort.
set -u
BUILD_DIR=${BUILD_DIR:-$(cd "$(dirname "$0")/../.." && pwd)/build}
STEERLABD=${STEERLABD:-$BUILD_DIR/server/steerlabd}
CLIENT=${CLIENT:-$(dirname "$STEERLABD")/steerlab_api_client}
TMP=$(mktemp -d)
PIDS=()
FAILS=0

cleanup() {
  for p in "${PIDS[@]}"; do kill -KILL "$p" 2>/dev/null; done
  rm -rf "$TMP"
}
trap cleanup EXIT

[ -x "$STEERLABD" ] || { echo "SKIP: no steerlabd at $STEERLABD"; exit 77; }
[ -x "$CLIENT" ] || { echo "FAIL: no test client at $CLIENT"; exit 1; }

# start_daemon [FLAGS...]: sets PORT, PID, LOG, URL.
start_daemon() {
  local pf=$TMP/port.$RANDOM
  LOG=$TMP/steerlabd.$RANDOM.log
  # --no-dds: HTTP tests must not answer the DDS tests' requests on the same domain
  "$STEERLABD" --listen 127.0.0.1:0 --port-file "$pf" --no-dds "$@" 2>"$LOG" &
  PID=$!
  PIDS+=("$PID")
  for _ in $(seq 1 200); do
    [ -s "$pf" ] && break
    kill -0 "$PID" 2>/dev/null || { echo "FAIL: steerlabd exited at start-up"; cat "$LOG"; exit 1; }
    sleep 0.05
  done
  [ -s "$pf" ] || { echo "FAIL: steerlabd did not start"; cat "$LOG"; exit 1; }
  PORT=$(cat "$pf")
  URL=http://127.0.0.1:$PORT
}

# stop_daemon: SIGTERM, wait (bounded), returns the exit status. (A second SIGTERM during a
# stop exits at once: a test that sent its own SIGTERM waits with wait_daemon instead.)
stop_daemon() {
  kill -TERM "$PID" 2>/dev/null
  wait_daemon
}

# wait_daemon: waits for the daemon to exit (bounded, 30 s), returns the exit status.
wait_daemon() {
  local i
  for i in $(seq 1 600); do kill -0 "$PID" 2>/dev/null || break; sleep 0.05; done
  if kill -0 "$PID" 2>/dev/null; then echo "FAIL: steerlabd did not stop within 30 s"; return 99; fi
  wait "$PID"
}

ok() { echo "ok   - $*"; }
bad() { echo "FAIL - $*"; FAILS=$((FAILS + 1)); }
check() { # check DESCRIPTION COMMAND...
  local d=$1; shift
  if "$@" >/dev/null 2>&1; then ok "$d"; else bad "$d"; fi
}

# http METHOD PATH [BODY] [extra curl args...]: prints the status, body in $TMP/body,
# headers in $TMP/headers.
http() {
  local m=$1 p=$2; shift 2
  local body=()
  if [ $# -gt 0 ]; then body=(--data-binary "$1"); shift; fi
  curl -s --max-time 60 -o "$TMP/body" -D "$TMP/headers" -w '%{http_code}' -X "$m" \
    -H 'Content-Type: application/json' "${body[@]}" "$@" "$URL$p"
}

# expect_status DESCRIPTION WANT METHOD PATH [BODY] [curl args]: checks status (and for
# 4xx/5xx a JSON error body with a code).
expect_status() {
  local d=$1 want=$2; shift 2
  local got
  got=$(http "$@")
  if [ "$got" != "$want" ]; then bad "$d: status $got, wanted $want; body: $(head -c 300 "$TMP/body")"; return 1; fi
  if [ "$want" -ge 400 ] && ! jq -e '.error.code | type == "string"' "$TMP/body" >/dev/null 2>&1; then
    bad "$d: $want without a JSON error body: $(head -c 300 "$TMP/body")"; return 1
  fi
  ok "$d ($want)"
}

header() { grep -i "^$1:" "$TMP/headers" | head -1 | cut -d' ' -f2- | tr -d '\r'; }

# wait_state RUN_ID STATE... : polls GET /v1/runs/{id} until its state is one of them (20 s).
wait_state() {
  local id=$1; shift
  local s
  for _ in $(seq 1 400); do
    s=$(curl -s --max-time 5 "$URL/v1/runs/$id" | jq -r .state)
    for w in "$@"; do [ "$s" = "$w" ] && { echo "$s"; return 0; }; done
    sleep 0.05
  done
  echo "$s"; return 1
}

# wait_sweep ID: polls GET /v1/sweeps/{id} until the sweep has ended (done or canceled, 60 s);
# prints the last state seen.
wait_sweep() {
  local s
  for _ in $(seq 1 600); do
    s=$(curl -s --max-time 5 "$URL/v1/sweeps/$1" | jq -r .sweep.state)
    [ "$s" = done ] || [ "$s" = canceled ] && { echo "$s"; return 0; }
    sleep 0.1
  done
  echo "$s"; return 1
}

# A model and a request that keeps a worker busy for a long time (bounded by max_wall_s):
# the first registered model at its default rate for ~5 million frames, no sink.
long_body() {
  # Long by construction: a paced run (pace 1: wall time = simulated time) of an hour, so it
  # is still running when the test acts however fast the build is; wall limit $1 s.
  local wall=${1:-20}
  curl -s --max-time 10 "$URL/v1/models" | jq -c --argjson wall "$wall" '.models[0] |
    {model: .name, output: {duration_s: 3600, pace: 1, max_wall_s: $wall}}'
}

# since T0: seconds elapsed since T0 (a `date +%s.%N` value); less_than A B: A < B.
since() { awk -v a="$(date +%s.%N)" -v b="$1" 'BEGIN { printf "%.3f", a - b }'; }
less_than() { awk -v a="$1" -v b="$2" 'BEGIN { exit !(a < b) }'; }

finish() {
  if [ "$FAILS" -gt 0 ]; then echo "$FAILS check(s) failed"; exit 1; fi
  echo "all checks passed"; exit 0
}
