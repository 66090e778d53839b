#!/usr/bin/env bash
# studies.sh — issue 16's paper studies done from the dashboard in Chromium
# (tests/browser/studies.mjs): the EPS hysteresis loop at two speeds overlaid, the nibble PSD at
# 65 and 75 mph overlaid, the return-ability Plackett–Burman screening with its Pareto chart,
# and the pull sensitivity tornado; each checked against the models' own metrics and the API's
# analyses, with a screenshot in $BUILD_DIR/artefacts/browser.
. "$(dirname "$0")/run_node.bash"
run_mjs studies.mjs
