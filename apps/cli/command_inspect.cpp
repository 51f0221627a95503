// `aniclipart inspect in.svg [--json]`: what the SVG importer makes of a file — size, every path
// (id, element, groups, contours, segments, points, bounding box, paints), totals, warnings.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "aniclipart/svg/geometry.h"
#include "aniclipart/svg/read_svg.h"
#include "commands.h"

namespace aniclipart::cli {

namespace {

std::string hex_color(const svg::Rgba& c) {
  auto byte = [](float v) { return static_cast<int>(std::lround(std::fmin(std::fmax(v, 0.f), 1.f) * 255)); };
  char buf[16];
  if (c.a >= 1) std::snprintf(buf, sizeof buf, "#%02x%02x%02x", byte(c.r), byte(c.g), byte(c.b));
  else std::snprintf(buf, sizeof buf, "#%02x%02x%02x%02x", byte(c.r), byte(c.g), byte(c.b), byte(c.a));
  return buf;
}

std::string describe(const svg::Paint& p) {
  std::ostringstream os;
  switch (p.kind) {
    case svg::Paint::Kind::None: os << "none"; break;
    case svg::Paint::Kind::Solid: os << hex_color(p.color); break;
    case svg::Paint::Kind::Gradient:
      os << (p.gradient.type == svg::Gradient::Type::Linear ? "linear-gradient" : "radial-gradient");
      if (!p.gradient.id.empty()) os << " #" << p.gradient.id;
      os << " (" << p.gradient.stops.size() << " stops)";
      break;
    case svg::Paint::Kind::Image:
      os << "picture";
      if (!p.image.id.empty()) os << " #" << p.image.id;
      if (p.image.picture) os << " (" << p.image.picture->width << " x " << p.image.picture->height << " px)";
      break;
  }
  if (p.kind != svg::Paint::Kind::None && p.opacity < 1) os << " opacity " << p.opacity;
  return os.str();
}

nlohmann::json paint_json(const svg::Paint& p) {
  nlohmann::json j;
  switch (p.kind) {
    case svg::Paint::Kind::None: j["kind"] = "none"; break;
    case svg::Paint::Kind::Solid:
      j["kind"] = "solid";
      j["color"] = hex_color(p.color);
      j["rgba"] = {p.color.r, p.color.g, p.color.b, p.color.a};
      break;
    case svg::Paint::Kind::Gradient: {
      const svg::Gradient& g = p.gradient;
      j["kind"] = g.type == svg::Gradient::Type::Linear ? "linear-gradient" : "radial-gradient";
      j["id"] = g.id;
      j["stops"] = nlohmann::json::array();
      for (const auto& s : g.stops) j["stops"].push_back({{"offset", s.offset}, {"color", hex_color(s.color)}});
      j["spread"] = g.spread == svg::Spread::Pad ? "pad" : g.spread == svg::Spread::Reflect ? "reflect" : "repeat";
      break;
    }
    case svg::Paint::Kind::Image: {
      const svg::Affine& m = p.image.to_canvas;
      j["kind"] = "picture";
      j["id"] = p.image.id;
      j["width"] = p.image.picture ? p.image.picture->width : 0;
      j["height"] = p.image.picture ? p.image.picture->height : 0;
      j["to_canvas"] = {m.a, m.b, m.c, m.d, m.e, m.f};
      j["smooth"] = p.image.smooth;
      break;
    }
  }
  j["opacity"] = p.opacity;
  return j;
}

nlohmann::json box_json(const svg::Box& b) {
  if (b.empty()) return nullptr;
  return {b.x0, b.y0, b.x1, b.y1};
}

std::string box_text(const svg::Box& b) {
  if (b.empty()) return "empty";
  char buf[128];
  std::snprintf(buf, sizeof buf, "[%.3f, %.3f]-[%.3f, %.3f]", b.x0, b.y0, b.x1, b.y1);
  return buf;
}

std::string join_groups(const std::vector<std::string>& g) {
  std::string s;
  for (size_t i = 0; i < g.size(); ++i) {
    if (i) s += '/';
    s += g[i].empty() ? "(g)" : g[i];
  }
  return s;
}

void run_inspect(const std::string& input, bool json) {
  const svg::Scene scene = svg::read_svg_file(input);
  size_t contours = 0, segments = 0, points = 0;
  svg::Box all;
  nlohmann::json jpaths = nlohmann::json::array();
  std::ostringstream text;
  for (size_t i = 0; i < scene.paths.size(); ++i) {
    const svg::Path& p = scene.paths[i];
    size_t segs = 0;
    for (const auto& c : p.contours) segs += c.segment_count();
    const svg::Box b = svg::contours_bbox(p.contours);
    all.add(b);
    contours += p.contours.size();
    segments += segs;
    points += p.point_count();
    if (json) {
      jpaths.push_back({{"index", i},
                        {"id", p.id},
                        {"element", p.element},
                        {"groups", p.groups},
                        {"contours", p.contours.size()},
                        {"segments", segs},
                        {"points", p.point_count()},
                        {"bbox", box_json(b)},
                        {"fill", paint_json(p.fill)},
                        {"fill_rule", p.fill_rule == svg::FillRule::NonZero ? "nonzero" : "evenodd"},
                        {"stroke", paint_json(p.stroke)},
                        {"stroke_width", p.stroke_style.width},
                        {"opacity", p.opacity},
                        {"opacity_group", p.opacity_group}});
    } else {
      text << "path " << i << ": id=" << (p.id.empty() ? "-" : p.id) << " element=" << p.element;
      if (!p.groups.empty()) text << " groups=" << join_groups(p.groups);
      text << " contours=" << p.contours.size() << " segments=" << segs << " points=" << p.point_count()
           << " bbox=" << box_text(b) << " fill=" << describe(p.fill) << " stroke=" << describe(p.stroke);
      if (p.stroke.kind != svg::Paint::Kind::None) text << " stroke-width=" << p.stroke_style.width;
      if (p.opacity < 1) text << " opacity=" << p.opacity;
      if (p.opacity_group >= 0) text << " opacity-group=" << p.opacity_group;
      text << "\n";
    }
  }
  if (json) {
    nlohmann::json j = {{"file", input},
                        {"width", scene.width},
                        {"height", scene.height},
                        {"paths", jpaths},
                        {"opacity_groups", nlohmann::json::array()},
                        {"totals", {{"paths", scene.paths.size()}, {"contours", contours}, {"segments", segments},
                                    {"points", points}}},
                        {"bbox", box_json(all)},
                        {"warnings", scene.warnings}};
    for (const auto& g : scene.opacity_groups) {
      const char* role = g.role == svg::OpacityGroup::Role::Content     ? "content"
                         : g.role == svg::OpacityGroup::Role::MaskAlpha ? "mask-alpha"
                                                                        : "mask-luminance";
      nlohmann::json og{{"id", g.id}, {"opacity", g.opacity}, {"parent", g.parent}, {"role", role}};
      if (g.filter >= 0 && g.filter < static_cast<int>(scene.filters.size())) {
        static const char* const kTypes[] = {"feGaussianBlur", "feOffset",      "feFlood", "feMerge",
                                             "feComposite",    "feColorMatrix", "feBlend"};
        nlohmann::json prims = nlohmann::json::array();
        for (const auto& p : scene.filters[static_cast<size_t>(g.filter)].primitives)
          prims.push_back(kTypes[static_cast<int>(p.type)]);
        og["filter"] = {{"id", scene.filters[static_cast<size_t>(g.filter)].id}, {"primitives", prims}};
      }
      j["opacity_groups"].push_back(std::move(og));
    }
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::cout << "file: " << input << "\n"
            << "size: " << scene.width << " x " << scene.height << " px\n"
            << text.str() << "opacity groups: " << scene.opacity_groups.size() << " (of them masks: "
            << std::count_if(scene.opacity_groups.begin(), scene.opacity_groups.end(),
                             [](const svg::OpacityGroup& g) { return g.role != svg::OpacityGroup::Role::Content; })
            << ", filtered: "
            << std::count_if(scene.opacity_groups.begin(), scene.opacity_groups.end(),
                             [](const svg::OpacityGroup& g) { return g.filter >= 0; })
            << ")\n"
            << "totals: paths=" << scene.paths.size() << " contours=" << contours << " segments=" << segments
            << " points=" << points << "\n"
            << "bbox: " << box_text(all) << "\n"
            << "warnings: " << scene.warnings.size() << "\n";
  for (const auto& w : scene.warnings) std::cout << "  " << w << "\n";
}

}  // namespace

void add_inspect_command(CLI::App& app) {
  auto input = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand("inspect", "show the paths, points, paints and warnings of an SVG");
  cmd->add_option("input", *input, "SVG file")->required();
  cmd->add_flag("--json", *json, "print JSON instead of text");
  cmd->callback([input, json] { run_inspect(*input, *json); });
}

}  // namespace aniclipart::cli
