#include "aniclipart/guidance/xclip_loss.h"

#include <ATen/ATen.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "aniclipart/core/error.h"
#include "aniclipart/models/io/model_resolve.h"
#include "aniclipart/models/text/clip_tokenizer.h"

namespace aniclipart::guidance {

std::vector<int64_t> xclip_frame_indices(int64_t num_frames, int64_t model_frames) {
  ANICLIPART_CHECK(num_frames >= 1 && model_frames >= 1, "frame counts must be positive, got ", num_frames, " and ",
                   model_frames);
  std::vector<int64_t> idx(static_cast<size_t>(model_frames));
  for (int64_t i = 0; i < model_frames; ++i) {
    const double pos = model_frames == 1 ? 0.0
                                         : static_cast<double>(i) * static_cast<double>(num_frames - 1) /
                                               static_cast<double>(model_frames - 1);
    idx[static_cast<size_t>(i)] = std::min<int64_t>(num_frames - 1, static_cast<int64_t>(std::lround(pos)));
  }
  return idx;
}

at::Tensor xclip_preprocess(const at::Tensor& frames, const models::ImageProcessorConfig& c) {
  ANICLIPART_CHECK(frames.dim() == 4 && frames.size(3) == 3, "frames must have shape [N, H, W, 3], got ",
                   frames.sizes());
  at::Tensor x = frames.permute({0, 3, 1, 2});  // [N, 3, H, W]
  if (c.do_resize) {
    const int64_t H = x.size(2), W = x.size(3);
    const int64_t s = std::min(H, W), l = std::max(H, W);
    const auto new_l = static_cast<int64_t>(static_cast<double>(c.shortest_edge) * l / s);  // int() truncation
    const int64_t h = H <= W ? c.shortest_edge : new_l, w = H <= W ? new_l : c.shortest_edge;
    if (h != H || w != W)
      x = c.resample == 3 ? at::_upsample_bicubic2d_aa(x, {h, w}, false)    // [N, 3, h, w]
                          : at::_upsample_bilinear2d_aa(x, {h, w}, false);  // [N, 3, h, w]
  }
  if (c.do_center_crop) {
    const int64_t H = x.size(2), W = x.size(3);
    ANICLIPART_CHECK(H >= c.crop_height && W >= c.crop_width, "frames ", H, "x", W, " are smaller than the crop ",
                     c.crop_height, "x", c.crop_width);
    const int64_t top = (H - c.crop_height) / 2, left = (W - c.crop_width) / 2;
    x = x.narrow(2, top, c.crop_height).narrow(3, left, c.crop_width);  // [N, 3, ch, cw]
  }
  if (c.do_normalize) {
    const auto o = x.options();
    const at::Tensor mean = at::tensor({c.mean[0], c.mean[1], c.mean[2]}, o.dtype(at::kDouble)).to(o);
    const at::Tensor std = at::tensor({c.std[0], c.std[1], c.std[2]}, o.dtype(at::kDouble)).to(o);
    x = (x - mean.view({1, 3, 1, 1})) / std.view({1, 3, 1, 1});  // [N, 3, ch, cw]
  }
  return x;
}

XCLIPLoss::XCLIPLoss(models::XCLIPModel model, const at::Tensor& input_ids, const at::Tensor& attention_mask,
                     const models::ImageProcessorConfig& processor)
    : model_(std::move(model)), processor_(processor) {
  ANICLIPART_CHECK(!model_.is_empty(), "no X-CLIP model");
  ANICLIPART_CHECK(input_ids.dim() == 2 && input_ids.size(0) == 1, "input_ids must have shape [1, L], got ",
                   input_ids.sizes());
  ANICLIPART_CHECK(!attention_mask.defined() || attention_mask.sizes() == input_ids.sizes(),
                   "attention_mask must have the shape of input_ids ", input_ids.sizes());
  for (auto& p : model_->parameters()) p.requires_grad_(false);
  model_->eval();
  const at::Device device = model_->options.device;
  input_ids_ = input_ids.to(device, at::kLong);
  if (attention_mask.defined()) attention_mask_ = attention_mask.to(device, at::kLong);
}

XCLIPLoss XCLIPLoss::load(const std::string& dir, const std::string& prompt, const models::ModelOptions& o) {
  models::require_files(dir, {"config.json", "vocab.json", "merges.txt", "preprocessor_config.json"}, "X-CLIP model");
  models::XCLIPModel model = models::load_xclip_model(dir, o);
  const models::CLIPTokenizer tok = models::CLIPTokenizer::load(dir);
  const models::TokenBatch ids = tok.encode_batch({prompt}, 0, /*pad_to_longest*/ true);
  return XCLIPLoss(std::move(model), ids.input_ids, ids.attention_mask,
                   models::load_image_processor_config(dir + "/preprocessor_config.json"));
}

at::Tensor XCLIPLoss::pixel_values(const at::Tensor& frames) const {
  ANICLIPART_CHECK(frames.dim() == 4 && frames.size(3) == 3, "frames must have shape [N, H, W, 3], got ",
                   frames.sizes());
  const int64_t T = model_->config.vision.num_frames;
  const std::vector<int64_t> idx = xclip_frame_indices(frames.size(0), T);
  const at::Tensor sel = frames.index_select(0, at::tensor(idx, at::kLong).to(frames.device()));  // [T, H, W, 3]
  const at::Tensor px = xclip_preprocess(sel.to(model_->options.device, at::kFloat), processor_);  // [T, 3, S, S]
  return px.unsqueeze(0);                                                                      // [1, T, 3, S, S]
}

at::Tensor XCLIPLoss::loss(const at::Tensor& frames) {
  const at::Tensor px = pixel_values(frames).to(model_->options.dtype);   // [1, T, 3, S, S]
  const models::XCLIPOutput out = model_->forward(px, input_ids_, attention_mask_);
  const at::Tensor v = out.video_embeds.select(0, 0).to(at::kFloat);          // [P]
  const at::Tensor t = out.text_embeds.select(0, 0).select(0, 0).to(at::kFloat);  // [P]
  return 1.0 - (v * t).sum();                                                // 0-d
}

}  // namespace aniclipart::guidance
