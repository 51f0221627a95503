// Spatial (Transformer2DModel) and temporal (TransformerTemporalModel) transformers of the UNets
// (t2v-networks.md §2.2). Both use one BasicTransformerBlock; proj_in/proj_out are Linear layers,
// or 1×1 convolutions in SD 1.5's Transformer2DModel (use_linear_projection false).
#pragma once

#include "aniclipart/models/unet3d/attention.h"

namespace aniclipart::models {

/// Transformer2DModel, per frame: GN(groups, C, 1e-6) → tokens (H·W) → proj_in → block (self + cross
/// attention over the text) → proj_out → + residual. heads × dim_head = inner channels.
struct Transformer2DModelImpl : torch::nn::Module {
  /// linear_projection false: proj_in/proj_out are 1×1 Conv2d (weights [inner, C, 1, 1] / [C, inner, 1, 1]),
  /// applied before the tokens are formed and after they are folded back, as diffusers does.
  Transformer2DModelImpl(int64_t channels, int64_t heads, int64_t dim_head, int64_t cross_dim, int64_t groups,
                         const at::TensorOptions& options, bool linear_projection = true);
  /// x [N, C, H, W]; context [N, S, cross_dim] (N = B·F, one copy of the text per frame) → [N, C, H, W].
  at::Tensor forward(const at::Tensor& x, const at::Tensor& context);
  GroupNorm norm{nullptr};
  Linear proj_in{nullptr}, proj_out{nullptr};      // linear projection
  Conv proj_in_conv{nullptr}, proj_out_conv{nullptr};  // 1×1 conv projection (registered as proj_in/proj_out)
  BasicTransformerBlock block{nullptr};  // transformer_blocks.0
};
TORCH_MODULE(Transformer2DModel);

/// TransformerTemporalModel: GN(groups, C, 1e-6) over the 5-D video (statistics across frames), tokens =
/// frames at each pixel, proj_in C→heads·dim_head, block with two self-attentions, proj_out, + residual.
/// No positional embedding.
struct TransformerTemporalModelImpl : torch::nn::Module {
  TransformerTemporalModelImpl(int64_t channels, int64_t heads, int64_t dim_head, int64_t groups,
                               const at::TensorOptions& options);
  /// x [B·F, C, H, W] (batch-major frames), num_frames = F → [B·F, C, H, W].
  at::Tensor forward(const at::Tensor& x, int64_t num_frames);
  GroupNorm norm{nullptr};
  Linear proj_in{nullptr}, proj_out{nullptr};
  BasicTransformerBlock block{nullptr};  // transformer_blocks.0
};
TORCH_MODULE(TransformerTemporalModel);

}  // namespace aniclipart::models
