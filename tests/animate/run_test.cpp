// End to end with the tiny text-to-video fixture on the CPU: a few frames and steps; the loss is
// finite, gradients reach the trajectory parameters, the run folder is complete, --stop-after and
// Ctrl-C leave resumable checkpoints that continue to the identical anim.json, and a missing or
// incomplete model gives one clear error.
#include "aniclipart/animate/run.h"

#include <ATen/ATen.h>
#include <gtest/gtest.h>

#include <array>
#include <csignal>
#include <filesystem>

#include "aniclipart/anim/animation.h"
#include "aniclipart/core/atomic_file.h"
#include "aniclipart/core/error.h"
#include "aniclipart/imageio/png.h"
#include "aniclipart/raster/render.h"
#include "aniclipart/rig/rig_json.h"
#include "aniclipart/svg/read_svg.h"
#include "animate/animate_fixtures.h"

namespace fs = std::filesystem;
using namespace aniclipart;
using namespace aniclipart::animate;

namespace {

std::string tiny_model() { return aniclipart::test::shared_path("fixtures/tiny-t2v"); }

std::string scratch(const std::string& name) {
  const auto d = fs::path(aniclipart::test::temp_dir()) / ("animate_run_" + name);
  fs::remove_all(d);
  return d.string();
}

AnimateOptions e2e_options() {
  AnimateOptions o;
  o.input = aniclipart::animate::test::dog_svg();
  o.prompt = "a dog wagging its tail";
  o.model = tiny_model();
  o.rig.keypoints = aniclipart::animate::test::dog_keypoints();
  o.rig.skeleton = aniclipart::animate::test::dog_skeleton();
  o.rig.max_area = 120;
  o.frames = 4;
  o.loop_count = 1;
  o.render_size = 64;  // the tiny UNet needs 64-px multiples (latents 8 × 8)
  o.steps = 3;
  o.inter_dim = 16;
  o.checkpoint_every = 1;
  o.preview_every = 2;
  o.formats = {"gif", "svg"};
  return o;
}

RunControl quiet() {
  RunControl c;
  c.progress = false;
  return c;
}

}  // namespace

TEST(start_run, tinyModelEndToEndAndResume) {
  const AnimateOptions o = e2e_options();
  // Uninterrupted run, watching every step's loss and gradients.
  const std::string full = scratch("full");
  RunControl c = quiet();
  int steps_seen = 0;
  c.on_step = [&](const StepReport& r, const AnimationOptimizer& opt) {
    ++steps_seen;
    EXPECT_TRUE(std::isfinite(r.loss)) << "step " << r.step;
    EXPECT_GT(r.guidance, 0) << "step " << r.step;
    EXPECT_GE(r.t, 50);
    EXPECT_LE(r.t, 948);
    EXPECT_GT(r.grad_norm, 0);
    EXPECT_GT(r.param_grad_norm, 0) << "no gradient reached the trajectory parameters";
    for (const auto& p : opt.parameters()) {
      ASSERT_TRUE(p.grad().defined());
      EXPECT_TRUE(p.grad().isfinite().all().item<bool>());
    }
  };
  const RunResult r = start_run(o, full, c);
  EXPECT_TRUE(r.complete);
  EXPECT_EQ(r.steps_done, 3);
  EXPECT_EQ(steps_seen, 3);
  for (const char* f : {"config.json", "rig.json", "checkpoint.safetensors", "checkpoint.json", "anim.json",
                        "animation.gif", "animation.svg", "previews/step_0002.gif"})
    EXPECT_TRUE(fs::is_regular_file(fs::path(full) / f)) << f;
  const std::string final_anim = core::read_file((fs::path(full) / "anim.json").string());
  const anim::Animation a = anim::read_animation((fs::path(full) / "anim.json").string());
  EXPECT_EQ(a.kind, anim::TrajectoryKind::Bezier);
  EXPECT_EQ(a.trajectory.shape, (std::array<int64_t, 3>{9, 4, 2}));
  EXPECT_EQ(a.frames, 4);

  // --stop-after 1, then resume with no other argument.
  const std::string split = scratch("split");
  RunControl stop = quiet();
  stop.stop_after = 1;
  const RunResult r1 = start_run(o, split, stop);
  EXPECT_FALSE(r1.complete);
  EXPECT_EQ(r1.steps_done, 1);
  EXPECT_FALSE(fs::exists(fs::path(split) / "animation.gif"));
  EXPECT_THROW(start_run(o, split, quiet()), Error);  // a run folder is continued with resume, not restarted
  const RunResult r2 = resume_run(split, quiet());
  EXPECT_TRUE(r2.complete);
  EXPECT_EQ(core::read_file((fs::path(split) / "anim.json").string()), final_anim);

  // Ctrl-C after step 2: a checkpoint, a clean return, and the same result on resume.
  const std::string intr = scratch("interrupt");
  RunControl ctrl_c = quiet();
  ctrl_c.on_step = [](const StepReport& s, const AnimationOptimizer&) {
    if (s.step == 1) std::raise(SIGINT);
  };
  const RunResult r3 = start_run(o, intr, ctrl_c);
  EXPECT_TRUE(r3.interrupted);
  EXPECT_EQ(r3.steps_done, 2);
  EXPECT_TRUE(resume_run(intr, quiet()).complete);
  EXPECT_EQ(core::read_file((fs::path(intr) / "anim.json").string()), final_anim);
}

TEST(require_t2v_model, missingModelGivesOneClearError) {
  try {
    require_t2v_model(scratch("no_such_model"));
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.exit_code(), 2);
    const std::string m = e.what();
    EXPECT_NE(m.find("ali-vilab/text-to-video-ms-1.7b"), std::string::npos) << m;
    EXPECT_NE(m.find("CC-BY-NC-4.0"), std::string::npos) << m;
    EXPECT_NE(m.find("ANICLIPART_MODEL"), std::string::npos) << m;
    EXPECT_NE(m.find("Hugging Face cache"), std::string::npos) << m;
    EXPECT_NE(m.find("no_such_model"), std::string::npos) << m;
  }
}

TEST(require_t2v_model, incompleteModelListsTheMissingFiles) {
  const fs::path d = scratch("incomplete");
  fs::copy(tiny_model(), d, fs::copy_options::recursive);
  fs::remove(d / "unet" / "diffusion_pytorch_model.safetensors");
  fs::remove(d / "unet" / "diffusion_pytorch_model.fp16.safetensors");
  fs::remove_all(d / "tokenizer");
  try {
    require_t2v_model(d.string());
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.exit_code(), 2);
    const std::string m = e.what();
    EXPECT_NE(m.find("unet/diffusion_pytorch_model.safetensors"), std::string::npos) << m;
    EXPECT_NE(m.find("tokenizer/vocab.json"), std::string::npos) << m;
    EXPECT_EQ(m.find("vae/config.json"), std::string::npos) << m;
    EXPECT_NE(m.find("huggingface-cli download"), std::string::npos) << m;
  }
  EXPECT_EQ(require_t2v_model(tiny_model()), tiny_model());
}

TEST(resume_run, folderWithoutARunIsBadInput) {
  try {
    resume_run(scratch("empty_resume"), quiet());
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.exit_code(), 2);
  }
}

TEST(start_run, xclipLossAblationReachesTheParameters) {
  AnimateOptions o = e2e_options();
  o.loss = LossKind::XCLIP;
  o.xclip_model = aniclipart::test::shared_path("fixtures/tiny-xclip");
  o.steps = 1;
  o.preview_every = 0;
  o.formats = {"gif"};
  RunControl c = quiet();
  double grad = 0, loss = -1;
  c.on_step = [&](const StepReport& r, const AnimationOptimizer&) {
    grad = r.param_grad_norm;
    loss = r.guidance;
  };
  const RunResult r = start_run(o, scratch("xclip"), c);
  EXPECT_TRUE(r.complete);
  EXPECT_GT(grad, 0);
  EXPECT_TRUE(loss >= 0 && loss <= 2) << loss;  // 1 − cos
}

TEST(start_run, bitmapClipartAnimatesByTextureWarp) {
  // The dog rendered to a PNG, rigged from its alpha (automatic keypoints), animated with the tiny
  // model; vector formats are skipped (a bitmap has no paths), raster ones written.
  const std::string dir = scratch("bitmap");
  fs::create_directories(dir);
  const svg::Scene s = svg::read_svg_file(aniclipart::animate::test::dog_svg());
  const at::Tensor rgba = raster::to_straight_rgba8(raster::render_scene(s, raster::fit_options(s, 128, 128))).contiguous();
  imageio::ImageRgba8 img;
  img.width = static_cast<int>(rgba.size(1)), img.height = static_cast<int>(rgba.size(0));
  img.pixels.assign(rgba.data_ptr<uint8_t>(), rgba.data_ptr<uint8_t>() + rgba.numel());
  const std::string png = (fs::path(dir) / "dog.png").string();
  imageio::write_png(png, img);
  AnimateOptions o = e2e_options();
  o.input = png;
  o.rig.keypoints.clear();
  o.rig.skeleton.clear();
  o.steps = 2;
  o.preview_every = 0;
  const std::string out = (fs::path(dir) / "run").string();
  RunControl c = quiet();
  double grad = 0;
  c.on_step = [&](const StepReport& r, const AnimationOptimizer&) {
    EXPECT_TRUE(std::isfinite(r.loss));
    grad += r.param_grad_norm;
  };
  const RunResult r = start_run(o, out, c);
  EXPECT_TRUE(r.complete);
  EXPECT_GT(grad, 0) << "no gradient reached the trajectory parameters through the texture warp";
  EXPECT_TRUE(fs::is_regular_file(fs::path(out) / "anim.json"));
  EXPECT_TRUE(fs::is_regular_file(fs::path(out) / "animation.gif"));
  EXPECT_FALSE(fs::exists(fs::path(out) / "animation.svg"));
  const anim::Animation a = anim::read_animation((fs::path(out) / "anim.json").string());
  EXPECT_TRUE(rig::is_bitmap_rig(rig::rig_from_json(a.rig_json)));
}
