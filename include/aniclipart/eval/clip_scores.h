// The paper's model-based evaluation (AniClipart §5.1, after Live-Sketch): visual identity — CLIP
// ViT-B/32 cosine similarity between the input clipart (the first frame: the rest pose, starts pinned)
// and every frame — and text–video alignment — X-CLIP cosine similarity between the prompt and the
// animation's uniformly sampled frames. Frames are straight RGBA8, composited on white.
#pragma once

#include <ATen/core/Tensor.h>

#include <string>
#include <vector>

#include "aniclipart/imageio/png.h"
#include "aniclipart/models/clip/clip_model.h"
#include "aniclipart/models/clip/image_preprocess.h"
#include "aniclipart/models/clip/xclip_model.h"
#include "aniclipart/models/text/clip_tokenizer.h"

namespace aniclipart::eval {

/// Composites straight-alpha frames on opaque white: rgb' = round(rgb·α + 255·(1 − α)), α = a/255.
/// All frames must have the same positive size, else Error(Usage).
/// @param frames #N RGBA8 images, W by H → #N by H by W by 3 uint8 tensor (CPU)
at::Tensor frames_on_white(const std::vector<imageio::ImageRgba8>& frames);

/// CLIP pixel values of RGBA8 frames: composited on white, then models::preprocess_images (resize the
/// shortest side to shortest_edge with antialiased bicubic like PIL, rounded to 8 bits; centre crop;
/// /255; normalise). #N frames → #N by 3 by crop_h by crop_w float32 (CPU). Not bit-exact to PIL: max-abs
/// difference 0.015 (normalised units) against CLIPImageProcessor on the tiny-clip fixture, 0.0175 against
/// VideoMAEImageProcessor (bilinear) on tiny-xclip.
at::Tensor clip_pixel_values(const std::vector<imageio::ImageRgba8>& frames, const models::ImageProcessorConfig& c);

/// CLIP cosine similarity between the first frame's image embedding and each frame's:
/// #N values in [−1, 1] (the first is 1 up to rounding). Batched 16 frames at a time, no gradient.
std::vector<double> visual_identity_per_frame(models::CLIPModel& model, const models::ImageProcessorConfig& processor,
                                              const std::vector<imageio::ImageRgba8>& frames);

/// Visual identity: the mean over ALL N frames (frame 0 included, contributing 1) of
/// cos(E(frame 0), E(frame i)), E the L2-normalised CLIP image embedding. Frame 0 is the input
/// clipart for animations with a pinned start. N ≥ 1, else Error(Usage). Unitless, in [−1, 1] (↑).
double visual_identity(models::CLIPModel& model, const models::ImageProcessorConfig& processor,
                       const std::vector<imageio::ImageRgba8>& frames);

/// The X-CLIP input of an N-frame animation: the T = model frames of guidance::xclip_frame_indices
/// (round(linspace(0, N − 1, T))), composited on white, preprocessed with models::preprocess_images.
/// → 1 by T by 3 by crop_h by crop_w float32 (CPU).
at::Tensor xclip_pixel_values(const std::vector<imageio::ImageRgba8>& frames, int64_t model_frames,
                              const models::ImageProcessorConfig& c);

/// Which X-CLIP text embedding text_video_alignment compares with the video embedding.
enum class XClipText {
  Conditioned,  ///< XCLIPModel.forward's text_embeds: text projection + the video-conditioned prompt
                ///< generator (the similarity behind logits_per_video; as the --loss xclip ablation)
  Plain,        ///< get_text_features (no prompt generator) against get_video_features, as the public
                ///< `MetricXCLIPScore` scorer does
};

/// Text–video alignment: cos(video embedding, text embedding) of X-CLIP on the sampled frames and the
/// prompt (`which` chooses the text embedding). input_ids / attention_mask: 1 by L int64 (attention_mask
/// may be undefined). No gradient. Unitless, in [−1, 1] (↑).
double text_video_alignment(models::XCLIPModel& model, const at::Tensor& input_ids, const at::Tensor& attention_mask,
                            const models::ImageProcessorConfig& processor,
                            const std::vector<imageio::ImageRgba8>& frames, XClipText which = XClipText::Conditioned);

/// The same, tokenising `prompt` as XCLIPProcessor(text=[prompt], padding=True) does (bos + ids + eos,
/// truncated to 77 tokens, no padding for one prompt).
double text_video_alignment(models::XCLIPModel& model, const models::CLIPTokenizer& tokenizer,
                            const models::ImageProcessorConfig& processor,
                            const std::vector<imageio::ImageRgba8>& frames, const std::string& prompt,
                            XClipText which = XClipText::Conditioned);

/// A CLIP model ready for visual_identity.
struct ClipScorer {
  models::CLIPModel model{nullptr};
  models::ImageProcessorConfig processor;
  std::string dir;  ///< where it was loaded from
};

/// An X-CLIP model, its tokenizer and processor, ready for text_video_alignment.
struct XClipScorer {
  models::XCLIPModel model{nullptr};
  models::CLIPTokenizer tokenizer;
  models::ImageProcessorConfig processor;
  std::string dir;
};

/// Loads a Hugging Face CLIP folder (transformers layout) — `spec` is a directory, or a repo id found in
/// the standard Hugging Face cache (models::resolve_model). Needs config.json, model.safetensors (this
/// loader reads safetensors only, not pytorch_model.bin) and preprocessor_config.json. Error(BadInput)
/// naming the directory, every missing file and where to get them (openai/clip-vit-base-patch32).
ClipScorer load_clip_scorer(const std::string& spec, const models::ModelOptions& o = {});

/// Loads a Hugging Face X-CLIP folder: config.json, model.safetensors, preprocessor_config.json,
/// vocab.json, merges.txt (tokenizer_config.json / special_tokens_map.json when present). Error(BadInput)
/// as load_clip_scorer, pointing at microsoft/xclip-base-patch32.
XClipScorer load_xclip_scorer(const std::string& spec, const models::ModelOptions& o = {});

}  // namespace aniclipart::eval
