// Image preprocessing for CLIP and X-CLIP.
#include "aniclipart/models/clip/image_preprocess.h"

#include <ATen/ATen.h>

#include <nlohmann/json.hpp>

#include "aniclipart/core/atomic_file.h"
#include "aniclipart/core/error.h"

namespace aniclipart::models {

ImageProcessorConfig load_image_processor_config(const std::string& path) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(core::read_file(path));
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    throw input_error(path, str_cat("not valid JSON: ", e.what()));
  }
  ImageProcessorConfig c;
  try {
    if (j.contains("size")) {
      const auto& s = j["size"];
      if (s.is_number_integer()) c.shortest_edge = s.get<int64_t>();
      else if (s.contains("shortest_edge")) c.shortest_edge = s["shortest_edge"].get<int64_t>();
      else throw input_error(path, "only size {\"shortest_edge\": N} is supported");
    }
    if (j.contains("crop_size")) {
      const auto& s = j["crop_size"];
      if (s.is_number_integer()) c.crop_height = c.crop_width = s.get<int64_t>();
      else {
        c.crop_height = s.at("height").get<int64_t>();
        c.crop_width = s.at("width").get<int64_t>();
      }
    }
    if (j.contains("resample")) c.resample = j["resample"].get<int>();
    for (auto [key, dst] : {std::pair<const char*, bool*>{"do_resize", &c.do_resize}, {"do_center_crop", &c.do_center_crop},
                            {"do_rescale", &c.do_rescale}, {"do_normalize", &c.do_normalize}})
      if (j.contains(key)) *dst = j[key].get<bool>();
    if (j.contains("rescale_factor")) c.rescale_factor = j["rescale_factor"].get<double>();
    if (j.contains("image_mean")) c.mean = j["image_mean"].get<std::array<double, 3>>();
    if (j.contains("image_std")) c.std = j["image_std"].get<std::array<double, 3>>();
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    throw input_error(path, str_cat("bad preprocessor config: ", e.what()));
  }
  if (c.resample != 2 && c.resample != 3) throw input_error(path, "resample must be 2 (bilinear) or 3 (bicubic)");
  if (c.shortest_edge <= 0 || c.crop_height <= 0 || c.crop_width <= 0) throw input_error(path, "sizes must be positive");
  return c;
}

at::Tensor preprocess_images(const at::Tensor& images, const ImageProcessorConfig& c) {
  ANICLIPART_CHECK((images.dim() == 4 || images.dim() == 5) && images.size(-1) == 3,
                   "images must have shape [N, H, W, 3] or [B, T, H, W, 3], got ", images.sizes());
  if (images.dim() == 5) {
    const int64_t B = images.size(0), T = images.size(1);
    const at::Tensor flat = preprocess_images(images.flatten(0, 1), c);  // [B·T, 3, h, w]
    return flat.view({B, T, 3, flat.size(2), flat.size(3)});             // [B, T, 3, h, w]
  }
  at::Tensor x = images.permute({0, 3, 1, 2}).to(at::kFloat).contiguous();  // [N, 3, H, W] in [0, 255]
  if (c.do_resize) {
    const int64_t H = x.size(2), W = x.size(3);
    const int64_t s = std::min(H, W), l = std::max(H, W);
    const int64_t new_l = static_cast<int64_t>(static_cast<double>(c.shortest_edge) * l / s);  // int() truncation
    const int64_t h = H <= W ? c.shortest_edge : new_l, w = H <= W ? new_l : c.shortest_edge;
    x = c.resample == 3 ? at::_upsample_bicubic2d_aa(x, {h, w}, false)     // [N, 3, h, w]
                        : at::_upsample_bilinear2d_aa(x, {h, w}, false);  // [N, 3, h, w]
    x = x.round().clamp(0, 255);  // PIL resizes 8-bit images to 8-bit images
  }
  if (c.do_center_crop) {
    const int64_t H = x.size(2), W = x.size(3);
    ANICLIPART_CHECK(H >= c.crop_height && W >= c.crop_width, "image ", H, "x", W, " is smaller than the crop ",
                     c.crop_height, "x", c.crop_width);
    const int64_t top = (H - c.crop_height) / 2, left = (W - c.crop_width) / 2;
    x = x.slice(2, top, top + c.crop_height).slice(3, left, left + c.crop_width);  // [N, 3, ch, cw]
  }
  if (c.do_rescale) x = x * c.rescale_factor;
  if (c.do_normalize) {
    const auto o = x.options();
    const at::Tensor mean = at::tensor(std::vector<double>(c.mean.begin(), c.mean.end()), o.dtype(at::kDouble)).to(o);
    const at::Tensor std = at::tensor(std::vector<double>(c.std.begin(), c.std.end()), o.dtype(at::kDouble)).to(o);
    x = (x - mean.view({1, 3, 1, 1})) / std.view({1, 3, 1, 1});  // [N, 3, ch, cw]
  }
  return x.contiguous();
}

}  // namespace aniclipart::models
