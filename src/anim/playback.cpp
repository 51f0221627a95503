// playback: a baked animation's per-pose values as tensors.
#include "aniclipart/anim/playback.h"

#include <ATen/ATen.h>

#include "aniclipart/rig/rig_json.h"

namespace aniclipart::anim {
namespace {

// #Q lists of #n points → #Q by #n by 2 float64 (an empty list of lists → [0, 0, 2]).
at::Tensor points_tensor(const std::vector<PointList>& lists) {
  const int64_t q = static_cast<int64_t>(lists.size()), n = lists.empty() ? 0 : static_cast<int64_t>(lists[0].size());
  std::vector<double> v;
  v.reserve(static_cast<size_t>(q * n * 2));
  for (const PointList& l : lists)
    for (const auto& p : l) v.push_back(p.x), v.push_back(p.y);
  return at::tensor(v, at::kDouble).reshape({q, n, 2});
}

}  // namespace

at::Tensor pose_keypoints(const Animation& anim) {
  return points_tensor(keypoints_per_pose(anim, rig::rig_from_json(anim.rig_json, "")));
}

Playback play(const Animation& anim, const std::string& file) {
  Playback p;
  static_cast<BakedAnimation&>(p) = bake(anim, file);
  p.pose_points = points_tensor(p.points_per_pose);
  if (anim.kind == TrajectoryKind::Points) return p;
  p.pose_keypoints = points_tensor(p.keypoints_per_pose);
  for (const auto& layer : p.layer_vertices_per_pose) p.pose_layer_vertices.push_back(points_tensor(layer));
  return p;
}

at::Tensor frame_keypoints(const Playback& p) {
  if (!p.pose_keypoints.defined()) return {};
  return motion::expand_to_frames(p.pose_keypoints, p.schedule);
}

}  // namespace aniclipart::anim
