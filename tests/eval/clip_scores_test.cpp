// CLIP visual identity and X-CLIP text–video alignment on the tiny fixtures (tiny-clip, tiny-xclip and
// their parity files, made with transformers' CLIPImageProcessor / VideoMAEImageProcessor).
#include "aniclipart/eval/clip_scores.h"

#include <ATen/ATen.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "aniclipart/core/error.h"
#include "aniclipart/guidance/xclip_loss.h"
#include "aniclipart/models/io/safetensors.h"
#include "test_paths.h"

namespace aniclipart::eval {
namespace {

namespace fs = std::filesystem;

// An opaque RGBA8 frame from an [H, W, 3] uint8 tensor.
imageio::ImageRgba8 to_frame(const at::Tensor& rgb) {
  const at::Tensor c = rgb.contiguous();
  imageio::ImageRgba8 im;
  im.height = static_cast<int>(c.size(0));
  im.width = static_cast<int>(c.size(1));
  im.pixels.resize(static_cast<size_t>(im.width) * im.height * 4);
  const uint8_t* s = c.data_ptr<uint8_t>();
  for (size_t p = 0; p < static_cast<size_t>(im.width) * im.height; ++p) {
    for (int k = 0; k < 3; ++k) im.pixels[p * 4 + k] = s[p * 3 + k];
    im.pixels[p * 4 + 3] = 255;
  }
  return im;
}

ClipScorer& clip() {
  static ClipScorer s = load_clip_scorer(test::shared_path("fixtures/tiny-clip"));
  return s;
}
XClipScorer& xclip() {
  static XClipScorer s = load_xclip_scorer(test::shared_path("fixtures/tiny-xclip"));
  return s;
}

models::SafetensorsFile parity(const std::string& name) {
  return models::SafetensorsFile::open(test::shared_path("fixtures/parity/" + name));
}

double cos_rows(const at::Tensor& a, const at::Tensor& b) {
  const at::Tensor x = a.to(at::kDouble), y = b.to(at::kDouble);
  return ((x * y).sum() / (x.norm() * y.norm())).item<double>();
}

std::string error_of(const std::function<void()>& f, ErrorKind* kind = nullptr) {
  try {
    f();
  } catch (const Error& e) {
    if (kind) *kind = e.kind();
    return e.what();
  }
  return "";
}

TEST(frames_on_white, composites_straight_alpha_on_white) {
  imageio::ImageRgba8 im;
  im.width = 3;
  im.height = 1;
  im.pixels = {10, 20, 30, 255, /**/ 10, 20, 30, 0, /**/ 0, 100, 200, 128};
  const at::Tensor t = frames_on_white({im});
  ASSERT_EQ(t.sizes(), (at::IntArrayRef{1, 1, 3, 3}));
  const uint8_t* p = t.data_ptr<uint8_t>();
  EXPECT_EQ(std::vector<int>(p, p + 9), (std::vector<int>{10, 20, 30, 255, 255, 255, 127, 177, 227}));
}

TEST(frames_on_white, rejects_frames_of_different_sizes) {
  imageio::ImageRgba8 a, b;
  a.width = a.height = 2;
  a.pixels.assign(16, 0);
  b.width = 3;
  b.height = 2;
  b.pixels.assign(24, 0);
  EXPECT_THROW(frames_on_white({a, b}), Error);
  EXPECT_THROW(frames_on_white({}), Error);
}

TEST(clip_pixel_values, close_to_the_reference_processor) {
  auto f = parity("clip.safetensors");
  const at::Tensor raw = f.tensor("raw_images_uint8");  // [2, 40, 48, 3]
  const at::Tensor px = clip_pixel_values({to_frame(raw[0]), to_frame(raw[1])}, clip().processor);
  ASSERT_EQ(px.sizes(), f.tensor("pixel_values").sizes());
  const double e = (px.to(at::kDouble) - f.tensor("pixel_values").to(at::kDouble)).abs().max().item<double>();
  std::printf("CLIP pixel_values max-abs vs CLIPImageProcessor: %.4g\n", e);
  EXPECT_LT(e, 0.05);
}

TEST(visual_identity, identical_frames_give_one) {
  auto f = parity("clip.safetensors");
  const imageio::ImageRgba8 a = to_frame(f.tensor("raw_images_uint8")[0]);
  ClipScorer& s = clip();
  EXPECT_NEAR(visual_identity(s.model, s.processor, {a, a, a, a}), 1.0, 1e-6);
  EXPECT_NEAR(visual_identity(s.model, s.processor, {a}), 1.0, 1e-6);
}

TEST(visual_identity, a_different_frame_lowers_it_and_equals_the_embedding_cosines) {
  auto f = parity("clip.safetensors");
  const at::Tensor raw = f.tensor("raw_images_uint8");
  const imageio::ImageRgba8 a = to_frame(raw[0]), b = to_frame(raw[1]);
  ClipScorer& s = clip();
  const std::vector<imageio::ImageRgba8> frames{a, a, b};
  const std::vector<double> per = visual_identity_per_frame(s.model, s.processor, frames);
  ASSERT_EQ(per.size(), 3u);
  const double vi = visual_identity(s.model, s.processor, frames);
  EXPECT_LT(vi, 1.0 - 1e-4);
  EXPECT_NEAR(vi, (per[0] + per[1] + per[2]) / 3.0, 1e-12);
  EXPECT_NEAR(per[0], 1.0, 1e-6);
  EXPECT_NEAR(per[1], 1.0, 1e-6);

  at::NoGradGuard g;
  // Same preprocessing, model outputs by hand: exact up to float32.
  const at::Tensor feats = s.model->get_image_features(clip_pixel_values({a, b}, s.processor));  // [2, P]
  EXPECT_NEAR(per[2], cos_rows(feats[0], feats[1]), 1e-6);
  // The reference processor's pixel_values through models::CLIPModel, and the reference's own embeddings:
  // equal up to our preprocessing (PIL's integer resampler is not bit-exact).
  const at::Tensor ref = s.model->get_image_features(f.tensor("pixel_values"));
  const double want = cos_rows(ref[0], ref[1]);
  const double want_ref = cos_rows(f.tensor("image_embeds")[0], f.tensor("image_embeds")[1]);
  std::printf("cos(frame0, frame1): scorer %.6f, model on reference pixel_values %.6f, reference embeds %.6f\n",
              per[2], want, want_ref);
  EXPECT_NEAR(want, want_ref, 1e-5);
  EXPECT_NEAR(per[2], want, 5e-3);
}

TEST(xclip_pixel_values, samples_frames_uniformly) {
  auto f = parity("xclip.safetensors");
  const at::Tensor raw = f.tensor("raw_videos_uint8")[0];  // [4, 36, 44, 3]
  std::vector<imageio::ImageRgba8> frames;
  for (int i = 0; i < 7; ++i) frames.push_back(to_frame(raw[i % 4]));
  const auto& s = xclip();
  const at::Tensor px = xclip_pixel_values(frames, 4, s.processor);  // indices 0, 2, 4, 6
  ASSERT_EQ(px.sizes(), (at::IntArrayRef{1, 4, 3, 32, 32}));
  EXPECT_EQ(guidance::xclip_frame_indices(7, 4), (std::vector<int64_t>{0, 2, 4, 6}));
  const at::Tensor want = clip_pixel_values({frames[0], frames[2], frames[4], frames[6]}, s.processor);
  EXPECT_TRUE(at::equal(px[0], want));
  // Four frames of a 4-frame model are the video itself: close to VideoMAEImageProcessor's pixel values.
  const at::Tensor ref = f.tensor("pixel_values")[0];  // [4, 3, 32, 32]
  const at::Tensor own = xclip_pixel_values({frames[0], frames[1], frames[2], frames[3]}, 4, s.processor)[0];
  const double e = (own.to(at::kDouble) - ref.to(at::kDouble)).abs().max().item<double>();
  std::printf("X-CLIP pixel_values max-abs vs VideoMAEImageProcessor: %.4g\n", e);
  EXPECT_LT(e, 0.05);
}

TEST(text_video_alignment, equals_the_xclip_cosine_by_hand) {
  auto f = parity("xclip.safetensors");
  const at::Tensor raw = f.tensor("raw_videos_uint8");  // [2, 4, 36, 44, 3]
  XClipScorer& s = xclip();
  ASSERT_EQ(s.model->config.vision.num_frames, 4);
  const std::string prompt = "a panda playing guitar on a beach";  // the fixture's prompt 2
  for (int v = 0; v < 2; ++v) {
    std::vector<imageio::ImageRgba8> frames;
    for (int i = 0; i < 4; ++i) frames.push_back(to_frame(raw[v][i]));
    const double a = text_video_alignment(s.model, s.tokenizer, s.processor, frames, prompt);
    EXPECT_GE(a, -1.0);
    EXPECT_LE(a, 1.0);

    at::NoGradGuard g;
    const models::TokenBatch ids = s.tokenizer.encode_batch({prompt}, 0, true);
    const models::XCLIPOutput o = s.model->forward(xclip_pixel_values(frames, 4, s.processor), ids.input_ids);
    const at::Tensor ve = o.video_embeds[0], te = o.text_embeds[0][0];
    const double by_hand = (ve.to(at::kDouble) * te.to(at::kDouble)).sum().item<double>();
    EXPECT_NEAR(a, by_hand, 1e-6);
    EXPECT_NEAR(a, o.logits_per_video[0][0].item<double>() / s.model->logit_scale.exp().item<double>(), 1e-5);
    // Against the reference (VideoMAEImageProcessor pixel values, transformers' cosine_similarity).
    const double ref = f.tensor("cosine_similarity")[v][2].item<double>();
    std::printf("video %d: alignment %.6f, reference %.6f\n", v, a, ref);
    EXPECT_NEAR(a, ref, 5e-3);
  }
}

TEST(text_video_alignment, depends_on_the_prompt) {
  auto f = parity("xclip.safetensors");
  const at::Tensor raw = f.tensor("raw_videos_uint8");
  XClipScorer& s = xclip();
  std::vector<imageio::ImageRgba8> frames;
  for (int i = 0; i < 4; ++i) frames.push_back(to_frame(raw[0][i]));
  const double a = text_video_alignment(s.model, s.tokenizer, s.processor, frames, "playing sports");
  const double b = text_video_alignment(s.model, s.tokenizer, s.processor, frames, "eating spaghetti");
  EXPECT_NEAR(a, f.tensor("cosine_similarity")[0][0].item<double>(), 5e-3);
  EXPECT_NEAR(b, f.tensor("cosine_similarity")[0][1].item<double>(), 5e-3);
  EXPECT_GT(std::abs(a - b), 1e-4);
}

TEST(text_video_alignment, plain_form_equals_the_feature_cosine) {
  auto f = parity("xclip.safetensors");
  const at::Tensor raw = f.tensor("raw_videos_uint8");
  XClipScorer& s = xclip();
  std::vector<imageio::ImageRgba8> frames;
  for (int i = 0; i < 4; ++i) frames.push_back(to_frame(raw[1][i]));
  const std::string prompt = "eating spaghetti";  // the fixture's prompt 1
  const double a = text_video_alignment(s.model, s.tokenizer, s.processor, frames, prompt, XClipText::Plain);
  at::NoGradGuard g;
  const models::TokenBatch ids = s.tokenizer.encode_batch({prompt}, 0, true);
  const double by_hand = cos_rows(s.model->get_video_features(xclip_pixel_values(frames, 4, s.processor))[0],
                                  s.model->get_text_features(ids.input_ids)[0]);
  EXPECT_NEAR(a, by_hand, 1e-6);
  const double ref = cos_rows(f.tensor("video_features")[1], f.tensor("text_features")[1]);
  std::printf("plain alignment %.6f, reference features cosine %.6f\n", a, ref);
  EXPECT_NEAR(a, ref, 5e-3);
  EXPECT_GT(std::abs(a - text_video_alignment(s.model, s.tokenizer, s.processor, frames, prompt)), 1e-5);
}

TEST(load_clip_scorer, bad_directory_names_missing_files_and_the_hub_repo) {
  const fs::path d = fs::path(test::temp_dir()) / "aniclipart_clip_scores_incomplete";
  fs::remove_all(d);
  fs::create_directories(d);
  fs::copy_file(test::shared_path("fixtures/tiny-clip/config.json"), d / "config.json");
  ErrorKind kind = ErrorKind::Internal;
  std::string msg = error_of([&] { load_clip_scorer(d.string()); }, &kind);
  EXPECT_EQ(kind, ErrorKind::BadInput);
  EXPECT_NE(msg.find(d.string()), std::string::npos) << msg;
  EXPECT_NE(msg.find("model.safetensors"), std::string::npos) << msg;
  EXPECT_NE(msg.find("preprocessor_config.json"), std::string::npos) << msg;
  EXPECT_NE(msg.find("openai/clip-vit-base-patch32"), std::string::npos) << msg;
  EXPECT_EQ(msg.find("config.json,"), std::string::npos) << msg;  // config.json is there

  msg = error_of([&] { load_xclip_scorer(d.string()); }, &kind);
  EXPECT_EQ(kind, ErrorKind::BadInput);
  EXPECT_NE(msg.find("vocab.json"), std::string::npos) << msg;
  EXPECT_NE(msg.find("microsoft/xclip-base-patch32"), std::string::npos) << msg;

  msg = error_of([&] { load_clip_scorer((d / "nowhere").string()); }, &kind);
  EXPECT_EQ(kind, ErrorKind::BadInput);
  EXPECT_NE(msg.find("nowhere"), std::string::npos) << msg;
  EXPECT_NE(msg.find("openai/clip-vit-base-patch32"), std::string::npos) << msg;
  fs::remove_all(d);
}

}  // namespace
}  // namespace aniclipart::eval
