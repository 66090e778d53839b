# common.bash — sourced by tests/dds/*.sh (not a test itself). Starts steerlabd with DDS on
# its own domain (DDS_DOMAIN, one per test, so tests run in parallel without seeing each
# other), drives it with steerlab-bench, and stops every process it started on exit.
# Every participant uses deploy/cyclonedds/loopback.xml through CYCLONEDDS_URI (interface lo,
# no multicast, peer 127.0.0.1): no DDS packet leaves the machine. Every wait is bounded.
set -u
SOURCE_DIR=${SOURCE_DIR:-$(cd "$(dirname "$0")/../.." && pwd)}
BUILD_DIR=${BUILD_DIR:-$SOURCE_DIR/build}
STEERLABD=${STEERLABD:-$BUILD_DIR/server/steerlabd}
BENCH=${BENCH:-$BUILD_DIR/clients/bench/steerlab-bench}
STEERLAB=${STEERLAB:-$BUILD_DIR/clients/cli/steerlab}
DDS_DOMAIN=${DDS_DOMAIN:-42}
export CYCLONEDDS_URI=${CYCLONEDDS_URI:-file://$SOURCE_DIR/deploy/cyclonedds/loopback.xml}
case "$CYCLONEDDS_URI" in
  *loopback.xml*) ;;
  *) echo "FAIL: CYCLONEDDS_URI=$CYCLONEDDS_URI is not the loopback configuration"; exit 1 ;;
esac
TMP=$(mktemp -d)
PIDS=()
FAILS=0

cleanup() {
  for p in "${PIDS[@]}"; do kill -KILL "$p" 2>/dev/null; done
  [ -n "${KEEP_TMP:-}" ] && echo "kept $TMP" || rm -rf "$TMP"
}
trap cleanup EXIT

[ -x "$STEERLABD" ] || { echo "FAIL: no steerlabd at $STEERLABD"; exit 1; }
[ -x "$BENCH" ] || { echo "FAIL: no steerlab-bench at $BENCH"; exit 1; }

ok() { echo "ok   - $*"; }
bad() { echo "FAIL - $*"; FAILS=$((FAILS + 1)); }

# start_daemon [FLAGS...]: steerlabd on a free HTTP port and DDS domain $DDS_DOMAIN; sets
# PID, LOG, URL. Fails unless the daemon joined DDS.
start_daemon() {
  local pf=$TMP/port.$RANDOM
  LOG=$TMP/steerlabd.$RANDOM.log
  "$STEERLABD" --listen 127.0.0.1:0 --port-file "$pf" --dds-domain "$DDS_DOMAIN" "$@" 2>"$LOG" &
  PID=$!
  PIDS+=("$PID")
  local i
  for i in $(seq 1 200); do
    [ -s "$pf" ] && break
    kill -0 "$PID" 2>/dev/null || { echo "FAIL: steerlabd exited at start-up"; cat "$LOG"; exit 1; }
    sleep 0.05
  done
  [ -s "$pf" ] || { echo "FAIL: steerlabd did not start"; cat "$LOG"; exit 1; }
  URL=http://127.0.0.1:$(cat "$pf")
  grep -q 'msg=dds_joined' "$LOG" || { echo "FAIL: steerlabd did not join DDS"; cat "$LOG"; exit 1; }
}

# stop_daemon: SIGTERM, wait at most 30 s; returns the exit status.
stop_daemon() {
  kill -TERM "$PID" 2>/dev/null
  local i
  for i in $(seq 1 600); do kill -0 "$PID" 2>/dev/null || break; sleep 0.05; done
  if kill -0 "$PID" 2>/dev/null; then echo "FAIL: steerlabd did not stop within 30 s"; return 99; fi
  wait "$PID"
}

# bench ARGS...: steerlab-bench on our domain, bounded by `timeout`; output in $TMP/out,
# errors in $TMP/err; returns its exit status.
bench() {
  timeout -k 5 120 "$BENCH" --domain "$DDS_DOMAIN" "$@" >"$TMP/out" 2>"$TMP/err"
}

# field NAME [FILE]: the value of NAME=… on the summary line (or the first request line).
field() {
  local f=${2:-$TMP/out}
  grep -m1 -o "\b$1=[^ ]*" "$f" | head -1 | cut -d= -f2-
}

finish() {
  if [ "$FAILS" -ne 0 ]; then
    echo "$FAILS check(s) failed"
    [ -n "${LOG:-}" ] && [ -f "$LOG" ] && { echo "--- daemon log (tail)"; tail -30 "$LOG"; }
    exit 1
  fi
  echo "all checks passed"
  exit 0
}
