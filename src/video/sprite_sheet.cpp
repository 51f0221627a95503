#include "aniclipart/video/sprite_sheet.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "aniclipart/core/atomic_file.h"
#include "aniclipart/core/error.h"
#include "aniclipart/video/frames.h"

namespace aniclipart::video {

std::string write_sprite_sheet(const std::string& path_png, const std::vector<imageio::ImageRgba8>& frames,
                               const SpriteSheetOptions& o) {
  check_frames(frames, "write_sprite_sheet", path_png);
  check_fps(o.fps, "write_sprite_sheet");
  if (o.columns < 0) throw usage_error(str_cat("write_sprite_sheet: columns must be ≥ 0, got ", o.columns));
  if (o.padding < 0) throw usage_error(str_cat("write_sprite_sheet: padding must be ≥ 0, got ", o.padding));
  const int n = static_cast<int>(frames.size());
  const int w = frames[0].width, h = frames[0].height;
  const int cols = o.columns > 0 ? std::min(o.columns, n) : static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
  const int rows = (n + cols - 1) / cols;
  const int64_t sw = o.padding + static_cast<int64_t>(cols) * (w + o.padding);
  const int64_t sh = o.padding + static_cast<int64_t>(rows) * (h + o.padding);
  if (sw > 32767 || sh > 32767)
    throw usage_error(str_cat("write_sprite_sheet: ", path_png, ": a ", sw, "x", sh,
                              " sheet is too large (at most 32767 per side); use more or fewer columns"));
  imageio::ImageRgba8 sheet;
  sheet.width = static_cast<int>(sw);
  sheet.height = static_cast<int>(sh);
  sheet.pixels.assign(static_cast<size_t>(sw) * sh * 4, 0);

  const std::vector<int64_t> ms = frame_boundaries(n, o.fps, 1000);
  const std::string image_name = std::filesystem::path(path_png).filename().string();
  nlohmann::json json;
  json["frames"] = nlohmann::json::object();
  for (int i = 0; i < n; ++i) {
    const int x = o.padding + (i % cols) * (w + o.padding), y = o.padding + (i / cols) * (h + o.padding);
    for (int r = 0; r < h; ++r)
      std::memcpy(sheet.pixels.data() + (static_cast<size_t>(y + r) * sw + x) * 4,
                  frames[i].pixels.data() + static_cast<size_t>(r) * w * 4, static_cast<size_t>(w) * 4);
    char name[32];
    std::snprintf(name, sizeof name, "frame_%04d", i);
    json["frames"][name] = {
        {"frame", {{"x", x}, {"y", y}, {"w", w}, {"h", h}}},
        {"rotated", false},
        {"trimmed", false},
        {"spriteSourceSize", {{"x", 0}, {"y", 0}, {"w", w}, {"h", h}}},
        {"sourceSize", {{"w", w}, {"h", h}}},
        {"duration", ms[i + 1] - ms[i]},
    };
  }
  json["meta"] = {
      {"app", "aniclipart"},
      {"image", image_name},
      {"format", "RGBA8888"},
      {"size", {{"w", sw}, {"h", sh}}},
      {"scale", "1"},
      {"fps", o.fps},
      {"frame_count", n},
      {"columns", cols},
      {"rows", rows},
      {"padding", o.padding},
  };
  const std::string text = json.dump(2) + "\n";
  imageio::write_png(path_png, sheet);
  if (o.write_json) {
    std::string json_path = path_png;
    const size_t dot = json_path.size() >= 4 ? json_path.size() - 4 : std::string::npos;
    if (dot != std::string::npos && (json_path.compare(dot, 4, ".png") == 0 || json_path.compare(dot, 4, ".PNG") == 0))
      json_path.replace(dot, 4, ".json");
    else
      json_path += ".json";
    core::write_file_atomic(json_path, text);
  }
  return text;
}

}  // namespace aniclipart::video
