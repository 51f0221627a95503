// Trajectories → ARAP → warp as the optimiser uses them: gradients of a loss on warped points reach
// the Bézier control points, and the looping schedule repeats poses without extra solves.
#include <gtest/gtest.h>

#include <ATen/ATen.h>

#include "aniclipart/deform/arap.h"
#include "aniclipart/deform/warp.h"
#include "aniclipart/motion/schedule_tensors.h"
#include "aniclipart/motion/trajectories.h"
#include "mesh_fixtures.h"

namespace aniclipart {
namespace {

TEST(ArapSolve, GradientsReachTrajectoryControlPointsThroughWarp) {
  const test::TestMesh m = test::man_dance_mesh();
  const deform::ARAPData d = deform::arap_precompute(m.vertices, m.faces, m.handles);
  motion::TrajectoryInit init;
  init.radius = 6.0;
  motion::BezierTrajectories traj = motion::init_trajectories(m.vertices.index_select(0, m.handles), 256, 256, init);
  const motion::LoopSchedule sched = motion::loop_schedule(24, 2);
  at::Tensor targets = motion::sample_trajectories(traj, motion::pose_times_tensor(sched, at::kDouble));  // [6, K, 2]
  at::Tensor verts = deform::arap_solve(d, targets);                                                     // [6, V, 2]
  // Points at the centroids of the first 50 triangles.
  at::Tensor tri = at::arange(50, at::kLong);
  at::Tensor bary = at::full({50, 3}, 1.0 / 3.0, at::kDouble);
  at::Tensor pts = motion::expand_to_frames(deform::warp_points(verts, m.faces, tri, bary), sched);    // [24, 50, 2]
  ASSERT_EQ(pts.sizes(), (at::IntArrayRef{24, 50, 2}));
  // Pose 0 is the rest pose (pinned start): the first frame's points are the rest centroids.
  at::Tensor rest_pts = deform::warp_points(m.vertices.unsqueeze(0), m.faces, tri, bary)[0];
  EXPECT_LT((pts[0] - rest_pts).abs().max().item<double>(), 1e-6);
  (pts.select(-1, 0) * at::linspace(0, 1, 24, at::kDouble).reshape({24, 1})).sum().backward();
  at::Tensor g = traj.control_points.grad();
  ASSERT_TRUE(g.defined());
  EXPECT_EQ(g.select(1, 0).abs().max().item<double>(), 0.0);  // pinned start points
  EXPECT_GT(g.select(1, 3).abs().sum().item<double>(), 0.0);
  EXPECT_TRUE(g.isfinite().all().item<bool>());
}

}  // namespace
}  // namespace aniclipart
