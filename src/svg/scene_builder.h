// The document walker behind read_svg(): resolves structure (groups, use/symbol, nested svg,
// switch), transforms, styles and paints, and emits one svg::Path per rendered shape. Internal.
#pragma once

#include <pugixml.hpp>

#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include "aniclipart/svg/geometry.h"
#include "aniclipart/svg/read_svg.h"
#include "aniclipart/svg/scene.h"
#include "svg/css_stylesheet.h"
#include "svg/fonts.h"
#include "svg/gradients.h"
#include "svg/style.h"
#include "svg/warnings.h"

namespace aniclipart::svg::detail {

/// Thrown inside the module for bad input; read_svg_*() turns it into Error(BadInput) with the
/// file name.
struct BadInput : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class SceneBuilder {
 public:
  SceneBuilder(const pugi::xml_document& doc, const std::string& source_text, const ReadOptions& options);
  Scene build();

 private:
  struct Frame {
    Affine ctm;
    ComputedStyle style;
    double vp_w = 0, vp_h = 0;  ///< viewport, user units, for percentages
    /// SVG 2 context-fill / context-stroke: the paints of the element a marker is on, or of the <use>.
    bool has_context = false;
    PaintSpec context_fill, context_stroke;
  };
  struct PendingGroup {
    std::string id;
    float opacity = 1;
    int index = -1;  ///< into Scene::opacity_groups once a path inside is emitted (-2: no group)
    OpacityGroup::Role role = OpacityGroup::Role::Content;
    int depth = -1;  ///< OpacityGroup::depth
  };

  void collect();
  void render_element(const pugi::xml_node& el, const Frame& parent, int depth);
  void render_children(const pugi::xml_node& el, const Frame& frame, int depth);
  void render_use(const pugi::xml_node& el, const Frame& frame, int depth);
  bool use_is_cyclic(const pugi::xml_node& use);
  Affine element_transform(const ComputedStyle& style, double vp_w, double vp_h);
  void render_viewport(const pugi::xml_node& el, const pugi::xml_node* use, const Frame& frame, int depth);
  // Clip paths, masks and viewport clips (mask_emitter.cpp).
  void with_masks(const pugi::xml_node& el, const Frame& f, const std::function<void()>& content);
  pugi::xml_node mask_reference(const std::string& value, const char* element_name);
  ComputedStyle lineage_style(const pugi::xml_node& el);
  Box user_bbox(size_t first_path, const Affine& ctm) const;
  void erase_from(size_t first_path, size_t first_group);
  void render_mask_group(const pugi::xml_node& ref, const Affine& ctm, double vp_w, double vp_h, const Box& bbox);
  void render_clip_children(const pugi::xml_node& clip, const Frame& f);
  void clip_to_rect(const Affine& ctm, double x, double y, double w, double h, const std::string& id,
                    const std::function<void()>& content);
  void clip_drawn_to_rect(size_t first_path, size_t first_group, const Affine& ctm, double x, double y, double w,
                          double h, const std::string& id);
  // Pattern paint servers (pattern_emitter.cpp).
  pugi::xml_node pattern_of(const PaintSpec& spec) const;
  void emit_parts(const pugi::xml_node& el, const std::string& name, const std::vector<Contour>& contours,
                  const Frame& f);
  // Text (text_emitter.cpp).
  struct TextLayout;
  struct PositionRange {
    pugi::xml_node el;
    size_t first = 0, end = 0;  ///< its characters
  };
  void render_text(const pugi::xml_node& el, const Frame& f);
  void collect_text(const pugi::xml_node& el, const Frame& f, bool preserve, TextLayout& t, int depth);
  // Filters (filter_emitter.cpp).
  void filtered(const pugi::xml_node& el, Frame& f, const std::function<void()>& content);
  void with_filter(const pugi::xml_node& el, const pugi::xml_node& filter, Frame& f, double opacity,
                   const std::function<void()>& content);
  pugi::xml_node filter_reference(const std::string& value);
  /// The <filter> `value` references when it exists and has only supported primitives (else a
  /// warning and a null node: the element is drawn unfiltered).
  pugi::xml_node usable_filter(const std::string& value);
  // Images (image_emitter.cpp).
  bool image_bytes(const std::string& href, std::string& bytes, std::string& file);
  void render_image(const pugi::xml_node& el, const Frame& f);
  void embed_scene(const Scene& sub, const Affine& t);
  /// A pattern written by write_svg for a picture paint (aniclipart:picture) back to that paint.
  bool picture_paint(const pugi::xml_node& pattern, const Affine& ctm, Paint& out);
  // Markers (marker_emitter.cpp).
  bool has_markers(const std::string& name, const ComputedStyle& style) const;
  void render_markers(const std::vector<Contour>& contours, const Frame& f);
  /// False when the pattern is an invalid paint (objectBoundingBox on an element without area) or
  /// beyond the tile budgets: the caller then uses the paint's fallback.
  bool render_pattern_host(const pugi::xml_node& pattern, double paint_opacity, const pugi::xml_node& el,
                           const std::string& name, const std::vector<Contour>& contours, const Frame& f,
                           const Frame& mask_frame, double grow);
  Path rect_path(const Affine& ctm, double x, double y, double w, double h, const std::string& id) const;
  void render_shape(const pugi::xml_node& el, const std::string& name, const Frame& frame);
  /// Emits a shape: split into parts (paint-order, patterns, markers) when needed, else emit_plain.
  void emit(const pugi::xml_node& el, const std::string& name, std::vector<Contour> contours,
            const Frame& frame);
  /// Emits one Path with the frame's fill and stroke.
  void emit_plain(const pugi::xml_node& el, const std::string& name, std::vector<Contour> contours,
                  const Frame& frame);
  Paint resolve_paint(const PaintSpec& spec, double opacity, const std::vector<Contour>& user_contours,
                      const Frame& frame);
  void warn_unsupported_properties(const pugi::xml_node& el, const ComputedStyle& s);
  void push_group(const pugi::xml_node& el, const ComputedStyle& s);
  void pop_group();
  int materialize_opacity_groups();
  double length_attr(const pugi::xml_node& el, const char* name, double fallback, double percent_base,
                     double font_size, bool* present = nullptr);
  [[noreturn]] void fail(const pugi::xml_node& el, const std::string& what) const;
  std::string where(const pugi::xml_node& el) const;

  const pugi::xml_document& doc_;
  const std::string& text_;
  ReadOptions options_;
  Scene scene_;
  Warnings warnings_;
  Stylesheet sheet_;
  IdMap ids_;
  std::vector<std::string> groups_;
  std::vector<PendingGroup> opacity_stack_;
  std::vector<pugi::xml_node> use_stack_;
  std::unordered_map<const void*, int> use_cycle_state_;
  std::vector<pugi::xml_node> mask_stack_;     ///< clipPath / mask elements being drawn (cycle guard)
  std::vector<pugi::xml_node> pattern_stack_;  ///< patterns being expanded (cycle guard)
  double pattern_tiles_ = 0;                   ///< pattern tiles expanded so far (the document budget)
  std::vector<pugi::xml_node> marker_stack_;   ///< markers being drawn (cycle guard)
  std::vector<PositionRange> positions_;       ///< the <text> being laid out: elements with x/y/dx/dy
  const std::vector<std::vector<char>>* vertex_ends_ = nullptr;  ///< the path being emitted (markers)
  bool emitting_clip_ = false;              ///< emit(): a clipPath child (opaque black, clip-rule)
  std::unordered_map<const void*, std::shared_ptr<const Picture>> pictures_;  ///< decoded picture patterns
  double image_bytes_read_ = 0;             ///< <image> data read so far (the document budget)
  double image_pixels_ = 0;                 ///< pictures decoded so far, pixels
  size_t visited_ = 0;
  size_t points_ = 0;
};

}  // namespace aniclipart::svg::detail
