#!/usr/bin/env bash
# Installs the dependencies (scripts/setup.sh) and builds aniclipart (Release) into build/.
# Extra arguments go to CMake's configure step, e.g. -DANICLIPART_SANITIZE=ON.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$here/scripts/setup.sh"
build="${ANICLIPART_BUILD_DIR:-$here/build}"
# ccache: paths relative to the checkout, so another clone of the tree (CI) hits the same cache.
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$here}"
export CCACHE_MAXSIZE="${CCACHE_MAXSIZE:-5G}"
export CCACHE_SLOPPINESS="${CCACHE_SLOPPINESS:-pch_defines,time_macros,include_file_mtime,include_file_ctime}"
jobs="${ANICLIPART_JOBS:-$(nproc)}"
cmake -S "$here" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DANICLIPART_ONLY_MODULES= "$@" >/dev/null
cmake --build "$build" -j "$jobs"
