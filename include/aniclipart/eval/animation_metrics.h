// The vector metrics of an animation file, as `aniclipart eval motion anim.json` reports them.
#pragma once

#include "aniclipart/anim/playback.h"
#include "aniclipart/eval/motion_metrics.h"

namespace aniclipart::eval {

/// The control-point runs (one per contour) of a scene, in scene point order.
std::vector<PointRun> scene_runs(const svg::Scene& scene);

/// Metrics of a played-back animation:
///  - motion vibrancy: Bezier trajectories → mean curve length (pinned start applied); poses →
///    pseudo-trajectories through the Q unique poses in time order; frames → through the N frames;
///    points (no deformation) → pseudo-trajectories of every path point through the Q poses;
///  - temporal consistency and geometric deviation over the N video frames' path control points.
///  Bitmap rigs (no paths): temporal consistency over the deformed mesh vertices; geometric
///  deviation NaN.
MotionMetrics animation_motion_metrics(const anim::Playback& playback);

}  // namespace aniclipart::eval
