// `aniclipart render in.svg -o out.png`: renders at the document's own size with rsvg-convert's
// size rules (--width/--height/--zoom/--keep-aspect-ratio behave as rsvg-convert's), or the
// normalized N×N scene with --canvas N.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <optional>
#include <string>

#include "aniclipart/core/error.h"
#include "aniclipart/imageio/png.h"
#include "aniclipart/raster/render_rgba.h"
#include "aniclipart/svg/document_size.h"
#include "aniclipart/svg/normalize.h"
#include "aniclipart/svg/parse_color.h"
#include "aniclipart/svg/read_svg.h"
#include "commands.h"

namespace aniclipart::cli {
namespace {

struct RenderArgs {
  std::string input, output, background;
  std::optional<double> width, height;
  double zoom = 1;
  bool keep_aspect_ratio = false;
  int canvas = 0;
  double tolerance = 0.02;
};

void run_render(const RenderArgs& a) {
  svg::Scene scene = svg::read_svg_file(a.input);
  for (const auto& w : scene.warnings) std::fprintf(stderr, "aniclipart: warning: %s: %s\n", a.input.c_str(), w.c_str());
  raster::RenderOptions opt;
  if (a.canvas > 0) {
    if (a.width || a.height || a.zoom != 1) throw usage_error("--canvas cannot be combined with --width/--height/--zoom");
    svg::NormalizeOptions n;
    n.canvas_size = a.canvas;
    scene = svg::normalize(scene, n);
    opt = raster::fit_options(scene, a.canvas, a.canvas);
  } else {
    svg::OutputSizeRequest req;
    req.width = a.width;
    req.height = a.height;
    req.zoom_x = req.zoom_y = a.zoom;
    req.keep_aspect_ratio = a.keep_aspect_ratio;
    const svg::PixelSize px = svg::rsvg_output_size(scene.width, scene.height, req);
    const svg::Vec2 exact = svg::rsvg_output_size_exact(scene.width, scene.height, req);
    opt.width = px.width;
    opt.height = px.height;
    opt.view = svg::Affine::scale(exact.x / scene.width, exact.y / scene.height);
  }
  if (!a.background.empty()) {
    auto c = svg::parse_color(a.background);
    if (!c) throw usage_error("--background: not a colour: '" + a.background + "'");
    opt.background = *c;
  }
  opt.tolerance = a.tolerance;
  imageio::ImageRgba8 img;
  img.width = opt.width;
  img.height = opt.height;
  img.pixels = raster::to_straight_rgba8(raster::render_scene_rgba(scene, opt));
  imageio::write_png(a.output, img);
}

}  // namespace

void add_render_command(CLI::App& app) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* cmd = app.add_subcommand("render", "render an SVG to PNG (sizes as rsvg-convert)");
  cmd->set_help_flag("--help", "print this help");  // -h is --height, as in rsvg-convert
  cmd->add_option("input", args->input, "input SVG file")->required();
  cmd->add_option("-o,--output", args->output, "output PNG file")->required();
  cmd->add_option("-w,--width", args->width, "output width in pixels (rsvg-convert's rules)")->check(CLI::PositiveNumber);
  cmd->add_option("-h,--height", args->height, "output height in pixels (rsvg-convert's rules)")->check(CLI::PositiveNumber);
  cmd->add_option("-z,--zoom", args->zoom, "zoom factor")->check(CLI::PositiveNumber);
  cmd->add_flag("-a,--keep-aspect-ratio", args->keep_aspect_ratio, "with --width and --height: fit, keeping the aspect ratio");
  cmd->add_option("--canvas", args->canvas, "render the normalized N×N scene instead")->check(CLI::Range(1, 16384));
  cmd->add_option("-b,--background", args->background, "background colour (CSS syntax); default transparent");
  cmd->add_option("--tolerance", args->tolerance, "curve flattening tolerance in output pixels")->check(CLI::Range(1e-4, 10.0));
  cmd->callback([args] { run_render(*args); });
}

}  // namespace aniclipart::cli
