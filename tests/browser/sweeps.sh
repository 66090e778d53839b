#!/usr/bin/env bash
# sweeps.sh — the dashboard's Sweep tab in Chromium, acting as a user (tests/browser/sweeps.mjs):
# build a sweep from the model's tables, run it with progress over POST/GET /v1/sweeps, sort the
# case table and download it, export the tornado, Pareto and metric-against-factor charts, open a
# case as a run, a two-factor grid's heat map, and the sweep link; values against the API's.
. "$(dirname "$0")/run_node.bash"
run_mjs sweeps.mjs
