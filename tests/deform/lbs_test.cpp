#include <gtest/gtest.h>

#include <ATen/ATen.h>

#include "aniclipart/core/error.h"
#include "aniclipart/deform/lbs.h"
#include "mesh_fixtures.h"

namespace aniclipart::deform {
namespace {

TEST(LbsPrecompute, WeightsPartitionUnityAndAreBounded) {
  const test::TestMesh m = test::grid_mesh(6, 5, 10.0, {0, 6, 17, 36, 41});
  const LBSData d = lbs_precompute(m.vertices, m.faces, m.handles);
  ASSERT_EQ(d.weights.sizes(), (at::IntArrayRef{42, 5}));
  EXPECT_LT((d.weights.sum(1) - 1).abs().max().item<double>(), 1e-12);
  EXPECT_GE(d.weights.min().item<double>(), -1e-12);
  EXPECT_LE(d.weights.max().item<double>(), 1 + 1e-12);
  // Each handle's weight is 1 at itself.
  at::Tensor at_handles = d.weights.index_select(0, m.handles);
  EXPECT_TRUE(at::allclose(at_handles, at::eye(5, at::kDouble)));
}

TEST(LbsPrecompute, ManDanceWeightsPartitionUnity) {
  const test::TestMesh m = test::man_dance_mesh();
  const LBSData d = lbs_precompute(m.vertices, m.faces, m.handles);
  EXPECT_LT((d.weights.sum(1) - 1).abs().max().item<double>(), 1e-10);
  EXPECT_GE(d.weights.min().item<double>(), -1e-12);
}

TEST(LbsSolve, HandlesReproduceTheirOwnMotion) {
  const test::TestMesh m = test::grid_mesh(5, 4, 10.0, {0, 5, 14, 29});
  const LBSData d = lbs_precompute(m.vertices, m.faces, m.handles);
  at::Tensor rest_h = m.vertices.index_select(0, m.handles);
  at::Tensor targets = at::stack({rest_h + 3.0, rest_h + at::sin(at::arange(8, at::kDouble)).reshape({4, 2}) * 7});
  at::Tensor out = lbs_solve(d, targets);
  ASSERT_EQ(out.sizes(), (at::IntArrayRef{2, 30, 2}));
  EXPECT_LT((out.index_select(1, m.handles) - targets).abs().max().item<double>(), 1e-12);
  // A common translation moves every vertex by it (partition of unity).
  EXPECT_LT((out[0] - (m.vertices + 3.0)).abs().max().item<double>(), 1e-12);
  // Differentiable: d Σ v_x / d q_kx = Σ_v w_vk.
  at::Tensor q = targets.clone().set_requires_grad(true);
  lbs_solve(d, q).select(-1, 0).sum().backward();
  EXPECT_TRUE(at::allclose(q.grad()[1].select(-1, 0), d.weights.sum(0)));
}

TEST(LbsPrecompute, RejectsBadInput) {
  const test::TestMesh m = test::grid_mesh(3, 3, 10.0, {0, 15});
  EXPECT_THROW(lbs_precompute(m.vertices, m.faces, at::tensor({0, 0}, at::kLong)), Error);
  EXPECT_THROW(lbs_precompute(m.vertices, m.faces, at::tensor({100}, at::kLong)), Error);
  const LBSData d = lbs_precompute(m.vertices, m.faces, m.handles);
  EXPECT_THROW(lbs_solve(d, at::zeros({1, 3, 2}, at::kDouble)), Error);
}

}  // namespace
}  // namespace aniclipart::deform
