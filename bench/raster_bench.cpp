// Rasterizer benchmarks: (1) parse + normalize + render at 256² per real clipart file, beside
// rsvg-convert on the same files; (2) rasterize forward and forward+backward for 24 frames at 256²
// on a character, the inputs of the peer figures in ../shared/peers/RESULTS.md (DiffVG CPU);
// (3) the bitmap route's warp_texture, 24 frames at 256², forward and forward+backward; (4) filters:
// the openclipart files with filters rendered at 256² beside rsvg-convert, and the differentiable
// filtered renderer (a drop shadow on the character) for 24 frames, forward and forward+backward.
#include <ATen/ATen.h>
#include <ATen/Parallel.h>
#include <benchmark/benchmark.h>
#include <torch/csrc/autograd/autograd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "aniclipart/core/atomic_file.h"
#include "aniclipart/core/error.h"
#include "aniclipart/raster/rasterize.h"
#include "aniclipart/raster/rasterize_filtered.h"
#include "aniclipart/raster/render.h"
#include "aniclipart/raster/warp_texture.h"
#include "aniclipart/svg/normalize.h"
#include "aniclipart/svg/read_svg.h"
#include "test_paths.h"

namespace fs = std::filesystem;
using namespace aniclipart;

namespace {

std::vector<std::string> openclipart_sample(size_t n) {
  std::vector<std::string> all;
  for (const char* cat : {"people", "animals"}) {
    const std::string dir = test::openclipart_path(cat);
    if (!fs::exists(dir)) continue;
    for (const auto& e : fs::recursive_directory_iterator(dir))
      if (e.path().extension() == ".svg") all.push_back(e.path().string());
  }
  std::sort(all.begin(), all.end());
  std::vector<std::string> out;
  for (size_t i = 0; i < n && !all.empty(); ++i) out.push_back(all[i * all.size() / n]);
  return out;
}

std::string core_read(const std::string& path) {
  try {
    return core::read_file(path);
  } catch (const Error&) {
    return {};
  }
}

// Seconds of `rsvg-convert -w 256 -h 256 -a` (process included) per file it renders.
std::vector<double> rsvg_seconds(const std::vector<std::string>& files) {
  std::vector<double> out;
  const std::string tmp = test::temp_dir() + "/aniclipart_bench_rsvg.png";
  for (const auto& f : files) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::string cmd = "rsvg-convert -w 256 -h 256 -a '" + f + "' -o " + tmp + " 2>/dev/null";
    if (std::system(cmd.c_str()) != 0) continue;
    out.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return out;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

// Seconds of parse (+ normalize) + render at 256² per file we read; `with_filters` counts the
// files whose scene has filters.
std::vector<double> ours_seconds(const std::vector<std::string>& files, bool normalize, size_t* with_filters) {
  std::vector<double> out;
  if (with_filters) *with_filters = 0;
  for (const auto& f : files) {
    const auto t0 = std::chrono::steady_clock::now();
    try {
      svg::Scene s = svg::read_svg_file(f);
      if (normalize) s = svg::normalize(s, {});
      if (with_filters) *with_filters += !s.filters.empty();
      benchmark::DoNotOptimize(raster::render_scene(s, raster::fit_options(s, 256, 256)));
    } catch (const Error&) {
      continue;
    }
    out.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return out;
}

void set_rsvg_counters(benchmark::State& state, const std::vector<double>& ours, const std::vector<double>& rsvg) {
  state.counters["files"] = static_cast<double>(ours.size());
  state.counters["ours_median_ms"] = 1e3 * median(ours);
  state.counters["rsvg_convert_median_ms"] = 1e3 * median(rsvg);
  state.counters["ratio_rsvg_over_ours"] = median(rsvg) / std::max(1e-12, median(ours));
}

// Per-file median seconds of parse + normalize + render at 256², and of `rsvg-convert -w 256 -h 256 -a`.
void BM_openclipart_render_256(benchmark::State& state) {
  const auto files = openclipart_sample(40);
  if (files.empty()) {
    state.SkipWithError("openclipart-svg is not installed");
    return;
  }
  std::vector<double> ours;
  for (auto _ : state) ours = ours_seconds(files, true, nullptr);
  set_rsvg_counters(state, ours, rsvg_seconds(files));
}
BENCHMARK(BM_openclipart_render_256)->Iterations(1)->Unit(benchmark::kMillisecond);

// The example character, normalized to 256², as 24 frames (small per-frame offsets).
struct Character {
  svg::Scene scene;
  raster::RasterLayout layout;
  at::Tensor points, colors;
};

Character load_character(const std::string& file, int frames) {
  Character c;
  c.scene = svg::normalize(svg::read_svg_file(file), {});
  const auto o = raster::fit_options(c.scene, 256, 256);
  c.layout = raster::make_layout(c.scene, o);
  const at::Tensor p = raster::scene_points(c.scene, o.view, at::kFloat);
  at::manual_seed(0);
  c.points = p.unsqueeze(0).repeat({frames, 1, 1}) + 0.5f * at::randn({frames, p.size(0), 2});
  c.colors = raster::layer_colors(c.scene, c.layout, at::kFloat);
  return c;
}

std::string character_file(int which) {
  if (which == 0) return std::string(ANICLIPART_SOURCE_DIR) + "/examples/clipart/dancer.svg";
  return test::npm_clipart_path("@twemoji/svg/1f40c.svg");
}

void BM_rasterize_forward_24(benchmark::State& state) {
  Character c = load_character(character_file(static_cast<int>(state.range(0))), 24);
  at::NoGradGuard no_grad;
  for (auto _ : state) benchmark::DoNotOptimize(raster::rasterize(c.layout, c.points, c.colors));
  state.counters["paths"] = static_cast<double>(c.scene.paths.size());
  state.counters["points"] = static_cast<double>(c.points.size(1));
  state.counters["threads"] = at::get_num_threads();
}
BENCHMARK(BM_rasterize_forward_24)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->MinTime(2.0);

void BM_rasterize_forward_backward_24(benchmark::State& state) {
  Character c = load_character(character_file(static_cast<int>(state.range(0))), 24);
  at::Tensor pts = c.points.clone().set_requires_grad(true);
  at::Tensor col = c.colors.clone().set_requires_grad(true);
  for (auto _ : state) {
    at::Tensor img = raster::rasterize(c.layout, pts, col);
    auto g = torch::autograd::grad({img.sum()}, {pts, col});
    benchmark::DoNotOptimize(g);
  }
  state.counters["paths"] = static_cast<double>(c.scene.paths.size());
  state.counters["points"] = static_cast<double>(c.points.size(1));
}
BENCHMARK(BM_rasterize_forward_backward_24)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->MinTime(2.0);

void BM_render_one_frame_256(benchmark::State& state) {
  Character c = load_character(character_file(static_cast<int>(state.range(0))), 1);
  for (auto _ : state)
    benchmark::DoNotOptimize(raster::render_scene(c.scene, raster::fit_options(c.scene, 256, 256)));
}
BENCHMARK(BM_render_one_frame_256)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// Files of openclipart that use <filter> (whatever the primitives): parse + render at 256² against
// `rsvg-convert -w 256 -h 256 -a`, per-file medians.
void BM_openclipart_filters_render_256(benchmark::State& state) {
  std::vector<std::string> files;
  const std::string root = test::openclipart_path("");
  if (fs::exists(root))
    for (const auto& e : fs::recursive_directory_iterator(root)) {
      if (e.path().extension() != ".svg") continue;
      const std::string text = core_read(e.path().string());
      if (text.find("<filter") != std::string::npos) files.push_back(e.path().string());
    }
  std::sort(files.begin(), files.end());
  if (files.empty()) {
    state.SkipWithError("openclipart-svg is not installed");
    return;
  }
  std::vector<double> ours;
  size_t filtered = 0;
  for (auto _ : state) ours = ours_seconds(files, false, &filtered);
  set_rsvg_counters(state, ours, rsvg_seconds(files));
  state.counters["with_filters_applied"] = static_cast<double>(filtered);
}
BENCHMARK(BM_openclipart_filters_render_256)->Iterations(1)->Unit(benchmark::kMillisecond);

// The character with an Inkscape-style drop shadow on the whole figure (SourceAlpha → blur σ 3 →
// offset → merge under the source), 24 frames at 256²; Arg 1: forward + backward.
void BM_rasterize_filtered_24(benchmark::State& state) {
  Character c = load_character(character_file(0), 24);
  svg::Filter f;
  f.id = "shadow";
  f.grow_left = f.grow_top = f.grow_right = f.grow_bottom = 12;
  svg::FilterPrimitive blur, offset, merge;
  blur.type = svg::FilterPrimitive::Type::GaussianBlur;
  blur.inputs = {svg::FilterPrimitive::kSourceAlpha};
  blur.std_dev_x = blur.std_dev_y = 3;
  offset.type = svg::FilterPrimitive::Type::Offset;
  offset.inputs = {0};
  offset.offset = {4, 4};
  merge.type = svg::FilterPrimitive::Type::Merge;
  merge.inputs = {1, svg::FilterPrimitive::kSourceGraphic};
  f.primitives = {blur, offset, merge};
  svg::Scene s = c.scene;
  s.filters = {f};
  const int root = static_cast<int>(s.opacity_groups.size());
  s.opacity_groups.push_back({"figure", 1, -1, svg::OpacityGroup::Role::Content, -1, 0});
  for (auto& g : s.opacity_groups)
    if (g.parent < 0 && &g != &s.opacity_groups.back()) g.parent = root;
  for (auto& p : s.paths)
    if (p.opacity_group < 0) p.opacity_group = root;
  const raster::FilteredLayout L = raster::make_filtered_layout(s, raster::fit_options(s, 256, 256));
  const bool backward = state.range(0) == 1;
  at::Tensor pts = c.points.clone().set_requires_grad(backward);
  for (auto _ : state) {
    if (backward) {
      at::Tensor img = raster::rasterize_filtered(L, pts);
      auto g = torch::autograd::grad({img.sum()}, {pts});
      benchmark::DoNotOptimize(g);
    } else {
      at::NoGradGuard no_grad;
      benchmark::DoNotOptimize(raster::rasterize_filtered(L, pts));
    }
  }
  state.counters["stages"] = static_cast<double>(L.stages.size());
}
BENCHMARK(BM_rasterize_filtered_24)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// The bitmap route: the dancer rendered to a 512² texture (2× the canvas) warped through a 24 × 24
// vertex grid mesh (576 vertices, 1,058 triangles, about a bitmap rig's size) jittered per frame.
struct WarpCase {
  at::Tensor texture, rest, faces, vertices;
  raster::WarpTextureOptions options;
};

WarpCase warp_case(int frames) {
  WarpCase w;
  const svg::Scene s = svg::normalize(svg::read_svg_file(character_file(0)), {});
  w.texture = raster::render_scene(s, raster::fit_options(s, 512, 512));
  const int n = 24;
  std::vector<float> v;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) v.push_back(-2 + 260.0f * i / (n - 1)), v.push_back(-2 + 260.0f * j / (n - 1));
  std::vector<int64_t> f;
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      const int64_t a = j * n + i;
      f.insert(f.end(), {a, a + 1, a + n + 1, a, a + n + 1, a + n});
    }
  w.rest = at::tensor(v, at::kFloat).reshape({n * n, 2});
  w.faces = at::tensor(f, at::kLong).reshape({-1, 3});
  at::manual_seed(0);
  w.vertices = w.rest.unsqueeze(0).repeat({frames, 1, 1}) + 1.5f * at::randn({frames, n * n, 2});
  w.options.width = w.options.height = 256;
  w.options.texture_scale = 2;
  return w;
}

void BM_warp_texture_forward_24(benchmark::State& state) {
  WarpCase w = warp_case(24);
  at::NoGradGuard no_grad;
  for (auto _ : state) benchmark::DoNotOptimize(raster::warp_texture(w.texture, w.rest, w.faces, w.vertices, w.options));
  state.counters["triangles"] = static_cast<double>(w.faces.size(0));
  state.counters["threads"] = at::get_num_threads();
}
BENCHMARK(BM_warp_texture_forward_24)->Unit(benchmark::kMillisecond)->MinTime(2.0);

void BM_warp_texture_forward_backward_24(benchmark::State& state) {
  WarpCase w = warp_case(24);
  at::Tensor v = w.vertices.clone().set_requires_grad(true);
  for (auto _ : state) {
    at::Tensor img = raster::warp_texture(w.texture, w.rest, w.faces, v, w.options);
    auto g = torch::autograd::grad({img.sum()}, {v});
    benchmark::DoNotOptimize(g);
  }
  state.counters["triangles"] = static_cast<double>(w.faces.size(0));
}
BENCHMARK(BM_warp_texture_forward_backward_24)->Unit(benchmark::kMillisecond)->MinTime(2.0);

}  // namespace

int main(int argc, char** argv) {
  // LibTorch defaults to one thread per physical core (1 on this 2-vCPU machine); use every CPU
  // unless ANICLIPART_THREADS says otherwise, as the CLI does.
  const char* t = std::getenv("ANICLIPART_THREADS");
  at::set_num_threads(t ? std::max(1, std::atoi(t)) : static_cast<int>(std::thread::hardware_concurrency()));
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
