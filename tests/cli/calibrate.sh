#!/usr/bin/env bash
# tests/cli/calibrate.sh — black-box test of `steerlab calibrate` and of docs/calibration.md's
# commands (run verbatim, from a directory where docs/ is the source tree's):
#   - the pull paper's calibration to the measured pull distances: the fitted lines the doc
#     shows, the document's fitted values (marked fitted), exit 0;
#   - the ill-posed variant exits 2 naming both plysteer forces;
#   - a measured history from `steerlab run --csv`, fitted back; with seeded noise (a
#     Park–Miller generator in awk: exact in doubles, the same on every awk) the known values
#     lie in the reported 95 % intervals;
#   - bad CSVs exit 2 naming the problem; `steerlab sweep` takes a calibration spec too.
# Bounded: every command runs under `timeout`.
set -u
STEERLAB=${STEERLAB:?set STEERLAB to the steerlab binary}
SRC=${SOURCE_DIR:-$(cd "$(dirname "$0")/../.." && pwd)}
DOC=$SRC/docs/calibration.md
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }
steerlab() { timeout 120 "$STEERLAB" "$@"; }
cd "$T" && ln -s "$SRC/docs" docs || exit 1
doc_has() { grep -qF -- "$1" "$DOC" || fail "docs/calibration.md no longer shows: $1"; }

# 1. the pull paper, as the doc shows it
cmd='steerlab calibrate docs/examples/calibrate_pull_paper.json'
doc_has "\$ $cmd"
$cmd >"$T/pull.txt" 2>"$T/pull.err" || fail "$cmd exited $? ($(cat "$T/pull.err"))"
sed -n "/^\\\$ ${cmd//\//\\/}\$/,/^\`\`\`/p" "$DOC" | sed '1d;$d' >"$T/want.txt"
[ "$(wc -l <"$T/want.txt")" -ge 4 ] || fail "the doc's output block is missing"
head -n "$(wc -l <"$T/want.txt")" "$T/pull.txt" | cmp -s - "$T/want.txt" ||
  { fail "the pull calibration prints other lines than the doc shows:"; diff "$T/want.txt" "$T/pull.txt" >&2; }
steerlab calibrate docs/examples/calibrate_pull_paper.json --json >"$T/pull.json" ||
  fail "calibrate --json exited $?"
jq -e '.calibration.state == "converged" and .sweep.design == "calibration"
       and ([.calibration.free[] | .kind] == ["fitted","fitted"])
       and (.calibration.fitted.plysteer_cw_n - 306.428 | fabs) < 1e-3
       and (.calibration.fitted.cornering_stiffness_n_per_deg - 3939.03 | fabs) < 1e-2
       and ([.cases[].metrics.pull_distance_m] | (.[0] - 0.58 | fabs) < 1e-9 and (.[1] - 0.96 | fabs) < 1e-9)
       and .calibration.dof == 0 and .calibration.free[0].ci95 == null
       and .calibration.runs > 0 and .calibration.evaluations > 0' "$T/pull.json" >/dev/null ||
  fail "the pull calibration document: $(jq -c .calibration "$T/pull.json" | head -c 600)"
# steerlab sweep runs the same spec as a study
steerlab sweep docs/examples/calibrate_pull_paper.json --json --quiet >"$T/sweep.json" ||
  fail "sweep of a calibration spec exited $?"
jq -e '.calibration.state == "converged"' "$T/sweep.json" >/dev/null || fail "sweep: not converged"

# 2. ill-posed: both plysteer forces
steerlab calibrate docs/examples/calibrate_pull_ill_posed.json >/dev/null 2>"$T/ill.err"
rc=$?
[ $rc = 2 ] || fail "the ill-posed calibration exited $rc, not 2"
grep -q "ill-posed" "$T/ill.err" && grep -q "plysteer_cw_n" "$T/ill.err" &&
  grep -q "plysteer_ccw_n" "$T/ill.err" || fail "ill-posed message: $(cat "$T/ill.err")"

# 3. a measured history, the doc's two commands verbatim
run1='steerlab run stability --set caster_deg=4.5 --set steer_damping_nm_s_per_rad=8 --duration 3 --rate 20 --channels yaw_rate_deg_per_s,steer_angle_deg --csv measured.csv'
run2='steerlab calibrate docs/examples/calibrate_stability_measured.json --measured measured.csv'
doc_has "$run1"
doc_has "$run2"
$run1 >/dev/null || fail "$run1 exited $?"
$run2 --json >"$T/m.json" || fail "$run2 exited $?"
jq -e '.calibration.kind == "measured" and .calibration.measured.samples == 61
       and (.calibration.fitted.caster_deg - 4.5 | fabs) < 1e-6
       and (.calibration.fitted.steer_damping_nm_s_per_rad - 8 | fabs) < 1e-5' "$T/m.json" >/dev/null ||
  fail "measured fit: $(jq -c .calibration.fitted "$T/m.json")"
# seeded Gaussian noise of 0.01 (the spec's channel_scale) on every measured value
for seed in 11 12 13; do
  awk -F, -v seed=$seed 'BEGIN { OFS = ","; s = seed }
    function u() { s = (s * 16807) % 2147483647; return s / 2147483647 }
    NR == 1 { print; next }
    { for (i = 2; i <= NF; i++) $i = $i + 0.01 * sqrt(-2 * log(u())) * cos(6.283185307179586 * u()); print }' \
    measured.csv >"noisy$seed.csv"
  steerlab calibrate docs/examples/calibrate_stability_measured.json --measured "noisy$seed.csv" --json \
    >"$T/n.json" || { fail "noisy fit (seed $seed) exited $?"; continue; }
  jq -e '.calibration.free | map({(.name): .}) | add |
         (.caster_deg.ci95[0] <= 4.5 and 4.5 <= .caster_deg.ci95[1]
          and .steer_damping_nm_s_per_rad.ci95[0] <= 8 and 8 <= .steer_damping_nm_s_per_rad.ci95[1]
          and (.caster_deg.ci95[1] - .caster_deg.ci95[0]) < 0.01)' "$T/n.json" >/dev/null ||
    fail "seed $seed: the known values are not in the intervals: $(jq -c '[.calibration.free[] | {name, value, ci95}]' "$T/n.json")"
  jq -e '.calibration.residual_variance > 0.6 and .calibration.residual_variance < 1.5' "$T/n.json" >/dev/null ||
    fail "seed $seed: residual variance $(jq .calibration.residual_variance "$T/n.json") is not near 1 (scale = noise)"
done

# 4. bad measured CSVs exit 2 naming the problem
printf 't,yaw_rate_deg_per_s\n0,0\n0.5,1\n0.5,2\n' >bad_t.csv
printf 't,yaw_rate\n0,0\n' >bad_name.csv
printf 't,yaw_rate_deg_per_s\n0,0\n1,inf\n' >bad_value.csv
for f in bad_t:increase bad_name:steer_angle_deg bad_value:finite; do
  steerlab calibrate docs/examples/calibrate_stability_measured.json --measured "${f%%:*}.csv" >/dev/null 2>"$T/e"
  rc=$?
  [ $rc = 2 ] && grep -q "${f#*:}" "$T/e" || fail "${f%%:*}.csv: exit $rc, message $(cat "$T/e")"
done
steerlab calibrate docs/examples/calibrate_pull_paper.json --measured measured.csv >/dev/null 2>"$T/e"
[ $? = 2 ] || fail "--measured with a targets spec must exit 2"
steerlab calibrate "$SRC/tests/cli/no_such.json" >/dev/null 2>&1; [ $? = 2 ] || fail "a missing spec must exit 2"

[ "$fails" = 0 ] && echo "calibrate: all checks passed"
[ "$fails" = 0 ]
