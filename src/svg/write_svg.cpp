#include "aniclipart/svg/write_svg.h"

#include "aniclipart/imageio/png.h"
#include "aniclipart/svg/length.h"
#include "aniclipart/svg/scene_groups.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <string>
#include <vector>


namespace aniclipart::svg {

namespace {

// Shortest decimal that parses back to exactly `v`.
void put_number(std::string& out, double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}
std::string num(double v) {
  std::string s;
  put_number(s, v);
  return s;
}

// `px` as a length the reader turns back into exactly `px`: a single-precision number in px, pt,
// pc, in, cm or mm (the first that round-trips), else plain px.
std::string exact_length(double px) {
  const std::pair<Length::Unit, const char*> units[] = {{Length::Unit::None, ""}, {Length::Unit::Pt, "pt"},
                                                        {Length::Unit::Pc, "pc"},  {Length::Unit::In, "in"},
                                                        {Length::Unit::Cm, "cm"},  {Length::Unit::Mm, "mm"}};
  for (const auto& [unit, suffix] : units) {
    const double per = length_to_px(Length{1.0, unit}, 16, 0);
    const double v = static_cast<double>(static_cast<float>(px / per));
    if (length_to_px(Length{v, unit}, 16, 0) == px) return num(v) + suffix;
  }
  return num(px);
}

std::string escape(const std::string& s) {
  std::string o;
  for (char ch : s) {
    switch (ch) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      case '\n': o += "&#10;"; break;
      case '\r': o += "&#13;"; break;
      case '\t': o += "&#9;"; break;
      default: o += ch;
    }
  }
  return o;
}

// The colour without alpha, in a form the reader turns back into the same floats.
std::string rgb_text(const Rgba& c) {
  bool bytes = true;
  int v[3];
  const float ch[3] = {c.r, c.g, c.b};
  for (int i = 0; i < 3; ++i) {
    v[i] = static_cast<int>(std::lround(static_cast<double>(ch[i]) * 255));
    if (v[i] < 0 || v[i] > 255 || static_cast<float>(v[i] / 255.0) != ch[i]) bytes = false;
  }
  if (bytes) {
    char buf[8];
    static const char* hex = "0123456789abcdef";
    buf[0] = '#';
    for (int i = 0; i < 3; ++i) {
      buf[1 + 2 * i] = hex[v[i] >> 4];
      buf[2 + 2 * i] = hex[v[i] & 15];
    }
    return std::string(buf, 7);
  }
  return "rgb(" + num(static_cast<double>(c.r) * 100) + "%," + num(static_cast<double>(c.g) * 100) + "%," +
         num(static_cast<double>(c.b) * 100) + "%)";
}

std::string color_text(const Rgba& c) {
  if (c.a == 1) return rgb_text(c);
  const std::string rgb = rgb_text(c);
  if (rgb[0] == '#') {
    // rgba() with byte channels as percentages would not be exact; use them as numbers.
    int v[3] = {std::stoi(rgb.substr(1, 2), nullptr, 16), std::stoi(rgb.substr(3, 2), nullptr, 16),
                std::stoi(rgb.substr(5, 2), nullptr, 16)};
    return "rgba(" + std::to_string(v[0]) + "," + std::to_string(v[1]) + "," + std::to_string(v[2]) + "," +
           num(static_cast<double>(c.a)) + ")";
  }
  return "rgba" + rgb.substr(3, rgb.size() - 4) + "," + num(static_cast<double>(c.a)) + ")";
}

std::string gradient_id(size_t i, const std::string& prefix = {}) {
  return prefix + "aniclipart-gradient-" + std::to_string(i);
}

void write_gradient(std::string& o, const Gradient& g, const std::string& xml_id, const std::string& children = {}) {
  const bool lin = g.type == Gradient::Type::Linear;
  o += lin ? "<linearGradient" : "<radialGradient";
  o += " id=\"" + xml_id + "\" aniclipart:id=\"" + escape(g.id) + "\" gradientUnits=\"userSpaceOnUse\"";
  if (lin) {
    o += " x1=\"" + num(g.p0.x) + "\" y1=\"" + num(g.p0.y) + "\" x2=\"" + num(g.p1.x) + "\" y2=\"" + num(g.p1.y) + "\"";
  } else {
    o += " cx=\"" + num(g.center.x) + "\" cy=\"" + num(g.center.y) + "\" r=\"" + num(g.radius) + "\" fx=\"" +
         num(g.focal.x) + "\" fy=\"" + num(g.focal.y) + "\" fr=\"" + num(g.focal_radius) + "\"";
  }
  const Affine& m = g.to_canvas;
  o += " gradientTransform=\"matrix(" + num(m.a) + " " + num(m.b) + " " + num(m.c) + " " + num(m.d) + " " + num(m.e) +
       " " + num(m.f) + ")\"";
  o += " spreadMethod=\"";
  o += g.spread == Spread::Pad ? "pad" : g.spread == Spread::Reflect ? "reflect" : "repeat";
  o += "\">\n";
  for (const GradientStop& s : g.stops) {
    Rgba c = s.color;
    const float a = c.a;
    c.a = 1;
    o += "  <stop offset=\"" + num(s.offset) + "\" stop-color=\"" + rgb_text(c) + "\" stop-opacity=\"" +
         num(static_cast<double>(a)) + "\"/>\n";
  }
  o += children;
  o += lin ? "</linearGradient>\n" : "</radialGradient>\n";
}

// A picture paint as a one-tile userSpaceOnUse pattern holding the <image> (as PNG): the painted
// path is the picture's (possibly deformed) rectangle, patternTransform its picture → canvas map.
void write_image_pattern(std::string& o, const ImagePaint& im, const std::string& xml_id,
                         const std::string& children, std::map<const Picture*, std::string>& png_cache) {
  const Picture& pic = *im.picture;
  std::string& data = png_cache[&pic];
  if (data.empty()) {
    data = imageio::png_data_uri(imageio::ImageRgba8{pic.width, pic.height, pic.rgba});
  }
  const Affine& m = im.to_canvas;
  o += "<pattern id=\"" + xml_id + "\" aniclipart:picture=\"\" aniclipart:id=\"" + escape(im.id) +
       "\" patternUnits=\"userSpaceOnUse\" x=\"0\" y=\"0\" width=\"" + num(pic.width) + "\" height=\"" +
       num(pic.height) + "\" patternTransform=\"matrix(" + num(m.a) + " " + num(m.b) + " " + num(m.c) + " " +
       num(m.d) + " " + num(m.e) + " " + num(m.f) + ")\">\n";
  o += "  <image width=\"" + num(pic.width) + "\" height=\"" + num(pic.height) + "\" preserveAspectRatio=\"none\"";
  if (!im.smooth) o += " image-rendering=\"optimizeSpeed\"";
  o += " href=\"" + data + "\"/>\n";
  o += children;
  o += "</pattern>\n";
}

// Distinct paint servers (gradients, picture patterns), each written once; identity is the
// written text itself.
struct GradientTable {
  std::map<std::string, size_t> index;
  std::vector<std::string> texts;  // with the placeholder id "@ID@"
  std::vector<bool> image;         // texts[i] is a picture pattern
  std::map<const Picture*, std::string> png_cache;
  size_t add(std::string t, bool is_image) {
    auto it = index.find(t);
    if (it != index.end()) return it->second;
    index.emplace(t, texts.size());
    texts.push_back(std::move(t));
    image.push_back(is_image);
    return texts.size() - 1;
  }
  size_t index_of(const Gradient& g, const std::string& children = {}) {
    std::string t;
    write_gradient(t, g, "@ID@", children);
    return add(std::move(t), false);
  }
  size_t index_of(const ImagePaint& im, const std::string& children = {}) {
    std::string t;
    write_image_pattern(t, im, "@ID@", children, png_cache);
    return add(std::move(t), true);
  }
  std::string id(size_t i, const std::string& prefix) const {
    return image[i] ? prefix + "aniclipart-image-" + std::to_string(i) : gradient_id(i, prefix);
  }
};

std::string paint_text(const Paint& p, GradientTable& table, const std::string& id_prefix = {},
                       const std::string& gradient_children = {}) {
  switch (p.kind) {
    case Paint::Kind::None: return "none";
    case Paint::Kind::Solid: return color_text(p.color);
    case Paint::Kind::Gradient:
      return "url(#" + table.id(table.index_of(p.gradient, gradient_children), id_prefix) + ")";
    case Paint::Kind::Image:
      if (!p.image.picture || p.image.picture->width <= 0 || p.image.picture->height <= 0) return "none";
      return "url(#" + table.id(table.index_of(p.image, gradient_children), id_prefix) + ")";
  }
  return "none";
}

void put_path_data(std::string& o, const std::vector<Contour>& contours) {
  bool first = true;
  for (const Contour& c : contours) {
    if (c.points.empty()) continue;
    if (!first) o += ' ';
    first = false;
    o += 'M';
    put_number(o, c.points[0].x);
    o += ' ';
    put_number(o, c.points[0].y);
    for (size_t i = 1; i + 2 < c.points.size(); i += 3) {
      o += 'C';
      for (int k = 0; k < 3; ++k) {
        if (k) o += ' ';
        put_number(o, c.points[i + k].x);
        o += ' ';
        put_number(o, c.points[i + k].y);
      }
    }
    if (c.closed) o += 'Z';
  }
}

// One level of <g> / <mask> nesting around a path.
struct Frame {
  enum Kind { Plain, Opacity, Host, Mask };
  std::string id;
  int group;  // -1: a plain group (a Path::groups entry without an opacity group)
  Kind kind;
  bool operator==(const Frame& f) const { return id == f.id && group == f.group && kind == f.kind; }
};

// For each group, its mask child (-1: none).
std::vector<int> mask_children(const Scene& s) {
  std::vector<int> m(s.opacity_groups.size(), -1);
  for (size_t g = 0; g < s.opacity_groups.size(); ++g) {
    const OpacityGroup& og = s.opacity_groups[g];
    if (og.role != OpacityGroup::Role::Content && og.parent >= 0 && og.parent < static_cast<int>(m.size()))
      m[static_cast<size_t>(og.parent)] = static_cast<int>(g);
  }
  return m;
}

// The frames around a path, outermost first: its Path::groups entries merged with its group chain.
// A content group is the entry Path::groups[depth] (or, with depth unknown, the entry with its id);
// mask groups and mask hosts are frames of their own, placed before entry `depth`.
std::vector<Frame> frames_of(const Path& p, const Scene& s, const std::vector<int>& masks) {
  std::vector<int> chain;
  for (int g = p.opacity_group; g >= 0 && g < static_cast<int>(s.opacity_groups.size()) && chain.size() < 10000;
       g = s.opacity_groups[static_cast<size_t>(g)].parent)
    chain.insert(chain.begin(), g);
  auto group = [&](size_t j) -> const OpacityGroup& { return s.opacity_groups[static_cast<size_t>(chain[j])]; };
  auto structural = [&](size_t j) {
    return group(j).role != OpacityGroup::Role::Content || masks[static_cast<size_t>(chain[j])] >= 0;
  };
  auto structural_frame = [&](size_t j) {
    return Frame{group(j).id, chain[j], group(j).role != OpacityGroup::Role::Content ? Frame::Mask : Frame::Host};
  };
  std::vector<Frame> frames;
  size_t j = 0;
  for (size_t i = 0; i <= p.groups.size(); ++i) {
    // Groups before entry i: mask groups, hosts, and content groups of no container (the root's).
    while (j < chain.size() && group(j).depth == static_cast<int>(i) &&
           (structural(j) || i == p.groups.size() || group(j).id != p.groups[i]))
      frames.push_back(structural(j) ? structural_frame(j) : Frame{group(j).id, chain[j], Frame::Opacity}), ++j;
    if (i == p.groups.size()) break;
    const std::string& id = p.groups[i];
    const bool match = j < chain.size() && !structural(j) && group(j).id == id &&
                       (group(j).depth == static_cast<int>(i) || group(j).depth < 0);
    if (match) frames.push_back({id, chain[j++], Frame::Opacity});
    else frames.push_back({id, -1, Frame::Plain});
  }
  for (; j < chain.size(); ++j)
    frames.push_back(structural(j) ? structural_frame(j) : Frame{group(j).id, chain[j], Frame::Opacity});
  return frames;
}

std::string mask_id(size_t group, const std::string& prefix) { return prefix + "aniclipart-mask-" + std::to_string(group); }

std::string filter_id(size_t group, const std::string& prefix) {
  return prefix + "aniclipart-filter-" + std::to_string(group);
}

// The <filter> of filtered group g, in canvas pixels (user space of the written document): its
// region is the group's control-point box grown by the filter's margins, primitives in
// userSpaceOnUse units with explicit subregions, results named r0, r1, ….
void write_filter(std::string& o, const Scene& s, size_t g, const std::string& prefix) {
  const Filter& f = s.filters[static_cast<size_t>(s.opacity_groups[g].filter)];
  double b[4];
  if (!group_points_box(s, static_cast<int>(g), b)) b[0] = b[1] = b[2] = b[3] = 0;
  double x0 = b[0], y0 = b[1], x1 = b[2], y1 = b[3];
  x0 -= f.grow_left, y0 -= f.grow_top, x1 += f.grow_right, y1 += f.grow_bottom;
  o += "<filter id=\"" + filter_id(g, prefix) + "\" aniclipart:id=\"" + escape(f.id) +
       "\" filterUnits=\"userSpaceOnUse\" primitiveUnits=\"userSpaceOnUse\" x=\"" + num(x0) + "\" y=\"" + num(y0) +
       "\" width=\"" + num(x1 - x0) + "\" height=\"" + num(y1 - y0) + "\">\n";
  auto input = [](int k) {
    return k == FilterPrimitive::kSourceAlpha ? std::string("SourceAlpha")
           : k < 0                            ? std::string("SourceGraphic")
                                              : "r" + std::to_string(k);
  };
  using T = FilterPrimitive::Type;
  static const char* const kOperators[] = {"over", "in", "out", "atop", "xor", "arithmetic"};
  static const char* const kModes[] = {"normal",     "multiply",   "screen",     "darken",     "lighten",
                                       "overlay",    "color-dodge", "color-burn", "hard-light", "soft-light",
                                       "difference", "exclusion",  "hue",        "saturation", "color",
                                       "luminosity"};
  for (size_t k = 0; k < f.primitives.size(); ++k) {
    const FilterPrimitive& p = f.primitives[k];
    const char* name = p.type == T::GaussianBlur ? "feGaussianBlur" : p.type == T::Offset ? "feOffset"
                       : p.type == T::Flood      ? "feFlood"        : p.type == T::Merge  ? "feMerge"
                       : p.type == T::Composite  ? "feComposite"    : p.type == T::ColorMatrix ? "feColorMatrix"
                                                                                           : "feBlend";
    o += std::string("  <") + name + " result=\"r" + std::to_string(k) + "\" color-interpolation-filters=\"" +
         (p.linear_rgb ? "linearRGB" : "sRGB") + "\"";
    if (p.has_subregion)
      o += " x=\"" + num(x0 + p.sub_x0) + "\" y=\"" + num(y0 + p.sub_y0) + "\" width=\"" + num(p.sub_x1 - p.sub_x0) +
           "\" height=\"" + num(p.sub_y1 - p.sub_y0) + "\"";
    if (p.type != T::Flood && p.type != T::Merge && !p.inputs.empty()) o += " in=\"" + input(p.inputs[0]) + "\"";
    if ((p.type == T::Composite || p.type == T::Blend) && p.inputs.size() > 1) o += " in2=\"" + input(p.inputs[1]) + "\"";
    switch (p.type) {
      case T::GaussianBlur: o += " stdDeviation=\"" + num(p.std_dev_x) + " " + num(p.std_dev_y) + "\"/>\n"; break;
      case T::Offset: o += " dx=\"" + num(p.offset.x) + "\" dy=\"" + num(p.offset.y) + "\"/>\n"; break;
      case T::Flood: {
        Rgba c = p.flood;
        const float a = c.a;
        c.a = 1;
        o += " flood-color=\"" + rgb_text(c) + "\" flood-opacity=\"" + num(static_cast<double>(a)) + "\"/>\n";
        break;
      }
      case T::Composite:
        o += std::string(" operator=\"") + kOperators[static_cast<int>(p.composite)] + "\" k1=\"" + num(p.k1) +
             "\" k2=\"" + num(p.k2) + "\" k3=\"" + num(p.k3) + "\" k4=\"" + num(p.k4) + "\"/>\n";
        break;
      case T::ColorMatrix: {
        o += " type=\"matrix\" values=\"";
        for (size_t i = 0; i < p.matrix.size(); ++i) o += (i ? " " : "") + num(p.matrix[i]);
        o += "\"/>\n";
        break;
      }
      case T::Blend: o += std::string(" mode=\"") + kModes[static_cast<int>(p.blend)] + "\"/>\n"; break;
      case T::Merge:
        o += ">\n";
        for (int in : p.inputs) o += "    <feMergeNode in=\"" + input(in) + "\"/>\n";
        o += "  </feMerge>\n";
        break;
    }
  }
  o += "</filter>\n";
}

}  // namespace

std::string path_data(const std::vector<Contour>& contours) {
  std::string o;
  put_path_data(o, contours);
  return o;
}

std::string write_svg(const Scene& scene) { return write_svg(scene, SvgWriteHooks{}); }

std::string write_svg(const Scene& scene, const SvgWriteHooks& hooks) {
  GradientTable table;
  std::vector<size_t> filtered;  // groups written with a filter
  std::string body = hooks.body_prefix;
  std::vector<Frame> open;
  const std::vector<int> masks = mask_children(scene);
  auto close = [&] {
    body += open.back().kind == Frame::Mask ? "</mask>\n" : "</g>\n";
    open.pop_back();
  };
  for (size_t path_index = 0; path_index < scene.paths.size(); ++path_index) {
    const Path& p = scene.paths[path_index];
    const std::vector<Frame> frames = frames_of(p, scene, masks);
    size_t k = 0;
    while (k < open.size() && k < frames.size() && open[k] == frames[k]) ++k;
    while (open.size() > k) close();
    for (; k < frames.size(); ++k) {
      const Frame& fr = frames[k];
      const OpacityGroup* og = fr.group >= 0 ? &scene.opacity_groups[static_cast<size_t>(fr.group)] : nullptr;
      if (fr.kind == Frame::Mask) {
        // Mask content in canvas pixels; its region is unbounded here (a region clip, when the
        // source had one, is among the mask's paths).
        body += "<mask id=\"" + mask_id(static_cast<size_t>(fr.group), hooks.id_prefix) + "\"";
        if (!fr.id.empty()) body += " aniclipart:id=\"" + escape(fr.id) + "\"";
        body += std::string(" mask-type=\"") + (og->role == OpacityGroup::Role::MaskAlpha ? "alpha" : "luminance") +
                "\" maskUnits=\"userSpaceOnUse\" maskContentUnits=\"userSpaceOnUse\" x=\"-1e7\" y=\"-1e7\" "
                "width=\"2e7\" height=\"2e7\" aniclipart:region=\"none\">\n";
      } else {
        body += "<g";
        if (!fr.id.empty()) body += " id=\"" + escape(fr.id) + "\"";
        if (fr.kind == Frame::Host) {
          body += " aniclipart:host=\"\" mask=\"url(#" +
                  mask_id(static_cast<size_t>(masks[static_cast<size_t>(fr.group)]), hooks.id_prefix) + ")\"";
        }
        if (og && (fr.kind == Frame::Opacity || og->opacity != 1))
          body += " opacity=\"" + num(static_cast<double>(og->opacity)) + "\"";
        if (og && og->filter >= 0 && og->filter < static_cast<int>(scene.filters.size())) {
          body += " filter=\"url(#" + filter_id(static_cast<size_t>(fr.group), hooks.id_prefix) + ")\"";
          filtered.push_back(static_cast<size_t>(fr.group));
        }
        body += ">\n";
      }
      open.push_back(fr);
    }
    body += "<path";
    if (!p.id.empty()) body += " id=\"" + escape(p.id) + "\"";
    if (p.element != "path") body += " aniclipart:element=\"" + escape(p.element) + "\"";
    body += " d=\"";
    put_path_data(body, p.contours);
    const std::string fill_children = hooks.gradient_children ? hooks.gradient_children(path_index, false) : "";
    const std::string stroke_children = hooks.gradient_children ? hooks.gradient_children(path_index, true) : "";
    body += "\" fill=\"" + paint_text(p.fill, table, hooks.id_prefix, fill_children) + "\" fill-opacity=\"" + num(static_cast<double>(p.fill.opacity)) +
            "\" fill-rule=\"" + (p.fill_rule == FillRule::NonZero ? "nonzero" : "evenodd") + "\"";
    body += " stroke=\"" + paint_text(p.stroke, table, hooks.id_prefix, stroke_children) + "\" stroke-opacity=\"" +
            num(static_cast<double>(p.stroke.opacity)) + "\"";
    const StrokeStyle& st = p.stroke_style;
    body += " stroke-width=\"" + num(st.width) + "\" stroke-linecap=\"";
    body += st.cap == LineCap::Butt ? "butt" : st.cap == LineCap::Round ? "round" : "square";
    body += "\" stroke-linejoin=\"";
    body += st.join == LineJoin::Miter ? "miter" : st.join == LineJoin::Round ? "round" : "bevel";
    body += "\" stroke-miterlimit=\"" + num(st.miter_limit) + "\" stroke-dasharray=\"";
    if (st.dashes.empty()) {
      body += "none";
    } else {
      for (size_t i = 0; i < st.dashes.size(); ++i) body += (i ? " " : "") + num(st.dashes[i]);
    }
    body += "\" stroke-dashoffset=\"" + num(st.dash_offset) + "\" opacity=\"" + num(static_cast<double>(p.opacity)) + "\"";
    const std::string children = hooks.path_children ? hooks.path_children(path_index) : "";
    body += children.empty() ? "/>\n" : ">\n" + children + "</path>\n";
  }
  while (!open.empty()) close();
  std::string o = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  // The reader parses the root's numbers in single precision and converts units in double, as
  // librsvg does. A size that is a float in px gets a matching viewBox; any other (e.g. 400pt =
  // 533.33… px) is written in the unit that reproduces it exactly, without a viewBox (user units
  // are then pixels), so that reading the output gives back the same size and points.
  const std::string w = exact_length(scene.width), h = exact_length(scene.height);
  const bool float_px = w.find_first_not_of("0123456789.e+-") == std::string::npos &&
                        h.find_first_not_of("0123456789.e+-") == std::string::npos;
  o += "<svg xmlns=\"http://www.w3.org/2000/svg\" xmlns:aniclipart=\"urn:aniclipart:svg\" width=\"" + w +
       "\" height=\"" + h + "\"" +
       (float_px ? " viewBox=\"0 0 " + num(scene.width) + " " + num(scene.height) + "\"" : std::string()) + ">\n";
  if (!table.texts.empty() || !filtered.empty()) {
    o += "<defs>\n";
    for (size_t i = 0; i < table.texts.size(); ++i) {
      std::string t = table.texts[i];
      t.replace(t.find("@ID@"), 4, table.id(i, hooks.id_prefix));
      o += t;
    }
    for (size_t g : filtered) write_filter(o, scene, g, hooks.id_prefix);
    o += "</defs>\n";
  }
  o += body;
  o += "</svg>\n";
  return o;
}

}  // namespace aniclipart::svg
