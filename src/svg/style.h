// Computed style of an SVG element: the cascade (presentation attributes < style sheet rules by
// specificity and order < style attribute, with !important), inheritance and the `inherit`
// keyword, for the properties the scene uses. Internal.
#pragma once

#include <pugixml.hpp>

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "aniclipart/svg/length.h"
#include "aniclipart/svg/scene.h"
#include "svg/css_stylesheet.h"
#include "svg/warnings.h"

namespace aniclipart::svg::detail {

/// The three parts of painting a shape, in paint-order.
enum class PaintPart { Fill = 0, Stroke = 1, Markers = 2 };

/// A fill or stroke value before resolution against paint servers.
struct PaintSpec {
  enum class Kind { None, Color, CurrentColor, Url, ContextFill, ContextStroke };
  Kind kind = Kind::None;
  Rgba color;
  std::string url;                    ///< Kind::Url: the referenced id (without '#')
  Kind fallback = Kind::None;         ///< Kind::Url: what to use when the reference fails
  Rgba fallback_color;
  bool has_fallback = false;
};

/// Parses a <paint>: none, currentColor, a colour, url(#id) [fallback]. False when invalid.
bool parse_paint(const std::string& text, PaintSpec& out);

struct ComputedStyle {
  // Inherited properties.
  PaintSpec fill{PaintSpec::Kind::Color, Rgba{0, 0, 0, 1}, {}, PaintSpec::Kind::None, {}, false};
  PaintSpec stroke;
  double fill_opacity = 1, stroke_opacity = 1;
  FillRule fill_rule = FillRule::NonZero;
  Length stroke_width{1, Length::Unit::None};
  LineCap cap = LineCap::Butt;
  LineJoin join = LineJoin::Miter;
  double miter_limit = 4;
  std::vector<Length> dasharray;  ///< empty: none
  Length dash_offset{0, Length::Unit::None};
  Rgba color{0, 0, 0, 1};
  bool visible = true;
  double font_size = 12;  ///< px
  FillRule clip_rule = FillRule::NonZero;
  std::string font_family = "Times New Roman";  ///< CSS list (librsvg's initial value)
  int font_weight = 400;                          ///< 100–900
  bool font_italic = false;
  int text_anchor = 0;                            ///< 0 start, 1 middle, 2 end
  Length letter_spacing{0, Length::Unit::None}, word_spacing{0, Length::Unit::None};
  bool vertical_text = false;                     ///< writing-mode tb / vertical-*: not supported
  bool image_smooth = true;                       ///< image-rendering: false for optimizeSpeed / pixelated
  // Not inherited.
  double opacity = 1;
  bool display = true;
  PaintSpec stop_color{PaintSpec::Kind::Color, Rgba{0, 0, 0, 1}, {}, PaintSpec::Kind::None, {}, false};
  double stop_opacity = 1;
  std::string marker_start, marker_mid, marker_end;  ///< non-"none" marker references (inherited)
  std::array<PaintPart, 3> paint_order{PaintPart::Fill, PaintPart::Stroke, PaintPart::Markers};  ///< inherited
  bool mask_type_alpha = false;                 ///< mask-type: alpha (default luminance)
  bool overflow_visible = false;                ///< overflow: visible or auto (viewports are not clipped)
  std::optional<std::string> transform;         ///< the cascaded transform (attribute or CSS), unparsed
  std::string transform_origin;                 ///< CSS transform-origin, unparsed ("" = 0 0)
  std::string filter, mask, clip_path;           ///< non-"none" values (url(#id) references)
};

/// The style of `element` given its parent's computed style. Invalid values are ignored (the
/// property keeps its inherited or initial value) and counted in `warnings`.
ComputedStyle compute_style(const ComputedStyle& parent, const pugi::xml_node& element, const Stylesheet& sheet,
                            Warnings& warnings);

/// True for the property names this module reads (used to pick presentation attributes).
bool is_known_property(const std::string& name);

}  // namespace aniclipart::svg::detail
