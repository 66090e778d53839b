# daemon.bash — sourced by tests/python/*.sh (not a test itself: ctest runs only *.sh).
# Debian's python3 (never a pyenv or venv one, so a fresh CI machine runs the same), the
# client package on PYTHONPATH (the tests need no pip install), and a steerlabd on 127.0.0.1
# with a free port that is killed when the test exits.
set -u
: "${SOURCE_DIR:?}" "${BUILD_DIR:?}"
STEERLABD=${STEERLABD:-$BUILD_DIR/server/steerlabd}
PY=/usr/bin/python3
[ -x "$PY" ] || { echo "FAIL: no Debian python3 at $PY (deploy/local.sh installs it)"; exit 1; }
[ -x "$STEERLABD" ] || { echo "SKIP: no steerlabd at $STEERLABD"; exit 77; }
export PYTHONPATH=$SOURCE_DIR/clients/python
export PYTHONDONTWRITEBYTECODE=1
TMP=$(mktemp -d)
DPID=
cleanup() { # SIGTERM (a clean stop, so ASan's leak check runs), SIGKILL after 10 s
  if [ -n "$DPID" ]; then
    kill -TERM "$DPID" 2>/dev/null
    for _ in $(seq 1 200); do kill -0 "$DPID" 2>/dev/null || break; sleep 0.05; done
    kill -KILL "$DPID" 2>/dev/null
    wait "$DPID" 2>/dev/null
  fi
  rm -rf "$TMP"
}
trap cleanup EXIT

# start_daemon [FLAGS...]: sets STEERLAB_URL (exported) and DPID.
start_daemon() {
  "$STEERLABD" --listen 127.0.0.1:0 --port-file "$TMP/port" --no-dds "$@" 2>"$TMP/steerlabd.log" &
  DPID=$!
  for _ in $(seq 1 200); do
    [ -s "$TMP/port" ] && break
    kill -0 "$DPID" 2>/dev/null || { echo "FAIL: steerlabd exited at start-up"; cat "$TMP/steerlabd.log"; exit 1; }
    sleep 0.05
  done
  [ -s "$TMP/port" ] || { echo "FAIL: steerlabd did not start"; exit 1; }
  export STEERLAB_URL=http://127.0.0.1:$(cat "$TMP/port")
}
