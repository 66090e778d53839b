#!/usr/bin/env bash
# auth.sh — access control: bearer tokens with scopes (401 without, 403 without the scope),
# runs and sweeps owned by the token that started them (another token gets 404 on read and
# cancel), a non-loopback listen address refused without tokens, the Host header checked
# against the listen address (DNS rebinding), the dashboard not frameable, CORS off unless
# origins are listed.
. "$(dirname "$0")/common.bash"

A=alice-0123456789abcdef; B=bob-0123456789abcdef0; R=reader-0123456789abcde
cat >"$TMP/tokens" <<TOK
# name token scopes
alice $A read,run
bob   $B read,run
ro    $R read
TOK
out=$(timeout 10 "$STEERLABD" --no-dds --listen 0.0.0.0:0 2>&1); rc=$?
check "a non-loopback --listen without tokens is refused (exit $rc)" bash -c "[ $rc = 2 ] && grep -q 'not a loopback address' <<<'$out'"
printf 'x short read\n' >"$TMP/bad"
out=$(timeout 10 "$STEERLABD" --no-dds --tokens "$TMP/bad" 2>&1); rc=$?
check "a token shorter than 16 characters is refused (exit $rc)" bash -c "[ $rc = 2 ] && grep -q 'line 1' <<<'$out'"

start_daemon --tokens "$TMP/tokens"
req() { # req TOKEN METHOD PATH [BODY] → status; body in $TMP/body
  local t=$1 m=$2 p=$3 b=${4:-}
  local args=(-s --max-time 20 -o "$TMP/body" -w '%{http_code}' -X "$m")
  [ -n "$t" ] && args+=(-H "Authorization: Bearer $t")
  [ -n "$b" ] && args+=(-d "$b")
  curl "${args[@]}" "$URL$p"
}
check "GET /healthz needs no token" test "$(req '' GET /healthz)" = 200
check "GET / (dashboard) needs no token" test "$(req '' GET /)" = 200
check "GET /v1/models without a token: 401" test "$(req '' GET /v1/models)" = 401
check "... code unauthorized, WWW-Authenticate" bash -c "jq -e '.error.code == \"unauthorized\"' '$TMP/body' && curl -s -D - -o /dev/null '$URL/v1/models' | grep -qi '^WWW-Authenticate: Bearer'"
check "a wrong token: 401" test "$(req wrong-token-0123456789 GET /v1/models)" = 401
check "a read token reads" test "$(req $R GET /v1/models)" = 200
check "a read token cannot run: 403" test "$(req $R POST /v1/runs '{"model":"pull"}')" = 403
LONG='{"model":"stability","output":{"duration_s":3600,"pace":1,"max_wall_s":30}}'
check "alice runs" test "$(req $A POST '/v1/runs?wait=false' "$LONG")" = 202
RUN=$(jq -r .id "$TMP/body")
check "alice reads her run" test "$(req $A GET /v1/runs/$RUN)" = 200
check "bob does not see alice's run: 404" test "$(req $B GET /v1/runs/$RUN)" = 404
check "bob cannot cancel it: 404" test "$(req $B DELETE /v1/runs/$RUN)" = 404
check "... it is still running" bash -c "[ \"\$(curl -s -H 'Authorization: Bearer $A' '$URL/v1/runs/$RUN' | jq -r .state)\" != canceled ]"
check "alice cancels it" test "$(req $A DELETE /v1/runs/$RUN)" = 202
check "bob sweeps" test "$(req $B POST /v1/sweeps '{"model":"pull","design":{"type":"grid","factors":{"speed_kph":[60,80]}}}')" = 202
SW=$(jq -r .id "$TMP/body")
check "alice does not see bob's sweep: 404" test "$(req $A GET /v1/sweeps/$SW)" = 404
check "bob sees it" test "$(req $B GET /v1/sweeps/$SW)" = 200

# Host: a rebinding page's own name is not served
code=$(curl -s --max-time 10 -o "$TMP/body" -w '%{http_code}' -H 'Host: evil.example:'"$PORT" "$URL/healthz")
check "Host evil.example is refused (got $code)" test "$code" = 421
code=$(curl -s --max-time 10 -o /dev/null -w '%{http_code}' -H "Host: localhost:$PORT" "$URL/healthz")
check "Host localhost:PORT is served (got $code)" test "$code" = 200
code=$(curl -s --max-time 10 -o /dev/null -w '%{http_code}' -H "Host: 127.0.0.1:1" "$URL/healthz")
check "another port in Host is refused (got $code)" test "$code" = 421
# the dashboard cannot be framed; CORS is off by default
curl -s --max-time 10 -D "$TMP/h" -o /dev/null -H 'Origin: null' "$URL/"
check "dashboard: X-Frame-Options DENY" grep -qi '^X-Frame-Options: DENY' "$TMP/h"
check "dashboard: CSP frame-ancestors 'none'" grep -qi "frame-ancestors 'none'" "$TMP/h"
check "no CORS header for Origin null by default" bash -c "! grep -qi '^Access-Control-Allow-Origin' '$TMP/h'"
check "SIGTERM exits 0" stop_daemon
finish
