// svg::Scene → SVG text that read_svg_string() reads back to an equal scene.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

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

/// Extension points of write_svg for writers that add content (e.g. SMIL animation elements) to
/// the same document structure. Every member is optional; the default hooks give write_svg(scene).
struct SvgWriteHooks {
  /// Markup inserted inside the <path> of scene.paths[i] (the path is then written with a closing
  /// tag instead of "/>"); "" for none.
  std::function<std::string(size_t path_index)> path_children;
  /// Markup inserted after the <stop>s of the gradient (or the <image> of the picture pattern)
  /// used by path i's fill (stroke = false) or stroke (stroke = true). Paint servers are shared
  /// between paths only where both the paint and this markup are equal.
  std::function<std::string(size_t path_index, bool stroke)> gradient_children;
  /// Prefix of every paint server id written ("aniclipart-gradient-N", "aniclipart-image-N"; a
  /// picture paint is written as a one-tile pattern holding a PNG <image>), so that several documents can
  /// be inlined in one HTML page without id clashes.
  std::string id_prefix;
  /// Markup placed first in the document body (after <defs>), under every path, e.g. a background.
  std::string body_prefix;
};

/// write_svg with hooks (see SvgWriteHooks); with default hooks the output equals write_svg(scene).
std::string write_svg(const Scene& scene, const SvgWriteHooks& hooks);

/// The `d` attribute text write_svg writes for these contours: absolute "M x y C … Z" commands, one
/// "M" per non-empty contour, numbers in shortest round-trip decimal form (canvas pixels).
std::string path_data(const std::vector<Contour>& contours);

}  // namespace aniclipart::svg
