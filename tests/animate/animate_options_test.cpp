// AnimateOptions: official defaults, validation, JSON round trip, trajectory / loss specs.
#include "aniclipart/animate/animate_options.h"

#include <gtest/gtest.h>

#include "aniclipart/core/error.h"

using namespace aniclipart;
using namespace aniclipart::animate;

TEST(AnimateOptions, officialDefaults) {
  const AnimateOptions o;
  EXPECT_EQ(o.frames, 24);
  EXPECT_EQ(o.fps, 8);
  EXPECT_EQ(o.loop_count, 2);
  EXPECT_EQ(o.steps, 500);
  EXPECT_EQ(o.guidance_scale, 50);
  EXPECT_EQ(o.t_min, 50);
  EXPECT_EQ(o.t_max, 948);
  EXPECT_EQ(o.skeleton_weight, 25);
  EXPECT_EQ(o.inter_dim, 128);
  EXPECT_EQ(o.handle_weight, 3000);
  EXPECT_EQ(o.seed, 1000u);
  EXPECT_DOUBLE_EQ(effective_lr(o), 0.005);
  AnimateOptions d = o;
  d.mlp = false;
  EXPECT_DOUBLE_EQ(effective_lr(d), 0.5);
  EXPECT_EQ(effective_dtype(o), "float32");
  d.device = "cuda";
  EXPECT_EQ(effective_dtype(d), "float16");
}

TEST(options_to_json, roundTrips) {
  AnimateOptions o;
  o.prompt = "a crab waving";
  o.input = "in.svg";
  o.frames = 16;
  o.order = 5;
  o.mlp = false;
  o.deformation = "lbs";
  o.rig.keypoints = "kp.svg";
  o.rig.max_area = 45;
  o.rig.rig_template = "none";
  o.formats = {"gif", "svg"};
  o.seed = 77;
  o.loss = LossKind::ImageSDS;
  o.image_model = "sd15";
  o.image_sds_size = 256;
  o.image_sds_frames = "all";
  const std::string j = options_to_json(o);
  const AnimateOptions b = options_from_json(j, "config.json");
  EXPECT_EQ(options_to_json(b), j);
  EXPECT_EQ(b.order, 5);
  EXPECT_EQ(b.rig.keypoints, "kp.svg");
  EXPECT_EQ(b.rig.rig_template, "none");
  EXPECT_EQ(b.seed, 77u);
  EXPECT_EQ(b.loss, LossKind::ImageSDS);
  EXPECT_EQ(b.image_model, "sd15");
  EXPECT_EQ(b.image_sds_size, 256);
  EXPECT_EQ(b.image_sds_frames, "all");
  EXPECT_THROW(options_from_json("{}", "config.json"), Error);
  EXPECT_THROW(options_from_json("{", "config.json"), Error);
}

TEST(parse_trajectory_spec, bezierOrdersAndPerFrame) {
  AnimateOptions o;
  parse_trajectory_spec("bezier:5", o);
  EXPECT_EQ(o.order, 5);
  EXPECT_EQ(trajectory_spec(o), "bezier:5");
  parse_trajectory_spec("per-frame", o);
  EXPECT_EQ(o.trajectory, TrajectoryMode::PerFrame);
  EXPECT_THROW(parse_trajectory_spec("bezier:0", o), Error);
  EXPECT_THROW(parse_trajectory_spec("spline", o), Error);
  EXPECT_EQ(parse_loss("xclip"), LossKind::XCLIP);
  EXPECT_EQ(parse_loss("image-sds"), LossKind::ImageSDS);
  EXPECT_EQ(loss_name(LossKind::ImageSDS), "image-sds");
  EXPECT_THROW(parse_loss("clip"), Error);
}

TEST(validate_options, rejectsImpossibleSettings) {
  AnimateOptions o;
  o.prompt = "x";
  EXPECT_NO_THROW(validate_options(o));
  auto bad = [&](std::function<void(AnimateOptions&)> f) {
    AnimateOptions b = o;
    f(b);
    EXPECT_THROW(validate_options(b), Error);
  };
  bad([](AnimateOptions& b) { b.prompt.clear(); });
  bad([](AnimateOptions& b) { b.frames = 3; });  // 3 < 2·2 loops
  bad([](AnimateOptions& b) { b.deformation = "mls"; });
  bad([](AnimateOptions& b) { b.device = "tpu"; });
  bad([](AnimateOptions& b) { b.rig.rig_template = "person"; });
  bad([](AnimateOptions& b) { b.t_min = 900, b.t_max = 100; });
  bad([](AnimateOptions& b) { b.formats = {"avi"}; });
  bad([](AnimateOptions& b) { b.loss = LossKind::XCLIP; });  // needs --xclip
  bad([](AnimateOptions& b) { b.image_sds_size = 100; });    // not a multiple of 8
  bad([](AnimateOptions& b) { b.image_sds_size = 32; });
  bad([](AnimateOptions& b) { b.image_sds_frames = "some"; });
}
