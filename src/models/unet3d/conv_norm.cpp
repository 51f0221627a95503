#include "aniclipart/models/unet3d/conv_norm.h"

#include <ATen/ATen.h>

#include <ATen/CPUGeneratorImpl.h>

#include <cmath>

#include "aniclipart/core/error.h"

namespace aniclipart::models {

ConvImpl::ConvImpl(int64_t in_channels, int64_t out_channels, std::vector<int64_t> kernel, std::vector<int64_t> stride,
                   std::vector<int64_t> padding, const at::TensorOptions& options)
    : stride_(std::move(stride)), padding_(std::move(padding)) {
  ANICLIPART_CHECK(kernel.size() == 2 || kernel.size() == 3, "kernel must have 2 or 3 entries, got ", kernel.size());
  ANICLIPART_CHECK(stride_.size() == kernel.size() && padding_.size() == kernel.size(),
                   "stride and padding must have as many entries as kernel");
  std::vector<int64_t> shape{out_channels, in_channels};
  shape.insert(shape.end(), kernel.begin(), kernel.end());
  weight = register_parameter("weight", at::empty(shape, options));
  bias = register_parameter("bias", at::empty({out_channels}, options));
}

at::Tensor ConvImpl::forward(const at::Tensor& x) {
  if (weight.dim() == 4) return at::conv2d(x, weight, bias, stride_, padding_);  // [N, out, H', W']
  return at::conv3d(x, weight, bias, stride_, padding_);                          // [N, out, T', H', W']
}

Conv conv2d(int64_t in_channels, int64_t out_channels, int64_t k, int64_t s, int64_t p, const at::TensorOptions& options) {
  return Conv(in_channels, out_channels, std::vector<int64_t>{k, k}, std::vector<int64_t>{s, s},
              std::vector<int64_t>{p, p}, options);
}

GroupNormImpl::GroupNormImpl(int64_t groups, int64_t channels, double eps, const at::TensorOptions& options)
    : groups_(groups), eps_(eps) {
  ANICLIPART_CHECK(groups > 0 && channels % groups == 0, "GroupNorm: ", channels, " channels are not divisible into ",
                   groups, " groups");
  weight = register_parameter("weight", at::empty({channels}, options));
  bias = register_parameter("bias", at::empty({channels}, options));
}

at::Tensor GroupNormImpl::forward(const at::Tensor& x) {
  return at::group_norm(x, groups_, weight, bias, eps_);  // [N, C, *]
}

std::shared_ptr<torch::nn::Module> indexed_children(
    std::vector<std::pair<std::string, std::shared_ptr<torch::nn::Module>>> children) {
  auto holder = std::make_shared<torch::nn::Module>("Indexed");
  for (auto& [name, child] : children) holder->register_module(name, child);
  return holder;
}

void init_random_weights(torch::nn::Module& module, uint64_t seed) {
  at::NoGradGuard no_grad;
  auto gen = at::make_generator<at::CPUGeneratorImpl>(seed);
  for (auto& item : module.named_parameters(true)) {
    at::Tensor& p = item.value();
    const std::string& name = item.key();
    at::Tensor cpu = at::empty(p.sizes(), at::TensorOptions().dtype(at::kFloat));
    if (p.dim() >= 2) {
      const double fan_in = static_cast<double>(p.numel() / p.size(0));
      cpu.normal_(0.0, 1.0 / std::sqrt(fan_in), gen);
    } else {
      const bool is_norm_weight = name.size() >= 7 && name.compare(name.size() - 7, 7, ".weight") == 0;
      cpu.fill_(is_norm_weight ? 1.0 : 0.0);
    }
    p.copy_(cpu);
  }
}

}  // namespace aniclipart::models
