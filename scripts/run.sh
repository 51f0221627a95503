#!/usr/bin/env bash
# Installs, builds and runs the main job on the bundled example clipart; results in out/.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$here/scripts/build.sh"
bin="${ANICLIPART_BUILD_DIR:-$here/build}/apps/cli/aniclipart"
out="$here/out"
mkdir -p "$out"
example="$here/examples/clipart/dancer.svg"
"$bin" inspect "$example"
"$bin" render "$example" -o "$out/dancer.png"
"$bin" render "$example" --canvas 256 -o "$out/dancer_256.png"
"$bin" normalize "$example" -o "$out/dancer_normalized.svg"
if "$bin" rig --help >/dev/null 2>&1; then
  "$bin" rig "$example" -o "$out/dancer_rig.json" --overlay "$out/dancer_rig.png"
fi
echo "results in $out" >&2
