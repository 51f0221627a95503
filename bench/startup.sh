#!/usr/bin/env bash
# Start-up cost of each CLI command against rsvg-convert on the same clipart: median wall time of
# 9 runs (process start included), as a Markdown table on stdout.
# usage: bench/startup.sh [build/apps/cli/aniclipart] [clipart.svg]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
bin=${1:-$here/build/apps/cli/aniclipart}
svg=${2:-$here/examples/clipart/dancer.svg}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$bin" rig "$svg" -o "$tmp/rig.json" >/dev/null 2>&1
median() {
  /usr/bin/python3 - "$@" <<'PY'
import statistics, subprocess, sys, time
ts = []
for _ in range(9):
    t = time.perf_counter()
    subprocess.run(sys.argv[1], shell=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=True)
    ts.append(time.perf_counter() - t)
print(f"{statistics.median(ts):.3f}")
PY
}
ref=$(median "rsvg-convert '$svg' -o '$tmp/r.png'")
echo "| command | median wall time (s) | × rsvg-convert |"
echo "|---|---:|---:|"
echo "| rsvg-convert (PNG) | $ref | 1.0 |"
row() {
  local t
  t=$(median "$2")
  echo "| $1 | $t | $(/usr/bin/python3 -c "print(f'{$t / $ref:.1f}')") |"
}
row "aniclipart --version" "'$bin' --version"
row "aniclipart inspect" "'$bin' inspect '$svg'"
row "aniclipart render (PNG)" "'$bin' render '$svg' -o '$tmp/o.png'"
row "aniclipart normalize" "'$bin' normalize '$svg' -o '$tmp/n.svg'"
row "aniclipart rig" "'$bin' rig '$svg' -o '$tmp/rig2.json'"
# export: a 24-frame animation of every keypoint swaying (made once by `pose --anim`).
/usr/bin/python3 - "$tmp/rig.json" "$tmp/poses.json" <<'PY'
import json, math, sys
rig = json.load(open(sys.argv[1]))
frames = [[[x + 0.05 * math.sin(2 * math.pi * f / 24) * (200 - y), y] for x, y in rig["keypoints"]] for f in range(24)]
json.dump({"frames": frames}, open(sys.argv[2], "w"))
PY
"$bin" pose "$tmp/rig.json" --poses "$tmp/poses.json" --anim "$tmp/anim.json" >/dev/null 2>&1
row "aniclipart export (animated SVG)" "'$bin' export '$tmp/anim.json' -o '$tmp/e.svg'"
row "aniclipart export (GIF, 24 frames)" "'$bin' export '$tmp/anim.json' -o '$tmp/e.gif'"
row "aniclipart export (MP4, 24 frames)" "'$bin' export '$tmp/anim.json' -o '$tmp/e.mp4'"
full=$(dirname "$bin")/aniclipart-full
if [ -x "$full" ]; then
  row "aniclipart-full --version (LibTorch loaded)" "'$full' --version"
  row "aniclipart-full render (PNG)" "'$full' render '$svg' -o '$tmp/f.png'"
  row "aniclipart-full export (GIF, 24 frames)" "'$full' export '$tmp/anim.json' -o '$tmp/f.gif'"
fi
