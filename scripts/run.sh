#!/usr/bin/env bash
# Installs, builds and runs the main job on the bundled example clipart; results in out/.
#
# The main job is `aniclipart animate` (text-guided animation by video SDS). It needs the ModelScope
# text-to-video weights (ali-vilab/text-to-video-ms-1.7b, diffusers layout): give their folder in
# ANICLIPART_MODEL, or have them in the Hugging Face cache. Without them the run shows the message
# saying how to get them, then exercises the same pipeline with the tiny random test model from
# ../shared/fixtures (when present): a smoke run whose motion is meaningless.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$here/scripts/build.sh"
bin="${ANICLIPART_BUILD_DIR:-$here/build}/apps/cli/aniclipart"
out="$here/out"
mkdir -p "$out"
example="$here/examples/clipart/dancer.svg"
prompt="a woman dancing, waving her arms"
"$bin" inspect "$example"
"$bin" render "$example" --canvas 256 -o "$out/dancer_256.png"
"$bin" rig "$example" -o "$out/dancer_rig.json" --overlay "$out/dancer_rig.png"
rm -rf "$out/dancer"
if "$bin" animate "$example" --prompt "$prompt" -o "$out/dancer"; then
  "$bin" eval motion "$out/dancer/anim.json"
else
  tiny="$here/../shared/fixtures/tiny-t2v"
  if [ -d "$tiny" ]; then
    echo "run.sh: no real model found (see the message above); smoke run with the tiny random model $tiny" >&2
    rm -rf "$out/dancer_tiny"
    "$bin" animate "$example" --prompt "$prompt" --model "$tiny" --frames 8 --loop-count 1 --render-size 64 \
      --steps 20 --checkpoint-every 10 --preview-every 10 -o "$out/dancer_tiny"
    "$bin" export "$out/dancer_tiny/anim.json" -o "$out/dancer_tiny/animation_256.webp" --size 256
    "$bin" eval motion "$out/dancer_tiny/anim.json"
  else
    echo "run.sh: no model available; rigging results are in $out" >&2
  fi
fi
echo "results in $out" >&2
