// Vector animation export: 24 frames of a real clipart (openclipart's wagon: 63 paths, gradients and
// strokes) at 256x256, animated by a sine bend. Reports time per export and the output size
// (counter "bytes") for the animated SVG, Lottie JSON, dotLottie and the HTML preview.
#include <benchmark/benchmark.h>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "aniclipart/svg/read_svg.h"
#include "aniclipart/vector_anim/animated_svg.h"
#include "aniclipart/vector_anim/html_preview.h"
#include "aniclipart/vector_anim/lottie.h"

namespace {

using namespace aniclipart;

const vector_anim::VectorAnimation& animation() {
  static const vector_anim::VectorAnimation a = [] {
    const svg::Scene src = svg::read_svg_file("/usr/share/openclipart/svg/recreation/toys/wagon_01.svg");
    const double k = 256 / std::max(src.width, src.height);
    vector_anim::VectorAnimation out;
    out.fps = 24;
    for (int f = 0; f < 24; ++f) {
      const double phase = std::sin(2 * M_PI * f / 24);
      svg::Scene s = src;
      s.width = 256;
      s.height = 256;
      for (svg::Path& p : s.paths) {
        svg::Vec2 shift{0, 0};
        size_t n = 0;
        for (svg::Contour& c : p.contours)
          for (svg::Vec2& v : c.points) {
            const svg::Vec2 q{v.x * k, v.y * k};
            const svg::Vec2 w{q.x + 20 * phase * std::sin(M_PI * q.y / 256), q.y + 10 * phase * std::cos(M_PI * q.x / 256)};
            shift = shift + (w - q);
            ++n;
            v = w;
          }
        if (n) shift = (1.0 / n) * shift;
        for (svg::Paint* paint : {&p.fill, &p.stroke})
          if (paint->kind == svg::Paint::Kind::Gradient)
            paint->gradient.to_canvas =
                svg::Affine::translate(shift.x, shift.y) * svg::Affine::scale(k, k) * paint->gradient.to_canvas;
        p.stroke_style.width *= k;
      }
      out.frames.push_back(std::move(s));
    }
    return out;
  }();
  return a;
}

std::string out_path(const char* ext) {
  return (std::filesystem::temp_directory_path() / ("aniclipart_vector_bench_" + std::to_string(::getpid()) + ext))
      .string();
}

void report(benchmark::State& state, const std::string& path) {
  state.counters["bytes"] = static_cast<double>(std::filesystem::file_size(path));
  state.counters["paths"] = static_cast<double>(animation().frames[0].paths.size());
  std::remove(path.c_str());
}

void BM_animated_svg(benchmark::State& state) {
  const std::string path = out_path(".svg");
  for (auto _ : state) vector_anim::write_animated_svg(path, animation());
  report(state, path);
}
BENCHMARK(BM_animated_svg)->Unit(benchmark::kMillisecond);

void BM_lottie(benchmark::State& state) {
  const std::string path = out_path(".json");
  for (auto _ : state) vector_anim::write_lottie(path, animation());
  report(state, path);
}
BENCHMARK(BM_lottie)->Unit(benchmark::kMillisecond);

void BM_dotlottie(benchmark::State& state) {
  const std::string path = out_path(".lottie");
  for (auto _ : state) vector_anim::write_dotlottie(path, animation());
  report(state, path);
}
BENCHMARK(BM_dotlottie)->Unit(benchmark::kMillisecond);

void BM_html_preview(benchmark::State& state) {
  const std::string path = out_path(".html");
  for (auto _ : state) vector_anim::write_html_preview(path, animation());
  report(state, path);
}
BENCHMARK(BM_html_preview)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
