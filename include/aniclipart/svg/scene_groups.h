// Queries on a scene's opacity groups (header-only, so the LibTorch-only builds of the rasterizer
// can use them without the svg library).
#pragma once

#include <algorithm>

#include "aniclipart/svg/scene.h"

namespace aniclipart::svg {

/// True when opacity group `group` is `ancestor` or lies inside it (its parent chain reaches it).
/// Chains longer than the group count (a cycle in a hand-made scene) stop there.
inline bool group_within(const Scene& s, int group, int ancestor) {
  const int n = static_cast<int>(s.opacity_groups.size());
  for (int g = group, steps = 0; g >= 0 && g < n && steps <= n; g = s.opacity_groups[static_cast<size_t>(g)].parent, ++steps)
    if (g == ancestor) return true;
  return false;
}

/// The control-point box {x0, y0, x1, y1} of the paths inside opacity group `group`, canvas pixels;
/// false (box untouched beyond its initial empty value) when the group holds no point.
inline bool group_points_box(const Scene& s, int group, double box[4]) {
  box[0] = box[1] = 1e300, box[2] = box[3] = -1e300;
  for (const Path& p : s.paths) {
    if (!group_within(s, p.opacity_group, group)) continue;
    for (const Contour& c : p.contours)
      for (const Vec2& v : c.points) {
        box[0] = std::min(box[0], v.x), box[1] = std::min(box[1], v.y);
        box[2] = std::max(box[2], v.x), box[3] = std::max(box[3], v.y);
      }
  }
  return box[0] <= box[2];
}

}  // namespace aniclipart::svg
