#include "svg/fonts.h"

#include <fontconfig/fontconfig.h>
#include <ft2build.h>
#include FT_FREETYPE_H
#include FT_OUTLINE_H
#include <hb-ft.h>
#include <hb.h>

#include <map>
#include <mutex>
#include <tuple>

#include "svg/number_lexer.h"

namespace aniclipart::svg::detail {

struct FontFace::Impl {
  FT_Face face = nullptr;
  hb_font_t* font = nullptr;
};

FontFace::~FontFace() {
  if (impl_) {
    if (impl_->font) hb_font_destroy(impl_->font);
    if (impl_->face) FT_Done_Face(impl_->face);
  }
}

std::vector<ShapedGlyph> FontFace::shape(const std::string& utf8) const {
  hb_buffer_t* buf = hb_buffer_create();
  hb_buffer_add_utf8(buf, utf8.data(), static_cast<int>(utf8.size()), 0, static_cast<int>(utf8.size()));
  hb_buffer_set_direction(buf, HB_DIRECTION_LTR);
  hb_buffer_guess_segment_properties(buf);
  hb_shape(impl_->font, buf, nullptr, 0);
  unsigned n = 0;
  const hb_glyph_info_t* info = hb_buffer_get_glyph_infos(buf, &n);
  const hb_glyph_position_t* pos = hb_buffer_get_glyph_positions(buf, &n);
  std::vector<ShapedGlyph> out(n);
  for (unsigned i = 0; i < n; ++i)
    out[i] = {info[i].codepoint, info[i].cluster, static_cast<double>(pos[i].x_advance),
              static_cast<double>(pos[i].y_advance), static_cast<double>(pos[i].x_offset),
              static_cast<double>(pos[i].y_offset)};
  hb_buffer_destroy(buf);
  return out;
}

namespace {

struct OutlineSink {
  std::vector<Contour> contours;
  Vec2 cur;
  void begin(Vec2 p) {
    contours.emplace_back();
    contours.back().closed = true;
    contours.back().points.push_back(p);
    cur = p;
  }
  void cubic(Vec2 a, Vec2 b, Vec2 p) {
    auto& pts = contours.back().points;
    pts.push_back(a);
    pts.push_back(b);
    pts.push_back(p);
    cur = p;
  }
};

Vec2 vec(const FT_Vector* v) { return {static_cast<double>(v->x), static_cast<double>(v->y)}; }

int move_to(const FT_Vector* to, void* user) {
  static_cast<OutlineSink*>(user)->begin(vec(to));
  return 0;
}
int line_to(const FT_Vector* to, void* user) {
  auto* s = static_cast<OutlineSink*>(user);
  const Vec2 a = s->cur, b = vec(to);
  s->cubic(a + (1.0 / 3) * (b - a), a + (2.0 / 3) * (b - a), b);
  return 0;
}
int conic_to(const FT_Vector* control, const FT_Vector* to, void* user) {
  auto* s = static_cast<OutlineSink*>(user);
  const Vec2 a = s->cur, c = vec(control), b = vec(to);
  s->cubic(a + (2.0 / 3) * (c - a), b + (2.0 / 3) * (c - b), b);
  return 0;
}
int cubic_to(const FT_Vector* c1, const FT_Vector* c2, const FT_Vector* to, void* user) {
  static_cast<OutlineSink*>(user)->cubic(vec(c1), vec(c2), vec(to));
  return 0;
}

}  // namespace

std::vector<Contour> FontFace::outline(unsigned glyph) const {
  if (FT_Load_Glyph(impl_->face, glyph, FT_LOAD_NO_SCALE | FT_LOAD_NO_HINTING | FT_LOAD_NO_BITMAP) != 0) return {};
  if (impl_->face->glyph->format != FT_GLYPH_FORMAT_OUTLINE) return {};
  FT_Outline_Funcs funcs{};
  funcs.move_to = move_to;
  funcs.line_to = line_to;
  funcs.conic_to = conic_to;
  funcs.cubic_to = cubic_to;
  OutlineSink sink;
  FT_Outline_Decompose(&impl_->face->glyph->outline, &funcs, &sink);
  // Drop the zero-length closing segments FreeType's decomposition leaves (the contour is closed).
  for (Contour& c : sink.contours)
    while (c.points.size() >= 4 && c.points.back() == c.points.front() && c.points[c.points.size() - 2] == c.points.back() &&
           c.points[c.points.size() - 3] == c.points.back())
      c.points.resize(c.points.size() - 3);
  return sink.contours;
}

struct FontLibrary::Impl {
  std::mutex mutex;
  FT_Library ft = nullptr;
  FcConfig* config = nullptr;
  std::map<std::pair<std::string, int>, std::unique_ptr<FontFace>> faces;           // (file, index)
  std::map<std::tuple<std::string, int, bool>, const FontFace*> matches;            // request → face
};

FontLibrary::FontLibrary() : impl_(std::make_unique<Impl>()) {
  FT_Init_FreeType(&impl_->ft);
  impl_->config = FcInitLoadConfigAndFonts();
}

FontLibrary& FontLibrary::shared() {
  static FontLibrary* library = new FontLibrary();  // never destroyed: faces may be used until exit
  return *library;
}

FontLibrary::~FontLibrary() {
  impl_->faces.clear();
  if (impl_->config) FcConfigDestroy(impl_->config);
  if (impl_->ft) FT_Done_FreeType(impl_->ft);
}

const FontFace* FontLibrary::match(const std::string& families, int weight, bool italic) {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  const auto key = std::make_tuple(families, weight, italic);
  if (const auto it = impl_->matches.find(key); it != impl_->matches.end()) return it->second;
  if (!impl_->ft || !impl_->config) return nullptr;
  FcPattern* pat = FcPatternCreate();
  // The family list: comma-separated, optionally quoted; CSS generic names map to fontconfig's.
  std::string_view rest = families;
  while (!rest.empty()) {
    const size_t comma = rest.find(',');
    std::string_view name = trim(rest.substr(0, comma));
    rest = comma == std::string_view::npos ? std::string_view() : rest.substr(comma + 1);
    if (name.size() >= 2 && (name.front() == '\'' || name.front() == '"') && name.back() == name.front())
      name = trim(name.substr(1, name.size() - 2));
    if (name.empty()) continue;
    std::string family(name);
    if (family == "sans-serif" || family == "sans") family = "sans-serif";
    FcPatternAddString(pat, FC_FAMILY, reinterpret_cast<const FcChar8*>(family.c_str()));
  }
  // No family of the list installed: fontconfig's own substitutes (metric aliases, generic
  // families) then its default, as librsvg (through Pango) gets them.
  FcPatternAddInteger(pat, FC_WEIGHT, FcWeightFromOpenType(weight));
  FcPatternAddInteger(pat, FC_SLANT, italic ? FC_SLANT_ITALIC : FC_SLANT_ROMAN);
  FcConfigSubstitute(impl_->config, pat, FcMatchPattern);
  FcDefaultSubstitute(pat);
  FcResult result;
  FcPattern* found = FcFontMatch(impl_->config, pat, &result);
  FcPatternDestroy(pat);
  const FontFace* face = nullptr;
  if (found) {
    FcChar8* file = nullptr;
    int index = 0;
    if (FcPatternGetString(found, FC_FILE, 0, &file) == FcResultMatch) {
      FcPatternGetInteger(found, FC_INDEX, 0, &index);
      const auto fkey = std::make_pair(std::string(reinterpret_cast<const char*>(file)), index);
      auto& slot = impl_->faces[fkey];
      if (!slot) {
        FT_Face ft_face = nullptr;
        if (FT_New_Face(impl_->ft, fkey.first.c_str(), index, &ft_face) == 0 && FT_IS_SCALABLE(ft_face)) {
          std::unique_ptr<FontFace> f(new FontFace());
          f->impl_ = std::make_unique<FontFace::Impl>();
          f->impl_->face = ft_face;
          f->units_per_em_ = ft_face->units_per_EM;
          f->file_ = fkey.first;
          hb_face_t* hb_face = hb_ft_face_create_referenced(ft_face);
          f->impl_->font = hb_font_create(hb_face);
          hb_face_destroy(hb_face);
          hb_font_set_scale(f->impl_->font, ft_face->units_per_EM, ft_face->units_per_EM);
          slot = std::move(f);
        } else if (ft_face) {
          FT_Done_Face(ft_face);
        }
      }
      face = slot.get();
    }
    FcPatternDestroy(found);
  }
  impl_->matches[key] = face;
  return face;
}

}  // namespace aniclipart::svg::detail
