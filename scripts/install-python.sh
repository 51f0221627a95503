#!/usr/bin/env bash
# Installs the Python module `aniclipart` (and aniclipart.pydiffvg) for Debian's /usr/bin/python3:
# Debian packages (scripts/setup.sh), the build (scripts/build.sh), then `cmake --install --component python`
# into /usr/bin/python3's site-packages. Run as root.
#   scripts/install-python.sh              the module
#   scripts/install-python.sh --pydiffvg   also the top-level `pydiffvg` shim (replaces DiffVG's import name)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
shim=OFF
if [ "${1:-}" = "--pydiffvg" ]; then shim=ON; shift; fi
bash "$here/scripts/build.sh" "$@"
build="${ANICLIPART_BUILD_DIR:-$here/build}"
cmake -S "$here" -B "$build" -DANICLIPART_INSTALL_PYDIFFVG_SHIM=$shim > /dev/null
cmake --build "$build" --target _aniclipart
cmake --install "$build" --component python
cd /
/usr/bin/python3 -c "import aniclipart, aniclipart.pydiffvg; print('install-python: aniclipart', aniclipart.__file__)"
if [ "$shim" = ON ]; then /usr/bin/python3 -c "import pydiffvg; print('install-python: pydiffvg ->', pydiffvg.__file__)"; fi
