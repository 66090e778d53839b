#!/usr/bin/env bash
# bench_fmu.sh — the cost of one FMU communication step beside an in-process run: each model's
# FMU (steerlab fmu) stepped by tests/fmu/importer.c at 1 ms and 10 ms over STOP seconds,
# against `steerlab run --rate 1000` of the same span (which computes the same frames). CPU
# seconds (user + system) of the whole process, best of 3; the µs per step are the FMU's CPU
# time over its steps. `cmake --build build/release --target bench_fmu`.
set -u
: "${STEERLAB:?}" "${FMU_IMPORTER:?}"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cpu() { # cpu CMD...: best-of-3 CPU seconds of CMD
  local best=
  for _ in 1 2 3; do
    local t
    /usr/bin/time -o "$tmp/time" -f '%U %S' "$@" >/dev/null 2>&1
    t=$(awk '{ print $1 + $2 }' "$tmp/time")
    best=$(awk -v a="${best:-1e9}" -v b="$t" 'BEGIN { print (b < a) ? b : a }')
  done
  echo "$best"
}
printf '%-10s %6s %10s %12s %12s %12s\n' model stop_s step_s fmu_cpu_s run_cpu_s us_per_step
for m in stability eps; do
  stop=$([ "$m" = eps ] && echo 4 || echo 10)
  "$STEERLAB" fmu "$m" -o "$tmp/$m.fmu" && mkdir -p "$tmp/$m" && (cd "$tmp/$m" && unzip -q "../$m.fmu")
  run=$(cpu "$STEERLAB" run "$m" --duration "$stop" --rate 1000 --quiet)
  for step in 0.001 0.01; do
    f=$(cpu "$FMU_IMPORTER" "$tmp/$m" "$step" "$stop")
    printf '%-10s %6s %10s %12s %12s %12.1f\n' "$m" "$stop" "$step" "$f" "$run" \
      "$(awk -v f="$f" -v s="$step" -v T="$stop" 'BEGIN { print 1e6 * f / (T / s) }')"
  done
done
