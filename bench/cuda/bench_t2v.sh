#!/usr/bin/env bash
# Builds and runs the T2V CUDA benchmark on a machine that has only PyTorch (pip) installed.
#   bench/cuda/bench_t2v.sh [--prepare-only] [--build-only] [extra t2v_cuda_bench options]
# Run from anywhere inside the checkout. Steps:
#   1. prepare: nlohmann-json is header-only; when no system copy exists on the GPU machine the build uses
#      bench/cuda/third_party/nlohmann (copied here from /usr/include/nlohmann on the dev machine, so it
#      travels with the working tree). Run `bench_t2v.sh --prepare-only` on the dev machine first.
#   2. configure + build bench/cuda (the tree in ANICLIPART_TORCH_ONLY mode + t2v_cuda_bench and
#      animation_core_cuda, with the rasterizer's CUDA kernels when nvcc is there) against
#      torch.utils.cmake_prefix_path (or $TORCH_PREFIX, e.g. a CPU LibTorch for a smoke build).
#   3. run fp16 and bf16 at the real architecture (CFG batch 2, 24 frames, 32x32 latent = 256 px): the
#      network timings, the VideoSDS step and the ImageSDS step with SD 1.5 (--mode nets|sds|image-sds|all).
# Smoke test without a GPU (CPU LibTorch): TORCH_PREFIX=/usr/share/cmake/Caffe2/.. or similar, then
#   bench/cuda/bench_t2v.sh --device cpu --tiny --dtypes fp32   (tiny-t2v configs, 4 frames at 64 px)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
build="${BUILD_DIR:-$root/build-cuda}"
third="$here/third_party"

prepare_only=0; build_only=0; tiny=0; run_args=()
for a in "$@"; do
  case "$a" in
    --prepare-only) prepare_only=1 ;;
    --build-only) build_only=1 ;;
    --tiny) tiny=1; run_args+=("$a") ;;
    *) run_args+=("$a") ;;
  esac
done

# 1. nlohmann-json headers that travel with the tree.
if [[ ! -f "$third/nlohmann/json.hpp" ]]; then
  if [[ -f /usr/include/nlohmann/json.hpp ]]; then
    mkdir -p "$third"
    cp -r /usr/include/nlohmann "$third/"
    echo "bench_t2v: copied /usr/include/nlohmann -> $third/nlohmann"
  else
    echo "bench_t2v: no nlohmann/json.hpp in $third or /usr/include; run '$0 --prepare-only' on a machine that has it" >&2
    exit 2
  fi
fi
# The real configs (tiny JSON files) also travel with the tree, in case shared/ is not beside the checkout.
cfg_rel="fixtures/manifests/real_configs/text-to-video-ms-1.7b"
for c in unet vae; do
  if [[ ! -f "$third/configs/$c/config.json" && -f "$root/../shared/$cfg_rel/$c/config.json" ]]; then
    mkdir -p "$third/configs/$c"
    cp "$root/../shared/$cfg_rel/$c/config.json" "$third/configs/$c/config.json"
  fi
done
# The scheduler config (for the SDS mode) and the tiny fixture configs (for --tiny) travel the same way.
if [[ ! -f "$third/configs/scheduler/scheduler_config.json" && -f "$root/../shared/$cfg_rel/scheduler/scheduler_config.json" ]]; then
  mkdir -p "$third/configs/scheduler"
  cp "$root/../shared/$cfg_rel/scheduler/scheduler_config.json" "$third/configs/scheduler/"
fi
for c in unet vae; do
  if [[ ! -f "$third/configs-tiny/$c/config.json" && -f "$root/../shared/fixtures/tiny-t2v/$c/config.json" ]]; then
    mkdir -p "$third/configs-tiny/$c"
    cp "$root/../shared/fixtures/tiny-t2v/$c/config.json" "$third/configs-tiny/$c/config.json"
  fi
done
# Stable Diffusion 1.5's UNet and scheduler configs (--mode image-sds), and the tiny-sd UNet's for --tiny.
sd_rel="fixtures/manifests/real_configs/stable-diffusion-v1-5"
for f in unet/config.json scheduler/scheduler_config.json; do
  if [[ ! -f "$third/configs-sd15/$f" && -f "$root/../shared/$sd_rel/$f" ]]; then
    mkdir -p "$(dirname "$third/configs-sd15/$f")"
    cp "$root/../shared/$sd_rel/$f" "$third/configs-sd15/$f"
  fi
  if [[ ! -f "$third/configs-tiny-sd/$f" && -f "$root/../shared/fixtures/tiny-sd/$f" ]]; then
    mkdir -p "$(dirname "$third/configs-tiny-sd/$f")"
    cp "$root/../shared/fixtures/tiny-sd/$f" "$third/configs-tiny-sd/$f"
  fi
done
[[ $prepare_only -eq 1 ]] && exit 0

# 2. Configure and build with LibTorch only.
prefix="${TORCH_PREFIX:-}"
if [[ -z "$prefix" ]]; then
  prefix="$(python3 -c 'import torch;print(torch.utils.cmake_prefix_path)')"
fi
gen=()
command -v ninja > /dev/null && gen=(-G Ninja)
cmake -S "$here" -B "$build" "${gen[@]}" -DCMAKE_BUILD_TYPE=Release \
  -DANICLIPART_TORCH_ONLY=ON -DCMAKE_PREFIX_PATH="$prefix" \
  -DANICLIPART_NLOHMANN_INCLUDE="$third" -DCMAKE_DISABLE_FIND_PACKAGE_nlohmann_json=ON \
  ${TORCH_CUDA_ARCH_LIST:+-DTORCH_CUDA_ARCH_LIST="$TORCH_CUDA_ARCH_LIST"}
targets=(t2v_cuda_bench)
# animation_core_cuda exists when LibTorch has CUDA and nvcc is found.
grep -q '^ANICLIPART_BENCH_CUDA_KERNELS:INTERNAL=ON' "$build/CMakeCache.txt" && targets+=(animation_core_cuda)
cmake --build "$build" -j"${JOBS:-$(nproc)}" --target "${targets[@]}"
[[ $build_only -eq 1 ]] && exit 0

# 3. Run at the real architecture (configs from shared/ beside or inside the checkout, else the copies).
config_of() {
  for d in "$root/../shared/$cfg_rel" "$root/shared/$cfg_rel" "$third/configs"; do
    [[ -f "$d/$1/config.json" ]] && { echo "$d/$1/config.json"; return; }
  done
  echo "bench_t2v: no $1/config.json found (run --prepare-only on the dev machine)" >&2
  exit 2
}
scheduler_of() {
  for d in "$root/../shared/$cfg_rel" "$root/shared/$cfg_rel" "$third/configs"; do
    [[ -f "$d/scheduler/scheduler_config.json" ]] && { echo "$d/scheduler/scheduler_config.json"; return; }
  done
  echo "bench_t2v: no scheduler/scheduler_config.json found (run --prepare-only on the dev machine)" >&2
  exit 2
}
if [[ $tiny -eq 1 ]]; then
  config_of() {
    for d in "$root/../shared/fixtures/tiny-t2v" "$root/shared/fixtures/tiny-t2v" "$third/configs-tiny"; do
      [[ -f "$d/$1/config.json" ]] && { echo "$d/$1/config.json"; return; }
    done
    echo "bench_t2v: no tiny $1/config.json found (run --prepare-only on the dev machine)" >&2
    exit 2
  }
fi
sd_of() {
  local dirs=("$root/../shared/$sd_rel" "$root/shared/$sd_rel" "$third/configs-sd15")
  [[ $tiny -eq 1 ]] && dirs=("$root/../shared/fixtures/tiny-sd" "$root/shared/fixtures/tiny-sd" "$third/configs-tiny-sd")
  for d in "${dirs[@]}"; do
    [[ -f "$d/$1" ]] && { echo "$d/$1"; return; }
  done
  echo "bench_t2v: no Stable Diffusion $1 found (run --prepare-only on the dev machine)" >&2
  exit 2
}
unet_cfg="$(config_of unet)"; vae_cfg="$(config_of vae)"; sched_cfg="$(scheduler_of)"
sd_unet_cfg="$(sd_of unet/config.json)"; sd_sched_cfg="$(sd_of scheduler/scheduler_config.json)"
"$build/t2v_cuda_bench" --unet-config "$unet_cfg" --vae-config "$vae_cfg" --scheduler-config "$sched_cfg" \
  --sd-unet-config "$sd_unet_cfg" --sd-scheduler-config "$sd_sched_cfg" \
  ${run_args[@]+"${run_args[@]}"}
