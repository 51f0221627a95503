// anim.json: reading, writing and validating the animation file.
#include "aniclipart/anim/animation.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <functional>
#include <vector>

#include "aniclipart/core/atomic_file.h"
#include "aniclipart/core/error.h"
#include "aniclipart/motion/loop_schedule.h"
#include "aniclipart/rig/rig_json.h"
#include "aniclipart/svg/parse_color.h"

namespace aniclipart::anim {
namespace {

using json = nlohmann::json;

constexpr const char* kFormat = "aniclipart-animation";
constexpr int kVersion = 1;
// Playback renders and holds every frame: 10,000 frames is 7 minutes at 24 fps (and 2.6 GB at 256²).
constexpr int64_t kMaxFrames = 10000;

// A trajectory as three levels of nested JSON arrays.
json trajectory_to_json(const Trajectory& t) {
  json a = json::array();
  for (int64_t i = 0; i < t.size(0); ++i) {
    json b = json::array();
    for (int64_t j = 0; j < t.size(1); ++j) {
      json c = json::array();
      for (int64_t k = 0; k < t.size(2); ++k) c.push_back(t.at(i, j, k));
      b.push_back(std::move(c));
    }
    a.push_back(std::move(b));
  }
  return a;
}

// Three levels of nested arrays of finite numbers with rectangular sizes → Trajectory.
Trajectory trajectory_from_json(const json& j, const std::string& file, const std::string& field) {
  constexpr int rank = 3;
  Trajectory t;
  const json* cur = &j;
  for (int r = 0; r < rank; ++r) {
    if (!cur->is_array() || cur->empty())
      throw input_error(file, str_cat("\"", field, "\" must be a non-empty ", rank, "-level array of numbers"));
    t.shape[r] = static_cast<int64_t>(cur->size());
    cur = &(*cur)[0];
  }
  t.values.reserve(static_cast<size_t>(t.shape[0] * t.shape[1] * t.shape[2]));
  std::function<void(const json&, int)> walk = [&](const json& node, int level) {
    if (level == rank) {
      if (!node.is_number()) throw input_error(file, str_cat("\"", field, "\" holds a value that is not a number"));
      const double v = node.get<double>();
      if (!std::isfinite(v)) throw input_error(file, str_cat("\"", field, "\" holds a non-finite number"));
      t.values.push_back(v);
      return;
    }
    if (!node.is_array() || static_cast<int64_t>(node.size()) != t.shape[level])
      throw input_error(file, str_cat("\"", field, "\" is not rectangular: expected ", t.shape[level],
                                      " entries at level ", level));
    for (const auto& e : node) walk(e, level + 1);
  };
  walk(j, 0);
  return t;
}

std::string color_hex(const svg::Rgba& c) {
  auto byte = [](float v) { return static_cast<int>(std::lround(std::min(1.f, std::max(0.f, v)) * 255)); };
  char buf[16];
  if (c.a >= 1)
    std::snprintf(buf, sizeof buf, "#%02x%02x%02x", byte(c.r), byte(c.g), byte(c.b));
  else
    std::snprintf(buf, sizeof buf, "#%02x%02x%02x%02x", byte(c.r), byte(c.g), byte(c.b), byte(c.a));
  return buf;
}

TrajectoryKind parse_kind(const std::string& s, const std::string& file) {
  if (s == "bezier") return TrajectoryKind::Bezier;
  if (s == "poses") return TrajectoryKind::Poses;
  if (s == "frames") return TrajectoryKind::Frames;
  if (s == "points") return TrajectoryKind::Points;
  throw input_error(file, str_cat("trajectories.kind must be bezier, poses, frames or points, got \"", s, "\""));
}

const json& field(const json& j, const char* name, const std::string& file, const char* where = "") {
  if (!j.contains(name)) throw input_error(file, str_cat("missing \"", where, name, "\""));
  return j[name];
}

double number(const json& j, const char* name, const std::string& file, const char* where = "") {
  const json& v = field(j, name, file, where);
  if (!v.is_number() || !std::isfinite(v.get<double>()))
    throw input_error(file, str_cat("\"", where, name, "\" must be a finite number"));
  return v.get<double>();
}

}  // namespace

DeformMethod parse_deform_method(const std::string& name, const std::string& what) {
  if (name == "arap") return DeformMethod::Arap;
  if (name == "lbs") return DeformMethod::Lbs;
  if (name == "none") return DeformMethod::None;
  throw usage_error(str_cat(what, " must be arap, lbs or none, got \"", name, "\""));
}

std::string deform_method_name(DeformMethod method) {
  switch (method) {
    case DeformMethod::Arap: return "arap";
    case DeformMethod::Lbs: return "lbs";
    case DeformMethod::None: return "none";
  }
  return "arap";
}

std::string trajectory_kind_name(TrajectoryKind kind) {
  switch (kind) {
    case TrajectoryKind::Bezier: return "bezier";
    case TrajectoryKind::Poses: return "poses";
    case TrajectoryKind::Frames: return "frames";
    case TrajectoryKind::Points: return "points";
  }
  return "bezier";
}

void validate_animation(const Animation& a, const std::string& file) {
  if (!(a.width > 0) || !(a.height > 0) || !std::isfinite(a.width) || !std::isfinite(a.height))
    throw input_error(file, "canvas size must be positive and finite");
  if (a.frames < 1 || a.frames > kMaxFrames)
    throw input_error(file, str_cat("frames must be between 1 and ", kMaxFrames, ", got ", a.frames));
  if (!(a.fps > 0) || !std::isfinite(a.fps)) throw input_error(file, "fps must be a positive number");
  if (!(a.handle_weight > 0) || !std::isfinite(a.handle_weight))
    throw input_error(file, "deformation.handle_weight must be positive and finite");
  if (a.trajectory.empty() || a.trajectory.values.size() != static_cast<size_t>(a.trajectory.size(0) * a.trajectory.size(1) * a.trajectory.size(2)))
    throw input_error(file, "the animation has no trajectories (or their values do not fill their shape)");
  if (a.kind != TrajectoryKind::Frames) {
    if (a.loop_count < 0 || a.frames < 2 * a.loop_count)
      throw input_error(file, str_cat("loop_count ", a.loop_count, " needs at least ", 2 * a.loop_count,
                                      " frames; the animation has ", a.frames));
  }
  const rig::Rig r = rig::rig_from_json(a.rig_json, file + " (rig)");
  const int64_t k = static_cast<int64_t>(r.keypoints.size());
  const Trajectory& t = a.trajectory;
  const int64_t q = a.kind == TrajectoryKind::Frames ? a.frames : motion::loop_schedule(a.frames, a.loop_count).num_poses;
  auto shape_error = [&](const std::string& expected) {
    return input_error(file, str_cat("trajectories (", trajectory_kind_name(a.kind), ") must have shape ", expected,
                                     ", got [", t.size(0), ", ", t.size(1), ", ", t.size(2), "]"));
  };
  switch (a.kind) {
    case TrajectoryKind::Bezier:
      if (t.size(0) != k || t.size(1) < 2 || t.size(2) != 2) throw shape_error(str_cat("[", k, ", n+1 >= 2, 2]"));
      break;
    case TrajectoryKind::Poses:
    case TrajectoryKind::Frames:
      if (t.size(0) != q || t.size(1) != k || t.size(2) != 2) throw shape_error(str_cat("[", q, ", ", k, ", 2]"));
      break;
    case TrajectoryKind::Points: {
      int64_t p = 0;
      for (const auto& c : r.contours) p += static_cast<int64_t>(c.points.size());
      if (t.size(0) != q || t.size(1) != p || t.size(2) != 2) throw shape_error(str_cat("[", q, ", ", p, ", 2]"));
      if (a.deformation != DeformMethod::None)
        throw input_error(file, "trajectories of kind \"points\" need deformation \"none\"");
      if (rig::is_bitmap_rig(r))
        throw input_error(file, "a bitmap (PNG) rig has no path points: trajectories of kind \"points\" need an SVG rig");
      break;
    }
  }
  if (a.kind != TrajectoryKind::Points && a.deformation == DeformMethod::None)
    throw input_error(file, "deformation \"none\" needs trajectories of kind \"points\"");
}

std::string animation_to_json(const Animation& a) {
  json j;
  j["format"] = kFormat;
  j["version"] = kVersion;
  j["canvas"] = {a.width, a.height};
  j["frames"] = a.frames;
  j["fps"] = a.fps;
  j["loop_count"] = a.loop_count;
  j["background"] = a.background ? json(color_hex(*a.background)) : json(nullptr);
  j["deformation"] = {{"method", deform_method_name(a.deformation)}, {"handle_weight", a.handle_weight}};
  json tr;
  tr["kind"] = trajectory_kind_name(a.kind);
  switch (a.kind) {
    case TrajectoryKind::Bezier:
      tr["order"] = a.trajectory.size(1) - 1;
      tr["pin_start"] = a.pin_start;
      tr["control_points"] = trajectory_to_json(a.trajectory);
      break;
    case TrajectoryKind::Poses: tr["poses"] = trajectory_to_json(a.trajectory); break;
    case TrajectoryKind::Frames: tr["frames"] = trajectory_to_json(a.trajectory); break;
    case TrajectoryKind::Points: tr["poses"] = trajectory_to_json(a.trajectory); break;
  }
  j["trajectories"] = std::move(tr);
  try {
    j["settings"] = json::parse(a.settings_json.empty() ? "{}" : a.settings_json);
    j["rig"] = json::parse(a.rig_json);
  } catch (const json::exception& e) {
    throw Error(ErrorKind::Internal, str_cat("animation_to_json: embedded JSON is invalid: ", e.what()));
  }
  return j.dump(1) + "\n";
}

Animation animation_from_json(const std::string& text, const std::string& file) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    throw input_error(file, str_cat("not valid JSON: ", e.what()));
  }
  if (!j.is_object() || j.value("format", "") != kFormat)
    throw input_error(file, str_cat("not an animation file (expected \"format\": \"", kFormat, "\")"));
  if (!j.contains("version") || !j["version"].is_number_integer() || j["version"].get<int>() != kVersion)
    throw input_error(file, str_cat("unsupported animation file version (this build reads version ", kVersion, ")"));
  Animation a;
  const json& canvas = field(j, "canvas", file);
  if (!canvas.is_array() || canvas.size() != 2 || !canvas[0].is_number() || !canvas[1].is_number())
    throw input_error(file, "\"canvas\" must be [width, height]");
  a.width = canvas[0].get<double>(), a.height = canvas[1].get<double>();
  const json& frames = field(j, "frames", file);
  if (!frames.is_number_integer()) throw input_error(file, "\"frames\" must be an integer");
  a.frames = frames.get<int64_t>();
  a.fps = number(j, "fps", file);
  const json& loops = field(j, "loop_count", file);
  if (!loops.is_number_integer()) throw input_error(file, "\"loop_count\" must be an integer");
  a.loop_count = loops.get<int64_t>();
  const json& bg = field(j, "background", file);
  if (bg.is_null()) {
    a.background.reset();
  } else {
    if (!bg.is_string()) throw input_error(file, "\"background\" must be a colour string or null");
    const auto c = svg::parse_color(bg.get<std::string>());
    if (!c) throw input_error(file, str_cat("\"background\": not a colour: \"", bg.get<std::string>(), "\""));
    a.background = *c;
  }
  const json& def = field(j, "deformation", file);
  if (!def.is_object()) throw input_error(file, "\"deformation\" must be an object");
  const json& method = field(def, "method", file, "deformation.");
  if (!method.is_string()) throw input_error(file, "\"deformation.method\" must be a string");
  try {
    a.deformation = parse_deform_method(method.get<std::string>(), "deformation.method");
  } catch (const Error& e) {
    throw input_error(file, e.what());
  }
  a.handle_weight = number(def, "handle_weight", file, "deformation.");
  const json& tr = field(j, "trajectories", file);
  if (!tr.is_object() || !tr.contains("kind") || !tr["kind"].is_string())
    throw input_error(file, "\"trajectories\" must be an object with a \"kind\"");
  a.kind = parse_kind(tr["kind"].get<std::string>(), file);
  switch (a.kind) {
    case TrajectoryKind::Bezier:
      a.trajectory = trajectory_from_json(field(tr, "control_points", file, "trajectories."), file,
                                      "trajectories.control_points");
      a.pin_start = tr.value("pin_start", true);
      break;
    case TrajectoryKind::Poses:
    case TrajectoryKind::Points:
      a.trajectory = trajectory_from_json(field(tr, "poses", file, "trajectories."), file, "trajectories.poses");
      break;
    case TrajectoryKind::Frames:
      a.trajectory = trajectory_from_json(field(tr, "frames", file, "trajectories."), file, "trajectories.frames");
      break;
  }
  const json& rig = field(j, "rig", file);
  if (!rig.is_object()) throw input_error(file, "\"rig\" must be the rig document (an object)");
  a.rig_json = rig.dump();
  if (j.contains("settings")) {
    if (!j["settings"].is_object()) throw input_error(file, "\"settings\" must be an object");
    a.settings_json = j["settings"].dump();
  }
  validate_animation(a, file);
  return a;
}

Animation read_animation(const std::string& path) { return animation_from_json(core::read_file(path), path); }

void write_animation(const std::string& path, const Animation& anim) {
  validate_animation(anim, path);
  core::write_file_atomic(path, animation_to_json(anim));
}

}  // namespace aniclipart::anim
