// Spatial (Transformer2DModel) and temporal (TransformerTemporalModel) transformers of the UNet3D
// (t2v-networks.md §2.2). Both use linear proj_in/proj_out and one BasicTransformerBlock.
#pragma once

#include "aniclipart/models/unet3d/attention.h"

namespace aniclipart::models {

/// Transformer2DModel, per frame: GN(groups, C, 1e-6) → tokens (H·W) → proj_in → block (self + cross
/// attention over the text) → proj_out → + residual. heads × dim_head = inner channels.
struct Transformer2DModelImpl : torch::nn::Module {
  Transformer2DModelImpl(int64_t channels, int64_t heads, int64_t dim_head, int64_t cross_dim, int64_t groups,
                         const at::TensorOptions& options);
  /// x [N, C, H, W]; context [N, S, cross_dim] (N = B·F, one copy of the text per frame) → [N, C, H, W].
  at::Tensor forward(const at::Tensor& x, const at::Tensor& context);
  GroupNorm norm{nullptr};
  Linear proj_in{nullptr}, proj_out{nullptr};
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
