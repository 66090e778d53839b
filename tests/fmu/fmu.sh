#!/usr/bin/env bash
# fmu.sh — `steerlab fmu` for eps and stability, checked as a foreign tool sees the FMU:
# unzipped, its modelDescription.xml checked against the standard's offline rules
# (check_description.py), then loaded by tests/fmu/importer.c (dlopen, instantiate, set
# parameters by name, step, get outputs) with communication steps of 1 ms and 10 ms and
# compared with `steerlab run --rate 1000 --csv` of the same parameters (compare.py).
set -u
: "${SOURCE_DIR:?}" "${STEERLAB:?}" "${FMU_IMPORTER:?}"
PY=/usr/bin/python3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0
fail() { echo "FAIL - $*"; fails=$((fails + 1)); }
ok() { echo "ok   - $*"; }

# case MODEL STOP RUNARGS... -- FMUARGS...: one model, both step sizes.
fmu_case() {
  local m=$1 stop=$2; shift 2
  local run=() fmuargs=()
  while [ $# -gt 0 ] && [ "$1" != -- ]; do run+=("$1"); shift; done
  shift
  fmuargs=("$@")
  "$STEERLAB" fmu "$m" -o "$tmp/$m.fmu" || { fail "steerlab fmu $m exited $?"; return; }
  mkdir -p "$tmp/$m" && (cd "$tmp/$m" && unzip -q "../$m.fmu") || { fail "$m.fmu does not unzip"; return; }
  xmllint --noout "$tmp/$m/modelDescription.xml" || fail "$m: modelDescription.xml is not well-formed XML"
  $PY "$SOURCE_DIR/tests/fmu/check_description.py" "$tmp/$m" && ok "$m: modelDescription.xml rules" || fail "$m: modelDescription.xml rules"
  "$STEERLAB" run "$m" --duration "$stop" --rate 1000 --csv "$tmp/$m.run.csv" "${run[@]}" >/dev/null ||
    { fail "$m: steerlab run exited $?"; return; }
  for step in 0.001 0.01; do
    local every; every=$(awk -v s="$step" 'BEGIN { printf "%d", s * 1000 + 0.5 }')
    if "$FMU_IMPORTER" "$tmp/$m" "$step" "$stop" "${fmuargs[@]}" >"$tmp/$m.$step.csv" 2>"$tmp/$m.$step.err"; then
      $PY "$SOURCE_DIR/tests/fmu/compare.py" "$tmp/$m.$step.csv" "$tmp/$m.run.csv" "$every" &&
        ok "$m: FMU with $step s steps equals steerlab run" || fail "$m: FMU with $step s steps differs"
    else
      fail "$m: importer with $step s steps exited $?: $(head -c 400 "$tmp/$m.$step.err")"
    fi
  done
}
fmu_case eps 1 --set speed_kph=60 -- speed_kph=60
fmu_case stability 2 --set caster_deg=5 --set input=wheel_angle -- caster_deg=5 input=1
# The frame clock declared in the description, set by the master: 500 Hz frames, 10 ms steps.
"$STEERLAB" run stability --duration 1 --rate 500 --csv "$tmp/s500.csv" >/dev/null
if "$FMU_IMPORTER" "$tmp/stability" 0.01 1 frame_rate_hz=500 >"$tmp/f500.csv" 2>"$tmp/f500.err"; then
  $PY "$SOURCE_DIR/tests/fmu/compare.py" "$tmp/f500.csv" "$tmp/s500.csv" 5 &&
    ok "frame_rate_hz = 500 set by the master: equals steerlab run --rate 500" || fail "frame_rate_hz = 500 differs"
else
  fail "frame_rate_hz=500: $(head -c 300 "$tmp/f500.err")"
fi

# Refusals a master must see: a step that is not a whole number of frames; a parameter out of
# range; a token for other tables (the binary refuses to instantiate).
"$FMU_IMPORTER" "$tmp/stability" 0.0015 0.003 >/dev/null 2>"$tmp/e1" && fail "a 1.5 ms step was accepted"
grep -q "whole number of frames" "$tmp/e1" && ok "a 1.5 ms step is refused with its reason" || fail "1.5 ms step: $(cat "$tmp/e1")"
"$FMU_IMPORTER" "$tmp/stability" 0.01 0.1 caster_deg=1e9 >/dev/null 2>"$tmp/e2" && fail "caster_deg=1e9 was accepted"
grep -q "caster_deg" "$tmp/e2" && ok "an out-of-range parameter is refused by name" || fail "caster_deg=1e9: $(cat "$tmp/e2")"
sed -i 's/instantiationToken="{steerlab:stability:[0-9a-f]*}"/instantiationToken="{steerlab:stability:0000000000000000}"/' "$tmp/stability/modelDescription.xml"
"$FMU_IMPORTER" "$tmp/stability" 0.01 0.1 >/dev/null 2>"$tmp/e3" && fail "a wrong token was accepted"
grep -q "instantiation token" "$tmp/e3" && ok "a token for other tables is refused" || fail "wrong token: $(cat "$tmp/e3")"

[ "$fails" = 0 ] && echo "fmu: all checks passed" || echo "fmu: $fails failure(s)"
[ "$fails" = 0 ]
