#!/usr/bin/env bash
# gen_docs.sh — writes the parameter, channel and metric tables, the presets and the
# validation register of every model's lib/models/<name>.md between its GENERATED TABLES
# markers, from the model's tables in the code (`steerlab describe <name> --markdown`);
# everything outside the markers is left as it is.
# Usage: lib/models/gen_docs.sh [--check] [STEERLAB]
#   STEERLAB  the CLI binary (default: $STEERLAB, else build/release/clients/cli/steerlab)
#   --check   change nothing: print the difference and exit 1 when a file is not up to date
#             (tests/cli/docs.sh runs this in CI)
set -euo pipefail
dir=$(cd "$(dirname "$0")" && pwd)
check=0
if [[ ${1:-} == --check ]]; then check=1; shift; fi
bin=${1:-${STEERLAB:-$dir/../../build/release/clients/cli/steerlab}}
begin='<!-- BEGIN GENERATED TABLES'
end='<!-- END GENERATED TABLES -->'
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
status=0
models=$("$bin" models | awk '{print $1}')
[[ -n $models ]] || { echo "gen_docs: '$bin models' listed no models" >&2; exit 2; }
for name in $models; do
  md=$dir/$name.md
  if [[ ! -f $md ]] || [[ $(grep -c "^$begin" "$md") != 1 ]] || [[ $(grep -c "^$end" "$md") != 1 ]]; then
    echo "gen_docs: $md needs exactly one '$begin ... -->' line and one '$end' line" >&2
    status=1
    continue
  fi
  "$bin" describe "$name" --markdown > "$tmp/tables"
  awk -v b="$begin" -v e="$end" -v t="$tmp/tables" '
    index($0, b) == 1 { print; print ""; while ((getline line < t) > 0) print line; print ""; skip = 1; next }
    index($0, e) == 1 { skip = 0 }
    !skip { print }' "$md" > "$tmp/new.md"
  if cmp -s "$md" "$tmp/new.md"; then continue; fi
  if (( check )); then
    echo "gen_docs: $md is out of date with the tables in lib/models/$name.c:" >&2
    diff -u "$md" "$tmp/new.md" | sed "s|$tmp/new.md|generated|" >&2 || true
    status=1
  else
    cp "$tmp/new.md" "$md"
    echo "gen_docs: wrote the tables of $md"
  fi
done
if (( status )) && (( check )); then
  echo "gen_docs: regenerate with: lib/models/gen_docs.sh $bin" >&2
fi
exit $status
