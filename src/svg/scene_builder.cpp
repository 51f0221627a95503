#include "svg/scene_builder.h"

#include <algorithm>
#include <cctype>
#include <cmath>

#include "aniclipart/core/error.h"
#include "aniclipart/svg/document_size.h"
#include "aniclipart/svg/geometry.h"
#include "aniclipart/svg/length.h"
#include "aniclipart/svg/parse_path_data.h"
#include "aniclipart/svg/parse_transform.h"
#include "aniclipart/svg/shapes.h"
#include "svg/number_lexer.h"
#include "svg/xml_names.h"

namespace aniclipart::svg::detail {

namespace {

bool is_one_of(const std::string& s, std::initializer_list<const char*> names) {
  for (const char* n : names)
    if (s == n) return true;
  return false;
}

// Conditional processing for <switch>: no extensions are supported; languages match English.
bool conditions_pass(const pugi::xml_node& n) {
  if (n.attribute("requiredExtensions")) return false;
  if (const auto a = n.attribute("systemLanguage")) {
    std::string_view v(a.value());
    bool ok = false;
    size_t i = 0;
    while (i < v.size()) {
      size_t j = v.find(',', i);
      if (j == std::string_view::npos) j = v.size();
      const std::string lang = ascii_lower(trim(v.substr(i, j - i)));
      if (lang == "en" || lang.compare(0, 3, "en-") == 0) ok = true;
      i = j + 1;
    }
    return ok;
  }
  return true;
}

}  // namespace

SceneBuilder::SceneBuilder(const pugi::xml_document& doc, const std::string& source_text,
                           const ReadOptions& options)
    : doc_(doc), text_(source_text), options_(options) {}

std::string SceneBuilder::where(const pugi::xml_node& el) const {
  std::string s = "<" + std::string(el.name());
  if (const char* id = el.attribute("id").value(); *id) s += " id=\"" + std::string(id) + "\"";
  s += ">";
  const ptrdiff_t off = el.offset_debug();
  if (off >= 0 && static_cast<size_t>(off) <= text_.size()) {
    const size_t line = 1 + static_cast<size_t>(std::count(text_.begin(), text_.begin() + off, '\n'));
    s = "line " + std::to_string(line) + ": " + s;
  }
  return s;
}

void SceneBuilder::fail(const pugi::xml_node& el, const std::string& what) const {
  throw BadInput(where(el) + ": " + what);
}

// One iterative pass: depth limit, id map, style sheets (document order).
void SceneBuilder::collect() {
  const pugi::xml_node root = doc_.document_element();
  pugi::xml_node n = root;
  int depth = 0;
  while (n) {
    if (n.type() == pugi::node_element) {
      if (depth > options_.max_depth)
        fail(n, str_cat("elements are nested deeper than ", options_.max_depth, " levels"));
      if (const char* id = n.attribute("id").value(); *id) ids_.emplace(id, n);
      if (svg_element_name(n) == "style") {
        const char* type = n.attribute("type").value();
        if (!*type || iequals(trim(type), "text/css")) {
          std::string css;
          for (pugi::xml_node t = n.first_child(); t; t = t.next_sibling())
            if (t.type() == pugi::node_pcdata || t.type() == pugi::node_cdata) css += t.value();
          sheet_.add(css, warnings_);
        }
      }
    }
    if (n.first_child() && n.type() == pugi::node_element) {
      n = n.first_child();
      ++depth;
      continue;
    }
    while (n && n != root && !n.next_sibling()) {
      n = n.parent();
      --depth;
    }
    if (!n || n == root) break;
    n = n.next_sibling();
  }
}

double SceneBuilder::length_attr(const pugi::xml_node& el, const char* name, double fallback,
                                 double percent_base, double font_size, bool* present) {
  if (present) *present = false;
  const pugi::xml_attribute a = el.attribute(name);
  if (!a) return fallback;
  Length l;
  const LengthStatus st = parse_length(a.value(), l);
  if (st == LengthStatus::OutOfRange)
    fail(el, str_cat("number out of range or not finite in attribute ", name, "=\"", a.value(), "\""));
  if (st == LengthStatus::Invalid) {
    warnings_.add(str_cat("invalid length in attribute '", name, "' ignored"));
    return fallback;
  }
  if (present) *present = true;
  return length_to_px(l, font_size, percent_base);
}

void SceneBuilder::warn_unsupported_properties(const pugi::xml_node& el, const ComputedStyle& s) {}

void SceneBuilder::push_group(const pugi::xml_node& el, const ComputedStyle& s) {
  groups_.push_back(el.attribute("id").value());
  const int depth = static_cast<int>(groups_.size()) - 1;
  if (s.opacity < 1)
    opacity_stack_.push_back({el.attribute("id").value(), static_cast<float>(s.opacity), -1,
                              OpacityGroup::Role::Content, depth});
  else opacity_stack_.push_back({"", 1, -2});  // placeholder: no opacity group
}

void SceneBuilder::pop_group() {
  groups_.pop_back();
  opacity_stack_.pop_back();
}

int SceneBuilder::materialize_opacity_groups() {
  int parent = -1;
  for (PendingGroup& g : opacity_stack_) {
    if (g.index == -2) continue;
    if (g.index == -1) {
      scene_.opacity_groups.push_back(OpacityGroup{g.id, g.opacity, parent, g.role, g.depth, -1});
      g.index = static_cast<int>(scene_.opacity_groups.size()) - 1;
    }
    parent = g.index;
  }
  return parent;
}

Scene SceneBuilder::build() {
  const pugi::xml_node root = doc_.document_element();
  collect();
  const ComputedStyle root_style = compute_style(ComputedStyle{}, root, sheet_, warnings_);

  RootSizeAttributes attrs;
  attrs.font_size = root_style.font_size;
  for (const char* name : {"width", "height"}) {
    const pugi::xml_attribute a = root.attribute(name);
    if (!a) continue;
    Length l;
    const LengthStatus st = parse_length(a.value(), l);
    if (st == LengthStatus::OutOfRange)
      fail(root, str_cat("number out of range or not finite in attribute ", name, "=\"", a.value(), "\""));
    if (st == LengthStatus::Invalid || l.value < 0) {
      warnings_.add(str_cat("invalid root ", name, " ignored"));
      continue;
    }
    (name[0] == 'w' ? attrs.width : attrs.height) = l;
  }
  if (const pugi::xml_attribute a = root.attribute("viewBox")) {
    ViewBox vb;
    const ViewBoxStatus st = parse_view_box(a.value(), vb);
    if (st == ViewBoxStatus::Empty) fail(root, str_cat("viewBox=\"", a.value(), "\" has no area: nothing to render"));
    if (st == ViewBoxStatus::Invalid) warnings_.add("invalid root viewBox ignored");
    else attrs.view_box = vb;
  }
  PreserveAspectRatio par;
  if (const pugi::xml_attribute a = root.attribute("preserveAspectRatio"))
    if (!parse_preserve_aspect_ratio(a.value(), par)) warnings_.add("invalid preserveAspectRatio ignored");

  const std::optional<Vec2> size = intrinsic_size_px(attrs);
  Frame frame;
  frame.style = root_style;
  if (size) {
    const double w = size->x, h = size->y;
    if (!(w > 0) || !(h > 0))
      fail(root, str_cat("the document has no size (width ", w, ", height ", h, "): nothing to render"));
    if (!(w <= options_.max_document_size) || !(h <= options_.max_document_size))
      fail(root, str_cat("the document size ", w, " x ", h, " exceeds the limit of ",
                         options_.max_document_size, " pixels"));
    scene_.width = w;
    scene_.height = h;
    if (attrs.view_box) {
      frame.ctm = view_box_transform(*attrs.view_box, par, 0, 0, w, h);
      frame.vp_w = attrs.view_box->w;
      frame.vp_h = attrs.view_box->h;
    } else {
      frame.vp_w = w;
      frame.vp_h = h;
    }
  } else {
    // No intrinsic size: rsvg-convert sizes the output to the drawing's ink extents (without
    // moving the drawing). rsvg-convert measures it in a unit viewport, so percentages resolve
    // against 1 x 1 (width="50%" is 0.5 px).
    frame.vp_w = frame.vp_h = 1;
  }

  if (!root_style.display) {
    // display:none on the root: nothing is rendered.
  } else {
    warn_unsupported_properties(root, root_style);
    frame.ctm = frame.ctm * element_transform(root_style, frame.vp_w, frame.vp_h);
    if (root_style.opacity < 1)
      opacity_stack_.push_back({root.attribute("id").value(), static_cast<float>(root_style.opacity), -1,
                                OpacityGroup::Role::Content, 0});
    with_masks(root, frame, [&] { render_children(root, frame, 1); });
  }

  if (!size) {
    Box ink;
    for (const Path& p : scene_.paths) {
      Box b = contours_bbox(p.contours);
      if (b.empty()) continue;
      if (p.stroke.visible()) {
        const double hw = p.stroke_style.width / 2;
        b.x0 -= hw, b.y0 -= hw, b.x1 += hw, b.y1 += hw;
      }
      if (p.fill.visible() || p.stroke.visible()) ink.add(b);
    }
    const double w = round_to_float(ink.width()), h = round_to_float(ink.height());
    if (!(w > 0) || !(h > 0))
      fail(root, "the document has no width, height or viewBox, and nothing visible is drawn: it has no size");
    if (!(w <= options_.max_document_size) || !(h <= options_.max_document_size))
      fail(root, str_cat("the drawing's size ", w, " x ", h, " exceeds the limit of ",
                         options_.max_document_size, " pixels"));
    scene_.width = w;
    scene_.height = h;
    warnings_.add("no width, height or viewBox: size taken from the drawing's extents (as rsvg-convert)");
  }
  scene_.warnings = warnings_.lines();
  return std::move(scene_);
}

void SceneBuilder::render_children(const pugi::xml_node& el, const Frame& frame, int depth) {
  for (pugi::xml_node c = el.first_child(); c; c = c.next_sibling())
    if (c.type() == pugi::node_element) render_element(c, frame, depth);
}

void SceneBuilder::render_element(const pugi::xml_node& el, const Frame& parent, int depth) {
  if (++visited_ > options_.max_elements)
    fail(el, str_cat("the document expands to more than ", options_.max_elements,
                     " elements (counting <use> instances): refusing it"));
  if (depth > options_.max_depth)
    fail(el, str_cat("elements (with <use> expansion) are nested deeper than ", options_.max_depth, " levels"));
  const std::string name = svg_element_name(el);
  if (name.empty()) return;  // foreign namespace (editor metadata)
  static const std::initializer_list<const char*> kNeverRendered = {
      "defs", "symbol", "title", "desc", "metadata", "style", "script", "linearGradient", "radialGradient",
      "stop", "clipPath", "mask", "marker", "pattern", "filter", "font", "font-face", "glyph",
      "missing-glyph", "cursor", "view", "color-profile", "hkern", "vkern"};
  if (is_one_of(name, kNeverRendered)) return;
  if (is_one_of(name, {"animate", "animateTransform", "animateMotion", "animateColor", "set", "mpath"})) {
    warnings_.add("SMIL animation elements (<" + name + ">) ignored: the static document is used");
    return;
  }
  const bool container = is_one_of(name, {"g", "a", "switch", "svg", "use"});
  const bool shape = is_one_of(name, {"path", "rect", "circle", "ellipse", "line", "polyline", "polygon"});
  Frame f;
  f.style = compute_style(parent.style, el, sheet_, warnings_);
  if (!f.style.display) return;
  if (name == "text") {
    warn_unsupported_properties(el, f.style);
    f.ctm = parent.ctm * element_transform(f.style, parent.vp_w, parent.vp_h);
    f.vp_w = parent.vp_w;
    f.vp_h = parent.vp_h;
    f.has_context = parent.has_context;
    f.context_fill = parent.context_fill;
    f.context_stroke = parent.context_stroke;
    with_masks(el, f, [&] { filtered(el, f, [&] { render_text(el, f); }); });
    return;
  }
  if (name == "image") {
    warn_unsupported_properties(el, f.style);
    f.ctm = parent.ctm * element_transform(f.style, parent.vp_w, parent.vp_h);
    f.vp_w = parent.vp_w;
    f.vp_h = parent.vp_h;
    with_masks(el, f, [&] { filtered(el, f, [&] { render_image(el, f); }); });
    return;
  }
  if (!container && !shape) {
    if (is_one_of(name, {"foreignObject", "video", "audio", "iframe", "canvas", "flowRoot",
                         "textArea", "mesh", "meshgradient", "hatch"}))
      warnings_.add("<" + name + "> elements not rendered");
    else
      warnings_.add("unknown element <" + name + "> ignored");
    return;
  }
  warn_unsupported_properties(el, f.style);
  f.ctm = parent.ctm;
  f.vp_w = parent.vp_w;
  f.vp_h = parent.vp_h;
  f.has_context = parent.has_context;
  f.context_fill = parent.context_fill;
  f.context_stroke = parent.context_stroke;
  f.ctm = f.ctm * element_transform(f.style, f.vp_w, f.vp_h);
  with_masks(el, f, [&] { filtered(el, f, [&] {
    if (shape) {
      render_shape(el, name, f);
      return;
    }
    if (name == "use") {
      render_use(el, f, depth);
      return;
    }
    if (name == "svg") {
      push_group(el, f.style);
      render_viewport(el, nullptr, f, depth);
      pop_group();
      return;
    }
    // A mask host written by write_svg: the host group itself comes from with_masks above.
    const bool host = name == "g" && el.attribute("aniclipart:host");
    if (!host) push_group(el, f.style);
    if (name == "switch") {
      for (pugi::xml_node c = el.first_child(); c; c = c.next_sibling()) {
        if (c.type() != pugi::node_element || !conditions_pass(c)) continue;
        render_element(c, f, depth + 1);
        break;
      }
    } else {
      render_children(el, f, depth + 1);
    }
    if (!host) pop_group();
  }); });
}

// Runs `content` inside the element's filter group when it has a filter: the element's opacity
// then moves onto that group (opacity applies after the filter).
void SceneBuilder::filtered(const pugi::xml_node& el, Frame& f, const std::function<void()>& content) {
  const pugi::xml_node filter = f.style.filter.empty() ? pugi::xml_node() : usable_filter(f.style.filter);
  if (!filter) {  // none, missing or unsupported (warned): drawn unfiltered, opacity as usual
    content();
    return;
  }
  const double opacity = f.style.opacity;
  f.style.opacity = 1;
  with_filter(el, filter, f, opacity, content);
}

// A nested <svg> (use == nullptr), or a <symbol> / <svg> instanced by the <use> element `*use`:
// a new viewport with its own viewBox, clipped to the viewport unless overflow is visible.
void SceneBuilder::render_viewport(const pugi::xml_node& el, const pugi::xml_node* use, const Frame& frame,
                                   int depth) {
  Frame f = frame;
  const double fs = frame.style.font_size;
  const bool symbol = svg_element_name(el) == "symbol";
  double x = symbol ? 0 : length_attr(el, "x", 0, frame.vp_w, fs);
  double y = symbol ? 0 : length_attr(el, "y", 0, frame.vp_h, fs);
  bool use_w = false, use_h = false;
  double w = frame.vp_w, h = frame.vp_h;
  if (use) {
    w = length_attr(*use, "width", frame.vp_w, frame.vp_w, fs, &use_w);
    h = length_attr(*use, "height", frame.vp_h, frame.vp_h, fs, &use_h);
  }
  if (!symbol) {
    if (!use_w) w = length_attr(el, "width", frame.vp_w, frame.vp_w, fs);
    if (!use_h) h = length_attr(el, "height", frame.vp_h, frame.vp_h, fs);
  }
  if (!(w > 0) || !(h > 0)) return;  // rendering disabled
  f.ctm = f.ctm * Affine::translate(x, y);
  f.vp_w = w;
  f.vp_h = h;
  if (const pugi::xml_attribute a = el.attribute("viewBox")) {
    ViewBox vb;
    const ViewBoxStatus st = parse_view_box(a.value(), vb);
    if (st == ViewBoxStatus::Empty) return;
    if (st == ViewBoxStatus::Ok) {
      PreserveAspectRatio par;
      if (const pugi::xml_attribute p = el.attribute("preserveAspectRatio"))
        if (!parse_preserve_aspect_ratio(p.value(), par)) warnings_.add("invalid preserveAspectRatio ignored");
      f.ctm = f.ctm * view_box_transform(vb, par, 0, 0, w, h);
      f.vp_w = vb.w;
      f.vp_h = vb.h;
    } else {
      warnings_.add("invalid viewBox ignored");
    }
  }
  const size_t first_path = scene_.paths.size(), first_group = scene_.opacity_groups.size();
  render_children(el, f, depth + 1);
  // The viewport clips its content unless overflow is visible or auto (the UA default for <svg>
  // and <symbol> is hidden).
  if (!frame.style.overflow_visible)
    clip_drawn_to_rect(first_path, first_group, frame.ctm * Affine::translate(x, y), 0, 0, w, h,
                       el.attribute("id").value());
}

// The element's transform (attribute or CSS property) about its transform-origin (CSS: keywords,
// lengths, percentages of the viewport). An invalid list is ignored with a warning.
Affine SceneBuilder::element_transform(const ComputedStyle& style, double vp_w, double vp_h) {
  if (!style.transform) return Affine{};
  Affine t;
  if (!parse_transform(*style.transform, t)) {
    // CSS transforms write units (translate(5px), rotate(30deg)): read them without the units.
    std::string css = *style.transform;
    for (const char* unit : {"px", "deg"})
      for (size_t k = css.find(unit); k != std::string::npos; k = css.find(unit, k))
        if (k > 0 && (std::isdigit(static_cast<unsigned char>(css[k - 1])) || css[k - 1] == '.')) css.erase(k, 2);
        else k += 2;
    if (!parse_transform(css, t)) {
      warnings_.add("invalid transform attribute ignored");
      return Affine{};
    }
  }
  if (style.transform_origin.empty()) return t;
  // One or two values: keywords (left/center/right, top/center/bottom), lengths, percentages.
  std::vector<std::string> tok;
  for (std::string_view v = trim(style.transform_origin); !v.empty() && tok.size() < 3;) {
    const size_t sp = v.find_first_of(" \t\r\n");
    tok.emplace_back(v.substr(0, sp));
    v = sp == std::string_view::npos ? std::string_view() : trim(v.substr(sp));
  }
  auto vertical = [](const std::string& k) { return k == "top" || k == "bottom"; };
  auto horizontal = [](const std::string& k) { return k == "left" || k == "right"; };
  if (tok.size() == 1) tok.push_back(vertical(tok[0]) ? "center" : "center");
  if (vertical(tok[0]) || horizontal(tok[1])) std::swap(tok[0], tok[1]);
  if (vertical(tok[0]) && tok[1] == "center") std::swap(tok[0], tok[1]);
  double origin[2] = {0, 0};
  for (int axis = 0; axis < 2; ++axis) {
    const std::string& k = tok[axis];
    const double size = axis == 0 ? vp_w : vp_h;
    if (k == "left" || k == "top") origin[axis] = 0;
    else if (k == "center") origin[axis] = 0.5 * size;
    else if (k == "right" || k == "bottom") origin[axis] = size;
    else {
      Length l;
      if (parse_length(k, l) != LengthStatus::Ok) {
        warnings_.add("invalid transform-origin ignored");
        return t;
      }
      origin[axis] = length_to_px(l, style.font_size, size);
    }
  }
  return Affine::translate(origin[0], origin[1]) * t * Affine::translate(-origin[0], -origin[1]);
}

// The <use> graph: a use leads to the uses inside its target's subtree (the target itself
// included); it is cyclic when it can reach itself or its target contains it (an ancestor).
// Depth-first with memo (0 = unvisited, 1 = on the stack, 2 = acyclic, 3 = cyclic), so each use
// is expanded once, also for use bombs.
bool SceneBuilder::use_is_cyclic(const pugi::xml_node& use) {
  int& state = use_cycle_state_[use.internal_object()];
  if (state == 1) return true;
  if (state >= 2) return state == 3;
  state = 1;
  bool cyclic = false;
  const std::string_view href = trim(href_of(use));
  const auto it = href.size() > 1 && href[0] == '#' ? ids_.find(std::string(href.substr(1))) : ids_.end();
  if (it != ids_.end()) {
    const pugi::xml_node target = it->second;
    for (pugi::xml_node a = use; a && !cyclic; a = a.parent())
      if (a == target) cyclic = true;
    // Iterative walk over the target's subtree.
    pugi::xml_node n = target;
    while (n && !cyclic) {
      if (n.type() == pugi::node_element && svg_element_name(n) == "use" && use_is_cyclic(n)) cyclic = true;
      if (n.first_child() && n.type() == pugi::node_element) {
        n = n.first_child();
        continue;
      }
      while (n && n != target && !n.next_sibling()) n = n.parent();
      if (!n || n == target) break;
      n = n.next_sibling();
    }
  }
  use_cycle_state_[use.internal_object()] = cyclic ? 3 : 2;
  return cyclic;
}

void SceneBuilder::render_use(const pugi::xml_node& el, const Frame& frame, int depth) {
  const std::string_view href = trim(href_of(el));
  if (href.empty()) return;
  if (href[0] != '#') {
    warnings_.add("<use> of an external document not followed");
    return;
  }
  const auto it = ids_.find(std::string(href.substr(1)));
  if (it == ids_.end()) {
    warnings_.add("<use> references a missing element");
    return;
  }
  const pugi::xml_node target = it->second;
  if (use_is_cyclic(el)) {
    // As librsvg and resvg do: a <use> whose expansion leads back to itself renders nothing.
    warnings_.add("<use> reference cycle: the <use> is not rendered");
    return;
  }
  Frame f = frame;
  const double fs = frame.style.font_size;
  const double x = length_attr(el, "x", 0, frame.vp_w, fs);
  const double y = length_attr(el, "y", 0, frame.vp_h, fs);
  f.ctm = f.ctm * Affine::translate(x, y);
  // SVG 2 context paints inside the used content are the use's own fill and stroke (resolved
  // through an enclosing context when they are context paints themselves).
  auto context_of = [&](const PaintSpec& p) -> PaintSpec {
    if (p.kind == PaintSpec::Kind::ContextFill) return frame.has_context ? frame.context_fill : PaintSpec{};
    if (p.kind == PaintSpec::Kind::ContextStroke) return frame.has_context ? frame.context_stroke : PaintSpec{};
    return p;
  };
  f.context_fill = context_of(frame.style.fill);
  f.context_stroke = context_of(frame.style.stroke);
  f.has_context = true;
  use_stack_.push_back(el);
  push_group(el, frame.style);
  const std::string tname = svg_element_name(target);
  if (tname == "symbol") {
    Frame sf = f;
    sf.style = compute_style(f.style, target, sheet_, warnings_);
    if (sf.style.display) {
      warn_unsupported_properties(target, sf.style);
      push_group(target, sf.style);
      render_viewport(target, &el, sf, depth + 1);
      pop_group();
    }
  } else if (tname == "svg") {
    Frame sf = f;
    sf.style = compute_style(f.style, target, sheet_, warnings_);
    if (sf.style.display) {
      push_group(target, sf.style);
      render_viewport(target, &el, sf, depth + 1);
      pop_group();
    }
  } else {
    render_element(target, f, depth + 1);
  }
  pop_group();
  use_stack_.pop_back();
}

}  // namespace aniclipart::svg::detail
