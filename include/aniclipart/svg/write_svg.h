// svg::Scene → SVG text that read_svg_string() reads back to an equal scene.
#pragma once

#include <string>

#include "aniclipart/svg/scene.h"

namespace aniclipart::svg {

/// Writes `scene` as a standalone SVG 1.1 document in canvas pixels: width, height and
/// viewBox="0 0 W H"; one <path> per Path with every paint and stroke property explicit and its
/// coordinates as cubic commands in shortest round-trip decimal form; gradients as
/// userSpaceOnUse with gradientTransform = Gradient::to_canvas; group ancestry as nested <g id>,
/// opacity groups as <g opacity>. Source element names and gradient ids that had to be made
/// unique are kept in aniclipart:element / aniclipart:id attributes, so that
/// read_svg_string(write_svg(s)) == s for every scene read_svg produces and whose size is
/// float-representable (docs/svg.md lists the exact conditions).
std::string write_svg(const Scene& scene);

}  // namespace aniclipart::svg
