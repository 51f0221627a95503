// SceneBuilder: clip paths, masks and viewport clips, as mask groups (svg::OpacityGroup::Role).
//
// An element with clip-path and/or mask is drawn inside host groups, one per reference (the clip
// outermost, then the mask): the host holds the element's paths, then its mask group holds the
// clipPath's shapes (opaque black fills, clip-rule as fill rule) or the mask's content. Both move
// with the mesh like any other path. An empty clip or mask hides the element: its paths are
// removed again.
#include <algorithm>
#include <cmath>

#include "aniclipart/core/error.h"
#include "aniclipart/svg/geometry.h"
#include "aniclipart/svg/length.h"
#include "aniclipart/svg/parse_transform.h"
#include "svg/number_lexer.h"
#include "svg/scene_builder.h"
#include "svg/xml_names.h"

namespace aniclipart::svg::detail {

namespace {

bool is_shape(const std::string& n) {
  return n == "path" || n == "rect" || n == "circle" || n == "ellipse" || n == "line" || n == "polyline" ||
         n == "polygon";
}

// objectBoundingBox → user space: x' = x0 + x·w, y' = y0 + y·h.
Affine bbox_units(const Box& b) { return {b.width(), 0, 0, b.height(), b.x0, b.y0}; }

}  // namespace

pugi::xml_node SceneBuilder::mask_reference(const std::string& value, const char* element_name) {
  if (value.empty()) return {};
  const std::string id = url_reference_id(value);
  const auto it = id.empty() ? ids_.end() : ids_.find(id);
  if (it == ids_.end() || svg_element_name(it->second) != element_name) {
    warnings_.add(str_cat(element_name[0] == 'c' ? "clip-path" : "mask", " references a missing or non-<",
                          element_name, "> element (ignored)"));
    return {};
  }
  for (const pugi::xml_node& active : mask_stack_)
    if (active == it->second) {
      warnings_.add(str_cat("recursive <", element_name, "> reference ignored"));
      return {};
    }
  return it->second;
}

ComputedStyle SceneBuilder::lineage_style(const pugi::xml_node& el) {
  std::vector<pugi::xml_node> lineage;
  for (pugi::xml_node a = el; a && a.type() == pugi::node_element; a = a.parent()) lineage.push_back(a);
  ComputedStyle s;
  for (auto it = lineage.rbegin(); it != lineage.rend(); ++it) s = compute_style(s, *it, sheet_, warnings_);
  return s;
}

Box SceneBuilder::user_bbox(size_t first_path, const Affine& ctm) const {
  Box box;
  if (!(std::fabs(ctm.det()) > 0)) return box;
  const Affine back = ctm.inverse();
  for (size_t i = first_path; i < scene_.paths.size(); ++i) {
    std::vector<Contour> user = scene_.paths[i].contours;
    for (Contour& c : user)
      for (Vec2& p : c.points) p = back.apply(p);
    box.add(contours_bbox(user));
  }
  return box;
}

void SceneBuilder::erase_from(size_t first_path, size_t first_group) {
  scene_.paths.resize(first_path);
  scene_.opacity_groups.resize(first_group);
  for (PendingGroup& g : opacity_stack_)
    if (g.index >= static_cast<int>(first_group)) g.index = -1;
}

void SceneBuilder::with_masks(const pugi::xml_node& el, const Frame& f, const std::function<void()>& content) {
  const pugi::xml_node clip = mask_reference(f.style.clip_path, "clipPath");
  const pugi::xml_node mask = mask_reference(f.style.mask, "mask");
  if (!clip && !mask) {
    content();
    return;
  }
  // The element's geometry box (user space) is known once its content is drawn; the mask content
  // is drawn after it.
  auto hosted = [&](const pugi::xml_node& ref, const std::function<void()>& inner) {
    const size_t first_path = scene_.paths.size(), first_group = scene_.opacity_groups.size();
    opacity_stack_.push_back({"", 1, -1, OpacityGroup::Role::Content, static_cast<int>(groups_.size())});
    inner();
    if (scene_.paths.size() > first_path) {
      const Box bbox = user_bbox(first_path, f.ctm);
      const size_t mask_first = scene_.paths.size();
      render_mask_group(ref, f.ctm, f.vp_w, f.vp_h, bbox);
      if (scene_.paths.size() == mask_first) erase_from(first_path, first_group);  // empty mask: nothing shows
    }
    opacity_stack_.pop_back();
  };
  if (clip && mask) hosted(clip, [&] { hosted(mask, content); });
  else hosted(clip ? clip : mask, content);
}

// The mask group of the innermost open host: a clipPath's shapes or a mask's content, with the
// reference element's own clip-path / mask (nested) and, for masks, the mask region.
void SceneBuilder::render_mask_group(const pugi::xml_node& ref, const Affine& ctm, double vp_w, double vp_h,
                                     const Box& bbox) {
  const bool is_clip = svg_element_name(ref) == "clipPath";
  const ComputedStyle ref_style = lineage_style(ref);
  const bool obb = is_clip ? trim(ref.attribute("clipPathUnits").value()) == "objectBoundingBox"
                           : trim(ref.attribute("maskContentUnits").value()) == "objectBoundingBox";
  if (obb && (bbox.empty() || !(bbox.width() > 0) || !(bbox.height() > 0))) return;  // no box: empty
  const OpacityGroup::Role role = is_clip || ref_style.mask_type_alpha ? OpacityGroup::Role::MaskAlpha
                                                                       : OpacityGroup::Role::MaskLuminance;
  mask_stack_.push_back(ref);
  // The mask's id: its element's, or (SVG written by write_svg) the source id it recorded.
  const pugi::xml_attribute source_id = ref.attribute("aniclipart:id");
  opacity_stack_.push_back({source_id ? source_id.value() : ref.attribute("id").value(), 1, -1, role,
                            static_cast<int>(groups_.size())});
  Frame mf;
  mf.style = ref_style;
  mf.vp_w = vp_w;
  mf.vp_h = vp_h;
  mf.ctm = ctm;
  if (is_clip) mf.ctm = mf.ctm * element_transform(ref_style, vp_w, vp_h);
  if (obb) mf.ctm = mf.ctm * bbox_units(bbox);
  // The reference element's own clip-path / mask apply to the whole mask group (nested hosts).
  Frame host = mf;
  host.style.clip_path = ref_style.clip_path;
  host.style.mask = is_clip ? "" : ref_style.mask;
  with_masks(ref, host, [&] {
    if (is_clip) {
      render_clip_children(ref, mf);
    } else {
      // The mask region (maskUnits, default objectBoundingBox, -10% -10% 120% 120%) clips the content.
      const bool region_user = trim(ref.attribute("maskUnits").value()) == "userSpaceOnUse";
      const double fs = ref_style.font_size;
      auto len = [&](const char* name, double fallback_fraction, double percent_base) {
        bool present = false;
        const double v = length_attr(ref, name, 0, region_user ? percent_base : 1, fs, &present);
        return present ? v : (region_user ? fallback_fraction * percent_base : fallback_fraction);
      };
      double rx = len("x", -0.1, vp_w), ry = len("y", -0.1, vp_h), rw = len("width", 1.2, vp_w),
             rh = len("height", 1.2, vp_h);
      if (!region_user) {
        if (bbox.empty() || !(bbox.width() > 0) || !(bbox.height() > 0)) return;
        rx = bbox.x0 + rx * bbox.width(), ry = bbox.y0 + ry * bbox.height();
        rw *= bbox.width(), rh *= bbox.height();
      }
      if (!(rw > 0) || !(rh > 0)) return;
      Frame cf = mf;
      cf.style.clip_path.clear();
      cf.style.mask.clear();
      if (ref.attribute("aniclipart:region")) {  // written by write_svg: the region clip is among the paths
        render_children(ref, cf, 1);
        return;
      }
      clip_to_rect(ctm, rx, ry, rw, rh, ref.attribute("id").value(), [&] {
        Frame cf = mf;
        cf.style.clip_path.clear();
        cf.style.mask.clear();
        render_children(ref, cf, 1);
      });
    }
  });
  opacity_stack_.pop_back();
  mask_stack_.pop_back();
}

// A clipPath's children: shapes, text (not yet), and <use> of a shape; each drawn as an opaque
// black fill with its clip-rule, with its own clip-path as a nested host.
void SceneBuilder::render_clip_children(const pugi::xml_node& clip, const Frame& f) {
  for (pugi::xml_node c = clip.first_child(); c; c = c.next_sibling()) {
    if (c.type() != pugi::node_element) continue;
    std::string name = svg_element_name(c);
    pugi::xml_node shape = c;
    Frame cf;
    cf.style = compute_style(f.style, c, sheet_, warnings_);
    cf.vp_w = f.vp_w;
    cf.vp_h = f.vp_h;
    cf.ctm = f.ctm;
    if (!cf.style.display || !cf.style.visible) continue;
    cf.ctm = cf.ctm * element_transform(cf.style, f.vp_w, f.vp_h);
    if (name == "use") {
      const std::string_view href = trim(href_of(c));
      const auto it = href.size() > 1 && href[0] == '#' ? ids_.find(std::string(href.substr(1))) : ids_.end();
      if (it == ids_.end() || !is_shape(svg_element_name(it->second))) continue;  // only shapes are valid
      const double fs = cf.style.font_size;
      cf.ctm = cf.ctm * Affine::translate(length_attr(c, "x", 0, f.vp_w, fs), length_attr(c, "y", 0, f.vp_h, fs));
      shape = it->second;
      name = svg_element_name(shape);
      const std::string clip_of_use = cf.style.clip_path;
      cf.style = compute_style(cf.style, shape, sheet_, warnings_);
      if (!cf.style.display || !cf.style.visible) continue;
      if (cf.style.clip_path.empty()) cf.style.clip_path = clip_of_use;
      cf.ctm = cf.ctm * element_transform(cf.style, f.vp_w, f.vp_h);
    } else if (name == "text") {
      warnings_.add("<text> inside <clipPath> not rendered");
      continue;
    } else if (!is_shape(name)) {
      continue;  // g, image, switch, … are not valid clipPath children
    }
    cf.style.mask.clear();
    with_masks(shape, cf, [&] {
      emitting_clip_ = true;
      render_shape(shape, name, cf);
      emitting_clip_ = false;
    });
  }
}

void SceneBuilder::clip_to_rect(const Affine& ctm, double x, double y, double w, double h, const std::string& id,
                                const std::function<void()>& content) {
  const size_t first_path = scene_.paths.size(), first_group = scene_.opacity_groups.size();
  const int depth = static_cast<int>(groups_.size());
  opacity_stack_.push_back({"", 1, -1, OpacityGroup::Role::Content, depth});
  content();
  if (scene_.paths.size() > first_path) {
    opacity_stack_.push_back({id, 1, -1, OpacityGroup::Role::MaskAlpha, depth});
    Path p = rect_path(ctm, x, y, w, h, id);
    p.opacity_group = materialize_opacity_groups();
    scene_.paths.push_back(std::move(p));
    opacity_stack_.pop_back();
  } else {
    erase_from(first_path, first_group);
  }
  opacity_stack_.pop_back();
}

// Clips the paths drawn since (first_path, first_group) to the rectangle (x, y, w, h) of the space
// `ctm` maps to canvas pixels, when any of them reaches outside it: they are moved into a new
// host group whose mask is that rectangle (a nested viewport with overflow hidden).
void SceneBuilder::clip_drawn_to_rect(size_t first_path, size_t first_group, const Affine& ctm, double x, double y,
                                      double w, double h, const std::string& id) {
  if (scene_.paths.size() == first_path || !(std::fabs(ctm.det()) > 0)) return;
  const Affine back = ctm.inverse();
  const double eps = 1e-6 * std::max(w, h);
  bool outside = false;
  for (size_t i = first_path; i < scene_.paths.size() && !outside; ++i) {
    const Path& p = scene_.paths[i];
    const double pad = p.stroke.visible() ? 0.5 * p.stroke_style.width / std::sqrt(std::fabs(ctm.det())) : 0;
    Box b;
    {
      std::vector<Contour> user = p.contours;
      for (Contour& c : user)
        for (Vec2& v : c.points) v = back.apply(v);
      b = contours_bbox(user);
    }
    if (!b.empty() && (b.x0 - pad < x - eps || b.y0 - pad < y - eps || b.x1 + pad > x + w + eps ||
                       b.y1 + pad > y + h + eps))
      outside = true;
  }
  if (!outside) return;
  int parent = -1;
  for (const PendingGroup& g : opacity_stack_)
    if (g.index >= 0) parent = g.index;
  // The host goes where it would have been made had it been opened first (index first_group), so
  // that the groups keep the order in which reading write_svg's output creates them.
  // (After the enclosing group when that one was itself made by the drawing just done.)
  const int host = std::max(static_cast<int>(first_group), parent + 1);
  const int depth = static_cast<int>(groups_.size());
  auto shift = [&](int& g) {
    if (g >= host) ++g;
  };
  for (size_t g = static_cast<size_t>(host); g < scene_.opacity_groups.size(); ++g) shift(scene_.opacity_groups[g].parent);
  for (size_t i = first_path; i < scene_.paths.size(); ++i) shift(scene_.paths[i].opacity_group);
  for (PendingGroup& g : opacity_stack_) shift(g.index);
  scene_.opacity_groups.insert(scene_.opacity_groups.begin() + host,
                               OpacityGroup{"", 1, parent, OpacityGroup::Role::Content, depth, -1});
  for (size_t g = static_cast<size_t>(host) + 1; g < scene_.opacity_groups.size(); ++g)
    if (scene_.opacity_groups[g].parent == parent) scene_.opacity_groups[g].parent = host;
  for (size_t i = first_path; i < scene_.paths.size(); ++i)
    if (scene_.paths[i].opacity_group == parent) scene_.paths[i].opacity_group = host;
  const int mask = static_cast<int>(scene_.opacity_groups.size());
  scene_.opacity_groups.push_back(OpacityGroup{id, 1, host, OpacityGroup::Role::MaskAlpha, depth, -1});
  scene_.paths.push_back(rect_path(ctm, x, y, w, h, id));
  scene_.paths.back().opacity_group = mask;
}

Path SceneBuilder::rect_path(const Affine& ctm, double x, double y, double w, double h, const std::string& id) const {
  Contour c;
  const Vec2 corners[4] = {{x, y}, {x + w, y}, {x + w, y + h}, {x, y + h}};
  c.points.push_back(ctm.apply(corners[0]));
  for (int i = 1; i <= 4; ++i) {
    const Vec2 a = ctm.apply(corners[i - 1]), b = ctm.apply(corners[i % 4]);
    c.points.push_back(a + (1.0 / 3) * (b - a));
    c.points.push_back(a + (2.0 / 3) * (b - a));
    c.points.push_back(b);
  }
  c.closed = true;
  Path p;
  p.id = id;
  p.element = "clip-rect";
  p.groups = groups_;
  p.contours.push_back(std::move(c));
  p.fill.kind = Paint::Kind::Solid;
  p.fill.color = Rgba{0, 0, 0, 1};
  p.stroke.kind = Paint::Kind::None;
  return p;
}

}  // namespace aniclipart::svg::detail
