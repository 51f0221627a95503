// PointMLP: AniClipart's (and Live-Sketch's local) reparameterisation of M free 2-D points by a
// small MLP whose constant input is the points' initial positions (reference-implementation.md §3.1).
// Output: additive offsets δ (#M by 2, canvas pixels) for every point. All randomness (the
// initialisation and the positional-encoding dropout, active in every forward as in the official
// code) comes from a caller-supplied generator, so a seed fixes every bit on the CPU.
#pragma once

#include <ATen/core/Generator.h>
#include <ATen/core/Tensor.h>
#include <c10/util/Optional.h>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace aniclipart::animate {

struct PointMLPOptions {
  int64_t hidden = 128;         ///< h (official inter_dim)
  bool normalize_input = true;  ///< X / 256 (a fixed 256 whatever the canvas, as the official code)
  double dropout = 0.1;         ///< dropout probability on the sinusoidal positional encoding
};

/// The network, as plain float32 CPU tensors (leaves, requires_grad) with the official layer
/// structure. The official `nn.Embedding(2M, h)` is omitted: its output is discarded by the
/// positional encoding, so it never affects δ and never receives a gradient.
class PointMLP {
 public:
  /// Builds the MLP for `initial_points` (#M by 2, canvas pixels, any floating dtype; kept as the
  /// constant input X). Weights are initialised as PyTorch's defaults (Linear: U(±1/√fan_in) for
  /// weight and bias; LayerNorm γ = 1, β = 0) from `generator` (a CPU generator).
  /// Throws aniclipart::Error(Usage) on a bad shape or options.
  PointMLP(const at::Tensor& initial_points, const PointMLPOptions& options, at::Generator generator);

  /// δ = MLP(X): #M by 2 float32 offsets in canvas pixels, differentiable w.r.t. parameters().
  /// Training forward (the official behaviour): the dropout mask is drawn from `generator` (CPU)
  /// when options.dropout > 0. With nullopt: evaluation, no dropout (the encoding unscaled).
  at::Tensor forward(c10::optional<at::Generator> generator) const;

  /// Named parameters in a fixed order (e.g. "project_points.0.weight"), the tensors themselves.
  const std::vector<std::pair<std::string, at::Tensor>>& named_parameters() const { return params_; }
  /// The parameter tensors in named_parameters() order.
  std::vector<at::Tensor> parameters() const;
  /// Copies `values` (name → tensor, same shapes) into the parameters, without autograd.
  /// Throws aniclipart::Error(Usage) naming a missing or mis-shaped entry.
  void load(const std::vector<std::pair<std::string, at::Tensor>>& values);
  /// Total number of scalar parameters.
  int64_t parameter_count() const;
  int64_t num_points() const { return input_.size(0); }
  const PointMLPOptions& options() const { return options_; }

 private:
  at::Tensor param(const std::string& name) const;
  PointMLPOptions options_;
  at::Tensor input_;  ///< #M by 2 float32 (normalised if asked)
  at::Tensor pe_;     ///< #M by h float32 sinusoidal encoding
  std::vector<std::pair<std::string, at::Tensor>> params_;
};

/// The sinusoidal positional encoding: pe[pos, 2i] = sin(pos·10000^(−2i/h)), pe[pos, 2i+1] =
/// cos(pos·10000^(−2i/h)). #positions by h float32 (h even).
at::Tensor sinusoidal_encoding(int64_t positions, int64_t h);

}  // namespace aniclipart::animate
