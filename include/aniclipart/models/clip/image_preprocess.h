// CLIPImageProcessor / VideoMAEImageProcessor: resize the shortest side (antialiased bicubic or bilinear,
// like PIL, rounded back to 8 bits), centre crop, rescale to [0, 1], normalise with the config's mean/std.
// Matches the reference to about 1e-2 (PIL's integer resampler is not reproduced bit-exactly).
#pragma once

#include <ATen/core/Tensor.h>

#include <array>
#include <string>

namespace aniclipart::models {

/// preprocessor_config.json fields that matter.
struct ImageProcessorConfig {
  int64_t shortest_edge = 224;
  int64_t crop_height = 224, crop_width = 224;
  int resample = 3;  ///< PIL code: 3 bicubic (CLIP), 2 bilinear (VideoMAE / X-CLIP)
  bool do_resize = true, do_center_crop = true, do_rescale = true, do_normalize = true;
  double rescale_factor = 1.0 / 255.0;
  std::array<double, 3> mean{0.48145466, 0.4578275, 0.40821073};
  std::array<double, 3> std{0.26862954, 0.26130258, 0.27577711};
};

/// Reads `path` (preprocessor_config.json); absent fields keep the CLIP defaults above.
ImageProcessorConfig load_image_processor_config(const std::string& path);

/// images [N, H, W, 3] uint8 (or float in [0, 255]), any device → pixel_values [N, 3, crop_h, crop_w] float32
/// on the same device. Also accepts videos [B, T, H, W, 3] → [B, T, 3, crop_h, crop_w].
at::Tensor preprocess_images(const at::Tensor& images, const ImageProcessorConfig& c);

}  // namespace aniclipart::models
