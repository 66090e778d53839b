#!/usr/bin/env bash
# inputs.sh — the Run tab's input tables in Chromium (tests/browser/inputs.mjs): eps driven by
# a CSV sine read in the page (its sw_angle_deg frames follow the table, the daemon's result
# names it), tables refused at their row before any request (non-increasing time, value out
# of range, not a number, exclusive channels), the daemon's own refusal (?check=0) shown at
# the row, the history and its label naming the inputs across a reload, the link's note, and
# the fieldset hidden for a model without input channels.
. "$(dirname "$0")/run_node.bash"
run_mjs inputs.mjs
