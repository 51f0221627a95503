// `aniclipart eval anim.json… --prompt --clip --xclip`: CLIP visual identity, X-CLIP alignment and the
// vector metrics, per file or over a folder of runs (one table), with the tiny-clip / tiny-xclip fixtures.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "support/cli_runner.h"
#include "sway_animation.h"

namespace fs = std::filesystem;
using aniclipart::test::CliRun;

namespace {

CliRun run(const std::string& args) { return aniclipart::test::run_cli(ANICLIPART_CLI, args); }

std::string models() {
  return " --clip " + aniclipart::test::shared_path("fixtures/tiny-clip") + " --xclip " +
         aniclipart::test::shared_path("fixtures/tiny-xclip");
}

fs::path make_animation(const fs::path& d, const std::string& name, double amplitude) {
  return aniclipart::test::make_sway_animation(d, name, amplitude);
}

nlohmann::json eval_json(const std::string& args) {
  const CliRun r = run("eval " + args + " --json");
  EXPECT_EQ(r.code, 0) << r.err;
  return r.code == 0 ? nlohmann::json::parse(r.out) : nlohmann::json();
}

TEST(eval_cli, reports_clip_xclip_and_the_vector_metrics) {
  const fs::path d = aniclipart::test::scratch_dir("eval_cli");
  const fs::path anim = make_animation(d, "sway", 0.05);
  const nlohmann::json j = eval_json(anim.string() + " --prompt \"a woman dancing\"" + models() + " --size 64");
  ASSERT_TRUE(j.is_object()) << j.dump();
  const double id = j["clip_identity"], al = j["xclip_alignment"];
  EXPECT_GT(id, 0.0);
  EXPECT_LT(id, 1.0 - 1e-7);  // the frames move, so they are not all the first frame
  EXPECT_GE(al, -1.0);
  EXPECT_LE(al, 1.0);
  EXPECT_EQ(j["prompt"], "a woman dancing");
  EXPECT_EQ(j["frames"], 6);
  // The vector metrics are those of `eval motion` (up to the ARAP solve's floating-point reduction order).
  const nlohmann::json m = eval_json("motion " + anim.string());
  for (const char* key : {"motion_vibrancy", "temporal_consistency", "geometric_deviation"})
    EXPECT_NEAR(j[key].get<double>(), m[key].get<double>(), 1e-9 * (1 + std::abs(m[key].get<double>()))) << key;
  // Another prompt changes only the alignment.
  const nlohmann::json k = eval_json(anim.string() + " --prompt \"a cat sleeping\"" + models() + " --size 64");
  EXPECT_NEAR(k["clip_identity"].get<double>(), id, 1e-9);
  EXPECT_GT(std::abs(k["xclip_alignment"].get<double>() - al), 1e-6);
}

TEST(eval_cli, a_still_animation_has_identity_one) {
  const fs::path d = aniclipart::test::scratch_dir("eval_cli");
  const fs::path anim = make_animation(d, "still", 0.0);
  const nlohmann::json j = eval_json(anim.string() + " --clip " + aniclipart::test::shared_path("fixtures/tiny-clip") +
                                     " --size 48");
  EXPECT_NEAR(j["clip_identity"].get<double>(), 1.0, 1e-6);
  EXPECT_TRUE(j["xclip_alignment"].is_null());  // no --xclip
  EXPECT_NEAR(j["motion_vibrancy"].get<double>(), 0.0, 1e-9);
}

TEST(eval_cli, a_folder_of_runs_gives_one_table) {
  const fs::path d = aniclipart::test::scratch_dir("eval_cli");
  make_animation(d, "run_a", 0.05);
  make_animation(d, "run_b", 0.0);
  const nlohmann::json rows = eval_json(d.string() + " --prompt \"a woman dancing\"" + models() + " --size 48");
  ASSERT_TRUE(rows.is_array());
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_NE(rows[0]["file"].get<std::string>().find("run_a"), std::string::npos);
  EXPECT_NE(rows[1]["file"].get<std::string>().find("run_b"), std::string::npos);
  EXPECT_LT(rows[0]["clip_identity"].get<double>(), rows[1]["clip_identity"].get<double>());
  const CliRun r = run("eval " + d.string() + " --prompt \"a woman dancing\"" + models() + " --size 48");
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* col : {"CLIP identity", "X-CLIP align.", "vibrancy", "temporal cons.", "geom. dev."})
    EXPECT_NE(r.out.find(col), std::string::npos) << col << "\n" << r.out;
  EXPECT_NE(r.out.find("run_a"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("run_b"), std::string::npos) << r.out;
  // `eval motion` over the same folder still works (one row each, no model).
  const nlohmann::json m = eval_json("motion " + d.string());
  ASSERT_EQ(m.size(), 2u);
  EXPECT_NEAR(m[0]["motion_vibrancy"].get<double>(), rows[0]["motion_vibrancy"].get<double>(), 1e-9);
}

TEST(eval_cli, the_prompt_comes_from_the_animation_settings) {
  const fs::path d = aniclipart::test::scratch_dir("eval_cli");
  const fs::path anim = make_animation(d, "sway", 0.05);
  // pose --anim records no prompt: X-CLIP without --prompt is an error naming the file.
  CliRun r = run("eval " + anim.string() + models() + " --size 48");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("prompt"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("anim.json"), std::string::npos) << r.err;
  nlohmann::json a = nlohmann::json::parse(aniclipart::test::slurp(anim));
  a["settings"]["prompt"] = "a woman dancing";
  std::ofstream(d / "sway" / "anim.json") << a.dump(2);
  const nlohmann::json from_settings = eval_json(anim.string() + models() + " --size 48");
  const nlohmann::json given = eval_json(anim.string() + " --prompt \"a woman dancing\"" + models() + " --size 48");
  EXPECT_EQ(from_settings["prompt"], "a woman dancing");
  EXPECT_NEAR(from_settings["xclip_alignment"].get<double>(), given["xclip_alignment"].get<double>(), 1e-9);
}

TEST(eval_cli, bad_model_folders_and_usage_are_clear) {
  const fs::path d = aniclipart::test::scratch_dir("eval_cli");
  const fs::path anim = make_animation(d, "sway", 0.05);
  CliRun r = run("eval " + anim.string() + " --clip " + (d / "no_model").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("no_model"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("openai/clip-vit-base-patch32"), std::string::npos) << r.err;
  fs::create_directories(d / "empty");
  r = run("eval " + anim.string() + " --prompt x --xclip " + (d / "empty").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("model.safetensors"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("microsoft/xclip-base-patch32"), std::string::npos) << r.err;
  r = run("eval");
  EXPECT_EQ(r.code, 1) << r.err;
  r = run("eval " + anim.string() + " --xclip-text fancy");
  EXPECT_EQ(r.code, 1) << r.err;
}

}  // namespace
