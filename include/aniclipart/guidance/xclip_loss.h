// The `--loss xclip` ablation: 1 − cosine similarity between the X-CLIP video embedding of the animation
// and the (video-conditioned) X-CLIP text embedding of the prompt, differentiable w.r.t. the frames.
#pragma once

#include <ATen/core/Tensor.h>

#include <string>
#include <vector>

#include "aniclipart/models/clip/image_preprocess.h"
#include "aniclipart/models/clip/xclip_model.h"

namespace aniclipart::guidance {

/// The T frame indices X-CLIP sees of an N-frame video: round(linspace(0, N − 1, T)) (first and last frame
/// included; frames repeat when N < T). N, T ≥ 1, else Error(Usage).
std::vector<int64_t> xclip_frame_indices(int64_t num_frames, int64_t model_frames);

/// Differentiable version of the X-CLIP (VideoMAE) image processor for frames already in [0, 1]: resize the
/// shortest side to shortest_edge (antialiased bilinear, or bicubic when resample = 3, as PIL; no 8-bit
/// rounding), centre crop, normalise with the config's mean/std (rescale_factor is for 8-bit input and is
/// not applied).
/// @param frames #N by H by W by 3 float in [0, 1] → #N by 3 by crop_h by crop_w, same dtype/device
at::Tensor xclip_preprocess(const at::Tensor& frames, const models::ImageProcessorConfig& c);

class XCLIPLoss {
 public:
  /// @param model          an X-CLIP model (parameters are frozen here; dtype/device from its options)
  /// @param input_ids      [1, L] int64 prompt token ids (CLIP tokenizer with bos/eos)
  /// @param attention_mask [1, L] int64 (1 keep, 0 pad) or undefined
  /// @param processor      the model's preprocessor_config.json
  XCLIPLoss(models::XCLIPModel model, const at::Tensor& input_ids, const at::Tensor& attention_mask,
            const models::ImageProcessorConfig& processor);

  /// Loads `dir` (config.json, model.safetensors, tokenizer files, preprocessor_config.json, a Hugging Face
  /// X-CLIP folder) and tokenises `prompt` (padding to its own length, as XCLIPProcessor(padding=True)).
  /// Error(BadInput) naming a missing or malformed file.
  static XCLIPLoss load(const std::string& dir, const std::string& prompt, const models::ModelOptions& o = {});

  /// The X-CLIP input of an animation: xclip_frame_indices frames, preprocessed.
  /// @param frames #N by H by W by 3 float32 [0, 1] → [1, T, 3, S, S] float32 on the model's device
  at::Tensor pixel_values(const at::Tensor& frames) const;

  /// 1 − cos(video_embeds, text_embeds): 0-d float32 on the model's device, differentiable w.r.t. `frames`.
  /// @param frames #N by H by W by 3 float32 RGB in [0, 1]
  at::Tensor loss(const at::Tensor& frames);

  models::XCLIPModel& model() { return model_; }

 private:
  models::XCLIPModel model_;
  at::Tensor input_ids_, attention_mask_;
  models::ImageProcessorConfig processor_;
};

}  // namespace aniclipart::guidance
