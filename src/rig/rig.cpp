// The rigging pipeline: silhouette → keypoints (given, or detected: detect_keypoints.cpp) → grown mesh
// outline → quality mesh with keypoints as vertices → bound path points, per layer.
#include "aniclipart/rig/rig.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

#include "aniclipart/core/error.h"
#include "aniclipart/rig/silhouette.h"
#include "union_find.h"

namespace aniclipart::rig {

namespace {

std::vector<int> all_paths(const svg::Scene& scene) {
  std::vector<int> v(scene.paths.size());
  for (size_t i = 0; i < v.size(); ++i) v[i] = static_cast<int>(i);
  return v;
}

bool mask_empty(const Mask& m) {
  return std::none_of(m.pixels.begin(), m.pixels.end(), [](uint8_t v) { return v != 0; });
}

int polygon_of(const std::vector<OutlinePolygon>& polys, svg::Vec2 p) {
  for (size_t i = 0; i < polys.size(); ++i)
    if (point_in_outline(polys[i], p)) return static_cast<int>(i);
  return -1;
}

// Three points on the long axis of a region (a, deepest point, b), for regions without a skeleton.
// Points are picked on a grid of interior samples, so they lie inside and away from the outline.
std::vector<svg::Vec2> axis_points(const OutlinePolygon& poly, const std::vector<svg::Vec2>& avoid) {
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
  for (const auto& p : poly.outer) x0 = std::min(x0, p.x), y0 = std::min(y0, p.y), x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
  const double step = std::max(std::max(x1 - x0, y1 - y0) / 24.0, 0.05);
  struct Sample { svg::Vec2 p; double depth; };
  std::vector<Sample> samples;
  for (double y = y0 + step / 2; y < y1; y += step)
    for (double x = x0 + step / 2; x < x1; x += step) {
      const svg::Vec2 p{x, y};
      if (!point_in_outline(poly, p)) continue;
      bool clash = false;
      for (const auto& q : avoid) clash = clash || svg::length(p - q) < 1e-3;
      if (!clash) samples.push_back({p, distance_to_outline(poly, p)});
    }
  if (samples.empty()) return {};
  double deepest = 0;
  size_t ic = 0;
  for (size_t i = 0; i < samples.size(); ++i)
    if (samples[i].depth > deepest) deepest = samples[i].depth, ic = i;
  std::vector<svg::Vec2> core;
  for (const auto& s : samples)
    if (s.depth >= 0.5 * deepest) core.push_back(s.p);
  const svg::Vec2 c = samples[ic].p;
  auto farthest = [&](svg::Vec2 from) {
    svg::Vec2 best = from;
    double d = 0;
    for (const auto& p : core)
      if (svg::length(p - from) > d + 1e-9) d = svg::length(p - from), best = p;
    return best;
  };
  const svg::Vec2 a = farthest(c), b = farthest(a);
  std::vector<svg::Vec2> out{c};
  const double min_sep = std::max(step, 0.5);
  if (svg::length(a - c) > min_sep) out.push_back(a);
  if (svg::length(b - c) > min_sep && svg::length(b - a) > min_sep) out.push_back(b);
  return out;
}

// Appends a star of axis points (centre first) to `kp`, with bones from the centre.
void append_axis(const OutlinePolygon& poly, KeypointInput& kp) {
  const auto pts = axis_points(poly, kp.keypoints);
  if (pts.empty()) return;
  const int c = static_cast<int>(kp.keypoints.size());
  kp.keypoints.push_back(pts[0]);
  for (size_t i = 1; i < pts.size(); ++i) {
    kp.bones.push_back({c, static_cast<int>(kp.keypoints.size())});
    kp.keypoints.push_back(pts[i]);
  }
}

struct LayerMesh {
  std::vector<OutlinePolygon> outlines;
  Mesh mesh;
  std::vector<int> keypoint_vertices;
};

// Grows the layer's coverage until every point of `contours` and every keypoint lies strictly inside
// simple outline rings, then traces it.
std::vector<OutlinePolygon> grown_outline(const Mask& silhouette, const std::vector<svg::Contour>& contours,
                                          const std::vector<svg::Contour>& bridges,
                                          const std::vector<svg::Vec2>& keypoints, const RigOptions& o,
                                          const std::string& source) {
  const std::vector<svg::Vec2> pts = contour_points(contours);
  Mask base = silhouette;
  const double eps_px = o.mesh_epsilon * silhouette.scale;
  cover_points(base, contours, keypoints, 1.0);
  cover_points(base, bridges, {}, 1.0);
  for (int attempt = 0; attempt < 8; ++attempt) {
    const int r = static_cast<int>(std::ceil(eps_px)) + 2 + 2 * attempt;
    const Mask grown = close_mask(dilate_mask(base, r), 2);
    std::vector<OutlinePolygon> polys = trace_outlines(grown, o.mesh_epsilon, 0.0, o.min_region_area);
    bool ok = !polys.empty() && outlines_are_simple(polys);
    for (size_t i = 0; ok && i < pts.size(); ++i) {
      const int k = polygon_of(polys, pts[i]);
      ok = k >= 0 && distance_to_outline(polys[k], pts[i]) > 1e-3;
    }
    for (size_t i = 0; ok && i < keypoints.size(); ++i) {
      const int k = polygon_of(polys, keypoints[i]);
      ok = k >= 0 && distance_to_outline(polys[k], keypoints[i]) > 1e-3;
    }
    if (ok) return polys;
  }
  throw input_error(source, "could not grow a simple outline around every path point (self-touching outline?)");
}

// Validates given keypoints and bones: finite, no duplicates, bones between distinct keypoints.
void check_given_keypoints(const KeypointInput& given, const std::string& source) {
  const int k = static_cast<int>(given.keypoints.size());
  for (int i = 0; i < k; ++i) {
    const svg::Vec2 p = given.keypoints[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y))
      throw input_error(source, str_cat("keypoint ", i, " is not a finite point"));
    for (int j = 0; j < i; ++j)
      if (svg::length(p - given.keypoints[j]) < 1e-6)
        throw input_error(source, str_cat("keypoints ", j, " and ", i, " are duplicates at (", p.x, ", ", p.y, ")"));
  }
  for (const auto& b : given.bones)
    if (b[0] < 0 || b[1] < 0 || b[0] >= k || b[1] >= k || b[0] == b[1])
      throw input_error(source, str_cat("bone (", b[0], ", ", b[1], ") is not a pair of distinct keypoint indices in [0, ",
                                        k, ")"));
}

// Appends one layer's detected keypoints, bones, names and notes to the rig. The rig's template is
// "human" when any layer used the person template.
void append_detected(const KeypointInput& kp, const std::string& where, Rig& rig, RigLayer& layer) {
  const int base = static_cast<int>(rig.keypoints.size());
  const bool named = !kp.names.empty() || !rig.keypoint_names.empty();
  if (named) rig.keypoint_names.resize(rig.keypoints.size());
  for (size_t i = 0; i < kp.keypoints.size(); ++i) {
    layer.keypoint_indices.push_back(static_cast<int>(rig.keypoints.size()));
    rig.keypoints.push_back(kp.keypoints[i]);
    if (named) rig.keypoint_names.push_back(kp.names.empty() ? std::string() : kp.names[i]);
  }
  for (const auto& b : kp.bones) rig.bones.push_back({b[0] + base, b[1] + base});
  if (kp.rig_template == "human" || rig.rig_template.empty()) rig.rig_template = kp.rig_template;
  for (const auto& n : kp.notes) rig.notes.push_back(where + n);
  for (const auto& w : kp.warnings) rig.warnings.push_back(where + w);
}

// Automatic rigs: the keypoints of one mesh part form one tree. Parts the outline growth merged (two
// silhouette parts closer than the dilation) or bridged carry one tree each; they are joined by a
// bone between their closest keypoints.
void join_trees_per_part(const std::vector<OutlinePolygon>& outlines, const RigLayer& layer, Rig& rig) {
  const size_t n = layer.keypoint_indices.size();
  std::vector<int> local(rig.keypoints.size(), -1);
  for (size_t i = 0; i < n; ++i) local[layer.keypoint_indices[i]] = static_cast<int>(i);
  UnionFind trees(n);
  for (const auto& b : rig.bones)
    if (local[b[0]] >= 0 && local[b[1]] >= 0) trees.unite(local[b[0]], local[b[1]]);
  std::vector<int> part(n, -1);
  for (size_t i = 0; i < n; ++i) part[i] = polygon_of(outlines, rig.keypoints[layer.keypoint_indices[i]]);
  struct Link { double length; int a, b; };
  std::vector<Link> links;
  for (size_t i = 0; i < n; ++i)
    for (size_t j = i + 1; j < n; ++j)
      if (part[i] >= 0 && part[i] == part[j] && trees.find(static_cast<int>(i)) != trees.find(static_cast<int>(j)))
        links.push_back({svg::length(rig.keypoints[layer.keypoint_indices[i]] - rig.keypoints[layer.keypoint_indices[j]]),
                         static_cast<int>(i), static_cast<int>(j)});
  std::sort(links.begin(), links.end(), [](const Link& l, const Link& r) {
    return l.length != r.length ? l.length < r.length : std::tie(l.a, l.b) < std::tie(r.a, r.b);
  });
  for (const auto& l : links) {
    if (!trees.unite(l.a, l.b)) continue;
    const int ka = layer.keypoint_indices[l.a], kb = layer.keypoint_indices[l.b];
    rig.bones.push_back({std::min(ka, kb), std::max(ka, kb)});
  }
}

// Outline (grown around `contours` and the handles, parts with fewer than two handles bridged or
// given their own axis handles) and quality mesh of one layer with its handles as vertices.
// Appends automatic extra handles to rig.keypoints / rig.bones / layer.keypoint_indices.
void mesh_layer(const Mask& mask, const std::vector<svg::Contour>& contours, std::vector<svg::Vec2>& handles,
                bool given, const std::string& where, const RigOptions& o, const std::string& source, Rig& rig,
                RigLayer& layer) {
  // Mesh parts holding fewer than two handles are tied to the nearest part that holds two or more
  // by a bridge (ARAP's similarity step needs two handles per connected part).
  std::vector<svg::Contour> bridges;
  std::vector<OutlinePolygon> outlines;
  for (int round = 0;; ++round) {
    outlines = grown_outline(mask, contours, bridges, handles, o, source);
    std::vector<int> lacking, rich;
    for (size_t pi = 0; pi < outlines.size(); ++pi) {
      int inside = 0;
      for (const auto& h : handles) inside += point_in_outline(outlines[pi], h);
      (inside >= 2 ? rich : lacking).push_back(static_cast<int>(pi));
    }
    if (lacking.empty()) break;
    if (round >= 3 || rich.empty()) {
      if (!given) {
        // Nothing to tie to: give each part its own axis handles.
        KeypointInput extra;
        extra.keypoints = handles;
        for (int pi : lacking) append_axis(outlines[pi], extra);
        const int base = static_cast<int>(rig.keypoints.size()) - static_cast<int>(handles.size());
        for (size_t i = handles.size(); i < extra.keypoints.size(); ++i) {
          layer.keypoint_indices.push_back(static_cast<int>(rig.keypoints.size()));
          rig.keypoints.push_back(extra.keypoints[i]);
        }
        for (const auto& b : extra.bones) rig.bones.push_back({b[0] + base, b[1] + base});
        handles = extra.keypoints;
      } else {
        for (int pi : lacking)
          rig.warnings.push_back(where + str_cat("mesh part ", pi, " holds fewer than two keypoints; it cannot be posed rigidly"));
      }
      break;
    }
    for (int pi : lacking) {
      double best = std::numeric_limits<double>::infinity();
      svg::Vec2 pa, pb;
      for (const auto& u : outlines[pi].outer)
        for (int ri : rich)
          for (const auto& v : outlines[ri].outer)
            if (svg::length(u - v) < best) best = svg::length(u - v), pa = u, pb = v;
      svg::Contour bridge;
      bridge.points = {pa, pa + (1.0 / 3) * (pb - pa), pa + (2.0 / 3) * (pb - pa), pb};
      bridges.push_back(bridge);
    }
    rig.warnings.push_back(where + str_cat(lacking.size(), " mesh part(s) with fewer than two keypoints tied to a neighbour"));
  }
  if (!given) join_trees_per_part(outlines, layer, rig);
  TriangulateOptions to;
  to.min_angle = o.min_angle;
  to.max_area = o.max_area;
  try {
    layer.mesh = triangulate_outlines(outlines, handles, to, &layer.keypoint_vertices);
  } catch (const Error& e) {
    throw input_error(source, where + e.what());
  }
  double worst = 180;
  for (int t = 0; t < static_cast<int>(layer.mesh.triangles.size()); ++t)
    worst = std::min(worst, triangle_min_angle(layer.mesh, t));
  if (worst < o.min_angle - 1e-6)
    rig.warnings.push_back(where + str_cat("smallest mesh angle is ", worst, "°, below the requested ", o.min_angle,
                                           "° (CGAL's refinement guarantees up to 20.7°)"));
}

}  // namespace

std::vector<svg::Vec2> contour_points(const std::vector<svg::Contour>& contours) {
  std::vector<svg::Vec2> pts;
  for (const auto& c : contours) pts.insert(pts.end(), c.points.begin(), c.points.end());
  return pts;
}

Rig rig_scene(const svg::Scene& scene, const RigOptions& o, const KeypointInput* given,
              const std::vector<LayerSpec>& layer_specs, const std::string& source) {
  ANICLIPART_CHECK(o.rho >= 0 && o.rho < 10, "rho must be in [0, 10), got ", o.rho);
  ANICLIPART_CHECK(o.raster_scale >= 0.5 && o.raster_scale <= 8, "raster scale must be in [0.5, 8], got ",
                   o.raster_scale);
  if (scene.paths.empty()) throw input_error(source, "the clipart has no paths to rig");
  if (!(scene.width > 0 && scene.height > 0)) throw input_error(source, "the clipart has no canvas size");
  // Points far outside the canvas (a wrong viewBox, stray control points) would make the mesh huge.
  const double reach = 4 * std::max(scene.width, scene.height);
  for (const auto& path : scene.paths)
    for (const auto& c : path.contours)
      for (const auto& p : c.points)
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || p.x < -reach || p.y < -reach ||
            p.x > scene.width + reach || p.y > scene.height + reach)
          throw input_error(source, str_cat("path point (", p.x, ", ", p.y, ") lies more than 4 canvas sizes outside the ",
                                            scene.width, "×", scene.height, " canvas; check the clipart's viewBox"));
  std::vector<LayerSpec> specs = layer_specs;
  if (specs.empty()) specs.push_back({"all", all_paths(scene), {}});
  check_layers(specs, static_cast<int>(scene.paths.size()),
               given ? static_cast<int>(given->keypoints.size()) : -1, source);
  Rig rig;
  rig.width = scene.width;
  rig.height = scene.height;
  rig.min_angle = o.min_angle;
  rig.max_area = o.max_area;
  rig.automatic = given == nullptr;
  rig.subdivided = o.subdivide;
  if (given) {
    check_given_keypoints(*given, source);
    rig.keypoints = given->keypoints;
    rig.bones = given->bones;
    rig.keypoint_names = given->names;
    rig.rig_template = given->rig_template == "pose" ? "pose" : "given";
  } else {
    rig.rig_template.clear();
  }
  SilhouetteOptions so;
  so.scale = o.raster_scale;
  std::vector<std::vector<svg::Contour>> path_contours(scene.paths.size());
  std::vector<std::vector<PointBinding>> path_bindings(scene.paths.size());
  for (size_t li = 0; li < specs.size(); ++li) {
    const LayerSpec& spec = specs[li];
    const std::string where = specs.size() > 1 ? str_cat("layer ", li, " (", spec.name, "): ") : std::string();
    const Mask mask = render_silhouette(scene, spec.paths, so);
    if (mask_empty(mask))
      throw input_error(source, where + "the silhouette is empty: no path has a visible fill or stroke covering half a pixel");
    RigLayer layer;
    layer.name = spec.name;
    layer.paths = spec.paths;
    // This layer's handles.
    if (!given) {
      KeypointInput kp = keypoints_from_mask(mask, o);
      if (kp.keypoints.empty()) throw input_error(source, where + "no keypoint could be placed in the silhouette");
      append_detected(kp, where, rig, layer);
    } else if (!spec.keypoint_indices.empty()) {
      layer.keypoint_indices = spec.keypoint_indices;
    } else {
      for (size_t i = 0; i < rig.keypoints.size(); ++i)
        if (specs.size() == 1 || distance_to_foreground(mask, rig.keypoints[i]) <= o.keypoint_tolerance)
          layer.keypoint_indices.push_back(static_cast<int>(i));
    }
    std::vector<svg::Vec2> handles;
    for (int i : layer.keypoint_indices) {
      const svg::Vec2 p = rig.keypoints[i];
      if (given) {
        const double d = distance_to_foreground(mask, p);
        if (d > o.keypoint_tolerance)
          throw input_error(source, where + str_cat("keypoint ", i, " at (", p.x, ", ", p.y, ") lies ", d,
                                                    " px outside the shape (tolerance ", o.keypoint_tolerance, " px)"));
      }
      handles.push_back(p);
    }
    std::vector<svg::Contour> contours;
    for (int p : spec.paths) contours.insert(contours.end(), scene.paths[p].contours.begin(), scene.paths[p].contours.end());
    mesh_layer(mask, contours, handles, given != nullptr, where, o, source, rig, layer);
    if (o.subdivide) contours = subdivide_at_mesh_edges(contours, layer.mesh);
    const std::vector<svg::Vec2> pts = contour_points(contours);
    const auto binds = bind_points(layer.mesh, pts, static_cast<int>(li));
    for (size_t i = 0; i < binds.size(); ++i)
      if (binds[i].triangle < 0)
        throw Error(ErrorKind::Internal, str_cat(source, ": ", where, "path point (", pts[i].x, ", ", pts[i].y,
                                                 ") is in no mesh triangle"));
    // Hand this layer's contours and bindings back to their paths.
    size_t ci = 0, bi = 0;
    for (int p : spec.paths) {
      for (size_t k = 0; k < scene.paths[p].contours.size(); ++k, ++ci) {
        path_contours[p].push_back(contours[ci]);
        path_bindings[p].insert(path_bindings[p].end(), binds.begin() + bi, binds.begin() + bi + contours[ci].points.size());
        bi += contours[ci].points.size();
      }
    }
    rig.layers.push_back(std::move(layer));
  }
  if (!rig.keypoint_names.empty()) rig.keypoint_names.resize(rig.keypoints.size());
  for (size_t p = 0; p < scene.paths.size(); ++p) {
    for (const auto& c : path_contours[p]) {
      rig.contours.push_back(c);
      rig.contour_path.push_back(static_cast<int>(p));
    }
    rig.bindings.insert(rig.bindings.end(), path_bindings[p].begin(), path_bindings[p].end());
  }
  return rig;
}

}  // namespace aniclipart::rig

namespace aniclipart::rig {

Rig rig_bitmap(const imageio::ImageRgba8& image, const RigOptions& o, const KeypointInput* given,
               const std::string& source) {
  ANICLIPART_CHECK(o.rho >= 0 && o.rho < 10, "rho must be in [0, 10), got ", o.rho);
  ANICLIPART_CHECK(o.raster_scale >= 0.5 && o.raster_scale <= 8, "raster scale must be in [0.5, 8], got ",
                   o.raster_scale);
  ANICLIPART_CHECK(o.bitmap_canvas >= 16 && o.bitmap_canvas <= 4096, "bitmap canvas must be in [16, 4096], got ",
                   o.bitmap_canvas);
  ANICLIPART_CHECK(o.alpha_threshold >= 0 && o.alpha_threshold < 1, "alpha threshold must be in [0, 1)");
  if (image.width <= 0 || image.height <= 0 ||
      image.pixels.size() != static_cast<size_t>(image.width) * image.height * 4)
    throw input_error(source, "the image is empty");
  bool any_transparent = false, any_foreground = false;
  const double thr = 255 * o.alpha_threshold;
  for (size_t i = 3; i < image.pixels.size(); i += 4) {
    any_transparent = any_transparent || image.pixels[i] < 255;
    any_foreground = any_foreground || image.pixels[i] > thr;
  }
  if (!any_transparent)
    throw input_error(source, "the PNG has no transparency (every pixel is opaque): a bitmap is rigged from its alpha "
                              "channel, so it needs a transparent background");
  if (!any_foreground)
    throw input_error(source, str_cat("the PNG is fully transparent: no pixel has alpha above ",
                                      100 * o.alpha_threshold, " %, nothing to rig"));
  Rig rig;
  rig.source_kind = SourceKind::Png;
  const double n = o.bitmap_canvas;
  rig.width = rig.height = n;
  // Canvas point c = s · (t − size / 2) + n / 2 for image point t, s = n / max(W, H) (frame_to_canvas).
  const double s = n / std::max(image.width, image.height);
  rig.bitmap.image = image;
  rig.bitmap.texture_scale = 1 / s;
  rig.bitmap.texture_offset_x = image.width / 2.0 - n / (2 * s);
  rig.bitmap.texture_offset_y = image.height / 2.0 - n / (2 * s);
  rig.min_angle = o.min_angle;
  rig.max_area = o.max_area;
  rig.automatic = given == nullptr;
  rig.subdivided = false;
  SilhouetteOptions so;
  so.scale = o.raster_scale;
  so.threshold = o.alpha_threshold;
  const Mask mask = alpha_silhouette(image, rig.bitmap.texture_scale, rig.bitmap.texture_offset_x,
                                     rig.bitmap.texture_offset_y, n, n, so);
  if (mask_empty(mask))
    throw input_error(source, "the silhouette is empty at the canvas resolution (the opaque part is thinner than half a "
                              "canvas pixel)");
  RigLayer layer;
  layer.name = "all";
  if (given) {
    check_given_keypoints(*given, source);
    rig.keypoints = given->keypoints;
    rig.bones = given->bones;
    rig.keypoint_names = given->names;
    rig.rig_template = given->rig_template == "pose" ? "pose" : "given";
  } else {
    const KeypointInput kp = keypoints_from_mask(mask, o);
    if (kp.keypoints.empty()) throw input_error(source, "no keypoint could be placed in the silhouette");
    rig.rig_template.clear();
    append_detected(kp, "", rig, layer);
  }
  if (given)
    for (size_t i = 0; i < rig.keypoints.size(); ++i) layer.keypoint_indices.push_back(static_cast<int>(i));
  std::vector<svg::Vec2> handles;
  for (int i : layer.keypoint_indices) {
    const svg::Vec2 p = rig.keypoints[i];
    if (given) {
      const double d = distance_to_foreground(mask, p);
      if (d > o.keypoint_tolerance)
        throw input_error(source, str_cat("keypoint ", i, " at (", p.x, ", ", p.y, ") lies ", d,
                                          " px outside the shape (tolerance ", o.keypoint_tolerance, " px)"));
    }
    handles.push_back(p);
  }
  mesh_layer(mask, {}, handles, given != nullptr, "", o, source, rig, layer);
  rig.layers.push_back(std::move(layer));
  if (!rig.keypoint_names.empty()) rig.keypoint_names.resize(rig.keypoints.size());
  return rig;
}

}  // namespace aniclipart::rig
