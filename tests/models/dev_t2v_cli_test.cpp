// `aniclipart dev keys|forward` for the T2V components (unet, vae, vae_encode, vae_decode, scheduler,
// pipeline): manifests reproduced exactly, fixture parity through files.
#include <ATen/ATen.h>
#include <gtest/gtest.h>

#include <string>

#include "aniclipart/models/io/safetensors.h"
#include "parity_util.h"
#include "support/cli_runner.h"
#include "test_paths.h"

using aniclipart::models::SafetensorsFile;

namespace {

struct CliRun {
  int code = -1;
  std::string out;  // stdout, then stderr
};

CliRun run(const std::string& args) {
  const aniclipart::test::CliRun r = aniclipart::test::run_cli(ANICLIPART_CLI, args);
  return {r.code, r.out + r.err};
}

std::string fx(const std::string& rel) { return aniclipart::test::shared_path("fixtures/" + rel); }

// The running test's output folder (kept across calls within the test).
std::string out_dir() { return aniclipart::test::scratch_dir("dev_t2v_cli", false).string(); }

// The TSV's key and shape columns as "key\tshape\n" lines.
std::string manifest_key_shapes(const std::string& tsv) {
  return aniclipart::test::manifest_key_shape_lines(fx("manifests/" + tsv));
}

// Runs `dev forward` and returns the written file.
SafetensorsFile forward(const std::string& component, const std::string& inputs, const std::string& extra = "",
                        const std::string& model = "tiny-t2v") {
  const std::string out = out_dir() + "/" + component + ".safetensors";
  const CliRun r = run("dev forward --model " + fx(model) + " --component " + component + " --inputs " +
                       fx("parity/" + inputs) + " -o " + out + " " + extra);
  EXPECT_EQ(r.code, 0) << r.out;
  return SafetensorsFile::open(out);
}

}  // namespace

TEST(dev_keys, unet_and_vae_equal_real_manifests) {
  for (const std::string c : {"unet", "vae"}) {
    const CliRun r = run("dev keys --component " + c + " --config " +
                         fx("manifests/real_configs/text-to-video-ms-1.7b/" + c + "/config.json"));
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_EQ(r.out, manifest_key_shapes("t2v_" + c + ".tsv")) << c;  // no missing, unexpected or mis-shaped key
  }
  EXPECT_NE(run("dev keys --component scheduler --config " + fx("tiny-t2v/scheduler/scheduler_config.json")).code, 0);
}

TEST(dev_forward, unet_matches_fixtures) {
  const SafetensorsFile a = forward("unet", "unet_a.safetensors");
  const SafetensorsFile want_a = SafetensorsFile::open(fx("parity/unet_a.safetensors"));
  EXPECT_LT(aniclipart::test::rel_l2(a.tensor("sample"), want_a.tensor("expected")), 1e-5);
  const SafetensorsFile a16 = forward("unet", "unet_a.safetensors", "--variant fp16");
  EXPECT_LT(aniclipart::test::rel_l2(a16.tensor("sample"), want_a.tensor("expected_fp16_weights")), 1e-5);
  const SafetensorsFile b = forward("unet", "unet_b.safetensors");
  EXPECT_LT(aniclipart::test::rel_l2(b.tensor("sample"), SafetensorsFile::open(fx("parity/unet_b.safetensors")).tensor("expected")),
            1e-5);
}

TEST(dev_keys, sd15_unet_and_text_encoder_equal_real_manifests) {
  // The UNet class is picked from the config's _class_name (UNet2DConditionModel here).
  const std::string base = "manifests/real_configs/stable-diffusion-v1-5/";
  const CliRun unet = run("dev keys --component unet --config " + fx(base + "unet/config.json"));
  ASSERT_EQ(unet.code, 0) << unet.out;
  EXPECT_EQ(unet.out, manifest_key_shapes("sd15_unet.tsv"));
  const CliRun te = run("dev keys --component text_encoder --config " + fx(base + "text_encoder/config.json"));
  ASSERT_EQ(te.code, 0) << te.out;
  EXPECT_EQ(te.out, manifest_key_shapes("sd15_text_encoder.tsv"));
}

TEST(dev_forward, sd_unet_matches_fixtures_in_fp32_and_from_fp16_weights) {
  const SafetensorsFile want_a = SafetensorsFile::open(fx("parity/sd_unet_a.safetensors"));
  const SafetensorsFile a = forward("unet", "sd_unet_a.safetensors", "", "tiny-sd");
  EXPECT_LT(aniclipart::test::rel_l2(a.tensor("sample"), want_a.tensor("expected")), 1e-5);
  const SafetensorsFile a16 = forward("unet", "sd_unet_a.safetensors", "--variant fp16", "tiny-sd");
  EXPECT_LT(aniclipart::test::rel_l2(a16.tensor("sample"), want_a.tensor("expected_fp16_weights")), 1e-5);
  const SafetensorsFile b = forward("unet", "sd_unet_b.safetensors", "", "tiny-sd");
  EXPECT_LT(aniclipart::test::rel_l2(b.tensor("sample"),
                                     SafetensorsFile::open(fx("parity/sd_unet_b.safetensors")).tensor("expected")),
            1e-5);
  // A video sample given to the image UNet is refused naming the expected shape.
  const CliRun bad = run("dev forward --model " + fx("tiny-sd") + " --component unet --inputs " +
                         fx("parity/unet_a.safetensors") + " -o " + out_dir() + "/bad.safetensors");
  EXPECT_EQ(bad.code, 2) << bad.out;
  EXPECT_NE(bad.out.find("[B, 4, h, w]"), std::string::npos) << bad.out;
}

TEST(dev_forward, vae_encode_decode_match_fixtures) {
  const SafetensorsFile want = SafetensorsFile::open(fx("parity/vae_b.safetensors"));
  const SafetensorsFile enc = forward("vae_encode", "vae_b.safetensors");
  EXPECT_LT(aniclipart::test::rel_l2(enc.tensor("latent_mean"), want.tensor("latent_mean")), 1e-5);
  EXPECT_LT(aniclipart::test::rel_l2(enc.tensor("latent_logvar"), want.tensor("latent_logvar")), 1e-5);
  const SafetensorsFile dec = forward("vae_decode", "vae_b.safetensors");
  EXPECT_LT(aniclipart::test::rel_l2(dec.tensor("decoded"), want.tensor("decoded")), 1e-5);
}

TEST(dev_forward, scheduler_matches_fixture) {
  const SafetensorsFile want = SafetensorsFile::open(fx("parity/scheduler.safetensors"));
  const SafetensorsFile got = forward("scheduler", "scheduler.safetensors");
  EXPECT_TRUE(at::equal(got.tensor("alphas_cumprod"), want.tensor("alphas_cumprod")));
  EXPECT_LT(aniclipart::test::rel_l2(got.tensor("add_noise"), want.tensor("add_noise_expected")), 1e-6);
}

TEST(dev_forward, pipeline_matches_fixture) {
  const SafetensorsFile want = SafetensorsFile::open(fx("parity/pipeline_e2e.safetensors"));
  const SafetensorsFile got = forward("pipeline", "pipeline_e2e.safetensors", "--steps 2 --guidance 9");
  EXPECT_LT(aniclipart::test::rel_l2(got.tensor("final_latents"), want.tensor("final_latents")), 3e-5);
  EXPECT_LT(aniclipart::test::rel_l2(got.tensor("video"), want.tensor("video")), 3e-5);
}

TEST(dev_forward, unet_missing_input_exits_2) {
  const CliRun r = run("dev forward --model " + fx("tiny-t2v") + " --component unet --inputs " +
                       fx("parity/vae_a.safetensors") + " -o " + out_dir() + "/bad.safetensors");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("sample"), std::string::npos) << r.out;
}
