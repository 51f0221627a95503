// One optimisation step of `aniclipart animate` on the CPU: the tiny text-to-video fixture with the
// official video settings (24 frames, 256² or 64², 2 loops → 6 poses, PointMLP, ARAP, skeleton loss), and the
// same step with a stand-in image loss (parameters → ARAP → render → backward only). Reports seconds
// per step and the process's peak RSS.
#include <ATen/ATen.h>
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <memory>

#include "aniclipart/anim/rigged.h"
#include "aniclipart/animate/optimize.h"
#include "aniclipart/guidance/video_sds.h"
#include "aniclipart/models/pipeline/text_to_video.h"
#include "aniclipart/rig/keypoint_files.h"
#include "aniclipart/rig/rig.h"
#include "aniclipart/rig/rig_json.h"
#include "aniclipart/svg/normalize.h"
#include "aniclipart/svg/read_svg.h"
#include "aniclipart/svg/write_svg.h"

using namespace aniclipart;

namespace {

const anim::RiggedClipart& dog() {
  static const anim::RiggedClipart r = [] {
    const std::string base = std::string(ANICLIPART_SOURCE_DIR) + "/tests/data/rig/";
    const svg::Scene src = svg::read_svg_file(base + "dog.svg");
    const svg::Scene scene = svg::normalize(src, svg::NormalizeOptions{});
    const rig::KeypointFile kf = rig::read_keypoint_svg_file(base + "dog_keypoint.svg");
    rig::KeypointInput kp;
    kp.keypoints = rig::frame_to_canvas(kf.points, kf.view_x, kf.view_y, kf.view_width, kf.view_height, 256);
    kp.bones = rig::read_skeleton_file(base + "dog_skeleton.txt", static_cast<int>(kp.keypoints.size()));
    rig::RigOptions o;
    o.subdivide = true;
    const rig::Rig rg = rig::rig_scene(scene, o, &kp, {}, "dog.svg");
    return anim::rigged_from_json(rig::rig_to_json(rg, svg::write_svg(scene)), "dog");
  }();
  return r;
}

double peak_rss_mib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;
}

animate::AnimateOptions official() {
  animate::AnimateOptions o;
  o.prompt = "a dog wagging its tail";
  return o;  // 24 frames, 256², loop 2, MLP 128, ARAP, skeleton 25
}

void run_steps(benchmark::State& state, const animate::GuidanceFn& g) {
  animate::AnimateOptions o = official();
  o.render_size = state.range(0);
  const animate::AnimateProblem p = animate::make_problem(dog(), o);
  animate::AnimationOptimizer opt(p, o);
  opt.step(g);  // warm-up
  for (auto _ : state) benchmark::DoNotOptimize(opt.step(g).loss);
  state.counters["s_per_step"] = benchmark::Counter(static_cast<double>(state.iterations()),
                                                     benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["peak_rss_MiB"] = peak_rss_mib();
  state.counters["points"] = static_cast<double>(p.layout.point_count);
  state.counters["render_px"] = static_cast<double>(o.render_size);
}

void BM_AnimateStepTinyT2V(benchmark::State& state) {
  models::TextToVideoPipeline pipe =
      models::TextToVideoPipeline::load(std::string(ANICLIPART_SHARED_DIR) + "/fixtures/tiny-t2v");
  auto sds = std::make_shared<guidance::VideoSDS>(std::move(pipe), "a dog wagging its tail", guidance::SDSOptions{});
  run_steps(state, [sds](const at::Tensor& f, at::Generator gen) {
    const guidance::SDSStep s = sds->step(f, gen);
    animate::GuidanceTerms t;
    t.loss = s.loss;
    t.t = s.t;
    return t;
  });
}

void BM_AnimateStepWithoutModel(benchmark::State& state) {
  run_steps(state, [](const at::Tensor& f, at::Generator) {
    animate::GuidanceTerms t;
    t.loss = (f - 0.5).pow(2).mean();
    return t;
  });
}

}  // namespace

// Argument: the render size (256 = official; 64 = the CI test's size, 8×8 latents).
BENCHMARK(BM_AnimateStepWithoutModel)->Arg(256)->Arg(64)->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK(BM_AnimateStepTinyT2V)->Arg(64)->Arg(256)->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK_MAIN();
