// <image>: raster pictures (PNG, JPEG, GIF, WebP; data: URIs or files next to the document) become
// a rectangle path filled with an image paint; SVG documents (.svg, .svgz) are read and their paths
// embedded, so they animate like the rest of the drawing. docs/svg.md "Images".
#include <sys/stat.h>

#include <algorithm>
#include <cstdlib>
#include <cmath>
#include <memory>

#include "aniclipart/core/atomic_file.h"
#include "aniclipart/core/error.h"
#include "aniclipart/imageio/decode_image.h"
#include "aniclipart/svg/document_size.h"
#include "aniclipart/svg/parse_transform.h"
#include "svg/scene_builder.h"
#include "svg/xml_names.h"

namespace aniclipart::svg::detail {
namespace {

constexpr size_t kMaxImageBytes = size_t(64) << 20;  // encoded picture or document

int base64_value(unsigned char c) {
  if (c >= 'A' && c <= 'Z') return c - 'A';
  if (c >= 'a' && c <= 'z') return c - 'a' + 26;
  if (c >= '0' && c <= '9') return c - '0' + 52;
  if (c == '+' || c == '-') return 62;
  if (c == '/' || c == '_') return 63;
  return -1;
}

// Base64 (standard or URL alphabet; white space skipped; stops at '=' or the first other byte).
std::string decode_base64(std::string_view s) {
  std::string out;
  out.reserve(s.size() * 3 / 4);
  unsigned acc = 0;
  int bits = 0;
  for (unsigned char c : s) {
    if (c == ' ' || c == '\t' || c == '\r' || c == '\n') continue;
    const int v = base64_value(c);
    if (v < 0) break;
    acc = (acc << 6) | static_cast<unsigned>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<char>((acc >> bits) & 0xff));
    }
  }
  return out;
}

std::string percent_decode(std::string_view s) {
  std::string out;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '%' && i + 2 < s.size() && std::isxdigit(static_cast<unsigned char>(s[i + 1])) &&
        std::isxdigit(static_cast<unsigned char>(s[i + 2]))) {
      out.push_back(static_cast<char>(std::stoi(std::string(s.substr(i + 1, 2)), nullptr, 16)));
      i += 2;
    } else {
      out.push_back(s[i]);
    }
  }
  return out;
}

bool is_regular_file(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

std::string folder_of(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
}

}  // namespace

// The bytes an <image> href points at: a data: URI's payload, or a file's contents (relative to
// the document's folder; file: URLs too). Sets `file` to the path read ("" for data). False (with
// a warning) when there is nothing usable.
bool SceneBuilder::image_bytes(const std::string& href, std::string& bytes, std::string& file) {
  file.clear();
  std::string_view h = trim(href);
  if (h.substr(0, 5) == "data:") {
    const size_t comma = h.find(',');
    if (comma == std::string_view::npos) {
      warnings_.add("<image> with a malformed data: URI not drawn");
      return false;
    }
    const std::string_view meta = h.substr(5, comma - 5), payload = h.substr(comma + 1);
    const bool base64 = meta.size() >= 7 && meta.substr(meta.size() - 7) == ";base64";
    bytes = base64 ? decode_base64(payload) : percent_decode(payload);
    return true;
  }
  if (h.substr(0, 7) == "http://" || h.substr(0, 8) == "https://" || h.substr(0, 4) == "ftp:") {
    warnings_.add("<image> linking a network URL not drawn (nothing is fetched)");
    return false;
  }
  std::string path(h.substr(0, 7) == "file://" ? percent_decode(h.substr(7)) : std::string(h));
  if (path.empty()) return false;
  if (!options_.allow_external_files) {
    warnings_.add("<image> linking a file from a document embedded in a data: URI not drawn");
    return false;
  }
  if (path[0] != '/') path = options_.resource_dir + path;
  if (!is_regular_file(path)) {
    warnings_.add("<image> whose file is missing not drawn");
    return false;
  }
  if (char* real = ::realpath(path.c_str(), nullptr)) {
    path = real;
    std::free(real);
  }
  struct stat st;
  if (::stat(path.c_str(), &st) == 0 && static_cast<size_t>(st.st_size) > kMaxImageBytes) {
    warnings_.add("<image> file above 64 MiB not drawn");
    return false;
  }
  try {
    bytes = core::read_file(path);
  } catch (const Error&) {
    warnings_.add("<image> whose file cannot be read not drawn");
    return false;
  }
  file = path;
  return true;
}

void SceneBuilder::render_image(const pugi::xml_node& el, const Frame& f) {
  const std::string href = href_of(el);
  if (href.empty()) return;
  std::string bytes, file;
  if (!image_bytes(href, bytes, file)) return;
  if (bytes.size() > kMaxImageBytes) {
    warnings_.add("<image> data above 64 MiB not drawn");
    return;
  }
  // Document budgets (many <image>s of one big file): 256 MiB read, 4 × max_image_pixels decoded.
  image_bytes_read_ += static_cast<double>(bytes.size());
  if (image_bytes_read_ > double(kMaxImageBytes) * 4) {
    warnings_.add("<image>s beyond 256 MiB of picture data in the document not drawn");
    return;
  }
  const std::string id = el.attribute("id").value();
  const std::string name = file.empty() ? where(el) + " (embedded image)" : file;
  imageio::ImageFormat format = imageio::sniff_image_format(bytes);
  std::shared_ptr<Picture> picture;
  Scene document;
  bool vector = false;
  try {
    if (format == imageio::ImageFormat::Svgz) {
      bytes = imageio::gunzip(bytes, name, kMaxImageBytes);
      format = imageio::ImageFormat::Svg;
    }
    if (format == imageio::ImageFormat::Svg) {
      if (static_cast<int>(options_.documents_above.size()) + 1 > options_.max_image_nesting) {
        warnings_.add("<image> SVG documents nested too deep not drawn");
        return;
      }
      if (!file.empty() && std::find(options_.documents_above.begin(), options_.documents_above.end(), file) !=
                               options_.documents_above.end()) {
        warnings_.add("<image> showing a document that contains it (a cycle) not drawn");
        return;
      }
      ReadOptions sub = options_;
      sub.documents_above.push_back(file.empty() ? std::string("(embedded)") : file);
      if (!file.empty()) sub.resource_dir = folder_of(file);
      else sub.allow_external_files = false;
      sub.max_elements = options_.max_elements > visited_ ? options_.max_elements - visited_ : 0;
      sub.max_points = options_.max_points > points_ ? options_.max_points - points_ : 0;
      document = read_svg_string(bytes, name, sub);
      vector = true;
    } else {
      imageio::ImageRgba8 img = imageio::decode_raster_image(bytes, name, options_.max_image_pixels);
      image_pixels_ += static_cast<double>(img.width) * img.height;
      if (image_pixels_ > 4 * options_.max_image_pixels) {
        warnings_.add("<image>s beyond the document's picture budget not drawn");
        return;
      }
      picture = std::make_shared<Picture>();
      picture->width = img.width;
      picture->height = img.height;
      picture->rgba = std::move(img.pixels);
    }
  } catch (const Error& e) {
    warnings_.add(str_cat("<image> that cannot be decoded not drawn (", e.what(), ")"));
    return;
  }
  const double nat_w = vector ? document.width : picture->width;
  const double nat_h = vector ? document.height : picture->height;
  if (!(nat_w > 0 && nat_h > 0)) return;

  // The viewport: x, y, width, height; a missing or "auto" size is the natural one (or follows
  // the other at the picture's aspect ratio).
  const double fs = f.style.font_size;
  auto size_attr = [&](const char* attr, double base, bool& present) {
    present = false;
    const pugi::xml_attribute a = el.attribute(attr);
    if (!a || trim(a.value()) == "auto") return 0.0;
    return length_attr(el, attr, 0, base, fs, &present);
  };
  bool has_w = false, has_h = false;
  double w = size_attr("width", f.vp_w, has_w), h = size_attr("height", f.vp_h, has_h);
  if (!has_w && !has_h) w = nat_w, h = nat_h;
  else if (!has_w) w = h * nat_w / nat_h;
  else if (!has_h) h = w * nat_h / nat_w;
  if (!(w > 0) || !(h > 0)) return;
  const double x = length_attr(el, "x", 0, f.vp_w, fs), y = length_attr(el, "y", 0, f.vp_h, fs);
  PreserveAspectRatio par;
  if (const pugi::xml_attribute p = el.attribute("preserveAspectRatio"))
    if (!parse_preserve_aspect_ratio(p.value(), par)) warnings_.add("invalid preserveAspectRatio ignored");
  const Affine fit = view_box_transform(ViewBox{0, 0, nat_w, nat_h}, par, x, y, w, h);

  if (vector) {
    for (const std::string& wline : document.warnings) warnings_.add("in an SVG <image>: " + wline);
    push_group(el, f.style);
    const size_t first_path = scene_.paths.size(), first_group = scene_.opacity_groups.size();
    embed_scene(document, f.ctm * fit);
    pop_group();
    if (!f.style.overflow_visible) clip_drawn_to_rect(first_path, first_group, f.ctm, x, y, w, h, id);
    return;
  }

  // Raster: a rectangle (the picture's rectangle within the viewport) filled with the picture.
  const Vec2 p0 = fit.apply({0, 0}), p1 = fit.apply({nat_w, nat_h});
  double rx0 = std::min(p0.x, p1.x), ry0 = std::min(p0.y, p1.y), rx1 = std::max(p0.x, p1.x), ry1 = std::max(p0.y, p1.y);
  if (!f.style.overflow_visible) {
    rx0 = std::max(rx0, x), ry0 = std::max(ry0, y), rx1 = std::min(rx1, x + w), ry1 = std::min(ry1, y + h);
  }
  if (!(rx1 > rx0) || !(ry1 > ry0)) return;
  Path p = rect_path(f.ctm, rx0, ry0, rx1 - rx0, ry1 - ry0, id);
  p.element = "image";
  p.fill = Paint{};
  if (f.style.visible && !emitting_clip_) {
    p.fill.kind = Paint::Kind::Image;
    p.fill.image.id = id;
    p.fill.image.picture = std::move(picture);
    p.fill.image.to_canvas = f.ctm * fit;
    p.fill.image.smooth = f.style.image_smooth;
  }
  for (const Contour& c : p.contours)
    for (const Vec2& v : c.points)
      if (!(std::fabs(v.x) <= options_.max_coordinate) || !(std::fabs(v.y) <= options_.max_coordinate))
        fail(el, str_cat("coordinates out of range (", v.x, ", ", v.y, ")"));
  points_ += p.point_count();
  p.opacity = static_cast<float>(f.style.opacity);
  p.opacity_group = materialize_opacity_groups();
  scene_.paths.push_back(std::move(p));
}

bool SceneBuilder::picture_paint(const pugi::xml_node& pattern, const Affine& ctm, Paint& out) {
  std::shared_ptr<const Picture>& cached = pictures_[pattern.internal_object()];
  if (!cached) {
    pugi::xml_node image;
    for (pugi::xml_node c = pattern.first_child(); c && !image; c = c.next_sibling())
      if (c.type() == pugi::node_element && svg_element_name(c) == "image") image = c;
    const std::string href = image ? href_of(image) : std::string();
    std::string bytes, file;
    if (href.compare(0, 5, "data:") != 0 || !image_bytes(href, bytes, file)) return false;
    try {
      imageio::ImageRgba8 img = imageio::decode_raster_image(bytes, where(image), options_.max_image_pixels);
      auto pic = std::make_shared<Picture>();
      pic->width = img.width;
      pic->height = img.height;
      pic->rgba = std::move(img.pixels);
      cached = std::move(pic);
    } catch (const Error& e) {
      warnings_.add(str_cat("picture pattern that cannot be decoded not drawn (", e.what(), ")"));
      return false;
    }
  }
  Affine t;
  if (const pugi::xml_attribute a = pattern.attribute("patternTransform"))
    if (!parse_transform(a.value(), t)) t = Affine{};
  out.kind = Paint::Kind::Image;
  out.image.id = pattern.attribute("aniclipart:id").value();
  out.image.picture = cached;
  out.image.to_canvas = ctm * t;
  out.image.smooth = true;
  for (pugi::xml_node c = pattern.first_child(); c; c = c.next_sibling())
    if (c.type() == pugi::node_element && svg_element_name(c) == "image") {
      const std::string r = c.attribute("image-rendering").value();
      out.image.smooth = !(r == "optimizeSpeed" || r == "pixelated" || r == "crisp-edges");
    }
  return true;
}

// Appends the paths and groups of `sub` (a document an <image> shows) mapped by `t`, inside the
// groups open now.
void SceneBuilder::embed_scene(const Scene& sub, const Affine& t) {
  const int parent = materialize_opacity_groups();
  const int base = static_cast<int>(scene_.opacity_groups.size());
  const int filter_base = static_cast<int>(scene_.filters.size());
  const int depth0 = static_cast<int>(groups_.size());
  const double sx = std::hypot(t.a, t.b), sy = std::hypot(t.c, t.d);
  for (Filter fl : sub.filters) {
    fl.grow_left *= sx, fl.grow_right *= sx, fl.grow_top *= sy, fl.grow_bottom *= sy;
    for (FilterPrimitive& p : fl.primitives) {
      p.sub_x0 *= sx, p.sub_x1 *= sx, p.sub_y0 *= sy, p.sub_y1 *= sy;
      p.std_dev_x *= sx, p.std_dev_y *= sy;
      p.offset = t.apply_linear(p.offset);
    }
    scene_.filters.push_back(std::move(fl));
  }
  for (OpacityGroup g : sub.opacity_groups) {
    g.parent = g.parent < 0 ? parent : g.parent + base;
    if (g.filter >= 0) g.filter += filter_base;
    if (g.depth >= 0) g.depth += depth0;
    scene_.opacity_groups.push_back(std::move(g));
  }
  const double scale = std::sqrt(std::fabs(t.det()));
  for (Path p : sub.paths) {
    for (Contour& c : p.contours)
      for (Vec2& v : c.points) {
        v = t.apply(v);
        if (!(std::fabs(v.x) <= options_.max_coordinate) || !(std::fabs(v.y) <= options_.max_coordinate))
          throw BadInput(str_cat("coordinates out of range (", v.x, ", ", v.y, ") in an SVG <image>"));
      }
    for (Paint* paint : {&p.fill, &p.stroke}) {
      if (paint->kind == Paint::Kind::Gradient) paint->gradient.to_canvas = t * paint->gradient.to_canvas;
      if (paint->kind == Paint::Kind::Image) paint->image.to_canvas = t * paint->image.to_canvas;
    }
    p.stroke_style.width *= scale;
    for (double& d : p.stroke_style.dashes) d *= scale;
    p.stroke_style.dash_offset *= scale;
    std::vector<std::string> g = groups_;
    g.insert(g.end(), p.groups.begin(), p.groups.end());
    p.groups = std::move(g);
    p.opacity_group = p.opacity_group < 0 ? parent : p.opacity_group + base;
    points_ += p.point_count();
    scene_.paths.push_back(std::move(p));
  }
  if (points_ > options_.max_points)
    throw BadInput(str_cat("the document has more than ", options_.max_points, " Bézier points"));
}

}  // namespace aniclipart::svg::detail
