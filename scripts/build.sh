#!/usr/bin/env bash
# Installs the dependencies (scripts/setup.sh) and builds aniclipart (Release) into build/.
# Extra arguments go to CMake's configure step, e.g. -DANICLIPART_SANITIZE=ON.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$here/scripts/setup.sh"
build="${ANICLIPART_BUILD_DIR:-$here/build}"
jobs="${ANICLIPART_JOBS:-$(nproc)}"
cmake -S "$here" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DANICLIPART_ONLY_MODULES= "$@" >/dev/null
cmake --build "$build" -j "$jobs"
