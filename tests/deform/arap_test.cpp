// arap_precompute / arap_solve against a plain dense least-squares solve of the same two energies,
// rigid motions, finite differences and input checks.
#include <gtest/gtest.h>

#include <ATen/ATen.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "aniclipart/core/error.h"
#include "aniclipart/deform/arap.h"
#include "aniclipart/deform/arap_layers.h"
#include "arap_solve_internal.h"
#include "mesh_fixtures.h"
#include "reference_data.h"

namespace aniclipart::deform {
namespace {

using test::TestMesh;

// Reference: assembles A1 and A2 straight from the definitions (edges and neighbours rebuilt from the
// faces, similarity fits by an SVD least squares in absolute coordinates) and solves each frame with
// an SVD least squares of the stacked (not normal) equations.
struct DenseReference {
  at::Tensor v1, v2;  // [Fr, V, 2]
};

DenseReference dense_reference(const TestMesh& m, const at::Tensor& targets, double w) {
  const int64_t nv = m.vertices.size(0), nk = m.handles.size(0), fr = targets.size(0);
  auto f = m.faces.accessor<int64_t, 2>();
  auto p = m.vertices.accessor<double, 2>();
  std::set<std::pair<int64_t, int64_t>> edge_set;
  for (int64_t t = 0; t < m.faces.size(0); ++t)
    for (int k = 0; k < 3; ++k) {
      int64_t a = f[t][k], b = f[t][(k + 1) % 3];
      edge_set.insert({std::min(a, b), std::max(a, b)});
    }
  std::vector<std::pair<int64_t, int64_t>> edges(edge_set.begin(), edge_set.end());
  const int64_t ne = static_cast<int64_t>(edges.size());
  at::Tensor a1 = at::zeros({2 * ne + 2 * nk, 2 * nv}, at::kDouble);
  at::Tensor a2 = at::zeros({ne + nk, nv}, at::kDouble);
  std::vector<at::Tensor> fits;
  std::vector<std::vector<int64_t>> nbs;
  for (int64_t k = 0; k < ne; ++k) {
    auto [i, j] = edges[k];
    std::vector<int64_t> nb{i, j};
    for (int64_t t = 0; t < m.faces.size(0) && nb.size() < 4; ++t) {
      std::vector<int64_t> tri{f[t][0], f[t][1], f[t][2]};
      if (std::count(tri.begin(), tri.end(), i) && std::count(tri.begin(), tri.end(), j))
        for (int64_t v : tri)
          if (v != i && v != j) nb.push_back(v);
    }
    const int64_t n = static_cast<int64_t>(nb.size());
    at::Tensor g = at::zeros({2 * n, 4}, at::kDouble);
    for (int64_t a = 0; a < n; ++a) {
      const double x = p[nb[a]][0], y = p[nb[a]][1];
      g[2 * a] = at::tensor({x, y, 1.0, 0.0}, at::kDouble);
      g[2 * a + 1] = at::tensor({y, -x, 0.0, 1.0}, at::kDouble);
    }
    at::Tensor fit = at::linalg_pinv(g).slice(0, 0, 2);  // [2, 2n]
    const double ex = p[j][0] - p[i][0], ey = p[j][1] - p[i][1];
    at::Tensor ek = at::tensor({ex, ey, ey, -ex}, at::kDouble).reshape({2, 2});
    at::Tensor o = at::zeros({2, 2 * n}, at::kDouble);
    o[0][0] = -1, o[0][2] = 1, o[1][1] = -1, o[1][3] = 1;
    at::Tensor hk = o - at::matmul(ek, fit);
    for (int64_t a = 0; a < n; ++a)
      for (int xy = 0; xy < 2; ++xy) a1.slice(0, 2 * k, 2 * k + 2).select(1, 2 * nb[a] + xy) += hk.select(1, 2 * a + xy);
    a2[k][i] = -1, a2[k][j] = 1;
    fits.push_back(fit);
    nbs.push_back(nb);
  }
  auto h = m.handles.accessor<int64_t, 1>();
  for (int64_t c = 0; c < nk; ++c) {
    a1[2 * ne + 2 * c][2 * h[c]] = w;
    a1[2 * ne + 2 * c + 1][2 * h[c] + 1] = w;
    a2[ne + c][h[c]] = w;
  }
  DenseReference out;
  out.v1 = at::empty({fr, nv, 2}, at::kDouble);
  out.v2 = at::empty({fr, nv, 2}, at::kDouble);
  for (int64_t q = 0; q < fr; ++q) {
    at::Tensor tq = targets[q].to(at::kDouble);
    at::Tensor b1 = at::zeros({2 * ne + 2 * nk, 1}, at::kDouble);
    b1.slice(0, 2 * ne) = (tq.reshape({-1, 1}) * w);
    at::Tensor v1 = std::get<0>(at::linalg_lstsq(a1, b1, c10::nullopt, std::string("gelsd"))).reshape({nv, 2});
    at::Tensor b2 = at::zeros({ne + nk, 2}, at::kDouble);
    for (int64_t k = 0; k < ne; ++k) {
      at::Tensor vn = v1.index_select(0, at::tensor(nbs[k], at::kLong)).reshape({-1});
      at::Tensor cs = at::matmul(fits[k], vn);
      cs = cs / cs.norm();
      const double c = cs[0].item<double>(), s = cs[1].item<double>();
      auto [i, j] = edges[k];
      const double ex = p[j][0] - p[i][0], ey = p[j][1] - p[i][1];
      b2[k][0] = c * ex + s * ey;
      b2[k][1] = -s * ex + c * ey;
    }
    b2.slice(0, ne) = tq * w;
    out.v1[q] = v1;
    out.v2[q] = std::get<0>(at::linalg_lstsq(a2, b2, c10::nullopt, std::string("gelsd")));
  }
  return out;
}

double rel_error(const at::Tensor& a, const at::Tensor& b) {
  return (a - b).norm().item<double>() / b.norm().item<double>();
}

// Handle targets: rest positions plus smooth per-frame offsets of a few pixels.
at::Tensor wavy_targets(const at::Tensor& rest_handles, int frames, double amp) {
  const int64_t k = rest_handles.size(0);
  at::Tensor q = at::arange(frames, at::kDouble).reshape({-1, 1, 1});
  at::Tensor c = at::arange(k, at::kDouble).reshape({1, -1, 1});
  at::Tensor phase = 2 * M_PI * q / frames + at::cat({0.7 * c, 1.3 * c + 0.4}, 2);
  return rest_handles.unsqueeze(0) + amp * at::sin(phase);
}

TEST(ArapSolve, GridMatchesDenseReferenceSolve) {
  const TestMesh m = test::grid_mesh(6, 5, 12.0, {0, 6, 17, 36, 41});
  const at::Tensor targets = wavy_targets(m.vertices.index_select(0, m.handles), 4, 9.0);
  const ARAPData d = arap_precompute(m.vertices, m.faces, m.handles, 3000.0);
  const DenseReference ref = dense_reference(m, targets, 3000.0);
  const double e1 = rel_error(arap_similarity_step(d, targets), ref.v1);
  const double e2 = rel_error(arap_solve(d, targets), ref.v2);
  std::cout << "grid: step-1 relative error " << e1 << ", step-2 " << e2 << "\n";
  EXPECT_LT(e1, 1e-9);
  EXPECT_LT(e2, 1e-9);
}

TEST(ArapSolve, ManDanceMatchesDenseReferenceSolve) {
  const auto refdata = test::man_dance_reference();
  const TestMesh m = test::man_dance_mesh();
  const at::Tensor targets = refdata.at("targets").to(at::kDouble);
  const ARAPData d = arap_precompute(m.vertices, m.faces, m.handles, 3000.0);
  const DenseReference ref = dense_reference(m, targets.slice(0, 0, 3), 3000.0);
  const double e1 = rel_error(arap_similarity_step(d, targets.slice(0, 0, 3)), ref.v1);
  const double e2 = rel_error(arap_solve(d, targets.slice(0, 0, 3)), ref.v2);
  std::cout << "man_dance: step-1 relative error " << e1 << ", step-2 " << e2 << "\n";
  EXPECT_LT(e1, 1e-9);
  EXPECT_LT(e2, 1e-9);
}

// The precompute depends only on its inputs, not on what the allocator hands out: LibTorch 1.13's
// lstsq(driver="gelsy") left its pivot array uninitialised, so stale integers fixed columns of the
// pivoted QR and the step-1 map changed in its last bits from call to call (a resumed run then
// drifted from an uninterrupted one).
TEST(ArapPrecompute, IsBitIdenticalOnDirtyMemory) {
  const TestMesh m = test::man_dance_mesh();
  const ARAPData ref = arap_precompute(m.vertices, m.faces, m.handles, 3000.0);
  const int64_t n = 2 * m.vertices.size(0);
  for (int round = 0; round < 6; ++round) {
    {  // freed integer blocks of the sizes a solver's workspaces take, full of non-zero values
      std::vector<at::Tensor> junk;
      for (int64_t size : {n, n + 1, 2 * n, n / 2 + round})
        junk.push_back(at::full({size}, round % 2 ? 1 : 7 + round, at::kInt));
    }
    const ARAPData d = arap_precompute(m.vertices, m.faces, m.handles, 3000.0);
    EXPECT_TRUE(at::equal(d.step1, ref.step1)) << "round " << round << ": the step-1 map changed";
    EXPECT_TRUE(at::equal(d.step2_chol, ref.step2_chol)) << "round " << round << ": the step-2 factor changed";
  }
}

TEST(ArapSolve, RigidMotionOfAllHandlesMovesMeshRigidly) {
  const TestMesh m = test::grid_mesh(5, 4, 10.0, {0, 5, 14, 29});
  const ARAPData d = arap_precompute(m.vertices, m.faces, m.handles);
  const double a = 0.6;
  at::Tensor r = at::tensor({std::cos(a), -std::sin(a), std::sin(a), std::cos(a)}, at::kDouble).reshape({2, 2});
  at::Tensor shift = at::tensor({13.5, -7.25}, at::kDouble);
  at::Tensor moved = at::matmul(m.vertices, r.t()) + shift;
  at::Tensor targets = moved.index_select(0, m.handles).unsqueeze(0);
  at::Tensor out = arap_solve(d, targets)[0];
  EXPECT_LT((out - moved).abs().max().item<double>(), 1e-8);
  // Rest pose reproduces the rest mesh.
  at::Tensor rest = arap_solve(d, m.vertices.index_select(0, m.handles).unsqueeze(0))[0];
  EXPECT_LT((rest - m.vertices).abs().max().item<double>(), 1e-8);
}

TEST(ArapSolve, GradientMatchesFiniteDifferences) {
  const TestMesh m = test::grid_mesh(4, 3, 10.0, {0, 4, 10, 19});
  const ARAPData d = arap_precompute(m.vertices, m.faces, m.handles);
  at::Tensor q0 = wavy_targets(m.vertices.index_select(0, m.handles), 2, 6.0);
  at::Tensor wts = at::sin(at::arange(2 * m.vertices.size(0) * 2, at::kDouble)).reshape({2, -1, 2});
  auto loss = [&](const at::Tensor& q) { return (arap_solve(d, q) * wts).sum(); };
  at::Tensor q = q0.clone().set_requires_grad(true);
  loss(q).backward();
  at::Tensor grad = q.grad();
  ASSERT_TRUE(grad.defined());
  at::Tensor fd = at::zeros_like(q0);
  const double h = 1e-5;
  auto flat = q0.reshape({-1});
  for (int64_t i = 0; i < flat.numel(); ++i) {
    at::Tensor qp = q0.clone(), qm = q0.clone();
    qp.view({-1})[i] += h;
    qm.view({-1})[i] -= h;
    fd.view({-1})[i] = (loss(qp) - loss(qm)).item<double>() / (2 * h);
  }
  const double err = rel_error(grad, fd);
  std::cout << "finite-difference relative error " << err << "\n";
  EXPECT_LT(err, 1e-6);
}

TEST(ArapSolve, FloatTargetsGiveDoubleOutputAndGradient) {
  const TestMesh m = test::grid_mesh(3, 3, 10.0, {0, 15});
  const ARAPData d = arap_precompute(m.vertices, m.faces, m.handles);
  at::Tensor q = m.vertices.index_select(0, m.handles).unsqueeze(0).to(at::kFloat).set_requires_grad(true);
  at::Tensor out = arap_solve(d, q);
  EXPECT_EQ(out.scalar_type(), at::kDouble);
  out.sum().backward();
  ASSERT_TRUE(q.grad().defined());
  EXPECT_EQ(q.grad().scalar_type(), at::kFloat);
  // Translating everything by one pixel moves every vertex by one pixel: d sum(x) / d q_x sums to V.
  EXPECT_NEAR(q.grad().select(-1, 0).sum().item<double>(), static_cast<double>(m.vertices.size(0)), 1e-3);
}

TEST(ArapPrecompute, RejectsBadInput) {
  const TestMesh m = test::grid_mesh(3, 3, 10.0, {0, 15});
  EXPECT_THROW(arap_precompute(m.vertices.slice(1, 0, 1), m.faces, m.handles), Error);
  EXPECT_THROW(arap_precompute(m.vertices, m.faces.slice(1, 0, 2), m.handles), Error);
  EXPECT_THROW(arap_precompute(m.vertices, m.faces, at::tensor({0, 99}, at::kLong)), Error);
  EXPECT_THROW(arap_precompute(m.vertices, m.faces, at::tensor({3, 3}, at::kLong)), Error);
  EXPECT_THROW(arap_precompute(m.vertices, m.faces, at::tensor({3}, at::kLong)), Error);
  EXPECT_THROW(arap_precompute(m.vertices, m.faces, m.handles, 0.0), Error);
  at::Tensor nan_v = m.vertices.clone();
  nan_v[2][0] = std::nan("");
  EXPECT_THROW(arap_precompute(nan_v, m.faces, m.handles), Error);
  at::Tensor extra = at::cat({m.vertices, at::zeros({1, 2}, at::kDouble)});
  EXPECT_THROW(arap_precompute(extra, m.faces, m.handles), Error);  // unused vertex
}

TEST(ArapPrecompute, RefusesHandlesThatCoincide) {
  // Two handles at one point leave the rotation and scale about it free: A1 loses two ranks.
  const TestMesh m = test::grid_mesh(3, 3, 10.0, {0, 15});
  for (const double gap : {0.0, 1e-9}) {
    at::Tensor v = m.vertices.clone();
    v.select(0, 15).copy_(v.select(0, 0) + gap);
    try {
      arap_precompute(v, m.faces, m.handles, 3000.0);
      ADD_FAILURE() << "gap " << gap << ": no error";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("rank deficient (rank 30 of 32)"), std::string::npos) << e.what();
    }
  }
}

TEST(ArapSolve, RejectsWrongTargetShape) {
  const TestMesh m = test::grid_mesh(3, 3, 10.0, {0, 15});
  const ARAPData d = arap_precompute(m.vertices, m.faces, m.handles);
  EXPECT_THROW(arap_solve(d, at::zeros({2, 3, 2}, at::kDouble)), Error);
  EXPECT_THROW(arap_solve(d, at::zeros({2, 2}, at::kDouble)), Error);
  EXPECT_THROW(arap_solve(d, at::zeros({1, 2, 2}, at::kLong)), Error);
}

}  // namespace
}  // namespace aniclipart::deform

namespace aniclipart::deform {
namespace {

// The raw-loop CPU kernel and the tensor-op path (what CUDA runs) agree, forward and backward.
TEST(ArapSolveImpl, KernelAndTensorOpPathsAgree) {
  const test::TestMesh m = test::man_dance_mesh();
  const ARAPData d = arap_precompute(m.vertices, m.faces, m.handles);
  at::Tensor q0 = m.vertices.index_select(0, m.handles).unsqueeze(0) +
                  at::sin(at::arange(5 * 13 * 2, at::kDouble)).reshape({5, 13, 2}) * 8;
  at::Tensor w = at::cos(at::arange(5 * 286 * 2, at::kDouble)).reshape({5, 286, 2});
  at::Tensor qa = q0.clone().set_requires_grad(true), qb = q0.clone().set_requires_grad(true);
  at::Tensor va = detail::arap_solve_impl(d, qa, true), vb = detail::arap_solve_impl(d, qb, false);
  EXPECT_LT((va - vb).abs().max().item<double>(), 1e-9);
  (va * w).sum().backward();
  (vb * w).sum().backward();
  EXPECT_LT((qa.grad() - qb.grad()).abs().max().item<double>(), 1e-9);
}

}  // namespace
}  // namespace aniclipart::deform

namespace aniclipart::deform {
namespace {

// Two layers sharing keypoint 1 (a joint): each layer equals its own single solve, and the shared
// keypoint's gradient is the sum of both layers'.
TEST(ArapSolveLayers, EachLayerIsItsOwnSolveAndSharedKeypointsAddGradients) {
  const test::TestMesh a = test::grid_mesh(3, 3, 10.0, {0, 15});
  const test::TestMesh b = test::grid_mesh(4, 2, 8.0, {0, 7, 14});
  const LayeredARAP rig = arap_precompute_layers({a.vertices, b.vertices}, {a.faces, b.faces}, {a.handles, b.handles},
                                                 {at::tensor({0, 1}, at::kLong), at::tensor({1, 2, 3}, at::kLong)});
  at::Tensor q = at::stack({a.vertices[0], a.vertices[15], b.vertices[7], b.vertices[14]}).unsqueeze(0) + 2.5;
  q = at::cat({q, q + 1.0}).set_requires_grad(true);
  const std::vector<at::Tensor> out = arap_solve_layers(rig, q);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_TRUE(at::allclose(out[0], arap_solve(rig.layers[0], q.detach().index_select(1, at::tensor({0, 1}, at::kLong)))));
  EXPECT_TRUE(at::allclose(out[1], arap_solve(rig.layers[1], q.detach().index_select(1, at::tensor({1, 2, 3}, at::kLong)))));
  (out[0].select(-1, 0).sum() + out[1].select(-1, 0).sum()).backward();
  // Translation invariance per layer: Σ_handles d Σx / d q_x = V_l; keypoint 1 is in both layers.
  const double total = q.grad().select(-1, 0)[0].sum().item<double>();
  EXPECT_NEAR(total, static_cast<double>(a.vertices.size(0) + b.vertices.size(0)), 1e-6);
  EXPECT_THROW(arap_precompute_layers({a.vertices}, {a.faces}, {a.handles}, {at::tensor({0}, at::kLong)}), Error);
  EXPECT_THROW(arap_solve_layers(rig, at::zeros({1, 3, 2}, at::kDouble)), Error);
}

}  // namespace
}  // namespace aniclipart::deform
