#!/usr/bin/env bash
# Installs, builds and runs the test suite. Default: every test not labelled slow (the CI suite).
#   scripts/test.sh          the default suite
#   scripts/test.sh --all    also the slow tests (whole corpora, full-size networks)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
label_args=(-LE slow)
if [ "${1:-}" = "--all" ]; then
  label_args=()
  shift
fi
bash "$here/scripts/build.sh" "$@"
build="${ANICLIPART_BUILD_DIR:-$here/build}"
cd "$build"
ctest "${label_args[@]}" --output-on-failure -j "${ANICLIPART_JOBS:-$(nproc)}" --timeout 1500
