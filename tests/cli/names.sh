#!/usr/bin/env bash
# names.sh — the parameter and metric names that the issues fix ("names that tests, users and
# the bars rely on") exist in each model's tables, as `steerlab describe MODEL --json` shows.
set -u
bin=${STEERLAB:?STEERLAB must point at the steerlab binary}
command -v jq >/dev/null || { echo "jq is required"; exit 1; }
passes=0 failures=0

# check MODEL params|metrics NAME...
check() {
  local model=$1 table=$2; shift 2
  local names
  names=$("$bin" describe "$model" --json | jq -r ".${table}[].name") || { echo "FAIL: describe $model"; failures=$((failures + 1)); return; }
  for n in "$@"; do
    if grep -qx -- "$n" <<<"$names"; then passes=$((passes + 1)); else
      echo "FAIL: $model has no $table entry '$n'"; failures=$((failures + 1)); fi
  done
}

check stability params speed_kph caster_deg pneumatic_trail_mm trail_factor_1 steer_damping_nm_s_per_rad input
check stability metrics stable max_real_eig_per_s critical_speed_kph min_caster_deg min_caster_eq8_deg \
  yaw_gain_ss_per_s overshoot_pct peak_time_s reaction_time_s
check pull params speed_kph bank_angle_deg distance_m caster_deg kingpin_deg camber_deg rack_friction_n \
  ars_stiffness_n_per_mm passengers_kg
check pull metrics pull_distance_m turning_radius_m holding_torque_nm
check chain metrics sw_torque_nm rack_force_n
check returnability params speed_kph max_steer_deg rack_friction_n gear_ratio_mm_per_rev camber_left_deg \
  camber_right_deg toe_left_deg toe_right_deg
check returnability metrics remaining_angle_ccw_deg remaining_angle_cw_deg laterality_deg
check eps params variant speed_kph steer_amplitude_deg steer_frequency_hz rack_friction_n
check eps metrics pinion_torque_nm table2_torque_nm steering_ratio_1 hysteresis_area_deg_nm
check nibble params speed_mph imbalance_left_g imbalance_right_g analysis_duration_s
check nibble metrics sw_accel_rms_deg_per_s2 psd_peak_hz above_threshold

# REGRESSION, not validation: 0.96 m at 1.6° is one of the two points the default car's
# plysteer_cw_n and cornering_stiffness_n_per_deg were fitted to (paper 000 §5.1; pull's
# validation register, kind "fitted"). This only checks that the CLI runs the shipped fit.
d=$("$bin" run pull --set bank_angle_deg=1.6 --json | jq '.metrics.pull_distance_m')
if awk -v d="$d" 'BEGIN { exit !(d > 0.955 && d < 0.965) }'; then passes=$((passes + 1)); else
  echo "FAIL (regression of the fitted default): pull at 1.6 deg bank gives $d m, the fit to paper 000 §5.1 gives 0.96"; failures=$((failures + 1)); fi

echo "$passes passed, $failures failed"
[ "$failures" -eq 0 ]
