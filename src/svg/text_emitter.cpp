// SceneBuilder: <text> and <tspan> turned into outlines at import, so that the letters are paths
// like any other (they are filled, stroked, clipped and animated as such).
//
// Layout: SVG 1.1 whitespace handling (xml:space default / preserve); x, y, dx, dy lists per
// character (the nearest element with a value wins); text chunks start at absolute positions and
// are aligned by text-anchor; runs of one style are shaped with HarfBuzz (kerning, ligatures) in
// the system font fontconfig picks for font-family / font-weight / font-style; letter-spacing and
// word-spacing; glyph outlines from FreeType, unhinted. Not supported (warned): textPath, tref,
// vertical writing modes; baseline-shift and dominant-baseline are ignored.
#include <algorithm>
#include <climits>
#include <cmath>
#include <cstring>
#include <optional>

#include "aniclipart/svg/length.h"
#include "svg/fonts.h"
#include "svg/number_lexer.h"
#include "svg/scene_builder.h"
#include "svg/xml_names.h"

namespace aniclipart::svg::detail {

namespace {

// Length of the UTF-8 sequence starting with byte c (1 for invalid bytes).
size_t utf8_length(unsigned char c) {
  if (c < 0x80) return 1;
  if ((c >> 5) == 0x6) return 2;
  if ((c >> 4) == 0xe) return 3;
  if ((c >> 3) == 0x1e) return 4;
  return 1;
}

}  // namespace

struct SceneBuilder::TextLayout {
  struct Span {
    pugi::xml_node el;
    Frame frame;
  };
  struct Char {
    std::string utf8;
    size_t span = 0;
    std::optional<double> x, y;
    double dx = 0, dy = 0;
  };
  std::vector<Span> spans;
  std::vector<Char> chars;
  bool last_space = true;  // default whitespace: a leading space is dropped
};

// Collects the characters of `el`'s subtree (text content, tspan, a) into `t`, with their spans
// and position attributes.
void SceneBuilder::collect_text(const pugi::xml_node& el, const Frame& f, bool preserve, TextLayout& t, int depth) {
  if (depth > options_.max_depth) fail(el, "text nested too deeply");
  // This element's position lists apply to its characters; recorded in pre-order, so that
  // applying them in order lets the nearest element's values win.
  const size_t entry = positions_.size();
  positions_.push_back({el, t.chars.size(), t.chars.size()});
  const std::string space = el.attribute("xml:space").value();
  if (space == "preserve") preserve = true;
  else if (space == "default") preserve = false;
  size_t span = SIZE_MAX;
  for (pugi::xml_node c = el.first_child(); c; c = c.next_sibling()) {
    if (c.type() == pugi::node_pcdata || c.type() == pugi::node_cdata) {
      if (span == SIZE_MAX || t.chars.empty() || t.chars.back().span != span) {
        t.spans.push_back({el, f});
        span = t.spans.size() - 1;
      }
      const std::string_view v = c.value();
      for (size_t i = 0; i < v.size();) {
        const size_t n = std::min(utf8_length(static_cast<unsigned char>(v[i])), v.size() - i);
        std::string ch(v.substr(i, n));
        i += n;
        if (ch == "\n" || ch == "\r") {
          if (!preserve) continue;
          ch = " ";
        }
        if (ch == "\t") ch = " ";
        if (!preserve && ch == " ") {
          if (t.last_space) continue;
          t.last_space = true;
        } else {
          t.last_space = false;
        }
        TextLayout::Char tc;
        tc.utf8 = std::move(ch);
        tc.span = span;
        t.chars.push_back(std::move(tc));
      }
    } else if (c.type() == pugi::node_element) {
      const std::string name = svg_element_name(c);
      if (name == "tspan" || name == "a") {
        Frame cf = f;
        cf.style = compute_style(f.style, c, sheet_, warnings_);
        if (!cf.style.display) continue;
        collect_text(c, cf, preserve, t, depth + 1);
        span = SIZE_MAX;
      } else if (name == "textPath" || name == "tref") {
        warnings_.add("<" + name + "> not rendered");
      }
    }
  }
  positions_[entry].end = t.chars.size();
}

void SceneBuilder::render_text(const pugi::xml_node& el, const Frame& f) {
  if (f.style.vertical_text) {
    warnings_.add("vertical text (writing-mode) not rendered");
    return;
  }
  TextLayout t;
  positions_.clear();
  collect_text(el, f, false, t, 0);
  // Trailing space (default whitespace handling).
  const bool preserve_root = std::string(el.attribute("xml:space").value()) == "preserve";
  while (!preserve_root && !t.chars.empty() && t.chars.back().utf8 == " ") t.chars.pop_back();
  if (t.chars.empty()) return;
  for (const PositionRange& r : positions_) {
    const size_t end = std::min(r.end, t.chars.size());
    for (const char* attr : {"x", "y", "dx", "dy"}) {
      const pugi::xml_attribute a = r.el.attribute(attr);
      if (!a) continue;
      Cursor cur(a.value());
      skip_ws(cur);
      const bool is_x = attr[std::strlen(attr) - 1] == 'x', absolute = attr[0] != 'd';
      for (size_t i = r.first; i < end && !cur.at_end(); ++i) {
        const char* b = cur.p;
        while (!cur.at_end() && !is_ws(cur.peek()) && cur.peek() != ',') ++cur.p;
        Length l;
        if (parse_length(std::string(b, cur.p), l) != LengthStatus::Ok) break;
        const double v = length_to_px(l, f.style.font_size, is_x ? f.vp_w : f.vp_h);
        if (absolute) (is_x ? t.chars[i].x : t.chars[i].y) = v;
        else (is_x ? t.chars[i].dx : t.chars[i].dy) = v;
        skip_comma_ws(cur);
      }
    }
  }
  FontLibrary& fonts = FontLibrary::shared();

  // Layout: runs of one span without positioned characters inside, shaped as one string.
  struct Placed {
    const FontFace* face;
    unsigned glyph;
    double x, y, scale;
    size_t span, chunk;
  };
  std::vector<Placed> glyphs;
  std::vector<std::pair<double, double>> chunk_extent;  // start x, end x
  std::vector<int> chunk_anchor;
  double pen_x = 0, pen_y = 0;
  size_t i = 0;
  while (i < t.chars.size()) {
    size_t j = i + 1;
    while (j < t.chars.size() && t.chars[j].span == t.chars[i].span && !t.chars[j].x && !t.chars[j].y &&
           t.chars[j].dx == 0 && t.chars[j].dy == 0)
      ++j;
    const TextLayout::Char& first = t.chars[i];
    const TextLayout::Span& span = t.spans[first.span];
    const ComputedStyle& st = span.frame.style;
    if (first.x || first.y || chunk_extent.empty()) {
      if (first.x) pen_x = *first.x;
      if (first.y) pen_y = *first.y;
      chunk_extent.push_back({pen_x, pen_x});
      chunk_anchor.push_back(st.text_anchor);
    }
    pen_x += first.dx;
    pen_y += first.dy;
    std::string run;
    std::vector<size_t> char_at_byte;  // run byte offset → char index
    for (size_t k = i; k < j; ++k) {
      for (size_t b = 0; b < t.chars[k].utf8.size(); ++b) char_at_byte.push_back(k);
      run += t.chars[k].utf8;
    }
    const FontFace* face = fonts.match(st.font_family, st.font_weight, st.font_italic);
    if (!face) {
      warnings_.add("no system font for <text>: not rendered");
      return;
    }
    const double scale = st.font_size / face->units_per_em();
    const double diag = std::sqrt((f.vp_w * f.vp_w + f.vp_h * f.vp_h) / 2);
    const double letter = length_to_px(st.letter_spacing, st.font_size, diag);
    const double word = length_to_px(st.word_spacing, st.font_size, diag);
    unsigned last_cluster = UINT_MAX;
    for (const ShapedGlyph& g : face->shape(run)) {
      glyphs.push_back({face, g.glyph, pen_x + g.x_offset * scale, pen_y - g.y_offset * scale, scale, first.span,
                        chunk_extent.size() - 1});
      pen_x += g.x_advance * scale;
      pen_y -= g.y_advance * scale;
      if (g.cluster != last_cluster) {
        pen_x += letter;
        const size_t ci = g.cluster < char_at_byte.size() ? char_at_byte[g.cluster] : i;
        if (t.chars[ci].utf8 == " ") pen_x += word;
        last_cluster = g.cluster;
      }
    }
    chunk_extent.back().second = pen_x;
    i = j;
  }
  // text-anchor: shift each chunk by its width × 0, ½ or 1.
  std::vector<double> shift(chunk_extent.size(), 0);
  for (size_t c = 0; c < chunk_extent.size(); ++c)
    shift[c] = -(chunk_extent[c].second - chunk_extent[c].first) * 0.5 * chunk_anchor[c];

  // Emit one path per span, in order.
  size_t g = 0;
  while (g < glyphs.size()) {
    const size_t span = glyphs[g].span;
    std::vector<Contour> contours;
    for (; g < glyphs.size() && glyphs[g].span == span; ++g) {
      const Placed& p = glyphs[g];
      for (Contour c : p.face->outline(p.glyph)) {
        for (Vec2& v : c.points) v = {p.x + shift[p.chunk] + v.x * p.scale, p.y - v.y * p.scale};
        contours.push_back(std::move(c));
      }
    }
    if (contours.empty()) continue;
    const TextLayout::Span& s = t.spans[span];
    Frame sf = s.frame;
    sf.ctm = f.ctm;
    emit(s.el, "text", std::move(contours), sf);
  }
}

}  // namespace aniclipart::svg::detail
