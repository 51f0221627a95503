// `aniclipart normalize in.svg -o out.svg [--canvas 256] [--max-segment 5]`: AniClipart's offline
// preprocessing (scale into a square canvas, drop duplicate points, split long segments) as one
// command; the output is a plain SVG of cubic paths in canvas pixels.
#include <CLI/CLI.hpp>

#include <memory>
#include <string>

#include "aniclipart/core/atomic_file.h"
#include "aniclipart/core/error.h"
#include "aniclipart/imageio/png.h"
#include "aniclipart/svg/normalize.h"
#include "aniclipart/svg/read_svg.h"
#include "aniclipart/svg/write_svg.h"
#include "commands.h"

namespace aniclipart::cli {

namespace {
struct NormalizeArgs {
  std::string input, output;
  svg::NormalizeOptions options;
};

void run_normalize(const NormalizeArgs& a) {
  if (!(a.options.canvas_size > 0)) throw usage_error("--canvas must be positive");
  if (a.options.min_point_distance < 0) throw usage_error("--min-distance must be >= 0");
  if (imageio::is_png_file(a.input))
    throw input_error(a.input, "is a PNG: normalize works on SVG paths only (a bitmap is rigged directly: "
                               "aniclipart rig in.png -o rig.json)");
  const svg::Scene scene = svg::read_svg_file(a.input);
  const svg::Scene normalized = svg::normalize(scene, a.options);
  core::write_file_atomic(a.output, svg::write_svg(normalized));
}
}  // namespace

void add_normalize_command(CLI::App& app) {
  auto args = std::make_shared<NormalizeArgs>();
  CLI::App* cmd = app.add_subcommand("normalize", "scale an SVG into a square canvas and resample its paths");
  cmd->add_option("input", args->input, "SVG file")->required();
  cmd->add_option("-o,--output", args->output, "output SVG file")->required();
  cmd->add_option("--canvas", args->options.canvas_size, "output canvas size in pixels (square)")
      ->capture_default_str();
  cmd->add_option("--max-segment", args->options.max_segment_length,
                  "split segments longer than this, in output pixels (0 disables)")
      ->capture_default_str();
  cmd->add_option("--min-distance", args->options.min_point_distance,
                  "drop segments ending within this distance of the previous point, output pixels")
      ->capture_default_str();
  cmd->callback([args] { run_normalize(*args); });
}

}  // namespace aniclipart::cli
