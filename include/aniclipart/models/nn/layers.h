// Minimal building blocks whose parameters are allocated uninitialised (at::empty) with the given options:
// weights always come from a checkpoint, and on the `meta` device a full-size model costs no memory.
// Parameter names follow torch.nn ("weight", "bias") so module trees match checkpoint keys.
#pragma once

#include <ATen/core/Tensor.h>
#include <c10/core/TensorOptions.h>
#include <torch/nn/module.h>
#include <torch/nn/pimpl.h>

#include <string>

namespace aniclipart::models {

/// Device and dtype of a model's parameters (CPU float32 by default; CUDA float16/bfloat16 also work).
struct ModelOptions {
  at::Device device = at::kCPU;
  at::ScalarType dtype = at::kFloat;
  at::TensorOptions tensor_options() const { return at::TensorOptions().device(device).dtype(dtype); }
};

/// Activation by its transformers name: "gelu" (exact erf), "quick_gelu" (x·σ(1.702x)), "gelu_new" /
/// "gelu_pytorch_tanh" (tanh approximation), "relu", "silu".
enum class Activation { Gelu, QuickGelu, GeluTanh, Relu, Silu };
/// Parses an activation name; throws Error(BadInput) naming `where` for an unknown one.
Activation parse_activation(const std::string& name, const std::string& where);
/// Applies `act` elementwise; any shape, dtype and device.
at::Tensor apply_activation(const at::Tensor& x, Activation act);

/// torch.nn.Linear: y = x Wᵀ + b. weight [out, in], bias [out].
class LinearImpl : public torch::nn::Module {
 public:
  LinearImpl(int64_t in, int64_t out, bool bias, const at::TensorOptions& opts);
  /// x [..., in] → [..., out]
  at::Tensor forward(const at::Tensor& x);
  at::Tensor weight, bias;
};
TORCH_MODULE(Linear);

/// torch.nn.LayerNorm over the last dimension. weight, bias [dim].
class LayerNormImpl : public torch::nn::Module {
 public:
  LayerNormImpl(int64_t dim, double eps, const at::TensorOptions& opts);
  /// x [..., dim] → [..., dim]
  at::Tensor forward(const at::Tensor& x);
  at::Tensor weight, bias;
  double eps;
};
TORCH_MODULE(LayerNorm);

/// torch.nn.Embedding. weight [num, dim].
class EmbeddingImpl : public torch::nn::Module {
 public:
  EmbeddingImpl(int64_t num, int64_t dim, const at::TensorOptions& opts);
  /// ids [...] int64 → [..., dim]
  at::Tensor forward(const at::Tensor& ids);
  at::Tensor weight;
};
TORCH_MODULE(Embedding);

/// torch.nn.Conv2d with square kernel, stride, padding. weight [out, in, k, k], bias [out] (optional).
class Conv2dImpl : public torch::nn::Module {
 public:
  Conv2dImpl(int64_t in, int64_t out, int64_t kernel, int64_t stride, int64_t padding, bool bias,
             const at::TensorOptions& opts);
  /// x [N, in, H, W] → [N, out, H', W']
  at::Tensor forward(const at::Tensor& x);
  at::Tensor weight, bias;
  int64_t stride, padding;
};
TORCH_MODULE(Conv2d);

/// Scaled dot-product attention over heads already split off:
/// q [B, H, Lq, D], k and v [B, H, Lk, D], optional additive `bias` broadcastable to [B, H, Lq, Lk]
/// (−inf / lowest for masked positions) → [B, H, Lq, D]. Softmax is computed in float32 for half types.
/// Uses baddbmm/softmax/bmm on LibTorch < 2.1 and at::scaled_dot_product_attention (fused kernels) on ≥ 2.1.
at::Tensor attention(const at::Tensor& q, const at::Tensor& k, const at::Tensor& v, const at::Tensor& bias, double scale);

/// Fills every floating parameter of `module` with N(0, std) (benchmarks and tests; not a real init).
void randomize_parameters(torch::nn::Module& module, double std = 0.02, uint64_t seed = 0);

}  // namespace aniclipart::models
