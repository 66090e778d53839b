#!/usr/bin/env bash
# tests/cli/docs.sh — the parameter, channel and metric tables in lib/models/<name>.md are the
# ones in the code: lib/models/gen_docs.sh --check regenerates every file's GENERATED TABLES
# block from `steerlab describe <name> --markdown` and fails, printing the diff and the command
# that regenerates, on any difference.
#
# Env: STEERLAB (the CLI binary), SOURCE_DIR (the tree; set by tests/CMakeLists.txt).
# Also checks that the check can fail (a copy of the docs with one changed row is refused, and
# regenerating it restores the original byte for byte) and that the Markdown lists exactly the
# names `describe --json` lists, in table order.
set -u
STEERLAB=${STEERLAB:?set STEERLAB to the steerlab binary}
SOURCE_DIR=${SOURCE_DIR:?set SOURCE_DIR to the source tree}
command -v jq >/dev/null || { echo "jq is required"; exit 1; }
gen=$SOURCE_DIR/lib/models/gen_docs.sh
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# 1. The docs in the tree are up to date.
if ! timeout 60 bash "$gen" --check "$STEERLAB"; then
  fail "lib/models/*.md tables differ from the code (diff above); regenerate with: lib/models/gen_docs.sh \$STEERLAB"
fi

# 2. The check sees a change: a copy with one default altered is refused, with a diff and the
#    regenerate command; regenerating the copy gives the original files back.
mkdir -p "$tmp/models"
cp "$SOURCE_DIR"/lib/models/*.md "$gen" "$tmp/models/"
sed -i 's/^| `speed_kph` | km\/h | real | 80 |/| `speed_kph` | km\/h | real | 81 |/' "$tmp/models/stability.md"
cmp -s "$tmp/models/stability.md" "$SOURCE_DIR/lib/models/stability.md" && fail "could not alter the copy of stability.md"
if timeout 60 bash "$tmp/models/gen_docs.sh" --check "$STEERLAB" > "$tmp/out" 2>&1; then
  fail "gen_docs.sh --check accepted a changed table"
fi
grep -q '^-| `speed_kph` | km/h | real | 81 |' "$tmp/out" || fail "the check printed no diff: $(cat "$tmp/out")"
grep -q 'regenerate with: lib/models/gen_docs.sh' "$tmp/out" || fail "the check did not print the command"
timeout 60 bash "$tmp/models/gen_docs.sh" "$STEERLAB" > /dev/null || fail "gen_docs.sh could not regenerate"
for md in "$SOURCE_DIR"/lib/models/*.md; do
  cmp -s "$md" "$tmp/models/$(basename "$md")" || fail "regenerating changed $(basename "$md") beyond the tables"
done

# 3. The Markdown tables hold exactly the model tables' names, in order.
for model in $("$STEERLAB" models | awk '{print $1}'); do
  "$STEERLAB" describe "$model" --markdown > "$tmp/md" || { fail "describe $model --markdown"; continue; }
  "$STEERLAB" describe "$model" --json > "$tmp/json" || { fail "describe $model --json"; continue; }
  for table in params channels metrics; do
    case $table in params) h=Parameters ;; channels) h=Channels ;; metrics) h=Metrics ;; esac
    want=$(jq -r ".${table}[].name" "$tmp/json")
    got=$(awk -v h="### $h" '$0 == h {on = 1; next} /^### / {on = 0} on && /^\| `/ {split($0, c, "`"); print c[2]}' "$tmp/md")
    [[ "$got" == "$want" ]] || fail "$model: the Markdown $table differ from describe --json"
  done
done

if (( failures )); then echo "docs.sh: $failures failure(s)"; exit 1; fi
echo "docs.sh: all checks passed"
