// Rigging time per clipart (automatic keypoints, default options, 256² canvas): the openclipart
// people/animals and twemoji samples of the corpus test. Reports median and p95 per file, wall
// clock and process CPU time (all threads: the silhouette render uses LibTorch's pool).
//   build-rig/bench/bench_rig [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <ctime>

#include "aniclipart/core/error.h"
#include "aniclipart/rig/rig.h"
#include "aniclipart/svg/normalize.h"
#include "aniclipart/svg/read_svg.h"
#include "rig/corpus.h"

namespace {

using namespace aniclipart;

std::vector<svg::Scene> load(const std::vector<std::string>& files) {
  std::vector<svg::Scene> scenes;
  for (const auto& f : files) {
    try {
      scenes.push_back(svg::normalize(svg::read_svg_file(f)));
    } catch (const Error&) {
    }
  }
  return scenes;
}

void rig_set(benchmark::State& state, const std::vector<svg::Scene>& scenes) {
  if (scenes.empty()) {
    state.SkipWithError("clipart folder not installed");
    return;
  }
  std::vector<double> ms, cpu;
  int failed = 0;
  auto cpu_ms = [] {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
  };
  for (auto _ : state) {
    ms.clear();
    cpu.clear();
    failed = 0;
    for (const auto& s : scenes) {
      const auto t0 = std::chrono::steady_clock::now();
      const double c0 = cpu_ms();
      try {
        benchmark::DoNotOptimize(rig::rig_scene(s, rig::RigOptions{}));
      } catch (const Error&) {
        ++failed;
      }
      ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      cpu.push_back(cpu_ms() - c0);
    }
  }
  std::sort(ms.begin(), ms.end());
  std::sort(cpu.begin(), cpu.end());
  state.counters["cpu_median_ms"] = cpu[cpu.size() / 2];
  state.counters["cpu_p95_ms"] = cpu[std::min(cpu.size() - 1, cpu.size() * 95 / 100)];
  state.counters["files"] = static_cast<double>(ms.size());
  state.counters["failed"] = failed;
  state.counters["median_ms"] = ms[ms.size() / 2];
  state.counters["p95_ms"] = ms[std::min(ms.size() - 1, ms.size() * 95 / 100)];
  state.counters["max_ms"] = ms.back();
}

void BM_RigOpenclipart200(benchmark::State& state) {
  static const auto scenes = load(test::openclipart_sample(200));
  rig_set(state, scenes);
}
void BM_RigTwemoji200(benchmark::State& state) {
  static const auto scenes = load(test::twemoji_sample(200));
  rig_set(state, scenes);
}
void BM_RigHumanGivenKeypoints(benchmark::State& state) {
  static const svg::Scene s = svg::normalize(svg::read_svg_file(test::data_path("rig/man.svg")));
  const std::vector<svg::Vec2> k = {{128, 50},  {108, 80},  {148, 80},  {95, 115}, {161, 115}, {88, 148}, {168, 148},
                                    {115, 150}, {141, 150}, {112, 190}, {144, 190}, {110, 228}, {146, 228}};
  rig::KeypointInput kp{k, {}};
  for (auto _ : state) benchmark::DoNotOptimize(rig::rig_scene(s, rig::RigOptions{}, &kp));
}

BENCHMARK(BM_RigOpenclipart200)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RigTwemoji200)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RigHumanGivenKeypoints)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
