#!/usr/bin/env bash
# Build the real DiffVG (BachiLi/diffvg, CPU only) as a *peer* for benchmarking
# aniclipart.pydiffvg against it (see compare_pydiffvg.py beside this file).
#
# Usage: bench/python/build_diffvg_peer.sh [PEER_DIR]   (default /work/peers/diffvg)
#
# Sources: the public repositories github.com/BachiLi/diffvg and
# github.com/mathandy/svgpathtools. In an agent session the search tool's
# `fetch github:BachiLi/diffvg` / `fetch github:mathandy/svgpathtools` brings
# them as bare git dirs under /work/.mirror/<owner>+<name>/repo; elsewhere a
# plain `git clone` of the same repos works: point DIFFVG_GIT / SVGPATHTOOLS_GIT
# at the .git dir (or bare repo) of the clone. Nothing here downloads anything
# but Debian packages.
#
# The peer is built outside the project tree, with Debian's /usr/bin/python3
# (the `python3` on PATH may be another interpreter), with DIFFVG_CUDA=0,
# against Debian's pybind11 and thrust instead of diffvg's git submodules.
# Idempotent: re-running re-exports the sources only when missing and
# rebuilds incrementally.
#
# When it finishes it prints the PYTHONPATH to use, e.g.
#   PYTHONPATH=$PEER/build:$PEER/src:$PEER/svgpathtools /usr/bin/python3 -c "import pydiffvg, diffvg"
set -euo pipefail

PEER="${1:-/work/peers/diffvg}"
DIFFVG_GIT="${DIFFVG_GIT:-/work/.mirror/BachiLi+diffvg/repo}"
SVGPATHTOOLS_GIT="${SVGPATHTOOLS_GIT:-/work/.mirror/mathandy+svgpathtools/repo}"
PY=/usr/bin/python3
JOBS="${JOBS:-$(nproc)}"

# ---- Debian packages -------------------------------------------------------
# pydiffvg imports torch, numpy, skimage, cssutils, svgpathtools (-> svgwrite,
# scipy) and matplotlib.colors.
PKGS=(cmake g++ pybind11-dev libthrust-dev python3-dev python3-numpy python3-scipy
      python3-cssutils python3-svgwrite python3-skimage python3-matplotlib
      python3-torch)
missing=()
for p in "${PKGS[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
apt_retry() {
    # Another process may hold the dpkg/apt lock: wait and retry every 30 s.
    local i
    for i in $(seq 1 60); do
        if "$@"; then return 0; fi
        echo "apt busy or failed (try $i), retrying in 30 s..." >&2
        sleep 30
    done
    return 1
}
if ((${#missing[@]})); then
    echo "Installing: ${missing[*]}"
    export DEBIAN_FRONTEND=noninteractive
    apt_retry apt-get update -qq
    apt_retry apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# ---- sources ---------------------------------------------------------------
mkdir -p "$PEER"
if [[ ! -f "$PEER/src/diffvg.cpp" ]]; then
    [[ -d "$DIFFVG_GIT" ]] || { echo "no diffvg git dir at $DIFFVG_GIT (fetch github:BachiLi/diffvg or git clone it)" >&2; exit 1; }
    rm -rf "$PEER/src.tmp"; mkdir -p "$PEER/src.tmp"
    # apps/ (large example data, possibly absent from a partial mirror) and the
    # pybind11/ + thrust/ submodules are not needed (Debian's are used).
    # (git may still print "invalid object ... for 'apps/...'" for blobs a partial
    # mirror lacks under the excluded paths; that is harmless, checked below.)
    git --git-dir="$DIFFVG_GIT" archive HEAD -- . ':(exclude)apps' ':(exclude)pybind11' ':(exclude)thrust' \
        | tar -x -C "$PEER/src.tmp"
    for f in CMakeLists.txt diffvg.cpp scene.cpp shape.cpp pydiffvg/__init__.py pydiffvg/render_pytorch.py cmake/FindThrust.cmake; do
        [[ -s "$PEER/src.tmp/$f" ]] || { echo "export of diffvg lacks $f" >&2; exit 1; }
    done
    rm -rf "$PEER/src.tmp/apps" "$PEER/src.tmp/pybind11" "$PEER/src.tmp/thrust"
    git --git-dir="$DIFFVG_GIT" rev-parse HEAD > "$PEER/src.tmp/.diffvg_commit"
    rm -rf "$PEER/src"; mv "$PEER/src.tmp" "$PEER/src"
fi
if [[ ! -f "$PEER/svgpathtools/svgpathtools/__init__.py" ]]; then
    [[ -d "$SVGPATHTOOLS_GIT" ]] || { echo "no svgpathtools git dir at $SVGPATHTOOLS_GIT (fetch github:mathandy/svgpathtools or git clone it)" >&2; exit 1; }
    rm -rf "$PEER/svgpathtools.tmp"; mkdir -p "$PEER/svgpathtools.tmp"
    git --git-dir="$SVGPATHTOOLS_GIT" archive --prefix=svgpathtools/ HEAD:svgpathtools | tar -x -C "$PEER/svgpathtools.tmp"
    git --git-dir="$SVGPATHTOOLS_GIT" rev-parse HEAD > "$PEER/svgpathtools.tmp/.svgpathtools_commit"
    rm -rf "$PEER/svgpathtools"; mv "$PEER/svgpathtools.tmp" "$PEER/svgpathtools"
fi

# Use Debian's pybind11 instead of the submodule (idempotent edit).
sed -i 's/^add_subdirectory(pybind11)$/find_package(pybind11 CONFIG REQUIRED)/' "$PEER/src/CMakeLists.txt"
grep -q '^find_package(pybind11 CONFIG REQUIRED)$' "$PEER/src/CMakeLists.txt"

# ---- configure + build -----------------------------------------------------
cmake -S "$PEER/src" -B "$PEER/build" \
    -DCMAKE_BUILD_TYPE=Release \
    -DDIFFVG_CUDA=0 \
    -DPYTHON_EXECUTABLE="$PY" -DPython_EXECUTABLE="$PY" -DPython3_EXECUTABLE="$PY" >"$PEER/cmake.log" 2>&1 || { cat "$PEER/cmake.log" >&2; exit 1; }
cmake --build "$PEER/build" -j "$JOBS"

# ---- smoke test --------------------------------------------------------------
PP="$PEER/build:$PEER/src:$PEER/svgpathtools"
PYTHONPATH="$PP" "$PY" -c "import pydiffvg, diffvg; print('diffvg peer OK:', diffvg.__file__)"
echo "$PP" > "$PEER/PYTHONPATH"
echo "PYTHONPATH=$PP"
