#include "aniclipart/guidance/xclip_loss.h"

#include <ATen/ATen.h>
#include <gtest/gtest.h>

#include <cmath>

#include "aniclipart/core/error.h"
#include "aniclipart/models/text/clip_tokenizer.h"
#include "test_paths.h"

namespace g = aniclipart::guidance;
namespace m = aniclipart::models;

namespace {
std::string tiny_xclip() { return aniclipart::test::shared_path("fixtures/tiny-xclip"); }
}  // namespace

TEST(xclip_frame_indices, uniform_including_first_and_last) {
  EXPECT_EQ(g::xclip_frame_indices(24, 8), (std::vector<int64_t>{0, 3, 7, 10, 13, 16, 20, 23}));
  EXPECT_EQ(g::xclip_frame_indices(4, 4), (std::vector<int64_t>{0, 1, 2, 3}));
  EXPECT_EQ(g::xclip_frame_indices(2, 4), (std::vector<int64_t>{0, 0, 1, 1}));
  EXPECT_EQ(g::xclip_frame_indices(5, 1), (std::vector<int64_t>{0}));
  EXPECT_THROW(g::xclip_frame_indices(0, 8), aniclipart::Error);
}

TEST(xclip_preprocess, close_to_the_reference_image_processor) {
  const m::ImageProcessorConfig c = m::load_image_processor_config(tiny_xclip() + "/preprocessor_config.json");
  at::manual_seed(2);
  const at::Tensor frames = at::rand({3, 36, 44, 3});  // [0, 1]
  const at::Tensor ours = g::xclip_preprocess(frames, c);                           // [3, 3, 32, 32]
  const at::Tensor ref = m::preprocess_images((frames * 255).round(), c);            // 8-bit path
  ASSERT_EQ(ours.sizes(), ref.sizes());
  // The reference rounds to 8 bits twice (input and resize): ≤ 1 level ≈ 1/255/0.224 in normalised units.
  EXPECT_LT((ours - ref).abs().max().item<double>(), 0.03);
}

TEST(XCLIPLoss, equals_one_minus_cosine_of_the_model_embeddings) {
  g::XCLIPLoss l = g::XCLIPLoss::load(tiny_xclip(), "a woman dancing");
  at::manual_seed(4);
  at::Tensor frames = at::rand({6, 40, 40, 3}).requires_grad_(true);
  const at::Tensor loss = l.loss(frames);
  ASSERT_EQ(loss.dim(), 0);
  EXPECT_TRUE(std::isfinite(loss.item<double>()));
  {
    at::NoGradGuard no_grad;
    const at::Tensor px = l.pixel_values(frames);  // [1, 4, 3, 32, 32]: tiny X-CLIP sees 4 frames
    ASSERT_EQ(px.sizes(), (std::vector<int64_t>{1, 4, 3, 32, 32}));
    const m::CLIPTokenizer tok = m::CLIPTokenizer::load(tiny_xclip());
    const m::TokenBatch ids = tok.encode_batch({"a woman dancing"}, 0, true);
    const m::XCLIPOutput out = l.model()->forward(px, ids.input_ids, ids.attention_mask);
    const at::Tensor v = out.video_embeds[0], t = out.text_embeds[0][0];
    const double want = 1.0 - (v * t).sum().item<double>() / (v.norm() * t.norm()).item<double>();
    EXPECT_NEAR(loss.item<double>(), want, 1e-6);
    // The frames X-CLIP saw are 0, 2, 3, 5 of 6.
    const at::Tensor direct = g::xclip_preprocess(frames.index_select(0, at::tensor({0, 2, 3, 5}, at::kLong)),
                                                  m::load_image_processor_config(tiny_xclip() + "/preprocessor_config.json"));
    EXPECT_TRUE(at::allclose(px[0], direct));
  }
  loss.backward();
  ASSERT_TRUE(frames.grad().defined());
  EXPECT_TRUE(at::isfinite(frames.grad()).all().item<bool>());
  EXPECT_GT(frames.grad().abs().sum().item<double>(), 0.0);
  // Unsampled frames (1 and 4) get no gradient; sampled ones do.
  EXPECT_EQ(frames.grad()[1].abs().sum().item<double>(), 0.0);
  EXPECT_GT(frames.grad()[2].abs().sum().item<double>(), 0.0);
}

TEST(XCLIPLoss, missing_files_name_the_folder) {
  try {
    g::XCLIPLoss::load(aniclipart::test::temp_dir() + "/no-such-xclip", "x");
    FAIL() << "expected an error";
  } catch (const aniclipart::Error& e) {
    EXPECT_EQ(e.kind(), aniclipart::ErrorKind::BadInput);
    EXPECT_NE(std::string(e.what()).find("no-such-xclip"), std::string::npos) << e.what();
  }
}
