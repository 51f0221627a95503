// arap_solve against the official implementation's outputs (peers/arap/man_dance_arap_ref.npz:
// pwarp/core/arap_torch.py, float32 storage of g_product and of step one).
#include <gtest/gtest.h>

#include <ATen/ATen.h>

#include <iostream>

#include "aniclipart/deform/arap.h"
#include "mesh_fixtures.h"
#include "reference_data.h"

namespace aniclipart::deform {
namespace {

TEST(ArapPrecompute, ManDanceEdgesMatchOfficial) {
  const auto ref = test::man_dance_reference();
  const test::TestMesh m = test::man_dance_mesh();
  const ARAPData d = arap_precompute(m.vertices, m.faces, m.handles, 3000.0);
  // The .npy copy in tests/deform/data is the reference mesh.
  EXPECT_TRUE(at::equal(m.vertices, ref.at("V").to(at::kDouble)));
  EXPECT_TRUE(at::equal(m.faces, ref.at("F").to(at::kLong)));
  EXPECT_TRUE(at::equal(m.handles, ref.at("handle_idx").to(at::kLong)));
  ASSERT_EQ(d.num_edges(), ref.at("edges").size(0));
  EXPECT_TRUE(at::equal(d.edges, ref.at("edges").to(at::kLong)));
}

TEST(ArapSolve, ManDanceMatchesOfficialOutputs) {
  const auto ref = test::man_dance_reference();
  const test::TestMesh m = test::man_dance_mesh();
  const ARAPData d = arap_precompute(m.vertices, m.faces, m.handles, 3000.0);
  at::Tensor q = ref.at("targets").to(at::kDouble).set_requires_grad(true);
  const at::Tensor v1_ref = ref.at("v_prime").to(at::kDouble);
  const at::Tensor v2_ref = ref.at("v_2prime").to(at::kDouble);
  const at::Tensor g_ref = ref.at("grad_targets_sum_v2").to(at::kDouble);
  const at::Tensor v1 = arap_similarity_step(d, q.detach());
  at::Tensor v2 = arap_solve(d, q);
  v2.sum().backward();
  const double e1 = (v1 - v1_ref).abs().max().item<double>();
  const double e2 = (v2.detach() - v2_ref).abs().max().item<double>();
  const double eg = (q.grad() - g_ref).abs().max().item<double>();
  const double rel2 = (v2.detach() - v2_ref).norm().item<double>() / v2_ref.norm().item<double>();
  const double relg = (q.grad() - g_ref).norm().item<double>() / g_ref.norm().item<double>();
  std::cout << "official: step-1 max |diff| " << e1 << " px, step-2 max |diff| " << e2 << " px (relative "
            << rel2 << "), gradient max |diff| " << eg << " (relative " << relg << ")\n";
  EXPECT_LT(e1, 1e-3);
  EXPECT_LT(e2, 1e-3);
  EXPECT_LT(relg, 1e-4);
}

}  // namespace
}  // namespace aniclipart::deform
