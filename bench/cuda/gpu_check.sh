#!/usr/bin/env bash
# Everything a GPU machine with only PyTorch installed is for, in one call:
#   1. build the LibTorch-only tree with the rasterizer's CUDA kernels (bench_t2v.sh --build-only);
#   2. animation_core_cuda: CUDA tensors against the CPU (the rasterizer's image and gradients in
#      float64 and float32, ARAP's vertices and gradients), then timings of rasterizer forward and
#      forward+backward, 24 frames at 256², and ARAP forward+backward, 24 frames, CUDA and CPU;
#   3. bench_t2v.sh: the T2V networks and the VideoSDS step at the real architecture, fp16 and bf16.
# Before the device call, on the dev machine: bench/cuda/bench_t2v.sh --prepare-only (copies the
# header-only JSON library and the configs into bench/cuda/third_party, git-ignored: name it in the
# device tool's `carry`).
#   bench/cuda/gpu_check.sh [options for t2v_cuda_bench, e.g. --mode sds --dtypes fp16]
# Exit status: the first failing step's.
set -uo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
build="${BUILD_DIR:-$root/build-cuda}"
export BUILD_DIR="$build"
start=$(date +%s)
stamp() { echo "gpu_check: $1 ($(( $(date +%s) - start )) s)"; }

stamp "build"
bash "$here/bench_t2v.sh" --build-only || { echo "gpu_check: build failed" >&2; exit 1; }
stamp "animation_core_cuda"
"$build/animation_core_cuda" --frames 24 --size 256 --iters 10
rc_core=$?
stamp "t2v benchmark"
bash "$here/bench_t2v.sh" "$@"
rc_t2v=$?
stamp "done (animation core exit $rc_core, t2v exit $rc_t2v)"
[[ $rc_core -ne 0 ]] && exit $rc_core
exit $rc_t2v
