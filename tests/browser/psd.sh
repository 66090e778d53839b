#!/usr/bin/env bash
# psd.sh — the dashboard's in-page Welch PSD (clients/dashboard/js/psd.js) against closed forms
# (tests/browser/psd.mjs, in node: a sine's peak and Parseval, white noise's flat density, the
# FFT against a direct DFT). No daemon, no browser.
SOURCE_DIR=${SOURCE_DIR:-$(cd "$(dirname "$0")/../.." && pwd)}
command -v node >/dev/null || { echo "FAIL: no node (deploy/local.sh installs nodejs)"; exit 1; }
SOURCE_DIR=$SOURCE_DIR exec timeout -k 5 120 node "$(dirname "$0")/psd.mjs"
