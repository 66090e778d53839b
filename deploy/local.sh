#!/usr/bin/env bash
# deploy/local.sh — set up, build, run and test SteerLab on a Debian 12 machine.
#
#   deploy/local.sh run     install missing packages, build Release, start the main job
#   deploy/local.sh test    install missing packages, build with ASan+UBSan, run every test
#   deploy/local.sh bench   install missing packages, build Release, run the benchmarks
#   deploy/local.sh build   install missing packages, build Release only
#   deploy/local.sh fuzz [HOURS]  run the libFuzzer harnesses for HOURS (default 1) each
#
# Re-running is fast: packages already installed are not touched, builds are incremental.
# Run as root (apt-get) or with the packages already present.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$here"

# Every Debian package the build, the tests and the benches need.
packages=(
  build-essential cmake pkg-config
  libcjson-dev libmicrohttpd-dev libsundials-dev liblapacke-dev libfftw3-dev
  libcminpack-dev libcmocka-dev libdouble-conversion-dev cyclonedds-dev cyclonedds-tools
  libcurl4-openssl-dev curl jq bc wrk procps openssl
  libfastrtps-dev fastddsgen
  chromium fonts-dejavu-core
  clang libclang-rt-14-dev
  libsqlite3-dev nettle-dev zlib1g-dev
)

install_missing() {
  local missing=()
  for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
  done
  if [ ${#missing[@]} -gt 0 ]; then
    echo "local.sh: installing ${missing[*]}"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq
    apt-get install -y -qq --no-install-recommends "${missing[@]}"
  fi
}

jobs=$(nproc 2>/dev/null || echo 2)

build() { # build DIR [cmake args...]
  local dir=$1; shift
  cmake -S . -B "$dir" "$@" >/dev/null
  cmake --build "$dir" -j"$jobs"
}

case "${1:-}" in
  run)
    install_missing
    build build/release -DCMAKE_BUILD_TYPE=Release
    shift
    if [ -x build/release/server/steerlabd ]; then
      exec build/release/server/steerlabd "$@"
    fi
    exec build/release/clients/cli/steerlab run stability "$@"
    ;;
  build)
    install_missing
    build build/release -DCMAKE_BUILD_TYPE=Release
    ;;
  test)
    install_missing
    build build/asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSL_SANITIZE=ON
    export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1
    export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
    ctest --test-dir build/asan --output-on-failure -j"$jobs" --timeout 600
    # libFuzzer on the request and sweep-spec parsers, bounded (SL_FUZZ_SECONDS per harness)
    tests/fuzz/run.sh "${SL_FUZZ_SECONDS:-60}" build/fuzz
    ;;
  fuzz)
    install_missing
    tests/fuzz/run.sh "$(( ${2:-1} * 3600 ))" build/fuzz
    ;;
  bench)
    install_missing
    build build/release -DCMAKE_BUILD_TYPE=Release
    cmake --build build/release --target bench
    ;;
  *)
    echo "usage: deploy/local.sh run|test|bench|build|fuzz [HOURS]" >&2
    exit 2
    ;;
esac
