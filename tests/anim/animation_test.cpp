#include <gtest/gtest.h>

#include <ATen/ATen.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "aniclipart/anim/animation.h"
#include "aniclipart/anim/animation_tensors.h"
#include "aniclipart/anim/deformer.h"
#include "aniclipart/core/error.h"
#include "anim_test_support.h"

namespace aniclipart::anim {
namespace {

Animation bezier_animation() {
  const RiggedClipart& r = testing::dancer();
  Animation a;
  a.width = r.rig.width, a.height = r.rig.height;
  a.frames = 8, a.fps = 12, a.loop_count = 1;
  const at::Tensor kp = rest_keypoints(r.rig);
  a.trajectory = trajectory_from_tensor(at::stack({kp, kp + 1.5, kp + at::tensor({3.0, -2.0}, at::kDouble), kp + 4.25}, 1));
  a.rig_json = r.rig_json;
  a.settings_json = R"({"prompt": "a dancer", "steps": 3})";
  return a;
}

std::string expect_input_error(const std::string& text) {
  try {
    animation_from_json(text, "bad.json");
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::BadInput);
    EXPECT_NE(std::string(e.what()).find("bad.json"), std::string::npos) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "no error";
  return "";
}

TEST(AnimationJson, RoundTripsEveryField) {
  Animation a = bezier_animation();
  a.background = svg::Rgba{1, 0, 0, 1};
  a.deformation = DeformMethod::Lbs;
  a.handle_weight = 1234.5;
  a.pin_start = false;
  const std::string text = animation_to_json(a);
  const nlohmann::json j = nlohmann::json::parse(text);
  EXPECT_TRUE(j.contains("trajectories"));
  EXPECT_EQ(j["trajectories"]["kind"], "bezier");
  EXPECT_EQ(j["trajectories"]["order"], 3);
  const Animation b = animation_from_json(text, "a.json");
  EXPECT_EQ(b.width, a.width);
  EXPECT_EQ(b.frames, 8);
  EXPECT_EQ(b.fps, 12);
  EXPECT_EQ(b.loop_count, 1);
  ASSERT_TRUE(b.background.has_value());
  EXPECT_EQ(b.background->r, 1.f);
  EXPECT_EQ(b.background->g, 0.f);
  EXPECT_EQ(b.deformation, DeformMethod::Lbs);
  EXPECT_EQ(b.handle_weight, 1234.5);
  EXPECT_FALSE(b.pin_start);
  EXPECT_EQ(b.trajectory.values, a.trajectory.values);  // JSON keeps doubles exactly (shortest round-trip)
  EXPECT_EQ(nlohmann::json::parse(b.settings_json)["prompt"], "a dancer");
  EXPECT_EQ(animation_to_json(b), text);
}

TEST(AnimationJson, TransparentBackgroundAndOtherKinds) {
  Animation a = bezier_animation();
  a.background.reset();
  a.kind = TrajectoryKind::Frames;
  const at::Tensor kp = rest_keypoints(testing::dancer().rig);
  a.trajectory = trajectory_from_tensor(kp.unsqueeze(0).repeat({a.frames, 1, 1}));
  const Animation b = animation_from_json(animation_to_json(a), "a.json");
  EXPECT_FALSE(b.background.has_value());
  EXPECT_EQ(b.kind, TrajectoryKind::Frames);
  EXPECT_EQ(b.trajectory.values, a.trajectory.values);
  EXPECT_EQ(b.trajectory.shape, a.trajectory.shape);
}

TEST(AnimationJson, WriteIsAtomicAndReadable) {
  const auto dir = std::filesystem::temp_directory_path() / "aniclipart_anim_write_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "anim.json").string();
  write_animation(path, bezier_animation());
  const Animation b = read_animation(path);
  EXPECT_EQ(b.frames, 8);
  Animation bad = bezier_animation();
  bad.trajectory = trajectory_from_tensor(trajectory_tensor(bad.trajectory).narrow(0, 0, 2));  // fewer curves than keypoints
  std::filesystem::remove(path);
  EXPECT_THROW(write_animation(path, bad), Error);
  EXPECT_FALSE(std::filesystem::exists(path));
  std::filesystem::remove_all(dir);
}

TEST(AnimationJson, MalformedFilesNameTheProblem) {
  const Animation a = bezier_animation();
  nlohmann::json good = nlohmann::json::parse(animation_to_json(a));
  EXPECT_NE(expect_input_error("{not json").find("not valid JSON"), std::string::npos);
  EXPECT_NE(expect_input_error(R"({"format": "other"})").find("not an animation file"), std::string::npos);
  auto mutate = [&](auto&& f) {
    nlohmann::json j = good;
    f(j);
    return expect_input_error(j.dump());
  };
  EXPECT_NE(mutate([](nlohmann::json& j) { j["version"] = 99; }).find("version"), std::string::npos);
  EXPECT_NE(mutate([](nlohmann::json& j) { j.erase("fps"); }).find("fps"), std::string::npos);
  EXPECT_NE(mutate([](nlohmann::json& j) { j["fps"] = -1; }).find("fps"), std::string::npos);
  // A frame count that playback could not hold is refused up front (not an allocation failure).
  EXPECT_NE(mutate([](nlohmann::json& j) { j["frames"] = 1000000000; }).find("frames must be between 1 and 10000"),
            std::string::npos);
  EXPECT_NE(mutate([](nlohmann::json& j) { j["background"] = "nocolour"; }).find("background"), std::string::npos);
  EXPECT_NE(mutate([](nlohmann::json& j) { j["deformation"]["method"] = "rigid"; }).find("deformation"), std::string::npos);
  EXPECT_NE(mutate([](nlohmann::json& j) { j["trajectories"]["kind"] = "spline"; }).find("kind"), std::string::npos);
  EXPECT_NE(mutate([](nlohmann::json& j) { j["trajectories"]["control_points"][0][1] = {1}; }).find("rectangular"),
            std::string::npos);
  EXPECT_NE(mutate([](nlohmann::json& j) { j["trajectories"]["control_points"].erase(0); }).find("shape"),
            std::string::npos);
  EXPECT_NE(mutate([](nlohmann::json& j) { j["loop_count"] = 9; }).find("loop_count"), std::string::npos);
  EXPECT_NE(mutate([](nlohmann::json& j) { j["deformation"]["method"] = "none"; }).find("points"), std::string::npos);
  EXPECT_NE(mutate([](nlohmann::json& j) { j["rig"] = "x"; }).find("rig"), std::string::npos);
}

}  // namespace
}  // namespace aniclipart::anim
