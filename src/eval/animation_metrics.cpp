// animation_motion_metrics: the vector metrics of a played-back anim.json.
#include "aniclipart/eval/animation_metrics.h"

#include <ATen/ATen.h>

#include "aniclipart/anim/deformer.h"
#include "aniclipart/motion/schedule_tensors.h"

#include <limits>

namespace aniclipart::eval {

std::vector<PointRun> scene_runs(const svg::Scene& scene) {
  std::vector<PointRun> runs;
  int64_t first = 0;
  for (const auto& p : scene.paths)
    for (const auto& c : p.contours) {
      runs.push_back({first, static_cast<int64_t>(c.points.size()), c.closed});
      first += static_cast<int64_t>(c.points.size());
    }
  return runs;
}

MotionMetrics animation_motion_metrics(const anim::Playback& p) {
  MotionMetrics m;
  const at::Tensor frames = motion::expand_to_frames(p.pose_points, p.schedule);  // [N, P, 2]
  m.frames = frames.size(0);
  m.points = frames.size(1);
  m.keypoints = static_cast<int64_t>(p.rigged.rig.keypoints.size());
  switch (p.anim.kind) {
    case anim::TrajectoryKind::Bezier: {
      at::Tensor control = anim::trajectory_tensor(p.anim.trajectory);
      if (p.anim.pin_start) control.select(1, 0).copy_(anim::rest_keypoints(p.rigged.rig));
      m.motion_vibrancy = motion_vibrancy_bezier(control);
      break;
    }
    case anim::TrajectoryKind::Poses:
    case anim::TrajectoryKind::Frames: m.motion_vibrancy = motion_vibrancy_polyline(p.pose_keypoints); break;
    case anim::TrajectoryKind::Points: m.motion_vibrancy = motion_vibrancy_polyline(p.pose_points); break;
  }
  if (rig::is_bitmap_rig(p.rigged.rig)) {
    // No control points: temporal consistency over the deformed mesh vertices of every layer; the
    // curvature-based geometric deviation is undefined (NaN).
    std::vector<at::Tensor> layers;
    for (const auto& v : p.pose_layer_vertices) layers.push_back(motion::expand_to_frames(v, p.schedule));
    const at::Tensor verts = at::cat(layers, 1);
    m.points = verts.size(1);
    m.temporal_consistency = temporal_consistency(verts);
    m.geometric_deviation = std::numeric_limits<double>::quiet_NaN();
    return m;
  }
  m.temporal_consistency = temporal_consistency(frames);
  m.geometric_deviation = geometric_deviation(frames, scene_runs(p.rigged.scene));
  return m;
}

}  // namespace aniclipart::eval
