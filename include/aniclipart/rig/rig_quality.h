// How usable a rig's skeleton is: one tree per mesh part, bones inside the mesh, and how close its
// keypoints come to a reference set. Canvas pixels.
#pragma once

#include <string>
#include <vector>

#include "aniclipart/rig/rig.h"

namespace aniclipart::rig {

struct RigQuality {
  int parts = 0;                    ///< connected mesh parts over all layers
  int connected_parts = 0;          ///< parts whose keypoints are all connected by the bones among them
  int tree_parts = 0;               ///< … of those, the parts whose bones form no cycle (one tree)
  bool cycles_allowed = false;      ///< the rig's layout has cycles by design (the person template's torso
                                    ///< and head, as the official 14-bone skeleton; given skeletons)
  int cross_bones = 0;              ///< bones whose ends lie in different parts (or layers)
  std::vector<double> bone_inside;  ///< per bone: fraction of the segment inside its layer's mesh, in [0, 1]
  double mean_inside = 1;           ///< mean of bone_inside (1 when there are no bones)
  double min_inside = 1;            ///< smallest of bone_inside (1 when there are no bones)
  std::vector<std::string> problems;  ///< one line per part that is not a tree, per bone below 75 %

  /// Every part holds one skeleton and no bone joins two parts: a single tree per part, or for
  /// layouts with cycles by design (cycles_allowed) a single connected graph per part.
  bool one_skeleton_per_part() const {
    return parts > 0 && cross_bones == 0 && (cycles_allowed ? connected_parts : tree_parts) == parts;
  }
};

/// Measures `rig`. Parts are the connected components of each layer's mesh (triangles sharing a
/// vertex); a keypoint belongs to the parts of the layers whose handle it is. A part is connected
/// when its keypoints (≥ 1) are connected by the bones among them, and one tree when those bones
/// also form no cycle. Cycles are allowed for every template but "none" (Rig::rig_template). A bone is measured against the mesh of the first layer holding both ends
/// (samples every 0.1 px, a sample counts when it lies in a triangle).
RigQuality assess_rig(const Rig& rig);

/// Mean over the points of `a` of the distance to the nearest point of `b` (px); 0 when `a` is
/// empty, infinity when only `b` is.
double mean_nearest_distance(const std::vector<svg::Vec2>& a, const std::vector<svg::Vec2>& b);

}  // namespace aniclipart::rig
