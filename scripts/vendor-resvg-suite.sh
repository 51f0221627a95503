#!/usr/bin/env bash
# Copies the categories of resvg's conformance suite that aniclipart claims (and the ones it is
# extending to) into tests/data/resvg, with the suite's licences and the commit they came from.
# The suite lives in resvg's git repository, which this project's machines cannot reach at setup
# (only Debian's and npm's registries are reachable), so the cases are kept in the tree; run this
# with a checkout of resvg to refresh them:  scripts/vendor-resvg-suite.sh /path/to/resvg
set -euo pipefail
src=${1:?usage: $0 RESVG_CHECKOUT_OR_BARE_GIT_DIR}
here=$(cd "$(dirname "$0")/.." && pwd)
dest=$here/tests/data/resvg
categories=(
  shapes painting/color painting/display painting/fill painting/fill-opacity painting/fill-rule
  painting/opacity painting/stroke painting/stroke-dasharray painting/stroke-dashoffset
  painting/stroke-linecap painting/stroke-linejoin painting/stroke-miterlimit
  painting/stroke-opacity painting/stroke-width painting/visibility painting/marker
  painting/paint-order paint-servers/linearGradient paint-servers/radialGradient
  paint-servers/stop paint-servers/stop-color paint-servers/stop-opacity paint-servers/pattern
  structure/a structure/defs structure/g structure/style structure/style-attribute
  structure/svg structure/symbol structure/systemLanguage structure/transform structure/use
  structure/switch structure/transform-origin structure/image
  masking/clipPath masking/clip-rule masking/clip masking/mask
  filters/feGaussianBlur filters/feOffset filters/feFlood filters/feMerge
  filters/feComposite filters/feColorMatrix filters/feBlend
)
git_dir=$src
[[ -d $src/.git ]] && git_dir=$src/.git
commit=$(git --git-dir="$git_dir" rev-parse HEAD)
rm -rf "$dest"
mkdir -p "$dest"
paths=()
for c in "${categories[@]}"; do paths+=("crates/resvg/tests/tests/$c"); done
git --git-dir="$git_dir" archive "$commit" "${paths[@]}" crates/resvg/tests/resources LICENSE-MIT LICENSE-APACHE |
  tar -x -C "$dest"
mv "$dest/crates/resvg/tests/tests" "$dest/tests"
mv "$dest/crates/resvg/tests/resources" "$dest/resources"
rm -rf "$dest/crates"
cat > "$dest/SOURCE" <<SRC
resvg conformance suite (crates/resvg/tests/tests and tests/resources of the resvg repository),
commit $commit, licensed MIT OR Apache-2.0 (LICENSE-MIT, LICENSE-APACHE here).
Copied by scripts/vendor-resvg-suite.sh; categories: ${categories[*]}
SRC
echo "vendored $(find "$dest/tests" -name '*.svg' | wc -l) cases from resvg $commit into $dest"
