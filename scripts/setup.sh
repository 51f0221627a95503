#!/usr/bin/env bash
# Installs every Debian package that aniclipart's build, tests and benchmarks need, plus the
# real-world test clipart (Debian's openclipart-svg, npm's @twemoji/svg and openmoji).
# Idempotent; run as root on Debian 12.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

packages=(
  build-essential cmake ninja-build ccache pkg-config git
  libtorch-dev libopenblas0-pthread
  libpugixml-dev nlohmann-json3-dev libcli11-dev libpng-dev libjpeg62-turbo-dev zlib1g-dev
  libfreetype-dev libharfbuzz-dev libfontconfig-dev fonts-dejavu-core fonts-noto-core
  libeigen3-dev libcgal-dev libgmp-dev libmpfr-dev libopencv-dev
  libgif-dev libwebp-dev libavcodec-dev libavformat-dev libavutil-dev libswscale-dev
  googletest libgtest-dev libgmock-dev libbenchmark-dev
  clang libclang-rt-14-dev
  librsvg2-bin openclipart-svg
  libzip-dev librlottie-dev chromium libcpp-httplib-dev
  python3-dev pybind11-dev python3-torch python3-pytest
  slurm-wlm
)
# Node.js and npm may come from elsewhere (a newer Node than Debian's); only install Debian's when absent.
command -v npm >/dev/null 2>&1 || packages+=(nodejs npm)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}" >&2
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# LibTorch's matrix products must use OpenBLAS, not the reference BLAS (30x slower here).
if update-alternatives --list libblas.so.3-x86_64-linux-gnu 2>/dev/null | grep -q openblas-pthread; then
  update-alternatives --set libblas.so.3-x86_64-linux-gnu \
    /usr/lib/x86_64-linux-gnu/openblas-pthread/libblas.so.3 >/dev/null
  update-alternatives --set liblapack.so.3-x86_64-linux-gnu \
    /usr/lib/x86_64-linux-gnu/openblas-pthread/liblapack.so.3 >/dev/null
fi

# Real clipart from npm, into third_party/clipart (ignored by git).
clip="$here/third_party/clipart"
if [ ! -f "$clip/.installed" ]; then
  mkdir -p "$clip"
  (cd "$clip" && [ -f package.json ] || echo '{"name":"aniclipart-test-clipart","private":true}' > package.json)
  (cd "$clip" && npm install --silent --no-audit --no-fund @twemoji/svg@15.0.0 openmoji@15.0.0 >/dev/null)
  touch "$clip/.installed"
fi
# The Lottie specification's schema validator (module vector_anim's tests run it with node).
if [ ! -f "$clip/node_modules/@lottie-animation-community/lottie-specs/package.json" ]; then
  mkdir -p "$clip"
  (cd "$clip" && [ -f package.json ] || echo '{"name":"aniclipart-test-clipart","private":true}' > package.json)
  (cd "$clip" && npm install --silent --no-audit --no-fund @lottie-animation-community/lottie-specs@0.3.2 >/dev/null)
fi
# puppeteer-core for the studio's browser test (drives Debian's chromium; no browser download).
node_dir="$here/third_party/node"
if [ ! -f "$node_dir/node_modules/puppeteer-core/package.json" ]; then
  mkdir -p "$node_dir"
  (cd "$node_dir" && [ -f package.json ] || echo '{"name":"aniclipart-test-node","private":true}' > package.json)
  (cd "$node_dir" && PUPPETEER_SKIP_DOWNLOAD=1 npm install --silent --no-audit --no-fund puppeteer-core@23.11.1 >/dev/null)
fi
echo "setup: ok" >&2
