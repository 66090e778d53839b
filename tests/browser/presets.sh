#!/usr/bin/env bash
# presets.sh — the dashboard's preset selector in Chromium (tests/browser/presets.mjs): filled
# from the model description's presets, choosing one puts its values into the form, a run
# names it and the daemon's result carries it; a model without presets has the selector off.
. "$(dirname "$0")/run_node.bash"
run_mjs presets.mjs
