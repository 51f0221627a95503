// The person template without learned weights: AniClipart's 13 keypoints (UniPose's COCO-17 with the
// five face points merged, reference-implementation.md §6.2) and its 14 bones, placed from a part's
// medial tree: limb ends, junctions, bends and widths. Canvas pixels, x right, y down.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "aniclipart/rig/medial_tree.h"
#include "aniclipart/rig/rig.h"

namespace aniclipart::rig {

/// The 13 names in AniClipart's order: head, left/right shoulder, elbow, wrist, hip, knee, ankle
/// ("left" is the figure's own left, on the image's right for a figure facing the viewer).
const std::vector<std::string>& human_keypoint_names();

/// The official 14 bones over those 13 points, in the order of the official skeleton files.
const std::vector<std::array<int, 2>>& human_bones();

/// What fitting the template found.
struct HumanFit {
  bool ok = false;                  ///< a person's layout was recognised and every bone stays inside
  std::vector<svg::Vec2> keypoints; ///< 13 by 2 when ok, in human_keypoint_names() order
  std::string why;                  ///< when !ok: what was missing or wrong, one sentence
  double score = 0;                 ///< plausibility of the best layout (higher = more person-like)
};

/// Fits the person template to one part. `tree` is the part's pruned medial tree (prune_spurs,
/// merge_junctions); `part` gives widths and the inside tests. Tries every assignment of the
/// longest limb ends to head, arms and legs whose tree topology is a person's (legs meeting at the
/// hips, arms and head meeting above them on the spine) and keeps the most person-like one.
/// `forced` (--template human) accepts any layout with that topology; otherwise the figure must
/// also look upright-ish or have a clear head (docs/rigging.md). Places the points (head at the
/// widest point past the neck, shoulders and hips inside the torso, elbows and knees at the limb's
/// bend or middle, wrists and ankles at the limb ends) and checks that every bone is ≥ 75 % inside
/// and all of them ≥ 95 % on average. Deterministic.
HumanFit fit_human_template(const MedialTree& tree, const ShapePart& part, bool forced);

}  // namespace aniclipart::rig
