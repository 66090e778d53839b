#!/usr/bin/env bash
# mat.sh — `steerlab run … --mat` and `steerlab sweep … --mat` read back with Debian's
# scipy.io.loadmat (mat_check.py) and compared with the same command's --json output, value
# for value, bit for bit.
set -u
: "${SOURCE_DIR:?}" "${STEERLAB:?}"
PY=/usr/bin/python3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
"$PY" -c 'import scipy.io' 2>/dev/null || { echo "FAIL: Debian python3-scipy missing (deploy/local.sh installs it)"; exit 1; }
check="$PY $SOURCE_DIR/tests/python/mat_check.py"

# run_case NAME ARGS...: the run twice, as MAT and as JSON with the series, then compared.
run_case() {
  local name=$1; shift
  "$STEERLAB" run "$@" --mat "$tmp/$name.mat" >/dev/null || { fail "$name: --mat run exited $?"; return; }
  "$STEERLAB" run "$@" --json --series >"$tmp/$name.json" || { fail "$name: --json run exited $?"; return; }
  $check run "$tmp/$name.mat" "$tmp/$name.json" || fail "$name: MAT differs from --json"
}
run_case stability stability --duration 2 --rate 50
run_case eps eps --duration 0.5 --rate 100 --channels handwheel_torque_nm,rack_force_n --set variant=simplified
run_case pull pull --set speed_kph=100

sweep_case() {
  local name=$1 spec=$2
  echo "$spec" >"$tmp/$name.spec.json"
  "$STEERLAB" sweep "$tmp/$name.spec.json" --workers 2 --quiet --mat "$tmp/$name.mat" >/dev/null ||
    { fail "$name: --mat sweep exited $?"; return; }
  "$STEERLAB" sweep "$tmp/$name.spec.json" --workers 2 --quiet --json >"$tmp/$name.json" ||
    { fail "$name: --json sweep exited $?"; return; }
  $check sweep "$tmp/$name.mat" "$tmp/$name.json" || fail "$name: MAT differs from --json"
}
sweep_case grid '{"model":"stability","design":{"type":"grid","factors":{"caster_deg":[2,4,6],"input":["kingpin_torque","wheel_angle"]}},"metrics":["stable","critical_speed_kph","overshoot_pct"]}'
sweep_case pb '{"model":"returnability","design":{"type":"plackett_burman","runs":8,"factors":{"speed_kph":[10,30],"rack_friction_n":[100,300],"column_friction_nm":[0.1,0.5]}}}'

# A file that cannot be written: exit status 1, the path in the message, no partial file.
"$STEERLAB" run pull --mat "$tmp/no/such/dir/x.mat" >/dev/null 2>"$tmp/err"; rc=$?
[ "$rc" -ne 0 ] && grep -q "no/such/dir/x.mat" "$tmp/err" || fail "unwritable --mat: exit $rc, $(cat "$tmp/err")"
"$STEERLAB" run pull --mat "$tmp/x.mat" --server http://127.0.0.1:1 >/dev/null 2>&1; [ $? -eq 2 ] || fail "--mat with --server must be a usage error"

[ "$failures" -eq 0 ] && echo "mat: all checks passed" || echo "mat: $failures failure(s)"
[ "$failures" -eq 0 ]
