#!/usr/bin/env bash
# Interop with a second DDS vendor: a Fast DDS 2.9 participant (fastdds_participant.cpp,
# types from fastddsgen on the same IDL, XCDR1) sends RunRequests to steerlabd on Cyclone and
# receives RunStatus, every FrameBatch in order and the RunResult. Its first metric must
# equal the Cyclone bench's for the same request (the bench prints 6 significant digits, so
# the comparison allows a relative 1e-5).
source "$(dirname "$0")/common.bash"
FASTDDS_PARTICIPANT=${FASTDDS_PARTICIPANT:-}
if [ -z "$FASTDDS_PARTICIPANT" ] || [ ! -x "$FASTDDS_PARTICIPANT" ]; then
  echo "SKIP: Fast DDS participant not built (apt-get install libfastrtps-dev fastddsgen)"
  exit 77
fi
# Debian's libfastrtps 2.9.1 frees its statistics DataReader with the wrong type when a
# participant is deleted (ASan new-delete-type-mismatch inside StatisticsReaderImpl, not in
# our code); with a sanitizer build, that one check is off for the Fast DDS process only.
FD_ASAN=${ASAN_OPTIONS:+$ASAN_OPTIONS:}new_delete_type_mismatch=0
start_daemon --workers 2
for m in pull eps; do
  ASAN_OPTIONS=$FD_ASAN timeout -k 5 90 "$FASTDDS_PARTICIPANT" "$DDS_DOMAIN" "$m" 60 >"$TMP/fd" 2>"$TMP/fderr"; rc=$?
  if [ $rc = 0 ]; then
    ok "Fast DDS → steerlabd → Fast DDS, $m: $(grep -o 'frames=[0-9]* expected=[0-9]* batches=[0-9]* gaps=0' "$TMP/fd"), result with $(field metrics "$TMP/fd") metrics"
  else
    bad "Fast DDS $m: exit $rc $(head -c 400 "$TMP/fd") $(head -c 400 "$TMP/fderr")"
    continue
  fi
  bench run "$m" --id "cyc-$m"
  name=$(grep -o 'metrics=[0-9]* [a-z_0-9]*=' "$TMP/fd" | awk '{print $2}' | tr -d '=')
  a=$(field "$name" "$TMP/fd"); b=$(field "$name")
  awk -v a="$a" -v b="$b" 'BEGIN { d = a - b; if (d < 0) d = -d; s = (b < 0 ? -b : b); exit !(d <= 1e-5 * s + 1e-12) }' &&
    ok "$m: $name = $a on Fast DDS, $b on Cyclone" || bad "$m: $name $a (Fast DDS) vs $b (Cyclone)"
done
stop_daemon || bad "steerlabd exit status $?"
finish
