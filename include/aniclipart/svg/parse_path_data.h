// The SVG path data micro-syntax (the `d` attribute) to cubic Bézier contours.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "aniclipart/svg/scene.h"

namespace aniclipart::svg {

/// The outcome of parsing one `d` attribute.
struct PathData {
  std::vector<Contour> contours;  ///< in the element's user units (no transform applied)
  /// Per contour, per segment: 1 when the segment ends where a command ends (a vertex, where
  /// markers go), 0 inside a command (an arc split into several cubics).
  std::vector<std::vector<char>> vertex_ends;
  size_t command_count = 0;       ///< drawing commands parsed (implicit repeats counted)
  bool out_of_range = false;      ///< a number overflowed to infinity (the caller rejects the file)
  std::string error;              ///< empty, or what was wrong; contours hold what preceded it
  size_t error_offset = 0;        ///< byte offset of the error in `d`
};

/// Parses `d` (every command M L H V C S Q T A Z, absolute and relative, implicit repeats with an
/// implicit lineto after moveto, compact numbers such as "1.5.5" and packed arc flags).
/// Lines become cubics with control points at 1/3 and 2/3, quadratics are raised exactly, arcs
/// follow arc_to_cubics(). `Z` sets Contour::closed without adding a closing segment. A subpath
/// made of a lone moveto is dropped; "M x y Z" gives a one-point closed contour.
/// On a syntax error the data up to the last complete command is kept (SVG error rule) and `error`
/// says what was wrong. Linear in the length of `d`.
PathData parse_path_data(std::string_view d);

}  // namespace aniclipart::svg
