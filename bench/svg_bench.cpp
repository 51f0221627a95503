// SVG import and normalization on a deterministic sample of real clipart (every 80th openclipart
// file, sorted): reports the median CPU time per file as a counter, plus the time per sample pass.
#include <benchmark/benchmark.h>

#include <time.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "aniclipart/core/error.h"
#include "aniclipart/svg/normalize.h"
#include "aniclipart/svg/read_svg.h"
#include "aniclipart/svg/write_svg.h"

namespace {

struct Sample {
  std::vector<std::string> names, texts;
};

const Sample& sample() {
  static const Sample s = [] {
    Sample out;
    std::vector<std::string> files;
    std::error_code ec;
    const std::string dir = "/usr/share/openclipart/svg";
    if (std::filesystem::is_directory(dir, ec))
      for (auto& e : std::filesystem::recursive_directory_iterator(dir, ec))
        if (e.path().extension() == ".svg") files.push_back(e.path().string());
    std::sort(files.begin(), files.end());
    for (size_t i = 0; i < files.size(); i += 80) {
      std::ifstream f(files[i], std::ios::binary);
      std::stringstream ss;
      ss << f.rdbuf();
      try {  // keep only files the importer accepts, so every stage sees the same set
        aniclipart::svg::read_svg_string(ss.str(), files[i]);
      } catch (const aniclipart::Error&) {
        continue;
      }
      out.names.push_back(files[i]);
      out.texts.push_back(ss.str());
    }
    return out;
  }();
  return s;
}

// CPU time of this thread in microseconds: per-file figures stay meaningful on a loaded machine.
double thread_cpu_us() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e6 + ts.tv_nsec / 1e3;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

template <typename F>
void per_file(benchmark::State& state, F&& work) {
  const Sample& s = sample();
  if (s.texts.empty()) {
    state.SkipWithError("openclipart-svg is not installed");
    return;
  }
  std::vector<double> times(s.texts.size(), 0);
  size_t passes = 0;
  for (auto _ : state) {
    for (size_t i = 0; i < s.texts.size(); ++i) {
      const double t0 = thread_cpu_us();
      work(i);
      times[i] += thread_cpu_us() - t0;
    }
    ++passes;
  }
  for (double& t : times) t /= static_cast<double>(passes);
  state.counters["files"] = static_cast<double>(s.texts.size());
  state.counters["median_cpu_us_per_file"] = median(times);
}

void BM_read_svg(benchmark::State& state) {
  const Sample& s = sample();
  per_file(state, [&](size_t i) { benchmark::DoNotOptimize(aniclipart::svg::read_svg_string(s.texts[i], s.names[i])); });
}

void BM_normalize(benchmark::State& state) {
  const Sample& s = sample();
  std::vector<aniclipart::svg::Scene> scenes;
  for (size_t i = 0; i < s.texts.size(); ++i) scenes.push_back(aniclipart::svg::read_svg_string(s.texts[i], s.names[i]));
  per_file(state, [&](size_t i) { benchmark::DoNotOptimize(aniclipart::svg::normalize(scenes[i])); });
}

void BM_write_svg(benchmark::State& state) {
  const Sample& s = sample();
  std::vector<aniclipart::svg::Scene> scenes;
  for (size_t i = 0; i < s.texts.size(); ++i) scenes.push_back(aniclipart::svg::read_svg_string(s.texts[i], s.names[i]));
  per_file(state, [&](size_t i) { benchmark::DoNotOptimize(aniclipart::svg::write_svg(scenes[i])); });
}

}  // namespace

BENCHMARK(BM_read_svg)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_normalize)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_write_svg)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
