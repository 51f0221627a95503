// PointMLP (reference-implementation.md §3.1) with explicit tensors, so that every random draw
// comes from the caller's generator.
#include "aniclipart/animate/point_mlp.h"

#include <ATen/ATen.h>

#include <cmath>

#include "aniclipart/core/error.h"

namespace aniclipart::animate {
namespace {

at::Tensor uniform(std::vector<int64_t> shape, double bound, at::Generator& gen) {
  return at::empty(shape, at::kFloat).uniform_(-bound, bound, gen);
}

at::Tensor linear(const at::Tensor& x, const at::Tensor& w, const at::Tensor& b) { return at::linear(x, w, b); }

at::Tensor ln_lrelu(const at::Tensor& x, const at::Tensor& g, const at::Tensor& b) {
  return at::leaky_relu(at::layer_norm(x, {x.size(-1)}, g, b, 1e-5), 0.01);
}

}  // namespace

at::Tensor sinusoidal_encoding(int64_t positions, int64_t h) {
  ANICLIPART_CHECK(positions >= 1 && h >= 2 && h % 2 == 0, "need positions >= 1 and an even h >= 2, got ",
                   positions, ", ", h);
  const at::Tensor pos = at::arange(positions, at::kFloat).unsqueeze(1);
  const at::Tensor div = at::exp(at::arange(0, h, 2, at::kFloat) * (-std::log(10000.0) / static_cast<double>(h)));
  at::Tensor pe = at::zeros({positions, h}, at::kFloat);
  pe.slice(1, 0, h, 2).copy_(at::sin(pos * div));
  pe.slice(1, 1, h, 2).copy_(at::cos(pos * div));
  return pe;
}

PointMLP::PointMLP(const at::Tensor& initial_points, const PointMLPOptions& options, at::Generator generator)
    : options_(options) {
  ANICLIPART_CHECK(initial_points.defined() && initial_points.dim() == 2 && initial_points.size(1) == 2 &&
                       initial_points.size(0) >= 1,
                   "initial points must be #M by 2");
  ANICLIPART_CHECK(options.hidden >= 2 && options.hidden % 2 == 0, "hidden width must be even and >= 2, got ",
                   options.hidden);
  ANICLIPART_CHECK(options.dropout >= 0 && options.dropout < 1, "dropout must be in [0, 1), got ", options.dropout);
  const int64_t m = initial_points.size(0), h = options.hidden;
  input_ = initial_points.detach().to(at::kCPU, at::kFloat).contiguous();
  if (options.normalize_input) input_ = input_ / 256.0;
  pe_ = sinusoidal_encoding(m, h);
  auto add_linear = [&](const std::string& name, int64_t in, int64_t out) {
    const double bound = 1.0 / std::sqrt(static_cast<double>(in));
    params_.emplace_back(name + ".weight", uniform({out, in}, bound, generator));
    params_.emplace_back(name + ".bias", uniform({out}, bound, generator));
  };
  auto add_norm = [&](const std::string& name, int64_t n) {
    params_.emplace_back(name + ".weight", at::ones({n}, at::kFloat));
    params_.emplace_back(name + ".bias", at::zeros({n}, at::kFloat));
  };
  add_linear("project_points.0", 2, h);
  add_norm("project_points.1", h);
  add_linear("project_points.3", h, h);
  add_linear("project_xy.1", m * h, h);
  add_norm("project_xy.2", h);
  add_linear("model.0", h, h);
  add_norm("model.1", h);
  add_linear("model.3", h, h);
  add_norm("model.4", h);
  add_linear("last_linear_layer", h, 2 * m);
  for (auto& p : params_) p.second.set_requires_grad(true);
}

at::Tensor PointMLP::param(const std::string& name) const {
  for (const auto& p : params_)
    if (p.first == name) return p.second;
  throw Error(ErrorKind::Internal, "PointMLP: no parameter " + name);
}

at::Tensor PointMLP::forward(c10::optional<at::Generator> generator) const {
  const int64_t m = input_.size(0);
  at::Tensor z = linear(input_, param("project_points.0.weight"), param("project_points.0.bias"));
  z = ln_lrelu(z, param("project_points.1.weight"), param("project_points.1.bias"));
  z = linear(z, param("project_points.3.weight"), param("project_points.3.bias"));
  at::Tensor pe = pe_;
  if (options_.dropout > 0 && generator.has_value()) {
    const at::Tensor keep = at::empty_like(pe_).bernoulli_(1.0 - options_.dropout, *generator);
    pe = pe_ * keep / (1.0 - options_.dropout);
  }
  z = (z + pe).reshape({1, -1});
  z = linear(z, param("project_xy.1.weight"), param("project_xy.1.bias"));
  z = ln_lrelu(z, param("project_xy.2.weight"), param("project_xy.2.bias"));
  z = linear(z, param("model.0.weight"), param("model.0.bias"));
  z = ln_lrelu(z, param("model.1.weight"), param("model.1.bias"));
  z = linear(z, param("model.3.weight"), param("model.3.bias"));
  z = ln_lrelu(z, param("model.4.weight"), param("model.4.bias"));
  z = linear(z, param("last_linear_layer.weight"), param("last_linear_layer.bias"));
  return z.reshape({m, 2});
}

std::vector<at::Tensor> PointMLP::parameters() const {
  std::vector<at::Tensor> out;
  for (const auto& p : params_) out.push_back(p.second);
  return out;
}

void PointMLP::load(const std::vector<std::pair<std::string, at::Tensor>>& values) {
  at::NoGradGuard no_grad;
  for (auto& p : params_) {
    const at::Tensor* v = nullptr;
    for (const auto& e : values)
      if (e.first == p.first) v = &e.second;
    ANICLIPART_CHECK(v != nullptr, "missing parameter ", p.first);
    ANICLIPART_CHECK(v->sizes() == p.second.sizes(), "parameter ", p.first, " has shape ", v->sizes(), ", expected ",
                     p.second.sizes());
    p.second.copy_(*v);
  }
}

int64_t PointMLP::parameter_count() const {
  int64_t n = 0;
  for (const auto& p : params_) n += p.second.numel();
  return n;
}

}  // namespace aniclipart::animate
