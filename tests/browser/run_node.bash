# run_node.bash — sourced by the playwright tests' .sh scripts (not a test itself: ctest runs
# only *.sh): starts steerlabd on 127.0.0.1 (tests/api/common.bash), runs the named
# tests/browser/*.mjs against it with Debian's Chromium, stops the daemon, and reports.
# Screenshots and downloads land in $BUILD_DIR/artefacts/browser.
. "$(dirname "$0")/../api/common.bash"
SOURCE_DIR=${SOURCE_DIR:-$(cd "$(dirname "$0")/../.." && pwd)}
CHROMIUM=${CHROMIUM:-$(command -v chromium || true)}
[ -n "$CHROMIUM" ] || { echo "FAIL: no chromium (apt-get install chromium; deploy/local.sh lists it)"; exit 1; }
command -v node >/dev/null || { echo "FAIL: no node (deploy/local.sh installs nodejs)"; exit 1; }
[ -d "$SOURCE_DIR/clients/dashboard/node_modules/playwright-core" ] ||
  { echo "FAIL: no playwright-core (run npm ci in clients/dashboard; deploy/local.sh does)"; exit 1; }

# run_mjs FILE.mjs [steerlabd flags...]
run_mjs() {
  local mjs=$1; shift
  start_daemon "$@"
  URL=$URL SOURCE_DIR=$SOURCE_DIR CHROMIUM=$CHROMIUM ARTEFACTS=$BUILD_DIR/artefacts/browser \
    timeout -k 5 280 node "$(dirname "$0")/$mjs"
  local rc=$?
  stop_daemon
  local st=$?
  [ "$st" = 0 ] || { echo "FAIL - steerlabd exited $st on SIGTERM"; tail -20 "$LOG"; rc=1; }
  if grep -q 'status=404' "$LOG"; then echo "FAIL - the page asked for something the daemon does not serve:"; grep 'status=404' "$LOG" | head; rc=1; fi
  exit "$rc"
}
