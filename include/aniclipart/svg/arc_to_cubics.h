// SVG elliptical arcs (path command A) as cubic Bézier segments, following the SVG 1.1
// implementation notes F.6 (endpoint to center parameterization, out-of-range radii scaled up).
#pragma once

#include <vector>

#include "aniclipart/svg/geometry.h"

namespace aniclipart::svg {

/// Appends to `out` the cubics approximating the arc from `from` to `to` with radii (rx, ry),
/// x-axis rotation `x_axis_rotation_deg` (degrees) and the two flags, in the caller's user units.
/// Each cubic spans at most 90 degrees. Follows F.6: identical end points give no segment; a zero
/// radius gives one straight segment; negative radii use their absolute value; radii too small to
/// reach `to` are scaled up uniformly. The last cubic ends exactly at `to`.
void arc_to_cubics(Vec2 from, double rx, double ry, double x_axis_rotation_deg, bool large_arc,
                   bool sweep, Vec2 to, std::vector<Cubic>& out);

}  // namespace aniclipart::svg
