#!/usr/bin/env bash
# lockstep.sh — live inputs over DDS, closed loop (issue 20): `steerlab-bench lockstep` plays
# a CSV into a lock-step run sample by sample (each InputSample sent once the frames up to the
# previous stamp have arrived) and checks that every frame equals an offline run of the same
# table to the last bit — eps driven by sw_angle_deg and stability by
# kingpin_torque_nm, linear and held, with stamps on and off the frame grid. Then the stop
# behaviour: inputs that stop hold the run at the last stamp and fail it after
# input_timeout_s with limit_exceeded naming input_timeout_s (RunStatus), the deadline misses
# counted; a sample the feed refuses fails the run with its message; an InputSample from
# another participant is dropped and logged; the owner leaving
# cancels a run that is waiting for input; a sample for no run is logged. Every wait is on a
# condition or bounded; no check depends on the build's speed (a lock-step run only moves
# when the bench sends, and the timeouts are seconds against steps of milliseconds).
source "$(dirname "$0")/common.bash"
start_daemon --workers 2

# $1 file, $2 awk expression of t, $3 rows, $4 step (values printed as text, read alike).
mk_csv() {
  awk -v rows="$3" -v dt="$4" 'BEGIN { print "time_s,value"; pi = atan2(0, -1)
    for (i = 0; i < rows; i++) { t = i * dt; printf "%.4f,%.6f\n", t, '"$2"' } }' >"$1"
}
mk_csv "$TMP/eps.csv" '(t < 0.3 ? 0 : 40 * sin(2 * pi * 0.8 * (t - 0.3)))' 201 0.01
mk_csv "$TMP/eps-off.csv" '(t < 0.3 ? 0 : 40 * sin(2 * pi * 0.8 * (t - 0.3)))' 55 0.037
mk_csv "$TMP/stab.csv" '(t < 0.2 ? 0 : (t < 0.6 ? 15 : -5))' 201 0.01

ls_check() { # tag, then bench lockstep arguments
  local tag=$1; shift
  if bench lockstep "$@" --timeout 60; then
    ok "$tag: lock-step frames equal the offline run ($(field frames "$TMP/out") frames, $(field samples) samples, latency median $(field latency_ms_median) ms, p99 $(field latency_ms_p99) ms)"
  else
    bad "$tag: exit $?: $(grep -E '^(lockstep|offline|compare)' "$TMP/out" | head -c 600) $(head -c 300 "$TMP/err")"
  fi
  grep -q '^compare match=1 ' "$TMP/out" || bad "$tag: no 'compare match=1' line"
}
ls_check "eps/sw_angle_deg" eps --input sw_angle_deg="$TMP/eps.csv" --duration 2 --rate 100 --id ls-eps
ls_check "eps/sw_angle_deg (hold)" eps --input sw_angle_deg="$TMP/eps.csv" --hold --duration 2 --rate 100 --id ls-epsh
ls_check "eps, stamps off the frame grid" eps --input sw_angle_deg="$TMP/eps-off.csv" --duration 2 --rate 100 --id ls-epso
ls_check "stability/kingpin_torque_nm" stability --input kingpin_torque_nm="$TMP/stab.csv" --duration 2 --rate 100 --id ls-stab
ls_check "stability/kingpin_torque_nm (hold)" stability --input kingpin_torque_nm="$TMP/stab.csv" --hold --duration 2 --rate 100 --id ls-stabh
ls_check "eps, batch_frames 1" eps --input sw_angle_deg="$TMP/eps-off.csv" --batch 1 --duration 2 --rate 100 --id ls-b1

# A lock-step request naming no input of the model is rejected with the model's inputs named.
bench lockstep eps --input no_such_input="$TMP/eps.csv" --id ls-bad --timeout 30
[ $? = 2 ] && grep -q 'state_name=rejected' "$TMP/out" && grep -q 'sw_angle_deg' "$TMP/out" &&
  ok "a lock-step request with an unknown live input is rejected" || bad "unknown live input: $(head -c 400 "$TMP/out")"

# A sample the feed refuses (row 12, t = 0.11, a value of 9999° outside ±720°: the bench's
# reader checks numbers and times, the daemon the ranges) fails the run with its message.
awk -F, 'NR == 13 { $2 = "9999" } { print }' OFS=, "$TMP/eps.csv" >"$TMP/eps-dup.csv"
bench lockstep eps --input sw_angle_deg="$TMP/eps-dup.csv" --duration 2 --rate 100 --id ls-dup --timeout 60
line=$(grep '^lockstep ' "$TMP/out")
echo "$line" | grep -q 'state_name=failed .*error=invalid_param ' && grep -q '^lockstep message=.*outside' "$TMP/out" &&
  grep -q 'msg=dds_input_refused request=ls-dup-loop' "$LOG" &&
  ok "a sample out of range fails the run: $(sed -n 's/^lockstep message=//p' "$TMP/out")" ||
  bad "out-of-range sample: $line $(grep '^lockstep message' "$TMP/out")"
# A time that does not increase is refused by the bench's reader (the CLI's), naming the line.
awk -F, 'NR == 13 { $1 = "0.1000" } { print }' OFS=, "$TMP/eps.csv" >"$TMP/eps-rep.csv"
bench lockstep eps --input sw_angle_deg="$TMP/eps-rep.csv" --duration 2 --rate 100 --id ls-rep --timeout 60
rc=$?
[ $rc != 0 ] && grep -q "eps-rep.csv:13: column 1: time 0.10000000000000001 is not above" "$TMP/err" &&
  ok "a repeated time is refused before any request, naming the line (exit $rc)" ||
  bad "repeated time: exit $rc, $(head -c 300 "$TMP/err")"

# Inputs stop after 50 samples (t = 0.49): the run holds there, then fails after 3 s.
bench lockstep eps --input sw_angle_deg="$TMP/eps.csv" --duration 2 --rate 100 \
  --stop-after 50 --input-timeout 3 --id ls-stop --timeout 60
line=$(grep '^lockstep ' "$TMP/out")
f() { echo "$line" | grep -o "\b$1=[^ ]*" | cut -d= -f2-; }
[ "$(f state_name)" = failed ] && [ "$(f error)" = limit_exceeded ] && [ "$(f error_param)" = input_timeout_s ] &&
  ok "inputs stopped: the run failed with limit_exceeded naming input_timeout_s ($(grep '^lockstep message=' "$TMP/out" | cut -d= -f2-))" ||
  bad "inputs stopped: $line"
[ "$(f frames)" = 50 ] && [ "$(f input_horizon_s)" = 0.48999999999999999 ] && [ "$(f input_samples)" = 50 ] &&
  ok "... it held at the last stamp: 50 frames (t ≤ 0.49), horizon 0.49, 50 samples taken" ||
  bad "... frames $(f frames), horizon $(f input_horizon_s), samples $(f input_samples)"
awk -v w="$(f wall_s)" 'BEGIN { exit !(w >= 3) }' && ok "... after waiting at least input_timeout_s (run wall $(f wall_s) s)" ||
  bad "... failed too early: wall $(f wall_s) s"
[ "$(f input_deadline_missed)" -ge 1 ] 2>/dev/null && ok "... the InputSample deadline (1 s) lapsed $(f input_deadline_missed) time(s), counted in RunStatus" ||
  bad "... deadline misses: '$(f input_deadline_missed)'"
grep -q 'msg=dds_input_deadline_missed request=ls-stop-loop' "$LOG" && ok "... and logged" || bad "no dds_input_deadline_missed line"

# The owner's run waits for input (stopped after 30 samples, 60 s timeout: it cannot end by
# itself during the test); another participant's sample for it is dropped; the owner leaving
# cancels it.
timeout -k 5 90 "$BENCH" --domain "$DDS_DOMAIN" lockstep eps --input sw_angle_deg="$TMP/eps.csv" \
  --duration 2 --rate 100 --stop-after 30 --input-timeout 60 --id ls-own --timeout 80 \
  >"$TMP/owner.out" 2>"$TMP/owner.err" &
owner=$!
PIDS+=("$owner")
for _ in $(seq 1 600); do grep -q '^holding ' "$TMP/owner.out" && break; sleep 0.05; done
grep -q '^holding samples=30 ' "$TMP/owner.out" && ok "the owner's run holds after 30 samples" ||
  { bad "owner: $(head -c 300 "$TMP/owner.out") $(head -c 300 "$TMP/owner.err")"; finish; }
job=$(sed -n 's/.*msg=dds_run request=ls-own-loop job=\(r-[0-9]*\).*lockstep=1.*/\1/p' "$LOG" | head -1)
state() { curl -s --max-time 5 "$URL/v1/runs/$job" | jq -r .state; }
[ -n "$job" ] && [ "$(state)" = running ] && ok "... job $job is running (waiting for input)" || bad "owner's job '$job': $(state)"
bench inject ls-own-loop --t 1.5 --values 10
[ $? = 0 ] && ok "another participant wrote an InputSample for it" || bad "inject: $(cat "$TMP/out" "$TMP/err")"
for _ in $(seq 1 100); do grep -q 'msg=dds_not_owner request=ls-own-loop what=input' "$LOG" && break; sleep 0.05; done
grep -q 'msg=dds_not_owner request=ls-own-loop what=input writer=[0-9a-f]\{32\} dropped=1' "$LOG" &&
  ok "... dropped and logged with the writer's GUID" || bad "no dds_not_owner what=input line"
bench status --timeout 3 --want ls-own-loop
grep -q 'status-lockstep request=ls-own-loop input_samples=30 input_dropped=1 ' "$TMP/out" &&
  grep -q 'request=ls-own-loop .*input_horizon_s=0.28999999999999998' "$TMP/out" &&
  ok "... RunStatus counts it (input_dropped=1) and the horizon stayed at 0.29" ||
  bad "RunStatus after the foreign sample: $(grep ls-own-loop "$TMP/out" | head -c 400)"
[ "$(state)" = running ] && ok "... the run still waits" || bad "after the foreign sample: $(state)"
kill -TERM "$owner"
wait "$owner"
for _ in $(seq 1 200); do [ "$(state)" = canceled ] && break; sleep 0.05; done
[ "$(state)" = canceled ] && ok "the owner leaving canceled the waiting run" || bad "after the owner left: $(state)"
grep -q 'msg=dds_cancel request=ls-own-loop job=r-[0-9]* why=\(owner_left\|no_writers\)' "$LOG" && ok "... logged (why=$(sed -n 's/.*msg=dds_cancel request=ls-own-loop .*why=\([a-z_]*\).*/\1/p' "$LOG" | head -1), its writer gone)" ||
  bad "no dds_cancel why=owner_left line"
grep -q '^stopped by signal' "$TMP/owner.out" && ok "... the bench left through its participant's deletion" || bad "owner: $(tail -3 "$TMP/owner.out")"

bench inject nobody-loop --t 0 --values 1
for _ in $(seq 1 100); do grep -q 'msg=dds_input_unmatched request=nobody-loop' "$LOG" && break; sleep 0.05; done
grep -q 'msg=dds_input_unmatched request=nobody-loop' "$LOG" && ok "a sample for no lock-step run is dropped and logged" ||
  bad "no dds_input_unmatched line"
stop_daemon || bad "steerlabd exit status $?"
finish
