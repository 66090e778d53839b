#!/usr/bin/env bash
# client.sh — the Python client's unit tests (test_client.py, python3's unittest) against a
# live steerlabd; the reference values come from the `steerlab` CLI ($STEERLAB).
. "$(dirname "$0")/daemon.bash"
: "${STEERLAB:?}"
start_daemon --workers 2
"$PY" "$SOURCE_DIR/tests/python/test_client.py" -v 2>&1
