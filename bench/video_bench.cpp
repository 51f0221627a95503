// Raster export: time to write 24 frames at 256×256 (a twemoji fox, rendered by our rasterizer,
// moving and rocking over transparency; the GIF/MP4 writers composite it over white) in each
// format, with the file size as a counter. Rendering the frames is not timed.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>
#include <vector>

#include "aniclipart/video/gif.h"
#include "aniclipart/video/mp4.h"
#include "aniclipart/video/png_sequence.h"
#include "aniclipart/video/sprite_sheet.h"
#include "aniclipart/video/webp.h"
#include "video_test_frames.h"

namespace {

using aniclipart::imageio::ImageRgba8;
namespace video = aniclipart::video;

const std::vector<ImageRgba8>& frames() {
  static const std::vector<ImageRgba8> f = aniclipart::test::clipart_frames(24, 256, 256, false);
  return f;
}

// Over a drifting gradient: thousands of colours, the hard case for GIF palettes.
const std::vector<ImageRgba8>& gradient_frames() {
  static const std::vector<ImageRgba8> f = aniclipart::test::clipart_frames(24, 256, 256, true);
  return f;
}

std::string out_dir() {
  static const std::string d = [] {
    const auto p = std::filesystem::temp_directory_path() / "aniclipart_video_bench";
    std::filesystem::create_directories(p);
    return p.string();
  }();
  return d;
}

template <typename Write>
void run(benchmark::State& state, const std::string& path, Write write) {
  for (auto _ : state) write(path);
  std::error_code ec;
  uintmax_t bytes = 0;
  if (std::filesystem::is_directory(path, ec)) {
    for (const auto& e : std::filesystem::directory_iterator(path)) bytes += e.file_size();
  } else {
    bytes = std::filesystem::file_size(path, ec);
  }
  state.counters["file_bytes"] = static_cast<double>(bytes);
  state.counters["frames"] = static_cast<double>(frames().size());
}

void BM_gif(benchmark::State& state) {
  frames();
  video::GifOptions o;
  o.fps = 24;
  o.dither = static_cast<video::Dither>(state.range(0));
  run(state, out_dir() + "/a.gif", [&](const std::string& p) { video::write_gif(p, frames(), o); });
}
BENCHMARK(BM_gif)->Arg(0)->Arg(2)->ArgName("dither")->Unit(benchmark::kMillisecond);

void BM_gif_transparent(benchmark::State& state) {
  frames();
  video::GifOptions o;
  o.fps = 24;
  o.transparent = true;
  run(state, out_dir() + "/t.gif", [&](const std::string& p) { video::write_gif(p, frames(), o); });
}
BENCHMARK(BM_gif_transparent)->Unit(benchmark::kMillisecond);

void BM_gif_gradient(benchmark::State& state) {
  gradient_frames();
  video::GifOptions o;
  o.fps = 24;
  run(state, out_dir() + "/g.gif", [&](const std::string& p) { video::write_gif(p, gradient_frames(), o); });
}
BENCHMARK(BM_gif_gradient)->Unit(benchmark::kMillisecond);

void BM_webp(benchmark::State& state) {
  frames();
  video::WebpOptions o;
  o.fps = 24;
  o.lossless = state.range(0) != 0;
  run(state, out_dir() + "/a.webp", [&](const std::string& p) { video::write_webp(p, frames(), o); });
}
BENCHMARK(BM_webp)->Arg(1)->Arg(0)->ArgName("lossless")->Unit(benchmark::kMillisecond);

void BM_mp4(benchmark::State& state) {
  frames();
  video::Mp4Options o;
  o.fps = 24;
  run(state, out_dir() + "/a.mp4", [&](const std::string& p) { video::write_mp4(p, frames(), o); });
}
BENCHMARK(BM_mp4)->Unit(benchmark::kMillisecond);

void BM_png_sequence(benchmark::State& state) {
  frames();
  run(state, out_dir() + "/png", [&](const std::string& p) { video::write_png_sequence(p, frames()); });
}
BENCHMARK(BM_png_sequence)->Unit(benchmark::kMillisecond);

void BM_sprite_sheet(benchmark::State& state) {
  frames();
  video::SpriteSheetOptions o;
  o.fps = 24;
  o.write_json = false;
  run(state, out_dir() + "/sheet.png", [&](const std::string& p) { video::write_sprite_sheet(p, frames(), o); });
}
BENCHMARK(BM_sprite_sheet)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
