#include "studio/projects.h"

#include <ATen/ATen.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <filesystem>

#include "aniclipart/anim/deformer.h"
#include "aniclipart/anim/rigged.h"
#include "aniclipart/core/atomic_file.h"
#include "aniclipart/core/error.h"
#include "aniclipart/deform/warp_scene.h"
#include "aniclipart/imageio/png.h"
#include "aniclipart/raster/render.h"
#include "aniclipart/rig/bitmap.h"
#include "aniclipart/rig/rig_input.h"
#include "aniclipart/rig/rig_json.h"
#include "aniclipart/svg/write_svg.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace aniclipart::studio {

namespace {

constexpr double kCanvas = 256;

bool is_png_bytes(const std::string& b) { return b.size() >= 8 && b.compare(0, 8, "\x89PNG\r\n\x1a\n", 8) == 0; }

bool looks_like_svg(const std::string& b) {
  const std::string head = b.substr(0, 4096);
  return head.find("<svg") != std::string::npos;
}

std::string now_iso() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

std::string base64(const std::string& bytes) {
  static const char* abc = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const uint32_t v = (uint8_t(bytes[i]) << 16) | (uint8_t(bytes[i + 1]) << 8) | uint8_t(bytes[i + 2]);
    for (int s : {18, 12, 6, 0}) out += abc[(v >> s) & 63];
  }
  if (i + 1 == bytes.size()) {
    const uint32_t v = uint8_t(bytes[i]) << 16;
    out += abc[(v >> 18) & 63], out += abc[(v >> 12) & 63], out += "==";
  } else if (i + 2 == bytes.size()) {
    const uint32_t v = (uint8_t(bytes[i]) << 16) | (uint8_t(bytes[i + 1]) << 8);
    out += abc[(v >> 18) & 63], out += abc[(v >> 12) & 63], out += abc[(v >> 6) & 63], out += '=';
  }
  return out;
}

json point(const svg::Vec2& p) { return json::array({p.x, p.y}); }

json settings_json(const RigSettings& s) {
  return {{"template", s.rig_template}, {"max_area", s.max_area}, {"min_angle", s.min_angle}, {"rho", s.rho}};
}

// The rig's JSON view for the page: keypoints, names, bones, template, layer meshes, warnings, notes.
json rig_view(const rig::Rig& r) {
  json kp = json::array(), bones = json::array(), layers = json::array(), names = json::array();
  for (const auto& p : r.keypoints) kp.push_back(point(p));
  for (size_t k = 0; k < r.keypoints.size(); ++k)
    names.push_back(k < r.keypoint_names.size() ? r.keypoint_names[k] : std::string());
  for (const auto& b : r.bones) bones.push_back({b[0], b[1]});
  for (const auto& l : r.layers) {
    json v = json::array(), f = json::array();
    for (const auto& p : l.mesh.vertices) v.push_back(point(p));
    for (const auto& t : l.mesh.triangles) f.push_back({t[0], t[1], t[2]});
    layers.push_back({{"name", l.name}, {"vertices", std::move(v)}, {"faces", std::move(f)}});
  }
  return {{"keypoints", std::move(kp)}, {"names", std::move(names)}, {"bones", std::move(bones)},
          {"template", r.rig_template},  {"layers", std::move(layers)},  {"warnings", r.warnings},
          {"notes", r.notes}};
}

}  // namespace

// The deformers of one rig.json, built on the first pose request and reused while the rig is unchanged.
struct ProjectStore::PoseState {
  std::string rig_json;
  anim::RiggedClipart rigged;
  std::map<std::string, anim::Deformer> deformers;  // "arap", "lbs"
  std::mutex mu;
};

std::mutex& ProjectStore::project_mutex(const std::string& id) {
  std::lock_guard<std::mutex> lock(mu_);
  auto& m = locks_[id];
  if (!m) m = std::make_unique<std::mutex>();
  return *m;
}

fs::path ProjectStore::existing_dir(const std::string& id) const {
  const fs::path dir = ws_.project_dir(id);
  std::error_code ec;
  if (!fs::is_regular_file(dir / "project.json", ec)) throw NotFound("no project " + id);
  return dir;
}

std::string ProjectStore::source_path(const std::string& id) const {
  const fs::path dir = existing_dir(id);
  const json meta = json::parse(core::read_file((dir / "project.json").string()));
  return (dir / (meta.at("kind").get<std::string>() == "png" ? "source.png" : "source.svg")).string();
}

std::string ProjectStore::rig_path(const std::string& id) const { return (existing_dir(id) / "rig.json").string(); }

json ProjectStore::create(const std::string& bytes, const std::string& raw_name) {
  const std::string name = display_name(raw_name);
  if (bytes.empty()) throw input_error(name, "the file is empty");
  const bool png = is_png_bytes(bytes);
  if (!png && !looks_like_svg(bytes))
    throw input_error(name, "not an SVG or PNG file (no <svg> element and no PNG signature)");
  const std::string id = new_id('p');
  const fs::path dir = ws_.project_dir(id);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw input_error(dir.string(), "cannot create the project folder: " + ec.message());
  try {
    core::write_file_atomic((dir / (png ? "source.png" : "source.svg")).string(), bytes);
    const json meta{{"format", "aniclipart-studio-project"}, {"id", id},   {"name", name},
                    {"kind", png ? "png" : "svg"},           {"created", now_iso()},
                    {"settings", settings_json(RigSettings{})}};
    core::write_file_atomic((dir / "project.json").string(), meta.dump(2) + "\n");
    rig(id, RigSettings{}, std::nullopt);
  } catch (const Error& e) {
    fs::remove_all(dir, ec);
    // Name the upload, not the workspace file the message may mention.
    std::string what = e.what();
    const std::string src = (dir / (png ? "source.png" : "source.svg")).string();
    for (size_t at; (at = what.find(src)) != std::string::npos;) what.replace(at, src.size(), name);
    throw Error(e.kind(), what);
  }
  return view(id);
}

json ProjectStore::list() const {
  std::vector<std::pair<std::string, json>> items;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(ws_.projects_root(), ec)) {
    const std::string id = e.path().filename().string();
    if (!valid_id(id, 'p')) continue;
    try {
      const json meta = json::parse(core::read_file((e.path() / "project.json").string()));
      items.emplace_back(meta.value("created", ""), json{{"id", id}, {"name", meta.value("name", "")},
                                                         {"kind", meta.value("kind", "svg")}});
    } catch (const std::exception&) {
      continue;  // a half-made or foreign folder
    }
  }
  std::sort(items.begin(), items.end(), [](const auto& a, const auto& b) {
    return a.first != b.first ? a.first > b.first : a.second["id"] < b.second["id"];
  });
  json out = json::array();
  for (auto& [created, j] : items) out.push_back(std::move(j));
  return {{"projects", std::move(out)}};
}

json ProjectStore::view(const std::string& id) const {
  const fs::path dir = existing_dir(id);
  const json meta = json::parse(core::read_file((dir / "project.json").string()));
  const std::string rig_file = (dir / "rig.json").string();
  const rig::Rig r = rig::rig_from_json(core::read_file(rig_file), rig_file);
  json v{{"id", id},
         {"name", meta.value("name", "")},
         {"kind", meta.value("kind", "svg")},
         {"canvas", r.width > 0 ? r.width : kCanvas},
         {"settings", meta.value("settings", settings_json(RigSettings{}))},
         {"rig", rig_view(r)}};
  if (rig::is_bitmap_rig(r)) {
    const double s = r.bitmap.texture_scale;
    v["image_rect"] = {-r.bitmap.texture_offset_x / s, -r.bitmap.texture_offset_y / s, r.bitmap.image.width / s,
                       r.bitmap.image.height / s};
  }
  return v;
}

std::string ProjectStore::source(const std::string& id, std::string& content_type) const {
  const fs::path dir = existing_dir(id);
  const json meta = json::parse(core::read_file((dir / "project.json").string()));
  if (meta.value("kind", "svg") == "png") {
    content_type = "image/png";
    return core::read_file((dir / "source.png").string());
  }
  // The normalized scene the rig was made from: the same canvas coordinates as the keypoints.
  const std::string rig_file = (dir / "rig.json").string();
  const json rig_doc = json::parse(core::read_file(rig_file));
  content_type = "image/svg+xml";
  return rig_doc.value("scene_svg", std::string());
}

json ProjectStore::rig(const std::string& id, const RigSettings& settings, const std::optional<EditedRig>& edited) {
  std::lock_guard<std::mutex> lock(project_mutex(id));
  const fs::path dir = existing_dir(id);
  json meta = json::parse(core::read_file((dir / "project.json").string()));
  const bool png = meta.value("kind", "svg") == "png";
  rig::RigInputOptions o;
  o.rig_template = rig::rig_template_from_name(settings.rig_template);
  if (!(settings.max_area > 0 && settings.max_area <= 10000))
    throw usage_error("max_area must be in (0, 10000] canvas px², got " + std::to_string(settings.max_area));
  if (!(settings.min_angle >= 1 && settings.min_angle <= 30))
    throw usage_error("min_angle must be in [1, 30] degrees, got " + std::to_string(settings.min_angle));
  if (!(settings.rho > 0 && settings.rho <= 10)) throw usage_error("rho must be in (0, 10]");
  o.max_area = settings.max_area;
  o.min_angle = settings.min_angle;
  o.rho = settings.rho;
  o.canvas = kCanvas;
  o.subdivide = !png;  // as animate rigs an SVG (the official need_subdivide)
  if (edited) {
    if (edited->keypoints.size() < 2) throw input_error("rig", "a rig needs at least 2 keypoints");
    if (edited->keypoints.size() > 200) throw input_error("rig", "at most 200 keypoints");
    if (!edited->names.empty() && edited->names.size() != edited->keypoints.size())
      throw input_error("rig", "names must have one entry per keypoint");
    rig::KeypointInput k;
    k.keypoints = edited->keypoints;
    k.bones = edited->bones;
    k.names = edited->names;
    for (const auto& b : k.bones)
      if (b[0] < 0 || b[1] < 0 || b[0] >= static_cast<int>(k.keypoints.size()) ||
          b[1] >= static_cast<int>(k.keypoints.size()) || b[0] == b[1])
        throw input_error("rig", "a bone joins keypoints that do not exist");
    for (const auto& p : k.keypoints)
      if (!std::isfinite(p.x) || !std::isfinite(p.y)) throw input_error("rig", "keypoints must be finite numbers");
    o.canvas_keypoints = std::move(k);
  }
  const std::string src = (dir / (png ? "source.png" : "source.svg")).string();
  const rig::RiggedInput in = rig::rig_input_file(src, o);
  core::write_file_atomic((dir / "rig.json").string(), rig::rig_to_json(in.rig, in.scene_svg));
  meta["settings"] = settings_json(settings);
  core::write_file_atomic((dir / "project.json").string(), meta.dump(2) + "\n");
  warm_pose(id);  // the ARAP factorisation now, so that every pose request answers in a few ms
  return view(id);
}

std::string ProjectStore::rig_json(const std::string& id) const {
  return core::read_file((existing_dir(id) / "rig.json").string());
}

json ProjectStore::put_rig_json(const std::string& id, const std::string& text) {
  std::lock_guard<std::mutex> lock(project_mutex(id));
  const fs::path dir = existing_dir(id);
  const json meta = json::parse(core::read_file((dir / "project.json").string()));
  const anim::RiggedClipart rigged = anim::rigged_from_json(text, "rig.json");  // validates, as animate --rig
  const bool png = meta.value("kind", "svg") == "png";
  if (rig::is_bitmap_rig(rigged.rig) != png)
    throw input_error("rig.json", std::string("this rig is of ") + (png ? "an SVG" : "a PNG") +
                                      " clipart, but the project's clipart is " + (png ? "a PNG" : "an SVG"));
  core::write_file_atomic((dir / "rig.json").string(), text);
  warm_pose(id);
  return view(id);
}

std::shared_ptr<ProjectStore::PoseState> ProjectStore::pose_state(const std::string& id, const std::string& text) {
  std::lock_guard<std::mutex> lock(mu_);
  auto& slot = poses_[id];
  if (!slot || slot->rig_json != text) {
    auto fresh = std::make_shared<PoseState>();
    fresh->rig_json = text;
    fresh->rigged = anim::rigged_from_json(text, "rig.json");
    slot = fresh;
  }
  return slot;
}

void ProjectStore::warm_pose(const std::string& id) {
  const std::shared_ptr<PoseState> state = pose_state(id, rig_json(id));
  std::lock_guard<std::mutex> lock(state->mu);
  if (!state->deformers.count("arap"))
    state->deformers.emplace("arap", anim::make_deformer(state->rigged, anim::DeformMethod::Arap, 3000, "rig.json"));
}

json ProjectStore::pose(const std::string& id, const std::vector<svg::Vec2>& keypoints, const std::string& method) {
  const auto t0 = std::chrono::steady_clock::now();
  const anim::DeformMethod m = anim::parse_deform_method(method, "method");
  if (m == anim::DeformMethod::None) throw usage_error("method must be arap or lbs");
  const std::shared_ptr<PoseState> state = pose_state(id, rig_json(id));
  std::lock_guard<std::mutex> lock(state->mu);
  const rig::Rig& r = state->rigged.rig;
  if (keypoints.size() != r.keypoints.size())
    throw input_error("pose", str_cat("expected ", r.keypoints.size(), " keypoints, got ", keypoints.size()));
  for (const auto& p : keypoints)
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || std::abs(p.x) > 1e5 || std::abs(p.y) > 1e5)
      throw input_error("pose", "keypoints must be finite canvas coordinates");
  auto it = state->deformers.find(method);
  if (it == state->deformers.end())
    it = state->deformers.emplace(method, anim::make_deformer(state->rigged, m, 3000, "rig.json")).first;
  at::Tensor k = at::empty({1, static_cast<int64_t>(keypoints.size()), 2}, at::kDouble);
  for (size_t i = 0; i < keypoints.size(); ++i) {
    k[0][static_cast<int64_t>(i)][0] = keypoints[i].x;
    k[0][static_cast<int64_t>(i)][1] = keypoints[i].y;
  }
  at::NoGradGuard no_grad;
  const std::vector<at::Tensor> layers = anim::deform_layers(it->second, k);  // per layer [1, V, 2]
  json out;
  json lv = json::array();
  for (const auto& l : layers) {
    const at::Tensor v = l[0].contiguous();
    const double* d = v.data_ptr<double>();
    json verts = json::array();
    for (int64_t i = 0; i < v.size(0); ++i) verts.push_back({d[2 * i], d[2 * i + 1]});
    lv.push_back({{"vertices", std::move(verts)}});
  }
  out["layers"] = std::move(lv);
  if (rig::is_bitmap_rig(r)) {
    const at::Tensor frame = rig::render_bitmap_frames(r, layers.at(0).to(at::kFloat), 1.0)[0];  // [H, W, 4]
    const at::Tensor rgba = raster::to_straight_rgba8(frame).contiguous();
    imageio::ImageRgba8 img;
    img.width = static_cast<int>(rgba.size(1)), img.height = static_cast<int>(rgba.size(0));
    img.pixels.assign(rgba.data_ptr<uint8_t>(), rgba.data_ptr<uint8_t>() + rgba.numel());
    out["png"] = "data:image/png;base64," + base64(imageio::encode_png(img));
  } else {
    const at::Tensor points = anim::layer_vertices_to_scene_points(it->second, layers);  // [1, P, 2]
    out["svg"] = svg::write_svg(deform::warp_scene(state->rigged.scene, points).at(0));
  }
  out["ms"] = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace aniclipart::studio
