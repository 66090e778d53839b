#!/usr/bin/env bash
# workbench.sh — the dashboard's Run tab in Chromium, acting as a user (tests/browser/workbench.mjs):
# fill the form and run, a second run overlaid with a legend naming the difference, metrics side
# by side with the differences marked, zoom (drag, wheel, keys, reset) and the cursor read-out
# with units, X–Y and PSD views, CSV and PNG exports checked against the API's own values,
# history across a reload, the run link, keyboard use, and the layout at 900 and 1920 px.
. "$(dirname "$0")/run_node.bash"
run_mjs workbench.mjs
