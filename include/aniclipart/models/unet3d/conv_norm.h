// Leaf layers of the diffusion networks (UNet3D, VAE) beyond nn/layers.h: 2-D/3-D Conv, GroupNorm,
// named-index containers.
//
// Like nn/layers.h, parameters are created directly with the given TensorOptions (dtype, device —
// including the `meta` device, where nothing is allocated), so a full-size network can be built in
// fp16 on CUDA, or shape-only, without a float32 CPU copy first. Names are `weight` / `bias`.
#pragma once

#include <ATen/core/Tensor.h>
#include <c10/core/TensorOptions.h>
#include <torch/nn/module.h>
#include <torch/nn/pimpl.h>

#include "aniclipart/models/nn/layers.h"

#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace aniclipart::models {

/// 2-D or 3-D convolution (kernel.size() gives the dimensionality). weight [out, in, *kernel], bias [out].
struct ConvImpl : torch::nn::Module {
  /// kernel, stride, padding: one entry per spatial dim (2 or 3 entries, all the same length).
  ConvImpl(int64_t in_channels, int64_t out_channels, std::vector<int64_t> kernel, std::vector<int64_t> stride,
           std::vector<int64_t> padding, const at::TensorOptions& options);
  /// x [N, in, (T,) H, W] → [N, out, (T',) H', W'].
  at::Tensor forward(const at::Tensor& x);
  at::Tensor weight;
  at::Tensor bias;
  std::vector<int64_t> stride_;
  std::vector<int64_t> padding_;
};
TORCH_MODULE(Conv);

/// Square 2-D conv helper: k×k kernel, stride s, padding p.
Conv conv2d(int64_t in_channels, int64_t out_channels, int64_t k, int64_t s, int64_t p, const at::TensorOptions& options);

/// Affine GroupNorm over (N, C, *): statistics per sample and group over all trailing dims.
struct GroupNormImpl : torch::nn::Module {
  GroupNormImpl(int64_t groups, int64_t channels, double eps, const at::TensorOptions& options);
  /// x [N, C, *] → same shape (LibTorch's kernels accumulate in float32 for fp16/bf16 inputs).
  at::Tensor forward(const at::Tensor& x);
  at::Tensor weight;
  at::Tensor bias;
  int64_t groups_;
  double eps_;
};
TORCH_MODULE(GroupNorm);

/// A parameter-free container whose children carry the given names ("0", "2", …) so that checkpoint
/// keys such as `to_out.0.weight` or `temp_convs.0.conv2.3.weight` come out by construction; indices of
/// parameter-free layers (activation, dropout) are simply absent.
std::shared_ptr<torch::nn::Module> indexed_children(
    std::vector<std::pair<std::string, std::shared_ptr<torch::nn::Module>>> children);

/// Fills every parameter of `module` with deterministic random values (seeded): matrices/convs
/// N(0, 1/fan_in), norm weights 1, other 1-D parameters 0. For benchmarks and synthetic tests only.
void init_random_weights(torch::nn::Module& module, uint64_t seed);

}  // namespace aniclipart::models
