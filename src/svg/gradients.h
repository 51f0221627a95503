// Linear and radial gradient paint servers resolved for one painted element: href inheritance of
// attributes and stops, units, gradientTransform, stop colours through the cascade. Internal.
#pragma once

#include <pugixml.hpp>

#include <string>
#include <unordered_map>

#include "aniclipart/svg/geometry.h"
#include "aniclipart/svg/scene.h"
#include "svg/css_stylesheet.h"
#include "svg/warnings.h"

namespace aniclipart::svg::detail {

/// Element ids of the document (first occurrence wins).
using IdMap = std::unordered_map<std::string, pugi::xml_node>;

/// What a gradient reference resolved to.
enum class GradientOutcome {
  Gradient,  ///< `out` holds the gradient
  Solid,     ///< degenerate geometry (x1,y1 = x2,y2 or r = 0): paint `solid`, the last stop
  None,      ///< no stops, or objectBoundingBox units on an empty box: paint nothing
};

/// Resolves the gradient element `el` for an element whose geometry has bounding box `bbox` (user
/// space) and whose user space maps to the canvas by `ctm`; (vp_w, vp_h) is the viewport for
/// userSpaceOnUse percentages.
GradientOutcome resolve_gradient(const pugi::xml_node& el, const Box& bbox, const Affine& ctm, double vp_w,
                                 double vp_h, const IdMap& ids, const Stylesheet& sheet, Warnings& warnings,
                                 Gradient& out, Rgba& solid);

/// True for linearGradient / radialGradient elements (with or without an svg: prefix).
bool is_gradient_element(const pugi::xml_node& el);

}  // namespace aniclipart::svg::detail
