// `aniclipart export anim.json -o out.EXT [--format F] [--fps F] [--size WxH] [--background C]`:
// writes an animation file in any output format without re-optimising. The format follows the
// extension (.gif .mp4 .webp .png .svg .json = Lottie, .lottie, .html) unless --format says.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <memory>
#include <string>

#include "aniclipart/anim/animation.h"
#include "aniclipart/anim/export_animation.h"
#include "aniclipart/anim/baked.h"
#include "aniclipart/core/error.h"
#include "aniclipart/svg/parse_color.h"
#include "commands.h"

namespace aniclipart::cli {
namespace {

struct ExportArgs {
  std::string input, output, format, size, background;
  double fps = 0;
  bool lossy = false, transparent = false, linear = false, no_overlay = false;
  float quality = 80;
  int crf = 18;
};

// "W", "WxH", "xH" → width/height (0 = keep the aspect ratio).
void parse_size(const std::string& s, int& w, int& h) {
  w = h = 0;
  if (s.empty()) return;
  const size_t x = s.find('x');
  try {
    size_t used = 0;
    if (x == std::string::npos) {
      w = std::stoi(s, &used);
      if (used != s.size()) throw std::invalid_argument(s);
    } else {
      if (x > 0) w = std::stoi(s.substr(0, x), &used);
      if (x + 1 < s.size()) h = std::stoi(s.substr(x + 1), &used);
    }
  } catch (const std::exception&) {
    throw usage_error(str_cat("--size must be W, WxH or xH in pixels, got \"", s, "\""));
  }
  if (w < 0 || h < 0 || (w == 0 && h == 0) || w > 16384 || h > 16384)
    throw usage_error(str_cat("--size must be between 1 and 16384 pixels, got \"", s, "\""));
}

void run_export(const ExportArgs& a) {
  const anim::ExportFormat format =
      a.format.empty() ? anim::export_format_for_path(a.output) : anim::parse_export_format(a.format);
  anim::ExportOptions o;
  if (a.fps != 0) {
    if (!(a.fps > 0)) throw usage_error("--fps must be positive");
    o.fps = a.fps;
  }
  parse_size(a.size, o.width, o.height);
  if (!a.background.empty()) {
    o.override_background = true;
    if (a.background != "none" && a.background != "transparent") {
      const auto c = svg::parse_color(a.background);
      if (!c) throw usage_error(str_cat("--background: not a colour: \"", a.background, "\""));
      o.background = *c;
    }
  }
  o.webp_lossy = a.lossy;
  o.quality = a.quality;
  o.crf = a.crf;
  o.gif_transparent = a.transparent;
  o.linear = a.linear;
  o.overlay = !a.no_overlay;
  const anim::Animation an = anim::read_animation(a.input);
  const anim::BakedAnimation baked = anim::bake(an, a.input);
  const auto written = anim::export_animation(baked, a.output, format, o);
  std::fprintf(stderr, "aniclipart: wrote %s (%s, %lld frames%s)\n", written.size() == 1 ? written[0].c_str() : a.output.c_str(),
               anim::export_format_name(format).c_str(), static_cast<long long>(an.frames),
               written.size() > 1 ? str_cat(", ", written.size(), " files").c_str() : "");
}

}  // namespace

void add_export_command(CLI::App& app) {
  auto args = std::make_shared<ExportArgs>();
  CLI::App* cmd = app.add_subcommand("export", "write an animation file (anim.json) as GIF, MP4, WebP, PNG frames, "
                                               "animated SVG, Lottie, dotLottie or an HTML preview");
  cmd->add_option("anim", args->input, "anim.json (from `aniclipart animate` or `aniclipart pose --anim`)")->required();
  cmd->add_option("-o,--output", args->output, "output file; the format follows the extension")->required();
  cmd->add_option("--format", args->format, "gif, mp4, webp, png, sprite, svg, svg-frames, lottie, dotlottie, html");
  cmd->add_option("--fps", args->fps, "frames per second (default: the animation's)");
  cmd->add_option("--size", args->size, "raster size W, WxH or xH in pixels (default: the canvas size)");
  cmd->add_option("--background", args->background, "background colour (CSS), or none for transparent");
  cmd->add_flag("--lossy", args->lossy, "WebP: lossy instead of lossless");
  cmd->add_option("--quality", args->quality, "WebP lossy quality 0-100")->capture_default_str();
  cmd->add_option("--crf", args->crf, "MP4: x264 constant rate factor (0-51)")->capture_default_str();
  cmd->add_flag("--transparent", args->transparent, "GIF: 1-bit transparency instead of the background");
  cmd->add_flag("--linear", args->linear, "SVG/Lottie: interpolate between frames instead of holding each");
  cmd->add_flag("--no-overlay", args->no_overlay, "HTML: leave out the rig overlay");
  cmd->callback([args] { run_export(*args); });
}

}  // namespace aniclipart::cli
