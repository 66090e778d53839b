#!/usr/bin/env bash
# sockets.sh — issue 15 finding 10, the DDS part: with deploy/cyclonedds/loopback.xml every
# UDP socket of steerlabd is bound to 127.0.0.1, except Cyclone 0.10's two unicast receive
# sockets, which it binds to 0.0.0.0 whatever the configuration (docs/security.md, "DDS");
# the test reports those as a note and fails on any other address (e.g. a configuration that
# picked a real interface) or on a third 0.0.0.0 socket. Checked with `ss -lunp`.
source "$(dirname "$0")/common.bash"
command -v ss >/dev/null || { echo "SKIP: no ss (iproute2)"; exit 77; }
start_daemon
ss -H -lunp 2>/dev/null | grep "pid=$PID," | awk '{print $4}' >"$TMP/udp"
n=$(wc -l <"$TMP/udp")
[ "$n" -ge 3 ] && ok "steerlabd has $n UDP sockets" || bad "expected at least 3 UDP sockets, got $n: $(cat "$TMP/udp")"
grep -q '^127\.0\.0\.1:' "$TMP/udp" && ok "... its transmit socket is bound to 127.0.0.1 (interface lo)" ||
  bad "no socket bound to 127.0.0.1: $(cat "$TMP/udp" | tr '\n' ' ')"
other=$(grep -v -e '^127\.0\.0\.1:' -e '^0\.0\.0\.0:' "$TMP/udp")
[ -z "$other" ] && ok "... none on another address" || bad "sockets on other addresses: $other"
any=$(grep -c '^0\.0\.0\.0:' "$TMP/udp")
[ "$any" -le 2 ] && ok "... at most the two receive sockets on 0.0.0.0 ($any)" || bad "$any sockets on 0.0.0.0"
[ "$any" -gt 0 ] && echo "note - $any receive sockets on 0.0.0.0 ($(grep '^0\.0\.0\.0:' "$TMP/udp" | tr '\n' ' ')): Cyclone 0.10 binds them to INADDR_ANY (docs/security.md)"
ss -H -ltnp 2>/dev/null | grep "pid=$PID," | awk '{print $4}' >"$TMP/tcp"
[ -z "$(grep -v '^127\.0\.0\.1:' "$TMP/tcp")" ] && ok "the HTTP listener is on 127.0.0.1 only" || bad "TCP listeners: $(cat "$TMP/tcp")"
stop_daemon || bad "steerlabd exit status $?"
finish
