// CLIP visual identity and X-CLIP text–video alignment of rendered animation frames.
#include "aniclipart/eval/clip_scores.h"

#include <ATen/ATen.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <utility>

#include "aniclipart/core/error.h"
#include "aniclipart/guidance/xclip_loss.h"
#include "aniclipart/models/io/model_resolve.h"

namespace aniclipart::eval {
namespace {

namespace fs = std::filesystem;

// Frames [N, H, W, 3] uint8 → [N, 3, h, w] float32 pixel values.
at::Tensor preprocess(const at::Tensor& rgb, const models::ImageProcessorConfig& c) {
  return models::preprocess_images(rgb, c).to(at::kFloat);
}

// Resolves `spec` (a directory or a cached Hugging Face repo id) and checks the files a scorer needs;
// one Error(BadInput) naming what is missing and where to get it.
std::string resolve_scorer_dir(const std::string& spec, const std::vector<std::string>& required,
                               const std::string& what, const std::string& repo) {
  const std::string hint =
      str_cat(" — get the ", what, " from the Hugging Face repository ", repo, " (e.g. `huggingface-cli download ", repo,
              "`) and pass its folder; this tool reads model.safetensors only, so if the folder has only "
              "pytorch_model.bin convert it once with transformers: `AutoModel.from_pretrained(DIR)"
              ".save_pretrained(DIR, safe_serialization=True)`");
  if (spec.empty()) throw usage_error(str_cat("no ", what, " given", hint));
  std::string dir;
  std::error_code ec;
  if (fs::is_directory(spec, ec)) {
    dir = spec;
  } else {
    try {
      dir = models::resolve_model(spec).root;
    } catch (const Error& e) {
      throw Error(ErrorKind::BadInput, str_cat("no ", what, " at ", spec, ": ", e.what(), hint));
    }
  }
  try {
    models::require_files(dir, required, what);
  } catch (const Error& e) {
    throw Error(ErrorKind::BadInput, str_cat(e.what(), hint));
  }
  return dir;
}

// Cosine of two L2-normalised [P] rows, in double.
double cosine(const at::Tensor& a, const at::Tensor& b) {
  const at::Tensor x = a.to(at::kDouble), y = b.to(at::kDouble);
  return (x * y).sum().item<double>() / std::max(1e-300, (x.norm() * y.norm()).item<double>());
}

}  // namespace

at::Tensor frames_on_white(const std::vector<imageio::ImageRgba8>& frames) {
  ANICLIPART_CHECK(!frames.empty(), "no frames");
  const int W = frames[0].width, H = frames[0].height;
  ANICLIPART_CHECK(W > 0 && H > 0, "frames must have a positive size, got ", W, "x", H);
  at::Tensor out = at::empty({static_cast<int64_t>(frames.size()), H, W, 3}, at::kByte);
  uint8_t* dst = out.data_ptr<uint8_t>();
  for (size_t f = 0; f < frames.size(); ++f) {
    const imageio::ImageRgba8& im = frames[f];
    ANICLIPART_CHECK(im.width == W && im.height == H, "frame ", f, " is ", im.width, "x", im.height, ", frame 0 is ",
                     W, "x", H);
    ANICLIPART_CHECK(im.pixels.size() == static_cast<size_t>(W) * H * 4, "frame ", f, " has ", im.pixels.size(),
                     " bytes, expected ", static_cast<size_t>(W) * H * 4);
    const uint8_t* src = im.pixels.data();
    for (size_t p = 0; p < static_cast<size_t>(W) * H; ++p, src += 4, dst += 3) {
      const unsigned a = src[3];
      for (int k = 0; k < 3; ++k) dst[k] = static_cast<uint8_t>((src[k] * a + 255u * (255u - a) + 127u) / 255u);
    }
  }
  return out;
}

at::Tensor clip_pixel_values(const std::vector<imageio::ImageRgba8>& frames, const models::ImageProcessorConfig& c) {
  return preprocess(frames_on_white(frames), c);  // [N, 3, h, w]
}

std::vector<double> visual_identity_per_frame(models::CLIPModel& model, const models::ImageProcessorConfig& processor,
                                              const std::vector<imageio::ImageRgba8>& frames) {
  ANICLIPART_CHECK(!model.is_empty(), "no CLIP model");
  ANICLIPART_CHECK(!frames.empty(), "no frames");
  at::NoGradGuard no_grad;
  model->eval();
  const at::Tensor rgb = frames_on_white(frames);  // [N, H, W, 3]
  const int64_t N = rgb.size(0), batch = 16;
  std::vector<at::Tensor> embeds;
  for (int64_t s = 0; s < N; s += batch) {
    const at::Tensor px = preprocess(rgb.narrow(0, s, std::min(batch, N - s)), processor)
                              .to(model->options.device, model->options.dtype);            // [b, 3, S, S]
    embeds.push_back(models::l2_normalize(model->get_image_features(px).to(at::kDouble)).cpu());  // [b, P]
  }
  const at::Tensor e = at::cat(embeds, 0);                         // [N, P]
  const at::Tensor cos = at::mv(e, e.select(0, 0)).contiguous();  // [N]
  return std::vector<double>(cos.data_ptr<double>(), cos.data_ptr<double>() + N);
}

double visual_identity(models::CLIPModel& model, const models::ImageProcessorConfig& processor,
                       const std::vector<imageio::ImageRgba8>& frames) {
  const std::vector<double> cos = visual_identity_per_frame(model, processor, frames);
  double sum = 0;
  for (double c : cos) sum += c;
  return sum / static_cast<double>(cos.size());
}

at::Tensor xclip_pixel_values(const std::vector<imageio::ImageRgba8>& frames, int64_t model_frames,
                              const models::ImageProcessorConfig& c) {
  ANICLIPART_CHECK(!frames.empty(), "no frames");
  const std::vector<int64_t> idx = guidance::xclip_frame_indices(static_cast<int64_t>(frames.size()), model_frames);
  std::vector<imageio::ImageRgba8> picked;
  picked.reserve(idx.size());
  for (int64_t i : idx) picked.push_back(frames[static_cast<size_t>(i)]);
  return preprocess(frames_on_white(picked), c).unsqueeze(0);  // [1, T, 3, S, S]
}

double text_video_alignment(models::XCLIPModel& model, const at::Tensor& input_ids, const at::Tensor& attention_mask,
                            const models::ImageProcessorConfig& processor,
                            const std::vector<imageio::ImageRgba8>& frames, XClipText which) {
  ANICLIPART_CHECK(!model.is_empty(), "no X-CLIP model");
  ANICLIPART_CHECK(input_ids.defined() && input_ids.dim() == 2 && input_ids.size(0) == 1,
                   "input_ids must have shape [1, L]");
  ANICLIPART_CHECK(!attention_mask.defined() || attention_mask.sizes() == input_ids.sizes(),
                   "attention_mask must have the shape of input_ids ", input_ids.sizes());
  at::NoGradGuard no_grad;
  model->eval();
  const at::Device dev = model->options.device;
  const at::Tensor px =
      xclip_pixel_values(frames, model->config.vision.num_frames, processor).to(dev, model->options.dtype);
  const at::Tensor ids = input_ids.to(dev, at::kLong);
  const at::Tensor mask = attention_mask.defined() ? attention_mask.to(dev, at::kLong) : at::Tensor();
  if (which == XClipText::Plain)
    return cosine(model->get_video_features(px).select(0, 0), model->get_text_features(ids, mask).select(0, 0));
  const models::XCLIPOutput out = model->forward(px, ids, mask);
  return cosine(out.video_embeds.select(0, 0), out.text_embeds.select(0, 0).select(0, 0));
}

double text_video_alignment(models::XCLIPModel& model, const models::CLIPTokenizer& tokenizer,
                            const models::ImageProcessorConfig& processor,
                            const std::vector<imageio::ImageRgba8>& frames, const std::string& prompt,
                            XClipText which) {
  const models::TokenBatch ids = tokenizer.encode_batch({prompt}, 0, /*pad_to_longest=*/true);
  return text_video_alignment(model, ids.input_ids, ids.attention_mask, processor, frames, which);
}

ClipScorer load_clip_scorer(const std::string& spec, const models::ModelOptions& o) {
  ClipScorer s;
  s.dir = resolve_scorer_dir(spec,
                             {"config.json", "model.safetensors|model.safetensors.index.json",
                              "preprocessor_config.json"},
                             "CLIP ViT-B/32 model", "openai/clip-vit-base-patch32");
  s.model = models::load_clip_model(s.dir, o);
  s.processor = models::load_image_processor_config((fs::path(s.dir) / "preprocessor_config.json").string());
  return s;
}

XClipScorer load_xclip_scorer(const std::string& spec, const models::ModelOptions& o) {
  XClipScorer s;
  s.dir = resolve_scorer_dir(spec,
                             {"config.json", "model.safetensors|model.safetensors.index.json",
                              "preprocessor_config.json", "vocab.json", "merges.txt"},
                             "X-CLIP model", "microsoft/xclip-base-patch32");
  s.model = models::load_xclip_model(s.dir, o);
  s.tokenizer = models::CLIPTokenizer::load(s.dir);
  s.processor = models::load_image_processor_config((fs::path(s.dir) / "preprocessor_config.json").string());
  return s;
}

}  // namespace aniclipart::eval
