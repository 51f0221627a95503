// Building blocks: Linear, LayerNorm, Embedding, Conv2d, activations, attention.
#include "aniclipart/models/nn/layers.h"

#include <ATen/ATen.h>
#include <torch/version.h>

#include "aniclipart/core/error.h"

namespace aniclipart::models {

Activation parse_activation(const std::string& name, const std::string& where) {
  if (name == "gelu") return Activation::Gelu;
  if (name == "quick_gelu") return Activation::QuickGelu;
  if (name == "gelu_new" || name == "gelu_pytorch_tanh" || name == "gelu_fast") return Activation::GeluTanh;
  if (name == "relu") return Activation::Relu;
  if (name == "silu" || name == "swish") return Activation::Silu;
  throw input_error(where, "unsupported hidden_act \"" + name + "\" (supported: gelu, quick_gelu, gelu_new, relu, silu)");
}

at::Tensor apply_activation(const at::Tensor& x, Activation act) {
  switch (act) {
    case Activation::Gelu: return at::gelu(x);
    case Activation::QuickGelu: return x * at::sigmoid(x * 1.702);
    case Activation::GeluTanh: return at::gelu(x, "tanh");
    case Activation::Relu: return at::relu(x);
    case Activation::Silu: return at::silu(x);
  }
  return x;
}

LinearImpl::LinearImpl(int64_t in, int64_t out, bool has_bias, const at::TensorOptions& opts) {
  weight = register_parameter("weight", at::empty({out, in}, opts));
  if (has_bias) bias = register_parameter("bias", at::empty({out}, opts));
}
at::Tensor LinearImpl::forward(const at::Tensor& x) { return at::linear(x, weight, bias); }

LayerNormImpl::LayerNormImpl(int64_t dim, double eps_, const at::TensorOptions& opts) : eps(eps_) {
  weight = register_parameter("weight", at::empty({dim}, opts));
  bias = register_parameter("bias", at::empty({dim}, opts));
}
at::Tensor LayerNormImpl::forward(const at::Tensor& x) { return at::layer_norm(x, {weight.size(0)}, weight, bias, eps); }

EmbeddingImpl::EmbeddingImpl(int64_t num, int64_t dim, const at::TensorOptions& opts) {
  weight = register_parameter("weight", at::empty({num, dim}, opts));
}
at::Tensor EmbeddingImpl::forward(const at::Tensor& ids) { return at::embedding(weight, ids); }

Conv2dImpl::Conv2dImpl(int64_t in, int64_t out, int64_t kernel, int64_t stride_, int64_t padding_, bool has_bias,
                       const at::TensorOptions& opts)
    : stride(stride_), padding(padding_) {
  weight = register_parameter("weight", at::empty({out, in, kernel, kernel}, opts));
  if (has_bias) bias = register_parameter("bias", at::empty({out}, opts));
}
at::Tensor Conv2dImpl::forward(const at::Tensor& x) { return at::conv2d(x, weight, bias, stride, padding); }

at::Tensor attention(const at::Tensor& q, const at::Tensor& k, const at::Tensor& v, const at::Tensor& bias, double scale) {
#if TORCH_VERSION_MAJOR > 2 || (TORCH_VERSION_MAJOR == 2 && TORCH_VERSION_MINOR >= 1)  // `scale` arrived in 2.1
  return at::scaled_dot_product_attention(q, k, v, bias.defined() ? c10::optional<at::Tensor>(bias.to(q.scalar_type()))
                                                                   : c10::nullopt,
                                          0.0, false, scale);
#else
  const int64_t B = q.size(0), H = q.size(1), Lq = q.size(2), D = q.size(3), Lk = k.size(2);
  const at::Tensor q3 = q.reshape({B * H, Lq, D});                      // [B·H, Lq, D]
  const at::Tensor kt = k.reshape({B * H, Lk, D}).transpose(1, 2);      // [B·H, D, Lk]
  const at::Tensor v3 = v.reshape({B * H, Lk, D});                      // [B·H, Lk, D]
  at::Tensor scores;
  if (bias.defined()) {
    at::Tensor b = bias.to(q.scalar_type()).expand({B, H, Lq, Lk}).reshape({B * H, Lq, Lk});
    scores = at::baddbmm(b, q3, kt, 1.0, scale);                        // [B·H, Lq, Lk]
  } else {
    scores = at::bmm(q3, kt).mul_(scale);                               // [B·H, Lq, Lk]
  }
  const bool half = q.scalar_type() == at::kHalf || q.scalar_type() == at::kBFloat16;
  at::Tensor probs = half ? at::softmax(scores, -1, at::kFloat).to(q.scalar_type()) : at::softmax(scores, -1);
  return at::bmm(probs, v3).reshape({B, H, Lq, D});                      // [B, H, Lq, D]
#endif
}

void randomize_parameters(torch::nn::Module& module, double std, uint64_t seed) {
  at::NoGradGuard no_grad;
  auto gen = at::detail::createCPUGenerator(seed);
  for (auto& p : module.parameters(true)) {
    if (!at::isFloatingType(p.scalar_type())) continue;
    at::Tensor r = at::empty(p.sizes(), at::TensorOptions().dtype(at::kFloat)).normal_(0.0, std, gen);
    p.copy_(r);
  }
}

}  // namespace aniclipart::models
